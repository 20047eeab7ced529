//! CZML documents for Cesium: the chief and every deputy as point entities with sampled ECI
//! positions (`referenceFrame` INERTIAL, Lagrange interpolation), a clock over the run, and each
//! collided deputy turning from cyan to red at its first collision. What `swarm-cli run --czml`
//! and `propagate --czml` write and what Python's `swarmrs.export.write_czml` writes, in one
//! place.
//!
//! Positions are metres in the frame of docs/MODELS.md ("Trajectories in ECI"), read by Cesium
//! as its inertial frame (ICRF): the approximations of that frame (no precession or nutation
//! since J2000) apply. Times are UTC with `Z`; samples are seconds after the epoch.

use crate::files::PendingFile;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use swarm_core::dynamics::ChiefDynamics;
use swarm_core::epoch::RunEpoch;
use swarm_core::plan::SharedPlan;
use swarm_core::propagation::{
    FrameConversion, SampleSink, SampleStride, SampleWindow, SinkError, TrajectoryFrame,
};

/// The file `run --czml` and `propagate --czml` write.
pub const CZML_FILE: &str = "swarm.czml";

/// Colours [r, g, b, a]: the chief, a deputy, a deputy after its first collision.
const CHIEF_RGBA: [u8; 4] = [255, 215, 0, 255];
const DEPUTY_RGBA: [u8; 4] = [0, 200, 255, 255];
const COLLIDED_RGBA: [u8; 4] = [255, 40, 40, 255];

/// Bytes one kept sample of one spacecraft takes in memory while a CZML document is built.
pub const BYTES_PER_POSITION: u64 = 24;

/// The positions a CZML document shows, sample by sample: the chief's and every deputy's, ECI
/// [m].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CzmlPositions {
    /// Sample times after the epoch [s], increasing.
    pub t_s: Vec<f64>,
    /// The chief at each sample [m].
    pub chief_m: Vec<[f64; 3]>,
    /// The deputies, `[sample][deputy]` [m].
    pub deputies_m: Vec<[f64; 3]>,
    /// Deputies.
    pub n_deputies: usize,
}

fn rgba(w: &mut impl Write, c: [u8; 4]) -> io::Result<()> {
    write!(w, "[{},{},{},{}]", c[0], c[1], c[2], c[3])
}

fn cartesian(w: &mut impl Write, t_s: &[f64], at: impl Fn(usize) -> [f64; 3]) -> io::Result<()> {
    w.write_all(b"[")?;
    for (k, t) in t_s.iter().enumerate() {
        let p = at(k);
        if k > 0 {
            w.write_all(b",")?;
        }
        write!(w, "{t},{},{},{}", p[0], p[1], p[2])?;
    }
    w.write_all(b"]")
}

