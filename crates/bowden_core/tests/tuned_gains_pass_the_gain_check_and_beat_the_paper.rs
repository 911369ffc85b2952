//! The tuner's promise: gains that pass the gain check with the λ0 of the
//! whole range, and that are no worse than the paper's at any bend, on
//! noise seeds the search never saw; the same bits however its runs are
//! scheduled. The runs are on the version-2 defaults (`v=2` links keep
//! them), the plant the tuner's figures in docs/TUNE.md were measured on.

use bowden_core::gain_check::{check, disturbance_bound_rad_s2};
use bowden_core::tune::{tune, TuneError, TuneOptions, Tuner};
use bowden_core::GainUnits;
use bowden_core::{link, run, Metrics, Scenario};

fn mean_itae(s: &Scenario, seeds: &[u32]) -> f64 {
    seeds
        .iter()
        .map(|&seed| {
            let mut s = s.clone();
            s.seed = f64::from(seed);
            Metrics::of(&run(&s), &s).itae_deg_s
        })
        .sum::<f64>()
        / seeds.len() as f64
}

/// The gain check of `tuned` at `phi_deg`, λ0 derived there.
fn holds_at(tuned: &Scenario, phi_deg: f64) -> bool {
    let mut s = tuned.clone();
    s.phi_deg = phi_deg;
    check(&s).all_hold()
}

#[test]
fn a_four_angle_tune_passes_the_gain_check_and_beats_the_paper_at_every_bend_and_between_on_unseen_seeds(
) {
    let r = tune(&Scenario::defaults_of("2"), TuneOptions::default(), |_| {}).unwrap();
    assert!(r.gain_check_ok, "{:?}", r.gain_check);
    let at = |bend: bool| -> Vec<f64> {
        r.per_point
            .iter()
            .filter(|p| p.held_out_bend == bend)
            .map(|p| p.phi_deg)
            .collect()
    };
    assert_eq!(at(false), [0.0, 120.0, 240.0, 360.0]);
    // The held-out bends: the midpoints, never run by the search.
    assert_eq!(at(true), [60.0, 180.0, 300.0]);
    for p in &r.per_point {
        // No worse than the paper's gains on the held-out seeds, at the
        // grid points and between them.
        assert!(
            p.never_worse && p.score <= 1.0,
            "φ = {}: {}",
            p.phi_deg,
            p.score
        );
        assert!(
            p.after.itae_deg_s <= p.before.itae_deg_s,
            "φ = {}",
            p.phi_deg
        );
        // The training scores exist only where the search ran, and the
        // mean of the seeds is at most their worst.
        match (p.held_out_bend, p.train_score, p.train_mean) {
            (false, Some(worst), Some(mean)) => {
                assert!(mean <= worst, "φ = {}: {mean} > {worst}", p.phi_deg)
            }
            (true, None, None) => {}
            other => panic!("φ = {}: {other:?}", p.phi_deg),
        }
    }
    assert!(r.never_worse());
    // Like with like: the training seeds' mean aggregated as the held-out
    // score is (the worst point, `--over worst`).
    let worst_mean = r
        .per_point
        .iter()
        .filter_map(|p| p.train_mean)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(r.train_mean_score, worst_mean);
    assert!(r.train_mean_score <= r.train_score);
    assert!(r.held_out_bends_score.is_some_and(|s| s <= 1.0));

    // The link, read back, passes the gain check at 360°, where λ0 is
    // largest, and at every degree between the grid points.
    let tuned = link::decode(&r.link).unwrap();
    let mut at_360 = tuned.clone();
    at_360.phi_deg = 360.0;
    let g = check(&at_360);
    assert!(g.all_hold(), "{:?}", g.first_failure());
    assert!((g.lambda0 - 27.009).abs() < 1e-3, "{}", g.lambda0);
    for phi in 0..=360 {
        assert!(holds_at(&tuned, f64::from(phi)), "φ = {phi}");
    }

    // Seeds neither trained on nor held out, at bends that are neither grid
    // points nor held-out bends: still no worse, seed by seed on average.
    let fresh = [11, 12, 13, 14];
    for s in fresh {
        assert!(!r.train_seeds.contains(&s) && !r.held_out_seeds.contains(&s));
    }
    // They are different noise: the paper's gains differ from seed to seed.
    let one = |seed: u32| mean_itae(&Scenario::defaults_of("2"), &[seed]);
    assert_ne!(one(11), one(12));
    for phi in [30.0, 90.0, 150.0, 210.0, 270.0, 330.0] {
        let paper = Scenario {
            phi_deg: phi,
            ..Scenario::defaults_of("2")
        };
        let mut ours = tuned.clone();
        ours.phi_deg = phi;
        let ratio = fresh
            .iter()
            .map(|&seed| mean_itae(&ours, &[seed]) / mean_itae(&paper, &[seed]))
            .sum::<f64>()
            / fresh.len() as f64;
        assert!(ratio <= 1.0, "φ = {phi}: ITAE ratio {ratio}");
    }
}

