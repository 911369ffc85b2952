//! The emulated LK motor: reads command frames, acts on them, and replies as
//! V2.36 describes.

use core::f64::consts::PI;

use super::thermal::Thermal;
use crate::frame::CanFrame;
use crate::lk::{
    ErrorFlags, IqControl, LkCommand, LkReply, MotorId, MotorModel, MotorState, MultiTurnAngle,
    ReplyIdBase, State1, State2,
};

/// The rotor as the plant has it, rotor side.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rotor {
    /// Rotor angle, rad (output angle × gear).
    pub(super) angle_rad: f64,
    /// Output velocity, rad/s.
    pub(super) omega_out_rad_s: f64,
}

/// The motor's state.
#[derive(Clone, Debug)]
pub(super) struct EmulatedMotor {
    id: MotorId,
    reply_base: ReplyIdBase,
    model: MotorModel,
    on: bool,
    iq: IqControl,
    errors: ErrorFlags,
    /// The rotor angle at the last motor-off, in whole turns: 0x80 clears
    /// the turn count (V2.36 §5).
    turn_base_rad: f64,
    encoder_offset_counts: u16,
    bus_voltage_v: f64,
    pub(super) drop_replies: u32,
    pub(super) thermal: Thermal,
    /// The input-signal timeout set in the motor, s; `None`: off.
    input_timeout_secs: Option<f64>,
    /// When the last command to this motor arrived, s; `None` before the
    /// first: a signal can only be lost once it was there.
    last_command_secs: Option<f64>,
}

impl EmulatedMotor {
    /// The motor of `config`, at its ambient temperature.
    pub(super) fn new(config: &super::VirtualRigConfig) -> Self {
        let input_timeout_secs = config
            .input_timeout_ms
            .filter(|ms| ms.is_finite() && *ms > 0.0)
            .map(|ms| ms * 1e-3);
        Self {
            id: config.motor_id,
            reply_base: config.reply_id_base,
            model: config.motor,
            on: config.starts_on,
            iq: IqControl::default(),
            errors: ErrorFlags::NONE,
            turn_base_rad: 0.0,
            encoder_offset_counts: config.encoder_offset_counts,
            bus_voltage_v: config.bus_voltage_v,
            drop_replies: 0,
            input_timeout_secs,
            last_command_secs: None,
            thermal: Thermal::new(config.ambient_c),
        }
    }

    pub(super) fn is_on(&self) -> bool {
        self.on
    }

    pub(super) fn errors(&self) -> ErrorFlags {
        self.errors
    }

    /// Latches error flags; while any is set the driver gives no torque.
    pub(super) fn raise(&mut self, flags: ErrorFlags) {
        self.errors = self.errors.union(flags);
    }

    /// The torque current actually driven: the command while on and free of
    /// errors, else 0.
    pub(super) fn applied_iq(&self) -> i16 {
        if self.on && self.errors.is_empty() {
            self.iq.get()
        } else {
            0
        }
    }

    /// The output torque driven, N·m.
    pub(super) fn torque_nm(&self) -> f64 {
        self.model.torque_nm(self.applied_iq())
    }

    /// The current through the windings, A.
    pub(super) fn current_a(&self) -> f64 {
        self.model.iq_a(self.applied_iq())
    }

