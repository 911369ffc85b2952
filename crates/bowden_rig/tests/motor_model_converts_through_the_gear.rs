//! The MG4005E-i10's conversions: output torque ↔ iqControl, rotor speed
//! and encoder counts → output SI, and the 16-bit unwrapping.

use core::f64::consts::PI;

use bowden_rig::lk::{EncoderUnwrapper, MotorModel, MultiTurnAngle};

const M: MotorModel = MotorModel::MG4005E_I10;

#[test]
fn torque_and_iq_control() {
    // 1 LSB = 33/2048 A; output torque = iq · Kt · N = iq · 0.06 · 10.
    let nm_per_lsb = 33.0 / 2048.0 * 0.06 * 10.0;
    assert!((M.nm_per_lsb() - nm_per_lsb).abs() < 1e-15);
    let cases: &[(f64, i16)] = &[
        (0.0, 0),
        (0.5, 52),
        (-0.5, -52),
        (1.0, 103),
        (2.5, 259),
        (-2.5, -259),
        (100.0, 2048),
        (-100.0, -2048),
        (f64::INFINITY, 0),
        (f64::NAN, 0),
    ];
    for (tau, iq) in cases {
        assert_eq!(M.iq_control_for_torque(*tau).get(), *iq, "{tau}");
    }
    assert!((M.torque_nm(259) - 259.0 * nm_per_lsb).abs() < 1e-12);
    // The reply's iq has the same scale on an MG: 66/4096 A/LSB.
    assert!((M.iq_a(4096) - 66.0).abs() < 1e-12);
}

#[test]
fn speed_and_angle_divide_by_the_gear() {
    assert!((M.output_velocity_rad_s(3600) - 2.0 * PI).abs() < 1e-12); // 360°/s at the output
    assert_eq!(M.rotor_speed_dps(2.0 * PI), 3600);
    assert_eq!(M.rotor_speed_dps(1e9), i16::MAX);
    // Ten rotor turns of 65 536 counts are one output turn.
    assert!((M.output_angle_rad(10 * 65_536) - 2.0 * PI).abs() < 1e-12);
    // The finest output step: 360/65536/10 degrees.
    let step_deg = M.output_angle_rad(1).to_degrees();
    assert!((step_deg - 360.0 / 65_536.0 / 10.0).abs() < 1e-15);
    // 0x92: 36 000 centidegrees at the rotor is 36° at the output.
    let a = MultiTurnAngle::new(36_000).unwrap();
    assert!((M.output_angle_from_multi_turn(a) - 36f64.to_radians()).abs() < 1e-12);
}

#[test]
fn unwrapping_takes_the_nearest_step() {
    let mut u = EncoderUnwrapper::new(16);
    assert_eq!(u.counts(), None);
    let readings = [
        (0u16, 0i64),
        (30_000, 30_000),
        (60_000, 60_000),
        (1, 65_537),
        (30_000, 95_536),
        (60_000, 125_536),
        (0, 131_072),
        (65_535, 131_071),
        (40_000, 105_536),
        // Exactly half a turn is taken backwards.
        (7_232, 72_768),
    ];
    for (raw, expected) in readings {
        assert_eq!(u.update(raw), expected, "{raw}");
    }
    u.reset();
    assert_eq!(u.update(10), 10);
    // A 14-bit encoder wraps at 16 384.
    let mut u = EncoderUnwrapper::new(14);
    u.update(16_380);
    assert_eq!(u.update(3), 16_387);
}

#[cfg(not(target_arch = "wasm32"))]
mod walks {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn any_walk_slower_than_half_a_turn_is_recovered(
            start in any::<i32>(),
            steps in proptest::collection::vec(-32_767i64..=32_767, 0..200),
        ) {
            let mut u = EncoderUnwrapper::new(16);
            let mut truth = i64::from(start);
            let reading = |c: i64| c.rem_euclid(65_536) as u16;
            let first = u.update(reading(truth));
            let offset = truth - first;
            for step in steps {
                truth += step;
                prop_assert_eq!(u.update(reading(truth)) + offset, truth);
            }
        }
    }
}
