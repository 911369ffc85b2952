//! Unwraps a single-turn encoder into a multi-turn count.

/// Turns successive single-turn encoder readings (0 .. 2^bits − 1) into an
/// unwrapped count, taking the nearest of the ±2^bits candidates at each
/// step. It is right as long as the rotor turns less than half a turn between
/// readings: at 200 Hz, 36 000 dps at the rotor, ten times the MG4005's
/// top speed.
///
/// ```
/// use bowden_rig::lk::EncoderUnwrapper;
/// let mut u = EncoderUnwrapper::new(16);
/// assert_eq!(u.update(65_530), 65_530);
/// assert_eq!(u.update(4), 65_540); // wrapped forwards
/// assert_eq!(u.update(65_535), 65_535); // and back
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EncoderUnwrapper {
    bits: u32,
    last: Option<u16>,
    counts: i64,
}

impl EncoderUnwrapper {
    /// An unwrapper for a `bits`-bit encoder (clamped to 1–16).
    pub fn new(bits: u32) -> Self {
        Self {
            bits: bits.clamp(1, 16),
            last: None,
            counts: 0,
        }
    }

    /// Takes a reading and returns the unwrapped count. The first reading
    /// is taken as it is, so the count starts within the first turn.
    pub fn update(&mut self, raw: u16) -> i64 {
        let modulus = 1i64 << self.bits;
        let raw = i64::from(raw) & (modulus - 1);
        match self.last {
            None => self.counts = raw,
            Some(last) => {
                let half = modulus / 2;
                let delta = (raw - i64::from(last)).rem_euclid(modulus);
                let step = if delta >= half {
                    delta - modulus
                } else {
                    delta
                };
                self.counts = self.counts.saturating_add(step);
            }
        }
        // `raw` is masked to at most 16 bits.
        self.last = Some(raw as u16);
        self.counts
    }

    /// The unwrapped count, once there has been a reading.
    pub fn counts(&self) -> Option<i64> {
        self.last.map(|_| self.counts)
    }

    /// Forgets every reading.
    pub fn reset(&mut self) {
        self.last = None;
        self.counts = 0;
    }
}
