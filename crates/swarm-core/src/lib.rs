//! # swarm-core
//!
//! Dynamics, integrators and (in later modules) guidance laws and metrics for spacecraft swarms
//! under J2 and drag, after Morgan, Chung et al., "Swarm-Keeping Strategies for Spacecraft under
//! J2 and Atmospheric Drag Perturbations", and Vadali et al., "Fundamental Frequencies of
//! Satellite Relative Motion and Control of Formations".
//!
//! Units are SI throughout (m, s, rad, kg) and appear in every public name that carries a
//! dimension (`_m`, `_m_s`, `_rad`, `_s`); see docs/UNITS.md.
//!
//! Layout:
//! - [`constants`]: Earth constants with sources;
//! - [`frames`]: classical elements, ECI, hybrid elements and LVLH conversions;
//! - [`atmosphere`]: density models;
//! - [`dynamics`]: the equations of motion (chief, relative, HCW, inertial truth);
//! - [`integrate`]: the Runge-Kutta integrators;
//! - [`propagation`]: the chief ephemeris and the parallel swarm propagator;
//! - [`scenario`]: scenario files (TOML) and their validation.

pub mod atmosphere;
pub mod constants;
pub mod dynamics;
pub mod frames;
pub mod integrate;
pub mod propagation;
pub mod scenario;
