//! The secondary encoder: quantisation to whole counts, with optional seeded
//! Gaussian noise.

use rand_xoshiro::rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// An incremental encoder with `cpr` counts per revolution. `cpr = 0` is an
/// ideal, unquantised measurement.
///
/// ```
/// use bowden_core::encoder::Encoder;
/// let mut e = Encoder::new(8192, 0.0, 1);
/// let q = 2.0 * core::f64::consts::PI / 8192.0;
/// assert_eq!(e.read(2.5 * q), 2.0 * q); // whole counts, rounded down
/// ```
#[derive(Clone, Debug)]
pub struct Encoder {
    rad_per_count: f64,
    noise_counts: f64,
    normal: Normal,
}

/// Seeded standard normal samples, by Box–Muller through libm, so that the
/// same seed gives the same sequence on every platform.
///
/// ```
/// use bowden_core::encoder::Normal;
/// let (mut a, mut b) = (Normal::new(7), Normal::new(7));
/// assert_eq!(a.sample().to_bits(), b.sample().to_bits());
/// ```
#[derive(Clone, Debug)]
pub struct Normal {
    rng: Xoshiro256PlusPlus,
    /// Box–Muller makes normals in pairs; the second waits here.
    spare: Option<f64>,
}

impl Normal {
    /// A sequence seeded by `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            spare: None,
        }
    }

    /// The next standard normal sample.
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // Uniform in (0, 1] and [0, 1) from the top 53 bits.
        let scale = 1.0 / (1u64 << 53) as f64;
        let u1 = ((self.rng.next_u64() >> 11) + 1) as f64 * scale;
        let u2 = (self.rng.next_u64() >> 11) as f64 * scale;
        let r = crate::math::sqrt(-2.0 * libm::log(u1));
        let (s, c) = libm::sincos(2.0 * core::f64::consts::PI * u2);
        self.spare = Some(r * s);
        r * c
    }
}

impl Encoder {
    /// An encoder; `noise_counts` is the standard deviation of the noise in
    /// counts, seeded by `seed`.
    pub fn new(cpr: u32, noise_counts: f64, seed: u64) -> Self {
        Self {
            rad_per_count: if cpr == 0 {
                0.0
            } else {
                2.0 * core::f64::consts::PI / f64::from(cpr)
            },
            noise_counts,
            normal: Normal::new(seed),
        }
    }

    /// The reading for the true angle `theta_rad`.
    pub fn read(&mut self, theta_rad: f64) -> f64 {
        let noise = if self.noise_counts > 0.0 {
            self.noise_counts * self.normal.sample()
        } else {
            0.0
        };
        if self.rad_per_count == 0.0 {
            // Ideal: the noise is still in counts of an 8192-count encoder,
            // so that `noise_counts` means the same thing everywhere.
            return theta_rad + noise * (2.0 * core::f64::consts::PI / 8192.0);
        }
        crate::math::floor(theta_rad / self.rad_per_count + noise) * self.rad_per_count
    }
}