#[test]
fn a_tune_over_a_range_whose_bound_peaks_between_its_points_passes_the_gain_check_between_them() {
    // At the calibrated defaults the bound peaks near μφ = 0.785 rad: 450°
    // at μ = 0.1, between the grid points 240° and 480°.
    let options = TuneOptions {
        phis_deg: vec![240.0, 480.0],
        ..TuneOptions::default()
    };
    let r = tune(&Scenario::defaults_of("2"), options, |_| {}).unwrap();
    let bound = |phi_deg: f64| {
        disturbance_bound_rad_s2(&Scenario {
            phi_deg,
            ..Scenario::defaults_of("2")
        })
    };
    assert!(
        (r.worst_point.phi_deg - 450.0).abs() < 1.0,
        "{:?}",
        r.worst_point
    );
    assert!(r.lambda0_ctrl > bound(240.0) && r.lambda0_ctrl > bound(480.0));
    assert!(r.lambda0_ctrl >= bound(450.0));
    assert!(r.gain_check_ok, "{:?}", r.gain_check);
    // The tuned link passes the gain check at 450° and at every quarter
    // degree of the range, not only at its two points.
    let tuned = link::decode(&r.link).unwrap();
    assert!(holds_at(&tuned, 450.0));
    for i in 0..=960 {
        let phi = 240.0 + f64::from(i) / 4.0;
        assert!(holds_at(&tuned, phi), "φ = {phi}");
    }
    // The held-out bend between them is reported and no worse.
    let between: Vec<_> = r.per_point.iter().filter(|p| p.held_out_bend).collect();
    assert_eq!(between.len(), 1);
    assert_eq!(between[0].phi_deg, 360.0);
    assert!(between[0].never_worse, "{}", between[0].score);
}

#[test]
fn the_step_api_gives_the_one_call_tune_bit_for_bit_with_its_runs_done_out_of_order() {
    let options = TuneOptions {
        phis_deg: vec![0.0, 360.0],
        generations: 6,
        seed: 6,
        ..TuneOptions::default()
    };
    let whole = tune(&Scenario::defaults_of("2"), options.clone(), |_| {}).unwrap();

    let mut tuner = Tuner::new(&Scenario::defaults_of("2"), options.clone()).unwrap();
    let mut steps = 0;
    while !tuner.is_done() {
        // As a page's workers might: last first, each from its link.
        let links = tuner.pending_links();
        let mut metrics: Vec<Metrics> = links
            .iter()
            .rev()
            .map(|l| {
                let s = link::decode(l).unwrap();
                Metrics::of(&run(&s), &s)
            })
            .collect();
        metrics.reverse();
        tuner.tell(&metrics).unwrap();
        steps += 1;
        assert_eq!(tuner.progress().step, steps);
    }
    assert_eq!(steps, tuner.steps());
    let stepped = tuner.outcome().unwrap();
    assert_eq!(stepped.link, whole.link);
    assert_eq!(stepped.train_score.to_bits(), whole.train_score.to_bits());
    assert_eq!(
        stepped.held_out_score.to_bits(),
        whole.held_out_score.to_bits()
    );

    // Another seed searches elsewhere.
    let other = tune(
        &Scenario::defaults_of("2"),
        TuneOptions { seed: 2, ..options },
        |_| {},
    )
    .unwrap();
    assert_ne!(other.link, whole.link);
}

#[test]
fn a_search_too_short_to_beat_the_paper_everywhere_says_where_it_fell_short() {
    // Generation 0 alone, of the paper's gains moved onto the gain check's
    // bounds: not 5 % better at every bend.
    let options = TuneOptions {
        generations: 0,
        offspring: 1,
        ..TuneOptions::default()
    };
    let err = tune(&Scenario::defaults_of("2"), options, |_| {}).unwrap_err();
    assert!(matches!(err, TuneError::NoImprovement { .. }), "{err}");
    assert!(!err.is_bad_input());
    assert!(
        err.to_string().contains("at every point; the best scored"),
        "{err}"
    );
}

