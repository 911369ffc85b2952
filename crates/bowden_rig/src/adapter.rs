//! The host's view of a USB-CAN adapter, whichever protocol it speaks:
//! frames to bytes, bytes to [`LinkEvent`]s, and the open and close
//! sequences. SLCAN and USB-CAN-A are byte streams on a serial line; gs_usb
//! is bulk transfers of whole host frames, set up by control requests
//! ([`gsusb::GsUsbSetup`](crate::gsusb::GsUsbSetup)) before the session
//! opens.

use alloc::vec::Vec;

use crate::bitrate::Bitrate;
use crate::frame::CanFrame;
use crate::gsusb::{CanError, GsUsbEvent, GsUsbHost, HOST_FRAME_LEN};
use crate::slcan::{AdapterEvent, HostCommand, SlcanAdapterDecoder, SlcanBitrate};
use crate::usbcana::{encode_frame, Settings, UsbCanADecoder, UsbCanAMessage};

/// Which protocol the adapter speaks.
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
    /// gs_usb, candleLight's vendor protocol over USB bulk endpoints
    /// (WebUSB in the page): one host frame per bulk transfer.
    GsUsb,
}

/// What the adapter sent, reduced to what a host loop acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkEvent {
    /// A frame from the bus.
    Frame(CanFrame),
    /// The last command succeeded (SLCAN `\r`, `z\r`, `Z\r`), or a frame sent
    /// went out on the bus (a gs_usb echo).
    Ack,
    /// The last command failed (SLCAN BEL).
    Error,
    /// The adapter reported an error on the bus, or lost frames (a gs_usb
    /// CAN error frame or overflow).
    BusError(CanError),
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
    gsusb: GsUsbHost,
}

impl HostAdapter {
    /// A host adapter of `kind`, with empty decoders.
    pub fn new(kind: AdapterKind) -> Self {
        Self {
            kind,
            slcan: SlcanAdapterDecoder::new(),
            usbcana: UsbCanADecoder::new(),
            gsusb: GsUsbHost::new(),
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
            // Its set-up is control requests, done before the session opens.
            AdapterKind::GsUsb => Vec::new(),
        }
    }

    /// How many replies the open sequence draws: one per SLCAN line, none
    /// for USB-CAN-A and gs_usb.
    pub fn open_replies(&self) -> usize {
        match self.kind {
            AdapterKind::Slcan => 3,
            AdapterKind::UsbCanA | AdapterKind::GsUsb => 0,
        }
    }

    /// The bytes that close the channel: `C\r` for SLCAN, nothing for
    /// USB-CAN-A (it has no close command) and gs_usb (its MODE reset is a
    /// control request, [`GsUsbSetup::reset`](crate::gsusb::GsUsbSetup::reset)).
    pub fn close_bytes(&self) -> Vec<u8> {
        match self.kind {
            AdapterKind::Slcan => HostCommand::Close.encode(),
            AdapterKind::UsbCanA | AdapterKind::GsUsb => Vec::new(),
        }
    }

    /// Frames sent and not yet echoed by the adapter: gs_usb's echo ids in
    /// flight; 0 for the serial protocols, which do not echo.
    pub fn tx_in_flight(&self) -> u32 {
        match self.kind {
            AdapterKind::GsUsb => self.gsusb.in_flight(),
            AdapterKind::Slcan | AdapterKind::UsbCanA => 0,
        }
    }

    /// True when the adapter has echoed none of the most frames it may
    /// hold (gs_usb's ten echo ids); never for the serial protocols.
    pub fn tx_full(&self) -> bool {
        self.kind == AdapterKind::GsUsb && self.gsusb.is_full()
    }

    /// The bytes that send `frame` (for gs_usb, a host frame with the next
    /// echo id).
    pub fn frame_bytes(&mut self, frame: &CanFrame) -> Vec<u8> {
        match self.kind {
            AdapterKind::Slcan => HostCommand::Transmit(*frame).encode(),
            AdapterKind::UsbCanA => encode_frame(frame),
            AdapterKind::GsUsb => self.gsusb.encode(frame),
        }
    }

    /// How the output is cut into transfers: `None` for a byte stream (a
    /// serial line takes any chunking), `Some(n)` when each transfer must
    /// be exactly `n` bytes (gs_usb: one host frame per bulk OUT).
    pub fn out_transfer_len(&self) -> Option<usize> {
        match self.kind {
            AdapterKind::Slcan | AdapterKind::UsbCanA => None,
            AdapterKind::GsUsb => Some(HOST_FRAME_LEN),
        }
    }

    /// Decodes bytes from the adapter: in any chunking for a serial
    /// protocol, one bulk IN transfer per call for gs_usb.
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
            AdapterKind::GsUsb => self
                .gsusb
                .decode(bytes)
                .into_iter()
                .map(|event| match event {
                    GsUsbEvent::Frame(frame) => LinkEvent::Frame(frame),
                    GsUsbEvent::Echo { .. } => LinkEvent::Ack,
                    GsUsbEvent::Error(error) => LinkEvent::BusError(error),
                    GsUsbEvent::Garbage(g) => LinkEvent::Garbage { bytes: g.bytes },
                })
                .collect(),
        }
    }
}
