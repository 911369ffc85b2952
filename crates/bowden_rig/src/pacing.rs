//! The 200 Hz loop's schedule, one policy for `bowden drive` and the page's
//! worker (through wasm). It holds no clock: the host sleeps until
//! [`Pacing::wake_secs`] and asks [`Pacing::due`] what its wake-up is for.
//!
//! - Periods start on a grid, the k-th at `origin + k·h`, so a timer's usual
//!   lateness never accumulates into the loop's rate.
//! - **No period is shorter than h.** A start later than [`REGRID_SECS`]
//!   moves the grid by its lateness instead of cutting the next period
//!   short: for a controller and an observer that assume h, one long
//!   interval is better than a long one and a short one.
//! - After a stall of more than a period, the missed periods are skipped
//!   and counted, never run back to back, so the loop cannot outpace the
//!   motor's replies.
//! - **The watchdog in time.** When the session's watchdog deadline
//!   ([`RigSession::watchdog_deadline`](crate::RigSession::watchdog_deadline))
//!   comes before the next period, the host wakes then and calls
//!   [`RigSession::watch`](crate::RigSession::watch): at h = 50 ms the motor
//!   is off 15 ms after an unanswered command, not 50.
//!
//! It also keeps the statistics of the periods it is told to measure (the
//! run's): `|(t_k − t_{k−1}) − h|` in bins of [`BIN_SECS`], the longest
//! periods, the skips and the moves of the grid.
//!
//! ```
//! use bowden_rig::pacing::{Due, Pacing};
//! let mut p = Pacing::new(0.005, 0.0);
//! assert_eq!(p.wake_secs(None), 0.005);
//! assert_eq!(p.due(0.005, None, true), Due::Period { skipped: 0 });
//! // A watchdog deadline before the next period is woken for.
//! assert_eq!(p.wake_secs(Some(0.008)), 0.008);
//! assert_eq!(p.due(0.008, Some(0.008), true), Due::Watchdog);
//! assert_eq!(p.due(0.0085, None, true), Due::Early);
//! // 12.1 ms late: two periods are skipped, and the next is a full h away.
//! assert_eq!(p.due(0.0221, None, true), Due::Period { skipped: 2 });
//! assert!((p.deadline_secs() - 0.0271).abs() < 1e-12);
//! ```

use alloc::vec;
use alloc::vec::Vec;

/// Lateness under this keeps the grid: a wait's own granularity.
pub const REGRID_SECS: f64 = 0.000_25;
/// `|period − h|` is counted in bins of this width.
pub const BIN_SECS: f64 = 0.000_05;
/// Bins up to 100 ms; the last one holds everything longer.
const BINS: usize = 2000;
/// A wake-up this close before a time counts as at it: a host's clock in
/// another unit (the page's milliseconds) rounds by about this much.
const EPS_SECS: f64 = 1e-9;
/// How many of the longest periods are kept.
pub const WORST: usize = 5;

/// What a host's wake-up is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Due {
    /// A control period starts now: tick the session. `skipped` periods
    /// were missed before it and are not run.
    Period {
        /// Periods skipped.
        skipped: u64,
    },
    /// Only the watchdog: call the session's `watch(now)`.
    Watchdog,
    /// Nothing yet: wait until [`Pacing::wake_secs`].
    Early,
}

/// A long period and when it ended.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LongPeriod {
    /// Its length, s.
    pub secs: f64,
    /// When it ended, s since the statistics were reset.
    pub at_secs: f64,
}

/// What the measured periods were like.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PacingStats {
    /// Periods measured.
    pub periods: u64,
    /// The 99th percentile of `|period − h|`, to its bin's upper edge, s;
    /// `None` before the first period.
    pub p99_jitter_secs: Option<f64>,
    /// The largest `|period − h|`, s.
    pub max_jitter_secs: f64,
    /// The longest period, s.
    pub max_period_secs: f64,
    /// The [`WORST`] longest periods, longest first.
    pub worst: Vec<LongPeriod>,
    /// Periods skipped after a stall (missed deadlines).
    pub skipped: u64,
    /// Late starts that moved the grid.
    pub regridded: u64,
}

/// The schedule of a loop of period h. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct Pacing {
    period_secs: f64,
    next_secs: f64,
    last_start_secs: Option<f64>,
    since_secs: f64,
    histogram: Vec<u32>,
    stats: PacingStats,
}

