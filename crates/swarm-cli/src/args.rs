//! Command-line arguments.

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use swarm_core::propagation::TrajectoryFrame;
use swarm_results::columnar::Format;
use swarm_results::run_folder::RunFiles;

/// Spacecraft-swarm propagation under J2 and drag (Morgan et al.; Vadali et al.).
#[derive(Debug, Parser)]
#[command(name = "swarm-cli", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Propagate the deputies of a scenario and write their LVLH states and the chief's hybrid
    /// elements at every sample, or those of `output.trajectory_every` (states.csv, chief.csv,
    /// report.json).
    Propagate(PropagateArgs),
    /// Deploy a swarm, apply the initial burn of a guidance law, propagate and measure drift
    /// and collisions (summary.json, collision_fraction.csv, deputies.csv).
    Run(RunArgs),
    /// Run a base scenario over the points of its [sweep] table (product, zip, replicates):
    /// sweep.csv and sweep.parquet, plus one run folder per point; resumable.
    Sweep(SweepArgs),
    /// Fly a PCO formation (Vadali et al.) on the inertial J2 truth model, free or with the
    /// fuel-balanced LQR (summary.json; cost.csv and controls.csv with a controller; states.csv
    /// on request).
    Formation(FormationArgs),
    /// Track a reference relative orbit (Morgan et al., Section V.C: the J2-invariant reference
    /// of Eqs. 43-44 or the HCW concentric PRO) with a feedback controller under J2 and drag,
    /// with navigation and actuator errors.
    Track(TrackArgs),
}

