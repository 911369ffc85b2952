//! The host's bulk stream: frames out with echo ids, IN transfers to events.

use alloc::vec::Vec;

use super::error::GsUsbFrameError;
use super::host_frame::{CanError, HostFrame};
use super::{HOST_FRAME_LEN, MAX_TX_IN_FLIGHT};
use crate::error::Garbage;
use crate::frame::CanFrame;

/// What one host frame from the device means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GsUsbEvent {
    /// A frame from the bus (`echo_id` 0xFFFFFFFF).
    Frame(CanFrame),
    /// A frame this host sent went out on the bus: its echo.
    Echo {
        /// The host's id for it.
        echo_id: u32,
    },
    /// A CAN error frame (`CAN_ERR_FLAG`), or `GS_CAN_FLAG_OVERFLOW` as
    /// [`CanError::RX_OVERFLOW`].
    Error(CanError),
    /// Bytes that are not a host frame this host understands.
    Garbage(Garbage<GsUsbFrameError>),
}

/// The host end of a gs_usb device's bulk endpoints.
///
/// Echo ids go round 0 to [`MAX_TX_IN_FLIGHT`] − 1, as the kernel's
/// `gs_alloc_tx_context` gives them; an echo is taken once, for an id in
/// flight, and any other is garbage ("Unexpected unused echo id" in the
/// driver). Echoes are not frames from the bus: the session never mistakes
/// its own command, echoed, for the motor's reply.
///
/// ```
/// use bowden_rig::gsusb::{GsUsbEvent, GsUsbHost, HostFrame, CanError};
/// let mut host = GsUsbHost::new();
/// // An error frame and, in the same IN transfer, an overflowed frame.
/// let mut transfer = HostFrame::error(&CanError { class: CanError::ACK, ..CanError::default() }).encode();
/// let mut hf = HostFrame::error(&CanError::default());
/// hf.flags = bowden_rig::gsusb::FLAG_OVERFLOW;
/// transfer.extend(hf.encode());
/// let events = host.decode(&transfer);
/// assert_eq!(events.len(), 3);
/// assert_eq!(events[2], GsUsbEvent::Error(CanError::RX_OVERFLOW));
/// ```
#[derive(Clone, Debug, Default)]
pub struct GsUsbHost {
    next_echo: u32,
    in_flight: u32,
}

impl GsUsbHost {
    /// A host with no frame in flight.
    pub fn new() -> Self {
        Self::default()
    }

    /// The 20 bytes of one bulk OUT transfer that sends `frame`.
    pub fn encode(&mut self, frame: &CanFrame) -> Vec<u8> {
        let id = self.next_echo;
        self.next_echo = (id + 1) % MAX_TX_IN_FLIGHT;
        self.in_flight |= 1 << id;
        HostFrame::transmit(frame, id).encode()
    }

    /// How many frames sent have not been echoed yet.
    pub fn in_flight(&self) -> u32 {
        self.in_flight.count_ones()
    }

    /// Every echo id is in flight: the kernel's driver would stop sending
    /// here. [`encode`](Self::encode) still encodes (reusing the oldest
    /// id), so that motor off can go out; the session sends nothing else.
    pub fn is_full(&self) -> bool {
        self.in_flight() >= MAX_TX_IN_FLIGHT
    }

    /// Forgets the frames in flight (the channel was reset).
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// The events of one bulk IN transfer: whole host frames, one after
    /// another. A tail shorter than a host frame is garbage.
    pub fn decode(&mut self, transfer: &[u8]) -> Vec<GsUsbEvent> {
        let mut out = Vec::new();
        let mut chunks = transfer.chunks_exact(HOST_FRAME_LEN);
        for chunk in &mut chunks {
            match HostFrame::decode(chunk) {
                Ok(hf) => self.frame(&hf, &mut out),
                Err(error) => out.push(garbage(chunk.len(), error)),
            }
        }
        let rest = chunks.remainder().len();
        if rest > 0 {
            out.push(garbage(rest, GsUsbFrameError::Short(rest)));
        }
        out
    }

    fn frame(&mut self, hf: &HostFrame, out: &mut Vec<GsUsbEvent>) {
        if hf.is_received() {
            out.push(match hf.can_error() {
                Some(error) => GsUsbEvent::Error(error),
                None => match hf.to_frame() {
                    Ok(frame) => GsUsbEvent::Frame(frame),
                    Err(error) => garbage(HOST_FRAME_LEN, error),
                },
            });
        } else if hf.echo_id < MAX_TX_IN_FLIGHT && self.in_flight & (1 << hf.echo_id) != 0 {
            self.in_flight &= !(1 << hf.echo_id);
            out.push(GsUsbEvent::Echo {
                echo_id: hf.echo_id,
            });
        } else {
            out.push(garbage(
                HOST_FRAME_LEN,
                GsUsbFrameError::UnknownEcho(hf.echo_id),
            ));
        }
        // As the driver does, after the frame itself.
        if hf.overflowed() {
            out.push(GsUsbEvent::Error(CanError::RX_OVERFLOW));
        }
    }
}

fn garbage(bytes: usize, error: GsUsbFrameError) -> GsUsbEvent {
    GsUsbEvent::Garbage(Garbage { bytes, error })
}
