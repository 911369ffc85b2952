//! The gain conditions of Theorems 1 and 2: (14), (16) and (19).

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::plant::friction::effective_inertia;
use crate::plant::PlantParams;
use crate::scenario::{Lambda0Source, ObserverKind, Scenario};

/// One inequality, evaluated.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Condition {
    /// The paper's equation, e.g. `(19)`.
    pub equation: &'static str,
    /// The inequality in symbols, e.g. `k3 > λ0·k1/k2`.
    pub inequality: &'static str,
    /// Whether it holds.
    pub holds: bool,
    /// The inequality with the numbers, e.g. `12 > 18.1 fails`.
    pub detail: String,
}

/// The outcome of the gain check.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct GainCheck {
    /// λ0 in the observer's units (law units per s²).
    pub lambda0: f64,
    /// Whether λ0 was derived from the plant or given.
    pub lambda0_derived: bool,
    /// Every condition, in the paper's order.
    pub conditions: Vec<Condition>,
}

impl GainCheck {
    /// True when every condition holds.
    pub fn all_hold(&self) -> bool {
        self.conditions.iter().all(|c| c.holds)
    }

    /// The first failing condition, if any.
    pub fn first_failure(&self) -> Option<&Condition> {
        self.conditions.iter().find(|c| !c.holds)
    }
}

/// The bound of the disturbance w of (12) at the bending angle `phi_deg`,
/// with the viscous term neglected as in Fig. 2, in rad/s².
///
/// Fig. 2's w = I⁻¹ F0 (1 − e^{μφ}) r_m, with the plant's whole Coulomb
/// friction at rest in place of the F0 term alone (the two are the same for
/// a plant with no pretension friction and no bend-independent friction,
/// the paper's). For the paper's plant it grows with φ, so it is also the
/// bound over [0, φ]. With pretension friction it need not: it depends on
/// μ and φ only through g = e^{μφ}, and the effective inertia (8) grows
/// with g too, so it can peak inside a range
/// ([`disturbance_bound_turning_points`]; at the calibrated defaults near
/// μφ ≈ 0.79 rad).
pub fn disturbance_bound_rad_s2(s: &Scenario) -> f64 {
    let p = PlantParams::from_scenario(s);
    let inertia = effective_inertia(s.im_kgm2, s.is_kgm2, s.rm_m, s.rs_m, s.mu, p.phi_rad);
    p.static_coulomb_nm() / inertia
}

