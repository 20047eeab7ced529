//! Candidate pairs of the continuous collision check, in time linear in the number of deputies
//! (for a swarm whose boxes do not crowd into a few cells; no loop over all pairs).
//!
//! Between two samples a deputy follows the cubic Hermite interpolant of its sampled positions
//! and velocities, which is the cubic Bezier curve with control points `p0`, `p0 + dt v0 / 3`,
//! `p1 - dt v1 / 3`, `p1`. The curve lies in the convex hull of these points, so in their
//! axis-aligned box. Two deputies can come within `reach` of each other only if their boxes,
//! each grown by `reach / 2`, overlap: that test never drops a pair that comes within `reach`.
//!
//! The grown boxes go into a uniform grid, each box into every cell it touches; the cell is
//! twice the median box size, so a box touches at most 8 cells unless it is more than twice
//! the median size. Within a cell the boxes are sorted along x and swept (a box is tested only
//! against those that start before it ends), and an overlapping pair is reported once: from
//! the cell holding the lower corner of the two boxes' intersection (both boxes touch that
//! cell). A box that would touch more than [`MAX_CELLS_PER_BOX`] cells (a deputy moving far
//! faster than the swarm) is tested against every box instead.

/// A box touching more cells than this is tested against every other box.
const MAX_CELLS_PER_BOX: u64 = 512;

/// Bits per axis of a cell key (the grid spans at most `2^BITS` cells per axis).
const BITS: u32 = 21;

/// Scratch space of [`for_each_candidate`], reused across intervals.
#[derive(Clone, Debug, Default)]
pub struct SweptScratch {
    lo: Vec<[f64; 3]>,
    hi: Vec<[f64; 3]>,
    sizes: Vec<f64>,
    /// (cell key, the box's lower x offset as bits, deputy) for every cell a box touches,
    /// sorted: by cell, then along x within a cell.
    entries: Vec<(u64, u64, u32)>,
    oversize: Vec<u32>,
}

/// The box of deputy `s0 -> s1` over an interval of `dt` [s], grown by `grow` [m] on each side.
#[inline]
fn swept_box(s0: &[f64; 6], s1: &[f64; 6], dt: f64, grow: f64) -> ([f64; 3], [f64; 3]) {
    let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
    for d in 0..3 {
        let b0 = s0[d];
        let b1 = s0[d] + dt * s0[d + 3] / 3.0;
        let b2 = s1[d] - dt * s1[d + 3] / 3.0;
        let b3 = s1[d];
        let (l, h) = (b0.min(b1).min(b2.min(b3)), b0.max(b1).max(b2.max(b3)));
        // Rounding of the interpolant's evaluation (a few ulps of the largest term) is covered
        // by a margin of 1e-9 of that term: the test stays conservative.
        let margin = 1e-9 * (l.abs().max(h.abs()) + dt * (s0[d + 3].abs() + s1[d + 3].abs()));
        lo[d] = l - grow - margin;
        hi[d] = h + grow + margin;
    }
    (lo, hi)
}

#[inline]
fn overlap(lo_a: &[f64; 3], hi_a: &[f64; 3], lo_b: &[f64; 3], hi_b: &[f64; 3]) -> bool {
    (0..3).all(|d| lo_a[d] <= hi_b[d] && lo_b[d] <= hi_a[d])
}

#[inline]
fn pack(c: [u64; 3]) -> u64 {
    c[0] | (c[1] << BITS) | (c[2] << (2 * BITS))
}

