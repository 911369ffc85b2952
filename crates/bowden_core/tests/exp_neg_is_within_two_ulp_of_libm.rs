//! The plant's own e^{−y} agrees with libm's exp(−y) to 2 ulp over the whole
//! range the Stribeck fall uses, and is exact where it must be.

use bowden_core::math::exp_neg;

/// The distance of `a` from `b` in units in the last place of `b`.
fn ulps(a: f64, b: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    let ulp = if b == 0.0 {
        f64::from_bits(1)
    } else {
        let next = f64::from_bits(b.abs().to_bits() + 1);
        next - b.abs()
    };
    (a - b).abs() / ulp
}

#[test]
fn within_two_ulp_of_libm_from_0_to_745() {
    let mut worst: (f64, f64) = (0.0, 0.0);
    // A dense grid, and the points where the reduction's k steps.
    let grid = (0..2_000_000).map(|i| f64::from(i) * 745.0 / 2_000_000.0);
    let steps = (0..1076).flat_map(|k| {
        let y = f64::from(k) * std::f64::consts::LN_2 * 1.0;
        [
            y - 0.5 * std::f64::consts::LN_2,
            y + 0.5 * std::f64::consts::LN_2,
            y,
        ]
    });
    for y in grid.chain(steps).filter(|y| (0.0..=745.0).contains(y)) {
        let e = ulps(exp_neg(y), libm::exp(-y));
        if e > worst.0 {
            worst = (e, y);
        }
    }
    assert!(worst.0 <= 2.0, "{} ulp at y = {}", worst.0, worst.1);
}

#[test]
fn exact_at_zero_and_zero_past_the_smallest_subnormal() {
    assert_eq!(exp_neg(0.0), 1.0);
    assert_eq!(exp_neg(745.3), 0.0);
    assert_eq!(exp_neg(f64::INFINITY), 0.0);
    assert!(exp_neg(f64::NAN).is_nan());
    // The subnormal range still follows libm's to 2 ulp of the subnormal step.
    for y in [709.0, 720.0, 740.0, 744.5] {
        assert!(ulps(exp_neg(y), libm::exp(-y)) <= 2.0, "{y}");
    }
}
