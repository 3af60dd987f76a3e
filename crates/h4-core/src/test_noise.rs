//! Reproducible noise for unit tests: xorshift64, uniform in [−0.5, 0.5).

/// An endless source of uniform numbers in [−0.5, 0.5) from `seed` (any but 0).
pub(crate) fn uniform_noise(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}
