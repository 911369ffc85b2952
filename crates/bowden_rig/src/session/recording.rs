//! What a run on the rig records: parallel columns, one row per period, the
//! layout of `bowden_core`'s `Trajectory`.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

use bowden_core::math::rad_to_deg;

/// Defines [`Recording`], [`RigSample`] and the column names from one list.
macro_rules! columns {
    ($($(#[doc = $doc:literal])* $name:ident),* $(,)?) => {
        /// One period of a run on the rig, SI at the output shaft.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct RigSample {
            $($(#[doc = $doc])* pub $name: f64,)*
        }

        /// Parallel columns, one row per period of a run, for plots and CSV
        /// unchanged (uPlot's `[[xs], [ys]…]` layout).
        ///
        /// ```
        /// use bowden_rig::{Recording, RigSample};
        /// let mut r = Recording::default();
        /// r.push(RigSample { t_s: 0.005, iq_control: 103.0, ..Default::default() });
        /// assert_eq!(r.column("iq_control"), Some(&[103.0][..]));
        /// assert!(r.to_csv().starts_with(bowden_rig::session::CSV_HEADER));
        /// ```
        #[derive(Clone, Debug, Default, PartialEq)]
        pub struct Recording {
            $($(#[doc = $doc])* pub $name: Vec<f64>,)*
        }

        impl Recording {
            /// The column names, in export order.
            pub const COLUMNS: &'static [&'static str] = &[$(stringify!($name)),*];

            /// Appends one sample.
            pub fn push(&mut self, s: RigSample) {
                $(self.$name.push(s.$name);)*
            }

            /// The column called `name` (see [`Recording::COLUMNS`]).
            pub fn column(&self, name: &str) -> Option<&[f64]> {
                match name {
                    $(stringify!($name) => Some(&self.$name),)*
                    _ => None,
                }
            }

            /// Row `i`, if there is one.
            pub fn sample(&self, i: usize) -> Option<RigSample> {
                Some(RigSample { $($name: *self.$name.get(i)?,)* })
            }

            /// Empties every column.
            pub fn clear(&mut self) {
                $(self.$name.clear();)*
            }
        }
    };
}

columns! {
    /// Time since `start()`, s.
    t_s,
    /// The reference θd, rad.
    ref_rad,
    /// The measured angle the loop used, rad, relative to the angle at arming.
    theta_rad,
    /// The motor's angle ÷ gear, rad, relative to the angle at arming.
    theta_motor_rad,
    /// The motor's reported speed ÷ gear, rad/s.
    omega_rad_s,
    /// The loop's velocity estimate (its observer), rad/s.
    vel_hat_rad_s,
    /// The commanded torque after every clamp, N·m.
    tau_cmd_nm,
    /// The iqControl sent (whole counts, ±2048 ↔ ±33 A).
    iq_control,
    /// The torque current the motor reported, A.
    iq_a,
    /// The motor temperature it reported, °C.
    temperature_c,
}

/// The CSV header of [`Recording::to_csv`]: angles in degrees (the edge), the
/// rest as recorded. `theta_deg` is the loop's measurement (motor angle ÷
/// gear, or the secondary encoder), `omega_deg_s` the motor's speed ÷ gear,
/// `vel_hat_deg_s` the observer's estimate.
pub const CSV_HEADER: &str = "t_s,ref_deg,theta_deg,theta_motor_deg,omega_deg_s,vel_hat_deg_s,tau_cmd_nm,iq_control,iq_a,temperature_c";

impl Recording {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// The recording as CSV: [`CSV_HEADER`], then one row per sample, numbers
    /// in the shortest form that reads back to the same `f64`.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(96 * (self.len() + 1));
        out.push_str(CSV_HEADER);
        out.push('\n');
        for i in 0..self.len() {
            let Some(s) = self.sample(i) else { break };
            // Writing to a String cannot fail.
            writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{}",
                s.t_s,
                rad_to_deg(s.ref_rad),
                rad_to_deg(s.theta_rad),
                rad_to_deg(s.theta_motor_rad),
                rad_to_deg(s.omega_rad_s),
                rad_to_deg(s.vel_hat_rad_s),
                s.tau_cmd_nm,
                s.iq_control,
                s.iq_a,
                s.temperature_c,
            )
            .ok();
        }
        out
    }
}
