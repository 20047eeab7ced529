//! Collision fraction (Morgan et al., Section II, Eqs. 2-3), minimum pairwise distance and
//! first-collision times, accumulated window by window as samples stream.
//!
//! - **Sampled** (the paper's definition): at every output sample, every pair closer than X is
//!   found by sort-and-sweep ([`super::grid::sweep_pairs_within`]); a deputy counts as collided
//!   from the first sample at which it is within X of any other.
//! - **Continuous**: between consecutive samples each deputy follows the cubic Hermite
//!   interpolant of its sampled positions and velocities, and every pair whose interpolants come
//!   within X is found: candidate pairs from a grid of the deputies' swept boxes
//!   ([`super::swept`], linear in n), exact exclusion tests on the pair's relative motion,
//!   then the minimum of the pair's distance on the interpolants (a 17-point scan refined by
//!   golden section: exact for the near-straight relative motion over one interval; a dip
//!   narrower than 1/16 of an interval between two scan points could be missed). With 60
//!   samples per orbit the Hermite interpolant of LEO relative motion is accurate to about
//!   `(n dt)^4 / 384 |l|`, 3e-4 m for |l| = 1 km, far below X = 1 m; a sampled check misses
//!   passes that fall between samples.
//!
//! Work is parallel over samples (and intervals) with rayon; results are merged in time order,
//! so they do not depend on the thread count.

use super::grid::{min_pair_distance, sweep_pairs_within, SweepScratch};
use super::swept::{for_each_candidate, SweptScratch};
use crate::samples::Samples;
use rayon::prelude::*;

/// Which collision check decides the collision fraction (`metrics.collision_check`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionCheck {
    /// At the output samples only (the paper's definition).
    #[default]
    Sampled,
    /// Continuously between samples, on the interpolated motion.
    Continuous,
}

/// One point of the collision-fraction curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CfPoint {
    /// Sample time [s].
    pub t_s: f64,
    /// Sampled CF at this time [0..1].
    pub sampled: f64,
    /// Continuous CF at this time [0..1], if computed.
    pub continuous: Option<f64>,
}

/// The closest approach seen: distance [m], time [s] and the pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closest {
    /// Distance [m].
    pub distance_m: f64,
    /// Time [s].
    pub t_s: f64,
    /// The pair (i < j).
    pub pair: (usize, usize),
}

impl Closest {
    fn better(self, other: Option<Closest>) -> Closest {
        match other {
            Some(o) if (o.distance_m, o.t_s, o.pair) < (self.distance_m, self.t_s, self.pair) => o,
            _ => self,
        }
    }
}

/// Streaming collision metrics for `n` deputies.
#[derive(Clone, Debug)]
pub struct CollisionAccumulator {
    x_m: f64,
    continuous: bool,
    n: usize,
    first_sampled_s: Vec<f64>,
    first_continuous_s: Vec<f64>,
    collided_sampled: usize,
    collided_continuous: usize,
    curve: Vec<CfPoint>,
    closest_sampled: Option<Closest>,
    closest_continuous: Option<Closest>,
    previous: Option<(f64, Vec<[f64; 6]>)>,
}

/// Per-sample result of the sampled check.
struct SampleResult {
    collided: Vec<usize>,
    closest: Option<Closest>,
}

/// Per-interval result of the continuous check.
struct IntervalResult {
    /// (deputy, time of closest approach) for every deputy in a pair closer than X.
    collided: Vec<(usize, f64)>,
    closest: Option<Closest>,
}

impl CollisionAccumulator {
    /// Collision distance `x_m` (the paper's X, 1 m), `n` deputies, and whether to run the
    /// continuous check too.
    pub fn new(x_m: f64, n: usize, continuous: bool) -> Self {
        CollisionAccumulator {
            x_m,
            continuous,
            n,
            first_sampled_s: vec![f64::INFINITY; n],
            first_continuous_s: vec![f64::INFINITY; n],
            collided_sampled: 0,
            collided_continuous: 0,
            curve: Vec::new(),
            closest_sampled: None,
            closest_continuous: None,
            previous: None,
        }
    }

    /// The CF curve, one point per sample since the start or the last [`Self::clear_curve`].
    pub fn curve(&self) -> &[CfPoint] {
        &self.curve
    }

    /// Forgets the curve's points so far (after they were handed on), keeping the counts.
    pub fn clear_curve(&mut self) {
        self.curve.clear();
    }

