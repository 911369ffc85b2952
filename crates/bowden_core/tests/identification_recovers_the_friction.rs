//! `exp=ident` recordings, simulated with known friction and read back
//! through the CSV the CLI writes, with an encoder's quantisation and noise
//! on the angle: the identifier recovers μ, F0 and the viscous terms.

use bowden_core::export::csv_of_run;
use bowden_core::ident::{identify, parse_csv, IdentError, DEFAULT_FIT};
use bowden_core::{link, run};

/// The truth the recordings are made with: every value away from its default.
const TRUTH: &str = "mu=0.15&f0_n=8&visc0_nms_per_rad=0.01&visc1_nms_per_rad=0.02";

/// A recording of `link` as `bowden run --format csv` writes it, with the
/// angle column rounded to a 0.01° encoder and given ±0.005° of uniform
/// noise (a fixed-seed generator).
fn recording(link_text: &str, seed: u64) -> String {
    let s = link::decode(link_text).unwrap();
    let text = csv_of_run(&s, &run(&s));
    let mut state = seed;
    let mut noise = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.01
    };
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        if i < 2 {
            out.push_str(line);
        } else {
            let mut f: Vec<String> = line.split(',').map(String::from).collect();
            let theta: f64 = f[2].parse().unwrap();
            f[2] = format!("{}", (theta / 0.01).round() * 0.01 + noise());
            out.push_str(&f.join(","));
        }
        out.push('\n');
    }
    out
}

/// What the identifier is told of a file: everything but the friction.
fn told(phi: u32) -> String {
    format!("v=2&model=rigid&exp=ident&dur_s=17&jitter_ms=0&phi_deg={phi}")
}

#[test]
fn two_bends_recover_mu_f0_and_the_viscous_terms_within_ten_percent() {
    let runs: Vec<_> = [90, 270]
        .into_iter()
        .map(|phi| {
            let text = recording(&format!("{}&{TRUTH}", told(phi)), u64::from(phi));
            let data = parse_csv("run.csv", &text).unwrap();
            ("run.csv", data, link::decode(&told(phi)).unwrap())
        })
        .collect();
    let refs: Vec<_> = runs
        .iter()
        .map(|(n, d, s)| (*n, d.clone(), s.clone()))
        .collect();
    let id = identify(&refs, &DEFAULT_FIT).unwrap();
    let get = |k: &str| id.params.iter().find(|(key, _)| key == k).unwrap().1;
    for (key, truth) in [
        ("mu", 0.15),
        ("f0_n", 8.0),
        ("visc0_nms_per_rad", 0.01),
        ("visc1_nms_per_rad", 0.02),
    ] {
        let got = get(key);
        assert!(
            (got - truth).abs() <= 0.1 * truth,
            "{key}: {got} against {truth} ({id:?})"
        );
        let (_, [lo, hi]) = id.ci95.iter().find(|(k, _)| k == key).unwrap();
        assert!(
            lo <= &got && &got <= hi,
            "{key}: {got} outside its interval [{lo}, {hi}]"
        );
    }
    // The link re-simulates the first recording with what was identified.
    let s = link::decode(&id.link).unwrap();
    assert_eq!(s.phi_deg, 90.0);
    assert!((s.mu - get("mu")).abs() < 1e-12);
    assert!(id.residual_rms_deg < 1.0, "{}", id.residual_rms_deg);
}

#[test]
fn bad_recordings_are_refused_naming_the_line_or_the_column() {
    let e = parse_csv("a.csv", "t_s,theta_deg\n0,1\n").unwrap_err();
    assert_eq!(
        e.to_string(),
        "a.csv: no column tau_cmd_nm or tau_nm; the header is `t_s,theta_deg`"
    );
    let rows: String = (0..60)
        .map(|i| format!("{},0,0\n", f64::from(i) * 0.005))
        .collect();
    let e = parse_csv(
        "b.csv",
        &format!("t_s,theta_deg,tau_nm\n{}0.1,NaN,0\n", rows),
    )
    .unwrap_err();
    assert!(
        matches!(e, IdentError::TimeNotIncreasing { line: 62, .. }),
        "{e}"
    );
    let e = parse_csv("c.csv", &format!("t_s,theta_deg,tau_nm\n{}9,NaN,0\n", rows)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "c.csv, line 62: `theta_deg` is not a finite number"
    );
    let e = parse_csv("d.csv", "t_s,theta_deg,tau_nm\n0,0,0\n0.005,0,0\n").unwrap_err();
    assert_eq!(
        e.to_string(),
        "d.csv: 2 rows; an identification needs at least 50"
    );
    let still = parse_csv("e.csv", &format!("t_s,theta_deg,tau_nm\n{rows}")).unwrap();
    let s = link::decode("v=2").unwrap();
    let e = identify(&[("e.csv", still.clone(), s.clone())], &["mu"]).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("e.csv: the angle never moves faster than"),
        "{e}"
    );
    let e = identify(&[("e.csv", still.clone(), s.clone())], &["kp"]).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("cannot fit `kp`; allowed: mu, f0_n"),
        "{e}"
    );
    assert_eq!(
        identify(&[("e.csv", still, s)], &[]).unwrap_err(),
        IdentError::EmptyFit
    );
}
