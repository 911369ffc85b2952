//! Small numeric helpers shared by the laws. Everything goes through `libm`.

/// `sig(x)^p = |x|^p · sign(x)`, the signed power used throughout (13), (15), (18).
///
/// Zero maps to zero for every `p > 0`, so the laws are continuous there.
///
/// ```
/// use bowden_core::math::sig_pow;
/// assert_eq!(sig_pow(-4.0, 0.5), -2.0);
/// assert_eq!(sig_pow(0.0, 0.5), 0.0);
/// ```
#[inline]
pub fn sig_pow(x: f64, p: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let m = libm::fabs(x);
    // The paper's exponents, α = ε = 1/2 and α/(2−α) = 1/3, by their own
    // (faster, and at least as accurate) roots.
    let r = if p == 0.5 {
        libm::sqrt(m)
    } else if p == 1.0 / 3.0 {
        libm::cbrt(m)
    } else {
        libm::pow(m, p)
    };
    libm::copysign(r, x)
}

/// The sign function of (13) and (15): −1, 0 or +1.
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Radians per degree, the one constant both conversions use.
const RAD_PER_DEG: f64 = core::f64::consts::PI / 180.0;

/// Degrees to radians.
#[inline]
pub fn deg_to_rad(deg: f64) -> f64 {
    deg * RAD_PER_DEG
}

/// Radians to degrees, by division with the same constant as
/// [`deg_to_rad`]. The round trip is exact for most values but not all
/// (60° comes back as 59.99999999999999): exports print what is stored.
///
/// ```
/// use bowden_core::math::{deg_to_rad, rad_to_deg};
/// assert_eq!(rad_to_deg(deg_to_rad(90.0)), 90.0);
/// ```
#[inline]
pub fn rad_to_deg(rad: f64) -> f64 {
    rad / RAD_PER_DEG
}
