//! The closed loop: plant sub-steps under a zero-order hold, controller and
//! observer at the control period.

use alloc::boxed::Box;

use crate::controller::{Twisting, TwistingGains};
use crate::math::deg_to_rad;
use crate::observer::{
    BackwardDifference, StoDiscretisation, SuperTwistingGains, SuperTwistingObserver,
    VelocityObserver,
};
use crate::plant::{DoubleIntegrator, Plant};
use crate::scenario::{ObserverKind, Scenario};
use crate::trajectory::Trajectory;

/// The plant's fixed integration sub-step, s. The control period is split
/// into whole sub-steps no longer than this.
pub const PLANT_DT_SECS: f64 = 1e-4;

/// The inertia of the nominal double integrator, kg·m². With I = 1 the torque
/// and the acceleration have the same number, so (11) reduces to (12).
pub const NOMINAL_INERTIA: f64 = 1.0;

/// Runs `scenario` from rest and records one row per control period,
/// including both ends: `round(dur / h) + 1` rows.
///
/// This is the vertical slice: the nominal double integrator (12) with w = 0,
/// the modified twisting law (18) with feedback linearisation (11), and the
/// chosen velocity observer.
pub fn run(scenario: &Scenario) -> Trajectory {
    let h = scenario.h_secs();
    let periods = libm::round(scenario.dur_s / h) as usize;
    let substeps = libm::ceil(h / PLANT_DT_SECS - 1e-9).max(1.0) as usize;
    let dt = h / substeps as f64;
    // Law units per radian: the laws see angles in degrees or radians.
    let s = scenario.gain_units.per_rad();
    let target_rad = deg_to_rad(scenario.ref_deg);

    let mut plant = DoubleIntegrator::new(NOMINAL_INERTIA);
    let controller = Twisting::new(TwistingGains {
        lambda1: scenario.l1,
        lambda2: scenario.l2,
        alpha: scenario.alpha,
    });
    let y0 = plant.angle_rad() * s;
    let mut observer: Box<dyn VelocityObserver> = match scenario.obs {
        ObserverKind::StoImplicit => Box::new(SuperTwistingObserver::new(
            sto_gains(scenario),
            StoDiscretisation::Implicit,
            y0,
        )),
        ObserverKind::StoExplicit => Box::new(SuperTwistingObserver::new(
            sto_gains(scenario),
            StoDiscretisation::Explicit,
            y0,
        )),
        ObserverKind::Diff => Box::new(BackwardDifference::new(h)),
    };

    let mut traj = Trajectory::with_capacity(periods + 1);
    for k in 0..=periods {
        let t = k as f64 * h;
        // A step from t = 0: x1d = θd, x2d = ẋ2d = 0.
        let (x1d, x2d, x2d_dot) = (target_rad, 0.0, 0.0);
        let y = plant.angle_rad();
        let vel_hat = observer.observe(y * s);
        let u = controller.u(vel_hat - x2d * s, y * s - x1d * s);
        let accel_law = x2d_dot * s + u;
        // (11) on the nominal plant: τ = I (ẋ2d + u). The law's number is used
        // as it is, whatever its units: with `gain_units = deg` that is the
        // paper's convention (degree-valued signals end to end), which is the
        // only reading that lands near Table I (docs/REPRODUCTION.md).
        let tau = plant.nominal_inertia() * accel_law;

        traj.t_s.push(t);
        traj.ref_rad.push(x1d);
        traj.theta_rad.push(y);
        traj.vel_hat_rad_s.push(vel_hat / s);
        traj.tau_nm.push(tau);

        // The observer's input is the acceleration (11) commands on the
        // nominal model (10), τ / I, in the law's units.
        observer.advance(tau / plant.nominal_inertia() * s, h);
        if k < periods {
            for _ in 0..substeps {
                plant.step(tau, dt);
            }
        }
    }
    traj
}

fn sto_gains(scenario: &Scenario) -> SuperTwistingGains {
    SuperTwistingGains {
        k1: scenario.k1,
        k2: scenario.k2,
        k3: scenario.k3,
        k4: scenario.k4,
        eps: scenario.eps,
    }
}
