//! SLCAN (Lawicel ASCII) over a serial line, both directions.
//!
//! Every command is a line ended by CR (0x0D). The adapter answers success
//! with CR, a transmit with `z\r` (`Z\r` for an extended frame; the original
//! CANable firmware answers a plain `\r`), and any error with BEL (0x07).
//! Received frames arrive unsolicited as `tIIILDD…[ssss]\r`, where `ssss` is
//! a millisecond timestamp (wrapping at 60 000) once `Z1` is set. Hex is
//! written uppercase and read in either case.
//!
//! - [`SlcanHostDecoder`] decodes what a host sends ([`HostCommand`]): the
//!   virtual rig's emulated adapter uses it. It accepts python-can 4.6.1's
//!   open sequence `C\r S8\r \r O\r O\r` (a blank line, `O` twice).
//! - [`SlcanAdapterDecoder`] decodes what the adapter sends back
//!   ([`AdapterEvent`]): the host side uses it.
//!
//! Both take bytes in any chunking, skip a line they cannot parse (reporting
//! it as [`Garbage`](crate::Garbage)), resynchronise at the next CR, ignore a
//! LF that follows a CR, and never hold more than [`MAX_LINE`] bytes.
//!
//! ```
//! use bowden_rig::slcan::{HostCommand, SlcanHostDecoder};
//! use bowden_rig::Bitrate;
//! let mut d = SlcanHostDecoder::new();
//! let cmds: Vec<_> = d.decode(b"C\rS8\r\rO\rO\r").into_iter().map(Result::unwrap).collect();
//! assert_eq!(cmds[1], HostCommand::Bitrate(Bitrate::Mbps1.try_into().unwrap()));
//! assert_eq!(cmds[2], HostCommand::Empty);
//! assert_eq!(cmds[3..], [HostCommand::Open, HostCommand::Open]);
//! ```
//!
//! Sources: Lawicel/CANHacker protocol text (`CAN_Commander` docs),
//! `normaldotcom/canable-fw` `slcan.c`, python-can 4.6.1 `slcan.py`; see
//! `../shared/research/hardware.md` §2(a).

mod adapter;
mod bitrate;
mod error;
mod frame_text;
mod host;
mod line;

pub use adapter::{AdapterEvent, SlcanAdapterDecoder, SlcanStatus};
pub use bitrate::SlcanBitrate;
pub use error::SlcanError;
pub use host::{HostCommand, SlcanHostDecoder};
pub use line::MAX_LINE;

/// Carriage return, the line terminator and the plain acknowledgement.
pub const CR: u8 = 0x0D;
/// Bell, the adapter's error reply.
pub const BEL: u8 = 0x07;