/// The values of μφ (rad) where [`disturbance_bound_rad_s2`] of `s`'s plant
/// (whatever its μ and φ) has a turning point, as a function of μφ: at most
/// two, smallest first.
///
/// The bound is B(g) = (A (g − 1) + C (1 − 1/g) + D) / (a + b g) with
/// g = e^{μφ}, A = F0 r_m, C = 2 c_pre T_pre r_s (the pretension friction),
/// D the bend-independent Coulomb friction, a = I_m and b = (r_m/r_s) I_s.
/// B′(g) = 0 is, times g² (a + b g)², the quadratic
/// (A (a + b) − b (C + D)) g² + 2 b C g + C a = 0; so over any range of μφ
/// the bound is largest at an end or at one of these points. Without
/// pretension friction (C = 0) there are none: B is monotone in g.
///
/// ```
/// use bowden_core::gain_check::{disturbance_bound_rad_s2, disturbance_bound_turning_points};
/// use bowden_core::Scenario;
/// // The calibrated defaults: one peak, near μφ = 0.79 rad (452° at μ = 0.1).
/// let peaks = disturbance_bound_turning_points(&Scenario::default());
/// assert_eq!(peaks.len(), 1);
/// let at = |phi_deg: f64| disturbance_bound_rad_s2(&Scenario { phi_deg, ..Scenario::default() });
/// let peak_deg = peaks[0] / 0.1 * 180.0 / core::f64::consts::PI;
/// assert!(at(peak_deg) > at(peak_deg - 1.0) && at(peak_deg) > at(peak_deg + 1.0));
/// // The paper's plant: none, the bound grows with φ.
/// assert!(disturbance_bound_turning_points(&Scenario::defaults_of("1")).is_empty());
/// ```
pub fn disturbance_bound_turning_points(s: &Scenario) -> Vec<f64> {
    let p = PlantParams::from_scenario(s);
    let big_a = p.f0_n * p.rm_m;
    let big_c = p.pre_friction * 2.0 * p.pretension_n * p.rs_m;
    let big_d = p.coulomb0_nm;
    let (a, b) = (s.im_kgm2, s.rm_m / s.rs_m * s.is_kgm2);
    let k = big_a * (a + b) - b * (big_c + big_d);
    let mut out = Vec::with_capacity(2);
    if big_c == 0.0 || k == 0.0 {
        // C = 0: B′ has one sign; K = 0: the one root, −a/(2b), is not a g.
        return out;
    }
    let disc = b * b * big_c * big_c - k * big_c * a;
    if disc.is_nan() || disc < 0.0 {
        return out;
    }
    // The two roots, without cancellation: q/K and C a/q.
    let q = -(b * big_c + libm::copysign(crate::math::sqrt(disc), b * big_c));
    for g in [q / k, big_c * a / q] {
        if g.is_finite() && g > 0.0 {
            out.push(libm::log(g));
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

fn condition(
    equation: &'static str,
    inequality: &'static str,
    lhs: f64,
    rhs: f64,
    strict: bool,
) -> Condition {
    let holds = if strict { lhs > rhs } else { lhs >= rhs };
    let op = if strict { ">" } else { "≥" };
    Condition {
        equation,
        inequality,
        holds,
        detail: format!(
            "{} {op} {} {}",
            Short(lhs),
            Short(rhs),
            if holds { "holds" } else { "fails" }
        ),
    }
}

/// Four significant digits, for the detail lines.
struct Short(f64);

impl core::fmt::Display for Short {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let v = self.0;
        if v != 0.0 && (libm::fabs(v) >= 1e5 || libm::fabs(v) < 1e-3) {
            write!(f, "{v:.3e}")
        } else {
            let s = format!("{v:.4}");
            let s = s.trim_end_matches('0').trim_end_matches('.');
            write!(f, "{s}")
        }
    }
}

/// Evaluates (14), (16) and (19) for the scenario's gains.
///
/// λ0 is either `lambda0` or, by default, the disturbance bound of Fig. 2
/// expressed in the observer's units (× 180/π with `gain_units = deg`).
/// Theorem 1 asks λ1 > λ0 for the controller; with `gain_units = deg` the
/// law's output is applied as it is (rad/s²), so there the comparison is made
/// with the bound in rad/s².
///
/// (14) asks |w| ≤ λ0 |x2 − x2d|^α, so w must vanish with the velocity error.
/// Coulomb friction and the F0 term do not, so for the real plant the
/// conditions give practical, not exact, finite-time stability.
///
/// ```
/// use bowden_core::gain_check::check;
/// use bowden_core::Scenario;
/// // The paper's gains at φ = 0, in radians, on the paper's plant (no
/// // friction at all without a bend: the version-1 defaults): w = 0, every
/// // condition holds.
/// let mut s = Scenario::defaults_of("1");
/// s.set("gain_units", "rad").unwrap();
/// assert!(check(&s).all_hold());
/// // The calibrated plant's bearings rub even without a bend: λ0 > λ1.
/// let mut s = Scenario::default();
/// s.set("gain_units", "rad").unwrap();
/// assert!(!check(&s).all_hold());
/// ```
pub fn check(s: &Scenario) -> GainCheck {
    let per_rad = s.gain_units.per_rad();
    let bound = disturbance_bound_rad_s2(s);
    let (lambda0, derived) = match s.lambda0_src {
        Lambda0Source::Derived => (bound * per_rad, true),
        Lambda0Source::Given => (s.lambda0, false),
    };
    // The controller's λ0: in the units its output is applied in.
    let lambda0_ctrl = if derived { bound } else { lambda0 };
    let (k1, k2, k3, k4) = (s.k1, s.k2, s.k3, s.k4);
    let mut conditions = Vec::with_capacity(8);
    conditions.push(condition("(14)", "λ1 > λ0", s.l1, lambda0_ctrl, true));
    conditions.push(condition("(13)", "λ2 > λ1", s.l2, s.l1, true));
    conditions.push(condition("(16)", "ε ≥ 1/2", s.eps, 0.5, false));
    conditions.push(condition("(16)", "2/3 ≥ ε", 2.0 / 3.0, s.eps, false));
    let alpha_match = libm::fabs(s.alpha - (1.0 - s.eps)) <= 1e-9;
    conditions.push(Condition {
        equation: "(16)",
        inequality: "α = 1 − ε",
        holds: alpha_match,
        detail: format!(
            "{} = {} {}",
            Short(s.alpha),
            Short(1.0 - s.eps),
            if alpha_match { "holds" } else { "fails" }
        ),
    });
    conditions.push(condition("(19)", "k1 > 0", k1, 0.0, true));
    conditions.push(condition("(19)", "k2 > 1", k2, 1.0, true));
    let k3_a = if k2 > 0.0 {
        lambda0 * k1 / k2
    } else {
        f64::INFINITY
    };
    let k3_b = if k1 > 0.0 {
        lambda0 * (lambda0 + k2) / k1
    } else {
        f64::INFINITY
    };
    conditions.push(condition("(19)", "k3 > λ0·k1/k2", k3, k3_a, true));
    conditions.push(condition("(19)", "k3 > λ0(λ0 + k2)/k1", k3, k3_b, true));
    let k4_min = if k2 > 0.0 {
        lambda0 * (lambda0 + k2) / k2
    } else {
        f64::INFINITY
    };
    conditions.push(condition("(19)", "k4 > λ0(λ0 + k2)/k2", k4, k4_min, true));
    if s.obs == ObserverKind::StoExplicit {
        conditions.push(explicit_observer_stability(k2, k4, s.h_secs()));
    }
    GainCheck {
        lambda0,
        lambda0_derived: derived,
        conditions,
    }
}

/// The largest modulus of the poles of the explicit observer's linear part
/// at period `h`: with y held, the output error e and the velocity error z
/// step as `e' = (1 − h·k2) e − h z`, `z' = h·k4 e + z`, whose poles solve
/// z² + (h·k2 − 2) z + (1 − h·k2 + h²·k4) = 0. Above 1 the scheme diverges
/// whatever the sign and root terms do (they are bounded near e = 0 and
/// small beside the linear terms far from it).
pub fn explicit_observer_radius(k2: f64, k4: f64, h: f64) -> f64 {
    let a1 = h * k2 - 2.0;
    let a0 = 1.0 - h * k2 + h * h * k4;
    let d = a1 * a1 - 4.0 * a0;
    if d >= 0.0 {
        let r = crate::math::sqrt(d);
        libm::fmax(libm::fabs((-a1 + r) / 2.0), libm::fabs((-a1 - r) / 2.0))
    } else {
        crate::math::sqrt(a0)
    }
}

/// The explicit scheme's own condition beside (19): its linear part's poles
/// inside the unit circle at the control period. (19) is for the
/// continuous observer; explicit Euler at 5 ms adds this one, and gains
/// that pass (19) but fail it diverge (the page's gain check says so before
/// the rig runs them).
fn explicit_observer_stability(k2: f64, k4: f64, h: f64) -> Condition {
    let rho = explicit_observer_radius(k2, k4, h);
    let holds = rho < 1.0;
    Condition {
        equation: "(15)",
        inequality: "explicit Euler at h: pole radius < 1",
        holds,
        detail: format!(
            "{} < 1 at h = {} ms {}",
            Short(rho),
            Short(h * 1e3),
            if holds { "holds" } else { "fails" }
        ),
    }
}
