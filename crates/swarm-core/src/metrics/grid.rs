//! A uniform spatial hash grid for pair searches: every pair closer than the cell size is found
//! by looking at each cell and its half shell of neighbours (13 in 3-D, 4 in 2-D), never by
//! comparing all pairs.
//!
//! Cells are keyed by their integer coordinates (21 bits each, wrapping; a wrap only adds
//! candidates, every candidate's distance is checked), points are sorted by key, and an
//! open-addressing table maps keys to runs of points.

/// A grid over 2-D (x, y) or 3-D points.
pub struct Grid {
    cell: f64,
    dims: usize,
    /// Point indices sorted by cell key.
    order: Vec<u32>,
    /// Sorted distinct cell keys, and the start of each run in `order` (one extra at the end).
    keys: Vec<u64>,
    starts: Vec<u32>,
    /// Open-addressing table of indices into `keys` (`u32::MAX` = empty).
    table: Vec<u32>,
    shift: u32,
}

const BITS: u32 = 21;
const MASK: i64 = (1 << BITS) - 1;

#[inline]
fn cell_coord(v: f64, cell: f64) -> i64 {
    (v / cell).floor() as i64
}

#[inline]
fn pack(c: [i64; 3]) -> u64 {
    ((c[0] & MASK) as u64)
        | (((c[1] & MASK) as u64) << BITS)
        | (((c[2] & MASK) as u64) << (2 * BITS))
}

#[inline]
fn hash(key: u64, shift: u32) -> usize {
    (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> shift) as usize
}

impl Grid {
    /// Builds a grid of `cell` size [m] over the first `dims` (2 or 3) coordinates of `points`.
    pub fn new(points: &[[f64; 3]], cell: f64, dims: usize) -> Self {
        let mut keyed: Vec<(u64, u32)> = points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let mut c = [0i64; 3];
                for d in 0..dims {
                    c[d] = cell_coord(p[d], cell);
                }
                (pack(c), i as u32)
            })
            .collect();
        keyed.sort_unstable();
        let mut keys = Vec::new();
        let mut starts = Vec::new();
        for (pos, (k, _)) in keyed.iter().enumerate() {
            if keys.last() != Some(k) {
                keys.push(*k);
                starts.push(pos as u32);
            }
        }
        starts.push(keyed.len() as u32);
        let capacity = (2 * keys.len()).next_power_of_two().max(16);
        let shift = 64 - capacity.trailing_zeros();
        let mut table = vec![u32::MAX; capacity];
        for (idx, k) in keys.iter().enumerate() {
            let mut h = hash(*k, shift);
            while table[h] != u32::MAX {
                h = (h + 1) & (capacity - 1);
            }
            table[h] = idx as u32;
        }
        Grid {
            cell,
            dims,
            order: keyed.into_iter().map(|(_, i)| i).collect(),
            keys,
            starts,
            table,
            shift,
        }
    }

    #[inline]
    fn find(&self, key: u64) -> Option<usize> {
        let mask = self.table.len() - 1;
        let mut h = hash(key, self.shift);
        loop {
            let idx = self.table[h];
            if idx == u32::MAX {
                return None;
            }
            if self.keys[idx as usize] == key {
                return Some(idx as usize);
            }
            h = (h + 1) & mask;
        }
    }

    #[inline]
    fn run(&self, cell_index: usize) -> &[u32] {
        &self.order[self.starts[cell_index] as usize..self.starts[cell_index + 1] as usize]
    }

    /// Calls `f(i, j, d2)` once for every pair `i != j` whose squared distance `d2` is at most
    /// `radius^2` (`radius <= cell`), with `i < j`.
    pub fn for_each_pair_within(
        &self,
        points: &[[f64; 3]],
        radius: f64,
        mut f: impl FnMut(usize, usize, f64),
    ) {
        debug_assert!(radius <= self.cell * (1.0 + 1e-12));
        let r2 = radius * radius;
        let dims = self.dims;
        let dist2 = |a: &[f64; 3], b: &[f64; 3]| {
            let mut s = 0.0;
            for d in 0..dims {
                let t = a[d] - b[d];
                s += t * t;
            }
            s
        };
        let mut visit = |i: u32, j: u32| {
            let (i, j) = (i as usize, j as usize);
            let d2 = dist2(&points[i], &points[j]);
            if d2 <= r2 {
                f(i.min(j), i.max(j), d2);
            }
        };
        // Half shell: offsets lexicographically after (0, 0, 0).
        let offsets: &[[i64; 3]] = if dims == 2 {
            &HALF_SHELL_2D
        } else {
            &HALF_SHELL_3D
        };
        for c in 0..self.keys.len() {
            let here = self.run(c);
            for (a, &i) in here.iter().enumerate() {
                for &j in &here[a + 1..] {
                    visit(i, j);
                }
            }
            let base = self.keys[c];
            let coords = [
                (base & MASK as u64) as i64,
                ((base >> BITS) & MASK as u64) as i64,
                ((base >> (2 * BITS)) & MASK as u64) as i64,
            ];
            for o in offsets {
                let key = pack([coords[0] + o[0], coords[1] + o[1], coords[2] + o[2]]);
                if key == base {
                    continue;
                }
                if let Some(n) = self.find(key) {
                    for &i in here {
                        for &j in self.run(n) {
                            visit(i, j);
                        }
                    }
                }
            }
        }
    }
}

