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
pub fn stribeck(coulomb_nm: f64, breakaway_nm: f64, stribeck_rad_s: f64, omega_rad_s: f64) -> f64 {
    let x = omega_rad_s / stribeck_rad_s;
    coulomb_nm + (breakaway_nm - coulomb_nm) * libm::exp(-x * x)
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
    if libm::fabs(q) <= stick_nm {
        0.0
    } else {
        let slide = slide_nm.min(libm::fabs(q));
        (q - libm::copysign(slide, q)) / d
    }
}
