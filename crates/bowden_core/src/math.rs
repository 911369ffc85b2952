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
        sqrt(m)
    } else if p == 1.0 / 3.0 {
        libm::cbrt(m)
    } else {
        libm::pow(m, p)
    };
    libm::copysign(r, x)
}

/// √x, correctly rounded as IEEE 754 requires of every square root, so the
/// same bits on every target: wasm's own `f64.sqrt` in wasm, libm's (the
/// machine's instruction on x86-64) natively. libm's on wasm32 is a
/// software square root (a 128-bit multiply among its steps), exact too,
/// but it took a ninth of a rigid Table I cell's time in the page
/// (docs/BENCHMARKS.md). A wasm test compares the two bit for bit.
///
/// ```
/// use bowden_core::math::sqrt;
/// assert_eq!(sqrt(2.25), 1.5);
/// assert_eq!(sqrt(2.0), libm::sqrt(2.0));
/// assert!(sqrt(-1.0).is_nan());
/// ```
#[inline]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        x.sqrt()
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        libm::sqrt(x)
    }
}

/// ⌊x⌋, exact on every target, by wasm's own `f64.floor` in wasm (libm's
/// there is a software one) and by libm's natively.
///
/// ```
/// use bowden_core::math::floor;
/// assert_eq!(floor(-0.5), -1.0);
/// assert_eq!(floor(2.0), 2.0);
/// ```
#[inline]
pub fn floor(x: f64) -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        x.floor()
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        libm::floor(x)
    }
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

/// e^{−y} for y ≥ 0, in plain `f64` arithmetic: the same bits natively and
/// in wasm, within 2 ulp of `libm::exp(−y)` (a test checks it), and with a
/// short dependency chain, which is what the plant's sub-step waits on
/// (the Stribeck fall, e^{−(ω/ω_St)²}, at every sliding sub-step).
///
/// y = k ln 2 + r with |r| ≤ ln 2 / 2 (ln 2 split in two, as fdlibm does, so
/// r is exact to a few ulp for every y that matters), e^{−r} by its Taylor
/// series to the 12th power (truncation below 2 × 10⁻¹⁶), evaluated by
/// Estrin's scheme, then scaled by 2^{−k} built from its exponent bits.
/// Beyond 745.2 the result is below the smallest subnormal: 0.
///
/// ```
/// use bowden_core::math::exp_neg;
/// assert_eq!(exp_neg(0.0), 1.0);
/// assert!((exp_neg(1.0) - libm::exp(-1.0)).abs() <= 2.0 * f64::EPSILON * libm::exp(-1.0));
/// assert_eq!(exp_neg(800.0), 0.0);
/// ```
#[inline]
pub fn exp_neg(y: f64) -> f64 {
    use core::f64::consts::LOG2_E;
    // fdlibm's split of ln 2: the high part has 32 trailing zero bits, so
    // k·LN2_HI is exact for every k here.
    const LN2_HI: f64 = 0.693_147_180_369_123_8;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    if y.is_nan() {
        return y;
    }
    if y > 745.2 {
        return 0.0;
    }
    // k = round(y / ln 2), 0…1075, by the 1.5·2⁵² shift: adding it leaves
    // the rounded integer in the low bits of the sum, and subtracting it back
    // gives k as a float, with no float–integer conversion on the chain.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let shifted = y * LOG2_E + SHIFT;
    let kf = shifted - SHIFT;
    let k = (shifted.to_bits() & 0x7ff) as i64;
    let s = -((y - kf * LN2_HI) - kf * LN2_LO);
    let poly = series(s);
    // 2^{−k}: a normal number's exponent field for k ≤ 1022; beyond, two
    // factors, so that the one rounding is the subnormal product's.
    if k <= 1022 {
        poly * f64::from_bits(((1023 - k) as u64) << 52)
    } else {
        poly * f64::from_bits(((1023 - 1000) as u64) << 52)
            * f64::from_bits(((1023 - (k - 1000)) as u64) << 52)
    }
}

