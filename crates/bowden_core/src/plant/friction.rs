//! The capstan law (1) and the friction laws built on it.

/// Output tension of a cable through a sheath bent by `phi_rad`, by the
/// capstan law (1): `F_out = F_in e^{−μφ} + F0 (e^{−μφ} − 1)`.
///
/// ```
/// use bowden_core::plant::friction::capstan_out;
/// // A straight sheath loses nothing.
/// assert_eq!(capstan_out(50.0, 0.1, 0.0, 1.0), 50.0);
/// // Half a turn at μ = 0.1: e^{−0.1π} = 0.730 403.
/// let out = capstan_out(50.0, 0.1, core::f64::consts::PI, 1.0);
/// assert!((out - (51.0 * 0.730_402_691 - 1.0)).abs() < 1e-6);
/// ```
pub fn capstan_out(f_in_n: f64, mu: f64, phi_rad: f64, f0_n: f64) -> f64 {
    let k = libm::exp(-mu * phi_rad);
    f_in_n * k + f0_n * (k - 1.0)
}

/// The input tension that delivers `f_out_n`: the inverse of (1), as in (5):
/// `F_in = F_out e^{μφ} + F0 (e^{μφ} − 1)`.
pub fn capstan_in(f_out_n: f64, mu: f64, phi_rad: f64, f0_n: f64) -> f64 {
    let k = libm::exp(mu * phi_rad);
    f_out_n * k + f0_n * (k - 1.0)
}

/// The effective inertia (8): `I = I_m + (r_m/r_s) I_s e^{μφ}`.
pub fn effective_inertia(
    im_kgm2: f64,
    is_kgm2: f64,
    rm_m: f64,
    rs_m: f64,
    mu: f64,
    phi_rad: f64,
) -> f64 {
    im_kgm2 + rm_m / rs_m * is_kgm2 * libm::exp(mu * phi_rad)
}

/// The magnitude of the disturbance w of (12) with the viscous term
/// neglected, as in Fig. 2: `|w| = F0 (e^{μφ} − 1) r_m / I`, in rad/s².
pub fn disturbance_w(f0_n: f64, mu: f64, phi_rad: f64, rm_m: f64, inertia_kgm2: f64) -> f64 {
    f0_n * (libm::exp(mu * phi_rad) - 1.0) * rm_m / inertia_kgm2
}

/// The breakaway-to-Coulomb friction level at speed `omega`, by a smooth
/// Stribeck curve: `T = Tc + (Tbrk − Tc) e^{−(ω/ω_St)²}`.
///
/// `per_stribeck_s_per_rad` is 1/ω_St, so that the sub-step multiplies
/// instead of dividing; `cut` is [`stribeck_cut`] of the breakaway ratio:
/// above it, e^{−x²} is too small to move Tc by half an ulp, and Tc itself
/// is the exact result.
///
/// ```
/// use bowden_core::plant::friction::{stribeck, stribeck_cut};
/// let (per, cut) = (1.0 / 0.02, stribeck_cut(1.5));
/// // At rest the level is the breakaway; far above ω_St it is Coulomb.
/// assert_eq!(stribeck(1.0, 1.5, per, cut, 0.0), 1.5);
/// assert_eq!(stribeck(1.0, 1.5, per, cut, 1.0), 1.0);
/// ```
#[inline]
pub fn stribeck(
    coulomb_nm: f64,
    breakaway_nm: f64,
    per_stribeck_s_per_rad: f64,
    cut: f64,
    omega_rad_s: f64,
) -> f64 {
    stribeck_with(
        crate::math::exp_neg,
        coulomb_nm,
        breakaway_nm,
        per_stribeck_s_per_rad,
        cut,
        omega_rad_s,
    )
}

/// [`stribeck`] by the e^{−y} `exp_neg` given: [`crate::math::exp_neg`] or,
/// with the same bits, [`crate::math::exp_neg_small_first`], for a sub-step
/// whose chain waits on e^{−x²} while its joint is mostly near rest (the
/// one-mass model's).
///
/// ```
/// use bowden_core::math::exp_neg_small_first;
/// use bowden_core::plant::friction::{stribeck, stribeck_cut, stribeck_with};
/// let (per, cut) = (1.0 / 0.03, stribeck_cut(1.3));
/// for w in [0.0, 0.001, 0.02, 0.1] {
///     let by = stribeck_with(exp_neg_small_first, 1.0, 1.3, per, cut, w);
///     assert_eq!(by.to_bits(), stribeck(1.0, 1.3, per, cut, w).to_bits());
/// }
/// ```
#[inline(always)]
pub fn stribeck_with(
    exp_neg: fn(f64) -> f64,
    coulomb_nm: f64,
    breakaway_nm: f64,
    per_stribeck_s_per_rad: f64,
    cut: f64,
    omega_rad_s: f64,
) -> f64 {
    // Two shortcuts that give the very same bits, and save the plant's most
    // expensive call: no Stribeck hump at all, and speeds where the hump no
    // longer reaches the last bit of Tc.
    if breakaway_nm == coulomb_nm {
        return coulomb_nm;
    }
    let x = omega_rad_s * per_stribeck_s_per_rad;
    if x * x > cut {
        return coulomb_nm;
    }
    coulomb_nm + (breakaway_nm - coulomb_nm) * exp_neg(x * x)
}

