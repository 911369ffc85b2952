// The golden digests, shared by the native and the wasm tests: one scenario
// of each model, each controller and each experiment, as links. A change
// here is a change of the simulation's numbers: say why in the commit.
//
// The v=3 links run the calibrated defaults (the fit with the paper's
// stated comparisons as rows, the observer fed the law's number, the load
// left to the law). The v=2 links are read on top of the version-2
// defaults, and introducing v=3 moved none of their digests. The v=1 links are read on top
// of the version-1 defaults, so they keep their meaning (docs/LINKS.md): the
// calibration left all their digests as they were. The plant's own e^{−y}
// (within 2 ulp of libm's) and its 1/ω_St then moved the last bits of the
// runs that slide near rest, and renewed two of the v=1 digests with three
// of the v=2 ones; the Table I numbers did not move at four digits.

/// (link, digest of `run(decode(link))`).
pub const CASES: &[(&str, &str)] = &[
    ("v=3", "be8ffa3c89fe6443"),
    ("v=3&phi_deg=360&ctrl=pid", "856af0f3418c797e"),
    ("v=3&exp=sine&phi_deg=90&load_kg=0.25", "1ac2cc042508effd"),
    ("v=3&ctrl=adaptive&phi_deg=180", "99037b8b6492f137"),
    ("v=2", "900cd8b87a3f1537"),
    ("v=2&model=rigid", "b39761e9deb16279"),
    ("v=2&model=double_integrator", "032983aa08f00b2f"),
    ("v=2&exp=sine&phi_deg=90&ctrl=pid", "7778d3f08d96fec0"),
    (
        "v=2&exp=sweep&phi_deg=360&obs=sto_implicit",
        "f00be3e7a1dbf35a",
    ),
    ("v=2&ctrl=adaptive&phi_deg=180", "589acd306bc150c0"),
    // The rig's feedback timing: the laws see the angle one period old.
    ("v=2&meas_delay=1", "108496e45e810eda"),
    ("v=1", "328dcb7f7ab533cc"),
    ("v=1&model=rigid", "408c5552fa8fab7e"),
    ("v=1&model=double_integrator", "c80097af142a98db"),
    ("v=1&exp=sine&phi_deg=90&ctrl=pid", "19f2275a8fbac82f"),
    (
        "v=1&exp=sweep&phi_deg=360&obs=sto_implicit",
        "2b8526d0cb9ec5f7",
    ),
    (
        "v=1&ctrl=adaptive&phi_deg=180&noise_counts=3&seed=7&gain_units=rad",
        "ad79b2086b36a324",
    ),
];

/// The digest of the default scenario.
#[allow(dead_code)]
pub const DEFAULT_SCENARIO: &str = CASES[0].1;

/// The capstan law (1) fitted back from exact data: F_out at F_in = 5…50 N
/// and φ = 0…360° for μ = 0.12, F0 = 3 N, from μ = 0.3, F0 = 10 N. Its
/// digest is pinned natively and in wasm.
#[allow(dead_code)]
pub fn capstan_fit() -> bowden_core::identify::Fit {
    use bowden_core::identify::{fit, Bounded, FitOptions};
    use bowden_core::plant::friction::capstan_out;
    let mut data = Vec::new();
    for i in 1..=10 {
        for j in 0..=4 {
            let f_in = 5.0 * f64::from(i);
            let phi = f64::from(j) * core::f64::consts::FRAC_PI_2;
            data.push((f_in, phi, capstan_out(f_in, 0.12, phi, 3.0)));
        }
    }
    fit(
        &[
            Bounded::log("mu", 0.01, 1.0),
            Bounded::linear("f0_n", 0.0, 50.0),
        ],
        &[0.3, 10.0],
        FitOptions::default(),
        |p| {
            data.iter()
                .map(|(f_in, phi, out)| capstan_out(*f_in, p[0], *phi, p[1]) - out)
                .collect()
        },
    )
    .expect("valid bounds")
}

/// The digest of [`capstan_fit`].
#[allow(dead_code)]
pub const CAPSTAN_FIT: &str = "12d22fc17a3ddb40";

/// A small calibration of the version-1 model: the cable's stiffness and
/// damping over 4 Halton points and one short descent. Its digest is pinned
/// natively and in wasm, so the calibration gives the same bits everywhere.
#[allow(dead_code)]
pub fn small_calibration() -> bowden_core::calibrate::Calibration {
    bowden_core::calibrate::calibrate(
        &bowden_core::Scenario::defaults_of("1"),
        &small_calibration_options(),
    )
    .expect("valid options")
}

/// The options of [`small_calibration`].
#[allow(dead_code)]
pub fn small_calibration_options() -> bowden_core::calibrate::CalibrationOptions {
    use bowden_core::calibrate::CalibrationOptions;
    use bowden_core::identify::{Bounded, FitOptions};
    CalibrationOptions {
        fit: vec![
            Bounded::log("k_cable_nm_per_rad", 100.0, 2000.0),
            Bounded::log("c_cable_nms_per_rad", 0.01, 2.0),
        ],
        samples: 4,
        descents: 1,
        solver: FitOptions {
            fd_step: 0.1,
            patience: 4,
            tol: 1e-10,
        },
        ..CalibrationOptions::default()
    }
}

/// The digest of [`small_calibration`].
#[allow(dead_code)]
pub const SMALL_CALIBRATION: &str = "7cb8adbcddb989ca";
