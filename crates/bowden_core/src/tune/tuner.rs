//! The search: a seeded (1+λ) evolution strategy, step by step.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;

use crate::encoder::Normal;
use crate::gain_check::{
    check, disturbance_bound_rad_s2, disturbance_bound_turning_points, GainCheck,
};
use crate::link;
use crate::math::{deg_to_rad, rad_to_deg};
use crate::metrics::Metrics;
use crate::params::{ParamKind, ParamSpec};
use crate::scenario::{
    ControllerKind, ExperimentKind, GainUnits, Lambda0Source, ObserverKind, Scenario,
};

use super::gains::{four_digits, Bounds, Gains, TUNED_KEYS};
use super::options::{Objective, Over, TuneError, TuneOptions, MAX_GENERATIONS, MAX_OFFSPRING};

/// Noise seeds each candidate is run with, per grid point.
pub const TRAIN_SEEDS: usize = 3;

/// Noise seeds of the held-out check, none of them a training seed.
pub const HELD_OUT_SEEDS: usize = 3;

/// The highest score a candidate may have at any grid point, on its worst
/// training seed (the base scores 1): 5 % better, so that the noise
/// between seeds (about ±4 % of the ITAE from one seed to another at the
/// defaults) does not make a candidate that is better on the training
/// seeds worse on others.
pub const ACCEPT: f64 = 0.95;

/// A candidate's score: how far it is above [`ACCEPT`] at its worst point
/// (0 when accepted), then the aggregate. Lower is better, violation
/// first.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Score {
    violation: f64,
    value: f64,
}

impl Score {
    const REJECTED: Self = Self {
        violation: f64::INFINITY,
        value: f64::INFINITY,
    };

    fn better_than(&self, other: &Self) -> bool {
        match self.violation.total_cmp(&other.violation) {
            core::cmp::Ordering::Less => true,
            core::cmp::Ordering::Greater => false,
            core::cmp::Ordering::Equal => self.value < other.value,
        }
    }
}

/// How a point's seeds make its score.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SeedRule {
    /// The worst seed's: the search's, so that a candidate that is better
    /// on average but worse on one seed is not accepted.
    Worst,
    /// Their mean: the held-out check's.
    Mean,
}

/// One point of the range: a grid point, a held-out bend between them, or
/// where the disturbance bound is largest.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Point {
    /// The bending angle, deg.
    pub phi_deg: f64,
    /// The friction coefficient.
    pub mu: f64,
}

impl core::fmt::Display for Point {
    /// `φ = 452.4°, μ = 0.1`: each to 4 significant digits.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "φ = {}°, μ = {}",
            four_digits(self.phi_deg),
            four_digits(self.mu)
        )
    }
}

/// One point of the result: the base's and the tuned gains' metrics on
/// the held-out seeds (means over them), and the tuned gains' scores.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PointReport {
    /// The bending angle, deg.
    pub phi_deg: f64,
    /// The friction coefficient.
    pub mu: f64,
    /// Whether this is a held-out bend, between the grid points (the
    /// midpoints), which the search never ran; else a grid point.
    pub held_out_bend: bool,
    /// The base's gains.
    pub before: Metrics,
    /// The tuned gains.
    pub after: Metrics,
    /// The tuned gains' score on the training seeds as the search took it,
    /// the worst seed's: at most [`ACCEPT`]. `None` at a held-out bend.
    pub train_score: Option<f64>,
    /// The same as the mean of the training seeds, as [`Self::score`] is
    /// taken. `None` at a held-out bend.
    pub train_mean: Option<f64>,
    /// The tuned gains' score on the held-out seeds, their mean (the
    /// base's is 1).
    pub score: f64,
    /// Whether the tuned gains are no worse than the base's here: score ≤ 1.
    pub never_worse: bool,
}

/// The progress of a tune, after each step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Progress {
    /// Steps done.
    pub step: usize,
    /// Steps in all: the reference, the generations, the held-out check.
    pub steps: usize,
    /// Runs so far.
    pub runs: usize,
    /// Candidates run so far.
    pub candidates: usize,
    /// The best accepted candidate's aggregate score on the training
    /// seeds, if there is one yet.
    pub best: Option<f64>,
}

