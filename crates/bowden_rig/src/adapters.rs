//! The USB-CAN adapters Bowden Lab knows: each one's name, protocol, serial
//! line settings and USB ids. `bowden drive` opens its port with these
//! settings, and the page's worker opens Web Serial with the same ones
//! (through wasm): no host restates them.
//!
//! | adapter | protocol | line | why |
//! |---|---|---|---|
//! | slcan | SLCAN | 115 200 baud, 8N1 | CANable is USB CDC-ACM: the firmware ignores the line coding, any rate works (it reports 115 200) |
//! | usbcana | USB-CAN-A | 2 000 000 baud, 8N2 | the CH340's UART runs at 2 Mbaud; `canusb.c`, the Linux tool for this adapter, opens it with two stop bits |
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
    /// How its serial port is opened.
    pub serial: SerialSettings,
    /// The USB ids it is known by (research note hardware.md, §2).
    pub usb_ids: &'static [UsbId],
}

impl Adapter {
    /// The adapter called `name`, if there is one.
    ///
    /// ```
    /// use bowden_rig::{Adapter, AdapterKind};
    /// let a = Adapter::find("usbcana").unwrap();
    /// assert_eq!(a.protocol, AdapterKind::UsbCanA);
    /// assert_eq!((a.serial.baud_rate, a.serial.stop_bits), (2_000_000, 2));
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
        serial: SerialSettings::eight_n_one(115_200),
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
    },
    Adapter {
        name: "usbcana",
        label: "USB-CAN-A (CH340)",
        protocol: AdapterKind::UsbCanA,
        serial: SerialSettings {
            stop_bits: 2,
            ..SerialSettings::eight_n_one(2_000_000)
        },
        usb_ids: &[UsbId {
            usb_vendor_id: 0x1a86,
            usb_product_id: 0x7523,
        }],
    },
];
