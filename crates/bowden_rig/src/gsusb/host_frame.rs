//! `struct gs_host_frame` with `classic_can`: one CAN frame on a bulk
//! endpoint, either way, and the CAN error frames a device reports.

use alloc::vec::Vec;
use core::fmt;

use super::error::GsUsbFrameError;
use super::{
    CAN_EFF_FLAG, CAN_ERR_DLC, CAN_ERR_FLAG, CAN_RTR_FLAG, ECHO_ID_RX, FLAG_FD, FLAG_OVERFLOW,
    HOST_FRAME_LEN, HOST_FRAME_TS_LEN,
};
use crate::frame::{CanFrame, Id};

/// `gs_host_frame`: `u32 echo_id; __le32 can_id; u8 can_dlc, channel,
/// flags, reserved;` then `classic_can { u8 data[8]; }` (20 bytes), or
/// `classic_can_ts` with `__le32 timestamp_us` after the data (24).
///
/// ```
/// use bowden_rig::gsusb::HostFrame;
/// // A frame from the bus: echo_id 0xFFFFFFFF, can_id 0x181, DLC 8.
/// let bytes = [0xFF, 0xFF, 0xFF, 0xFF, 0x81, 0x01, 0, 0, 8, 0, 0, 0, 0x9C, 0x1E, 0, 0, 0, 0, 0, 0];
/// let hf = HostFrame::decode(&bytes).unwrap();
/// assert_eq!(hf.to_frame().unwrap().to_string(), "181#9C1E000000000000");
/// assert_eq!(hf.encode(), bytes);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HostFrame {
    /// The host's id for a frame it sent (echoed back once on the bus), or
    /// [`ECHO_ID_RX`] for a frame received from the bus. Host byte order
    /// in the kernel (`u32`); little-endian on every host it runs on.
    pub echo_id: u32,
    /// The identifier with linux/can.h's `CAN_EFF_FLAG`, `CAN_RTR_FLAG`
    /// and `CAN_ERR_FLAG` in its top bits.
    pub can_id: u32,
    /// The DLC, 0–8.
    pub can_dlc: u8,
    /// The CAN channel, 0 for a one-channel adapter.
    pub channel: u8,
    /// `GS_CAN_FLAG_*`: overflow, FD, BRS, ESI.
    pub flags: u8,
    /// Zero.
    pub reserved: u8,
    /// The data, padded with zeros.
    pub data: [u8; 8],
    /// `classic_can_ts.timestamp_us`, when the frame carries one.
    pub timestamp_us: Option<u32>,
}

impl HostFrame {
    /// The host frame that sends `frame` on channel 0 with `echo_id`.
    pub fn transmit(frame: &CanFrame, echo_id: u32) -> Self {
        let mut can_id = frame.id().as_raw();
        if frame.is_extended() {
            can_id |= CAN_EFF_FLAG;
        }
        if frame.is_remote() {
            can_id |= CAN_RTR_FLAG;
        }
        let mut data = [0u8; 8];
        for (d, s) in data.iter_mut().zip(frame.data()) {
            *d = *s;
        }
        Self {
            echo_id,
            can_id,
            can_dlc: frame.dlc() as u8,
            channel: 0,
            flags: 0,
            reserved: 0,
            data,
            timestamp_us: None,
        }
    }

    /// The host frame a device sends for `frame`, received from the bus.
    pub fn received(frame: &CanFrame) -> Self {
        Self::transmit(frame, ECHO_ID_RX)
    }

    /// The error frame a device sends for `error`.
    pub fn error(error: &CanError) -> Self {
        let mut data = [0u8; 8];
        data[1] = error.controller;
        data[2] = error.protocol;
        data[6] = error.tx_errors;
        data[7] = error.rx_errors;
        Self {
            echo_id: ECHO_ID_RX,
            can_id: CAN_ERR_FLAG | error.class,
            can_dlc: CAN_ERR_DLC,
            channel: 0,
            flags: 0,
            reserved: 0,
            data,
            timestamp_us: None,
        }
    }

