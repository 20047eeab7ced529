//! Equations of motion:
//! - [`chief`]: the chief in hybrid elements with J2 and drag (Morgan et al. App. A);
//! - [`relative`]: nonlinear relative motion of deputies (Keplerian, J2, J2 + drag; App. B);
//! - [`hcw`]: the HCW equations and their closed form (Eq. 4);
//! - [`inertial`]: the ECI truth acceleration (two-body + J2 + rotating-atmosphere drag);
//! - [`gravity`], [`drag`]: the force models they share.
//!
//! They know nothing about integrators: `swarm-core` wraps them as ODE systems.

pub mod chief;
pub mod drag;
pub mod gravity;
pub mod hcw;
pub mod inertial;
pub mod local_density;
pub mod relative;

pub use chief::{ChiefDynamics, ChiefFrame};
pub use drag::{Drag, DragProperties};
pub use gravity::{Gravity, GravityField};
pub use hcw::{hcw_closed_form, Hcw};
pub use local_density::LocalDensity;
pub use relative::{DragVelocity, RelativeDrag, RelativeModel};

use core::fmt;

/// A failure of a dynamics model at some state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DynamicsError {
    /// A spacecraft is below the Earth's surface (drag models need an altitude >= 0).
    BelowSurface {
        /// Altitude [m].
        altitude_m: f64,
    },
    /// The chief's hybrid state is degenerate (r <= 0 or h <= 0).
    Degenerate {
        /// Geocentric distance [m].
        r_m: f64,
        /// Angular momentum [m^2/s].
        h_m2_s: f64,
    },
    /// A state vector of the wrong dimension was passed.
    Dimension,
    /// The chief ephemeris does not cover the requested time.
    OutsideEphemeris {
        /// Requested time [s].
        t_s: f64,
    },
}

impl fmt::Display for DynamicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DynamicsError::BelowSurface { altitude_m } => {
                write!(
                    f,
                    "a spacecraft is below the surface (altitude {altitude_m} m)"
                )
            }
            DynamicsError::Degenerate { r_m, h_m2_s } => {
                write!(
                    f,
                    "degenerate chief state (r = {r_m} m, h = {h_m2_s} m^2/s)"
                )
            }
            DynamicsError::Dimension => f.write_str("state vector of the wrong dimension"),
            DynamicsError::OutsideEphemeris { t_s } => {
                write!(f, "chief ephemeris does not cover t = {t_s} s")
            }
        }
    }
}

impl core::error::Error for DynamicsError {}
