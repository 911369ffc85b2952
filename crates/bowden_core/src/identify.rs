//! Bounded nonlinear least squares: the identifier behind the calibration
//! (and, later, the identification of rig recordings).
//!
//! The solver is MINPACK's Levenberg–Marquardt, as the `levenberg-marquardt`
//! crate ports it, on `nalgebra` built `no_std` with `libm`. Bounds are kept
//! by reparametrisation: the solver moves an unbounded z, and each parameter
//! is `lo + (hi − lo) σ(z)` with the logistic σ, or the same on a log scale
//! for parameters that span decades. The Jacobian is a forward difference in
//! z with a chosen step: a step larger than the rounding noise smooths a
//! residual that is not differentiable everywhere (friction sticks and
//! slips), which is what the calibration needs.
//!
//! Everything is plain `f64` arithmetic and `libm`, in a fixed order, so a fit
//! gives the same bits natively and in wasm ([`Fit::digest_hex`] pins that).

use alloc::string::String;
use alloc::vec::Vec;
use core::cell::RefCell;
use core::fmt;

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn};

use crate::text::Shown;

/// How a bounded parameter maps onto the solver's unbounded coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// `p = lo + (hi − lo) σ(z)`.
    Linear,
    /// `ln p = ln lo + (ln hi − ln lo) σ(z)`, for `0 < lo`: equal steps in z
    /// are equal ratios in p.
    Log,
}

/// One parameter to fit: its name, bounds and scale.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounded {
    /// The parameter's name (a [`crate::PARAMS`] key in the calibration).
    pub key: String,
    /// The smallest value, inclusive.
    pub lo: f64,
    /// The largest value, inclusive.
    pub hi: f64,
    /// How it is reparametrised.
    pub scale: Scale,
}

/// The largest |z| the solver may reach: σ(±36) is within 2⁻⁵² of 0 and 1,
/// so beyond it a parameter no longer moves and its column of the Jacobian
/// is zero.
const Z_MAX: f64 = 36.0;

fn logistic(z: f64) -> f64 {
    1.0 / (1.0 + libm::exp(-z))
}

impl Bounded {
    /// A linear-scale parameter.
    pub fn linear(key: &str, lo: f64, hi: f64) -> Self {
        Self {
            key: key.into(),
            lo,
            hi,
            scale: Scale::Linear,
        }
    }

    /// A log-scale parameter (`lo` must be positive).
    pub fn log(key: &str, lo: f64, hi: f64) -> Self {
        Self {
            key: key.into(),
            lo,
            hi,
            scale: Scale::Log,
        }
    }

    /// The parameter at the unbounded coordinate `z`.
    pub fn value(&self, z: f64) -> f64 {
        let s = logistic(z.clamp(-Z_MAX, Z_MAX));
        match self.scale {
            Scale::Linear => self.lo + (self.hi - self.lo) * s,
            Scale::Log => {
                let (a, b) = (libm::log(self.lo), libm::log(self.hi));
                libm::exp(a + (b - a) * s).clamp(self.lo, self.hi)
            }
        }
        .clamp(self.lo, self.hi)
    }

    /// The coordinate z of `value`, which must lie within the bounds. A value
    /// on a bound maps to ±36, as near the bound as z reaches.
    pub fn coordinate(&self, value: f64) -> f64 {
        let s = match self.scale {
            Scale::Linear => (value - self.lo) / (self.hi - self.lo),
            Scale::Log => {
                let (a, b) = (libm::log(self.lo), libm::log(self.hi));
                (libm::log(value) - a) / (b - a)
            }
        };
        if s <= 0.0 {
            -Z_MAX
        } else if s >= 1.0 {
            Z_MAX
        } else {
            libm::log(s / (1.0 - s)).clamp(-Z_MAX, Z_MAX)
        }
    }

    /// Checks the bounds: finite, `lo < hi`, and `0 < lo` on a log scale.
    pub fn validate(&self) -> Result<(), FitError> {
        let key = || self.key.clone();
        if !(self.lo.is_finite() && self.hi.is_finite()) {
            return Err(FitError::NonFiniteBound { key: key() });
        }
        if self.lo >= self.hi {
            return Err(FitError::InvertedBounds {
                key: key(),
                lo: self.lo,
                hi: self.hi,
            });
        }
        if self.scale == Scale::Log && self.lo <= 0.0 {
            return Err(FitError::LogBoundNotPositive {
                key: key(),
                lo: self.lo,
            });
        }
        Ok(())
    }

    fn check(&self, start: f64) -> Result<(), FitError> {
        self.validate()?;
        if !(self.lo..=self.hi).contains(&start) {
            return Err(FitError::StartOutOfBounds {
                key: self.key.clone(),
                start,
                lo: self.lo,
                hi: self.hi,
            });
        }
        Ok(())
    }
}