    /// Its bytes: 20, or 24 with a timestamp.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(HOST_FRAME_TS_LEN);
        out.extend_from_slice(&self.echo_id.to_le_bytes());
        out.extend_from_slice(&self.can_id.to_le_bytes());
        out.extend_from_slice(&[self.can_dlc, self.channel, self.flags, self.reserved]);
        out.extend_from_slice(&self.data);
        if let Some(ts) = self.timestamp_us {
            out.extend_from_slice(&ts.to_le_bytes());
        }
        out
    }

    /// Reads a host frame of 20 bytes, or 24 with a timestamp (more bytes
    /// are ignored past the 24th).
    pub fn decode(bytes: &[u8]) -> Result<Self, GsUsbFrameError> {
        let Some(head) = bytes.get(..HOST_FRAME_LEN) else {
            return Err(GsUsbFrameError::Short(bytes.len()));
        };
        let word = |i: usize| {
            let mut w = [0u8; 4];
            if let Some(s) = head.get(i..i + 4) {
                w.copy_from_slice(s);
            }
            u32::from_le_bytes(w)
        };
        let mut data = [0u8; 8];
        if let Some(d) = head.get(12..20) {
            data.copy_from_slice(d);
        }
        let timestamp_us = bytes.get(HOST_FRAME_LEN..HOST_FRAME_TS_LEN).map(|t| {
            let mut w = [0u8; 4];
            w.copy_from_slice(t);
            u32::from_le_bytes(w)
        });
        Ok(Self {
            echo_id: word(0),
            can_id: word(4),
            can_dlc: head.get(8).copied().unwrap_or(0),
            channel: head.get(9).copied().unwrap_or(0),
            flags: head.get(10).copied().unwrap_or(0),
            reserved: head.get(11).copied().unwrap_or(0),
            data,
            timestamp_us,
        })
    }

    /// True for a frame the device received from the bus (not an echo).
    pub fn is_received(&self) -> bool {
        self.echo_id == ECHO_ID_RX
    }

    /// True when the device lost frames before this one
    /// (`GS_CAN_FLAG_OVERFLOW`).
    pub fn overflowed(&self) -> bool {
        self.flags & FLAG_OVERFLOW != 0
    }

    /// The CAN error this frame reports, if it is an error frame
    /// (`CAN_ERR_FLAG` in `can_id`).
    pub fn can_error(&self) -> Option<CanError> {
        if self.can_id & CAN_ERR_FLAG == 0 {
            return None;
        }
        Some(CanError {
            class: self.can_id & CanError::CLASS_MASK,
            controller: self.data[1],
            protocol: self.data[2],
            tx_errors: self.data[6],
            rx_errors: self.data[7],
        })
    }

    /// The CAN frame it carries (not for an error frame).
    pub fn to_frame(&self) -> Result<CanFrame, GsUsbFrameError> {
        if self.flags & FLAG_FD != 0 {
            return Err(GsUsbFrameError::Fd);
        }
        let extended = self.can_id & CAN_EFF_FLAG != 0;
        let raw = self.can_id & if extended { 0x1FFF_FFFF } else { 0x7FF };
        let above = self.can_id & !(CAN_EFF_FLAG | CAN_RTR_FLAG) & !raw;
        if above != 0 {
            return Err(GsUsbFrameError::IdOutOfRange(self.can_id));
        }
        let Some(id) = Id::new(raw, extended) else {
            return Err(GsUsbFrameError::IdOutOfRange(self.can_id));
        };
        let dlc = usize::from(self.can_dlc);
        let frame = if self.can_id & CAN_RTR_FLAG != 0 {
            CanFrame::new_remote(id, dlc)
        } else {
            self.data.get(..dlc).and_then(|d| CanFrame::new(id, d))
        };
        frame.ok_or(GsUsbFrameError::BadDlc(self.can_dlc))
    }
}

/// A CAN error frame's content (linux/can/error.h): its classes and the
/// controller's state, or a receive overflow. The driver turns
/// `GS_CAN_FLAG_OVERFLOW` into exactly such a frame (`CAN_ERR_CRTL`,
/// `CAN_ERR_CRTL_RX_OVERFLOW`), and so does [`GsUsbHost`](super::GsUsbHost).
///
/// ```
/// use bowden_rig::gsusb::CanError;
/// let e = CanError { class: CanError::ACK | CanError::PROT | CanError::BUSERROR, ..CanError::default() };
/// assert!(e.is_fault());
/// assert!(e.to_string().contains("no acknowledgement"));
/// assert!(!CanError { class: CanError::CRTL, controller: CanError::CRTL_ACTIVE, ..CanError::default() }.is_fault());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct CanError {
    /// `CAN_ERR_*` class bits of `can_id`.
    pub class: u32,
    /// `data[1]`: `CAN_ERR_CRTL_*`, the controller's state.
    pub controller: u8,
    /// `data[2]`: `CAN_ERR_PROT_*`, the kind of protocol violation.
    pub protocol: u8,
    /// `data[6]`: the transmit error counter (with `CAN_ERR_CNT`).
    pub tx_errors: u8,
    /// `data[7]`: the receive error counter.
    pub rx_errors: u8,
}