/// Writes the document of `positions` after `epoch` to `w`; `first_collision_s[j]` (finite:
/// a collision; absent or infinite: none) recolours deputy `j` from then on.
///
/// # Errors
/// The I/O error.
pub fn write_document(
    w: &mut impl Write,
    name: &str,
    epoch: &RunEpoch,
    positions: &CzmlPositions,
    first_collision_s: Option<&[f64]>,
) -> io::Result<()> {
    let p = positions;
    let (t0, t1) = (
        p.t_s.first().copied().unwrap_or(0.0),
        p.t_s.last().copied().unwrap_or(0.0),
    );
    let (start, stop) = (epoch.iso_utc(t0), epoch.iso_utc(t1));
    let span = format!("{start}/{stop}");
    let name = serde_json::to_string(name).unwrap_or_else(|_| "\"swarm\"".into());
    writeln!(
        w,
        "[{{\"id\":\"document\",\"name\":{name},\"version\":\"1.0\",\"clock\":{{\
         \"interval\":\"{span}\",\"currentTime\":\"{start}\",\"multiplier\":60,\
         \"range\":\"LOOP_STOP\",\"step\":\"SYSTEM_CLOCK_MULTIPLIER\"}}}},"
    )?;
    let position_head = |w: &mut dyn Write| {
        write!(
            w,
            "\"position\":{{\"epoch\":\"{}\",\"referenceFrame\":\"INERTIAL\",\
             \"interpolationAlgorithm\":\"LAGRANGE\",\"interpolationDegree\":5,\"cartesian\":",
            epoch.iso_utc(0.0)
        )
    };
    write!(
        w,
        "{{\"id\":\"chief\",\"name\":\"CHIEF\",\"availability\":\"{span}\","
    )?;
    position_head(w)?;
    cartesian(w, &p.t_s, |k| p.chief_m[k])?;
    write!(w, "}},\"point\":{{\"pixelSize\":8,\"color\":{{\"rgba\":")?;
    rgba(w, CHIEF_RGBA)?;
    write!(w, "}}}}}}")?;
    let n = p.n_deputies;
    for j in 0..n {
        write!(
            w,
            ",\n{{\"id\":\"deputy_{j}\",\"name\":\"DEPUTY_{j}\",\"availability\":\"{span}\","
        )?;
        position_head(w)?;
        cartesian(w, &p.t_s, |k| p.deputies_m[k * n + j])?;
        write!(w, "}},\"point\":{{\"pixelSize\":4,\"color\":")?;
        match first_collision_s.map(|f| f[j]).filter(|t| t.is_finite()) {
            Some(t) if t > t0 => {
                let at = epoch.iso_utc(t.min(t1));
                write!(w, "[{{\"interval\":\"{start}/{at}\",\"rgba\":")?;
                rgba(w, DEPUTY_RGBA)?;
                write!(w, "}},{{\"interval\":\"{at}/{stop}\",\"rgba\":")?;
                rgba(w, COLLIDED_RGBA)?;
                write!(w, "}}]")?;
            }
            Some(_) => {
                write!(w, "{{\"rgba\":")?;
                rgba(w, COLLIDED_RGBA)?;
                write!(w, "}}")?;
            }
            None => {
                write!(w, "{{\"rgba\":")?;
                rgba(w, DEPUTY_RGBA)?;
                write!(w, "}}")?;
            }
        }
        write!(w, "}}}}")?;
    }
    writeln!(w, "\n]")
}

/// Writes the document of `positions` to `path` (through `path.partial`).
///
/// # Errors
/// Positions that do not match their times, non-finite or unordered values (a message naming
/// the argument), or the I/O error.
pub fn write_file(
    path: &Path,
    epoch: &RunEpoch,
    positions: &CzmlPositions,
    first_collision_s: Option<&[f64]>,
) -> Result<PathBuf, crate::oem::ExportError> {
    use crate::oem::ExportError::Input;
    let p = positions;
    let bad = |key: &str, why: String| Input(key.to_string(), why);
    if p.t_s.is_empty()
        || p.chief_m.len() != p.t_s.len()
        || p.deputies_m.len() != p.t_s.len() * p.n_deputies
    {
        return Err(bad(
            "states",
            "give one chief state and one state per deputy at each time, at least one time".into(),
        ));
    }
    if let Some(k) =
        (0..p.t_s.len()).find(|&k| !p.t_s[k].is_finite() || (k > 0 && p.t_s[k] <= p.t_s[k - 1]))
    {
        return Err(bad(
            "t_s",
            format!(
                "t_s[{k}] = {} is not finite and after the time before it",
                p.t_s[k]
            ),
        ));
    }
    let finite = |v: &[[f64; 3]]| v.iter().all(|x| x.iter().all(|c| c.is_finite()));
    if !finite(&p.chief_m) || !finite(&p.deputies_m) {
        return Err(bad("states", "contains NaN or infinite values".into()));
    }
    if let Some(f) = first_collision_s {
        if f.len() != p.n_deputies || f.iter().any(|t| t.is_nan()) {
            return Err(bad(
                "first_collision_s",
                format!(
                    "give one time (or inf) per deputy: {} deputies",
                    p.n_deputies
                ),
            ));
        }
    }
    let mut f = crate::oem::pending_at(path)?;
    write_document(f.w(), "swarmrs", epoch, p, first_collision_s)?;
    Ok(f.finish()?)
}

/// Collects the ECI positions of every kept sample while a run goes on; the document is
/// written at the end, when the first collisions are known.
pub struct CzmlSink {
    positions: CzmlPositions,
    stride: SampleStride,
    frame: FrameConversion,
}

