//! The closed loop: plant sub-steps under a zero-order hold, controller and
//! observer at the control period, one recorded row per period.

use crate::control_loop::{ControlLoop, LoopOutput};
use crate::encoder::{Encoder, Normal};
use crate::experiment::Experiment;
use crate::plant::{AnyPlant, Plant};
use crate::scenario::Scenario;
use crate::trajectory::{Row, Trajectory};

/// The number of control periods and plant sub-steps of a scenario, and the
/// sub-step length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steps {
    /// Control periods; the run records `periods + 1` rows.
    pub periods: usize,
    /// Plant sub-steps per period.
    pub substeps: usize,
    /// The sub-step, s.
    pub dt_secs: f64,
}

impl Steps {
    /// The steps of `scenario`: whole sub-steps no longer than `plant_dt_ms`.
    pub fn of(scenario: &Scenario) -> Self {
        let h = scenario.h_secs();
        let substeps = libm::ceil(h / (scenario.plant_dt_ms * 1e-3) - 1e-9).max(1.0) as usize;
        Self {
            periods: libm::round(scenario.dur_s / h) as usize,
            substeps,
            dt_secs: h / substeps as f64,
        }
    }
}

/// Runs `scenario` from rest at 0 rad.
///
/// Each period k: the encoder reads θs, the control loop (observer,
/// controller, clamp) computes the torque, the row is recorded, and the plant
/// integrates the held torque over the period's sub-steps.
pub fn run(scenario: &Scenario) -> Trajectory {
    run_with(scenario, AnyPlant::from_scenario(scenario))
}

/// Runs `scenario` from rest at `theta0_rad` instead of 0: the simulated
/// twin of a rig run whose arm did not rest at zero when it started. The
/// reference is the experiment's, as on the rig (a step goes to `ref_deg`
/// from wherever the arm is). At 0 it is [`run`], bit for bit.
///
/// ```
/// use bowden_core::{sim, Scenario};
/// let s = Scenario::default();
/// assert_eq!(sim::run_from(&s, 0.0).digest(), sim::run(&s).digest());
/// let from = sim::run_from(&s, -0.5);
/// assert_eq!(from.column("theta_s_rad").unwrap()[0], -0.5);
/// ```
pub fn run_from(scenario: &Scenario, theta0_rad: f64) -> Trajectory {
    run_with(scenario, AnyPlant::at_rest(scenario, theta0_rad))
}

fn run_with(scenario: &Scenario, mut plant: AnyPlant) -> Trajectory {
    let steps = Steps::of(scenario);
    let h = scenario.h_secs();
    let experiment = Experiment::from_scenario(scenario);
    // `seed` and `cpr` are whole numbers within u32 by the parameter table.
    let mut encoder = Encoder::new(
        scenario.cpr as u32,
        scenario.noise_counts,
        scenario.seed as u64,
    );
    let mut jitter = SampleJitter::of(scenario);
    let mut control = ControlLoop::from_scenario(scenario, plant.angle_rad());
    let amps_per_nm = 1.0 / (scenario.kt_nm_per_a * scenario.gear);

    let mut traj = Trajectory::with_capacity(steps.periods + 1);
    let mut position_tau = 0.0;
    let mut late = LateReadings::of(scenario);
    for k in 0..=steps.periods {
        let t = k as f64 * h;
        let reference = experiment.reference(t);
        let read = encoder.read(plant.angle_rad());
        let y = late.as_mut().map_or(read, |l| l.push(read));
        if experiment.is_open_loop() {
            // The sweep: the motor's position mode moves the main joint along
            // the command, sub-step by sub-step; the observers watch. The
            // torque recorded is that of the period just ended.
            let out = control.observe_open_loop(y, position_tau);
            traj.push(row(t, reference.pos_rad, &plant, &out, amps_per_nm));
            if k < steps.periods {
                position_tau = follow_period(&mut plant, &experiment, t, &steps);
            }
            continue;
        }
        let out = control.step(y, reference);
        traj.push(row(t, reference.pos_rad, &plant, &out, amps_per_nm));
        if k < steps.periods {
            let dt = jitter
                .as_mut()
                .map_or(steps.dt_secs, |j| j.next_substep(h, steps.substeps));
            plant.step_many(out.tau_nm, dt, steps.substeps);
        }
    }
    traj
}

/// The readings of the last `meas_delay` periods: the laws see the one that
/// many periods old (the first reading until there are that many).
struct LateReadings {
    ring: [f64; 5],
    delay: usize,
    count: usize,
}

