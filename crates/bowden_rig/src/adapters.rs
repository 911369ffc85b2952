//! The USB-CAN adapters Bowden Lab knows: each one's name, protocol, link
//! (a serial line or USB itself), serial line settings, USB ids and setup
//! notes. `bowden drive` opens its port with these settings, and the page's
//! worker opens Web Serial (or WebUSB) with the same ones (through wasm),
//! and shows the same notes: no host restates them.
//!
//! | adapter | protocol | link | why |
//! |---|---|---|---|
//! | slcan | SLCAN | serial, 115 200 baud, 8N1 | CANable is USB CDC-ACM: the firmware ignores the line coding, any rate works (it reports 115 200) |
//! | usbcana | USB-CAN-A | serial, 2 000 000 baud, 8N2 | the CH340's UART runs at 2 Mbaud; `canusb.c`, the Linux tool for this adapter, opens it with two stop bits |
//! | gsusb | gs_usb | USB (WebUSB) | candleLight firmware is a vendor-class USB device, not a serial port; its ids are the kernel's `gs_usb_table` |
//!
//! Two stop bits for USB-CAN-A, although python-can's `seeedstudio`
//! interface opens it 8N1 and is reported to work: a UART receiver checks
//! only the first stop bit, so 8N2 from the host is accepted by an adapter
//! expecting either, while 8N1 would not suit one that insisted on two. The
//! cost is one bit in eleven. `bowden drive --stop-bits 1` is there in case
//! an adapter disagrees (no real one has been tried).

use core::fmt;

use crate::adapter::AdapterKind;

/// Parity of a serial line (Web Serial's `parity` names, serialised).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Parity {
    /// No parity bit.
    None,
    /// Even parity.
    Even,
    /// Odd parity.
    Odd,
}

/// Flow control of a serial line (Web Serial's `flowControl` names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum FlowControl {
    /// None.
    None,
    /// RTS/CTS.
    Hardware,
}

/// How the host opens an adapter's serial port. Serialised, the fields are
/// Web Serial's `SerialOptions`, so the page hands them to `port.open()`
/// as they are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "camelCase"))]
pub struct SerialSettings {
    /// Baud rate.
    pub baud_rate: u32,
    /// Data bits, 7 or 8.
    pub data_bits: u8,
    /// Stop bits, 1 or 2.
    pub stop_bits: u8,
    /// Parity.
    pub parity: Parity,
    /// Flow control.
    pub flow_control: FlowControl,
    /// The host's read buffer, bytes: room for about 10 ms of replies at
    /// 200 Hz many times over (Web Serial's default is 255).
    pub buffer_size: u32,
}

impl SerialSettings {
    /// The usual line, 8N1 with no flow control, at `baud_rate`.
    pub const fn eight_n_one(baud_rate: u32) -> Self {
        Self {
            baud_rate,
            data_bits: 8,
            stop_bits: 1,
            parity: Parity::None,
            flow_control: FlowControl::None,
            buffer_size: 4096,
        }
    }
}

impl fmt::Display for SerialSettings {
    /// `115200 baud 8N1`, and `, RTS/CTS` with hardware flow control.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parity = match self.parity {
            Parity::None => 'N',
            Parity::Even => 'E',
            Parity::Odd => 'O',
        };
        write!(
            f,
            "{} baud {}{parity}{}",
            self.baud_rate, self.data_bits, self.stop_bits
        )?;
        if self.flow_control == FlowControl::Hardware {
            f.write_str(", RTS/CTS")?;
        }
        Ok(())
    }
}

/// A USB vendor and product id pair: what the page's port chooser filters
/// on (Web Serial's `SerialPortFilter` names, serialised).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "camelCase"))]
pub struct UsbId {
    /// The vendor id.
    pub usb_vendor_id: u16,
    /// The product id.
    pub usb_product_id: u16,
}

/// How the host reaches an adapter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum AdapterLink {
    /// A serial port (Web Serial, a tty, a COM port).
    Serial,
    /// USB transfers to the device itself (WebUSB, a USB library).
    Usb,
}

/// One adapter of [`ADAPTERS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Adapter {
    /// Its name: `bowden drive --adapter`, the page's adapter choice and the
    /// rig table's `adapter` setting.
    pub name: &'static str,
    /// A human label.
    pub label: &'static str,
    /// The protocol it speaks.
    pub protocol: AdapterKind,
    /// Whether it is a serial port or a USB device.
    pub link: AdapterLink,
    /// How its serial port is opened; `None` for a USB-only adapter.
    pub serial: Option<SerialSettings>,
    /// The USB ids it is known by (research note hardware.md, §2; for
    /// gs_usb, the kernel's `gs_usb_table`).
    pub usb_ids: &'static [UsbId],
    /// What to set up on each system before it works, a paragraph each;
    /// text in backticks is a command or a file to type as it stands.
    pub setup_help: &'static [&'static str],
}

