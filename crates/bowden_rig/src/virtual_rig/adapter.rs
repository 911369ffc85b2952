//! The emulated USB-CAN adapter: host bytes in, bus frames and host bytes
//! out, answering as the real adapter would.

use alloc::vec::Vec;

use super::gsusb::EmulatedGsUsb;
use super::SlcanFlavor;
use crate::adapter::AdapterKind;
use crate::bitrate::Bitrate;
use crate::frame::CanFrame;
use crate::gsusb::BtConst;
use crate::slcan::{AdapterEvent, HostCommand, SlcanHostDecoder, SlcanStatus};
use crate::usbcana::{encode_frame, Mode, Settings, UsbCanADecoder, UsbCanAMessage};

/// Whether and how the channel is open.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Channel {
    Closed,
    /// SLCAN `O`, or USB-CAN-A configured in `mode`.
    Open(Mode),
}

/// The adapter end of the serial line.
#[derive(Clone, Debug)]
pub(super) struct EmulatedAdapter {
    kind: AdapterKind,
    flavor: SlcanFlavor,
    bus_bitrate: Bitrate,
    slcan: SlcanHostDecoder,
    usbcana: UsbCanADecoder,
    pub(super) gsusb: EmulatedGsUsb,
    bitrate: Option<Bitrate>,
    channel: Channel,
    timestamps: bool,
}

impl EmulatedAdapter {
    pub(super) fn new(
        kind: AdapterKind,
        flavor: SlcanFlavor,
        bus_bitrate: Bitrate,
        gsusb: BtConst,
    ) -> Self {
        Self {
            gsusb: EmulatedGsUsb::new(gsusb, bus_bitrate),
            kind,
            flavor,
            bus_bitrate,
            slcan: SlcanHostDecoder::new(),
            usbcana: UsbCanADecoder::new(),
            bitrate: None,
            channel: Channel::Closed,
            timestamps: false,
        }
    }

    /// True when frames pass between the host and the bus.
    pub(super) fn is_open(&self) -> bool {
        if self.kind == AdapterKind::GsUsb {
            return self.gsusb.is_open();
        }
        matches!(self.channel, Channel::Open(_)) && self.bitrate == Some(self.bus_bitrate)
    }

    /// Takes host bytes: answers go to `to_host`, frames that reach the bus
    /// to `to_bus`.
    pub(super) fn receive(
        &mut self,
        bytes: &[u8],
        to_bus: &mut Vec<CanFrame>,
        to_host: &mut Vec<u8>,
    ) {
        match self.kind {
            AdapterKind::Slcan => {
                for command in self.slcan.decode(bytes) {
                    let reply = match command {
                        Ok(command) => self.slcan_command(command, to_bus),
                        Err(_) => AdapterEvent::Error,
                    };
                    reply.encode_into(to_host);
                }
            }
            AdapterKind::UsbCanA => {
                for message in self.usbcana.decode(bytes) {
                    match message {
                        Ok(UsbCanAMessage::Settings(s)) => self.configure(s),
                        Ok(UsbCanAMessage::Status { .. }) => {
                            let status = UsbCanAMessage::Status {
                                rx_errors: 0,
                                tx_errors: 0,
                            };
                            to_host.extend_from_slice(&status.encode());
                        }
                        Ok(UsbCanAMessage::Frame(frame)) => {
                            self.usbcana_transmit(frame, to_bus, to_host);
                        }
                        // The adapter has no way to report garbage.
                        Err(_) => {}
                    }
                }
            }
            AdapterKind::GsUsb => self.gsusb.bulk_out(bytes, to_bus, to_host),
        }
    }

