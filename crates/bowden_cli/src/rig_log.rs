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
//! `motor on`, `motor off`. The first two lines give the state at start (the
//! LK motor is on at power-up). Other lines start `bowden rig: ` too but
//! carry no time (the banner, the reason for stopping).

use bowden_rig::VirtualRig;

/// What the log last reported.
#[derive(Clone, Copy, Debug, Default)]
pub struct RigLog {
    adapter_open: Option<bool>,
    motor_on: Option<bool>,
}

impl RigLog {
    /// Writes a line to stderr for each change since the last call.
    pub fn update(&mut self, rig: &VirtualRig, now_secs: f64) {
        for line in self.changes(rig.is_adapter_open(), rig.is_motor_on(), now_secs) {
            eprintln!("{line}");
        }
    }

    /// The lines for the states now, given what was reported before.
    fn changes(&mut self, adapter_open: bool, motor_on: bool, now_secs: f64) -> Vec<String> {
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
            log.changes(false, true, 0.0),
            [
                "bowden rig: 0.000 s: adapter closed",
                "bowden rig: 0.000 s: motor on"
            ]
        );
        assert!(log.changes(false, true, 0.1).is_empty());
        assert_eq!(
            log.changes(true, true, 0.25),
            ["bowden rig: 0.250 s: adapter open"]
        );
        assert_eq!(
            log.changes(true, false, 2.9154),
            ["bowden rig: 2.915 s: motor off"]
        );
    }
}
