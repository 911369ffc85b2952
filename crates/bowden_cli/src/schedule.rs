//! The loop's period schedule, the same policy as the page's `pacer.js`:
//! periods start on a grid, `deadline_k = origin + k · h`, so lateness does
//! not accumulate into the loop's rate, and no period is ever shorter than
//! `h`.
//!
//! - A start that is late by less than a period moves the grid by the
//!   lateness (when it is over [`REGRID_SECS`]) instead of cutting the next
//!   period short: for a controller and an observer that assume `h`, one
//!   long interval is better than a long one and a short one.
//! - A start later than whole periods skips them: they are counted, never
//!   run back to back, so the loop cannot outpace the motor's replies.
//!
//! It holds no clock: the caller sleeps until [`Schedule::deadline_secs`]
//! and reports when it actually woke with [`Schedule::arrived`], which also
//! keeps the jitter statistics, `|(t_k − t_{k−1}) − h|`.

/// Lateness under this keeps the grid: the sleep's own granularity.
pub const REGRID_SECS: f64 = 0.000_25;
/// `|period − h|` is counted in bins of this width (as the page's pacer).
pub const BIN_SECS: f64 = 0.000_05;
/// Bins up to 100 ms; the last one holds everything longer.
const BINS: usize = 2000;

/// The schedule of a loop of period `h`. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct Schedule {
    period_secs: f64,
    origin_secs: f64,
    k: u64,
    last_secs: f64,
    max_jitter_secs: f64,
    skipped: u64,
    regridded: u64,
    /// Counts of `|period − h|` in bins of [`BIN_SECS`].
    histogram: Vec<u32>,
    periods: u64,
}

impl Schedule {
    /// A schedule of period `period_secs` starting at time 0.
    pub fn new(period_secs: f64) -> Self {
        Self {
            period_secs,
            origin_secs: 0.0,
            k: 1,
            last_secs: 0.0,
            max_jitter_secs: 0.0,
            skipped: 0,
            regridded: 0,
            histogram: vec![0; BINS],
            periods: 0,
        }
    }

    /// When the next period starts, s since the start.
    pub fn deadline_secs(&self) -> f64 {
        self.origin_secs + self.k as f64 * self.period_secs
    }

    /// The loop woke at `now_secs` for the current deadline.
    pub fn arrived(&mut self, now_secs: f64) {
        let jitter = ((now_secs - self.last_secs) - self.period_secs).abs();
        if jitter.is_finite() {
            self.max_jitter_secs = self.max_jitter_secs.max(jitter);
            // Truncation is the binning: a jitter in [i·w, (i+1)·w) is bin i.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let bin = ((jitter / BIN_SECS) as usize).min(BINS - 1);
            self.histogram[bin] += 1;
            self.periods += 1;
        }
        self.last_secs = now_secs;
        let late = now_secs - self.deadline_secs();
        if late.is_finite() && late > REGRID_SECS {
            let missed = (late / self.period_secs).floor();
            // Whole periods missed are skipped; the rest moves the grid.
            self.k += missed as u64;
            self.skipped += missed as u64;
            let rest = late - missed * self.period_secs;
            if rest > REGRID_SECS {
                self.origin_secs += rest;
                self.regridded += 1;
            }
        }
        self.k += 1;
    }

    /// The largest deviation of a period from `h` so far, s.
    pub fn max_jitter_secs(&self) -> f64 {
        self.max_jitter_secs
    }

    /// The 99th percentile of `|period − h|`, s, to the bin's upper edge
    /// ([`BIN_SECS`]); `None` before the first period.
    pub fn p99_jitter_secs(&self) -> Option<f64> {
        if self.periods == 0 {
            return None;
        }
        let mut seen = 0u64;
        let bin = self
            .histogram
            .iter()
            .position(|&c| {
                seen += u64::from(c);
                seen as f64 >= 0.99 * self.periods as f64
            })
            .unwrap_or(BINS - 1);
        Some((bin + 1) as f64 * BIN_SECS)
    }

    /// How many deadlines were skipped because the loop woke too late.
    pub fn skipped(&self) -> u64 {
        self.skipped
    }

    /// How many late starts moved the grid.
    pub fn regridded(&self) -> u64 {
        self.regridded
    }
}

#[cfg(test)]
mod tests {
    use super::Schedule;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn on_time_starts_keep_the_grid_and_a_small_lateness_does_not_move_it() {
        let mut s = Schedule::new(0.005);
        assert!(close(s.deadline_secs(), 0.005));
        s.arrived(0.0051); // 0.1 ms late: the sleep's granularity
        assert!(close(s.deadline_secs(), 0.010));
        s.arrived(0.0100);
        assert!(close(s.deadline_secs(), 0.015));
        assert!(close(s.max_jitter_secs(), 0.0001));
        assert_eq!((s.skipped(), s.regridded()), (0, 0));
    }

    #[test]
    fn a_late_start_moves_the_grid_so_the_next_period_is_a_full_h() {
        let mut s = Schedule::new(0.005);
        s.arrived(0.005);
        s.arrived(0.0122); // deadline 0.010, 2.2 ms late
        assert!(close(s.deadline_secs(), 0.0172), "{}", s.deadline_secs());
        assert_eq!((s.skipped(), s.regridded()), (0, 1));
        s.arrived(0.0172);
        assert!(close(s.deadline_secs(), 0.0222));
    }

    #[test]
    fn a_start_later_than_whole_periods_skips_them_and_moves_the_grid_by_the_rest() {
        let mut s = Schedule::new(0.005);
        s.arrived(0.005);
        s.arrived(0.0221); // deadline 0.010: 0.015 and 0.020 were missed too
        assert_eq!(s.skipped(), 2);
        assert_eq!(s.regridded(), 1);
        assert!(close(s.deadline_secs(), 0.0271), "{}", s.deadline_secs());
        assert!(close(s.max_jitter_secs(), 0.0121));
    }

    #[test]
    fn p99_of_the_jitter_is_the_bin_that_holds_the_99th_percentile() {
        let mut s = Schedule::new(0.005);
        assert_eq!(s.p99_jitter_secs(), None);
        // 990 periods 0.02 ms long of h (bin 0), 10 of 3.01 ms (bin 60).
        let mut t = 0.0;
        for k in 0..1000 {
            t += if k % 100 == 99 { 0.008_01 } else { 0.005_02 };
            s.arrived(t);
        }
        assert!(close(s.p99_jitter_secs().unwrap_or(0.0), 0.000_05));
        // One more long one puts the 99th percentile among the long ones.
        t += 0.008_01;
        s.arrived(t);
        assert!(close(s.p99_jitter_secs().unwrap_or(0.0), 0.003_05));
        assert!((s.max_jitter_secs() - 0.003_01).abs() < 1e-9);
    }
}
