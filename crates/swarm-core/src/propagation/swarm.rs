//! The swarm propagator: one chief, integrated once into a [`ChiefTrack`], and the deputies
//! in fixed blocks (`block`), each block an independent adaptive integration of its
//! deputies' LVLH states relative to that chief, run in parallel with rayon.
//!
//! Design (an equivalent of integrating "one chief plus n deputies together", chosen for
//! accuracy, speed and determinism; docs/MODELS.md):
//! - the chief is integrated once, with error control on its own scales; no deputy repeats it;
//! - the step size of a block is controlled by its deputies' relative states only (metres and
//!   m/s), with every deputy meeting the tolerance (`ErrorNorm::MaxGroupRms`), so the mixed
//!   scales of the chief (h ~ 5e10 m^2/s, theta ~ 1e3 rad) never enter the deputies' control;
//! - the chief quantities are computed once per block stage and shared by the block's deputies;
//! - blocks are fixed by deputy index, never by thread, so the numbers are identical on any
//!   thread count; samples come out of dense output, so the step sequence does not depend on the
//!   sample times or on how the run is cut into windows;
//! - samples stream out window by window to a [`SampleSink`]: memory is O(n) whatever the length
//!   of the run;
//! - impulses (the re-burns of multi-burn guidance, [`propagate_swarm_with_impulses`]) happen at
//!   times an [`ImpulseHook`] places on the chief's trajectory; every block stops exactly at
//!   each one, asks the hook for its deputies' new velocities and continues from there.

use super::block::{integrate_block, start_blocks, BlockRun, WindowSpan};
use super::chief_track::{run_settings, ChiefTrack};
use super::failure::{Failure, PropagationError};
use super::grid::SampleTimes;
use super::impulse::{Burn, ImpulseHook};
use super::problem::{check_problem, PropagationSettings, SwarmProblem};
use super::window::{SampleSink, SampleWindow};
use crate::integrate::Stats;
use rayon::prelude::*;

/// Work counters of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PropagationReport {
    /// The chief integrator.
    pub chief: Stats,
    /// All deputy blocks together.
    pub deputies: Stats,
    /// Number of blocks.
    pub blocks: usize,
}

/// The double buffer's slot `current` (being filled) and the other one (the previous window).
fn now_and_previous<T>(pair: &mut [T; 2], current: usize) -> (&mut T, &mut T) {
    let [a, b] = pair;
    if current == 0 {
        (a, b)
    } else {
        (b, a)
    }
}

/// Propagates the swarm over `times` (sorted, starting at 0 or later), streaming samples to
/// `sink`. The sink receives window `k` while the blocks integrate window `k + 1`.
///
/// # Errors
/// Invalid settings or problem, an integration failure of the chief or of a deputy block, or the
/// sink's error. Windows completed before the failure have been delivered.
pub fn propagate_swarm<'t>(
    problem: &SwarmProblem,
    settings: &PropagationSettings,
    times: impl Into<SampleTimes<'t>>,
    sink: &mut dyn SampleSink,
) -> Result<PropagationReport, PropagationError> {
    propagate(problem, None, settings, times.into(), sink)
}

/// The window waiting for the sink: its samples `p0..p1` in buffer `b`.
#[derive(Clone, Copy)]
struct Pending {
    p0: usize,
    p1: usize,
    b: usize,
}

/// [`propagate_swarm`] with the impulses of `impulses` (multi-burn guidance, Morgan et al.,
/// Section V.B): at the times it places on the chief after t = 0 and before the end of the run,
/// delivered with the windows ([`SampleWindow::burns`]).
///
/// # Errors
/// As [`propagate_swarm`]; an impulse the hook refuses fails its block.
pub fn propagate_swarm_with_impulses<'t>(
    problem: &SwarmProblem,
    impulses: Option<&mut dyn ImpulseHook>,
    settings: &PropagationSettings,
    times: impl Into<SampleTimes<'t>>,
    sink: &mut dyn SampleSink,
) -> Result<PropagationReport, PropagationError> {
    propagate(problem, impulses, settings, times.into(), sink)
}

