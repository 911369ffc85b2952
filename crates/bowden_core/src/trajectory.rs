//! A run's recording: parallel columns, one row per control sample.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::digest::Fnv1a;

/// Parallel columns, all in SI units, one row per control period. They go to
/// plots and CSV unchanged (uPlot's `[[xs], [ys]…]` layout).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Sample time, s.
    pub t_s: Vec<f64>,
    /// Reference θd, rad.
    pub ref_rad: Vec<f64>,
    /// Output angle θs, rad.
    pub theta_rad: Vec<f64>,
    /// Estimated velocity x̂2 used by the controller, rad/s.
    pub vel_hat_rad_s: Vec<f64>,
    /// Actuator torque command τa, N·m.
    pub tau_nm: Vec<f64>,
}

impl Trajectory {
    /// The column names, in digest and export order.
    pub const COLUMNS: [&'static str; 5] =
        ["t_s", "ref_rad", "theta_rad", "vel_hat_rad_s", "tau_nm"];

    /// An empty trajectory with room for `rows` samples.
    pub fn with_capacity(rows: usize) -> Self {
        Self {
            t_s: Vec::with_capacity(rows),
            ref_rad: Vec::with_capacity(rows),
            theta_rad: Vec::with_capacity(rows),
            vel_hat_rad_s: Vec::with_capacity(rows),
            tau_nm: Vec::with_capacity(rows),
        }
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// The column called `name` (see [`Trajectory::COLUMNS`]).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        Some(match name {
            "t_s" => &self.t_s,
            "ref_rad" => &self.ref_rad,
            "theta_rad" => &self.theta_rad,
            "vel_hat_rad_s" => &self.vel_hat_rad_s,
            "tau_nm" => &self.tau_nm,
            _ => return None,
        })
    }

    /// FNV-1a over every bit of every column, in [`Trajectory::COLUMNS`] order.
    pub fn digest(&self) -> u64 {
        let mut h = Fnv1a::new();
        for name in Self::COLUMNS {
            if let Some(col) = self.column(name) {
                h.write_f64s(col);
            }
        }
        h.finish()
    }

    /// The digest as 16 lower-case hex digits, as the CLI and page show it.
    pub fn digest_hex(&self) -> String {
        format!("{:016x}", self.digest())
    }
}
