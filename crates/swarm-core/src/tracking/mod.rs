//! J2-invariant reference orbits and tracking control (Morgan et al., Section V.C, Eqs. 43-44).
//!
//! - [`j2_invariant`]: the closed J2-invariant reference of Eqs. 43-44 (Eq. 41's state
//!   integrated under J2, closed by a Fourier series in the argument of latitude), its
//!   closure error and why it is metres, not the paper's "few mm";
//! - [`natural`]: the same J2 orbit over the whole mission, not closed;
//! - [`reference`](mod@reference): the references' common interface and the HCW concentric PRO (Eq. 14);
//! - [`fourier`]: truncated Fourier series fitted by least squares (periodic and secular);
//! - [`impulsive`]: the discrete LQR with impulsive delta-V on the HCW model, and its DARE;
//! - [`errors`]: navigation and actuator errors (seeded ChaCha20);
//! - [`flight`]: one deputy flying a reference on the truth model (J2 + drag), free or
//!   controlled;
//! - [`scenario`], [`campaign`], [`summary`]: the `swarm-cli track` scenario, its run and its
//!   summary.json; [`columns`]: the output tables' columns.

pub mod campaign;
pub mod columns;
pub mod errors;
pub mod flight;
pub mod fourier;
pub mod impulsive;
pub mod j2_invariant;
pub mod natural;
pub mod reference;
pub mod scenario;
pub mod summary;

pub use campaign::{
    run_tracking, run_tracking_with_progress, CaseRun, DeputyReferences, FlightFailure,
    TrackingError, TrackingOutput,
};
pub use errors::{ErrorModel, ErrorStream};
pub use flight::{
    fly, FlightError, FlightMetrics, FlightResult, FlightSettings, HistoryRow, Pilot,
};
pub use fourier::{FitError, FourierSeries3};
pub use impulsive::{solve_dare, DareError, DareSolution, ImpulsiveLqr, ImpulsiveLqrWeights};
pub use j2_invariant::{
    Closure, FitQuality, J2InvariantReference, OrbitDiagnostics, ReferenceSettings,
};
pub use natural::J2NaturalReference;
pub use reference::{
    guided_state, theta_ddot_rad_s2, HcwProReference, Reference, ReferenceError, ReferenceKind,
    ReferenceState,
};
pub use scenario::{parse_tracking_scenario, CaseSpec, PreparedTracking, TrackingScenario};
pub use summary::TrackingSummary;