#[test]
fn a_range_where_no_gains_in_the_table_can_pass_is_refused_before_any_run() {
    // A light joint with a stiff bearing: a bound of thousands of rad/s²,
    // beyond λ1's table maximum of 1000, whatever the units.
    let base = link::decode("v=2&im_kgm2=0.000001&is_kgm2=0.0001&coulomb0_nm=0.5").unwrap();
    let options = TuneOptions {
        phis_deg: vec![0.0, 90.0],
        ..TuneOptions::default()
    };
    let err = Tuner::new(&base, options).unwrap_err();
    assert!(matches!(err, TuneError::Infeasible { .. }), "{err}");
    let text = err.to_string();
    assert!(
        text.contains("the disturbance bound at φ = 90°, μ = 0.1") && text.contains("`l1` = 5909"),
        "{text}"
    );
    assert!(!text.contains('\n'));
}

#[test]
fn lambda0_is_the_largest_disturbance_bound_over_the_whole_phi_mu_box_in_each_condition_s_units() {
    let bound = |phi_deg: f64, mu: f64| {
        disturbance_bound_rad_s2(&Scenario {
            phi_deg,
            mu,
            ..Scenario::defaults_of("2")
        })
    };
    // `--phi 0:720:3` (the base's μ = 0.1), where 450° lies between the
    // grid points; `--phi 0:360:4 --mu 0.05:0.2`, where μ = 0.125 at 360°
    // does: the bound at each is above the grid's largest.
    for (phis, mus, between) in [
        (vec![0.0, 360.0, 720.0], vec![], (450.0, 0.1)),
        (
            vec![0.0, 120.0, 240.0, 360.0],
            vec![0.05, 0.2],
            (360.0, 0.125),
        ),
    ] {
        let grid_mus = if mus.is_empty() {
            vec![0.1]
        } else {
            mus.clone()
        };
        let grid_largest = phis
            .iter()
            .flat_map(|&phi| grid_mus.iter().map(move |&mu| bound(phi, mu)))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(bound(between.0, between.1) > grid_largest, "{between:?}");
        // A dense sampling of the box: every degree, every 0.005 of μ.
        let (mu_lo, mu_hi) = (grid_mus[0], grid_mus[grid_mus.len() - 1]);
        let mu_steps = ((mu_hi - mu_lo) / 0.005).round() as u32;
        let mut dense = f64::NEG_INFINITY;
        for phi in 0..=phis[phis.len() - 1] as u32 {
            for j in 0..=mu_steps {
                let mu = mu_lo + (mu_hi - mu_lo) * f64::from(j) / f64::from(mu_steps.max(1));
                dense = dense.max(bound(f64::from(phi), mu));
            }
        }
        for units in [GainUnits::Radians, GainUnits::Degrees] {
            let options = TuneOptions {
                phis_deg: phis.clone(),
                mus: mus.clone(),
                units,
                ..TuneOptions::default()
            };
            let (ctrl, obs, at) = Tuner::new(&Scenario::defaults_of("2"), options)
                .unwrap()
                .lambda0();
            // The largest over the box, not over the grid: at the point
            // named, above the in-between point and every sampled one.
            assert_eq!(ctrl, bound(at.phi_deg, at.mu));
            assert!(ctrl > grid_largest, "{ctrl} {grid_largest}");
            assert!(ctrl >= bound(between.0, between.1), "{ctrl} at {at:?}");
            assert!(ctrl >= dense, "{ctrl} < {dense}");
            assert!((ctrl - 27.4427).abs() < 1e-4, "{ctrl}");
            // (14) compares λ1 with the bound in rad/s² in either units
            // (the law's output is applied as it is); (19) takes it in the
            // law's.
            assert_eq!(obs, ctrl * units.per_rad());
        }
    }

    // Where the bound only grows over the range, λ0 is at its largest
    // grid point: the default 0–360° at μ = 0.1.
    let (ctrl, _, at) = Tuner::new(&Scenario::defaults_of("2"), TuneOptions::default())
        .unwrap()
        .lambda0();
    assert_eq!((at.phi_deg, at.mu), (360.0, 0.1));
    assert_eq!(ctrl, bound(360.0, 0.1));
}
