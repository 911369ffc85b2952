//! The parameter table: the single source of truth for every tunable number.
//!
//! Each entry carries its key, unit, default, range and a short doc with the
//! paper's equation number. Validation, link keys, CLI `--set` keys and the
//! page's controls are all generated from [`PARAMS`]; nothing else restates a
//! default or a range.

/// What values a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "type", rename_all = "snake_case"))]
pub enum ParamKind {
    /// A real number in `[min, max]`.
    Number {
        /// The default value.
        default: f64,
        /// The smallest allowed value.
        min: f64,
        /// The largest allowed value.
        max: f64,
        /// A sensible slider step for the page.
        step: f64,
    },
    /// One of a fixed list of names.
    Choice {
        /// The allowed names, in display order.
        options: &'static [&'static str],
        /// The default name.
        default: &'static str,
    },
}

/// One row of the parameter table.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ParamSpec {
    /// The key used in links, `--set` and the page, e.g. `phi_deg`.
    pub key: &'static str,
    /// A human label for the page.
    pub label: &'static str,
    /// The unit as shown to people, e.g. `deg`, or `""` for a pure number.
    pub unit: &'static str,
    /// The group the page shows it in.
    pub group: &'static str,
    /// Allowed values and the default.
    pub kind: ParamKind,
    /// The paper's equation or section, e.g. `(13)`, or `""`.
    pub equation: &'static str,
    /// One or two sentences: what it is and what it usually is.
    pub doc: &'static str,
}

impl ParamSpec {
    /// The row for `key`, if there is one.
    pub fn find(key: &str) -> Option<&'static ParamSpec> {
        PARAMS.iter().find(|p| p.key == key)
    }
}

const fn number(default: f64, min: f64, max: f64, step: f64) -> ParamKind {
    ParamKind::Number {
        default,
        min,
        max,
        step,
    }
}

/// Every parameter, in the canonical order used by links.
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        key: "dur_s",
        label: "Duration",
        unit: "s",
        group: "experiment",
        kind: number(3.0, 0.05, 60.0, 0.05),
        equation: "",
        doc: "Simulated time. Capped at 60 s so that no link can hang the page or the CLI.",
    },
    ParamSpec {
        key: "ref_deg",
        label: "Step reference θd",
        unit: "deg",
        group: "experiment",
        kind: number(60.0, -720.0, 720.0, 1.0),
        equation: "Sec. V-C",
        doc: "Target angle of the step. The paper steps the secondary joint to 60°.",
    },
    ParamSpec {
        key: "l1",
        label: "λ1",
        unit: "",
        group: "controller",
        kind: number(4.0, 0.0, 1000.0, 0.1),
        equation: "(13)",
        doc: "Velocity gain of the modified twisting law. The paper uses 4 (6 in Fig. 11). Must exceed λ0 (Theorem 1).",
    },
    ParamSpec {
        key: "l2",
        label: "λ2",
        unit: "",
        group: "controller",
        kind: number(40.0, 0.0, 10000.0, 1.0),
        equation: "(13)",
        doc: "Position gain of the modified twisting law. The paper uses 40.",
    },
    ParamSpec {
        key: "alpha",
        label: "α",
        unit: "",
        group: "controller",
        kind: number(0.5, 0.01, 0.99, 0.01),
        equation: "(13), (16)",
        doc: "Homogeneity exponent in (0, 1); the law is continuous and finite-time. (16) ties it to the observer: α = 1 − ε. The paper uses 0.5.",
    },
    ParamSpec {
        key: "obs",
        label: "Velocity observer",
        unit: "",
        group: "observer",
        kind: ParamKind::Choice {
            options: &["sto_implicit", "sto_explicit", "diff"],
            default: "sto_implicit",
        },
        equation: "(15)",
        doc: "sto_implicit: super-twisting observer, implicit Euler (chattering-free at h = 5 ms). sto_explicit: the same observer by explicit Euler, as the paper apparently ran it. diff: backward difference of the measurement.",
    },
    ParamSpec {
        key: "k1",
        label: "k1",
        unit: "",
        group: "observer",
        kind: number(950.0, 0.0, 100000.0, 1.0),
        equation: "(15), (19)",
        doc: "Gain of the |e|^ε term of the super-twisting observer. The paper uses 950 (600 in Fig. 11).",
    },
    ParamSpec {
        key: "k2",
        label: "k2",
        unit: "",
        group: "observer",
        kind: number(60.0, 0.0, 100000.0, 1.0),
        equation: "(15), (19)",
        doc: "Linear position-error gain of the observer; (19) asks k2 > 1. The paper uses 60.",
    },
    ParamSpec {
        key: "k3",
        label: "k3",
        unit: "",
        group: "observer",
        kind: number(12.0, 0.0, 100000.0, 0.1),
        equation: "(15), (19)",
        doc: "Gain of the sign term in the velocity update. The paper uses 12.",
    },
    ParamSpec {
        key: "k4",
        label: "k4",
        unit: "",
        group: "observer",
        kind: number(3400.0, 0.0, 1000000.0, 10.0),
        equation: "(15), (19)",
        doc: "Linear gain of the velocity update. The paper uses 3400.",
    },
    ParamSpec {
        key: "eps",
        label: "ε",
        unit: "",
        group: "observer",
        kind: number(0.5, 0.5, 2.0 / 3.0, 0.01),
        equation: "(15), (16)",
        doc: "Exponent of the observer's nonlinear term, in [1/2, 2/3] by (16). 1/2 is the classic super-twisting observer.",
    },
    ParamSpec {
        key: "gain_units",
        label: "Gain units",
        unit: "",
        group: "observer",
        kind: ParamKind::Choice {
            options: &["deg", "rad"],
            default: "deg",
        },
        equation: "Sec. V-C",
        doc: "The laws have fractional powers, so the same gains act differently on angles in degrees and in radians. deg: the laws see angles in degrees, as the paper's implementation evidently did. rad: SI throughout.",
    },
    ParamSpec {
        key: "h_ms",
        label: "Control period h",
        unit: "ms",
        group: "sampling",
        kind: number(5.0, 0.1, 50.0, 0.1),
        equation: "Sec. V-C",
        doc: "Period of the controller and observer, with zero-order hold of the command. The rig runs at 200 Hz, h = 5 ms.",
    },
];
