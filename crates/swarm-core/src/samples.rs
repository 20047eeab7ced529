//! Plain sample data: the deputies' LVLH states at a run of sample times, in the block layout
//! the propagator writes (`block_size` deputies per block, each block `[sample][deputy][6]`).
//!
//! The propagator hands the metrics and every output sink a [`Samples`] (inside its
//! [`crate::propagation::SampleWindow`], which adds the chief and the burns); the metrics and
//! the Python bindings build one from any arrays ([`Samples::contiguous`]), with no chief and
//! no propagator involved.

/// Deputy states `[x, y, z, x', y', z']` [m, m/s] at consecutive sample times.
#[derive(Clone, Copy, Debug)]
pub struct Samples<'a> {
    /// Global index of the first sample.
    pub first_sample: usize,
    /// Sample times [s].
    pub t_s: &'a [f64],
    states: &'a [f64],
    block_size: usize,
    n_deputies: usize,
}

impl<'a> Samples<'a> {
    /// Samples over `states`, laid out block by block (`block_size >= 1` deputies per block),
    /// each block as `[sample][deputy][6]`; `states` holds `t_s.len() * n_deputies * 6` values.
    pub fn new(
        first_sample: usize,
        t_s: &'a [f64],
        states: &'a [f64],
        block_size: usize,
        n_deputies: usize,
    ) -> Self {
        debug_assert_eq!(states.len(), t_s.len() * n_deputies * 6);
        Samples {
            first_sample,
            t_s,
            states,
            block_size: block_size.max(1),
            n_deputies,
        }
    }

    /// Samples from states laid out `[sample][deputy][6]` (one block of every deputy).
    pub fn contiguous(t_s: &'a [f64], states: &'a [f64], n_deputies: usize) -> Self {
        Samples::new(0, t_s, states, n_deputies.max(1), n_deputies)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True if there is no sample.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Number of deputies.
    pub fn n_deputies(&self) -> usize {
        self.n_deputies
    }

    /// LVLH state `[x, y, z, x', y', z']` [m, m/s] of deputy `j` at sample `k`.
    #[inline]
    pub fn deputy(&self, k: usize, j: usize) -> &'a [f64] {
        let w = self.t_s.len();
        let b = j / self.block_size;
        let first = b * self.block_size;
        let nb = self.block_size.min(self.n_deputies - first);
        let off = w * 6 * first + (k * nb + (j - first)) * 6;
        &self.states[off..off + 6]
    }

    /// The states of every deputy at sample `k`, in deputy order, without per-deputy index
    /// arithmetic (block by block).
    pub fn deputies_at(&self, k: usize) -> impl Iterator<Item = &'a [f64]> + 'a {
        self.blocks_at(k).flat_map(|b| b.chunks_exact(6))
    }

    /// The states of every deputy at sample `k` as one slice per block (`[deputy][6]`), in
    /// deputy order.
    pub fn blocks_at(&self, k: usize) -> impl Iterator<Item = &'a [f64]> + 'a {
        let w = self.t_s.len();
        let (bs, n, states) = (self.block_size, self.n_deputies, self.states);
        (0..n.div_ceil(bs)).map(move |b| {
            let first = b * bs;
            let nb = bs.min(n - first);
            let off = w * 6 * first + k * nb * 6;
            &states[off..off + nb * 6]
        })
    }
}