/// Calls `f(i, j)` (`i < j`) once for every pair of deputies whose interpolated motion between
/// the states `s0` and `s1`, `dt` [s] apart, can come within `reach` [m]; pairs that cannot
/// are never visited. The pairs come in no particular order.
pub fn for_each_candidate(
    s0: &[[f64; 6]],
    s1: &[[f64; 6]],
    dt: f64,
    reach: f64,
    scratch: &mut SweptScratch,
    mut f: impl FnMut(usize, usize),
) {
    let n = s0.len().min(s1.len());
    let SweptScratch {
        lo,
        hi,
        sizes,
        entries,
        oversize,
    } = scratch;
    lo.clear();
    hi.clear();
    sizes.clear();
    entries.clear();
    oversize.clear();
    if n < 2 {
        return;
    }
    let finite = |l: &[f64; 3], h: &[f64; 3]| (0..3).all(|d| l[d].is_finite() && h[d].is_finite());
    let (mut g_lo, mut g_hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for j in 0..n {
        let (l, h) = swept_box(&s0[j], &s1[j], dt, 0.5 * reach);
        // A deputy with a non-finite state is never a candidate (as the integrator never
        // hands one over, this only keeps the grid finite).
        if finite(&l, &h) {
            for d in 0..3 {
                g_lo[d] = g_lo[d].min(l[d]);
                g_hi[d] = g_hi[d].max(h[d]);
            }
            sizes.push((0..3).map(|d| h[d] - l[d]).fold(0.0, f64::max));
        }
        lo.push(l);
        hi.push(h);
    }
    if sizes.len() < 2 {
        return;
    }
    let mid = sizes.len() / 2;
    let median = *sizes.select_nth_unstable_by(mid, f64::total_cmp).1;
    let span = (0..3).map(|d| g_hi[d] - g_lo[d]).fold(0.0, f64::max);
    let cell = (2.0 * median)
        .max(span / f64::from(1u32 << (BITS - 1)))
        .max(f64::MIN_POSITIVE);
    // Offsets from the grid's lower corner are >= 0, so truncation is the floor; any monotone
    // map from coordinate to cell would do, as long as it is the same one everywhere.
    let inv_cell = 1.0 / cell;
    let coord = |v: f64, d: usize| ((v - g_lo[d]) * inv_cell) as u64;
    for j in 0..n {
        if !finite(&lo[j], &hi[j]) {
            continue;
        }
        let (c_lo, c_hi) = (
            [coord(lo[j][0], 0), coord(lo[j][1], 1), coord(lo[j][2], 2)],
            [coord(hi[j][0], 0), coord(hi[j][1], 1), coord(hi[j][2], 2)],
        );
        let count: u64 = (0..3).map(|d| c_hi[d] - c_lo[d] + 1).product();
        // Non-negative, so its bits order like the number.
        let x_bits = (lo[j][0] - g_lo[0]).max(0.0).to_bits();
        if count > MAX_CELLS_PER_BOX {
            oversize.push(j as u32);
            continue;
        }
        for z in c_lo[2]..=c_hi[2] {
            for y in c_lo[1]..=c_hi[1] {
                for x in c_lo[0]..=c_hi[0] {
                    entries.push((pack([x, y, z]), x_bits, j as u32));
                }
            }
        }
    }
    entries.sort_unstable();
    let mut start = 0;
    while start < entries.len() {
        let key = entries[start].0;
        let mut end = start + 1;
        while end < entries.len() && entries[end].0 == key {
            end += 1;
        }
        let run = &entries[start..end];
        for (a, &(_, _, i)) in run.iter().enumerate() {
            let i = i as usize;
            let reach_x = hi[i][0] - g_lo[0];
            for &(_, x_bits, j) in &run[a + 1..] {
                // Sorted along x: the rest of the cell starts beyond box i.
                if f64::from_bits(x_bits) > reach_x {
                    break;
                }
                let j = j as usize;
                if !overlap(&lo[i], &hi[i], &lo[j], &hi[j]) {
                    continue;
                }
                // Report from the cell of the intersection's lower corner only.
                let corner = [
                    coord(lo[i][0].max(lo[j][0]), 0),
                    coord(lo[i][1].max(lo[j][1]), 1),
                    coord(lo[i][2].max(lo[j][2]), 2),
                ];
                if pack(corner) == key {
                    f(i.min(j), i.max(j));
                }
            }
        }
        start = end;
    }
    // Oversize boxes against every box (an oversize pair once, from its lower index).
    for &o in oversize.iter() {
        let o = o as usize;
        for j in 0..n {
            if j == o || (j < o && oversize.binary_search(&(j as u32)).is_ok()) {
                continue;
            }
            if overlap(&lo[o], &hi[o], &lo[j], &hi[j]) {
                f(o.min(j), o.max(j));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Bezier box holds the Hermite curve: 1,000 random curves, 65 points each.
    #[test]
    fn the_box_holds_the_hermite_curve() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..1000 {
            let s0: [f64; 6] = std::array::from_fn(|_| rng.gen_range(-100.0..100.0));
            let s1: [f64; 6] = std::array::from_fn(|_| rng.gen_range(-100.0..100.0));
            let dt = rng.gen_range(1.0..100.0);
            let (lo, hi) = swept_box(&s0, &s1, dt, 0.0);
            for k in 0..=64 {
                let s = k as f64 / 64.0;
                let (s2, s3) = (s * s, s * s * s);
                for d in 0..3 {
                    let v = (2.0 * s3 - 3.0 * s2 + 1.0) * s0[d]
                        + (s3 - 2.0 * s2 + s) * dt * s0[d + 3]
                        + (-2.0 * s3 + 3.0 * s2) * s1[d]
                        + (s3 - s2) * dt * s1[d + 3];
                    assert!(
                        lo[d] <= v && v <= hi[d],
                        "{v} outside [{}, {}]",
                        lo[d],
                        hi[d]
                    );
                }
            }
        }
    }
}
