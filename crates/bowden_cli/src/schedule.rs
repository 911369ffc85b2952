//! A drift-free period schedule: the k-th deadline is `k · h` after the
//! start, however late the previous wake-up was, so lateness never
//! accumulates into the loop's rate.
//!
//! It holds no clock: the caller sleeps until [`Schedule::deadline_secs`]
//! and reports when it actually woke with [`Schedule::arrived`], which also
//! keeps the jitter statistics.
//!
//! ```text
//! deadline_k = k · h          (k = 1, 2, …; time 0 is the start)
//! jitter_k   = |(t_k − t_{k−1}) − h|
//! ```

/// The schedule of a loop of period `h`. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct Schedule {
    period_secs: f64,
    k: u64,
    last_secs: f64,
    max_jitter_secs: f64,
    skipped: u64,
}

impl Schedule {
    /// A schedule of period `period_secs` starting at time 0.
    pub fn new(period_secs: f64) -> Self {
        Self {
            period_secs,
            k: 1,
            last_secs: 0.0,
            max_jitter_secs: 0.0,
            skipped: 0,
        }
    }

    /// When the next period starts, s since the start.
    pub fn deadline_secs(&self) -> f64 {
        self.k as f64 * self.period_secs
    }

    /// The loop woke at `now_secs` for the current deadline. A wake-up more
    /// than a whole period late skips the deadlines it missed (they are
    /// counted, not run back to back), so the next one is still on the grid.
    pub fn arrived(&mut self, now_secs: f64) {
        let jitter = ((now_secs - self.last_secs) - self.period_secs).abs();
        if jitter.is_finite() {
            self.max_jitter_secs = self.max_jitter_secs.max(jitter);
        }
        self.last_secs = now_secs;
        self.k += 1;
        while self.deadline_secs() <= now_secs {
            self.k += 1;
            self.skipped += 1;
        }
    }

    /// The largest deviation of a period from `h` so far, s.
    pub fn max_jitter_secs(&self) -> f64 {
        self.max_jitter_secs
    }

    /// How many deadlines were skipped because the loop woke too late.
    pub fn skipped(&self) -> u64 {
        self.skipped
    }
}

#[cfg(test)]
mod tests {
    use super::Schedule;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn deadlines_stay_on_the_grid_however_late_a_wake_up_is() {
        let mut s = Schedule::new(0.005);
        assert!(close(s.deadline_secs(), 0.005));
        s.arrived(0.0054); // 0.4 ms late
        assert!(close(s.deadline_secs(), 0.010));
        s.arrived(0.0100);
        assert!(close(s.deadline_secs(), 0.015));
        assert!(close(s.max_jitter_secs(), 0.0004));
        assert_eq!(s.skipped(), 0);
    }

    #[test]
    fn a_wake_up_later_than_a_period_skips_the_missed_deadlines() {
        let mut s = Schedule::new(0.005);
        s.arrived(0.005);
        s.arrived(0.0221); // deadline 0.010, woke after 0.015 and 0.020 had passed
        assert_eq!(s.skipped(), 2);
        assert!(close(s.deadline_secs(), 0.025));
        assert!(close(s.max_jitter_secs(), 0.0121));
    }
}
