//! Export formats shared by the CLI and the page, so both write the same
//! bytes. Degrees appear here, at the edge.

use alloc::string::String;
use core::fmt::Write;

use crate::math::rad_to_deg;
use crate::trajectory::Trajectory;

/// The CSV header, in column order.
pub const CSV_COLUMNS: [&str; 8] = [
    "t_s",
    "ref_deg",
    "theta_s_deg",
    "theta_m_deg",
    "vel_hat_deg_s",
    "vel_bd_deg_s",
    "tau_nm",
    "current_a",
];

/// The trajectory as CSV: a header row, then one row per sample, with angles
/// in degrees. Numbers are written in the shortest form that reads back to
/// the same `f64`.
///
/// ```
/// use bowden_core::{export::csv, run, Scenario};
/// let text = csv(&run(&Scenario::default()));
/// assert!(text.starts_with("t_s,ref_deg,theta_s_deg,theta_m_deg,vel_hat_deg_s,vel_bd_deg_s,tau_nm,current_a\n0,"));
/// assert_eq!(text.lines().count(), 1 + 601);
/// ```
pub fn csv(traj: &Trajectory) -> String {
    let mut out = String::with_capacity(96 * (traj.len() + 1));
    out.push_str(&CSV_COLUMNS.join(","));
    out.push('\n');
    for i in 0..traj.len() {
        // Writing to a String cannot fail.
        writeln!(
            out,
            "{},{},{},{},{},{},{},{}",
            traj.t_s[i],
            rad_to_deg(traj.ref_rad[i]),
            rad_to_deg(traj.theta_s_rad[i]),
            rad_to_deg(traj.theta_m_rad[i]),
            rad_to_deg(traj.vel_hat_rad_s[i]),
            rad_to_deg(traj.vel_bd_rad_s[i]),
            traj.tau_nm[i],
            traj.current_a[i],
        )
        .ok();
    }
    out
}

/// The CSV of a run of `scenario`, saying which settings made it: a first
/// line `# bowden run --link '<link>' --format csv (digest <digest>)`, the
/// command that prints the same bytes, then [`csv`]. Readers skip it as a
/// comment (pandas' `comment='#'`, R's `comment.char`, numpy's `comments`).
///
/// ```
/// use bowden_core::{export::csv_of_run, run, Scenario};
/// let s = Scenario::default();
/// let text = csv_of_run(&s, &run(&s));
/// let mut lines = text.lines();
/// assert!(lines.next().unwrap().starts_with("# bowden run --link 'v=3' --format csv (digest "));
/// assert!(lines.next().unwrap().starts_with("t_s,ref_deg,"));
/// ```
pub fn csv_of_run(scenario: &crate::Scenario, traj: &Trajectory) -> String {
    let body = csv(traj);
    let mut out = String::with_capacity(body.len() + 128);
    // Writing to a String cannot fail.
    writeln!(
        out,
        "# bowden run --link '{}' --format csv (digest {})",
        crate::link::encode(scenario),
        traj.digest_hex()
    )
    .ok();
    out.push_str(&body);
    out
}

/// What `bowden run --format json` prints and the page exports: the
/// scenario's canonical link, the digest, and every metric and gain check.
#[cfg(feature = "serde")]
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The canonical link fragment (`v=1&…`).
    pub link: String,
    /// The determinism digest, 16 hex digits.
    pub digest: String,
    /// The number of samples.
    pub samples: usize,
    /// The metrics.
    pub metrics: crate::Metrics,
    /// The gain check of the scenario.
    pub gain_check: crate::gain_check::GainCheck,
}

#[cfg(feature = "serde")]
impl Summary {
    /// The summary of a run of `scenario`.
    pub fn of(scenario: &crate::Scenario, traj: &Trajectory, metrics: &crate::Metrics) -> Self {
        Self {
            link: crate::link::encode(scenario),
            digest: traj.digest_hex(),
            samples: traj.len(),
            metrics: *metrics,
            gain_check: crate::gain_check::check(scenario),
        }
    }

    /// Pretty JSON with a final newline, the same bytes natively and in wasm.
    pub fn to_json(&self) -> String {
        // Serialising plain numbers and strings cannot fail; NaN becomes null.
        let mut s = serde_json::to_string_pretty(self).unwrap_or_default();
        s.push('\n');
        s
    }
}
