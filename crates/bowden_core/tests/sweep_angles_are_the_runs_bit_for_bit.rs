//! `sim::sweep_angles` runs only the plant of a sweep, without the encoder,
//! the observers and the recording, for Fig. 6's amplitude ratios. Its
//! angles must be the full run's to the bit, or the figure and the
//! calibration would move.

use bowden_core::figures::{fig6_scenario, FIG6_FREQS_HZ, PAPER_PHIS_DEG};
use bowden_core::{link, run, sim, Scenario};

/// The rows of `sim::sweep_angles(s)` that differ from `run(s)`'s, and how
/// many rows each gave.
fn mismatches(s: &Scenario) -> (Vec<usize>, usize, usize) {
    let traj = run(s);
    let mut rows = Vec::new();
    sim::sweep_angles(s, |t, m, th| rows.push((t, m, th)));
    let wrong = rows
        .iter()
        .enumerate()
        .filter(|(i, (t, m, th))| {
            traj.t_s.get(*i).map(|v| v.to_bits()) != Some(t.to_bits())
                || traj.theta_m_rad.get(*i).map(|v| v.to_bits()) != Some(m.to_bits())
                || traj.theta_s_rad.get(*i).map(|v| v.to_bits()) != Some(th.to_bits())
        })
        .map(|(i, _)| i)
        .collect();
    (wrong, rows.len(), traj.t_s.len())
}

#[test]
fn every_fig6_run_gives_the_same_angles_as_the_full_run() {
    let base = link::decode("v=2").unwrap();
    for phi in PAPER_PHIS_DEG {
        for f in FIG6_FREQS_HZ {
            let (wrong, n, full) = mismatches(&fig6_scenario(&base, phi, f));
            assert_eq!(n, full, "φ = {phi}°, {f} Hz: row count");
            assert!(wrong.is_empty(), "φ = {phi}°, {f} Hz: rows {wrong:?}");
        }
    }
}

#[test]
fn a_chirp_with_noise_jitter_and_each_model_gives_the_same_angles_as_the_full_run() {
    for l in [
        "v=2&exp=sweep&phi_deg=360&obs=sto_implicit",
        "v=2&exp=sweep&phi_deg=90&noise_counts=3&jitter_ms=0.5&seed=9",
        "v=1&exp=sweep&phi_deg=180",
        "v=2&exp=sweep&model=rigid&phi_deg=180",
        "v=2&exp=sweep&model=double_integrator",
    ] {
        let (wrong, n, full) = mismatches(&link::decode(l).unwrap());
        assert_eq!(n, full, "{l}: row count");
        assert!(wrong.is_empty(), "{l}: rows {wrong:?}");
    }
}

#[test]
fn another_experiment_gives_no_angles() {
    let mut calls = 0;
    sim::sweep_angles(&link::decode("v=2").unwrap(), |_, _, _| calls += 1);
    assert_eq!(calls, 0);
}