    /// Final CF of `check` [0..1].
    pub fn final_fraction(&self, check: CollisionCheck) -> f64 {
        let c = match check {
            CollisionCheck::Sampled => self.collided_sampled,
            CollisionCheck::Continuous => self.collided_continuous,
        };
        c as f64 / self.n.max(1) as f64
    }

    /// First-collision time of every deputy [s] (infinity: never) under `check`.
    pub fn first_collision_s(&self, check: CollisionCheck) -> &[f64] {
        match check {
            CollisionCheck::Sampled => &self.first_sampled_s,
            CollisionCheck::Continuous => &self.first_continuous_s,
        }
    }

    /// Closest approach at the samples.
    pub fn closest_sampled(&self) -> Option<Closest> {
        self.closest_sampled
    }

    /// Closest approach between samples (continuous check only).
    pub fn closest_continuous(&self) -> Option<Closest> {
        self.closest_continuous
    }

    /// Whether the continuous check runs.
    pub fn is_continuous(&self) -> bool {
        self.continuous
    }

    /// Consumes the next samples (in time order, continuing the previous ones).
    pub fn add_samples(&mut self, w: &Samples<'_>) {
        let n = w.n_deputies();
        if n == 0 || w.is_empty() {
            return;
        }
        let positions_of = |k: usize, out: &mut Vec<[f64; 3]>| {
            out.clear();
            for block in w.blocks_at(k) {
                out.extend(block.chunks_exact(6).map(|s| [s[0], s[1], s[2]]));
            }
        };

        // The search radius for the closest approach: the closest seen so far (exact for the
        // first sample of the run).
        if self.closest_sampled.is_none() {
            let mut p0 = Vec::with_capacity(n);
            positions_of(0, &mut p0);
            if let Some((d, i, j)) = min_pair_distance(&p0) {
                self.closest_sampled = Some(Closest {
                    distance_m: d,
                    t_s: w.t_s[0],
                    pair: (i, j),
                });
            }
        }
        let bound = self.closest_sampled.map_or(f64::INFINITY, |c| c.distance_m);
        let x = self.x_m;
        let sampled: Vec<SampleResult> = (0..w.len())
            .into_par_iter()
            .map_init(
                || (Vec::with_capacity(n), SweepScratch::default()),
                |(positions, scratch), k| {
                    positions_of(k, positions);
                    sampled_check(positions, w.t_s[k], x, bound, scratch)
                },
            )
            .collect();
        // Full states, for the continuous check only.
        let states: Vec<Vec<[f64; 6]>> = if self.continuous {
            (0..w.len())
                .into_par_iter()
                .map(|k| {
                    w.deputies_at(k)
                        .map(|s| [s[0], s[1], s[2], s[3], s[4], s[5]])
                        .collect()
                })
                .collect()
        } else {
            Vec::new()
        };

        // The closest approach between samples is searched below the closest seen anywhere so
        // far (never above the closest sample pair of this window's first sample).
        let cbound = self
            .closest_continuous
            .map_or(bound, |c| c.distance_m.min(bound));
        let intervals: Vec<Option<IntervalResult>> = if self.continuous {
            (0..w.len())
                .into_par_iter()
                .map_init(SweptScratch::default, |scratch, k| {
                    let (t0, s0) = if k == 0 {
                        match &self.previous {
                            Some((t, s)) => (*t, s.as_slice()),
                            None => return None,
                        }
                    } else {
                        (w.t_s[k - 1], states[k - 1].as_slice())
                    };
                    Some(continuous_check(
                        s0, &states[k], t0, w.t_s[k], x, cbound, scratch,
                    ))
                })
                .collect()
        } else {
            Vec::new()
        };

        // Merge in time order.
        for k in 0..w.len() {
            let t = w.t_s[k];
            let r = &sampled[k];
            for &j in &r.collided {
                if self.first_sampled_s[j].is_infinite() {
                    self.first_sampled_s[j] = t;
                    self.collided_sampled += 1;
                }
            }
            if let Some(c) = r.closest {
                self.closest_sampled = Some(match self.closest_sampled {
                    Some(old) => old.better(Some(c)),
                    None => c,
                });
            }
            let continuous = if self.continuous {
                // The samples themselves are part of the continuous check.
                for &j in &r.collided {
                    if self.first_continuous_s[j].is_infinite() {
                        self.first_continuous_s[j] = t;
                        self.collided_continuous += 1;
                    }
                }
                if let Some(Some(iv)) = intervals.get(k) {
                    for &(j, tc) in &iv.collided {
                        if tc < self.first_continuous_s[j] {
                            if self.first_continuous_s[j].is_infinite() {
                                self.collided_continuous += 1;
                            }
                            self.first_continuous_s[j] = tc;
                        }
                    }
                    if let Some(c) = iv.closest {
                        self.closest_continuous = Some(c.better(self.closest_continuous));
                    }
                }
                if let Some(c) = r.closest {
                    self.closest_continuous = Some(c.better(self.closest_continuous));
                }
                Some(self.collided_continuous as f64 / self.n as f64)
            } else {
                None
            };
            self.curve.push(CfPoint {
                t_s: t,
                sampled: self.collided_sampled as f64 / self.n as f64,
                continuous,
            });
        }
        if self.continuous {
            if let Some(last) = states.into_iter().last() {
                self.previous = Some((w.t_s[w.len() - 1], last));
            }
        }
    }
}