    /// Acts on a frame from the bus; returns the reply, if the frame was a
    /// command to this motor and the reply is not being dropped.
    pub(super) fn handle(
        &mut self,
        frame: &CanFrame,
        rotor: Rotor,
        now_secs: f64,
    ) -> Option<CanFrame> {
        let Ok((id, command)) = LkCommand::from_frame(frame) else {
            return None;
        };
        if id != self.id {
            return None;
        }
        // Any command to this motor is an input signal.
        self.check_input(now_secs);
        self.last_command_secs = Some(now_secs);
        let reply = match command {
            LkCommand::MotorOff => {
                self.on = false;
                self.iq = IqControl::default();
                self.turn_base_rad = libm::trunc(rotor.angle_rad / (2.0 * PI)) * (2.0 * PI);
                LkReply::MotorOff
            }
            LkCommand::MotorStop => {
                self.iq = IqControl::default();
                LkReply::MotorStop
            }
            LkCommand::MotorRun => {
                self.on = true;
                LkReply::MotorRun
            }
            LkCommand::ReadMultiTurnAngle => {
                let centideg = (rotor.angle_rad - self.turn_base_rad) * (18_000.0 / PI);
                // The cast saturates; seven bytes hold ±2^55 anyway.
                LkReply::MultiTurnAngle(MultiTurnAngle::saturating(libm::round(centideg) as i64))
            }
            LkCommand::ReadState1 => LkReply::State1(self.state1(rotor)),
            LkCommand::ClearErrors => {
                // Injected faults are latched conditions that are no longer
                // active, so they clear (V2.36 §2: active ones would not).
                self.errors = ErrorFlags::NONE;
                LkReply::ErrorsCleared(self.state1(rotor))
            }
            LkCommand::ReadState2 => LkReply::State2(self.state2(rotor)),
            LkCommand::Torque(iq) => {
                // Off, the motor still replies but does not act (V2.36 §5).
                if self.on {
                    self.iq = iq;
                }
                LkReply::Torque(self.state2(rotor))
            }
        };
        if self.drop_replies > 0 {
            self.drop_replies -= 1;
            return None;
        }
        Some(reply.to_frame(self.id, self.reply_base))
    }

    /// The input-signal timeout at time `t_secs`: on, and no command for
    /// longer than the timeout since the last one, the motor latches
    /// errorState bit 7 and drives no torque until 0x9B clears it (V2.36 §1,
    /// 输入信号丢失超时).
    pub(super) fn check_input(&mut self, t_secs: f64) {
        if let (Some(timeout), Some(last)) = (self.input_timeout_secs, self.last_command_secs) {
            if self.on && t_secs - last > timeout {
                self.errors = self.errors.union(ErrorFlags::INPUT_TIMEOUT);
            }
        }
    }

    fn temperature_c(&self) -> i8 {
        // The cast saturates at the i8 range.
        libm::round(self.thermal.temperature_c()) as i8
    }

    fn state1(&self, rotor: Rotor) -> State1 {
        // Bus current ≈ electrical power in / bus voltage: copper loss plus
        // mechanical power, never negative (no regeneration modelled).
        let current = self.current_a();
        let power_w =
            self.thermal.copper_loss_w(current) + self.torque_nm() * rotor.omega_out_rad_s;
        let bus_a = (power_w / self.bus_voltage_v).max(0.0);
        State1 {
            temperature_c: self.temperature_c(),
            // Casts saturate; 24 V and a few amperes are far inside.
            voltage_10mv: libm::round(self.bus_voltage_v * 100.0) as i16,
            current_10ma: libm::round(bus_a * 100.0) as i16,
            motor_state: if self.on {
                MotorState::On
            } else {
                MotorState::Off
            },
            errors: self.errors,
        }
    }

    fn state2(&self, rotor: Rotor) -> State2 {
        State2 {
            temperature_c: self.temperature_c(),
            iq_raw: self.applied_iq(),
            speed_dps: self.model.rotor_speed_dps(rotor.omega_out_rad_s),
            encoder: self.encoder(rotor.angle_rad),
        }
    }

    /// The single-turn encoder reading of the rotor angle, floored to whole
    /// counts and offset.
    fn encoder(&self, rotor_rad: f64) -> u16 {
        let per_turn = self.model.counts_per_turn();
        let counts = bowden_core::math::floor(rotor_rad / (2.0 * PI) * per_turn);
        if !counts.is_finite() {
            return self.encoder_offset_counts;
        }
        // The cast saturates; the modulus brings it into the encoder's range.
        let modulus = per_turn as i64;
        let raw = (counts as i64).wrapping_add(i64::from(self.encoder_offset_counts));
        raw.rem_euclid(modulus.max(1)) as u16
    }
}
