//! Swarm deployment (Morgan et al., Section II): positions drawn from N(0, sigma) on each LVLH
//! axis around the chief, with zero relative velocity, from a seeded portable generator; and the
//! spacing condition of Eq. 42 with a check that reports the violating pairs.
//!
//! The generator is ChaCha20 (`rand_chacha`), seeded with `seed_from_u64`, and the normal
//! variates come from `rand_distr::StandardNormal`: the same seed gives the same swarm on every
//! platform and thread count; `tests` pins the first values so that a change of either crate's
//! algorithm is caught.

use crate::metrics::grid::pairs_within_2d;
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

/// How deputies are placed (`swarm.spacing`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// Independent N(0, sigma) draws (the paper's deployment).
    #[default]
    Random,
    /// N(0, sigma) draws, redrawing deputies that violate Eq. 42 until no pair does.
    Eq42,
}

/// Errors of a deployment.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DeployError {
    /// Eq. 42 could not be satisfied.
    #[error("could not satisfy the spacing condition (Eq. 42) after {rounds} rounds of redraws; {violations} pairs still closer than 2X = {two_x_m} m in the x-y plane (lower swarm.deputies or raise swarm.sigma_m)")]
    Spacing {
        /// Redraw rounds made.
        rounds: usize,
        /// Pairs still violating.
        violations: usize,
        /// 2X [m].
        two_x_m: f64,
    },
}

/// A deployment: positions [m] and how many redraws Eq. 42 needed.
#[derive(Clone, Debug, PartialEq)]
pub struct Deployment {
    /// LVLH positions `[x, y, z]` [m].
    pub positions_m: Vec<[f64; 3]>,
    /// Deputies redrawn to satisfy Eq. 42 (0 for random spacing).
    pub redrawn: usize,
}

/// Draws `n` positions N(0, sigma_m) per axis with `seed`.
pub fn gaussian_positions(n: usize, sigma_m: f64, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    (0..n).map(|_| draw(&mut rng, sigma_m)).collect()
}

fn draw(rng: &mut ChaCha20Rng, sigma_m: f64) -> [f64; 3] {
    let mut v = [0.0; 3];
    for c in &mut v {
        let z: f64 = StandardNormal.sample(rng);
        *c = sigma_m * z;
    }
    v
}

/// Spread of the deputies' drag properties: standard deviations of normal draws around the
/// `[drag]` table's values.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DragSpread {
    /// Of C_d [-].
    pub cd: f64,
    /// Of the area [m^2].
    pub area_m2: f64,
    /// Of the mass [kg].
    pub mass_kg: f64,
}

/// The generator stream of drag draws, apart from the deployment's (stream 0), so that adding a
/// spread leaves the positions of a seed unchanged.
const DRAG_STREAM: u64 = 1;

/// Draws the drag properties of `n` deputies: each of C_d, A and m normal around `mean` with the
/// standard deviation of `spread`, redrawn until positive (a truncated normal), from ChaCha20
/// with `seed` on its own stream. A zero spread gives `mean` exactly.
pub fn drag_properties(
    n: usize,
    mean: &crate::dynamics::DragProperties,
    spread: &DragSpread,
    seed: u64,
) -> Vec<crate::dynamics::DragProperties> {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    rng.set_stream(DRAG_STREAM);
    let mut positive = |m: f64, s: f64| loop {
        let z: f64 = StandardNormal.sample(&mut rng);
        let v = m + s * z;
        if v > 0.0 {
            return v;
        }
    };
    (0..n)
        .map(|_| crate::dynamics::DragProperties {
            cd: positive(mean.cd, spread.cd),
            area_m2: positive(mean.area_m2, spread.area_m2),
            mass_kg: positive(mean.mass_kg, spread.mass_kg),
        })
        .collect()
}

/// Pairs `(i, j)`, `i < j`, whose initial projected x-y distance is at most `2X`, i.e. that
/// violate Morgan Eq. 42, `sqrt(dx0^2 + dy0^2) > 2X`. Uses a grid, not all pairs.
pub fn spacing_violations(
    positions_m: &[[f64; 3]],
    collision_distance_m: f64,
) -> Vec<(usize, usize)> {
    pairs_within_2d(positions_m, 2.0 * collision_distance_m)
}

