//! Export formats shared by the CLI and the page, so both write the same
//! bytes. Degrees appear here, at the edge.

use alloc::string::String;
use core::fmt::Write;

use crate::math::rad_to_deg;
use crate::trajectory::Trajectory;

/// The CSV header, in column order.
pub const CSV_COLUMNS: [&str; 5] = ["t_s", "ref_deg", "theta_s_deg", "vel_hat_deg_s", "tau_nm"];

/// The trajectory as CSV: a header row, then one row per sample, with angles
/// in degrees. Numbers are written in the shortest form that reads back to
/// the same `f64`.
///
/// ```
/// use bowden_core::{export::csv, run, Scenario};
/// let text = csv(&run(&Scenario::default()));
/// assert!(text.starts_with("t_s,ref_deg,theta_s_deg,vel_hat_deg_s,tau_nm\n0,"));
/// assert_eq!(text.lines().count(), 1 + 601);
/// ```
pub fn csv(traj: &Trajectory) -> String {
    let mut out = String::with_capacity(64 * (traj.len() + 1));
    out.push_str(&CSV_COLUMNS.join(","));
    out.push('\n');
    for i in 0..traj.len() {
        // Writing to a String cannot fail.
        writeln!(
            out,
            "{},{},{},{},{}",
            traj.t_s[i],
            rad_to_deg(traj.ref_rad[i]),
            rad_to_deg(traj.theta_rad[i]),
            rad_to_deg(traj.vel_hat_rad_s[i]),
            traj.tau_nm[i]
        )
        .ok();
    }
    out
}
