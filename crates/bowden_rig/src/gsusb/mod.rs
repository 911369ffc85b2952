//! gs_usb, the protocol of candleLight adapters (and of the original
//! Geschwister Schneider USB/CAN): vendor control requests to set the
//! adapter up, then CAN frames in fixed-size host frames over two bulk
//! endpoints. It is not a serial line: Web Serial cannot open it, WebUSB
//! (or a USB library) can.
//!
//! The protocol is defined by the Linux driver,
//! `drivers/net/can/usb/gs_usb.c`; every byte layout here is that file's,
//! named after its structs, little-endian as the candleLight firmware sends
//! it:
//!
//! | struct | bytes | request | direction |
//! |---|---|---|---|
//! | `gs_host_config` | 4: `byte_order` = 0x0000beef | HOST_FORMAT (0) | out, value 1, index = interface |
//! | `gs_device_config` | 12: 3 reserved, `icount`, `sw_version`, `hw_version` | DEVICE_CONFIG (5) | in, value 1, index = interface |
//! | `gs_device_bt_const` | 40: `feature`, `fclk_can`, tseg1/tseg2 min/max, `sjw_max`, brp min/max/inc | BT_CONST (4) | in, value = channel |
//! | `gs_device_bittiming` | 20: `prop_seg`, `phase_seg1`, `phase_seg2`, `sjw`, `brp` | BITTIMING (1) | out, value = channel |
//! | `gs_device_mode` | 8: `mode` (RESET 0, START 1), `flags` | MODE (2) | out, value = channel |
//! | `gs_host_frame` + `classic_can` | 20: `echo_id`, `can_id`, `can_dlc`, `channel`, `flags`, `reserved`, `data[8]` | bulk | both |
//!
//! Every control request is `USB_TYPE_VENDOR | USB_RECIP_INTERFACE`.
//!
//! - [`GsUsbSetup`] is the host's set-up, a plan of control transfers that
//!   the caller executes one at a time: it reads the device's answers, and
//!   computes the bit timing ([`BitTiming::calculate`], the kernel's
//!   `can_calc_bittiming`) from the device's own clock and limits.
//! - [`GsUsbHost`] is the bulk stream: frames out as host frames with echo
//!   ids, host frames in as [`GsUsbEvent`]s (a frame from the bus, the echo
//!   of one we sent, a CAN error frame, an overflow).
//!
//! Each bulk OUT transfer carries one host frame, as the kernel sends them
//! (one URB per frame); each bulk IN transfer carries whole host frames, so
//! [`GsUsbHost::decode`] takes one transfer per call.
//!
//! ```
//! use bowden_rig::gsusb::{GsUsbEvent, GsUsbHost, HostFrame};
//! use bowden_rig::{CanFrame, StandardId};
//! let frame = CanFrame::new(StandardId::new(0x141).unwrap(), &[0x80, 0, 0, 0, 0, 0, 0, 0]).unwrap();
//! let mut host = GsUsbHost::new();
//! let out = host.encode(&frame);
//! // gs_host_frame: echo_id 0, can_id 0x141, can_dlc 8, channel 0, flags 0, reserved 0, data.
//! assert_eq!(out, [0, 0, 0, 0, 0x41, 0x01, 0, 0, 8, 0, 0, 0, 0x80, 0, 0, 0, 0, 0, 0, 0]);
//! // The device echoes it once it is on the bus.
//! assert_eq!(host.decode(&out), [GsUsbEvent::Echo { echo_id: 0 }]);
//! // A reply from the bus comes with echo_id 0xFFFFFFFF.
//! let rx = HostFrame::received(&frame).encode();
//! assert_eq!(host.decode(&rx), [GsUsbEvent::Frame(frame)]);
//! ```
//!
//! Sources: `drivers/net/can/usb/gs_usb.c` (the structs, the requests, the
//! device table), `drivers/net/can/dev` (`can_calc_bittiming`),
//! `include/uapi/linux/can.h` and `can/error.h` (the id flags and the
//! error classes); candleLight_fw `src/can/bxcan.c` (its BT_CONST: 48 MHz,
//! tseg1 1–16, tseg2 1–8, sjw 4, brp 1–1024).

mod bittiming;
mod control;
mod error;
mod host;
mod host_frame;
mod setup;