/// Arguments of `track`.
#[derive(Debug, Args)]
pub struct TrackArgs {
    /// Tracking scenario file (TOML).
    pub scenario: PathBuf,
    /// The output folder.
    #[command(flatten)]
    pub out: OutArgs,
    /// Memory and output limits.
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `formation`.
#[derive(Debug, Args)]
pub struct FormationArgs {
    /// Formation scenario file (TOML) with [chief], [formation] and optional [control].
    pub scenario: PathBuf,
    /// The output folder.
    #[command(flatten)]
    pub out: OutArgs,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `propagate`.
#[derive(Debug, Args)]
pub struct PropagateArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// The output folder.
    #[command(flatten)]
    pub out: OutArgs,
    /// The memory the run may take.
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Frame of the states and chief written: `lvlh` (deputies in the chief's LVLH frame, the
    /// chief as hybrid elements, as propagated) or `eci` (both as inertial states).
    #[arg(long, value_enum, default_value_t = FrameArg::Lvlh)]
    pub frame: FrameArg,
    /// Also write CCSDS OEM 2.0 files (ECI, km and km/s, in the time scale of `[chief] epoch`,
    /// which it needs) of the chief and of these deputies (comma-separated indices; none: the
    /// chief only): chief.oem, deputy_J.oem. Every sample, or those of
    /// `output.trajectory_every`.
    #[arg(long, value_name = "DEPUTIES", num_args = 0..=1, value_delimiter = ',')]
    pub oem: Option<Vec<usize>>,
    /// Also write swarm.czml for Cesium: the chief and every deputy as points with sampled ECI
    /// positions, a clock over the run and (for `run`) collided deputies turning red at their
    /// first collision. Needs `[chief] epoch`; the positions are held in memory until the end.
    #[arg(long)]
    pub czml: bool,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML) with [swarm], [guidance] and [metrics] tables.
    pub scenario: PathBuf,
    /// The output folder.
    #[command(flatten)]
    pub out: OutArgs,
    /// The memory the run may take.
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Also write the samples (states.csv, in the format of `propagate`, with the rows at
    /// t = 0 holding the state just after the burn: every sample, or every k-th and the last
    /// with `output.trajectory_every = k`) and the deployment (deployment.csv).
    #[arg(long)]
    pub keep_trajectories: bool,
    /// Frame of the states and chief written: `lvlh` (deputies in the chief's LVLH frame, the
    /// chief as hybrid elements, as propagated) or `eci` (both as inertial states).
    #[arg(long, value_enum, default_value_t = FrameArg::Lvlh)]
    pub frame: FrameArg,
    /// Format of the per-sample series (collision_fraction, drift, states and chief).
    #[arg(long, value_enum, default_value_t = SeriesFormat::Csv)]
    pub format: SeriesFormat,
    /// Also write CCSDS OEM 2.0 files (ECI, km and km/s, in the time scale of `[chief] epoch`,
    /// which it needs) of the chief and of these deputies (comma-separated indices; none: the
    /// chief only): chief.oem, deputy_J.oem. Every sample, or those of
    /// `output.trajectory_every`.
    #[arg(long, value_name = "DEPUTIES", num_args = 0..=1, value_delimiter = ',')]
    pub oem: Option<Vec<usize>>,
    /// Also write swarm.czml for Cesium: the chief and every deputy as points with sampled ECI
    /// positions, a clock over the run and (for `run`) collided deputies turning red at their
    /// first collision. Needs `[chief] epoch`; the positions are held in memory until the end.
    #[arg(long)]
    pub czml: bool,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep file: a `run` scenario plus a [sweep] table of "dotted.key" = [values].
    pub sweep: PathBuf,
    /// The output folder.
    #[command(flatten)]
    pub out: OutArgs,
    /// The memory the run may take.
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Continue the sweep in --out: keep its finished points, run the others (the input file
    /// must be the same).
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Points run side by side.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: u32,
    /// Threads per point (default: the cores divided among the jobs).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub threads: Option<u32>,
    /// Also write the samples of every point (states, chief, deployment.csv; every sample, or
    /// those of `output.trajectory_every`).
    #[arg(long)]
    pub keep_trajectories: bool,
    /// Frame of the states and chief written: `lvlh` (deputies in the chief's LVLH frame, the
    /// chief as hybrid elements, as propagated) or `eci` (both as inertial states).
    #[arg(long, value_enum, default_value_t = FrameArg::Lvlh)]
    pub frame: FrameArg,
    /// Format of each point's per-sample series (collision_fraction, drift, states, chief).
    #[arg(long, value_enum, default_value_t = SeriesFormat::Csv)]
    pub format: SeriesFormat,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The output folder of a command.
#[derive(Debug, Args)]
pub struct OutArgs {
    /// Output folder: created if missing; refused if it holds files, unless --force (or
    /// --resume for a sweep).
    #[arg(long = "out")]
    pub dir: PathBuf,
    /// Clear the output folder first (only a swarmrs result folder: one with manifest.json or
    /// only swarmrs outputs).
    #[arg(long)]
    pub force: bool,
}

/// The resources a command may take.
#[derive(Debug, Args)]
pub struct LimitArgs {
    /// Most memory the run may take, e.g. 4G or 512M (default: what the machine has free,
    /// under any cgroup or ulimit limit). A run whose estimate is larger is refused before
    /// it starts; for a sweep, the largest point times --jobs.
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub max_memory: Option<u64>,
    /// Most output the run may write, e.g. 10G (default: the free space of the disk that
    /// holds --out). A run whose estimated files are larger is refused before it starts.
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub max_output: Option<u64>,
}

fn parse_size(text: &str) -> Result<u64, String> {
    swarm_results::limits::parse_size(text)
}

/// The frame of written trajectories.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FrameArg {
    /// LVLH states of the deputies, hybrid elements of the chief (as propagated).
    Lvlh,
    /// Earth-centred inertial states of both (docs/MODELS.md, "Trajectories in ECI").
    Eci,
}

impl FrameArg {
    /// The core's frame.
    pub fn frame(self) -> TrajectoryFrame {
        match self {
            FrameArg::Lvlh => TrajectoryFrame::Lvlh,
            FrameArg::Eci => TrajectoryFrame::Eci,
        }
    }
}

impl RunArgs {
    /// What the run writes besides its metrics.
    pub fn files(&self) -> RunFiles {
        RunFiles {
            keep_trajectories: self.keep_trajectories,
            format: self.format.format(),
            frame: self.frame.frame(),
        }
    }
}

impl SweepArgs {
    /// What each point writes besides its metrics.
    pub fn files(&self) -> RunFiles {
        RunFiles {
            keep_trajectories: self.keep_trajectories,
            format: self.format.format(),
            frame: self.frame.frame(),
        }
    }
}

impl SeriesFormat {
    /// The results crate's format.
    pub fn format(self) -> Format {
        match self {
            SeriesFormat::Csv => Format::Csv,
            SeriesFormat::Parquet => Format::Parquet,
        }
    }
}

/// The file format of per-sample series.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SeriesFormat {
    /// CSV.
    Csv,
    /// Apache Parquet.
    Parquet,
}