/// Why a fit could not start. Each message names the parameter and what is
/// allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum FitError {
    /// Nothing to fit.
    NoParameters,
    /// A bound is NaN or infinite.
    NonFiniteBound {
        /// The parameter.
        key: String,
    },
    /// `lo ≥ hi`.
    InvertedBounds {
        /// The parameter.
        key: String,
        /// The lower bound given.
        lo: f64,
        /// The upper bound given.
        hi: f64,
    },
    /// A log-scale parameter with a lower bound ≤ 0.
    LogBoundNotPositive {
        /// The parameter.
        key: String,
        /// The lower bound given.
        lo: f64,
    },
    /// The starting value lies outside the bounds.
    StartOutOfBounds {
        /// The parameter.
        key: String,
        /// The starting value.
        start: f64,
        /// The lower bound.
        lo: f64,
        /// The upper bound.
        hi: f64,
    },
    /// As many starting values as parameters are needed.
    StartLength {
        /// Parameters.
        params: usize,
        /// Starting values given.
        start: usize,
    },
    /// The residuals at the start are not all finite numbers.
    NonFiniteStart {
        /// The first residual that is not.
        index: usize,
    },
}

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoParameters => write!(f, "nothing to fit; allowed: at least one parameter"),
            Self::NonFiniteBound { key } => write!(
                f,
                "`{}`: a bound is not a finite number; allowed: finite LO < HI",
                Shown(key)
            ),
            Self::InvertedBounds { key, lo, hi } => write!(
                f,
                "`{}`: the bounds {lo}:{hi} are inverted or empty; allowed: LO < HI",
                Shown(key)
            ),
            Self::LogBoundNotPositive { key, lo } => write!(
                f,
                "`{}`: the lower bound {lo} is not positive, and this parameter is fitted on a log scale; allowed: 0 < LO < HI",
                Shown(key)
            ),
            Self::StartOutOfBounds { key, start, lo, hi } => write!(
                f,
                "`{}`: the starting value {start} is outside the bounds; allowed: {lo} to {hi}",
                Shown(key)
            ),
            Self::StartLength { params, start } => write!(
                f,
                "{start} starting values for {params} parameters; allowed: one for each"
            ),
            Self::NonFiniteStart { index } => write!(
                f,
                "residual {index} is not a finite number at the starting values; allowed: a start where every residual is finite"
            ),
        }
    }
}

impl core::error::Error for FitError {}

/// How hard the solver tries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// The forward-difference step in the unbounded coordinate z. Usually
    /// 1e-6 for smooth residuals; the calibration uses a larger one.
    pub fd_step: f64,
    /// The most residual evaluations per parameter (MINPACK's `maxfev` is
    /// this times n + 1). Usually 100.
    pub patience: usize,
    /// MINPACK's relative tolerances on the cost and the step. Usually 1e-8.
    pub tol: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            fd_step: 1e-6,
            patience: 100,
            tol: 1e-8,
        }
    }
}

/// The result of a fit.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Fit {
    /// The fitted values, in the order of the parameters.
    pub values: Vec<f64>,
    /// The residuals at the fitted values.
    pub residuals: Vec<f64>,
    /// ½ Σ r², the minimised cost.
    pub cost: f64,
    /// The cost at the start.
    pub start_cost: f64,
    /// Residual evaluations, Jacobian columns included.
    pub evaluations: usize,
    /// Why the solver stopped, as MINPACK says it.
    pub termination: String,
    /// For each parameter, whether it ended within 0.1 % of its range of a
    /// bound (the data push it past what is allowed).
    pub at_bound: Vec<bool>,
}

impl Fit {
    /// A 64-bit FNV-1a digest of the fitted values' and the residuals' bits,
    /// in hex: equal digests are equal fits, bit for bit.
    pub fn digest_hex(&self) -> String {
        let mut d = crate::digest::Fnv1a::new();
        d.write_f64s(&self.values);
        d.write_f64s(&self.residuals);
        alloc::format!("{:016x}", d.finish())
    }
}

