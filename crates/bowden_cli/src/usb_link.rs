//! The USB device `bowden drive --adapter gsusb` talks through: a
//! candleLight (gs_usb) adapter, through `nusb`, sharing bowden_rig's gs_usb
//! codec with the page's WebUSB path. What to send and what came back mean
//! is the codec's; this file only moves transfers, each bounded in time.
//!
//! - The device is the first with one of the adapter's USB ids
//!   (`--port usb`), or the one given as `--port VID:PID` (hex).
//! - Its vendor interface and bulk endpoints come from its descriptors
//!   (`GsUsbInterface::find`: a device that is not gs_usb, or has too few
//!   endpoints, is refused before anything is sent).
//! - The control transfers are `GsUsbSetup`'s plan, each bounded by
//!   `CONTROL_TIMEOUT_MS`; the channel is reset (MODE reset) when the run
//!   ends, whatever ended it (and when the link is dropped), after up to
//!   `ECHO_WAIT` for the adapter to echo what it was sent.
//! - Bulk OUT: one transfer per host frame, bounded by
//!   `BULK_OUT_TIMEOUT_MS`. A stall is cleared and reported as a
//!   [`LinkFault`], which faults the session (motor off); so is a timeout.
//! - Bulk IN: transfers kept queued and collected without waiting; silence
//!   is the session's watchdog's business.

use std::io;
use std::time::Duration;

use bowden_rig::adapters::Adapter;
use bowden_rig::gsusb::{
    self, ControlOutcome, ControlTransfer, Direction, Endpoint, EndpointKind, GsUsbInterface,
    GsUsbSetup, UsbInterface,
};
use bowden_rig::{Bitrate, LinkFault};
use nusb::transfer::{Bulk, ControlIn, ControlOut, ControlType, In, Out, Recipient, TransferError};
use nusb::MaybeFuture;

/// How many IN transfers wait on the device at once.
const IN_QUEUE: usize = 8;

/// What went wrong with a transfer: the link itself (the device is gone),
/// or a fault the session must stop for.
#[derive(Debug)]
pub enum LinkError {
    /// The device or the OS failed: the link is gone.
    Io(io::Error),
    /// A stall (cleared) or a timeout: the session faults, motor off.
    Fault(LinkFault),
}

/// An open, started gs_usb channel. See the [module docs](self).
pub struct UsbLink {
    interface: nusb::Interface,
    setup: GsUsbSetup,
    ep_in: nusb::Endpoint<Bulk, In>,
    ep_out: nusb::Endpoint<Bulk, Out>,
    gs: GsUsbInterface,
    in_len: usize,
    closed: bool,
}

fn control_timeout() -> Duration {
    Duration::from_millis(u64::from(gsusb::CONTROL_TIMEOUT_MS))
}

/// The device `--port` names among those the adapter is known by.
fn choose(spec: &str, adapter: &Adapter) -> Result<nusb::DeviceInfo, String> {
    let wanted: Vec<(u16, u16)> = if spec == "usb" {
        adapter
            .usb_ids
            .iter()
            .map(|id| (id.usb_vendor_id, id.usb_product_id))
            .collect()
    } else {
        let parsed = spec.split_once(':').and_then(|(v, p)| {
            Some((
                u16::from_str_radix(v, 16).ok()?,
                u16::from_str_radix(p, 16).ok()?,
            ))
        });
        match parsed {
            Some(id) => vec![id],
            None => {
                return Err(format!(
                    "--port {spec}: with --adapter {}, the port is `usb` (the first device with its USB ids) or VID:PID in hex, for example 1d50:606f",
                    adapter.name
                ))
            }
        }
    };
    let ids = wanted
        .iter()
        .map(|(v, p)| format!("{v:04x}:{p:04x}"))
        .collect::<Vec<_>>()
        .join(", ");
    nusb::list_devices()
        .wait()
        .map_err(|e| format!("--port {spec}: cannot list the USB devices: {e}"))?
        .find(|d| wanted.contains(&(d.vendor_id(), d.product_id())))
        .ok_or_else(|| {
            format!(
                "--port {spec}: no USB device with the id {ids} is plugged in (is the adapter connected, and does this user have access to it? On Linux, docs/HARDWARE.md gives a udev rule)"
            )
        })
}