impl Adapter {
    /// The adapter called `name`, if there is one.
    ///
    /// ```
    /// use bowden_rig::{Adapter, AdapterKind};
    /// let a = Adapter::find("usbcana").unwrap();
    /// assert_eq!(a.protocol, AdapterKind::UsbCanA);
    /// let serial = a.serial.unwrap();
    /// assert_eq!((serial.baud_rate, serial.stop_bits), (2_000_000, 2));
    /// assert!(Adapter::find("gsusb").unwrap().serial.is_none());
    /// assert!(Adapter::find("gs_usb").is_none());
    /// ```
    pub fn find(name: &str) -> Option<&'static Adapter> {
        ADAPTERS.iter().find(|a| a.name == name)
    }

    /// The first adapter that speaks `protocol`.
    pub fn of(protocol: AdapterKind) -> &'static Adapter {
        ADAPTERS
            .iter()
            .find(|a| a.protocol == protocol)
            .unwrap_or(&ADAPTERS[0])
    }
}

/// Every adapter, the default first.
pub const ADAPTERS: &[Adapter] = &[
    Adapter {
        name: "slcan",
        label: "SLCAN: CANable and friends",
        protocol: AdapterKind::Slcan,
        link: AdapterLink::Serial,
        serial: Some(SerialSettings::eight_n_one(115_200)),
        usb_ids: &[
            // CANable 1.0 and 2.0 slcan firmware.
            UsbId {
                usb_vendor_id: 0xad50,
                usb_product_id: 0x60c4,
            },
            UsbId {
                usb_vendor_id: 0x16d0,
                usb_product_id: 0x117e,
            },
        ],
        setup_help: SERIAL_HELP,
    },
    Adapter {
        name: "usbcana",
        label: "USB-CAN-A (CH340)",
        protocol: AdapterKind::UsbCanA,
        link: AdapterLink::Serial,
        serial: Some(SerialSettings {
            stop_bits: 2,
            ..SerialSettings::eight_n_one(2_000_000)
        }),
        usb_ids: &[UsbId {
            usb_vendor_id: 0x1a86,
            usb_product_id: 0x7523,
        }],
        setup_help: SERIAL_HELP,
    },
    Adapter {
        name: "gsusb",
        label: "candleLight (WebUSB)",
        protocol: AdapterKind::GsUsb,
        link: AdapterLink::Usb,
        serial: None,
        usb_ids: &GS_USB_IDS,
        setup_help: &[
            "candleLight (gs_usb firmware) is a USB device, not a serial port: the page reaches it through WebUSB (Chrome, Edge or Opera on the desktop). No real candleLight adapter has been tried with Bowden Lab yet: the gs_usb path is tested against an emulated device only.",
            "Linux: the kernel's gs_usb driver claims the adapter as a SocketCAN interface, and a browser cannot take it back. Unbind it for this session with `for d in /sys/bus/usb/drivers/gs_usb/*:*; do echo -n \"${d##*/}\" | sudo tee /sys/bus/usb/drivers/gs_usb/unbind; done`, or for good with `echo 'blacklist gs_usb' | sudo tee /etc/modprobe.d/bowden-no-gs_usb.conf` (that also gives up can0). The browser needs access to the device too: a udev rule such as `SUBSYSTEM==\"usb\", ATTR{idVendor}==\"1d50\", ATTR{idProduct}==\"606f\", TAG+=\"uaccess\"` in `/etc/udev/rules.d/70-candlelight.rules`, then `sudo udevadm control --reload` and plug it in again.",
            "Windows: the firmware's WCID descriptors make Windows bind WinUSB by itself; no driver to install. Close other CAN programs that hold the adapter.",
            "macOS: there is no driver for it, so nothing holds it; WebUSB opens it as it is.",
        ],
    },
];

/// The setup notes of the serial adapters.
const SERIAL_HELP: &[&str] = &[
    "Linux: your user must be in the group that owns the port (usually `dialout`; log in again after adding it). ModemManager may probe a new `ttyACM` for a few seconds: wait before connecting, or tell it to ignore the device.",
];

/// The kernel's `gs_usb_table` (drivers/net/can/usb/gs_usb.c), as filters.
const GS_USB_IDS: [UsbId; crate::gsusb::USB_IDS.len()] = {
    let mut out = [UsbId {
        usb_vendor_id: 0,
        usb_product_id: 0,
    }; crate::gsusb::USB_IDS.len()];
    let mut i = 0;
    while i < out.len() {
        out[i] = UsbId {
            usb_vendor_id: crate::gsusb::USB_IDS[i].0,
            usb_product_id: crate::gsusb::USB_IDS[i].1,
        };
        i += 1;
    }
    out
};