/// A finished tune.
#[derive(Clone, Debug, PartialEq)]
pub struct TuneResult {
    /// The base with the tuned gains, as a link.
    pub link: String,
    /// The tuned values: [`TUNED_KEYS`], then `eps`.
    pub params: Vec<(&'static str, f64)>,
    /// The units of the tuned gains.
    pub units: GainUnits,
    /// Per grid point, then per held-out bend, on the held-out seeds.
    pub per_point: Vec<PointReport>,
    /// Whether the tuned gains pass the gain check at every grid point and
    /// held-out bend, and with the λ0 of the whole range.
    pub gain_check_ok: bool,
    /// The gain check with the λ0 of the whole range.
    pub gain_check: GainCheck,
    /// λ0 of (14), in the units the controller's output is applied in.
    pub lambda0_ctrl: f64,
    /// λ0 of (19), in the tune's units.
    pub lambda0_obs: f64,
    /// Where the disturbance bound is largest over the range: a grid point
    /// or a point between them.
    pub worst_point: Point,
    /// The tuned gains' aggregate score on the training seeds, each grid
    /// point's the worst seed's: what the search minimised.
    pub train_score: f64,
    /// The same with each grid point's the mean of the training seeds: the
    /// one to compare with [`Self::held_out_score`].
    pub train_mean_score: f64,
    /// The aggregate over the grid points on the held-out seeds (means).
    pub held_out_score: f64,
    /// The aggregate over the held-out bends on the held-out seeds
    /// (means); `None` for a range of one point.
    pub held_out_bends_score: Option<f64>,
    /// The training noise seeds.
    pub train_seeds: Vec<u32>,
    /// The held-out noise seeds.
    pub held_out_seeds: Vec<u32>,
    /// Candidates run (those the gain check rejected are not).
    pub candidates: usize,
    /// Candidates the gain check or the table rejected.
    pub rejected: usize,
    /// Runs in all.
    pub runs: usize,
    /// The options.
    pub options: TuneOptions,
}

impl TuneResult {
    /// Whether the tuned gains are no worse than the base's at every grid
    /// point and held-out bend on the held-out seeds.
    pub fn never_worse(&self) -> bool {
        self.per_point.iter().all(|p| p.never_worse)
    }
}

/// The held-out bends of a grid of `phis` × `mus`: the midpoints between
/// neighbouring φ, at each midpoint between neighbouring μ (so cell
/// centres on a φ × μ grid; with one μ, the φ midpoints at it). None for a
/// grid of one point.
fn midpoints(phis: &[f64], mus: &[f64]) -> Vec<Point> {
    let mids =
        |v: &[f64]| -> Vec<f64> { v.windows(2).map(|w| w[0] + (w[1] - w[0]) / 2.0).collect() };
    let (phi_mids, mu_mids) = (mids(phis), mids(mus));
    if phi_mids.is_empty() && mu_mids.is_empty() {
        return Vec::new();
    }
    let phis = if phi_mids.is_empty() {
        phis.to_vec()
    } else {
        phi_mids
    };
    let mus = if mu_mids.is_empty() {
        mus.to_vec()
    } else {
        mu_mids
    };
    phis.iter()
        .flat_map(|&phi_deg| mus.iter().map(move |&mu| Point { phi_deg, mu }))
        .collect()
}

/// The largest disturbance bound (rad/s²) over the whole box of φ and μ
/// that `points` span, not only at the points, and where it is.
///
/// The bound depends on μ and φ only through μφ, which takes every value
/// from its smallest to its largest in the box (for φ, μ ≥ 0, as the table
/// has them), so its largest is at the box's corners (grid points) or at a
/// turning point inside ([`disturbance_bound_turning_points`]), taken at
/// the largest μ where the φ it needs is in the box, else at the smallest
/// φ. Each is evaluated as the gain check evaluates it; the grid points
/// win ties.
fn largest_bound(base: &Scenario, points: &[Point]) -> (f64, Point) {
    let bound_at = |p: Point| {
        let mut s = base.clone();
        s.phi_deg = p.phi_deg;
        s.mu = p.mu;
        disturbance_bound_rad_s2(&s)
    };
    let mut worst = (f64::NEG_INFINITY, points[0]);
    let mut consider = |p: Point| {
        let b = bound_at(p);
        if b > worst.0 {
            worst = (b, p);
        }
    };
    for p in points {
        consider(*p);
    }
    let fold = |f: fn(&Point) -> f64, pick: fn(f64, f64) -> f64, from: f64| {
        points.iter().map(f).fold(from, pick)
    };
    let (phi_lo, phi_hi) = (
        fold(|p| p.phi_deg, f64::min, f64::INFINITY),
        fold(|p| p.phi_deg, f64::max, f64::NEG_INFINITY),
    );
    let (mu_lo, mu_hi) = (
        fold(|p| p.mu, f64::min, f64::INFINITY),
        fold(|p| p.mu, f64::max, f64::NEG_INFINITY),
    );
    if phi_lo >= 0.0 && mu_lo >= 0.0 {
        let (lo, hi) = (mu_lo * deg_to_rad(phi_lo), mu_hi * deg_to_rad(phi_hi));
        for x in disturbance_bound_turning_points(base) {
            if !(lo < x && x < hi) {
                continue;
            }
            let phi_deg = rad_to_deg(x / mu_hi);
            let p = if phi_deg >= phi_lo {
                Point {
                    phi_deg: phi_deg.min(phi_hi),
                    mu: mu_hi,
                }
            } else {
                Point {
                    phi_deg: phi_lo,
                    mu: (x / deg_to_rad(phi_lo)).clamp(mu_lo, mu_hi),
                }
            };
            consider(p);
        }
    }
    worst
}

/// splitmix64: the noise seeds from the tune's seed.
fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// [`TRAIN_SEEDS`] training and then [`HELD_OUT_SEEDS`] held-out noise
/// seeds, all different, within the table's `seed` range.
fn noise_seeds(seed: u64) -> Vec<u32> {
    let mut out: Vec<u32> = Vec::with_capacity(TRAIN_SEEDS + HELD_OUT_SEEDS);
    let mut x = seed ^ 0x7475_6e65; // "tune"
    while out.len() < TRAIN_SEEDS + HELD_OUT_SEEDS {
        x = splitmix(x);
        let s = (x >> 32) as u32;
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}

#[derive(Clone, Debug, PartialEq)]
enum Phase {
    Reference,
    Generation(usize),
    HeldOut,
    Done,
}

/// A tune in progress: ask it for its [`Tuner::pending`] runs, run them
/// (in any order, anywhere), and [`Tuner::tell`] it their metrics in the
/// order asked.
#[derive(Clone, Debug)]
pub struct Tuner {
    base: Scenario,
    options: TuneOptions,
    points: Vec<Point>,
    /// The held-out bends: the midpoints between the grid points.
    between: Vec<Point>,
    worst_point: Point,
    bounds: Bounds,
    seeds: Vec<u32>,
    phase: Phase,
    pending: Vec<Scenario>,
    /// The candidates of the current generation, `None` if rejected unrun.
    candidates: Vec<(Gains, [f64; 7], bool)>,
    /// The base's mean ITAE and Joule at each point on the training seeds.
    reference: Vec<Metrics>,
    parent: Option<([f64; 7], Gains, Score)>,
    /// The parent's score at each point on the training seeds.
    parent_points: Vec<f64>,
    /// The same with each point's seeds' mean.
    parent_means: Vec<f64>,
    start: [f64; 7],
    sigma: f64,
    normal: Normal,
    runs: usize,
    ran: usize,
    rejected: usize,
    result: Option<TuneResult>,
}

/// The coordinates' mutation scales: the margins and k1, k2 are on a log
/// scale (1 = a factor of e); α on its own, narrow range.
const SCALES: [f64; 7] = [1.0, 1.0, 0.05, 1.0, 1.0, 1.0, 1.0];

/// The first step size of the mutations, and its bounds.
const SIGMA0: f64 = 0.4;
const SIGMA_MIN: f64 = 0.02;
const SIGMA_MAX: f64 = 1.5;

/// The spread of generation 0's random starts around the base, in the
/// same scale.
const START_SPREAD: f64 = 1.0;

impl Tuner {
    /// A tune of `base` with `options`, checked before any work: the
    /// options, the observer, the budget, and that the gain check can hold
    /// at all over the range.
    pub fn new(base: &Scenario, options: TuneOptions) -> Result<Self, TuneError> {
        for (what, value, min, max) in [
            ("generations", options.generations, 0, MAX_GENERATIONS),
            ("offspring", options.offspring, 1, MAX_OFFSPRING),
        ] {
            if !(min..=max).contains(&value) {
                return Err(TuneError::BadBudget {
                    what,
                    value,
                    min,
                    max,
                });
            }
        }
        if options.phis_deg.is_empty() {
            return Err(TuneError::EmptyRange {
                flag: "--phi",
                text: String::new(),
                why: "no points",
            });
        }
        if base.obs == ObserverKind::Diff {
            return Err(TuneError::NoObserverGains);
        }
        let mut base = base.clone();
        base.exp = ExperimentKind::Step;
        base.ctrl = ControllerKind::Twisting;
        let mus = if options.mus.is_empty() {
            vec![base.mu]
        } else {
            options.mus.clone()
        };
        let points: Vec<Point> = options
            .phis_deg
            .iter()
            .flat_map(|&phi_deg| mus.iter().map(move |&mu| Point { phi_deg, mu }))
            .collect();
        let between = midpoints(&options.phis_deg, &mus);
        let runs = Self::runs_bound_of(points.len(), between.len(), &options);
        crate::budget::check(crate::budget::Command::Tune(runs), &base)
            .map_err(|e| TuneError::OverBudget(e.to_string()))?;
        // λ0 from the largest disturbance bound over the range.
        let (worst_bound, worst_point) = largest_bound(&base, &points);
        let bounds = Bounds {
            lambda0_ctrl: worst_bound,
            lambda0_obs: worst_bound * options.units.per_rad(),
        };
        let start_gains = Gains::of(&base).converted(base.eps, base.gain_units, options.units);
        let mut start = start_gains.coordinates(bounds);
        let mut tuner = Self {
            normal: Normal::new(splitmix(options.seed)),
            seeds: noise_seeds(options.seed),
            base,
            points,
            between,
            worst_point,
            bounds,
            phase: Phase::Reference,
            pending: Vec::new(),
            candidates: Vec::new(),
            reference: Vec::new(),
            parent: None,
            parent_points: Vec::new(),
            parent_means: Vec::new(),
            start,
            sigma: SIGMA0,
            runs: 0,
            ran: 0,
            rejected: 0,
            result: None,
            options,
        };
        // The explicit observer's stability at h bounds k4 by k2/h from
        // above, and (19) from below: where the base's k2 leaves no room,
        // start from the smallest k2 that does.
        if tuner
            .check_gains(&Gains::of_coordinates(&start, bounds))
            .is_err()
            && tuner.base.obs == ObserverKind::StoExplicit
        {
            let (h, l0) = (tuner.base.h_secs(), bounds.lambda0_obs);
            let k2 = 1.2 * (h * l0 + crate::math::sqrt(h * h * l0 * l0 + 4.0 * h * l0 * l0)) / 2.0;
            if k2 > libm::exp(start[4]) + 1.0 {
                start[4] = libm::log(k2 - 1.0);
                let k4_min = l0 * (l0 + k2) / k2;
                let k4 = crate::math::sqrt(k4_min * (k2 / h));
                start[6] = libm::log(libm::fmax(k4 - k4_min, 1e-3));
                tuner.start = start;
            }
        }
        if let Err(condition) = tuner.check_gains(&Gains::of_coordinates(&tuner.start, bounds)) {
            return Err(TuneError::Infeasible {
                condition,
                lambda0: bounds.lambda0_obs,
                phi_deg: worst_point.phi_deg,
                mu: worst_point.mu,
                units: units_name(tuner.options.units),
            });
        }
        tuner.pending = tuner.runs_of(
            &tuner.points,
            &Gains::of(&tuner.base),
            tuner.base.gain_units,
            tuner.train(),
        );
        Ok(tuner)
    }

    /// The most runs a tune of `points` grid points and `between` held-out
    /// bends with `options` takes.
    fn runs_bound_of(points: usize, between: usize, options: &TuneOptions) -> usize {
        points * TRAIN_SEEDS * (1 + (options.generations + 1) * options.offspring)
            + (points + between) * 2 * HELD_OUT_SEEDS
    }

    /// λ0 of (14) (rad/s²) and of (19) (in the tune's units), and the point
    /// of the range where the disturbance bound they come from is largest.
    pub fn lambda0(&self) -> (f64, f64, Point) {
        (
            self.bounds.lambda0_ctrl,
            self.bounds.lambda0_obs,
            self.worst_point,
        )
    }

    /// The most runs this tune takes.
    pub fn runs_bound(&self) -> usize {
        Self::runs_bound_of(self.points.len(), self.between.len(), &self.options)
    }

    /// The held-out bends: the midpoints between neighbouring grid points
    /// (cell centres on a φ × μ grid), run only in the held-out check.
    pub fn held_out_bends(&self) -> &[Point] {
        &self.between
    }

    fn train(&self) -> &[u32] {
        &self.seeds[..TRAIN_SEEDS]
    }

    fn held_out(&self) -> &[u32] {
        &self.seeds[TRAIN_SEEDS..]
    }

    /// The gain check of `gains` at the worst point, or the first failure.
    fn check_gains(&self, gains: &Gains) -> Result<GainCheck, String> {
        if !gains.within_table() {
            let eps = four_digits(1.0 - gains.values[2]);
            let outside = TUNED_KEYS
                .iter()
                .zip(gains.values)
                .chain(core::iter::once((&"eps", eps)))
                .find_map(|(k, v)| match ParamSpec::find(k).map(|s| s.kind) {
                    Some(ParamKind::Number { min, max, .. }) if !(min <= v && v <= max) => {
                        Some(format!(
                            "`{k}` = {} is outside the table's {min} to {max}",
                            four_digits(v)
                        ))
                    }
                    _ => None,
                });
            return Err(outside.unwrap_or_else(|| String::from("a gain is not a finite number")));
        }
        let g = self.check_at(gains, self.worst_point);
        match g.first_failure() {
            Some(c) => Err(format!("{} {}: {}", c.equation, c.inequality, c.detail)),
            None => Ok(g),
        }
    }

    /// The gain check of `gains` at `p`, λ0 derived there.
    fn check_at(&self, gains: &Gains, p: Point) -> GainCheck {
        let mut s = self.base.clone();
        gains.apply(&mut s, self.options.units);
        s.phi_deg = p.phi_deg;
        s.mu = p.mu;
        s.lambda0_src = Lambda0Source::Derived;
        check(&s)
    }

    /// The step runs of `gains` in `units` at every point of `points` and
    /// seed, point by point.
    fn runs_of(
        &self,
        points: &[Point],
        gains: &Gains,
        units: GainUnits,
        seeds: &[u32],
    ) -> Vec<Scenario> {
        let mut out = Vec::with_capacity(points.len() * seeds.len());
        for p in points {
            for &seed in seeds {
                let mut s = self.base.clone();
                gains.apply(&mut s, units);
                if units == self.base.gain_units && *gains == Gains::of(&self.base) {
                    // The base's own gains, ε and all, unchanged.
                    s.eps = self.base.eps;
                }
                s.phi_deg = p.phi_deg;
                s.mu = p.mu;
                s.seed = f64::from(seed);
                out.push(s);
            }
        }
        out
    }

    /// The runs the current step needs, in the order [`Tuner::tell`] wants
    /// their metrics. Empty when done (or when a generation's every
    /// candidate was rejected unrun: tell it an empty list).
    pub fn pending(&self) -> &[Scenario] {
        &self.pending
    }

    /// The pending runs as links, for a page's workers.
    pub fn pending_links(&self) -> Vec<String> {
        self.pending.iter().map(link::encode).collect()
    }

    /// Whether the tune is over.
    pub fn is_done(&self) -> bool {
        self.phase == Phase::Done
    }

    /// The result, once done.
    pub fn result(&self) -> Option<&TuneResult> {
        self.result.as_ref()
    }

    /// The steps in all.
    pub fn steps(&self) -> usize {
        self.options.generations + 3
    }

    /// Where the tune is.
    pub fn progress(&self) -> Progress {
        let step = match self.phase {
            Phase::Reference => 0,
            Phase::Generation(g) => g + 1,
            Phase::HeldOut => self.options.generations + 2,
            Phase::Done => self.steps(),
        };
        Progress {
            step,
            steps: self.steps(),
            runs: self.runs,
            candidates: self.ran,
            best: self
                .parent
                .as_ref()
                .filter(|(_, _, s)| s.violation == 0.0)
                .map(|(_, _, s)| s.value),
        }
    }

    /// The score of a candidate from its runs at every point (training
    /// seeds), and the points' scores.
    fn score(
        &self,
        metrics: &[Metrics],
        seeds: usize,
        reference: &[Metrics],
        seed_rule: SeedRule,
    ) -> (Score, Vec<f64>) {
        let mut points = Vec::with_capacity(self.points.len());
        for (chunk, base) in metrics.chunks(seeds).zip(reference.chunks(seeds)) {
            // Each seed against the base on the same seed: the same noise.
            let ratios = chunk.iter().zip(base).map(|(m, b)| {
                let itae = m.itae_deg_s / b.itae_deg_s;
                let v = match self.options.objective {
                    Objective::Itae => itae,
                    Objective::ItaeJoule => 0.5 * (itae + m.joule_ma2s / b.joule_ma2s),
                };
                if v.is_finite() {
                    v
                } else {
                    f64::INFINITY
                }
            });
            let v = match seed_rule {
                SeedRule::Worst => ratios.fold(f64::NEG_INFINITY, f64::max),
                SeedRule::Mean => ratios.sum::<f64>() / chunk.len().max(1) as f64,
            };
            points.push(v);
        }
        let worst = points.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let value = self.aggregate(&points);
        let violation = if worst.is_finite() {
            libm::fmax(worst - ACCEPT, 0.0)
        } else {
            f64::INFINITY
        };
        (Score { violation, value }, points)
    }

    /// The points' scores made one by [`TuneOptions::over`].
    fn aggregate(&self, points: &[f64]) -> f64 {
        match self.options.over {
            Over::Worst => points.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Over::Mean => points.iter().sum::<f64>() / points.len() as f64,
        }
    }

    /// The metrics of the pending runs, in order; moves to the next step.
    pub fn tell(&mut self, metrics: &[Metrics]) -> Result<(), TuneError> {
        if metrics.len() != self.pending.len() {
            return Err(TuneError::WrongResults {
                wanted: self.pending.len(),
                got: metrics.len(),
            });
        }
        self.runs += metrics.len();
        match self.phase.clone() {
            Phase::Reference => {
                self.reference = metrics.to_vec();
                self.phase = Phase::Generation(0);
                self.ask(0);
            }
            Phase::Generation(g) => {
                self.select(metrics);
                if g < self.options.generations {
                    self.phase = Phase::Generation(g + 1);
                    self.ask(g + 1);
                } else {
                    self.phase = Phase::HeldOut;
                    self.ask_held_out();
                }
            }
            Phase::HeldOut => {
                self.finish(metrics);
                self.phase = Phase::Done;
                self.pending.clear();
            }
            Phase::Done => {}
        }
        Ok(())
    }

    /// Generation `g`'s candidates and their runs.
    fn ask(&mut self, g: usize) {
        let centre = match (&self.parent, g) {
            (Some((u, _, _)), g) if g > 0 => *u,
            _ => self.start,
        };
        let spread = if g == 0 { START_SPREAD } else { self.sigma };
        self.candidates.clear();
        for i in 0..self.options.offspring {
            let mut u = centre;
            // Generation 0 keeps the base itself as its first candidate.
            if !(g == 0 && i == 0) {
                for (j, x) in u.iter_mut().enumerate() {
                    *x += spread * SCALES[j] * self.normal.sample();
                }
            }
            let gains = Gains::of_coordinates(&u, self.bounds);
            let ok = self.check_gains(&gains).is_ok();
            if !ok {
                self.rejected += 1;
            }
            self.candidates.push((gains, u, ok));
        }
        let units = self.options.units;
        let mut pending = Vec::new();
        for (gains, _, ok) in &self.candidates {
            if *ok {
                pending.extend(self.runs_of(&self.points, gains, units, self.train()));
            }
        }
        self.pending = pending;
    }

    /// Scores the generation, keeps the best so far as the parent, and
    /// adapts the step size by the one-fifth rule.
    fn select(&mut self, metrics: &[Metrics]) {
        let per = self.points.len() * TRAIN_SEEDS;
        let mut at = 0;
        let mut successes = 0;
        let parent_score = self.parent.as_ref().map_or(Score::REJECTED, |p| p.2);
        let mut best: Option<([f64; 7], Gains, Score)> = self.parent;
        let mut best_at = None;
        for (gains, u, ok) in &self.candidates {
            if !*ok {
                continue;
            }
            self.ran += 1;
            let (score, _) = self.score(
                &metrics[at..at + per],
                TRAIN_SEEDS,
                &self.reference,
                SeedRule::Worst,
            );
            if score.better_than(&parent_score) {
                successes += 1;
            }
            if best.as_ref().is_none_or(|b| score.better_than(&b.2)) {
                best = Some((*u, *gains, score));
                best_at = Some(at);
            }
            at += per;
        }
        if self.parent.is_some() {
            let rate = successes as f64 / self.candidates.len() as f64;
            self.sigma =
                (self.sigma * libm::exp(0.8 * (rate - 0.2) / 0.8)).clamp(SIGMA_MIN, SIGMA_MAX);
        }
        self.parent = best;
        // A new best: its points' scores by both of the seed rules.
        if let Some(at) = best_at {
            let runs = &metrics[at..at + per];
            self.parent_points = self
                .score(runs, TRAIN_SEEDS, &self.reference, SeedRule::Worst)
                .1;
            self.parent_means = self
                .score(runs, TRAIN_SEEDS, &self.reference, SeedRule::Mean)
                .1;
        }
    }

    /// The grid points, then the held-out bends.
    fn held_out_points(&self) -> Vec<Point> {
        self.points.iter().chain(&self.between).copied().collect()
    }

    fn ask_held_out(&mut self) {
        let held = self.held_out().to_vec();
        let points = self.held_out_points();
        let mut pending =
            self.runs_of(&points, &Gains::of(&self.base), self.base.gain_units, &held);
        if let Some((_, gains, score)) = self.parent {
            if score.violation == 0.0 {
                pending.extend(self.runs_of(&points, &gains, self.options.units, &held));
            }
        }
        self.pending = pending;
    }

    fn finish(&mut self, metrics: &[Metrics]) {
        let Some((_, gains, train)) = self.parent.filter(|p| p.2.violation == 0.0) else {
            return;
        };
        let points = self.held_out_points();
        let n = points.len() * HELD_OUT_SEEDS;
        if metrics.len() < 2 * n {
            return;
        }
        let (before, after) = metrics.split_at(n);
        // The grid points and the held-out bends, each aggregated alone.
        let grid = self.points.len() * HELD_OUT_SEEDS;
        let (held, mut scores) = self.score(
            &after[..grid],
            HELD_OUT_SEEDS,
            &before[..grid],
            SeedRule::Mean,
        );
        let (bends, bend_scores) = self.score(
            &after[grid..],
            HELD_OUT_SEEDS,
            &before[grid..],
            SeedRule::Mean,
        );
        scores.extend(bend_scores);
        let train_mean = self.aggregate(&self.parent_means);
        let per_point = points
            .iter()
            .enumerate()
            .zip(
                before
                    .chunks(HELD_OUT_SEEDS)
                    .zip(after.chunks(HELD_OUT_SEEDS)),
            )
            .zip(&scores)
            .map(|(((i, p), (b, a)), &score)| PointReport {
                phi_deg: p.phi_deg,
                mu: p.mu,
                held_out_bend: i >= self.points.len(),
                train_score: self.parent_points.get(i).copied(),
                train_mean: self.parent_means.get(i).copied(),
                before: mean_metrics(b),
                after: mean_metrics(a),
                score,
                never_worse: score <= 1.0,
            })
            .collect();
        let gain_check = self.check_at(&gains, self.worst_point);
        let gain_check_ok =
            gain_check.all_hold() && points.iter().all(|p| self.check_at(&gains, *p).all_hold());
        let mut tuned = self.base.clone();
        gains.apply(&mut tuned, self.options.units);
        let mut params: Vec<(&'static str, f64)> =
            TUNED_KEYS.iter().copied().zip(gains.values).collect();
        params.push(("eps", tuned.eps));
        self.result = Some(TuneResult {
            link: link::encode(&tuned),
            params,
            units: self.options.units,
            per_point,
            gain_check_ok,
            gain_check,
            lambda0_ctrl: self.bounds.lambda0_ctrl,
            lambda0_obs: self.bounds.lambda0_obs,
            worst_point: self.worst_point,
            train_score: train.value,
            train_mean_score: train_mean,
            held_out_score: held.value,
            held_out_bends_score: (!self.between.is_empty()).then_some(bends.value),
            train_seeds: self.train().to_vec(),
            held_out_seeds: self.held_out().to_vec(),
            candidates: self.ran,
            rejected: self.rejected,
            runs: self.runs,
            options: self.options.clone(),
        });
    }

    /// Once done: the result, or why there is none.
    pub fn outcome(&self) -> Result<&TuneResult, TuneError> {
        if let Some(r) = &self.result {
            return Ok(r);
        }
        // The best candidate's worst point.
        let (worst_score, point) = self.parent_points.iter().zip(&self.points).fold(
            (f64::NEG_INFINITY, self.worst_point),
            |(w, at), (&v, p)| {
                if v > w {
                    (v, *p)
                } else {
                    (w, at)
                }
            },
        );
        Err(TuneError::NoImprovement {
            worst_score,
            phi_deg: point.phi_deg,
            mu: point.mu,
            candidates: self.ran,
        })
    }
}

pub(super) fn units_name(u: GainUnits) -> &'static str {
    match u {
        GainUnits::Radians => "rad",
        GainUnits::Degrees => "deg",
    }
}

/// The field-wise mean of some runs' metrics; an optional field is `None`
/// if any run's is.
fn mean_metrics(metrics: &[Metrics]) -> Metrics {
    let n = metrics.len().max(1) as f64;
    let mean = |f: fn(&Metrics) -> f64| metrics.iter().map(f).sum::<f64>() / n;
    let mean_opt = |f: fn(&Metrics) -> Option<f64>| {
        metrics
            .iter()
            .map(f)
            .try_fold(0.0, |acc, v| v.map(|v| acc + v))
            .map(|s| s / n)
    };
    Metrics {
        sse_deg: mean_opt(|m| m.sse_deg),
        overshoot_deg: mean_opt(|m| m.overshoot_deg),
        rise_time_s: mean_opt(|m| m.rise_time_s),
        itae_deg_s: mean(|m| m.itae_deg_s),
        joule_ma2s: mean(|m| m.joule_ma2s),
        sigma_obs_deg_s: mean(|m| m.sigma_obs_deg_s),
        sigma_bd_deg_s: mean(|m| m.sigma_bd_deg_s),
        mae_deg: mean_opt(|m| m.mae_deg),
        max_delay_s: mean_opt(|m| m.max_delay_s),
    }
}

/// Runs a whole tune here, step by step, calling `on_step` after each.
///
/// ```no_run
/// use bowden_core::tune::{tune, TuneOptions};
/// use bowden_core::Scenario;
/// let r = tune(&Scenario::default(), TuneOptions::default(), |_| {}).unwrap();
/// assert!(r.gain_check_ok);
/// ```
pub fn tune(
    base: &Scenario,
    options: TuneOptions,
    mut on_step: impl FnMut(Progress),
) -> Result<TuneResult, TuneError> {
    let mut tuner = Tuner::new(base, options)?;
    while !tuner.is_done() {
        let metrics: Vec<Metrics> = tuner
            .pending()
            .iter()
            .map(|s| Metrics::of(&crate::sim::run(s), s))
            .collect();
        tuner.tell(&metrics)?;
        on_step(tuner.progress());
    }
    tuner.outcome().cloned()
}
