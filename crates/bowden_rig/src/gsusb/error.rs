//! What goes wrong with a gs_usb device: at set-up (a clear message, the
//! session never starts) and in the bulk stream (bytes skipped).

use core::fmt;

use super::control::Request;
use crate::bitrate::Bitrate;
use crate::error::ErrorKind;

/// Why a device could not be set up. Each message says what to do.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GsUsbError {
    /// No interface of vendor class (0xFF): not a gs_usb device.
    NotGsUsb {
        /// The interface classes found.
        classes: alloc::vec::Vec<u8>,
    },
    /// The vendor interface lacks a bulk IN or a bulk OUT endpoint.
    TooFewEndpoints {
        /// The interface.
        interface: u8,
        /// How many bulk endpoints it has.
        bulk: usize,
    },
    /// The operating system would not let the host claim the interface.
    ClaimRefused {
        /// What the browser or the USB library said.
        detail: alloc::string::String,
    },
    /// A control request stalled or failed.
    Refused {
        /// Which.
        request: Request,
        /// `stall`, `babble`, `timeout` or the library's words.
        status: alloc::string::String,
    },
    /// A control request got fewer bytes than its struct.
    ShortReply {
        /// Which.
        request: Request,
        /// `sizeof` the struct.
        expected: usize,
        /// What came.
        got: usize,
    },
    /// `gs_device_config.icount` says the device has more channels than
    /// the kernel's `GS_MAX_INTF` (3): not a device this host understands.
    TooManyChannels {
        /// icount + 1.
        channels: u32,
    },
    /// The device's clock cannot make the bitrate within 0.5 %.
    BitrateUnreachable {
        /// The bitrate asked for.
        bitrate: Bitrate,
        /// The device's CAN clock, Hz.
        fclk_hz: u32,
    },
    /// BT_CONST's limits are empty or absurd (a zero clock or step, a
    /// minimum above its maximum).
    BadLimits,
    /// The set-up was asked for a step after it ended.
    Finished,
}

impl fmt::Display for GsUsbError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotGsUsb { classes } => write!(
                f,
                "this USB device is not a gs_usb (candleLight) adapter: it has no vendor-class interface (interface classes {classes:02X?}); choose the adapter that matches it"
            ),
            Self::TooFewEndpoints { interface, bulk } => write!(
                f,
                "interface {interface} of this device has {bulk} bulk endpoint{} where gs_usb needs one IN and one OUT: not a candleLight adapter, or a firmware this page does not know",
                if *bulk == 1 { "" } else { "s" }
            ),
            Self::ClaimRefused { detail } => write!(
                f,
                "the operating system would not let this page claim the adapter ({detail}). On Linux the kernel's gs_usb driver holds it: unbind it (docs/HARDWARE.md gives the command and a udev rule), then connect again. On Windows close any other program that uses the adapter"
            ),
            Self::Refused { request, status } => write!(
                f,
                "the adapter refused the gs_usb request {} ({status}): not a gs_usb device, or its firmware is in a bad state; unplug it and plug it in again",
                request.name()
            ),
            Self::ShortReply {
                request,
                expected,
                got,
            } => write!(
                f,
                "the adapter answered {} with {got} bytes where gs_usb has {expected}: not a gs_usb device",
                request.name()
            ),
            Self::TooManyChannels { channels } => write!(
                f,
                "the adapter reports {channels} CAN channels, more than gs_usb's 3: not a device this page understands"
            ),
            Self::BitrateUnreachable { bitrate, fclk_hz } => write!(
                f,
                "the adapter's {:.3} MHz CAN clock cannot make {bitrate} within 0.5 % with its bit-timing limits",
                f64::from(*fclk_hz) / 1e6
            ),
            Self::BadLimits => f.write_str(
                "the adapter's bit-timing limits (BT_CONST) are empty or zero: not a gs_usb device, or a broken firmware",
            ),
            Self::Finished => f.write_str("the gs_usb set-up has already finished"),
        }
    }
}

impl core::error::Error for GsUsbError {}

/// Why bytes of a bulk IN transfer were skipped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GsUsbFrameError {
    /// A transfer, or its tail, shorter than a host frame.
    Short(usize),
    /// A DLC beyond 8.
    BadDlc(u8),
    /// An identifier beyond its width.
    IdOutOfRange(u32),
    /// A CAN FD frame: this host asked for classic CAN.
    Fd,
    /// The echo of an id the host has not sent (the kernel: "Unexpected
    /// unused echo id").
    UnknownEcho(u32),
}

impl GsUsbFrameError {
    /// The broad class of the problem.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Self::Short(_) | Self::BadDlc(_) => ErrorKind::Length,
            Self::IdOutOfRange(_) => ErrorKind::Value,
            Self::Fd | Self::UnknownEcho(_) => ErrorKind::Unsupported,
        }
    }
}

impl fmt::Display for GsUsbFrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Short(n) => write!(f, "{n} bytes are less than a gs_host_frame"),
            Self::BadDlc(d) => write!(f, "DLC {d} is more than 8"),
            Self::IdOutOfRange(id) => write!(f, "identifier 0x{id:X} is out of range"),
            Self::Fd => f.write_str("a CAN FD frame on a classic channel"),
            Self::UnknownEcho(id) => write!(f, "the echo of id {id}, which was not sent"),
        }
    }
}
