//! The continuous-time limit: the whole sampled loop (encoder, observer,
//! twisting law, feedback linearisation, zero-order hold, plant sub-steps)
//! on the pure double integrator approaches the continuous closed loop
//! x1'' = u(x1, x2) of (12)–(13) as the control period shrinks.
#![cfg(not(target_arch = "wasm32"))]

use bowden_core::controller::{Twisting, TwistingGains};
use bowden_core::{link, run};

/// The continuous closed loop from the step's start, integrated with an
/// exact hold over 1 µs (a thousand times finer than any period tried),
/// sampled at `times`: the error x1 − x1d in rad.
fn continuous(times: &[f64], step_rad: f64) -> Vec<f64> {
    let law = Twisting::new(TwistingGains::default());
    let dt = 1e-6;
    let (mut x1, mut x2, mut t) = (-step_rad, 0.0_f64, 0.0_f64);
    times
        .iter()
        .map(|&target| {
            while t + 0.5 * dt < target {
                let u = law.u(x2, x1);
                x1 += dt * (x2 + 0.5 * u * dt);
                x2 += dt * u;
                t += dt;
            }
            x1
        })
        .collect()
}

/// The largest gap, in degrees, between the sampled loop at period `h_ms`
/// and the continuous one over a 2 s step of 60°.
fn gap_deg(h_ms: &str) -> f64 {
    // The nominal model exactly (no rotor beyond the paper's I_m), an ideal
    // encoder, no jitter, the laws on radians, the implicit observer: what is
    // left is sampling.
    let s = link::decode(&format!(
        "v=2&dur_s=2&model=double_integrator&rotor_kgm2=0&obs=sto_implicit&gain_units=rad&cpr=0&noise_counts=0&jitter_ms=0&h_ms={h_ms}&plant_dt_ms=0.01"
    ))
    .expect("a valid link");
    let traj = run(&s);
    let step = 60f64.to_radians();
    let reference = continuous(&traj.t_s, step);
    traj.theta_s_rad
        .iter()
        .zip(&reference)
        .map(|(y, c)| (y - step - c).abs().to_degrees())
        .fold(0.0, f64::max)
}

#[test]
fn the_sampled_loop_approaches_the_continuous_one_as_h_shrinks() {
    let (coarse, fine) = (gap_deg("1"), gap_deg("0.1"));
    // At h = 0.1 ms the whole loop is within a tenth of a degree of the
    // continuous solution over a 60° step, and ten times finer sampling
    // brings it about ten times closer (first order, as a zero-order hold
    // is): at least five.
    assert!(fine < 0.1, "h = 0.1 ms: {fine}°");
    assert!(
        fine < coarse / 5.0,
        "h = 1 ms: {coarse}°, h = 0.1 ms: {fine}°"
    );
}