/// [`propagate_swarm_with_impulses`] once its sample times are known.
fn propagate(
    problem: &SwarmProblem,
    mut impulses: Option<&mut dyn ImpulseHook>,
    settings: &PropagationSettings,
    times: SampleTimes<'_>,
    sink: &mut dyn SampleSink,
) -> Result<PropagationReport, PropagationError> {
    let n = check_problem(problem, times)?;
    if settings.block_size == 0 || settings.window_samples == 0 {
        return Err(PropagationError::Problem(
            "block_size and window_samples must be >= 1".into(),
        ));
    }
    let t_final = times.last().unwrap_or(0.0);
    let settings = &run_settings(settings, t_final)?;

    // Chief, and the impulse times found on it as far as it is integrated (a block never steps
    // beyond the chief, so it always knows the next impulse before it could pass it).
    let mut chief = ChiefTrack::start(problem, settings, t_final)?;
    let mut burn_times: Vec<f64> = Vec::new();
    if let Some(hook) = impulses.as_deref_mut() {
        chief.scan_impulses(hook, &mut burn_times)?;
    }
    let mut blocks = start_blocks(problem, settings, times, chief.ephemeris())?;

    let block_size = settings.block_size;
    let window_len = settings.window_samples.min(times.len());
    // Two buffers: the sink consumes window k while the blocks integrate window k + 1.
    let mut buffers = [vec![0.0; window_len * n * 6], vec![0.0; window_len * n * 6]];
    let mut chief_states: [Vec<[f64; 6]>; 2] = [
        Vec::with_capacity(window_len),
        Vec::with_capacity(window_len),
    ];
    let mut window_burns: [Vec<Burn>; 2] = [Vec::new(), Vec::new()];
    let mut window_times: [Vec<f64>; 2] = [
        Vec::with_capacity(window_len),
        Vec::with_capacity(window_len),
    ];
    let mut pending: Option<Pending> = None;
    let mut s0 = 0;
    let mut current = 0;
    while s0 < times.len() || pending.is_some() {
        let integrate = s0 < times.len();
        let s1 = (s0 + settings.window_samples).min(times.len());
        let w = s1 - s0;
        let t_w = if integrate { times.at(s1 - 1) } else { t_final };
        let chief_failure = if integrate {
            chief.cover(t_w).err()
        } else {
            None
        };
        if chief_failure.is_none() && integrate {
            if let Some(hook) = impulses.as_deref_mut() {
                chief.scan_impulses(hook, &mut burn_times)?;
            }
        }
        if let Some(e) = chief_failure {
            // Deliver the finished window before reporting.
            if let Some(Pending { p0, p1, b }) = pending {
                let window = SampleWindow::new(
                    p0,
                    &window_times[b],
                    &chief_states[b],
                    &buffers[b][..(p1 - p0) * n * 6],
                    block_size,
                    n,
                )
                .with_burns(&window_burns[b]);
                sink.on_window(&window).map_err(PropagationError::Sink)?;
            }
            return Err(e);
        }
        let (buf_now, buf_prev) = now_and_previous(&mut buffers, current);
        let (chief_now, chief_prev) = now_and_previous(&mut chief_states, current);
        let (burns_now, burns_prev) = now_and_previous(&mut window_burns, current);
        let (times_now, times_prev) = now_and_previous(&mut window_times, current);
        if integrate {
            times.fill(s0, s1, times_now);
        }
        let span = WindowSpan {
            times,
            window_times: times_now.as_slice(),
            s0,
            s1,
            t_w,
            t_final,
            burn_times: &burn_times,
            impulses: impulses.as_deref().map(|h| h as &dyn ImpulseHook),
        };
        let eph_ref = chief.ephemeris();
        let blocks_ref = &mut blocks;
        let sink_ref = &mut *sink;
        let (_, sink_result) = rayon::join(
            || {
                if !integrate {
                    return;
                }
                let buf = &mut buf_now[..w * n * 6];
                blocks_ref
                    .par_iter_mut()
                    .zip(buf.par_chunks_mut(w * 6 * block_size))
                    .for_each(|(run, out)| integrate_block(run, out, eph_ref, &span));
            },
            || match pending {
                Some(Pending { p0, p1, .. }) => {
                    let window = SampleWindow::new(
                        p0,
                        times_prev,
                        chief_prev,
                        &buf_prev[..(p1 - p0) * n * 6],
                        block_size,
                        n,
                    )
                    .with_burns(burns_prev);
                    sink_ref.on_window(&window)
                }
                None => Ok(()),
            },
        );
        sink_result.map_err(PropagationError::Sink)?;
        if !integrate {
            break;
        }
        if let Some(f) = blocks.iter_mut().find_map(|r| r.failure.take()) {
            return Err(f.into());
        }
        burns_now.clear();
        for r in &mut blocks {
            burns_now.append(&mut r.burns);
        }
        burns_now.sort_by(|a, b| a.t_s.total_cmp(&b.t_s).then(a.deputy.cmp(&b.deputy)));
        chief_now.clear();
        for &t in times_now.iter() {
            chief_now.push(
                chief
                    .ephemeris()
                    .state_at(t)
                    .map_err(|e| Failure::of_dynamics(e, t, super::failure::Body::Chief))?,
            );
        }
        pending = Some(Pending {
            p0: s0,
            p1: s1,
            b: current,
        });
        // Keep the chief back to the earliest step any block may still need for dense output.
        let oldest = blocks
            .iter()
            .map(BlockRun::oldest_needed_s)
            .fold(f64::INFINITY, f64::min);
        chief.drop_before(oldest);
        s0 = s1;
        current = 1 - current;
    }

    let mut report = PropagationReport {
        chief: chief.stats(),
        deputies: Stats::default(),
        blocks: blocks.len(),
    };
    for r in &blocks {
        report.deputies += r.stats();
    }
    Ok(report)
}
