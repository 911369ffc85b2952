//! In wasm, the core's square root and floor are the machine's own
//! instructions, not libm's software ones: they must give libm's bits for
//! every input, or the page's digests would part from the CLI's.
#![cfg(target_arch = "wasm32")]

use bowden_core::math::{floor, sqrt};
use wasm_bindgen_test::wasm_bindgen_test;

/// Inputs across the whole range: a dense grid of magnitudes, each with its
/// neighbours in the last place, the subnormals, the edges and both zeros.
fn inputs() -> Vec<f64> {
    let mut xs = vec![
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        f64::MAX,
        f64::INFINITY,
        f64::EPSILON,
    ];
    xs.extend((1..64).map(f64::from_bits));
    for e in -1074..1024 {
        for m in [1.0, 1.1, 1.5, 1.999_999_999, 2.0 / 3.0, 0.7071] {
            let x = m * libm::exp2(f64::from(e));
            if x.is_finite() && x > 0.0 {
                xs.extend([
                    x,
                    f64::from_bits(x.to_bits() + 1),
                    f64::from_bits(x.to_bits() - 1),
                ]);
            }
        }
    }
    // Integers, halves and values near them, for floor.
    for i in -2000..2000 {
        let x = f64::from(i) * 0.5;
        xs.extend([x, x + 1e-9, x - 1e-9]);
    }
    xs
}

#[wasm_bindgen_test]
fn the_square_root_is_libms_bit_for_bit() {
    for x in inputs()
        .into_iter()
        .filter(|x| x.is_sign_positive() || *x == 0.0)
    {
        assert_eq!(sqrt(x).to_bits(), libm::sqrt(x).to_bits(), "sqrt({x:e})");
    }
    // Below zero both are NaN; which NaN (its sign and payload) neither
    // IEEE 754 nor wasm fixes.
    for x in [-1.0, -1e3, -f64::MIN_POSITIVE, f64::NEG_INFINITY, f64::NAN] {
        assert!(sqrt(x).is_nan() && libm::sqrt(x).is_nan(), "sqrt({x:e})");
    }
}

#[wasm_bindgen_test]
fn the_floor_is_libms_bit_for_bit() {
    for x in inputs().into_iter().flat_map(|x| [x, -x]) {
        assert_eq!(floor(x).to_bits(), libm::floor(x).to_bits(), "floor({x:e})");
    }
    assert!(floor(f64::NAN).is_nan());
}