/// Pairs within X at one sample, and the closest pair below `bound`.
fn sampled_check(
    p: &[[f64; 3]],
    t: f64,
    x: f64,
    bound: f64,
    scratch: &mut SweepScratch,
) -> SampleResult {
    let radius = x.max(if bound.is_finite() { bound } else { x });
    let mut collided = Vec::new();
    let mut best: Option<(f64, usize, usize)> = None;
    let x2 = x * x;
    sweep_pairs_within(p, radius, scratch, |i, j, d2| {
        if d2 <= x2 {
            collided.push(i);
            collided.push(j);
        }
        if best.is_none_or(|b| (d2, i, j) < b) {
            best = Some((d2, i, j));
        }
    });
    collided.sort_unstable();
    collided.dedup();
    SampleResult {
        collided,
        closest: best.map(|(d2, i, j)| Closest {
            distance_m: d2.sqrt(),
            t_s: t,
            pair: (i, j),
        }),
    }
}

/// Cubic Hermite value at fraction `s` of an interval of length `dt` from positions `p0, p1`
/// and velocities `v0, v1`.
#[inline]
fn hermite(p0: [f64; 3], p1: [f64; 3], v0: [f64; 3], v1: [f64; 3], dt: f64, s: f64) -> [f64; 3] {
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let mut out = [0.0; 3];
    for d in 0..3 {
        out[d] = h00 * p0[d] + h10 * dt * v0[d] + h01 * p1[d] + h11 * dt * v1[d];
    }
    out
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn sub(a: &[f64], b: &[f64]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Bound on the distance of a Hermite curve from its chord midpoint: `|h01 - 1/2| <= 1/2` and
/// `|h10|, |h11| <= 4/27` on [0, 1].
#[inline]
fn motion_bound(dp: [f64; 3], v0: [f64; 3], v1: [f64; 3], dt: f64) -> f64 {
    0.5 * norm(dp) + 4.0 / 27.0 * dt * (norm(v0) + norm(v1))
}

/// Distance from the origin to the segment from `a` to `b`, less a relative 1e-12 for the
/// rounding of this and of the curve's evaluation (the test that uses it stays conservative).
#[inline]
fn chord_distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    let s = if len2 > 0.0 {
        (-(a[0] * ab[0] + a[1] * ab[1] + a[2] * ab[2]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let p = [a[0] + s * ab[0], a[1] + s * ab[1], a[2] + s * ab[2]];
    norm(p) - 1e-12 * (norm(a) + norm(b))
}

/// Bound on the distance of a cubic Hermite curve (end points `a`, `b`, end velocities `v0`,
/// `v1`, interval `dt`) from its chord: as a Bezier curve its inner control points depart from
/// the chord's by `e1 = dt v0 / 3 - (b - a) / 3` and `e2 = (b - a) / 3 - dt v1 / 3`, weighted by
/// `3 s (1 - s) <= 3/4` in all; a relative 1e-12 covers rounding.
#[inline]
fn departure_from_chord(a: [f64; 3], b: [f64; 3], v0: [f64; 3], v1: [f64; 3], dt: f64) -> f64 {
    let third = 1.0 / 3.0;
    let mut e1 = [0.0; 3];
    let mut e2 = [0.0; 3];
    for d in 0..3 {
        let chord = (b[d] - a[d]) * third;
        e1[d] = dt * v0[d] * third - chord;
        e2[d] = chord - dt * v1[d] * third;
    }
    0.75 * norm(e1).max(norm(e2)) * (1.0 + 1e-12) + 1e-12 * (norm(a) + norm(b))
}

/// Closest approach of the relative Hermite curve of a pair: (distance [m], fraction of the
/// interval). Samples 17 points, then refines the best bracket by golden section.
fn closest_approach(d0: [f64; 3], d1: [f64; 3], w0: [f64; 3], w1: [f64; 3], dt: f64) -> (f64, f64) {
    let f = |s: f64| norm(hermite(d0, d1, w0, w1, dt, s));
    const N: usize = 16;
    let (mut best_s, mut best) = (0.0, f(0.0));
    for k in 1..=N {
        let s = k as f64 / N as f64;
        let v = f(s);
        if v < best {
            best = v;
            best_s = s;
        }
    }
    let (mut a, mut b) = (
        (best_s - 1.0 / N as f64).max(0.0),
        (best_s + 1.0 / N as f64).min(1.0),
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..40 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    let (s, v) = if fc < fd { (c, fc) } else { (d, fd) };
    if v < best {
        (v, s)
    } else {
        (best, best_s)
    }
}

/// Every pair whose interpolated motion over `[t0, t1]` comes within `x`, and the closest
/// approach if it is within `max(x, bound)` (`bound`: the closest approach seen so far):
/// candidate pairs from [`for_each_candidate`] (linear in the number of deputies), then the
/// exact exclusion tests and the pair's closest approach.
fn continuous_check(
    s0: &[[f64; 6]],
    s1: &[[f64; 6]],
    t0: f64,
    t1: f64,
    x: f64,
    bound: f64,
    scratch: &mut SweptScratch,
) -> IntervalResult {
    let dt = t1 - t0;
    // A pair matters if it can come within `reach`: X for the collision fraction, or the
    // closest approach seen so far, so that the closest approach is exact too.
    let reach = x.max(bound);
    let mut collided = Vec::new();
    let mut closest: Option<Closest> = None;
    for_each_candidate(s0, s1, dt, reach, scratch, |i, j| {
        if let Some((dist, t)) = pair_approach(&s0[i], &s0[j], &s1[i], &s1[j], t0, dt, reach) {
            if dist <= x {
                collided.push((i, t));
                collided.push((j, t));
            }
            // A pair farther than `reach` cannot beat the closest approach seen so far.
            if dist <= reach {
                let c = Closest {
                    distance_m: dist,
                    t_s: t,
                    pair: (i, j),
                };
                closest = Some(c.better(closest));
            }
        }
    });
    earliest_per_deputy(&mut collided);
    IntervalResult { collided, closest }
}

/// The closest approach (distance [m], time [s]) of deputies `i` and `j` on their interpolants
/// over `[t0, t0 + dt]`, or `None` when the exact exclusion test shows they stay farther
/// apart than `reach`.
#[inline]
fn pair_approach(
    s0_i: &[f64; 6],
    s0_j: &[f64; 6],
    s1_i: &[f64; 6],
    s1_j: &[f64; 6],
    t0: f64,
    dt: f64,
    reach: f64,
) -> Option<(f64, f64)> {
    let d0 = sub(&s0_i[..3], &s0_j[..3]);
    let d1 = sub(&s1_i[..3], &s1_j[..3]);
    let w0 = sub(&s0_i[3..], &s0_j[3..]);
    let w1 = sub(&s1_i[3..], &s1_j[3..]);
    let mid = [
        0.5 * (d0[0] + d1[0]),
        0.5 * (d0[1] + d1[1]),
        0.5 * (d0[2] + d1[2]),
    ];
    // Exact exclusion on the relative curve: first a ball about the chord's midpoint, then the
    // chord itself with the curve's largest departure from it.
    if norm(mid) - motion_bound(sub(&d1, &d0), w0, w1, dt) > reach
        || chord_distance(d0, d1) - departure_from_chord(d0, d1, w0, w1, dt) > reach
    {
        return None;
    }
    let (dist, s) = closest_approach(d0, d1, w0, w1, dt);
    Some((dist, t0 + s * dt))
}

/// Sorts (deputy, time) by deputy and keeps each deputy's earliest time.
fn earliest_per_deputy(collided: &mut Vec<(usize, f64)>) {
    collided.sort_unstable_by(|a, b| {
        (a.0, a.1)
            .partial_cmp(&(b.0, b.1))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    collided.dedup_by_key(|c| c.0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samples::Samples;

    /// The continuous check as it was before the swept-box grid (one-axis sort-and-sweep over
    /// the chord midpoints' intervals, quadratic in n): the reference of the equivalence tests.
    fn sort_and_sweep_reference(
        s0: &[[f64; 6]],
        s1: &[[f64; 6]],
        t0: f64,
        t1: f64,
        x: f64,
        bound: f64,
    ) -> IntervalResult {
        let n = s0.len();
        let dt = t1 - t0;
        let mids: Vec<[f64; 3]> = (0..n)
            .map(|j| {
                [
                    0.5 * (s0[j][0] + s1[j][0]),
                    0.5 * (s0[j][1] + s1[j][1]),
                    0.5 * (s0[j][2] + s1[j][2]),
                ]
            })
            .collect();
        let bounds: Vec<f64> = (0..n)
            .map(|j| {
                motion_bound(
                    sub(&s1[j][..3], &s0[j][..3]),
                    [s0[j][3], s0[j][4], s0[j][5]],
                    [s1[j][3], s1[j][4], s1[j][5]],
                    dt,
                )
            })
            .collect();
        // A pair matters if it can come within `reach`: X for the collision fraction, or the
        // closest approach seen so far, so that the closest approach is exact too.
        let reach = x.max(bound);
        let mut collided = Vec::new();
        let mut closest: Option<Closest> = None;
        let mut test_pair = |i: usize, j: usize| {
            let (i, j) = (i.min(j), i.max(j));
            let d0 = sub(&s0[i][..3], &s0[j][..3]);
            let d1 = sub(&s1[i][..3], &s1[j][..3]);
            let w0 = sub(&s0[i][3..], &s0[j][3..]);
            let w1 = sub(&s1[i][3..], &s1[j][3..]);
            let mid = [
                0.5 * (d0[0] + d1[0]),
                0.5 * (d0[1] + d1[1]),
                0.5 * (d0[2] + d1[2]),
            ];
            // Exact exclusion on the relative curve.
            if norm(mid) - motion_bound(sub(&d1, &d0), w0, w1, dt) > reach {
                return;
            }
            let (dist, s) = closest_approach(d0, d1, w0, w1, dt);
            let t = t0 + s * dt;
            if dist <= x {
                collided.push((i, t));
                collided.push((j, t));
            }
            let c = Closest {
                distance_m: dist,
                t_s: t,
                pair: (i, j),
            };
            closest = Some(c.better(closest));
        };
        // Sort-and-sweep on intervals inflated by each deputy's motion bound, along the axis of
        // largest spread of the chord midpoints: a pair can come within `reach` only if its
        // intervals overlap there.
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for m in &mids {
            for d in 0..3 {
                lo[d] = lo[d].min(m[d]);
                hi[d] = hi[d].max(m[d]);
            }
        }
        let axis = (0..3)
            .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
            .unwrap_or(0);
        let mut spans: Vec<(f64, f64, usize)> = (0..n)
            .map(|j| {
                let half = bounds[j] + 0.5 * reach;
                (mids[j][axis] - half, mids[j][axis] + half, j)
            })
            .collect();
        spans.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
        for a in 0..n {
            let (_, hi_a, i) = spans[a];
            for &(lo_b, _, j) in &spans[a + 1..] {
                if lo_b > hi_a {
                    break;
                }
                if norm(sub(&mids[i], &mids[j])) <= reach + bounds[i] + bounds[j] {
                    test_pair(i, j);
                }
            }
        }
        collided.sort_unstable_by(|a, b| {
            (a.0, a.1)
                .partial_cmp(&(b.0, b.1))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        // Keep the earliest time per deputy.
        collided.dedup_by_key(|c| c.0);
        IntervalResult { collided, closest }
    }

    /// A random swarm for the equivalence tests: `n` deputies at the two ends of an interval
    /// of `dt` [s], positions within `size` [m] of the chief, HCW-like motion of about
    /// `n_rate * size` with a random change of velocity at the second sample (a burn), a few
    /// near pairs placed to pass close between the samples, and one fast deputy whose box is
    /// far larger than the others' (the grid's oversize path).
    fn random_interval(seed: u64, n: usize, size: f64, dt: f64) -> (Vec<[f64; 6]>, Vec<[f64; 6]>) {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let rate = 1.1e-3;
        let mut s0 = Vec::with_capacity(n);
        let mut s1 = Vec::with_capacity(n);
        for k in 0..n {
            let p: [f64; 3] = std::array::from_fn(|_| rng.gen_range(-size..size));
            let v = [rate * p[1], -2.0 * rate * p[0], rate * p[2]];
            let (p, v) = if k % 7 == 1 && k > 0 {
                // A near pair: close to the previous deputy at mid-interval, crossing it.
                let q: [f64; 6] = s0[k - 1];
                let off: [f64; 3] = std::array::from_fn(|_| rng.gen_range(-3.0..3.0));
                let dv: [f64; 3] = std::array::from_fn(|_| rng.gen_range(-0.2..0.2));
                (
                    [
                        q[0] + off[0] - dv[0] * dt / 2.0,
                        q[1] + off[1] - dv[1] * dt / 2.0,
                        q[2] + off[2] - dv[2] * dt / 2.0,
                    ],
                    [q[3] + dv[0], q[4] + dv[1], q[5] + dv[2]],
                )
            } else if k == n / 2 {
                (p, [50.0, -30.0, 20.0])
            } else {
                (p, v)
            };
            let burn: [f64; 3] = if k % 5 == 0 {
                std::array::from_fn(|_| rng.gen_range(-0.05..0.05))
            } else {
                [0.0; 3]
            };
            s0.push([p[0], p[1], p[2], v[0], v[1], v[2]]);
            s1.push([
                p[0] + v[0] * dt,
                p[1] + v[1] * dt,
                p[2] + v[2] * dt,
                v[0] + burn[0],
                v[1] + burn[1],
                v[2] + burn[2],
            ]);
        }
        (s0, s1)
    }

    /// Brute force: every pair through the exact exclusion and the closest approach.
    fn brute_force(
        s0: &[[f64; 6]],
        s1: &[[f64; 6]],
        t0: f64,
        t1: f64,
        x: f64,
        bound: f64,
    ) -> IntervalResult {
        let reach = x.max(bound);
        let mut collided = Vec::new();
        let mut closest: Option<Closest> = None;
        for i in 0..s0.len() {
            for j in i + 1..s0.len() {
                if let Some((dist, t)) =
                    pair_approach(&s0[i], &s0[j], &s1[i], &s1[j], t0, t1 - t0, reach)
                {
                    if dist <= x {
                        collided.push((i, t));
                        collided.push((j, t));
                    }
                    if dist <= reach {
                        closest = Some(
                            Closest {
                                distance_m: dist,
                                t_s: t,
                                pair: (i, j),
                            }
                            .better(closest),
                        );
                    }
                }
            }
        }
        earliest_per_deputy(&mut collided);
        IntervalResult { collided, closest }
    }

    /// The swept-box grid gives exactly the collided deputies, first-collision times and
    /// closest approach (within the reach) of the former sort-and-sweep and of brute force
    /// over all pairs, on
    /// random swarms of 2 to 600 deputies with near passes between the samples, burns at the
    /// samples and a fast deputy, for X = 1 m and search bounds from 0 to 80 m.
    #[test]
    fn continuous_check_equals_the_sort_and_sweep_reference_and_brute_force() {
        let mut scratch = SweptScratch::default();
        let mut hits = 0;
        for (case, &(n, size)) in [
            (2, 5.0),
            (3, 2.0),
            (40, 30.0),
            (200, 300.0),
            (600, 800.0),
            (600, 150.0),
        ]
        .iter()
        .enumerate()
        {
            for seed in 0..4u64 {
                let dt = 94.0 + seed as f64;
                let (s0, s1) = random_interval(100 * case as u64 + seed, n, size, dt);
                for &bound in &[0.0, 1.0, 7.5, 80.0] {
                    let (t0, t1) = (1000.0, 1000.0 + dt);
                    let new = continuous_check(&s0, &s1, t0, t1, 1.0, bound, &mut scratch);
                    let mut old = sort_and_sweep_reference(&s0, &s1, t0, t1, 1.0, bound);
                    // The reference also reported pairs that passed its exclusion test but
                    // stayed farther than the reach: those never beat the closest approach
                    // already seen (the reach is the closest seen so far), so they never
                    // changed an output; the comparison is on the pairs within the reach.
                    old.closest = old.closest.filter(|c| c.distance_m <= 1f64.max(bound));
                    let all = brute_force(&s0, &s1, t0, t1, 1.0, bound);
                    assert_eq!(
                        new.collided, old.collided,
                        "n {n} seed {seed} bound {bound}"
                    );
                    assert_eq!(new.closest, old.closest, "n {n} seed {seed} bound {bound}");
                    assert_eq!(
                        new.collided, all.collided,
                        "n {n} seed {seed} bound {bound}"
                    );
                    assert_eq!(new.closest, all.closest, "n {n} seed {seed} bound {bound}");
                    hits += new.collided.len();
                }
            }
        }
        // The near pairs do collide between the samples: the test compares real events.
        assert!(hits > 50, "{hits}");
    }

    /// Two clusters 1,000 km apart make a grid too sparse to count-sort (the entries are
    /// sorted instead): the same result as brute force.
    #[test]
    fn a_sparse_swarm_gives_the_brute_force_result() {
        let mut scratch = SweptScratch::default();
        for seed in 0..3u64 {
            let (mut s0, mut s1) = random_interval(700 + seed, 300, 60.0, 94.0);
            for k in 0..150 {
                s0[k][0] += 1e6;
                s1[k][0] += 1e6;
            }
            for &bound in &[0.0, 5.0] {
                let new = continuous_check(&s0, &s1, 0.0, 94.0, 1.0, bound, &mut scratch);
                let all = brute_force(&s0, &s1, 0.0, 94.0, 1.0, bound);
                assert_eq!(new.collided, all.collided, "seed {seed} bound {bound}");
                assert_eq!(new.closest, all.closest, "seed {seed} bound {bound}");
                assert!(
                    !new.collided.is_empty(),
                    "seed {seed}: no collision to compare"
                );
            }
        }
    }

    /// No pair is a candidate twice, and every pair that comes within `reach` is one.
    #[test]
    fn swept_candidates_are_unique_and_hold_every_close_pair() {
        let mut scratch = SweptScratch::default();
        for seed in 0..6u64 {
            let (s0, s1) = random_interval(900 + seed, 400, 400.0, 94.0);
            let reach = 5.0;
            let mut seen = std::collections::BTreeSet::new();
            for_each_candidate(&s0, &s1, 94.0, reach, &mut scratch, |i, j| {
                assert!(i < j);
                assert!(seen.insert((i, j)), "({i}, {j}) twice");
            });
            let mut close = 0;
            for i in 0..s0.len() {
                for j in i + 1..s0.len() {
                    let d0 = sub(&s0[i][..3], &s0[j][..3]);
                    let d1 = sub(&s1[i][..3], &s1[j][..3]);
                    let w0 = sub(&s0[i][3..], &s0[j][3..]);
                    let w1 = sub(&s1[i][3..], &s1[j][3..]);
                    if closest_approach(d0, d1, w0, w1, 94.0).0 <= reach {
                        close += 1;
                        assert!(seen.contains(&(i, j)), "({i}, {j}) comes within reach");
                    }
                }
            }
            assert!(close > 10, "{close}");
            // Linear, not all pairs: a small fraction of the 79,800 pairs are candidates.
            assert!(seen.len() < 8_000, "{}", seen.len());
        }
    }

    /// Two deputies on straight lines that cross at 0.5 m separation halfway between samples
    /// 100 s apart, 50 m apart at both samples: the sampled check misses the pass, the
    /// continuous one finds it at the right time with the right distance.
    #[test]
    fn continuous_check_finds_a_pass_between_samples() {
        let v = 1.0; // m/s
        let state = |t: f64| {
            [
                [-50.0 + v * t, 0.0, 0.25, v, 0.0, 0.0],
                [50.0 - v * t, 0.0, -0.25, -v, 0.0, 0.0],
            ]
        };
        let times = [0.0, 100.0];
        let s: Vec<[f64; 6]> = times.iter().flat_map(|&t| state(t)).collect();
        let flat: Vec<f64> = s.iter().flatten().copied().collect();
        let w = Samples::new(0, &times, &flat, 2, 2);
        let mut acc = CollisionAccumulator::new(1.0, 2, true);
        acc.add_samples(&w);
        assert_eq!(acc.final_fraction(CollisionCheck::Sampled), 0.0);
        assert_eq!(acc.final_fraction(CollisionCheck::Continuous), 1.0);
        let c = acc.closest_continuous().unwrap();
        assert!((c.distance_m - 0.5).abs() < 1e-9, "{c:?}");
        assert!((c.t_s - 50.0).abs() < 1e-6, "{c:?}");
        assert_eq!(
            acc.first_collision_s(CollisionCheck::Continuous),
            &[c.t_s, c.t_s]
        );
        let at_samples = (100.0f64 * 100.0 + 0.25).sqrt();
        assert!((acc.closest_sampled().unwrap().distance_m - at_samples).abs() < 1e-9);
    }

    /// Two deputies on HCW trajectories (closed form, Eq. 4) whose separation is itself an HCW
    /// motion passing 0.5 m from zero at t* = 3.5 samples, at 1 m/s: tens of metres apart at every
    /// sample, so the sampled check misses the pass; the continuous check finds it at t* with the
    /// right distance, to the Hermite interpolant's accuracy.
    #[test]
    fn continuous_check_finds_an_hcw_pass_between_samples() {
        use crate::dynamics::hcw_closed_form;
        let n = 1.1068e-3;
        let dt = std::f64::consts::TAU / n / 60.0;
        let t_star = 3.5 * dt;
        let a0 = [
            300.0,
            -500.0,
            120.0,
            0.5 * n * -500.0,
            -2.0 * n * 300.0,
            0.0,
        ];
        let d_star = [0.5, 0.0, 0.0, 0.0, 1.0, 0.0];
        let times: Vec<f64> = (0..8).map(|k| k as f64 * dt).collect();
        let mut flat = Vec::new();
        for &t in &times {
            let a = hcw_closed_form(n, &a0, t);
            let d = hcw_closed_form(n, &d_star, t - t_star);
            let b: Vec<f64> = (0..6).map(|i| a[i] + d[i]).collect();
            flat.extend_from_slice(&a);
            flat.extend_from_slice(&b);
        }
        let w = Samples::new(0, &times, &flat, 2, 2);
        let mut acc = CollisionAccumulator::new(1.0, 2, true);
        acc.add_samples(&w);
        assert_eq!(acc.final_fraction(CollisionCheck::Sampled), 0.0);
        assert!(acc.closest_sampled().unwrap().distance_m > 40.0);
        assert_eq!(acc.final_fraction(CollisionCheck::Continuous), 1.0);
        let c = acc.closest_continuous().unwrap();
        assert!((c.distance_m - 0.5).abs() < 1e-2, "{c:?}");
        assert!((c.t_s - t_star).abs() < 0.5, "{c:?} vs {t_star}");
    }

    /// Sampled CF equals a brute-force count on random clouds.
    #[test]
    fn sampled_fraction_equals_brute_force() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let n = 400;
        let samples = 5;
        let times: Vec<f64> = (0..samples).map(|k| k as f64).collect();
        let mut flat = Vec::new();
        for _ in 0..samples {
            for _ in 0..n {
                let p: [f64; 3] = [
                    rng.gen_range(-20.0..20.0),
                    rng.gen_range(-20.0..20.0),
                    rng.gen_range(-20.0..20.0),
                ];
                flat.extend_from_slice(&[p[0], p[1], p[2], 0.0, 0.0, 0.0]);
            }
        }
        let w = Samples::new(0, &times, &flat, 64, n);
        let mut acc = CollisionAccumulator::new(1.0, n, false);
        acc.add_samples(&w);
        let mut collided = vec![false; n];
        let mut best = f64::INFINITY;
        for k in 0..samples {
            for i in 0..n {
                for j in i + 1..n {
                    let (a, b) = (w.deputy(k, i), w.deputy(k, j));
                    let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2))
                        .sqrt();
                    best = best.min(d);
                    if d <= 1.0 {
                        collided[i] = true;
                        collided[j] = true;
                    }
                }
            }
            let expected = collided.iter().filter(|c| **c).count() as f64 / n as f64;
            assert_eq!(acc.curve()[k].sampled, expected, "sample {k}");
        }
        assert_eq!(acc.closest_sampled().unwrap().distance_m, best);
    }
}
