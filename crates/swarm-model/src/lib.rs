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
//!   compile time), and NRLMSISE-00 ([`atmosphere::nrlmsise00`]);
//! - [`geodetic`]: Earth-fixed positions and WGS-84 geodetic latitude, longitude and altitude;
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
//!
//! # Example
//!
//! One step of an on-board loop: the chief's frame from its hybrid elements, a deputy's
//! relative acceleration (App. B) and the J2 energy-matching burn (Eq. 41), which leaves the
//! deputy with the chief's specific energy (Eqs. 35-36).
//!
//! ```
//! use swarm_model::dynamics::{ChiefDynamics, Gravity, GravityField, RelativeModel};
//! use swarm_model::frames::{elements_to_hybrid, ClassicalElements};
//! use swarm_model::guidance::reburn::BurnLaw;
//! use swarm_model::guidance::{chief_energy_m2_s2, deputy_energy_m2_s2, GuidanceLaw};
//!
//! let field = GravityField::earth(Gravity::J2);
//! let elements = ClassicalElements {
//!     a_m: 6_878_137.0,
//!     e: 0.001,
//!     inc_rad: 45f64.to_radians(),
//!     raan_rad: 0.0,
//!     argp_rad: 0.0,
//!     nu_rad: 0.3,
//! };
//! let x = elements_to_hybrid(&elements, field.mu_m3_s2);
//! let chief = ChiefDynamics { field, drag: None }.frame(&x)?;
//!
//! // A deputy 200 m above, 300 m ahead and 100 m to the side, drifting at 0.1 m/s.
//! let deputy = [200.0, 300.0, 100.0, 0.0, 0.1, 0.0];
//! let model = RelativeModel { field, drag: None };
//! let accel_m_s2 = model.acceleration(&chief, 0.0, &deputy)?;
//! assert!(accel_m_s2.iter().all(|a| a.is_finite() && a.abs() < 1e-3));
//!
//! let law = BurnLaw { law: GuidanceLaw::J2EnergyMatching, options: Default::default(), field };
//! let burn = law.burn(&chief, &deputy)?;
//! let p = [deputy[0], deputy[1], deputy[2]];
//! let gap_m2_s2 = deputy_energy_m2_s2(&field, &chief, &p, &burn.velocity_m_s)
//!     - chief_energy_m2_s2(&field, &chief);
//! assert!(gap_m2_s2.abs() < 1e-6, "energy gap {gap_m2_s2:e} m^2/s^2");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![cfg_attr(not(any(feature = "std", test)), no_std)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

/// The linear-algebra crate of the public API (its `Vector3` and `Matrix3` appear in
/// [`frames`]), re-exported so that callers use the same version.
pub use nalgebra;

pub mod atmosphere;
pub mod constants;
pub mod dynamics;
pub mod frames;
pub mod geodetic;
pub mod guidance;
pub(crate) mod math;
pub mod roots;
pub mod simd;