/// The interfaces of the active configuration (alternate setting 0), as
/// the codec reads them.
fn interfaces(device: &nusb::Device) -> Result<Vec<UsbInterface>, String> {
    let config = device
        .active_configuration()
        .map_err(|e| format!("cannot read the device's configuration: {e}"))?;
    Ok(config
        .interface_alt_settings()
        .filter(|i| i.alternate_setting() == 0)
        .map(|i| UsbInterface {
            number: i.interface_number(),
            class: i.class(),
            endpoints: i
                .endpoints()
                .map(|e| Endpoint {
                    number: e.address() & 0x0F,
                    direction: if e.address() & 0x80 != 0 {
                        Direction::In
                    } else {
                        Direction::Out
                    },
                    kind: match e.transfer_type() {
                        nusb::descriptors::TransferType::Bulk => EndpointKind::Bulk,
                        nusb::descriptors::TransferType::Interrupt => EndpointKind::Interrupt,
                        _ => EndpointKind::Isochronous,
                    },
                })
                .collect(),
        })
        .collect())
}

/// One control transfer of the plan.
fn control(interface: &nusb::Interface, t: &ControlTransfer) -> Result<Vec<u8>, TransferError> {
    let request = t.request as u8;
    match t.direction {
        Direction::Out => interface
            .control_out(
                ControlOut {
                    control_type: ControlType::Vendor,
                    recipient: Recipient::Interface,
                    request,
                    value: t.value,
                    index: t.index,
                    data: &t.data,
                },
                control_timeout(),
            )
            .wait()
            .map(|()| Vec::new()),
        Direction::In => interface
            .control_in(
                ControlIn {
                    control_type: ControlType::Vendor,
                    recipient: Recipient::Interface,
                    request,
                    value: t.value,
                    index: t.index,
                    length: t.length,
                },
                control_timeout(),
            )
            .wait(),
    }
}

fn transfer_words(e: TransferError) -> String {
    match e {
        TransferError::Stall => "stall".into(),
        TransferError::Cancelled => format!("no answer in {} ms", gsusb::CONTROL_TIMEOUT_MS),
        other => other.to_string(),
    }
}

impl UsbLink {
    /// Finds, claims and starts the channel at `bitrate`. Nothing reaches
    /// the bus before it is started; an error names what was wrong.
    pub fn open(spec: &str, adapter: &Adapter, bitrate: Bitrate) -> Result<Self, String> {
        let info = choose(spec, adapter)?;
        let device = info.open().wait().map_err(|e| {
            format!(
                "--port {spec}: cannot open the USB device ({e}); on Linux this user needs read-write access to it (docs/HARDWARE.md gives a udev rule)"
            )
        })?;
        let gs = GsUsbInterface::find(&interfaces(&device)?)
            .map_err(|e| format!("--port {spec}: {e}"))?;
        let interface = device.claim_interface(gs.number).wait().map_err(|e| {
            format!(
                "--port {spec}: the operating system would not let bowden claim interface {} ({e}). On Linux the kernel's gs_usb driver holds it: unbind it (docs/HARDWARE.md gives the command and a udev rule), then run again. On Windows close any other program that uses the adapter",
                gs.number
            )
        })?;
        let mut setup = GsUsbSetup::new(gs, bitrate);
        let mut next = Some(setup.first());
        while let Some(t) = next {
            let reply = control(&interface, &t);
            let words = reply.as_ref().err().map(|e| transfer_words(*e));
            let outcome = match (&reply, &words) {
                (Ok(bytes), _) => ControlOutcome::Done(bytes),
                (Err(_), Some(w)) => ControlOutcome::Failed(w),
                (Err(_), None) => ControlOutcome::Failed("failed"),
            };
            next = setup
                .next(outcome)
                .map_err(|e| format!("--port {spec}: {e}"))?;
        }
        let ep_in = interface
            .endpoint::<Bulk, In>(0x80 | gs.endpoint_in)
            .map_err(|e| format!("--port {spec}: bulk IN endpoint {}: {e}", gs.endpoint_in))?;
        let ep_out = interface
            .endpoint::<Bulk, Out>(gs.endpoint_out)
            .map_err(|e| format!("--port {spec}: bulk OUT endpoint {}: {e}", gs.endpoint_out))?;
        // IN transfers are whole packets: a host frame fits one.
        let packet = ep_in.max_packet_size().max(1);
        let in_len = gsusb::IN_TRANSFER_LEN.div_ceil(packet) * packet;
        let mut link = Self {
            interface,
            setup,
            ep_in,
            ep_out,
            gs,
            in_len,
            closed: false,
        };
        link.fill_in_queue();
        Ok(link)
    }