/// Minimises ½ Σ r(p)² over `params`, each within its bounds, from `start`.
///
/// `residuals` gets the parameter values, in order, and returns the
/// residuals; it is called with values within the bounds only, and should
/// return the same number of residuals each time (a non-finite one makes the
/// solver step back).
///
/// ```
/// use bowden_core::identify::{fit, Bounded, FitOptions};
/// // y = a e^{−b t} through three exact points, a ∈ [0, 10], b ∈ [0.01, 10].
/// let t = [0.0, 1.0, 2.0];
/// let y: Vec<f64> = t.iter().map(|t| 2.0 * libm::exp(-0.5 * t)).collect();
/// let f = fit(
///     &[Bounded::linear("a", 0.0, 10.0), Bounded::log("b", 0.01, 10.0)],
///     &[1.0, 1.0],
///     FitOptions::default(),
///     |p| t.iter().zip(&y).map(|(t, y)| p[0] * libm::exp(-p[1] * t) - y).collect(),
/// )
/// .unwrap();
/// assert!((f.values[0] - 2.0).abs() < 1e-6 && (f.values[1] - 0.5).abs() < 1e-6);
/// ```
pub fn fit(
    params: &[Bounded],
    start: &[f64],
    options: FitOptions,
    residuals: impl Fn(&[f64]) -> Vec<f64>,
) -> Result<Fit, FitError> {
    if params.is_empty() {
        return Err(FitError::NoParameters);
    }
    if start.len() != params.len() {
        return Err(FitError::StartLength {
            params: params.len(),
            start: start.len(),
        });
    }
    for (p, s) in params.iter().zip(start) {
        p.check(*s)?;
    }
    let z0: Vec<f64> = params
        .iter()
        .zip(start)
        .map(|(p, s)| p.coordinate(*s))
        .collect();
    let problem = Problem {
        params,
        residuals: &residuals,
        fd_step: options.fd_step,
        z: DVector::from_vec(z0),
        cache: RefCell::new(None),
        evaluations: RefCell::new(0),
    };
    let r0 = problem.residuals_at_current();
    if let Some(index) = r0.iter().position(|r| !r.is_finite()) {
        return Err(FitError::NonFiniteStart { index });
    }
    let start_cost = half_sum_of_squares(&r0);
    let solver = LevenbergMarquardt::new()
        .with_tol(options.tol)
        .with_patience(options.patience);
    let (problem, report) = solver.minimize(problem);
    let values = problem.values();
    let residuals = problem.residuals_at_current();
    let at_bound = params
        .iter()
        .zip(&values)
        .map(|(p, v)| {
            let margin = 1e-3 * (p.hi - p.lo);
            *v <= p.lo + margin || *v >= p.hi - margin
        })
        .collect();
    let evaluations = *problem.evaluations.borrow();
    Ok(Fit {
        cost: half_sum_of_squares(&residuals),
        start_cost,
        values,
        residuals,
        evaluations,
        termination: alloc::format!("{:?}", report.termination),
        at_bound,
    })
}

fn half_sum_of_squares(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

/// The solver's view of a fit: the unbounded coordinates z, and the user's
/// residuals of the bounded values. The last residuals are cached, so the
/// Jacobian does not evaluate them again at the same z.
struct Problem<'a, F: Fn(&[f64]) -> Vec<f64>> {
    params: &'a [Bounded],
    residuals: &'a F,
    fd_step: f64,
    z: DVector<f64>,
    cache: RefCell<Option<(Vec<f64>, Vec<f64>)>>,
    evaluations: RefCell<usize>,
}

impl<F: Fn(&[f64]) -> Vec<f64>> Problem<'_, F> {
    fn values_at(&self, z: &[f64]) -> Vec<f64> {
        self.params
            .iter()
            .zip(z)
            .map(|(p, z)| p.value(*z))
            .collect()
    }

    fn values(&self) -> Vec<f64> {
        self.values_at(self.z.as_slice())
    }

    fn evaluate(&self, z: &[f64]) -> Vec<f64> {
        if let Some((cached_z, r)) = self.cache.borrow().as_ref() {
            if cached_z.as_slice() == z {
                return r.clone();
            }
        }
        *self.evaluations.borrow_mut() += 1;
        let r = (self.residuals)(&self.values_at(z));
        *self.cache.borrow_mut() = Some((z.to_vec(), r.clone()));
        r
    }

    fn residuals_at_current(&self) -> Vec<f64> {
        self.evaluate(self.z.as_slice())
    }
}

impl<F: Fn(&[f64]) -> Vec<f64>> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, F> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, z: &DVector<f64>) {
        self.z.copy_from(z);
    }

    fn params(&self) -> DVector<f64> {
        self.z.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let r = self.residuals_at_current();
        r.iter()
            .all(|x| x.is_finite())
            .then(|| DVector::from_vec(r))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let z = self.z.as_slice().to_vec();
        let r0 = self.evaluate(&z);
        let n = z.len();
        let mut j = DMatrix::zeros(r0.len(), n);
        for col in 0..n {
            let mut zs = z.clone();
            // Step towards the middle of the range, so that a parameter near
            // a bound still moves.
            let step = if zs[col] > 0.0 {
                -self.fd_step
            } else {
                self.fd_step
            };
            zs[col] += step;
            let r = {
                *self.evaluations.borrow_mut() += 1;
                (self.residuals)(&self.values_at(&zs))
            };
            if r.len() != r0.len() {
                return None;
            }
            for (row, (a, b)) in r.iter().zip(&r0).enumerate() {
                let d = (a - b) / step;
                if !d.is_finite() {
                    return None;
                }
                j[(row, col)] = d;
            }
        }
        Some(j)
    }
}
