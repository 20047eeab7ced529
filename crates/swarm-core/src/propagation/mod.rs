//! Propagation of a chief and its deputies: the chief ephemeris ([`ephemeris`]), the parallel
//! relative-motion propagator ([`swarm`]) and the inertial truth propagation ([`inertial`]).

pub mod ephemeris;
pub mod inertial;
pub mod swarm;
pub mod trajectory;

pub use ephemeris::{ChiefEphemeris, ChiefPropagator, SegmentHint};
pub use inertial::propagate_inertial;
pub use swarm::{
    propagate_swarm, sample_times, DeputyDynamics, DeputyStepper, PropagationError,
    PropagationReport, PropagationSettings, SampleSink, SampleWindow, SinkError, SwarmProblem,
};
pub use trajectory::Trajectory;