    fn fill_in_queue(&mut self) {
        while self.ep_in.pending() < IN_QUEUE {
            let buffer = self.ep_in.allocate(self.in_len);
            self.ep_in.submit(buffer);
        }
    }

    /// Hands each IN transfer completed so far to `take`, without waiting.
    pub fn read_available(&mut self, mut take: impl FnMut(&[u8])) -> Result<(), LinkError> {
        while self.ep_in.pending() > 0 {
            let Some(done) = self.ep_in.wait_next_complete(Duration::ZERO) else {
                break;
            };
            match done.status {
                Ok(()) => {
                    if let Some(bytes) = done.buffer.get(..done.actual_len) {
                        take(bytes);
                    }
                    let mut buffer = done.buffer;
                    buffer.clear();
                    self.ep_in.submit(buffer);
                }
                Err(TransferError::Stall) => {
                    // The other queued transfers come back cancelled: take
                    // them all (bounded) before the halt is cleared, so the
                    // queue is whole again and none reads as a failed port.
                    self.ep_in.cancel_all();
                    while self.ep_in.pending() > 0
                        && self.ep_in.wait_next_complete(control_timeout()).is_some()
                    {
                    }
                    self.ep_in.clear_halt().wait().ok();
                    self.fill_in_queue();
                    return Err(LinkError::Fault(LinkFault::Stalled {
                        endpoint: self.gs.endpoint_in,
                        inbound: true,
                    }));
                }
                Err(e) => return Err(LinkError::Io(io::Error::other(format!("USB read: {e}")))),
            }
        }
        Ok(())
    }

    /// Writes the session's bytes: one bulk OUT transfer of `frame_len`
    /// bytes per host frame, each bounded in time.
    pub fn write_all(&mut self, bytes: &[u8], frame_len: usize) -> Result<(), LinkError> {
        let bound = gsusb::BULK_OUT_TIMEOUT_MS;
        for frame in bytes.chunks(frame_len.max(1)) {
            let mut buffer = self.ep_out.allocate(frame.len());
            buffer.extend_from_slice(frame);
            let done = self
                .ep_out
                .transfer_blocking(buffer, Duration::from_millis(u64::from(bound)));
            match done.status {
                Ok(()) => {}
                Err(TransferError::Stall) => {
                    self.ep_out.clear_halt().wait().ok();
                    return Err(LinkError::Fault(LinkFault::Stalled {
                        endpoint: self.gs.endpoint_out,
                        inbound: false,
                    }));
                }
                Err(TransferError::Cancelled) => {
                    return Err(LinkError::Fault(LinkFault::TimedOut {
                        endpoint: self.gs.endpoint_out,
                        inbound: false,
                        ms: bound,
                    }))
                }
                Err(e) => return Err(LinkError::Io(io::Error::other(format!("USB write: {e}")))),
            }
        }
        Ok(())
    }

    /// Resets the channel (MODE reset), as the driver's close does; once.
    /// The caller first waits for the adapter's echoes of what it sent
    /// (motor off): the reset could drop a frame the adapter has taken but
    /// not yet put on the bus.
    pub fn close(&mut self) {
        if self.closed {
            return;
        }
        self.closed = true;
        self.ep_in.cancel_all();
        control(&self.interface, &self.setup.reset()).ok();
    }
}

impl Drop for UsbLink {
    /// Whatever ends the process's use of it, the channel is reset.
    fn drop(&mut self) {
        self.close();
    }
}
