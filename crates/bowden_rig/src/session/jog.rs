//! The jog: a run whose reference is a live target the user moves, inside
//! the angle limits, instead of the scenario's experiment. The controller,
//! the observer and every safety rule of a run are the same; only where the
//! reference comes from differs.
//!
//! A new target is not a step: the reference ramps to it at the rig
//! table's jog speed, so a long move does not ask for the torque limit at
//! once, and the controller's feed-forward sees the ramp's velocity.

use bowden_core::controller::Reference;

/// How long a jog runs before it ends by itself, s: a page left jogging
/// does not hold the motor forever.
pub const JOG_MAX_S: f64 = 600.0;

/// How far inside each angle limit a jog target stays, rad, at most: the
/// limits fault, and a target at a limit would trip it on the smallest
/// overshoot. Never more than a quarter of the span between the limits.
pub const JOG_MARGIN_RAD: f64 = 10.0 * (core::f64::consts::PI / 180.0);

/// What a UI shows of a jog in progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JogReport {
    /// Where the user asked the arm to go, rad (relative to the angle at
    /// arming, like every session angle).
    pub target_rad: f64,
    /// Where the reference is now, on its ramp to the target, rad.
    pub ref_rad: f64,
    /// The lowest target allowed, rad.
    pub min_rad: f64,
    /// The highest target allowed, rad.
    pub max_rad: f64,
    /// One jog step, rad.
    pub step_rad: f64,
}

/// A jog's reference: a ramp at `speed` to the latest target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Jog {
    target_rad: f64,
    pos_rad: f64,
    last_t_s: f64,
    speed_rad_s: f64,
    step_rad: f64,
    min_rad: f64,
    max_rad: f64,
}

impl Jog {
    /// A jog that holds `y0_rad`, the measured angle at its start (the
    /// target is that angle brought inside the range), with targets inside
    /// the limits `angle_min_rad..angle_max_rad` less the margin.
    pub(super) fn new(
        y0_rad: f64,
        angle_min_rad: f64,
        angle_max_rad: f64,
        speed_rad_s: f64,
        step_rad: f64,
    ) -> Self {
        let margin = JOG_MARGIN_RAD.min(0.25 * (angle_max_rad - angle_min_rad));
        let (min_rad, max_rad) = (angle_min_rad + margin, angle_max_rad - margin);
        Self {
            target_rad: y0_rad.clamp(min_rad, max_rad),
            pos_rad: y0_rad,
            last_t_s: 0.0,
            speed_rad_s,
            step_rad,
            min_rad,
            max_rad,
        }
    }

    /// Sets the target, brought inside the range; returns it. A target that
    /// is not a number is refused (`None`) and changes nothing.
    pub(super) fn set_target(&mut self, target_rad: f64) -> Option<f64> {
        if !target_rad.is_finite() {
            return None;
        }
        self.target_rad = target_rad.clamp(self.min_rad, self.max_rad);
        Some(self.target_rad)
    }

    /// Moves the target by `steps` jog steps (negative: down); returns it.
    pub(super) fn step_target(&mut self, steps: f64) -> Option<f64> {
        self.set_target(self.target_rad + steps * self.step_rad)
    }

    /// The reference at `t_s` into the run: the ramp advanced by the time
    /// since the last period, at the jog speed, to the target and no
    /// further.
    pub(super) fn reference(&mut self, t_s: f64) -> Reference {
        let dt = (t_s - self.last_t_s).max(0.0);
        self.last_t_s = t_s;
        let gap = self.target_rad - self.pos_rad;
        let reach = self.speed_rad_s * dt;
        let vel_rad_s = if gap.abs() <= reach {
            self.pos_rad = self.target_rad;
            0.0
        } else {
            self.pos_rad += reach.copysign(gap);
            self.speed_rad_s.copysign(gap)
        };
        Reference {
            pos_rad: self.pos_rad,
            vel_rad_s,
            acc_rad_s2: 0.0,
        }
    }

    pub(super) fn report(&self) -> JogReport {
        JogReport {
            target_rad: self.target_rad,
            ref_rad: self.pos_rad,
            min_rad: self.min_rad,
            max_rad: self.max_rad,
            step_rad: self.step_rad,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bowden_core::math::deg_to_rad;

    #[test]
    fn a_new_target_is_reached_on_a_ramp_at_the_jog_speed() {
        let mut jog = Jog::new(0.0, -1.0, 1.0, 0.5, 0.1);
        jog.set_target(0.2);
        let r = jog.reference(0.1);
        assert!((r.pos_rad - 0.05).abs() < 1e-15 && r.vel_rad_s == 0.5);
        let r = jog.reference(0.5);
        assert_eq!((r.pos_rad, r.vel_rad_s), (0.2, 0.0));
    }

    #[test]
    fn targets_stay_inside_the_limits_less_the_margin() {
        let mut jog = Jog::new(0.0, -deg_to_rad(180.0), deg_to_rad(180.0), 1.0, 0.1);
        assert_eq!(
            jog.set_target(10.0),
            Some(deg_to_rad(180.0) - JOG_MARGIN_RAD)
        );
        assert_eq!(jog.set_target(f64::NAN), None);
        // Narrow limits: a quarter of the span each side.
        let mut narrow = Jog::new(0.0, -0.1, 0.1, 1.0, 0.1);
        assert_eq!(narrow.set_target(1.0), Some(0.05));
    }
}
