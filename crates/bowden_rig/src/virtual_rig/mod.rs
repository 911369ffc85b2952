//! The other end of the wire: an LK MG motor, its adapter and the actuator,
//! emulated on the core's plant, so the rig session (and the page, through
//! a fake `navigator.serial`, and the CLI, behind a pty) can be exercised
//! without hardware.
//!
//! A [`VirtualRig`] takes the bytes a host writes, with the time they were
//! written, integrates the plant up to that time in its fixed sub-steps,
//! lets the emulated adapter answer (SLCAN acks, nothing for USB-CAN-A,
//! echoes for gs_usb, whose control requests go to [`VirtualRig::control`]),
//! lets the emulated motor act on every frame that reaches the bus, and
//! queues the motor's replies, encoded by the adapter, within the same call.
//! It never reads a clock, so a run is a pure function of its inputs.
//!
//! The motor follows V2.36: on at power-up (configurable); 0x80 turns it off,
//! zeroes the command and clears the turn count; 0x81 zeroes the command;
//! 0x88 turns it on; 0xA1 sets the torque current only while on (off, it
//! still replies); 0x9A/0x9B report the flags and 0x9B clears them. The
//! current loop is taken as ideal: the torque follows iqControl at once.
//!
//! The motor's input-signal timeout (errorState bit 7) is on at 50 ms by
//! default ([`VirtualRigConfig::input_timeout_ms`]): with no command for
//! that long while on, it drops the torque and latches the flag, so a host
//! that dies mid-run leaves a motor that stops by itself.
//!
//! Faults to inject: [`VirtualRig::drop_replies`],
//! [`VirtualRig::inject_garbage`], [`VirtualRig::raise_errors`] and
//! [`VirtualRig::disconnect`]. A disconnected rig takes and sends nothing,
//! and its motor keeps the last command, as a real one would when its USB
//! adapter is unplugged.

mod adapter;
mod config;
mod gsusb;
mod motor;
mod thermal;

pub use config::{SecondaryNode, SlcanFlavor, VirtualRigConfig};
pub use gsusb::Stall;

use alloc::vec::Vec;
use core::f64::consts::PI;

use bowden_core::plant::{AnyPlant, Plant};
use bowden_core::Scenario;

use crate::frame::CanFrame;
use crate::gsusb::{Direction, Request};
use crate::lk::ErrorFlags;
use crate::secondary_encoder::{SecondaryEncoderFrame, SecondaryFlags};
use adapter::EmulatedAdapter;
use motor::{EmulatedMotor, Rotor};

/// The longest stretch one call integrates, s. A longer jump of the clock
/// (a suspended tab) is skipped, not integrated, to bound the cost of a call.
pub const MAX_ADVANCE_SECS: f64 = 1.0;

/// An emulated LK motor and adapter on the core's plant. See the
/// [module docs](self).
///
/// ```
/// use bowden_core::Scenario;
/// use bowden_rig::{VirtualRig, VirtualRigConfig};
/// let mut rig = VirtualRig::new(&Scenario::default(), VirtualRigConfig::default());
/// rig.receive(b"C\rS8\rO\rt14189C00000000000000\r", 0.0);
/// // Three acks, the transmit ack, and the motor's 0x9C reply on 0x181.
/// assert_eq!(rig.poll_output().unwrap(), b"\r\r\rz\rt18189C1E000000000000\r");
/// ```
#[derive(Clone, Debug)]
pub struct VirtualRig {
    config: VirtualRigConfig,
    plant: AnyPlant,
    dt_secs: f64,
    steps: u64,
    adapter: EmulatedAdapter,
    motor: EmulatedMotor,
    secondary_sequence: u16,
    out: Vec<u8>,
    connected: bool,
}

impl VirtualRig {
    /// A rig at rest at angle 0, at time 0, with the plant of `scenario`.
    pub fn new(scenario: &Scenario, config: VirtualRigConfig) -> Self {
        let dt = scenario.plant_dt_ms * 1e-3;
        Self {
            plant: AnyPlant::from_scenario(scenario),
            dt_secs: if dt.is_finite() && dt > 0.0 { dt } else { 1e-4 },
            steps: 0,
            adapter: EmulatedAdapter::new(
                config.adapter,
                config.slcan_flavor,
                config.bus_bitrate,
                config.gsusb_bt_const,
            ),
            motor: EmulatedMotor::new(&config),
            secondary_sequence: 0,
            out: Vec::new(),
            connected: true,
            config,
        }
    }

    /// The set-up.
    pub fn config(&self) -> &VirtualRigConfig {
        &self.config
    }

    /// Integrates the plant up to `now_secs` under the torque being driven,
    /// in whole sub-steps of `plant_dt_ms`. Earlier times are ignored.
    pub fn advance(&mut self, now_secs: f64) {
        if !now_secs.is_finite() {
            return;
        }
        // The cast saturates (a negative time gives 0).
        let target = bowden_core::math::floor(now_secs / self.dt_secs + 1e-9) as u64;
        let max_steps = libm::ceil(MAX_ADVANCE_SECS / self.dt_secs) as u64;
        if target > self.steps.saturating_add(max_steps) {
            self.steps = target - max_steps;
        }
        while self.steps < target {
            self.motor.check_input(self.steps as f64 * self.dt_secs);
            self.plant.step(self.motor.torque_nm(), self.dt_secs);
            self.motor
                .thermal
                .step(self.motor.current_a(), self.dt_secs);
            self.steps += 1;
        }
    }