impl Pacing {
    /// A schedule of period `period_secs` whose first period starts one
    /// period after `now_secs`.
    pub fn new(period_secs: f64, now_secs: f64) -> Self {
        Self {
            period_secs,
            next_secs: now_secs + period_secs,
            last_start_secs: None,
            since_secs: now_secs,
            histogram: vec![0; BINS],
            stats: PacingStats {
                // Room for one more than is kept: inserting never allocates.
                worst: Vec::with_capacity(WORST + 1),
                ..PacingStats::default()
            },
        }
    }

    /// The period h, s.
    pub fn period_secs(&self) -> f64 {
        self.period_secs
    }

    /// When the next period starts.
    pub fn deadline_secs(&self) -> f64 {
        self.next_secs
    }

    /// When the host should wake: the next period, or the watchdog's
    /// deadline if that comes first.
    pub fn wake_secs(&self, watchdog_secs: Option<f64>) -> f64 {
        watchdog_secs.map_or(self.next_secs, |w| w.min(self.next_secs))
    }

    /// The host woke at `now_secs`: what for. A period moves the grid on
    /// (skipping what was missed) and, if `measuring`, is counted in the
    /// statistics, with the one that ended at its start.
    pub fn due(&mut self, now_secs: f64, watchdog_secs: Option<f64>, measuring: bool) -> Due {
        if now_secs.is_nan() || now_secs < self.next_secs - EPS_SECS {
            return if watchdog_secs.is_some_and(|w| now_secs >= w - EPS_SECS) {
                Due::Watchdog
            } else {
                Due::Early
            };
        }
        let h = self.period_secs;
        let late = now_secs - self.next_secs;
        let mut skipped = 0;
        if late > REGRID_SECS {
            let missed = bowden_core::math::floor(late / h);
            skipped = missed as u64;
            if late - missed * h > REGRID_SECS {
                // The rest moves the grid: the next period is a full h.
                self.next_secs = now_secs + h;
                if measuring {
                    self.stats.regridded += 1;
                }
            } else {
                self.next_secs += (missed + 1.0) * h;
            }
            if measuring {
                self.stats.skipped += skipped;
            }
        } else {
            self.next_secs += h;
        }
        if let (true, Some(last)) = (measuring, self.last_start_secs) {
            self.measure(now_secs - last, now_secs);
        }
        self.last_start_secs = Some(now_secs);
        Due::Period { skipped }
    }

    fn measure(&mut self, period: f64, now_secs: f64) {
        let jitter = (period - self.period_secs).abs();
        if !jitter.is_finite() {
            return;
        }
        let s = &mut self.stats;
        s.periods += 1;
        s.max_jitter_secs = s.max_jitter_secs.max(jitter);
        s.max_period_secs = s.max_period_secs.max(period);
        // Truncation is the binning: a jitter in [i·w, (i+1)·w) is bin i.
        let bin = ((jitter / BIN_SECS) as usize).min(BINS - 1);
        if let Some(count) = self.histogram.get_mut(bin) {
            *count += 1;
        }
        let at = s.worst.partition_point(|w| w.secs >= period);
        if at < WORST {
            s.worst.insert(
                at,
                LongPeriod {
                    secs: period,
                    at_secs: now_secs - self.since_secs,
                },
            );
            s.worst.truncate(WORST);
        }
    }

    /// The measured periods' `|period − h|` in `bins` bins of
    /// `width_secs` each, from 0; the last bin also holds every longer one.
    /// What the page's loop-period histogram draws.
    pub fn histogram(&self, width_secs: f64, bins: usize) -> Vec<u32> {
        let mut out = vec![0u32; bins.max(1)];
        let last = out.len() - 1;
        for (i, &count) in self.histogram.iter().enumerate() {
            // The fine bin's lower edge decides where it goes.
            let at = (i as f64 * BIN_SECS / width_secs) as usize;
            out[at.min(last)] += count;
        }
        out
    }

    /// The statistics of the measured periods.
    pub fn stats(&self) -> PacingStats {
        let mut s = self.stats.clone();
        if s.periods > 0 {
            let mut seen = 0u64;
            let bin = self
                .histogram
                .iter()
                .position(|&c| {
                    seen += u64::from(c);
                    seen as f64 >= 0.99 * s.periods as f64
                })
                .unwrap_or(BINS - 1);
            s.p99_jitter_secs = Some((bin + 1) as f64 * BIN_SECS);
        }
        s
    }

    /// Starts the statistics afresh at `now_secs` (a run's start); the grid
    /// stays.
    pub fn reset_stats(&mut self, now_secs: f64) {
        self.histogram.fill(0);
        let mut worst = core::mem::take(&mut self.stats.worst);
        worst.clear();
        self.stats = PacingStats {
            worst,
            ..PacingStats::default()
        };
        self.since_secs = now_secs;
        self.last_start_secs = None;
    }
}