pub use bittiming::{BitTiming, SAMPLE_POINT_PERMILLE};
pub use control::{
    BtConst, ControlTransfer, DeviceBittiming, DeviceConfig, DeviceMode, Direction, HostConfig,
    Request,
};
pub use error::{GsUsbError, GsUsbFrameError};
pub use host::{GsUsbEvent, GsUsbHost};
pub use host_frame::{CanError, HostFrame};
pub use setup::{
    ControlOutcome, Endpoint, EndpointKind, GsUsbInterface, GsUsbSetup, UsbInterface, MAX_CHANNELS,
    VENDOR_CLASS,
};

/// `gs_host_config.byte_order`: the host announces little-endian.
pub const BYTE_ORDER: u32 = 0x0000_beef;

/// `gs_host_frame.echo_id` of a frame received from the bus (the driver's
/// `hf->echo_id == -1`).
pub const ECHO_ID_RX: u32 = 0xFFFF_FFFF;

/// How many frames the host keeps in flight, awaiting their echo: the
/// kernel's `GS_MAX_TX_URBS`. Echo ids are 0 to this, exclusive.
pub const MAX_TX_IN_FLIGHT: u32 = 10;

/// `sizeof(gs_host_frame)` with `classic_can`: what every bulk OUT transfer
/// carries, and an IN frame without a timestamp.
pub const HOST_FRAME_LEN: usize = 20;

/// With `classic_can_ts` (a hardware timestamp, `timestamp_us`), when the
/// device was started with [`MODE_HW_TIMESTAMP`].
pub const HOST_FRAME_TS_LEN: usize = 24;

/// The length the host asks for in each bulk IN transfer: a full-speed
/// packet, room for any classic host frame.
pub const IN_TRANSFER_LEN: usize = 64;

/// The timeout of each control transfer, ms: the kernel's `1000` in every
/// `usb_control_msg_send`/`_recv` of gs_usb.c.
pub const CONTROL_TIMEOUT_MS: u32 = 1000;

/// The bound of each bulk OUT transfer, ms. At 200 Hz a frame that takes
/// this long is not getting out; the motor's own input timeout (50 ms) is
/// shorter, and the session's watchdog (15 ms) shorter still. (candleLightJS
/// used 500 ms because a WebUSB transfer could not be cancelled: an OUT
/// that never completes is a fault here, and no transfer is cancelled.)
pub const BULK_OUT_TIMEOUT_MS: u32 = 100;

/// `GS_CAN_FLAG_OVERFLOW`: the device lost received frames.
pub const FLAG_OVERFLOW: u8 = 1 << 0;
/// `GS_CAN_FLAG_FD`: a CAN FD frame (not used here).
pub const FLAG_FD: u8 = 1 << 1;

/// `GS_CAN_MODE_RESET`: stop the channel.
pub const MODE_RESET: u32 = 0;
/// `GS_CAN_MODE_START`: start the channel.
pub const MODE_START: u32 = 1;
/// `GS_CAN_MODE_HW_TIMESTAMP` in `gs_device_mode.flags`.
pub const MODE_HW_TIMESTAMP: u32 = 1 << 4;

/// `CAN_EFF_FLAG` of `can_id` (linux/can.h): an extended identifier.
pub const CAN_EFF_FLAG: u32 = 0x8000_0000;
/// `CAN_RTR_FLAG`: a remote frame.
pub const CAN_RTR_FLAG: u32 = 0x4000_0000;
/// `CAN_ERR_FLAG`: an error frame; the low bits are its classes.
pub const CAN_ERR_FLAG: u32 = 0x2000_0000;
/// `CAN_ERR_DLC`: the DLC of an error frame.
pub const CAN_ERR_DLC: u8 = 8;

/// The USB ids of the kernel's `gs_usb_table`: (vendor, product, what).
pub const USB_IDS: [(u16, u16, &str); 5] = [
    (
        0x1d50,
        0x606f,
        "Geschwister Schneider USB/CAN, candleLight firmware",
    ),
    (0x1209, 0x2323, "candleLight"),
    (0x1cd2, 0x606f, "CES CANext FD"),
    (0x16d0, 0x10b8, "ABE CANdebugger FD"),
    (0x16d0, 0x0f30, "Xylanta SAINT3"),
];
