//! Tuning the twisting controller and its observer: λ1, λ2, α and k1–k4
//! over a range of bending angles (and friction coefficients), within the
//! gain conditions (14), (16) and (19).
//!
//! - **Objective.** Each grid point (φ, μ) scores a candidate by its ITAE
//!   (20), or by its ITAE and its Joule index (21) with equal weights, each
//!   divided by what the base's own gains (the paper's, at the defaults)
//!   give at that point on the same noise seed: the base scores 1
//!   everywhere. A point's score is the worst of its [`TRAIN_SEEDS`]
//!   seeds' in the search, their mean in the held-out check. The tune
//!   minimises the worst or the mean of the points' scores ([`Over`]).
//! - **Acceptance.** A candidate that scores above [`ACCEPT`] at any point
//!   is rejected, whatever its aggregate: the tuned gains are meant to be
//!   no worse than the base's at every bend, with a margin for the seed
//!   noise. They are then checked on [`HELD_OUT_SEEDS`] other seeds, never
//!   seen by the search, at the grid points and at held-out bends between
//!   them (the midpoints, never run by the search), and the report says,
//!   point by point, whether that holds.
//! - **Constraints.** λ0 is the largest disturbance bound
//!   ([`crate::gain_check::disturbance_bound_rad_s2`]) over the whole box
//!   of φ and μ the grid spans, not only at its points (the bound can peak
//!   between them: [`crate::gain_check::disturbance_bound_turning_points`]),
//!   and every candidate is built to satisfy (13),
//!   (14), (16) and (19) with that λ0 ([`Gains`], docs/TUNE.md): the
//!   search moves the margins above the bounds, on a log scale. A
//!   candidate must then pass [`crate::gain_check::check`] at that point
//!   (which adds the explicit observer's own stability at h) and lie within
//!   the parameter table, or it is rejected without being run.
//! - **Optimiser.** An elitist (1+λ) evolution strategy with the
//!   one-fifth success rule for its step size: generation 0 is the base's
//!   gains and [`TuneOptions::offspring`] − 1 random starts around them,
//!   drawn from a PRNG seeded by [`TuneOptions::seed`]; each later
//!   generation mutates the best so far. The budget is fixed:
//!   [`TuneOptions::generations`] generations. Everything is `f64` and
//!   `libm` in a fixed order, so a tune gives the same bits natively and in
//!   wasm.
//!
//! The work is split into steps ([`Tuner::pending`], [`Tuner::tell`]): the
//! base's reference runs, each generation, and the held-out check. Each
//! step's runs are independent, so a page can share them among workers,
//! report progress and cancel between steps; [`tune`] runs them in order.
//!
//! The tune works in [`crate::GainUnits::Radians`] by default. The base's gains
//! are converted to the radian gains of the same controller first (exactly,
//! with `obs_input = model`): the paper's degree convention makes λ0 of
//! (19) 180/π times larger, and the explicit observer's stability at 5 ms
//! then leaves only a narrow band of k2 and k4 (docs/TUNE.md).

mod gains;
#[cfg(feature = "serde")]
mod json;
mod options;
mod tuner;

pub use gains::{Gains, TUNED_KEYS};
#[cfg(feature = "serde")]
pub use json::to_json;
pub use options::{
    parse_range, parse_seed, parse_units, Objective, Over, TuneError, TuneOptions, TuneText,
    MAX_GENERATIONS, MAX_OFFSPRING, MAX_POINTS,
};
pub use tuner::{
    tune, Point, PointReport, Progress, TuneResult, Tuner, ACCEPT, HELD_OUT_SEEDS, TRAIN_SEEDS,
};
