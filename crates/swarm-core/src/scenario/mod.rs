//! Scenario files: the TOML schema shared by the CLI and Python, and its validation. This is
//! the file layer: it parses and range-checks what a file says, naming the key of every error
//! (`chief.eccentricity`, `deputy[2].position_m`); what the engine makes of it (defaults that
//! depend on the orbit, the chief's drag, the drawn drag properties, the Adams step) is
//! [`crate::plan`]'s.
//!
//! Every table rejects unknown keys, and every value is checked against its allowed range
//! before anything runs. Units are in the key names. The schema of `swarm-cli propagate`:
//!
//! ```toml
//! [chief]                      # osculating classical elements at t = 0
//! altitude_km = 500.0          # or semi_major_axis_km; altitude means a - Re
//! eccentricity = 0.0
//! inclination_deg = 45.0
//! raan_deg = 0.0
//! arg_perigee_deg = 0.0
//! true_anomaly_deg = 45.0
//! epoch = "2025-03-01T12:00:00 UTC"  # optional: the instant of t = 0 (UTC, TAI, TT, TDB, GPS)
//! [dynamics]
//! model = "j2"                 # "hcw" | "kepler" | "j2" | "j2_drag"
//! formulation = "relative"     # or "inertial" (ECI truth model, converted to LVLH)
//! [integrator]
//! method = "dop853"            # "rk45" | "dop853" | "rk4" (fixed step)
//! rtol = 1e-12
//! atol = 1e-9                  # state units (m, m/s)
//! [output]
//! orbits = 10.0                # in periods of the initial osculating chief orbit
//! samples_per_orbit = 60
//! [drag]                       # used by model = "j2_drag"
//! cd = 2.2
//! area_m2 = 0.01
//! mass_kg = 0.1
//! [[deputy]]                   # any number; LVLH (x radial, y along-track, z cross-track)
//! position_m = [100.0, -250.0, 40.0]
//! velocity_m_s = [0.0, -0.22, 0.0]
//! ```
//!
//! - [`tables`]: the tables every kind shares (`[chief]`, `[dynamics]`, `[integrator]`,
//!   `[output]`, `[drag]`);
//! - [`run`]: the `run`/`propagate` file (`[swarm]`, `[guidance]`, `[metrics]`, `[maneuvers]`,
//!   `[[deputy]]`);
//! - [`sweep`]: sweeps over any key of a `run` file;
//! - [`check`]: the shared range checks; `error`: the one-line, key-naming error.

pub mod check;
mod error;
pub mod run;
pub mod sweep;
pub mod tables;

pub use error::ScenarioError;
pub use run::*;
pub use sweep::{parse_sweep, Sweep, SweepPoint};
pub use tables::*;

/// Parses and validates a scenario from TOML text.
///
/// # Errors
/// A syntax error, an unknown key, a missing key or a value out of range, naming the key.
pub fn parse_scenario(text: &str) -> Result<Scenario, ScenarioError> {
    let scenario: Scenario = deserialize_toml(text)?;
    scenario.validate()?;
    Ok(scenario)
}

/// Deserializes TOML text into `T`, without range checks; errors name the key path and the
/// line. The engine's plans ([`crate::plan`]) validate what they are given, once.
///
/// # Errors
/// A syntax error, an unknown or missing key, or a value of the wrong type.
pub fn deserialize_toml<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, ScenarioError> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| ScenarioError::from_toml(e, text))
}

/// Deserializes any serde source (a Python dict, JSON) into `T`, without range checks;
/// errors name the key path.
///
/// # Errors
/// An unknown or missing key, or a value of the wrong type.
pub fn deserialize_from<'de, D, T>(de: D) -> Result<T, ScenarioError>
where
    D: serde::Deserializer<'de>,
    D::Error: std::fmt::Display,
    T: serde::Deserialize<'de>,
{
    serde_path_to_error::deserialize(de).map_err(ScenarioError::from_path_error)
}

#[cfg(test)]
mod tests;
