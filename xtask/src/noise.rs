//! Seeded noise whose values are the same on every platform and forever.
//!
//! SplitMix64 for the bits, our own `u64 → f64` conversion, and Gaussian
//! samples as the sum of twelve uniforms minus six (Irwin–Hall): only
//! additions, so no platform `ln`/`cos` can change a bit. The samples have
//! mean 0 and variance 1 and are bounded by ±6.

use surface::glam::DVec3;

/// SplitMix64 (Steele, Lea & Flood 2014).
pub(crate) struct Noise(u64);

impl Noise {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits, scaled exactly.
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Approximately standard normal.
    pub(crate) fn gaussian(&mut self) -> f64 {
        (0..12).map(|_| self.uniform()).sum::<f64>() - 6.0
    }

    /// A random unit vector (normalised Gaussian triple; sqrt is exact in IEEE).
    pub(crate) fn direction(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(self.gaussian(), self.gaussian(), self.gaussian());
            if v.length_squared() > 1e-6 {
                return v / v.length();
            }
        }
    }
}
