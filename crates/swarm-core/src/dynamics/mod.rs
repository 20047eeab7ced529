//! Equations of motion, each usable on its own as an [`crate::integrate::OdeSystem`]:
//! - [`chief`]: the chief in hybrid elements with J2 and drag (Morgan et al. App. A);
//! - [`relative`]: nonlinear relative motion of deputies (Keplerian, J2, J2 + drag; App. B);
//! - [`hcw`]: the HCW equations and their closed form (Eq. 4);
//! - [`inertial`]: the ECI truth model (two-body + J2 + rotating-atmosphere drag);
//! - [`gravity`], [`drag`]: the force models they share.

pub mod chief;
pub mod drag;
pub mod gravity;
pub mod hcw;
pub mod inertial;
pub mod relative;

pub use chief::{ChiefDynamics, ChiefFrame};
pub use drag::{Drag, DragProperties};
pub use gravity::{Gravity, GravityField};
pub use hcw::{hcw_closed_form, Hcw};
pub use inertial::InertialBodies;
pub use relative::{DragVelocity, RelativeDrag, RelativeModel};

/// A failure of a dynamics model at some state.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// A spacecraft is below the Earth's surface (drag models need an altitude >= 0).
    #[error("a spacecraft is below the surface (altitude {altitude_m} m)")]
    BelowSurface {
        /// Altitude [m].
        altitude_m: f64,
    },
    /// The chief's hybrid state is degenerate (r <= 0 or h <= 0).
    #[error("degenerate chief state (r = {r_m} m, h = {h_m2_s} m^2/s)")]
    Degenerate {
        /// Geocentric distance [m].
        r_m: f64,
        /// Angular momentum [m^2/s].
        h_m2_s: f64,
    },
    /// A state vector of the wrong dimension was passed.
    #[error("state vector of the wrong dimension")]
    Dimension,
    /// The chief ephemeris does not cover the requested time.
    #[error("chief ephemeris does not cover t = {t_s} s")]
    OutsideEphemeris {
        /// Requested time [s].
        t_s: f64,
    },
}
