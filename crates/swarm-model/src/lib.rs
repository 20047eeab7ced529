//! # swarm-model
//!
//! The models and guidance laws of a spacecraft swarm under J2 and drag, after Morgan, Chung et
//! al., "Swarm-Keeping Strategies for Spacecraft under J2 and Atmospheric Drag Perturbations",
//! in a form an on-board computer can run: `#![no_std]` without the default `std` feature, no
//! heap allocation anywhere, and no panicking path (`unwrap`, `expect` and `panic!` are denied).
//!
//! - [`constants`]: Earth constants with their sources;
//! - [`frames`]: classical elements, ECI, the chief's hybrid elements and LVLH;
//! - [`atmosphere`]: Vallado's exponential density, exact or smoothed (its table is built at
//!   compile time);
//! - [`dynamics`]: gravity (J2), drag, the chief in hybrid elements (App. A), nonlinear
//!   relative motion (App. B), HCW (Eq. 4), the ECI truth acceleration;
//! - [`guidance`]: every burn law of Sections III-IV (Eqs. 5-41), the energies they match, and
//!   the multi-burn decision of Section V.B as a pure step ([`guidance::reburn`]);
//! - [`roots`]: Brent's method on a bracket.
//!
//! Features:
//! - `std` (default): the host's math library, so numbers are bit-identical to `swarm-core`'s
//!   engine, and run-time selection of the AVX2 copies of the block kernels ([`simd`]); without
//!   it, [`libm`] supplies the functions (within an ulp or so of the host's);
//! - `serde`: `Serialize`/`Deserialize` on the configuration enums and option structs.
//!
//! Units are SI (m, s, rad, kg) and appear in every public name that carries a dimension
//! (docs/UNITS.md).

#![cfg_attr(not(any(feature = "std", test)), no_std)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod atmosphere;
pub mod constants;
pub mod dynamics;
pub mod frames;
pub mod guidance;
pub(crate) mod math;
pub mod roots;
pub mod simd;
