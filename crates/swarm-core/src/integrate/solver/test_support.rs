//! Test inputs shared by the solver's unit tests.

/// Uniform numbers in [-1, 1) from a fixed-seed LCG (no dependency on an RNG crate).
pub(super) fn uniform(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}