impl CanError {
    /// The class bits of an error frame's `can_id` (`CAN_ERR_MASK`).
    pub const CLASS_MASK: u32 = 0x1FFF_FFFF;
    /// `CAN_ERR_TX_TIMEOUT`.
    pub const TX_TIMEOUT: u32 = 0x001;
    /// `CAN_ERR_LOSTARB`.
    pub const LOSTARB: u32 = 0x002;
    /// `CAN_ERR_CRTL`: see `controller`.
    pub const CRTL: u32 = 0x004;
    /// `CAN_ERR_PROT`: see `protocol`.
    pub const PROT: u32 = 0x008;
    /// `CAN_ERR_TRX`: the transceiver.
    pub const TRX: u32 = 0x010;
    /// `CAN_ERR_ACK`: nobody acknowledged a frame sent.
    pub const ACK: u32 = 0x020;
    /// `CAN_ERR_BUSOFF`.
    pub const BUSOFF: u32 = 0x040;
    /// `CAN_ERR_BUSERROR`.
    pub const BUSERROR: u32 = 0x080;
    /// `CAN_ERR_RESTARTED`: back on the bus after bus-off.
    pub const RESTARTED: u32 = 0x100;
    /// `CAN_ERR_CNT`: `data[6..8]` hold the error counters.
    pub const CNT: u32 = 0x200;
    /// `CAN_ERR_CRTL_RX_OVERFLOW`.
    pub const CRTL_RX_OVERFLOW: u8 = 0x01;
    /// `CAN_ERR_CRTL_TX_OVERFLOW`.
    pub const CRTL_TX_OVERFLOW: u8 = 0x02;
    /// `CAN_ERR_CRTL_RX_WARNING`.
    pub const CRTL_RX_WARNING: u8 = 0x04;
    /// `CAN_ERR_CRTL_TX_WARNING`.
    pub const CRTL_TX_WARNING: u8 = 0x08;
    /// `CAN_ERR_CRTL_RX_PASSIVE`.
    pub const CRTL_RX_PASSIVE: u8 = 0x10;
    /// `CAN_ERR_CRTL_TX_PASSIVE`.
    pub const CRTL_TX_PASSIVE: u8 = 0x20;
    /// `CAN_ERR_CRTL_ACTIVE`: back to error-active.
    pub const CRTL_ACTIVE: u8 = 0x40;

    /// The receive overflow of `GS_CAN_FLAG_OVERFLOW`.
    pub const RX_OVERFLOW: Self = Self {
        class: Self::CRTL,
        controller: Self::CRTL_RX_OVERFLOW,
        protocol: 0,
        tx_errors: 0,
        rx_errors: 0,
    };

    /// False only for news that the bus is well again (back to
    /// error-active, restarted); every other error frame means frames were
    /// lost or are not getting through.
    pub fn is_fault(&self) -> bool {
        let recovery = Self::RESTARTED | Self::CNT;
        let only_active =
            self.class & !(Self::CRTL | recovery) == 0 && self.controller & !Self::CRTL_ACTIVE == 0;
        !only_active
    }
}

impl fmt::Display for CanError {
    /// The classes in words, then what to check.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let classes = [
            (Self::ACK, "no acknowledgement"),
            (Self::BUSOFF, "bus off"),
            (Self::BUSERROR, "bus error"),
            (Self::PROT, "protocol violation"),
            (Self::TRX, "transceiver fault"),
            (Self::LOSTARB, "lost arbitration"),
            (Self::TX_TIMEOUT, "transmit timeout"),
            (Self::RESTARTED, "restarted"),
        ];
        let controller = [
            (Self::CRTL_RX_OVERFLOW, "receive overflow: frames were lost"),
            (Self::CRTL_TX_OVERFLOW, "transmit overflow"),
            (Self::CRTL_RX_WARNING, "receive error warning"),
            (Self::CRTL_TX_WARNING, "transmit error warning"),
            (Self::CRTL_RX_PASSIVE, "receive error passive"),
            (Self::CRTL_TX_PASSIVE, "transmit error passive"),
            (Self::CRTL_ACTIVE, "error active again"),
        ];
        let mut first = true;
        let mut word = |f: &mut fmt::Formatter<'_>, w: &str| {
            let sep = if first { "" } else { ", " };
            first = false;
            write!(f, "{sep}{w}")
        };
        for (bit, name) in classes {
            if self.class & bit != 0 {
                word(f, name)?;
            }
        }
        if self.class & Self::CRTL != 0 {
            for (bit, name) in controller {
                if self.controller & bit != 0 {
                    word(f, name)?;
                }
            }
        }
        if first {
            write!(f, "error class 0x{:X}", self.class)?;
        }
        if self.class & Self::CNT != 0 {
            write!(
                f,
                " (error counters: tx {}, rx {})",
                self.tx_errors, self.rx_errors
            )?;
        }
        if self.class & (Self::ACK | Self::BUSOFF | Self::BUSERROR | Self::PROT) != 0 {
            f.write_str("; check that the motor is powered and on the bus, the bitrate (1 Mbit/s for LK), CAN-H/CAN-L and the 120 Ω terminations")?;
        }
        Ok(())
    }
}