    /// Takes bytes the host wrote at `now_secs`: advances to then, and
    /// queues every answer and reply.
    pub fn receive(&mut self, bytes: &[u8], now_secs: f64) {
        self.advance(now_secs);
        if !self.connected {
            return;
        }
        let mut to_bus = Vec::new();
        self.adapter.receive(bytes, &mut to_bus, &mut self.out);
        for frame in to_bus {
            self.on_bus(&frame, now_secs);
        }
    }

    /// The bytes the adapter sends to the host, if any.
    pub fn poll_output(&mut self) -> Option<Vec<u8>> {
        if self.out.is_empty() {
            None
        } else {
            Some(core::mem::take(&mut self.out))
        }
    }

    /// A gs_usb control transfer at `now_secs` (the emulated adapter must
    /// be [`AdapterKind::GsUsb`](crate::AdapterKind::GsUsb)): the bytes an
    /// IN transfer reads (at most `length`), nothing for OUT, or a stall
    /// for a request it refuses, malformed data, another adapter kind, or a
    /// rig that is unplugged.
    pub fn control(
        &mut self,
        direction: Direction,
        request: u8,
        data: &[u8],
        length: usize,
        now_secs: f64,
    ) -> Result<Vec<u8>, Stall> {
        self.advance(now_secs);
        if !self.connected || self.config.adapter != crate::AdapterKind::GsUsb {
            return Err(Stall);
        }
        self.adapter.gsusb.control(direction, request, data, length)
    }

    /// Fault: the emulated gs_usb device stalls `request` from now on.
    pub fn refuse_control(&mut self, request: Request) {
        self.adapter.gsusb.refuse(request);
    }

    /// Fault: the emulated gs_usb device's next frame to the host carries
    /// `GS_CAN_FLAG_OVERFLOW` (it lost received frames).
    pub fn overflow(&mut self) {
        self.adapter.gsusb.overflow();
    }

    /// Fault: the motor acts on the next `n` commands but does not reply.
    pub fn drop_replies(&mut self, n: u32) {
        self.motor.drop_replies = self.motor.drop_replies.saturating_add(n);
    }

    /// Fault: `bytes` go to the host now, ahead of any later reply.
    pub fn inject_garbage(&mut self, bytes: &[u8]) {
        if self.connected {
            self.out.extend_from_slice(bytes);
        }
    }

    /// Fault: the motor latches `flags`, drives no torque while any is set,
    /// and reports them in 0x9A; 0x9B clears them.
    pub fn raise_errors(&mut self, flags: ErrorFlags) {
        self.motor.raise(flags);
    }

    /// Fault: the serial link goes away. Nothing is taken or sent until
    /// [`VirtualRig::reconnect`]; the motor keeps its last command.
    pub fn disconnect(&mut self) {
        self.connected = false;
        self.out.clear();
    }

    /// Ends a [`VirtualRig::disconnect`]. The adapter comes back closed, as
    /// a re-plugged one does.
    pub fn reconnect(&mut self) {
        if !self.connected {
            self.connected = true;
            self.adapter = EmulatedAdapter::new(
                self.config.adapter,
                self.config.slcan_flavor,
                self.config.bus_bitrate,
                self.config.gsusb_bt_const,
            );
        }
    }

    /// False while disconnected.
    pub fn is_connected(&self) -> bool {
        self.connected
    }

    /// True when the emulated adapter is open at the bus's bitrate.
    pub fn is_adapter_open(&self) -> bool {
        self.adapter.is_open()
    }

    /// True while the motor is on (0x88), false after 0x80.
    pub fn is_motor_on(&self) -> bool {
        self.motor.is_on()
    }

    /// The latched error flags.
    pub fn errors(&self) -> ErrorFlags {
        self.motor.errors()
    }

    /// The output torque the motor drives now, N·m.
    pub fn torque_nm(&self) -> f64 {
        self.motor.torque_nm()
    }

    /// The winding temperature, °C.
    pub fn temperature_c(&self) -> f64 {
        self.motor.thermal.temperature_c()
    }

    /// The plant's time: whole sub-steps integrated so far, s.
    pub fn time_secs(&self) -> f64 {
        self.steps as f64 * self.dt_secs
    }

    /// The secondary angle θs, rad.
    pub fn angle_rad(&self) -> f64 {
        self.plant.angle_rad()
    }

    /// The motor's output angle θm, rad.
    pub fn motor_angle_rad(&self) -> f64 {
        self.plant.motor_angle_rad()
    }

    /// The plant, for plots.
    pub fn plant(&self) -> &AnyPlant {
        &self.plant
    }

    fn on_bus(&mut self, frame: &CanFrame, now_secs: f64) {
        let rotor = Rotor {
            angle_rad: self.plant.motor_angle_rad() * self.config.motor.gear_ratio,
            omega_out_rad_s: self.plant.motor_velocity_rad_s(),
        };
        let Some(reply) = self.motor.handle(frame, rotor, now_secs) else {
            return;
        };
        self.adapter.deliver(&reply, now_secs, &mut self.out);
        if let Some(node) = self.config.secondary {
            let per_turn = f64::from(node.counts_per_rev.max(1));
            // The cast saturates at the i32 range.
            let counts =
                bowden_core::math::floor(self.plant.angle_rad() / (2.0 * PI) * per_turn) as i32;
            self.secondary_sequence = self.secondary_sequence.wrapping_add(1);
            let reading = SecondaryEncoderFrame {
                counts,
                sequence: self.secondary_sequence,
                flags: SecondaryFlags::default(),
            };
            self.adapter
                .deliver(&reading.to_frame(node.id), now_secs, &mut self.out);
        }
    }
}
