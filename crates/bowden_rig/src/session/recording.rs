//! What a run on the rig records: parallel columns, one row per period, the
//! layout of `bowden_core`'s `Trajectory`.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

use bowden_core::math::rad_to_deg;

use super::config::AngleRead;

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
        /// assert_eq!(r.to_csv().lines().nth(1), Some(bowden_rig::session::CSV_HEADER));
        /// ```
        #[derive(Clone, Debug, Default, PartialEq)]
        pub struct Recording {
            $($(#[doc = $doc])* pub $name: Vec<f64>,)*
            /// When each row's angle was read: at the row's own time
            /// ([`AngleRead::Fresh`]), or with the reply to the row before's
            /// command, one period earlier ([`AngleRead::Reply`]). The CSV
            /// says which in its first line, [`ANGLE_READ_COMMENT`].
            pub angle_read: AngleRead,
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

            /// Makes room for `n` more rows in every column, so that a run
            /// of known length does not reallocate (and leave the memory
            /// of each smaller copy behind) as it records.
            pub fn reserve(&mut self, n: usize) {
                $(self.$name.reserve(n);)*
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

/// The first line of a recording's CSV, before [`CSV_HEADER`], followed by
/// `fresh` or `reply` ([`AngleRead::name`]). A CSV without it was recorded
/// before the rig could read a fresh angle: its angles are replies.
pub const ANGLE_READ_COMMENT: &str = "# angle_read=";

/// What a recording's CSV starts with: [`ANGLE_READ_COMMENT`] and
/// `angle_read`, then [`CSV_HEADER`], each on its line. A host that writes
/// the rows as a run goes writes this first.
pub fn csv_head(angle_read: AngleRead) -> String {
    alloc::format!("{ANGLE_READ_COMMENT}{}\n{CSV_HEADER}\n", angle_read.name())
}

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
        out.push_str(&csv_head(self.angle_read));
        out.push_str(&self.csv_rows(0));
        out
    }

    /// The CSV rows of the samples from `from` on, without the header: what
    /// a host appends to its file as the run goes, so that a host that dies
    /// leaves every row it wrote.
    pub fn csv_rows(&self, from: usize) -> String {
        let mut out = String::with_capacity(96 * self.len().saturating_sub(from));
        for i in from..self.len() {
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

/// Why a CSV could not be read back as a [`Recording`]. The message names the
/// line and what was wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CsvError {
    /// The first line that is not a comment is not [`CSV_HEADER`].
    Header,
    /// Line `line` (1-based) does not have one finite number per column.
    Row {
        /// The 1-based line number.
        line: usize,
    },
    /// More rows than [`MAX_CSV_ROWS`].
    TooLong,
}

impl core::fmt::Display for CsvError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Header => write!(
                f,
                "not a Bowden Lab rig recording: the first line that is not a `#` comment must be `{CSV_HEADER}`"
            ),
            Self::Row { line } => write!(
                f,
                "line {line}: expected {} finite numbers separated by commas",
                Recording::COLUMNS.len()
            ),
            Self::TooLong => write!(f, "more than {MAX_CSV_ROWS} rows"),
        }
    }
}

/// The most rows [`Recording::from_csv`] reads: an hour at 200 Hz.
pub const MAX_CSV_ROWS: usize = 720_000;

impl Recording {
    /// Reads back what [`Recording::to_csv`] wrote (degrees back to radians).
    ///
    /// ```
    /// use bowden_rig::{Recording, RigSample};
    /// let mut r = Recording::default();
    /// r.push(RigSample { t_s: 0.005, ref_rad: 1.0, theta_rad: 0.5, ..Default::default() });
    /// let back = Recording::from_csv(&r.to_csv()).unwrap();
    /// assert_eq!(back.len(), 1);
    /// assert!((back.theta_rad[0] - 0.5).abs() < 1e-15);
    /// assert!(Recording::from_csv("t_s\n1\n").is_err());
    /// ```
    pub fn from_csv(text: &str) -> Result<Self, CsvError> {
        let mut lines = text.lines().enumerate().peekable();
        // Before it could read a fresh angle, the rig wrote no comment.
        let mut angle_read = AngleRead::Reply;
        while let Some((_, comment)) = lines.next_if(|(_, l)| l.starts_with('#')) {
            if let Some(read) = comment
                .trim()
                .strip_prefix(ANGLE_READ_COMMENT)
                .and_then(AngleRead::from_name)
            {
                angle_read = read;
            }
        }
        if lines.next().map(|(_, l)| l.trim()) != Some(CSV_HEADER) {
            return Err(CsvError::Header);
        }
        let deg = |v: f64| bowden_core::math::deg_to_rad(v);
        let mut out = Recording {
            angle_read,
            ..Recording::default()
        };
        for (i, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            if out.len() >= MAX_CSV_ROWS {
                return Err(CsvError::TooLong);
            }
            let mut values = [0.0; 10];
            let mut fields = line.split(',');
            for slot in &mut values {
                *slot = fields
                    .next()
                    .and_then(|f| f.trim().parse::<f64>().ok())
                    .filter(|v| v.is_finite())
                    .ok_or(CsvError::Row { line: i + 1 })?;
            }
            if fields.next().is_some() {
                return Err(CsvError::Row { line: i + 1 });
            }
            let [t, r, th, thm, om, vh, tau, iqc, iqa, temp] = values;
            out.push(RigSample {
                t_s: t,
                ref_rad: deg(r),
                theta_rad: deg(th),
                theta_motor_rad: deg(thm),
                omega_rad_s: deg(om),
                vel_hat_rad_s: deg(vh),
                tau_cmd_nm: tau,
                iq_control: iqc,
                iq_a: iqa,
                temperature_c: temp,
            });
        }
        Ok(out)
    }

    /// The recording as a core [`Trajectory`](bowden_core::Trajectory), so
    /// that the simulator's metrics apply to it unchanged: the measured angle
    /// as θs, the motor's as θm, its reported speed as θ̇s, the loop's
    /// estimate as x̂2, the backward difference of the measurement as the
    /// baseline velocity, the command as τa and the reported iq as the current.
    pub fn to_trajectory(&self) -> bowden_core::Trajectory {
        let n = self.len();
        let mut traj = bowden_core::Trajectory::with_capacity(n);
        for i in 0..n {
            let (Some(s), prev) = (
                self.sample(i),
                i.checked_sub(1).and_then(|j| self.sample(j)),
            ) else {
                break;
            };
            let vel_bd = match prev {
                Some(p) if s.t_s > p.t_s => (s.theta_rad - p.theta_rad) / (s.t_s - p.t_s),
                _ => 0.0,
            };
            traj.push(bowden_core::trajectory::Row {
                t_s: s.t_s,
                ref_rad: s.ref_rad,
                theta_s_rad: s.theta_rad,
                theta_m_rad: s.theta_motor_rad,
                omega_s_rad_s: s.omega_rad_s,
                theta_hat_rad: s.theta_rad,
                vel_hat_rad_s: s.vel_hat_rad_s,
                vel_bd_rad_s: vel_bd,
                tau_nm: s.tau_cmd_nm,
                current_a: s.iq_a,
            });
        }
        traj
    }
}
