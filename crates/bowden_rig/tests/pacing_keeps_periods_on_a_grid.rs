//! The loop's one pacing policy (`bowden_rig::Pacing`), from known
//! sequences of wake-ups: on time, late by less than a period, late by
//! several periods, and the watchdog's deadline woken for in time at
//! h_ms 0.1 and 50.

mod common;

use bowden_rig::lk::LkReply;
use bowden_rig::pacing::{Due, Pacing, BIN_SECS, REGRID_SECS, WORST};
use bowden_rig::{InputTimeoutCheck, RigConfig, RigSession, SessionState, StopReason};
use common::{reply, state2};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn on_time_starts_keep_the_grid_and_a_lateness_under_the_threshold_does_not_move_it() {
    let mut p = Pacing::new(0.005, 0.0);
    assert!(close(p.deadline_secs(), 0.005));
    assert_eq!(p.due(0.005, None, true), Due::Period { skipped: 0 });
    assert!(close(p.deadline_secs(), 0.010));
    // 0.1 ms late: a wait's granularity, under REGRID_SECS.
    const { assert!(0.0001 < REGRID_SECS) };
    assert_eq!(p.due(0.0101, None, true), Due::Period { skipped: 0 });
    assert!(close(p.deadline_secs(), 0.015));
    for _ in 3..=2001 {
        let now = p.deadline_secs();
        assert_eq!(p.due(now, None, true), Due::Period { skipped: 0 });
    }
    // 2000 periods later the grid has not drifted.
    assert!(close(p.deadline_secs(), 2002.0 * 0.005));
    let s = p.stats();
    assert_eq!((s.periods, s.skipped, s.regridded), (2000, 0, 0));
    assert_eq!(s.p99_jitter_secs, Some(BIN_SECS));
    assert!(
        (s.max_jitter_secs - 0.0001).abs() < 1e-9,
        "{}",
        s.max_jitter_secs
    );
}

#[test]
fn a_start_late_by_less_than_a_period_moves_the_grid_so_the_next_period_is_a_full_h() {
    let mut p = Pacing::new(0.005, 0.0);
    p.due(0.005, None, true);
    // Deadline 0.010, woken 2.2 ms late.
    assert_eq!(p.due(0.0122, None, true), Due::Period { skipped: 0 });
    assert!(close(p.deadline_secs(), 0.0172), "{}", p.deadline_secs());
    assert_eq!(p.due(0.0172, None, true), Due::Period { skipped: 0 });
    assert!(close(p.deadline_secs(), 0.0222));
    let s = p.stats();
    assert_eq!((s.skipped, s.regridded), (0, 1));
    assert!((s.max_period_secs - 0.0072).abs() < 1e-12);
}

#[test]
fn a_start_late_by_several_periods_skips_them_and_moves_the_grid_by_the_rest() {
    let mut p = Pacing::new(0.005, 0.0);
    p.due(0.005, None, true);
    // Deadline 0.010: 0.015 and 0.020 were missed too.
    assert_eq!(p.due(0.0221, None, true), Due::Period { skipped: 2 });
    assert!(close(p.deadline_secs(), 0.0271), "{}", p.deadline_secs());
    // Late by whole periods and less than the threshold: they are skipped
    // and the grid stays.
    assert_eq!(p.due(0.0372, None, true), Due::Period { skipped: 2 });
    assert!(close(p.deadline_secs(), 0.0421), "{}", p.deadline_secs());
    let s = p.stats();
    assert_eq!((s.skipped, s.regridded), (4, 1));
    assert!((s.max_jitter_secs - 0.0121).abs() < 1e-12);
}

#[test]
fn nothing_is_due_before_the_deadline_and_only_measured_periods_are_counted() {
    let mut p = Pacing::new(0.005, 1.0);
    assert_eq!(p.due(1.004, None, true), Due::Early);
    assert!(close(p.deadline_secs(), 1.005));
    p.due(1.005, None, false);
    // Late and unmeasured: the grid moves, nothing is counted.
    assert_eq!(p.due(1.0222, None, false), Due::Period { skipped: 2 });
    assert_eq!(p.stats().periods, 0);
    assert_eq!(p.stats().p99_jitter_secs, None);
    assert_eq!((p.stats().skipped, p.stats().regridded), (0, 0));
}

