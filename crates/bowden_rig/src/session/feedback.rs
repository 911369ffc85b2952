//! The latest measurement, in SI at the output.

/// The latest feedback the session holds, SI at the output shaft. Angles are
/// relative to the angle at arming (before arming: to the first reading).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Feedback {
    /// The angle the loop uses (motor ÷ gear, or the secondary encoder), rad.
    pub theta_rad: f64,
    /// The motor's angle ÷ gear, rad.
    pub theta_motor_rad: f64,
    /// The motor's speed ÷ gear, rad/s.
    pub omega_rad_s: f64,
    /// The torque current the motor reported, A.
    pub iq_a: f64,
    /// The motor temperature, °C.
    pub temperature_c: i8,
    /// When the latest motor reply arrived (the caller's clock), s.
    pub received_secs: f64,
}

/// Counters of what came over the link, for the page's status line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Bytes the decoder skipped as garbage.
    pub garbage_bytes: usize,
    /// Error replies from the adapter (SLCAN BEL).
    pub adapter_errors: usize,
    /// Frames received from the bus.
    pub frames: usize,
    /// Valid replies from our motor.
    pub replies: usize,
    /// Frames that were neither our motor's replies nor the secondary
    /// encoder's (other nodes, or malformed).
    pub ignored_frames: usize,
    /// Periods whose fresh read ([`AngleRead::Fresh`](super::AngleRead))
    /// was not answered by its deadline, and were commanded on the latest
    /// angle there was.
    pub late_reads: usize,
}
