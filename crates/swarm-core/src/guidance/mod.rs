//! Guidance laws: the burn laws of Morgan et al., Sections III-IV, from `swarm-model`
//! ([`swarm_model::guidance`], re-exported here under their old paths), and the engine's
//! multi-burn schedule ([`schedule`], Section V.B), which locates the re-burns on the chief
//! ephemeris.

pub mod schedule;

pub use schedule::{Burn, BurnClock, BurnSchedule, ManeuverPlan, Reburns, BURN_TIME_TOL_S};
pub use swarm_model::guidance::reburn::BurnLaw;
pub use swarm_model::guidance::{
    burn_velocity, chief_energy_m2_s2, deputy_energy_m2_s2, energy, gradient_frame,
    linear_velocity, reburn, DeltaV, GradientFrame, GuidanceLaw, GuidanceOptions,
    KeplerianEnergyFrame, UnknownLaw,
};
