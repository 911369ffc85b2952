// The golden digests, shared by the native and the wasm tests: one scenario
// of each model, each controller and each experiment, as links. A change
// here is a change of the simulation's numbers: say why in the commit.

/// (link, digest of `run(decode(link))`).
pub const CASES: &[(&str, &str)] = &[
    ("v=1", "328dcb7f7ab533cc"),
    ("v=1&model=rigid", "408c5552fa8fab7e"),
    ("v=1&model=double_integrator", "c80097af142a98db"),
    ("v=1&exp=sine&phi_deg=90&ctrl=pid", "19f2275a8fbac82f"),
    (
        "v=1&exp=sweep&phi_deg=360&obs=sto_implicit",
        "e1434706fcb9fa79",
    ),
    (
        "v=1&ctrl=adaptive&phi_deg=180&noise_counts=3&seed=7&gain_units=rad",
        "0b6564aaf076e681",
    ),
];

/// The digest of the default scenario.
#[allow(dead_code)]
pub const DEFAULT_SCENARIO: &str = CASES[0].1;
