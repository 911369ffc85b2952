//! The host's view of a serial USB-CAN adapter, whichever protocol it
//! speaks: frames to bytes, bytes to [`LinkEvent`]s, and the open and close
//! sequences.

use alloc::vec::Vec;

use crate::bitrate::Bitrate;
use crate::frame::CanFrame;
use crate::slcan::{AdapterEvent, HostCommand, SlcanAdapterDecoder, SlcanBitrate};
use crate::usbcana::{encode_frame, Settings, UsbCanADecoder, UsbCanAMessage};

/// Which protocol the adapter on the serial port speaks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum AdapterKind {
    /// SLCAN / Lawicel ASCII (CANable and friends; any baud rate).
    #[default]
    Slcan,
    /// The USB-CAN-A binary protocol (CH340 at 2 000 000 baud, 8N2 per
    /// `canusb.c`).
    UsbCanA,
}

/// What the adapter sent, reduced to what a host loop acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkEvent {
    /// A frame from the bus.
    Frame(CanFrame),
    /// The last command succeeded (SLCAN `\r`, `z\r`, `Z\r`).
    Ack,
    /// The last command failed (SLCAN BEL).
    Error,
    /// Bytes that made no sense were skipped.
    Garbage {
        /// How many.
        bytes: usize,
    },
    /// A version, status or settings reply; nothing for the loop to do.
    Other,
}

/// The host side of an adapter: encoder and decoder for one protocol.
///
/// ```
/// use bowden_rig::{AdapterKind, Bitrate, HostAdapter};
/// let slcan = HostAdapter::new(AdapterKind::Slcan);
/// assert_eq!(slcan.open_bytes(Bitrate::Mbps1), b"C\rS8\rO\r");
/// let usb = HostAdapter::new(AdapterKind::UsbCanA);
/// assert_eq!(usb.open_bytes(Bitrate::Mbps1).len(), 20);
/// assert!(usb.close_bytes().is_empty());
/// ```
#[derive(Clone, Debug)]
pub struct HostAdapter {
    kind: AdapterKind,
    slcan: SlcanAdapterDecoder,
    usbcana: UsbCanADecoder,
}

impl HostAdapter {
    /// A host adapter of `kind`, with empty decoders.
    pub fn new(kind: AdapterKind) -> Self {
        Self {
            kind,
            slcan: SlcanAdapterDecoder::new(),
            usbcana: UsbCanADecoder::new(),
        }
    }

    /// The protocol.
    pub fn kind(&self) -> AdapterKind {
        self.kind
    }

    /// The bytes that open the channel at `bitrate`: `C\r Sn\r O\r` for
    /// SLCAN (closing first, in case it was left open), or the settings
    /// packet for USB-CAN-A. An SLCAN bitrate without an `Sn` code falls
    /// back to 1 Mbit/s; [`RigConfig`](crate::RigConfig) rejects those.
    pub fn open_bytes(&self, bitrate: Bitrate) -> Vec<u8> {
        match self.kind {
            AdapterKind::Slcan => {
                let rate = SlcanBitrate::new(bitrate)
                    .or_else(|| SlcanBitrate::new(Bitrate::Mbps1))
                    .map(HostCommand::Bitrate);
                let mut out = HostCommand::Close.encode();
                if let Some(rate) = rate {
                    rate.encode_into(&mut out);
                }
                HostCommand::Open.encode_into(&mut out);
                out
            }
            AdapterKind::UsbCanA => Settings::new(bitrate).encode().to_vec(),
        }
    }

    /// How many replies the open sequence draws: one per SLCAN line, none
    /// for USB-CAN-A.
    pub fn open_replies(&self) -> usize {
        match self.kind {
            AdapterKind::Slcan => 3,
            AdapterKind::UsbCanA => 0,
        }
    }

    /// The bytes that close the channel: `C\r` for SLCAN, nothing for
    /// USB-CAN-A (it has no close command).
    pub fn close_bytes(&self) -> Vec<u8> {
        match self.kind {
            AdapterKind::Slcan => HostCommand::Close.encode(),
            AdapterKind::UsbCanA => Vec::new(),
        }
    }

    /// The bytes that send `frame`.
    pub fn frame_bytes(&self, frame: &CanFrame) -> Vec<u8> {
        match self.kind {
            AdapterKind::Slcan => HostCommand::Transmit(*frame).encode(),
            AdapterKind::UsbCanA => encode_frame(frame),
        }
    }

    /// Decodes bytes from the adapter, in any chunking.
    pub fn decode(&mut self, bytes: &[u8]) -> Vec<LinkEvent> {
        match self.kind {
            AdapterKind::Slcan => self
                .slcan
                .decode(bytes)
                .into_iter()
                .map(|event| match event {
                    Ok(AdapterEvent::Frame { frame, .. }) => LinkEvent::Frame(frame),
                    Ok(AdapterEvent::Ack | AdapterEvent::TransmitAck { .. }) => LinkEvent::Ack,
                    Ok(AdapterEvent::Error) => LinkEvent::Error,
                    Ok(AdapterEvent::Version { .. } | AdapterEvent::Status(_)) => LinkEvent::Other,
                    Err(g) => LinkEvent::Garbage { bytes: g.bytes },
                })
                .collect(),
            AdapterKind::UsbCanA => self
                .usbcana
                .decode(bytes)
                .into_iter()
                .map(|event| match event {
                    Ok(UsbCanAMessage::Frame(frame)) => LinkEvent::Frame(frame),
                    Ok(UsbCanAMessage::Settings(_) | UsbCanAMessage::Status { .. }) => {
                        LinkEvent::Other
                    }
                    Err(g) => LinkEvent::Garbage { bytes: g.bytes },
                })
                .collect(),
        }
    }
}
