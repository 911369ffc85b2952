//! The virtual rig's stderr log: one line per change of what a person (or a
//! test) watching the rig cares about.
//!
//! ```text
//! bowden rig: 0.000 s: adapter closed
//! bowden rig: 0.000 s: motor on
//! bowden rig: 0.412 s: adapter open
//! bowden rig: 2.915 s: motor off
//! bowden rig: 2.921 s: adapter closed
//! ```
//!
//! Each line is `bowden rig: <t> s: <event>`, `t` in seconds since the rig
//! started, and the event one of `adapter open`, `adapter closed`,
//! `motor on`, `motor off`, `input timeout: torque dropped` (the motor's
//! input-signal timeout ran out: no command for its time) and `input
//! timeout cleared`. The first two lines give the state at start (the
//! LK motor is on at power-up). Other lines start `bowden rig: ` too but
//! carry no time (the banner, the reason for stopping).

use bowden_rig::VirtualRig;

/// What the log last reported.
#[derive(Clone, Copy, Debug, Default)]
pub struct RigLog {
    adapter_open: Option<bool>,
    motor_on: Option<bool>,
    timed_out: bool,
}

impl RigLog {
    /// Writes a line to stderr for each change since the last call.
    pub fn update(&mut self, rig: &VirtualRig, now_secs: f64) {
        let timed_out = rig
            .errors()
            .contains(bowden_rig::lk::ErrorFlags::INPUT_TIMEOUT);
        for line in self.changes(
            rig.is_adapter_open(),
            rig.is_motor_on(),
            timed_out,
            now_secs,
        ) {
            eprintln!("{line}");
        }
    }

    /// The lines for the states now, given what was reported before.
    fn changes(
        &mut self,
        adapter_open: bool,
        motor_on: bool,
        timed_out: bool,
        now_secs: f64,
    ) -> Vec<String> {
        let mut lines = Vec::new();
        if self.adapter_open != Some(adapter_open) {
            self.adapter_open = Some(adapter_open);
            let what = if adapter_open { "open" } else { "closed" };
            lines.push(format!("bowden rig: {now_secs:.3} s: adapter {what}"));
        }
        if self.motor_on != Some(motor_on) {
            self.motor_on = Some(motor_on);
            let what = if motor_on { "on" } else { "off" };
            lines.push(format!("bowden rig: {now_secs:.3} s: motor {what}"));
        }
        if self.timed_out != timed_out {
            self.timed_out = timed_out;
            let what = if timed_out {
                "input timeout: torque dropped"
            } else {
                "input timeout cleared"
            };
            lines.push(format!("bowden rig: {now_secs:.3} s: {what}"));
        }
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::RigLog;

    #[test]
    fn logs_the_start_state_then_only_changes() {
        let mut log = RigLog::default();
        assert_eq!(
            log.changes(false, true, false, 0.0),
            [
                "bowden rig: 0.000 s: adapter closed",
                "bowden rig: 0.000 s: motor on"
            ]
        );
        assert!(log.changes(false, true, false, 0.1).is_empty());
        assert_eq!(
            log.changes(true, true, false, 0.25),
            ["bowden rig: 0.250 s: adapter open"]
        );
        assert_eq!(
            log.changes(true, true, true, 1.5),
            ["bowden rig: 1.500 s: input timeout: torque dropped"]
        );
        assert_eq!(
            log.changes(true, true, false, 1.6),
            ["bowden rig: 1.600 s: input timeout cleared"]
        );
        assert_eq!(
            log.changes(true, false, false, 2.9154),
            ["bowden rig: 2.915 s: motor off"]
        );
    }
}
