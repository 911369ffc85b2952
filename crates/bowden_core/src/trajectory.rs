//! A run's recording: parallel columns, one row per control sample.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use crate::digest::Fnv1a;

/// Defines [`Trajectory`], [`Row`] and the name table from one list.
macro_rules! columns {
    ($($(#[doc = $doc:literal])* $name:ident),* $(,)?) => {
        /// Parallel columns, all in SI units, one row per control period.
        /// They go to plots and CSV unchanged (uPlot's `[[xs], [ys]…]` layout).
        #[derive(Clone, Debug, Default, PartialEq)]
        pub struct Trajectory {
            $($(#[doc = $doc])* pub $name: Vec<f64>,)*
        }

        /// One sample of every column.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Row {
            $($(#[doc = $doc])* pub $name: f64,)*
        }

        impl Trajectory {
            /// The column names, in digest and export order.
            pub const COLUMNS: &'static [&'static str] = &[$(stringify!($name)),*];

            /// An empty trajectory with room for `rows` samples.
            pub fn with_capacity(rows: usize) -> Self {
                Self { $($name: Vec::with_capacity(rows),)* }
            }

            /// Appends one sample.
            #[inline]
            pub fn push(&mut self, row: Row) {
                $(self.$name.push(row.$name);)*
            }

            /// The column called `name` (see [`Trajectory::COLUMNS`]).
            pub fn column(&self, name: &str) -> Option<&[f64]> {
                match name {
                    $(stringify!($name) => Some(&self.$name),)*
                    _ => None,
                }
            }
        }
    };
}

columns! {
    /// Sample time, s.
    t_s,
    /// Reference θd, rad (in a sweep: the motor's position command).
    ref_rad,
    /// Secondary angle θs, rad (true, not the encoder reading).
    theta_s_rad,
    /// Main angle θm, rad.
    theta_m_rad,
    /// Secondary velocity θ̇s, rad/s (true).
    omega_s_rad_s,
    /// The observer's position estimate x̂1, rad.
    theta_hat_rad,
    /// The selected observer's velocity estimate x̂2, rad/s.
    vel_hat_rad_s,
    /// The backward-difference velocity of the encoder reading, rad/s.
    vel_bd_rad_s,
    /// The applied (clamped) actuator torque τa, N·m.
    tau_nm,
    /// The motor current i = τa / (Kt N), A.
    current_a,
}

impl Trajectory {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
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
