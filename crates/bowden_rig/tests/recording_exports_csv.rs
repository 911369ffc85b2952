//! A run on the rig records the same kind of parallel columns as the
//! simulator's trajectory, and exports them as CSV with a documented header.

mod common;

use bowden_core::Scenario;
use bowden_rig::session::CSV_HEADER;
use bowden_rig::{AdapterKind, Recording};
use common::Bench;

#[test]
fn csv_has_the_documented_header_and_one_row_per_period() {
    let mut scenario = Scenario::default();
    scenario.set("dur_s", "0.5").unwrap();
    let mut b = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    b.start();
    for _ in 0..200 {
        b.step();
    }
    let r = b.session.recording();
    assert_eq!(r.len(), 101);
    let csv = r.to_csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,ref_deg,theta_deg,theta_motor_deg,omega_deg_s,vel_hat_deg_s,tau_cmd_nm,iq_control,iq_a,temperature_c")
    );
    assert_eq!(CSV_HEADER.split(',').count(), Recording::COLUMNS.len());
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(first.len(), 10);
    assert_eq!(first[0], 0.0); // t_s
    assert!((first[1] - 60.0).abs() < 1e-9); // ref_deg
    assert_eq!(first[2], 0.0); // theta_deg: zero at arming
    assert_eq!(first[7], r.iq_control[0]); // iq_control, whole counts
    assert_eq!(first[7].fract(), 0.0);
    assert_eq!(first[9], 30.0); // temperature_c
    assert_eq!(lines.count(), 100);
    // Every column is there by name, as long as the time column.
    for name in Recording::COLUMNS {
        assert_eq!(r.column(name).map(<[f64]>::len), Some(101), "{name}");
    }
    assert_eq!(r.column("nope"), None);
    // The recorded command is what went over the wire, as a torque.
    let model = b.session.config().motor;
    for (tau, iq) in r.tau_cmd_nm.iter().zip(&r.iq_control) {
        assert_eq!(model.iq_control_for_torque(*tau).get() as f64, *iq);
    }
}