/// Deploys `n` deputies with `sigma_m` and `seed`; with [`Spacing::Eq42`], the higher-index
/// member of every violating pair is redrawn (from the same generator stream) until no pair
/// violates Eq. 42.
///
/// # Errors
/// [`DeployError::Spacing`] if the violations stop decreasing (25 rounds without progress) or
/// 1000 rounds do not suffice: the swarm is too dense for X.
pub fn deploy(
    n: usize,
    sigma_m: f64,
    seed: u64,
    spacing: Spacing,
    collision_distance_m: f64,
) -> Result<Deployment, DeployError> {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let mut positions_m: Vec<[f64; 3]> = (0..n).map(|_| draw(&mut rng, sigma_m)).collect();
    let mut redrawn = 0;
    if spacing == Spacing::Eq42 {
        // Give up after 1000 rounds, or after 25 rounds without fewer violations than before.
        const MAX_ROUNDS: usize = 1000;
        const PATIENCE: usize = 25;
        let (mut fewest, mut since_better) = (usize::MAX, 0);
        for round in 0.. {
            let violations = spacing_violations(&positions_m, collision_distance_m);
            if violations.is_empty() {
                break;
            }
            if violations.len() < fewest {
                fewest = violations.len();
                since_better = 0;
            } else {
                since_better += 1;
            }
            if round == MAX_ROUNDS || since_better == PATIENCE {
                return Err(DeployError::Spacing {
                    rounds: round,
                    violations: violations.len(),
                    two_x_m: 2.0 * collision_distance_m,
                });
            }
            let mut offenders: Vec<usize> = violations.iter().map(|&(_, j)| j).collect();
            offenders.sort_unstable();
            offenders.dedup();
            for j in offenders {
                positions_m[j] = draw(&mut rng, sigma_m);
                redrawn += 1;
            }
        }
    }
    Ok(Deployment {
        positions_m,
        redrawn,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first draws of seed 1, pinned: a change here changes every published swarm.
    #[test]
    fn the_generator_is_pinned() {
        let expected = vec![
            [161.5499379704316, -364.5522218392334, 95.51824097205214],
            [-87.88371630269162, 1654.2275678914573, -333.7927031905767],
        ];
        assert_eq!(gaussian_positions(2, 500.0, 1), expected);
        // Same seed, same numbers, whatever else happened before.
        assert_eq!(gaussian_positions(2, 500.0, 1), expected);
        assert_ne!(gaussian_positions(2, 500.0, 2), expected);
        let q = deploy(2, 500.0, 1, Spacing::Random, 1.0).unwrap();
        assert_eq!(q.positions_m, expected);
        // Statistics of a large draw: mean 0 and standard deviation sigma per axis.
        let big = gaussian_positions(20_000, 500.0, 7);
        for axis in 0..3 {
            let mean = big.iter().map(|p| p[axis]).sum::<f64>() / 20_000.0;
            let var = big.iter().map(|p| (p[axis] - mean).powi(2)).sum::<f64>() / 20_000.0;
            assert!(mean.abs() < 15.0, "axis {axis}: mean {mean}");
            assert!(
                (var.sqrt() / 500.0 - 1.0).abs() < 0.02,
                "axis {axis}: sd {}",
                var.sqrt()
            );
        }
    }

    #[test]
    fn eq42_spacing_removes_every_violation() {
        // A dense swarm: 2000 deputies with sigma 50 m and X = 1 m has violations.
        let random = deploy(2000, 50.0, 3, Spacing::Random, 1.0).unwrap();
        let before = spacing_violations(&random.positions_m, 1.0);
        assert!(!before.is_empty());
        let spaced = deploy(2000, 50.0, 3, Spacing::Eq42, 1.0).unwrap();
        assert!(spacing_violations(&spaced.positions_m, 1.0).is_empty());
        assert!(spaced.redrawn >= before.len().min(1));
        // Brute force agrees with the grid.
        let mut brute = Vec::new();
        let p = &random.positions_m;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d = ((p[i][0] - p[j][0]).powi(2) + (p[i][1] - p[j][1]).powi(2)).sqrt();
                if d <= 2.0 {
                    brute.push((i, j));
                }
            }
        }
        assert_eq!(before, brute);
    }

    #[test]
    fn impossible_spacing_is_an_error() {
        let e = deploy(500, 1.0, 1, Spacing::Eq42, 1.0).unwrap_err();
        assert!(matches!(e, DeployError::Spacing { .. }));
    }

    #[test]
    fn drag_draws_are_exact_without_spread_and_normal_with_it() {
        let mean = crate::dynamics::DragProperties::MORGAN_FEMTOSAT;
        let none = drag_properties(5, &mean, &DragSpread::default(), 3);
        assert!(none.iter().all(|d| *d == mean));
        let spread = DragSpread {
            cd: 0.2,
            area_m2: 0.001,
            mass_kg: 0.01,
        };
        let n = 20_000;
        let d = drag_properties(n, &mean, &spread, 3);
        assert_eq!(d, drag_properties(n, &mean, &spread, 3));
        // Sample mean within 5 standard errors, sample sd within 3 % (the truncation at zero is
        // 10 sigma away here and does not show).
        let check = |v: Vec<f64>, m: f64, s: f64| {
            let mu = v.iter().sum::<f64>() / n as f64;
            let sd = (v.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / n as f64).sqrt();
            assert!((mu - m).abs() < 5.0 * s / (n as f64).sqrt(), "{mu} {m}");
            assert!((sd / s - 1.0).abs() < 0.03, "{sd} {s}");
        };
        check(d.iter().map(|p| p.cd).collect(), mean.cd, spread.cd);
        check(
            d.iter().map(|p| p.area_m2).collect(),
            mean.area_m2,
            spread.area_m2,
        );
        check(
            d.iter().map(|p| p.mass_kg).collect(),
            mean.mass_kg,
            spread.mass_kg,
        );
    }
}
