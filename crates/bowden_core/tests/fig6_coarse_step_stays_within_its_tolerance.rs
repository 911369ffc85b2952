//! Fig. 6 runs its slow sines at ten times the link's plant sub-step
//! (`figures::fig6_scenario`). At the defaults, every such ratio stays within
//! the stated tolerance of the same ratio at the link's own sub-step, ten
//! times finer; the faster sines, among them the 2 and 10 Hz ones the
//! calibration trains on, are computed at the link's sub-step, bit for bit.

use bowden_core::figures::{
    amplitude_ratio_pct, amplitude_ratio_scenario, fig6, fig6_at_link_substep, fig6_ratio_pct,
    fig6_scenario, FIG6_FREQS_HZ, FIG6_SLOW_HZ, FIG6_SLOW_SUBSTEP_FACTOR, FIG6_TOLERANCE_PCT,
    PAPER_PHIS_DEG,
};
use bowden_core::link;

/// The worst |coarse − fine| over the slow points, and the points past the
/// tolerance.
fn slow_points_against_the_finer_step(l: &str) -> (f64, Vec<String>) {
    let base = link::decode(l).unwrap();
    let mut worst: f64 = 0.0;
    let mut outside = Vec::new();
    for phi in PAPER_PHIS_DEG {
        for f in FIG6_FREQS_HZ.into_iter().filter(|&f| f <= FIG6_SLOW_HZ) {
            let coarse = fig6_ratio_pct(&base, phi, f);
            let fine = amplitude_ratio_pct(&base, phi, f);
            let off = (coarse - fine).abs();
            worst = worst.max(off);
            if off.is_nan() || off > FIG6_TOLERANCE_PCT {
                outside.push(format!("{l}: φ = {phi}°, {f} Hz: {coarse} against {fine}"));
            }
        }
    }
    (worst, outside)
}

#[test]
fn every_slow_ratio_is_within_the_tolerance_of_the_ten_times_finer_step_at_the_defaults() {
    // The two-mass plant at today's defaults, at the version-2 ones and at
    // the version-1 plant.
    for l in ["v=3", "v=2", "v=1"] {
        let (worst, outside) = slow_points_against_the_finer_step(l);
        assert!(outside.is_empty(), "{outside:#?}");
        // The coarse step does change them: the test compares two different
        // computations, not one with itself.
        assert!(worst > 0.0, "{l}: the coarse step changed nothing");
    }
}

#[test]
fn without_a_cable_every_slow_ratio_is_one_hundred_percent_at_either_step() {
    // The rigid and the double-integrator plants have no cable: θs is θm,
    // so Fig. 6 is flat at 100 % there, coarse step or not, and they say
    // nothing about the coarse step's accuracy.
    for l in ["v=3&model=rigid", "v=3&model=double_integrator"] {
        let base = link::decode(l).unwrap();
        for phi in PAPER_PHIS_DEG {
            for f in FIG6_FREQS_HZ.into_iter().filter(|&f| f <= FIG6_SLOW_HZ) {
                for r in [
                    fig6_ratio_pct(&base, phi, f),
                    amplitude_ratio_pct(&base, phi, f),
                ] {
                    assert!((r - 100.0).abs() < 1e-9, "{l}: φ = {phi}°, {f} Hz: {r}");
                }
            }
        }
    }
}

#[test]
fn the_slow_sines_take_ten_times_the_links_substep_and_the_reference_is_the_link_s_own() {
    let base = link::decode("v=2").unwrap();
    for f in FIG6_FREQS_HZ {
        let exact = amplitude_ratio_scenario(&base, 90.0, f);
        let chosen = fig6_scenario(&base, 90.0, f);
        assert_eq!(exact.plant_dt_ms, base.plant_dt_ms);
        let factor = if f <= FIG6_SLOW_HZ {
            FIG6_SLOW_SUBSTEP_FACTOR
        } else {
            1.0
        };
        assert_eq!(chosen.plant_dt_ms, base.plant_dt_ms * factor, "{f} Hz");
        assert_eq!(chosen.dur_s, exact.dur_s);
        assert_eq!(chosen.h_ms, exact.h_ms);
    }
}

#[test]
fn the_faster_sines_and_the_calibrations_points_keep_their_bits() {
    let base = link::decode("v=2").unwrap();
    let quick = fig6(&base);
    let reference = fig6_at_link_substep(&base);
    for phi in PAPER_PHIS_DEG {
        let name = format!("ratio_phi_{phi}_pct");
        let (q, r) = (
            quick.column(&name).unwrap(),
            reference.column(&name).unwrap(),
        );
        for (i, f) in FIG6_FREQS_HZ.into_iter().enumerate() {
            if f > FIG6_SLOW_HZ {
                assert_eq!(q[i].to_bits(), r[i].to_bits(), "φ = {phi}°, {f} Hz");
            }
        }
        for f in [2.0, 10.0] {
            assert_eq!(
                fig6_ratio_pct(&base, phi, f).to_bits(),
                amplitude_ratio_pct(&base, phi, f).to_bits()
            );
        }
    }
}