impl CzmlSink {
    /// A sink for `n_deputies` over the samples of `stride`, ECI through `chief_dynamics`; the
    /// memory of [`CzmlSink::memory_bytes`] is reserved now.
    pub fn new(n_deputies: usize, stride: SampleStride, chief_dynamics: ChiefDynamics) -> Self {
        let kept = stride.kept();
        CzmlSink {
            positions: CzmlPositions {
                t_s: Vec::with_capacity(kept),
                chief_m: Vec::with_capacity(kept),
                deputies_m: Vec::with_capacity(kept.saturating_mul(n_deputies)),
                n_deputies,
            },
            stride,
            frame: FrameConversion::new(TrajectoryFrame::Eci, chief_dynamics),
        }
    }

    /// The sink of a run of `n_deputies` under `shared` if `asked`.
    pub fn for_plan(asked: bool, n_deputies: usize, shared: &SharedPlan) -> Option<Self> {
        asked.then(|| {
            CzmlSink::new(
                n_deputies,
                shared.trajectory_stride(),
                shared.chief_dynamics,
            )
        })
    }

    /// The memory the positions of `kept` samples of `n_deputies` take [bytes].
    pub fn memory_bytes(kept: usize, n_deputies: usize) -> u64 {
        (kept as u64)
            .saturating_mul(n_deputies as u64 + 1)
            .saturating_mul(BYTES_PER_POSITION)
    }

    /// Writes `dir/swarm.czml`.
    ///
    /// # Errors
    /// The I/O error.
    pub fn finish(
        self,
        dir: &Path,
        epoch: &RunEpoch,
        first_collision_s: Option<&[f64]>,
    ) -> io::Result<PathBuf> {
        let mut f = PendingFile::create(dir, CZML_FILE)?;
        write_document(f.w(), "swarmrs", epoch, &self.positions, first_collision_s)?;
        f.finish()
    }
}

fn xyz(s: [f64; 6]) -> [f64; 3] {
    [s[0], s[1], s[2]]
}

impl SampleSink for CzmlSink {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        for k in 0..w.len() {
            if !self.stride.keeps(w.first_sample + k) {
                continue;
            }
            let frame = self.frame.at(w.t_s[k], &w.chief[k])?;
            let p = &mut self.positions;
            p.t_s.push(w.t_s[k]);
            p.chief_m.push(xyz(frame.chief_row(&w.chief[k])));
            for j in 0..w.n_deputies() {
                p.deputies_m.push(xyz(frame.deputy_row(w.deputy(k, j))));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_document_is_json_with_a_clock_and_a_packet_per_spacecraft() {
        let epoch = RunEpoch::parse("2025-03-01T12:00:00 UTC").unwrap();
        let p = CzmlPositions {
            t_s: vec![0.0, 60.0],
            chief_m: vec![[7e6, 0.0, 0.0], [6.9e6, 4e5, 1.0]],
            deputies_m: vec![
                [7e6, 1.0, 0.0],
                [7e6, 2.0, 0.0],
                [7e6, 3.0, 0.5],
                [7e6, 4.0, 0.0],
            ],
            n_deputies: 2,
        };
        let mut out = Vec::new();
        write_document(&mut out, "s", &epoch, &p, Some(&[30.0, f64::INFINITY])).unwrap();
        let doc: serde_json::Value = serde_json::from_slice(&out).unwrap();
        let packets = doc.as_array().unwrap();
        assert_eq!(packets.len(), 4);
        assert_eq!(
            packets[0]["clock"]["interval"],
            "2025-03-01T12:00:00.000000000Z/2025-03-01T12:01:00.000000000Z"
        );
        assert_eq!(packets[1]["position"]["referenceFrame"], "INERTIAL");
        let c: Vec<f64> = packets[2]["position"]["cartesian"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(c, [0.0, 7e6, 1.0, 0.0, 60.0, 7e6, 3.0, 0.5]);
        let colour = &packets[2]["point"]["color"];
        assert_eq!(
            colour[1]["interval"],
            "2025-03-01T12:00:30.000000000Z/2025-03-01T12:01:00.000000000Z"
        );
        assert_eq!(colour[1]["rgba"][0], 255);
        assert_eq!(packets[3]["point"]["color"]["rgba"][0], 0);
    }
}