    /// Passes a frame from the bus to the host, if the channel listens.
    pub(super) fn deliver(&mut self, frame: &CanFrame, now_secs: f64, to_host: &mut Vec<u8>) {
        if !self.is_open() {
            return;
        }
        match (self.kind, self.channel) {
            (AdapterKind::GsUsb, _) => self.gsusb.deliver(frame, to_host),
            (AdapterKind::Slcan, _) => {
                let timestamp_ms = self.timestamps.then(|| timestamp_ms(now_secs));
                AdapterEvent::Frame {
                    frame: *frame,
                    timestamp_ms,
                }
                .encode_into(to_host);
            }
            // In loopback the controller is cut off from the bus.
            (AdapterKind::UsbCanA, Channel::Open(Mode::Normal | Mode::Silent)) => {
                to_host.extend_from_slice(&encode_frame(frame));
            }
            (AdapterKind::UsbCanA, _) => {}
        }
    }

    /// One SLCAN line: Lawicel's rules, relaxed as the CANable firmware is
    /// (a second `O` while open and a `C` while closed are acknowledged, so
    /// python-can's open sequence works). A change of mode while open (`L`
    /// after `O`, `O` after `L`) is refused with BEL, as the firmware does:
    /// the channel stays as it was.
    fn slcan_command(&mut self, command: HostCommand, to_bus: &mut Vec<CanFrame>) -> AdapterEvent {
        let open = self.channel != Channel::Closed;
        match command {
            HostCommand::Bitrate(b) if !open => {
                self.bitrate = Some(b.bitrate());
                AdapterEvent::Ack
            }
            HostCommand::Open | HostCommand::ListenOnly if self.bitrate.is_some() => {
                let mode = if command == HostCommand::Open {
                    Mode::Normal
                } else {
                    Mode::Silent
                };
                match self.channel {
                    Channel::Closed => {
                        self.channel = Channel::Open(mode);
                        AdapterEvent::Ack
                    }
                    Channel::Open(current) if current == mode => AdapterEvent::Ack,
                    Channel::Open(_) => AdapterEvent::Error,
                }
            }
            HostCommand::Close => {
                self.channel = Channel::Closed;
                AdapterEvent::Ack
            }
            HostCommand::Transmit(frame) if self.channel == Channel::Open(Mode::Normal) => {
                if self.is_open() {
                    to_bus.push(frame);
                }
                match self.flavor {
                    SlcanFlavor::Lawicel => AdapterEvent::TransmitAck {
                        extended: frame.is_extended(),
                    },
                    SlcanFlavor::Canable => AdapterEvent::Ack,
                }
            }
            HostCommand::Version => AdapterEvent::Version {
                hardware: 0x10,
                software: 0x13,
            },
            HostCommand::Status => AdapterEvent::Status(SlcanStatus::default()),
            HostCommand::Timestamps(on) if !open => {
                self.timestamps = on;
                AdapterEvent::Ack
            }
            HostCommand::Empty => AdapterEvent::Ack,
            HostCommand::Bitrate(_)
            | HostCommand::Open
            | HostCommand::ListenOnly
            | HostCommand::Transmit(_)
            | HostCommand::Timestamps(_) => AdapterEvent::Error,
        }
    }

    fn configure(&mut self, settings: Settings) {
        self.bitrate = Some(settings.bitrate);
        self.channel = Channel::Open(settings.mode);
    }

    fn usbcana_transmit(&self, frame: CanFrame, to_bus: &mut Vec<CanFrame>, to_host: &mut Vec<u8>) {
        let Channel::Open(mode) = self.channel else {
            return;
        };
        match mode {
            Mode::Normal if self.is_open() => to_bus.push(frame),
            Mode::Loopback | Mode::LoopbackSilent => {
                to_host.extend_from_slice(&encode_frame(&frame));
            }
            Mode::Normal | Mode::Silent => {}
        }
    }
}

/// The SLCAN `Z1` timestamp: milliseconds, wrapping at 60 000.
fn timestamp_ms(now_secs: f64) -> u16 {
    if !now_secs.is_finite() {
        return 0;
    }
    // The cast saturates; rem_euclid brings it into 0..60 000.
    let ms = bowden_core::math::floor(now_secs * 1000.0) as i64;
    ms.rem_euclid(60_000) as u16
}