/// The x² beyond which the Stribeck hump cannot change Tc's bits, for
/// breakaway = `stiction_ratio` · Tc.
///
/// With Δ = Tbrk − Tc = (ratio − 1) Tc, the hump Δ e^{−x²} is under half an
/// ulp of Tc (more than Tc 2⁻⁵⁴) once x² > ln(ratio − 1) + 54 ln 2; Tc + the
/// hump then rounds to Tc. The margin of 0.01 covers the rounding of Δ and
/// of e^{−x²} (a few ulp) many times over. Never beyond 746, where e^{−x²}
/// underflows anyway.
///
/// ```
/// use bowden_core::plant::friction::stribeck_cut;
/// assert!((stribeck_cut(1.5) - (0.5f64.ln() + 54.0 * 2f64.ln() + 0.01)).abs() < 1e-12);
/// assert_eq!(stribeck_cut(f64::MAX), 746.0);
/// ```
pub fn stribeck_cut(stiction_ratio: f64) -> f64 {
    if stiction_ratio <= 1.0 {
        return 746.0;
    }
    (libm::log(stiction_ratio - 1.0) + 54.0 * core::f64::consts::LN_2 + 0.01).min(746.0)
}

/// The outcome of an implicit-Euler velocity step under set-valued
/// (Coulomb with stiction) friction.
///
/// The step solves `D ω' = Q − T_f`, with `T_f ∈ [−T_stick, T_stick]` when
/// `ω' = 0` and `T_f = sign(ω') T_slide` otherwise. It is exact for the
/// set-valued law and stable for any friction level and step, which an
/// explicit step of a steep regularised law is not.
///
/// ```
/// use bowden_core::plant::friction::friction_step;
/// // Pushing with 0.5 against a stiction of 1: it sticks.
/// assert_eq!(friction_step(0.5, 2.0, 1.0, 0.8), 0.0);
/// // Pushing with 3: it slides against 0.8.
/// assert_eq!(friction_step(3.0, 2.0, 1.0, 0.8), (3.0 - 0.8) / 2.0);
/// ```
pub fn friction_step(q: f64, d: f64, stick_nm: f64, slide_nm: f64) -> f64 {
    friction_step_scaled(q, 1.0 / d, stick_nm, slide_nm)
}

/// [`friction_step`] with `1/D` given, for a caller that keeps it from one
/// sub-step to the next (a division is the slowest step of the plant).
#[inline]
pub fn friction_step_scaled(q: f64, inv_d: f64, stick_nm: f64, slide_nm: f64) -> f64 {
    if libm::fabs(q) <= stick_nm {
        0.0
    } else {
        // The lesser of the two, as `f64::min` gives it for every input
        // that can reach here (a NaN slide level gives |q|, and a NaN q a
        // NaN rate either way), without its NaN handling on the sub-step.
        let aq = libm::fabs(q);
        let slide = if slide_nm < aq { slide_nm } else { aq };
        (q - libm::copysign(slide, q)) * inv_d
    }
}

/// Tension along the two cables of the sheath, by the capstan law (1), for
/// drawing: `points` samples from the motor end (bend 0) to the secondary end
/// (bend φ) of the pulling cable and of the returning one, N.
///
/// The pulling cable carries the pretension plus the torque over the main
/// radius at the motor end and loses tension along the bend; the returning
/// cable is pulled from the secondary end, so it loses tension the other way.
/// Tension never goes below zero (a slack cable).
///
/// ```
/// use bowden_core::plant::friction::cable_tension_profile;
/// let (pull, ret) = cable_tension_profile(0.5, 0.032, 30.0, 0.1, core::f64::consts::PI, 1.0, 3);
/// // The pulling cable starts at T_pre + τ/r and drops by the capstan law.
/// assert!((pull[0] - (30.0 + 0.5 / 0.032)).abs() < 1e-9);
/// assert!(pull[2] < pull[1] && pull[1] < pull[0]);
/// assert!(ret[0] < ret[2]);
/// ```
pub fn cable_tension_profile(
    tau_nm: f64,
    rm_m: f64,
    pretension_n: f64,
    mu: f64,
    phi_rad: f64,
    f0_n: f64,
    points: usize,
) -> (alloc::vec::Vec<f64>, alloc::vec::Vec<f64>) {
    let n = points.max(2);
    let pull_in = pretension_n + libm::fabs(tau_nm) / rm_m;
    // The returning cable's tension at the secondary end: what the pulling
    // cable delivers there, less the torque the load takes, but it is the
    // pretension that keeps it taut; it cannot go below zero.
    let ret_far = (pretension_n - libm::fabs(tau_nm) / rm_m).max(0.0);
    let mut pull = alloc::vec::Vec::with_capacity(n);
    let mut ret = alloc::vec::Vec::with_capacity(n);
    for i in 0..n {
        let bend = phi_rad * i as f64 / (n - 1) as f64;
        pull.push(capstan_out(pull_in, mu, bend, f0_n).max(0.0));
        ret.push(capstan_out(ret_far, mu, phi_rad - bend, f0_n).max(0.0));
    }
    if tau_nm < 0.0 {
        // The other cable pulls: same profiles, roles swapped.
        core::mem::swap(&mut pull, &mut ret);
    }
    (pull, ret)
}