const HALF_SHELL_2D: [[i64; 3]; 4] = [[1, 0, 0], [-1, 1, 0], [0, 1, 0], [1, 1, 0]];

const HALF_SHELL_3D: [[i64; 3]; 13] = [
    [1, 0, 0],
    [-1, 1, 0],
    [0, 1, 0],
    [1, 1, 0],
    [-1, -1, 1],
    [0, -1, 1],
    [1, -1, 1],
    [-1, 0, 1],
    [0, 0, 1],
    [1, 0, 1],
    [-1, 1, 1],
    [0, 1, 1],
    [1, 1, 1],
];

/// Scratch space of [`sweep_pairs_within`], reused across calls.
#[derive(Clone, Debug, Default)]
pub struct SweepScratch {
    keys: Vec<u64>,
    tmp: Vec<u64>,
    /// The points' coordinates along the sweep axis in sweep order, contiguous for the
    /// sweep's stopping test (the points themselves are read only for candidates).
    along: Vec<f64>,
}

/// Sorts `a` by its bits 32 to 47 (LSD radix, 2 passes of 8 bits), using `tmp`.
fn radix_sort_key16(a: &mut Vec<u64>, tmp: &mut Vec<u64>) {
    tmp.clear();
    tmp.resize(a.len(), 0);
    // Both passes' histograms in one read.
    let mut counts = [[0usize; 257]; 2];
    for v in a.iter() {
        counts[0][((v >> 32) & 0xff) as usize + 1] += 1;
        counts[1][((v >> 40) & 0xff) as usize + 1] += 1;
    }
    for (pass, count) in counts.iter_mut().enumerate() {
        let shift = 32 + 8 * pass;
        for b in 0..256 {
            count[b + 1] += count[b];
        }
        for v in a.iter() {
            let b = ((v >> shift) & 0xff) as usize;
            tmp[count[b]] = *v;
            count[b] += 1;
        }
        std::mem::swap(a, tmp);
    }
}