#[test]
fn the_longest_periods_are_kept_longest_first_with_when_each_ended() {
    let mut p = Pacing::new(0.005, 0.0);
    let mut now = 0.005;
    p.due(now, None, true);
    // Periods 1, 2, …, 7 ms late among on-time ones.
    for k in 1..=60 {
        now = p.deadline_secs()
            + if k % 8 == 0 {
                f64::from(k / 8) * 1e-3
            } else {
                0.0
            };
        p.due(now, None, true);
    }
    let s = p.stats();
    assert_eq!(s.worst.len(), WORST);
    assert!((s.worst[0].secs - 0.012).abs() < 1e-9, "{:?}", s.worst);
    for w in s.worst.windows(2) {
        assert!(w[0].secs > w[1].secs, "{:?}", s.worst);
    }
    assert!(
        s.worst[0].at_secs > s.worst[1].at_secs,
        "the latest came last"
    );
    p.reset_stats(now);
    assert!(p.stats().worst.is_empty());
}

/// A session at `link`'s scenario, started at t = 0 with a motor that
/// answered the arming and nothing after, driven by the pacing alone: the
/// host wakes at `wake_secs` and does what `due` says. When the session
/// stopped, and how many periods and watchdog wake-ups it took.
fn silent_run(link: &str) -> (f64, u32, u32) {
    let scenario = bowden_core::link::decode(link).unwrap();
    let config = RigConfig {
        input_timeout_check: InputTimeoutCheck::Skipped,
        ..RigConfig::default()
    };
    let mut s = RigSession::new(&scenario, config).unwrap();
    s.connect(0.0).unwrap();
    s.arm(0.0).unwrap();
    s.receive_frame(&reply(LkReply::MotorRun), 0.0);
    s.receive_frame(&reply(state2(0, 0)), 0.0);
    assert_eq!(s.state(), SessionState::Armed);
    let mut p = Pacing::new(scenario.h_secs(), 0.0);
    s.start(0.0).unwrap();
    let (mut periods, mut watches) = (0, 0);
    while s.state() == SessionState::Running {
        let now = p.wake_secs(s.watchdog_deadline());
        match p.due(now, s.watchdog_deadline(), true) {
            Due::Period { .. } => {
                periods += 1;
                s.tick(now);
            }
            Due::Watchdog => {
                watches += 1;
                s.watch(now);
            }
            Due::Early => panic!("woken early at {now}"),
        }
        assert!(now < 1.0, "still running at {now}");
        if s.state() != SessionState::Running {
            assert_eq!(s.stop_reason(), Some(StopReason::Watchdog { ms: 15.0 }));
            return (now, periods, watches);
        }
    }
    unreachable!()
}

#[test]
fn the_watchdog_deadline_is_15_ms_in_time_at_h_ms_0_1_and_50() {
    // 10 kHz: the periods come first, and the 150th finds the command of
    // t = 0 unanswered.
    let (at, periods, watches) = silent_run("v=2&h_ms=0.1");
    assert!((at - 0.015).abs() < 1e-9, "{at}");
    assert_eq!((periods, watches), (150, 0));
    // 20 Hz: the host wakes for the watchdog 15 ms after the command, long
    // before the next period at 50 ms.
    let (at, periods, watches) = silent_run("v=2&h_ms=50");
    assert!(close(at, 0.015), "{at}");
    assert_eq!((periods, watches), (0, 1));
}

#[test]
fn the_histogram_counts_each_measured_period_in_its_bin_of_lateness() {
    use bowden_rig::Pacing;
    // h = 5 ms; periods of 5, 6.2 and 7.7 ms: |period − h| of 0, 1.2 and 2.7 ms.
    let mut p = Pacing::new(0.005, 0.0);
    let mut t = 0.005;
    let _ = p.due(t, None, true);
    for late in [0.0, 0.0012, 0.0027] {
        t += 0.005 + late;
        let _ = p.due(t, None, true);
    }
    let h = p.histogram(0.0005, 10);
    assert_eq!(h.iter().sum::<u32>(), p.stats().periods as u32);
    assert_eq!(h[0], 1, "{h:?}");
    assert_eq!(h[2], 1, "{h:?}");
    assert_eq!(h[5], 1, "{h:?}");
    // In bins of 1 ms, the second and last holds 1.2 ms and everything longer.
    let coarse = p.histogram(0.001, 2);
    assert_eq!(coarse, vec![1, 2]);
}
