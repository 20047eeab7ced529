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
//! The models an on-board computer needs (constants, frames, atmosphere, dynamics, guidance
//! laws, the re-burn decision) live in the `no_std` crate `swarm-model` and are re-exported
//! here under their old paths.
//!
//! Layout:
//! - [`constants`]: Earth constants with sources;
//! - [`experiment`]: the swarm experiment end to end (deploy, burn, propagate, measure);
//! - [`frames`]: classical elements, ECI, hybrid elements and LVLH conversions;
//! - [`atmosphere`]: density models;
//! - [`dynamics`]: the equations of motion (chief, relative, HCW, inertial truth);
//! - [`epoch`]: the absolute time of t = 0 (`[chief] epoch`) and the Earth's rotation angle;
//! - [`guidance`]: the burn laws of Morgan et al. Sections III-IV;
//! - [`integrate`]: the Runge-Kutta integrators;
//! - [`deploy`]: seeded deployments and the spacing condition (Eq. 42);
//! - [`metrics`]: drift, collision fraction, closest approach (Section II);
//! - [`propagation`]: the chief ephemeris and the parallel swarm propagator;
//! - [`samples`]: plain sample data, the metrics' input;
//! - [`error`]: the kinds of every error, for the front ends;
//! - [`scenario`]: scenario files (TOML) and their validation (the file layer);
//! - [`plan`]: what the engine makes of a scenario, built once (the values used);
//! - [`instrument`]: counts of once-per-run steps, for tests;
//! - [`tracking`]: J2-invariant reference orbits and the tracking controller (Section V.C).

pub use swarm_model::{atmosphere, constants, frames, simd};

pub mod control;
pub mod deploy;
pub mod dynamics;
pub mod epoch;
pub mod error;
pub mod experiment;
pub mod formation;
pub mod guidance;
pub mod instrument;
pub mod integrate;
pub mod metrics;
pub mod plan;
pub mod propagation;
pub mod samples;
pub mod scenario;
pub mod tracking;