/// [`exp_neg`], with the same bits for every y, by a shorter chain where
/// |y| < 0.3465: there y/ln 2 rounds to k = 0, so the reduction would leave
/// s = −y exactly and scale by 1; both are skipped. A test checks the bits
/// against the reduction's on and around that interval.
///
/// Near rest the Stribeck fall asks for e^{−y} there most of the time: in
/// the rigid twisting cell at 180°, 11.8 k of the 15.8 k sub-steps that
/// need it. The one-mass sub-step waits on this call, and is 5–12 % faster
/// with it; in the two-mass sub-step the branch costs more than it saves
/// (docs/BENCHMARKS.md), so that one calls [`exp_neg`].
///
/// ```
/// use bowden_core::math::{exp_neg, exp_neg_small_first};
/// for y in [0.0, 0.1, 0.3464, 0.3466, 2.0, 700.0] {
///     assert_eq!(exp_neg_small_first(y).to_bits(), exp_neg(y).to_bits());
/// }
/// ```
#[inline]
pub fn exp_neg_small_first(y: f64) -> f64 {
    if libm::fabs(y) < K0_BELOW {
        series(-y)
    } else {
        exp_neg(y)
    }
}

/// The |y| below which [`exp_neg`]'s k = round(y / ln 2) is 0 for certain:
/// |y| · log₂e stays under 0.4999 there, which the 1.5·2⁵² shift rounds
/// to 0.
const K0_BELOW: f64 = 0.3465;
// The bound the short chain rests on, with room for the product's rounding.
const _: () = assert!(K0_BELOW * core::f64::consts::LOG2_E < 0.4999);

/// e^{s} for |s| ≤ ln 2 / 2: 1 + (s + s² Q(s)), Q = Σ s^n / (n + 2)!,
/// n = 0…10, by Estrin's scheme; the one rounding that counts is the final
/// 1 + ….
#[inline(always)]
fn series(s: f64) -> f64 {
    let s2 = s * s;
    let s4 = s2 * s2;
    let s8 = s4 * s4;
    let q01 = 0.5 + s * (1.0 / 6.0);
    let q23 = 1.0 / 24.0 + s * (1.0 / 120.0);
    let q45 = 1.0 / 720.0 + s * (1.0 / 5040.0);
    let q67 = 1.0 / 40320.0 + s * (1.0 / 362_880.0);
    let q89 = 1.0 / 3_628_800.0 + s * (1.0 / 39_916_800.0);
    let q10 = 1.0 / 479_001_600.0;
    let q = (q01 + s2 * q23) + s4 * (q45 + s2 * q67) + s8 * (q89 + s2 * q10);
    1.0 + (s + s2 * q)
}

#[cfg(test)]
mod tests {
    use super::{exp_neg, exp_neg_small_first, K0_BELOW};

    #[test]
    fn the_short_chain_gives_the_reductions_bits_on_and_around_its_interval() {
        let n = 400_000;
        for i in 0..=n {
            let y = K0_BELOW * f64::from(i) / f64::from(n);
            // Each grid point, its neighbours in the last place, and both
            // signs.
            let up = f64::from_bits(y.to_bits() + 1);
            for y in [y, up, -y, -up] {
                assert_eq!(
                    exp_neg_small_first(y).to_bits(),
                    exp_neg(y).to_bits(),
                    "y = {y:e}"
                );
            }
        }
        // The edge itself, the last y below it, and the subnormals.
        let below = f64::from_bits(K0_BELOW.to_bits() - 1);
        for y in [
            K0_BELOW,
            below,
            f64::from_bits(1),
            f64::MIN_POSITIVE,
            0.0,
            -0.0,
        ] {
            assert_eq!(
                exp_neg_small_first(y).to_bits(),
                exp_neg(y).to_bits(),
                "y = {y:e}"
            );
        }
    }
}
