//! At the paper's h = 5 ms and gains in radians, the explicit super-twisting
//! observer chatters in a 2-cycle; the implicit one does not.

use bowden_core::{link, run, Metrics};

fn sigma(l: &str) -> f64 {
    let s = link::decode(l).unwrap();
    Metrics::of(&run(&s), &s).sigma_obs_deg_s
}

#[test]
fn implicit_observer_is_quieter_than_explicit_in_radians() {
    let explicit = sigma("v=1&gain_units=rad&obs=sto_explicit&noise_counts=0");
    let implicit = sigma("v=1&gain_units=rad&obs=sto_implicit&noise_counts=0");
    // The explicit 2-cycle: e* = (h k1 / (2 − h k2))² rad, so x̂2 jumps by
    // thousands of deg/s each step; the implicit one stays near the motion.
    assert!(explicit > 1000.0, "{explicit}");
    assert!(implicit < 0.01 * explicit, "{implicit} vs {explicit}");
}

#[test]
fn explicit_two_cycle_amplitude_matches_its_fixed_point() {
    // With y held at 0 and no input, explicit Euler on (15) has the 2-cycle
    // e_{k+1} = −e_k at e* = (h k1 / (2 − h k2))² (control.md §3).
    use bowden_core::observer::{
        StoDiscretisation, SuperTwistingGains, SuperTwistingObserver, VelocityObserver,
    };
    let h = 0.005;
    let g = SuperTwistingGains::default();
    let e_star = (h * g.k1 / (2.0 - h * g.k2)).powi(2);
    // Start one unit off the measurement; the 2-cycle is an attractor.
    let mut o = SuperTwistingObserver::new(g, StoDiscretisation::Explicit, 1.0);
    let mut peak: f64 = 0.0;
    for k in 0..4000 {
        o.observe(0.0);
        o.advance(0.0, h);
        if k > 3000 {
            peak = peak.max(o.position().abs());
        }
    }
    // Not exactly e*: the k3 sign term and k4 perturb the cycle a little.
    assert!((peak - e_star).abs() < 0.2 * e_star, "{peak} vs {e_star}");
}
