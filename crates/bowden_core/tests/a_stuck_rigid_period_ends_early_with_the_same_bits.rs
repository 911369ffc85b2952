//! The rigid plant ends a period early once the joint rests and sticks: the
//! sub-steps it skips could not change a bit. Checked against the sub-steps
//! one by one, over torques around the breakaway, angles and loads.

use bowden_core::plant::{Plant, PlantParams, Rigid};
use bowden_core::Scenario;

#[test]
fn a_period_of_sub_steps_gives_the_bits_of_its_sub_steps_one_by_one() {
    let mut checked = 0;
    let mut stuck = 0;
    for link in [
        "v=2&model=rigid&phi_deg=360",
        "v=2&model=rigid&phi_deg=90&load_kg=0.5",
        "v=1&model=rigid&phi_deg=180",
    ] {
        let scenario: Scenario = bowden_core::link::decode(link).unwrap();
        let params = PlantParams::from_scenario(&scenario);
        let breakaway = params.static_coulomb_nm() * scenario.stiction_ratio;
        for theta0 in [-0.0, 0.0, 0.3, -1.2] {
            for k in -40..=40 {
                let tau = breakaway * f64::from(k) / 20.0;
                for periods in 1..=3 {
                    let (mut whole, mut one_by_one) = (
                        Rigid::at_rest(params, theta0),
                        Rigid::at_rest(params, theta0),
                    );
                    for p in 0..periods {
                        // The torque changes sign each period, as the twisting law's does.
                        let tau = if p % 2 == 0 { tau } else { -0.7 * tau };
                        whole.step_many(tau, 1e-4, 50);
                        for _ in 0..50 {
                            one_by_one.step(tau, 1e-4);
                        }
                    }
                    assert_eq!(
                        (
                            whole.angle_rad().to_bits(),
                            whole.velocity_rad_s().to_bits()
                        ),
                        (
                            one_by_one.angle_rad().to_bits(),
                            one_by_one.velocity_rad_s().to_bits()
                        ),
                        "{link}, θ0 {theta0}, τ {tau}, {periods} periods"
                    );
                    checked += 1;
                    stuck += usize::from(whole.velocity_rad_s() == 0.0);
                }
            }
        }
    }
    // Both kinds of period were met: some end stuck, some slide.
    assert!(
        stuck > 100 && stuck < checked,
        "{stuck} of {checked} ended stuck"
    );
}
