//! Swarm metrics of Morgan et al., Section II, computed while the samples stream:
//! - [`drift`]: each deputy's drift `D_j` and the mean drift (Eq. 1);
//! - [`collision`]: the collision fraction CF(t) (Eqs. 2-3), sampled and continuous, the
//!   closest approach and first-collision times;
//! - [`grid`]: the spatial hash grid behind the sampled pair searches;
//! - [`swept`]: the candidate pairs of the continuous check (a grid of swept boxes);
//! - [`burns`]: delta-V of the re-burns of a multi-burn run (Section V.B).

pub mod burns;
pub mod collision;
pub mod drift;
pub mod grid;
pub mod swept;

pub use burns::{BurnAccumulator, DeltaVConvention};
pub use collision::{CfPoint, Closest, CollisionAccumulator, CollisionCheck};
pub use drift::{DriftAccumulator, DriftConvention};