impl LateReadings {
    /// `None` without a delay: the run then uses each reading as it comes,
    /// bit for bit as before the key existed.
    fn of(s: &Scenario) -> Option<Self> {
        // `meas_delay` is a whole number 0–4 by the parameter table.
        let delay = s.meas_delay as usize;
        (delay > 0).then_some(Self {
            ring: [0.0; 5],
            delay: delay.min(4),
            count: 0,
        })
    }

    /// Stores this period's reading and returns the one the laws see.
    fn push(&mut self, y: f64) -> f64 {
        let n = self.ring.len();
        self.ring[self.count % n] = y;
        self.count += 1;
        let newest = self.count - 1;
        let at = newest.saturating_sub(self.delay);
        self.ring[at % n]
    }
}

/// One period of the sweep: the motor's position mode moves the main joint
/// along the command, sub-step by sub-step, from the sample at `t`. Returns
/// the torque of the last sub-step.
#[inline]
fn follow_period(plant: &mut AnyPlant, experiment: &Experiment, t: f64, steps: &Steps) -> f64 {
    let mut tau = 0.0;
    for j in 1..=steps.substeps {
        let command = experiment.sweep_position(t + j as f64 * steps.dt_secs);
        tau = plant.step_position(command, steps.dt_secs);
    }
    tau
}

/// The angles of a sweep (`exp=sweep`) at its samples, without the rest of
/// the run: `each(t, θm, θs)` at every row [`run`] records, with the same
/// bits as its `t_s`, `theta_m_rad` and `theta_s_rad`. In the sweep the
/// motor's position mode drives the plant, so the encoder, the observers
/// and the torque they watch cannot change these; they are not computed.
/// For any other experiment it calls nothing.
///
/// ```
/// use bowden_core::{link, sim};
/// let s = link::decode("v=2&exp=sweep&phi_deg=180&dur_s=2").unwrap();
/// let traj = sim::run(&s);
/// let mut rows = Vec::new();
/// sim::sweep_angles(&s, |t, m, th| rows.push((t, m, th)));
/// assert_eq!(rows.len(), traj.t_s.len());
/// for (i, (t, m, th)) in rows.into_iter().enumerate() {
///     assert_eq!((t, m, th), (traj.t_s[i], traj.theta_m_rad[i], traj.theta_s_rad[i]));
/// }
/// ```
pub fn sweep_angles(scenario: &Scenario, mut each: impl FnMut(f64, f64, f64)) {
    let experiment = Experiment::from_scenario(scenario);
    if !experiment.is_open_loop() {
        return;
    }
    let steps = Steps::of(scenario);
    let h = scenario.h_secs();
    let mut plant = AnyPlant::from_scenario(scenario);
    for k in 0..=steps.periods {
        let t = k as f64 * h;
        each(t, plant.motor_angle_rad(), plant.angle_rad());
        if k < steps.periods {
            follow_period(&mut plant, &experiment, t, &steps);
        }
    }
}

/// When each closed-loop sample is really taken: δ_k after its nominal time
/// k·h, Gaussian with σ = `jitter_ms`, cut at ±0.45 h so that samples keep
/// their order. The first sample is on time. The plant runs in real time
/// between samples; the laws, which count samples, do not know.
struct SampleJitter {
    normal: Normal,
    sigma_secs: f64,
    offset_secs: f64,
}

impl SampleJitter {
    /// `None` without jitter: the run then keeps its fixed sub-step, bit for bit.
    fn of(s: &Scenario) -> Option<Self> {
        (s.jitter_ms > 0.0).then(|| Self {
            // Its own stream, so that jitter does not change the encoder noise.
            normal: Normal::new((s.seed as u64) ^ 0x9e37_79b9_7f4a_7c15),
            sigma_secs: s.jitter_ms * 1e-3,
            offset_secs: 0.0,
        })
    }

    /// The sub-step of the period from this sample to the next.
    fn next_substep(&mut self, h: f64, substeps: usize) -> f64 {
        let limit = 0.45 * h;
        let next = (self.sigma_secs * self.normal.sample()).clamp(-limit, limit);
        let dt = (h + next - self.offset_secs) / substeps as f64;
        self.offset_secs = next;
        dt
    }
}

fn row(t: f64, ref_rad: f64, plant: &AnyPlant, out: &LoopOutput, amps_per_nm: f64) -> Row {
    Row {
        t_s: t,
        ref_rad,
        theta_s_rad: plant.angle_rad(),
        theta_m_rad: plant.motor_angle_rad(),
        omega_s_rad_s: plant.velocity_rad_s(),
        theta_hat_rad: out.pos_hat_rad,
        vel_hat_rad_s: out.vel_hat_rad_s,
        vel_bd_rad_s: out.vel_bd_rad_s,
        tau_nm: out.tau_nm,
        current_a: out.tau_nm * amps_per_nm,
    }
}
