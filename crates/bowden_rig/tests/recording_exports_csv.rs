//! A run on the rig records the same kind of parallel columns as the
//! simulator's trajectory, and exports them as CSV with a documented header.

mod common;

use bowden_core::Scenario;
use bowden_rig::lk::LkCommand;
use bowden_rig::session::CSV_HEADER;
use bowden_rig::{AdapterKind, AngleRead, Recording};
use common::{wrote, Bench, Wrote};

/// A 0.5 s step on SLCAN, run past its end.
fn half_second_run() -> Bench {
    let mut scenario = Scenario::default();
    scenario.set("dur_s", "0.5").unwrap();
    let mut b = Bench::with_adapter(&scenario, AdapterKind::Slcan);
    b.arm();
    // What arming wrote (the pre-flight's zero-torque hold among it) is not
    // the run's.
    b.take_written();
    b.session.start(b.now).unwrap();
    b.pump();
    for _ in 0..200 {
        b.step();
    }
    b
}

#[test]
fn csv_has_the_documented_header_and_one_row_per_period() {
    let b = half_second_run();
    let r = b.session.recording();
    assert_eq!(r.len(), 101);
    let csv = r.to_csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("# angle_read=fresh"));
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
}

#[test]
fn recorded_commands_are_the_torque_commands_on_the_wire() {
    let b = half_second_run();
    let r = b.session.recording();
    // The recorded command is what went over the wire: the torque commands
    // read back from the SLCAN bytes, one a period in order, are the
    // recorded iq_control, and within half an LSB of the recorded torque.
    let sent: Vec<i16> = wrote(AdapterKind::Slcan, &b.written)
        .into_iter()
        .filter_map(|w| match w {
            Wrote::Command(LkCommand::Torque(iq)) => Some(iq.get()),
            _ => None,
        })
        .collect();
    let recorded: Vec<i16> = r.iq_control.iter().map(|&iq| iq as i16).collect();
    assert_eq!(sent, recorded);
    assert!(sent.iter().any(|&iq| iq != 0), "the step commands torque");
    let model = b.session.config().motor;
    for (&iq, &tau) in sent.iter().zip(&r.tau_cmd_nm) {
        let error = (model.torque_nm(iq) - tau).abs();
        assert!(error <= 0.5 * model.nm_per_lsb(), "{iq} LSB for {tau} N·m");
    }
}

#[test]
fn a_csv_says_when_its_angles_were_read_and_one_without_the_comment_reads_as_replies() {
    let b = half_second_run();
    let r = b.session.recording();
    let back = Recording::from_csv(&r.to_csv()).unwrap();
    assert_eq!(back.len(), r.len());
    assert_eq!(back.angle_read, AngleRead::Fresh);
    // A recording from before the comment: one period old, as it was.
    let old = r.to_csv().split_once('\n').unwrap().1.to_string();
    assert!(old.starts_with(CSV_HEADER));
    assert_eq!(
        Recording::from_csv(&old).unwrap().angle_read,
        AngleRead::Reply
    );
    let reply = old.replacen("t_s,", "# angle_read=reply\nt_s,", 1);
    assert_eq!(
        Recording::from_csv(&reply).unwrap().angle_read,
        AngleRead::Reply
    );
    // A bad row's line number counts the comment.
    let bad = format!("# angle_read=fresh\n{CSV_HEADER}\n1,2\n");
    assert_eq!(
        Recording::from_csv(&bad).unwrap_err().to_string(),
        "line 3: expected 10 finite numbers separated by commas"
    );
}