/// Sort-and-sweep pair search: the points are sorted along the axis of largest spread (radix
/// sort on the coordinate quantised to 16 bits) and each point is compared only with the
/// following points less than `radius` away along it. For swarm clouds and radii much smaller
/// than the cloud (X = 1 m in a cloud of kilometres) this visits a handful of candidates per
/// point, in O(n) time plus the candidates. Calls `f(i, j, d2)` for every pair `i < j` with
/// squared 3-D distance `d2 <= radius^2`.
pub fn sweep_pairs_within(
    points: &[[f64; 3]],
    radius: f64,
    scratch: &mut SweepScratch,
    mut f: impl FnMut(usize, usize, f64),
) {
    let n = points.len();
    if n < 2 {
        return;
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    // Plain comparisons (the positions are finite: the propagator checks every state), which
    // compile to packed minima and maxima.
    for p in points {
        for d in 0..3 {
            lo[d] = if p[d] < lo[d] { p[d] } else { lo[d] };
            hi[d] = if p[d] > hi[d] { p[d] } else { hi[d] };
        }
    }
    let axis = (0..3)
        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
        .unwrap_or(0);
    let span = (hi[axis] - lo[axis]).max(f64::MIN_POSITIVE);
    if !span.is_finite() {
        return;
    }
    // 16-bit keys: two radix passes. The sweep is exact whatever the quantum (see `reach`);
    // for a 3 km cloud the quantum is 5 cm.
    let scale = f64::from(u16::MAX) / span;
    let quantum = span / f64::from(u16::MAX);
    scratch.keys.clear();
    scratch.keys.extend(points.iter().enumerate().map(|(i, p)| {
        let q = ((p[axis] - lo[axis]) * scale) as u32;
        (u64::from(q) << 32) | i as u64
    }));
    radix_sort_key16(&mut scratch.keys, &mut scratch.tmp);
    let keys = &scratch.keys;
    let index = |a: usize| (keys[a] & 0xffff_ffff) as usize;
    scratch.along.clear();
    scratch.along.extend((0..n).map(|a| points[index(a)][axis]));
    let along = &scratch.along;
    let r2 = radius * radius;
    // Keys equal to within one quantum may be out of coordinate order: stop only beyond it.
    let reach = radius + 2.0 * quantum;
    for a in 0..n {
        let stop = along[a] + reach;
        // Candidates: the following points up to the first beyond `reach` along the axis.
        let count = along[a + 1..].iter().take_while(|&&v| v <= stop).count();
        if count == 0 {
            continue;
        }
        let ia = index(a);
        let pa = &points[ia];
        for b in a + 1..a + 1 + count {
            let ib = index(b);
            let pb = &points[ib];
            let d2 = (pa[0] - pb[0]).powi(2) + (pa[1] - pb[1]).powi(2) + (pa[2] - pb[2]).powi(2);
            if d2 <= r2 {
                f(ia.min(ib), ia.max(ib), d2);
            }
        }
    }
}

/// All pairs `(i, j)`, `i < j`, with x-y distance at most `radius`, sorted.
pub fn pairs_within_2d(points: &[[f64; 3]], radius: f64) -> Vec<(usize, usize)> {
    let grid = Grid::new(points, radius, 2);
    let mut out = Vec::new();
    grid.for_each_pair_within(points, radius, |i, j, _| out.push((i, j)));
    out.sort_unstable();
    out
}

/// All pairs `(i, j)`, `i < j`, with 3-D distance at most `radius`, sorted.
pub fn pairs_within_3d(points: &[[f64; 3]], radius: f64) -> Vec<(usize, usize)> {
    let grid = Grid::new(points, radius, 3);
    let mut out = Vec::new();
    grid.for_each_pair_within(points, radius, |i, j, _| out.push((i, j)));
    out.sort_unstable();
    out
}

/// The smallest 3-D pairwise distance [m] among `points`, exactly, with the pair. Starts from a
/// cell of about the core spacing of the cloud and doubles it until a pair is found.
pub fn min_pair_distance(points: &[[f64; 3]]) -> Option<(f64, usize, usize)> {
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let mut var = [0.0; 3];
    let mut mean = [0.0; 3];
    for p in points {
        for d in 0..3 {
            mean[d] += p[d] / n;
        }
    }
    for p in points {
        for d in 0..3 {
            var[d] += (p[d] - mean[d]).powi(2) / n;
        }
    }
    // Peak density of a Gaussian cloud with these spreads; one point per cell there.
    let spread = (var[0].sqrt() * var[1].sqrt() * var[2].sqrt()).max(1e-300);
    let peak_density = n / ((2.0 * std::f64::consts::PI).powf(1.5) * spread);
    let mut cell = peak_density.powf(-1.0 / 3.0).max(1e-6);
    for _ in 0..200 {
        if let Some(found) = min_pair_distance_below(points, cell) {
            return Some(found);
        }
        cell *= 2.0;
    }
    None
}

/// The smallest pairwise distance below `bound` [m], if any pair is that close.
pub fn min_pair_distance_below(points: &[[f64; 3]], bound: f64) -> Option<(f64, usize, usize)> {
    let grid = Grid::new(points, bound, 3);
    let mut best: Option<(f64, usize, usize)> = None;
    grid.for_each_pair_within(points, bound, |i, j, d2| {
        if best.is_none_or(|(b, bi, bj)| (d2, i, j) < (b, bi, bj)) {
            best = Some((d2, i, j));
        }
    });
    best.map(|(d2, i, j)| (d2.sqrt(), i, j))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn cloud(n: usize, scale: f64, seed: u64) -> Vec<[f64; 3]> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                [
                    rng.gen_range(-scale..scale),
                    rng.gen_range(-scale..scale),
                    rng.gen_range(-scale..scale),
                ]
            })
            .collect()
    }

    fn brute(points: &[[f64; 3]], radius: f64, dims: usize) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for i in 0..points.len() {
            for j in i + 1..points.len() {
                let d2: f64 = (0..dims)
                    .map(|d| (points[i][d] - points[j][d]).powi(2))
                    .sum();
                if d2 <= radius * radius {
                    out.push((i, j));
                }
            }
        }
        out
    }

    #[test]
    fn grid_pairs_equal_brute_force() {
        for (n, scale, radius) in [
            (500, 50.0, 3.0),
            (2000, 100.0, 2.5),
            (300, 5.0, 1.0),
            (1000, 1e5, 2e3),
        ] {
            let p = cloud(n, scale, n as u64);
            assert_eq!(
                pairs_within_3d(&p, radius),
                brute(&p, radius, 3),
                "3-D n={n}"
            );
            assert_eq!(
                pairs_within_2d(&p, radius),
                brute(&p, radius, 2),
                "2-D n={n}"
            );
        }
    }

    #[test]
    fn sweep_pairs_equal_brute_force() {
        let mut scratch = SweepScratch::default();
        for (n, scale, radius) in [
            (500, 50.0, 3.0),
            (2000, 100.0, 2.5),
            (300, 5.0, 1.0),
            (3000, 1e4, 40.0),
        ] {
            let p = cloud(n, scale, n as u64 + 1);
            let mut got = Vec::new();
            sweep_pairs_within(&p, radius, &mut scratch, |i, j, _| got.push((i, j)));
            got.sort_unstable();
            assert_eq!(got, brute(&p, radius, 3), "n={n}");
        }
    }

    #[test]
    fn negative_and_boundary_coordinates() {
        let p = vec![
            [-0.5, 0.0, 0.0],
            [0.4, 0.0, 0.0],
            [-1e-12, -1e-12, -1e-12],
            [1.0, 1.0, 1.0],
        ];
        assert_eq!(pairs_within_3d(&p, 1.0), brute(&p, 1.0, 3));
    }

    #[test]
    fn min_distance_is_exact() {
        for seed in 0..5 {
            let p = cloud(800, 300.0, seed);
            let mut best = f64::INFINITY;
            for i in 0..p.len() {
                for j in i + 1..p.len() {
                    let d = ((p[i][0] - p[j][0]).powi(2)
                        + (p[i][1] - p[j][1]).powi(2)
                        + (p[i][2] - p[j][2]).powi(2))
                    .sqrt();
                    best = best.min(d);
                }
            }
            assert_eq!(min_pair_distance(&p).unwrap().0, best);
        }
    }
}
