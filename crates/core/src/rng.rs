//! One seeded, value-stable random generator for the whole workspace.
//!
//! [`Rng`] is SplitMix64 (Steele, Lea and Flood, 2014): a 64-bit state,
//! one addition and three xor-shift-multiplies per draw. Its sequence for a
//! seed is fixed by this file and is the same on every platform, thread
//! count and compiler, which is what seeded planners, generators and tests
//! need; it is not for cryptography.
//!
//! ```
//! use hitch_core::Rng;
//! let mut a = Rng::new(7);
//! let mut b = Rng::new(7);
//! assert_eq!(a.next_u64(), b.next_u64());
//! let u = a.unit();
//! assert!((0.0..1.0).contains(&u));
//! ```

/// SplitMix64 state; see the module docs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rng(pub u64);

impl Rng {
    /// A generator whose state is `seed`.
    pub const fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    #[inline]
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[a, b)` (as `a + (b − a)·unit()`).
    #[inline]
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// An index in `0..n` (`0` when `n = 0`), by the remainder of 64 bits
    /// (bias below `n / 2⁶⁴`).
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// `+1.0` or `−1.0` with equal probability (the lowest bit).
    #[inline]
    pub fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 }
    }

    /// A generator for stream `index` of `seed`, independent of the order
    /// in which streams are drawn (for work split over threads).
    pub fn stream(seed: u64, index: u64) -> Self {
        let mut r = Rng(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
        Rng(r.next_u64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_reference_values() {
        // First outputs of SplitMix64 from state 0 (the published sequence).
        let mut r = Rng::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(r.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn ranges() {
        let mut r = Rng::new(42);
        for _ in 0..10_000 {
            let u = r.unit();
            assert!((0.0..1.0).contains(&u));
            let v = r.uniform(-3.0, 2.0);
            assert!((-3.0..2.0).contains(&v));
            assert!(r.below(7) < 7);
            assert_eq!(r.below(0), 0);
            assert!((r.sign().abs() - 1.0).abs() < f64::EPSILON);
        }
        assert_ne!(Rng::stream(1, 0), Rng::stream(1, 1));
    }
}
