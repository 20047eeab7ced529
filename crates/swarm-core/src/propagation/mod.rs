//! Propagation of a chief and its deputies:
//! - [`problem`]: what a run is given (chief, dynamics, deputies, settings), and [`grid`] its
//!   sample times;
//! - [`ephemeris`] and [`chief_track`]: the chief, integrated once and ahead of the deputies;
//! - [`swarm`] and its blocks: the parallel relative-motion propagator;
//! - [`impulse`]: the hook through which re-burns reach the propagator;
//! - [`window`]: the sample windows streamed to sinks, [`trajectory`] one that keeps them all;
//! - [`failure`]: why a propagation stopped, as values;
//! - [`inertial`]: the inertial truth propagation;
//! - [`eci_output`]: trajectories converted to ECI when they are written.

mod block;
pub mod chief_track;
pub mod density_series;
pub mod eci_output;
pub mod ephemeris;
pub mod failure;
pub mod grid;
pub mod impulse;
pub mod inertial;
pub mod problem;
pub mod swarm;
pub mod trajectory;
pub mod window;

pub use chief_track::{run_settings, ChiefTrack};
pub use eci_output::{FrameConversion, SampleFrame, TrajectoryFrame};
pub use ephemeris::{ChiefEphemeris, ChiefPropagator, SegmentHint};
pub use failure::{Body, Failure, FailureKind, PropagationError, SinkError};
pub use grid::{SampleGrid, SampleTimes};
pub use impulse::{Burn, ImpulseHook};
pub use inertial::propagate_inertial;
pub use problem::{
    sample_times, DeputyDynamics, DeputyStepper, Formulation, PropagationSettings, SwarmProblem,
};
pub use swarm::{propagate_swarm, propagate_swarm_with_impulses, PropagationReport};
pub use trajectory::{SampleStride, Trajectory, CHIEF_COLUMNS, STATE_COLUMNS};
pub use window::{SampleSink, SampleWindow};
