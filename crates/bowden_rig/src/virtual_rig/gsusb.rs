//! The emulated gs_usb device: a candleLight as the Linux driver sees it.
//! Control requests set it up; bulk OUT host frames go to the bus and are
//! echoed once sent; frames from the bus come back as host frames with
//! echo id 0xFFFFFFFF. At a bitrate other than the bus's, nothing is
//! acknowledged: each frame sent gives an error frame instead of an echo,
//! as a bxCAN controller's ACK error does (candleLight_fw `bxcan.c`).

use alloc::vec::Vec;

use crate::bitrate::Bitrate;
use crate::frame::CanFrame;
use crate::gsusb::{
    BtConst, CanError, DeviceBittiming, DeviceConfig, DeviceMode, Direction, HostConfig, HostFrame,
    Request, FLAG_OVERFLOW, HOST_FRAME_LEN, MODE_RESET, MODE_START,
};

/// Why the emulated device stalls a control request (what WebUSB reports
/// as `status: "stall"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stall;

/// The device's state.
#[derive(Clone, Debug)]
pub(super) struct EmulatedGsUsb {
    bt_const: BtConst,
    bus_bitrate: Bitrate,
    timing: Option<DeviceBittiming>,
    started: bool,
    refused: Option<Request>,
    overflow_pending: bool,
    tx_errors: u8,
}

impl EmulatedGsUsb {
    pub(super) fn new(bt_const: BtConst, bus_bitrate: Bitrate) -> Self {
        Self {
            bt_const,
            bus_bitrate,
            timing: None,
            started: false,
            refused: None,
            overflow_pending: false,
            tx_errors: 0,
        }
    }

    /// The bitrate its bit timing makes, bit/s.
    pub(super) fn bitrate_bps(&self) -> Option<u32> {
        let t = self.timing?;
        let quanta = 1 + t.prop_seg + t.phase_seg1 + t.phase_seg2;
        let divisor = t.brp.checked_mul(quanta).filter(|d| *d > 0)?;
        Some(self.bt_const.fclk_can / divisor)
    }

    /// Started, at the bus's bitrate: frames pass.
    pub(super) fn is_open(&self) -> bool {
        self.started && self.bitrate_bps() == Some(self.bus_bitrate.bits_per_sec())
    }

    /// Fault: stall every `request` from now on.
    pub(super) fn refuse(&mut self, request: Request) {
        self.refused = Some(request);
    }

    /// Fault: the next frame to the host carries `GS_CAN_FLAG_OVERFLOW`.
    pub(super) fn overflow(&mut self) {
        self.overflow_pending = true;
    }

    /// One control transfer: the bytes it answers (empty for OUT), or a stall.
    pub(super) fn control(
        &mut self,
        direction: Direction,
        request_code: u8,
        data: &[u8],
        length: usize,
    ) -> Result<Vec<u8>, Stall> {
        let request = Request::from_code(request_code).ok_or(Stall)?;
        if self.refused == Some(request) {
            return Err(Stall);
        }
        let reply = match (direction, request) {
            (Direction::Out, Request::HostFormat) => {
                HostConfig::decode(data).map_err(|_| Stall)?;
                Vec::new()
            }
            (Direction::In, Request::DeviceConfig) => DeviceConfig {
                icount: 0,
                sw_version: 2,
                hw_version: 1,
            }
            .encode()
            .to_vec(),
            (Direction::In, Request::BtConst) => self.bt_const.encode().to_vec(),
            (Direction::Out, Request::Bittiming) => {
                let t = DeviceBittiming::decode(data).map_err(|_| Stall)?;
                let c = &self.bt_const;
                let fits = (c.tseg1_min..=c.tseg1_max).contains(&(t.prop_seg + t.phase_seg1))
                    && (c.tseg2_min..=c.tseg2_max).contains(&t.phase_seg2)
                    && (1..=c.sjw_max).contains(&t.sjw)
                    && (c.brp_min..=c.brp_max).contains(&t.brp);
                if !fits {
                    return Err(Stall);
                }
                self.timing = Some(t);
                Vec::new()
            }
            (Direction::Out, Request::Mode) => {
                let mode = DeviceMode::decode(data).map_err(|_| Stall)?;
                match mode.mode {
                    MODE_START if self.timing.is_some() => {
                        self.started = true;
                        self.tx_errors = 0;
                    }
                    MODE_RESET => self.started = false,
                    _ => return Err(Stall),
                }
                Vec::new()
            }
            _ => return Err(Stall),
        };
        let mut reply = reply;
        // An IN transfer gets at most what it asked for.
        reply.truncate(length);
        Ok(reply)
    }

    /// A bulk OUT transfer: host frames to the bus, their echoes (or error
    /// frames) to the host. Bytes that are not a host frame are dropped.
    pub(super) fn bulk_out(
        &mut self,
        bytes: &[u8],
        to_bus: &mut Vec<CanFrame>,
        to_host: &mut Vec<u8>,
    ) {
        if !self.started {
            return;
        }
        for chunk in bytes.chunks_exact(HOST_FRAME_LEN) {
            let Ok(hf) = HostFrame::decode(chunk) else {
                continue;
            };
            let Ok(frame) = hf.to_frame() else {
                continue;
            };
            if self.is_open() {
                to_bus.push(frame);
                to_host.extend_from_slice(&hf.encode());
            } else {
                // Nobody on the bus samples at this rate: no ACK.
                self.tx_errors = self.tx_errors.saturating_add(8);
                let mut error = CanError {
                    class: CanError::ACK | CanError::PROT | CanError::BUSERROR | CanError::CNT,
                    tx_errors: self.tx_errors,
                    ..CanError::default()
                };
                if self.tx_errors >= 128 {
                    error.class |= CanError::CRTL;
                    error.controller = CanError::CRTL_TX_PASSIVE;
                } else if self.tx_errors >= 96 {
                    error.class |= CanError::CRTL;
                    error.controller = CanError::CRTL_TX_WARNING;
                }
                to_host.extend_from_slice(&HostFrame::error(&error).encode());
            }
        }
    }

    /// A frame from the bus, to the host if the channel listens.
    pub(super) fn deliver(&mut self, frame: &CanFrame, to_host: &mut Vec<u8>) {
        if !self.is_open() {
            return;
        }
        let mut hf = HostFrame::received(frame);
        if core::mem::take(&mut self.overflow_pending) {
            hf.flags |= FLAG_OVERFLOW;
        }
        to_host.extend_from_slice(&hf.encode());
    }
}
