//! The tuner's promise: gains that pass the gain check with the λ0 of the
//! whole range, and that are no worse than the paper's at any bend, on
//! noise seeds the search never saw; the same bits however its runs are
//! scheduled.

use bowden_core::gain_check::{check, disturbance_bound_rad_s2};
use bowden_core::tune::{tune, TuneError, TuneOptions, Tuner, ACCEPT};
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

#[test]
fn a_four_angle_tune_passes_the_gain_check_and_beats_the_paper_at_every_bend_on_unseen_seeds() {
    let r = tune(&Scenario::default(), TuneOptions::default(), |_| {}).unwrap();
    assert!(r.gain_check_ok, "{:?}", r.gain_check);
    assert_eq!(r.per_point.len(), 4);
    for p in &r.per_point {
        // Rejected in the search if worse than ACCEPT on the training seeds…
        assert!(
            p.train_score <= ACCEPT,
            "φ = {}: {}",
            p.phi_deg,
            p.train_score
        );
        // …and no worse than the paper's gains on the held-out ones.
        assert!(
            p.never_worse && p.score <= 1.0,
            "φ = {}: {}",
            p.phi_deg,
            p.score
        );
        assert!(p.after.itae_deg_s <= p.before.itae_deg_s);
    }

    // The link, read back, passes the gain check at 360°, where λ0 is largest.
    let tuned = link::decode(&r.link).unwrap();
    let mut at_360 = tuned.clone();
    at_360.phi_deg = 360.0;
    let g = check(&at_360);
    assert!(g.all_hold(), "{:?}", g.first_failure());
    assert!((g.lambda0 - 27.009).abs() < 1e-3, "{}", g.lambda0);

    // Seeds neither trained on nor held out: still no worse at any bend.
    let fresh = [11, 12, 13, 14];
    for s in fresh {
        assert!(!r.train_seeds.contains(&s) && !r.held_out_seeds.contains(&s));
    }
    for phi in [0.0, 120.0, 240.0, 360.0] {
        let paper = Scenario {
            phi_deg: phi,
            ..Scenario::default()
        };
        let mut ours = tuned.clone();
        ours.phi_deg = phi;
        let (before, after) = (mean_itae(&paper, &fresh), mean_itae(&ours, &fresh));
        assert!(after <= before, "φ = {phi}: ITAE {after} > {before}");
    }
}

#[test]
fn the_step_api_gives_the_one_call_tune_bit_for_bit_with_its_runs_done_out_of_order() {
    let options = TuneOptions {
        phis_deg: vec![0.0, 360.0],
        generations: 6,
        seed: 6,
        ..TuneOptions::default()
    };
    let whole = tune(&Scenario::default(), options.clone(), |_| {}).unwrap();

    let mut tuner = Tuner::new(&Scenario::default(), options.clone()).unwrap();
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
        &Scenario::default(),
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
    let err = tune(&Scenario::default(), options, |_| {}).unwrap_err();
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
fn lambda0_is_the_largest_disturbance_bound_over_the_phi_mu_grid_in_each_condition_s_units() {
    let phis = [0.0, 120.0, 240.0, 360.0];
    let mus = [0.05, 0.125, 0.2];
    let mut largest = (0.0, 0.0, 0.0);
    for phi in phis {
        for mu in mus {
            let s = Scenario {
                phi_deg: phi,
                mu,
                ..Scenario::default()
            };
            let b = disturbance_bound_rad_s2(&s);
            if b > largest.0 {
                largest = (b, phi, mu);
            }
        }
    }
    for units in [GainUnits::Radians, GainUnits::Degrees] {
        let options = TuneOptions {
            phis_deg: phis.to_vec(),
            mus: mus.to_vec(),
            units,
            ..TuneOptions::default()
        };
        let (ctrl, obs, at) = Tuner::new(&Scenario::default(), options).unwrap().lambda0();
        // Not at the largest φ and μ: the inertia (8) grows with e^{μφ} too.
        assert_eq!((at.phi_deg, at.mu), (largest.1, largest.2));
        assert_ne!((at.phi_deg, at.mu), (360.0, 0.2));
        // (14) compares λ1 with the bound in rad/s² in either units (the
        // law's output is applied as it is); (19) takes it in the law's.
        assert_eq!(ctrl, largest.0);
        assert_eq!(obs, largest.0 * units.per_rad());
    }
}
