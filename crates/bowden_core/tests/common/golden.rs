// The golden digests, shared by the native and the wasm tests: one scenario
// of each model, each controller and each experiment, as links. A change
// here is a change of the simulation's numbers: say why in the commit.

/// (link, digest of `run(decode(link))`).
pub const CASES: &[(&str, &str)] = &[
    ("v=1", "fef74749db8d9b26"),
    ("v=1&model=rigid", "6c716cc222c8f12a"),
    ("v=1&model=double_integrator", "33b898d1f8b69c97"),
    ("v=1&exp=sine&phi_deg=90&ctrl=pid", "113139126c547413"),
    (
        "v=1&exp=sweep&phi_deg=360&obs=sto_implicit",
        "92c5f7ce4da5bebd",
    ),
    (
        "v=1&ctrl=adaptive&phi_deg=180&noise_counts=3&seed=7&gain_units=rad",
        "479a24ce48f2126b",
    ),
];

/// The digest of the default scenario.
#[allow(dead_code)]
pub const DEFAULT_SCENARIO: &str = CASES[0].1;
