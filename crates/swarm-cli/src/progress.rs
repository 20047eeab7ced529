//! The progress bar of a long command on a terminal: orbits done, their rate and the time left
//! (`run`, `propagate`, `formation`), or flights done and the time left (`track`). Nothing is drawn with `--quiet` or when standard error
//! is not a terminal (a log file or a pipe gets the final line only).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use swarm_core::propagation::window::{SampleSink, SampleWindow};
use swarm_core::propagation::SinkError;

/// Positions of the bar per orbit (the bar moves by 1/100 orbit).
const STEPS_PER_ORBIT: f64 = 100.0;

/// A bar over `orbits` orbits, or nothing (quiet, or not a terminal).
pub struct OrbitBar {
    bar: Option<ProgressBar>,
    orbits: f64,
}

impl OrbitBar {
    /// A bar for a command of `orbits` orbits; drawn only on a terminal and when not `quiet`.
    pub fn new(quiet: bool, orbits: f64) -> Self {
        let show = !quiet && std::io::stderr().is_terminal() && orbits.is_finite() && orbits > 0.0;
        let bar = show.then(|| {
            let b = ProgressBar::new((orbits * STEPS_PER_ORBIT).round().max(1.0) as u64);
            if let Ok(style) =
                ProgressStyle::with_template("{bar:40} {msg}, {elapsed} elapsed, ~{eta} left")
            {
                b.set_style(style);
            }
            b
        });
        OrbitBar { bar, orbits }
    }

    /// Shows `fraction` (0..1) of the orbits done, with the rate so far.
    pub fn update(&self, fraction: f64) {
        let Some(b) = &self.bar else {
            return;
        };
        let done = (fraction.clamp(0.0, 1.0) * self.orbits).max(0.0);
        b.set_position((done * STEPS_PER_ORBIT).round() as u64);
        let secs = b.elapsed().as_secs_f64();
        let rate = if secs > 0.0 { done / secs } else { 0.0 };
        b.set_message(format!(
            "{done:.1}/{:.1} orbits ({rate:.1} orbits/s)",
            self.orbits
        ));
    }

    /// Removes the bar (before the command's final line).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Drop for OrbitBar {
    fn drop(&mut self) {
        self.finish();
    }
}

/// A bar over `total` flights of `track`, or nothing (quiet, or not a terminal).
pub struct FlightBar {
    bar: Option<ProgressBar>,
}

impl FlightBar {
    /// A bar for `total` flights; drawn only on a terminal and when not `quiet`.
    pub fn new(quiet: bool, total: usize) -> Self {
        let show = !quiet && std::io::stderr().is_terminal() && total > 0;
        let bar = show.then(|| {
            let b = ProgressBar::new(total as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{bar:40} {pos}/{len} flights, {elapsed} elapsed, ~{eta} left",
            ) {
                b.set_style(style);
            }
            b
        });
        FlightBar { bar }
    }

    /// Shows `done` flights flown.
    pub fn update(&self, done: usize) {
        if let Some(b) = &self.bar {
            b.set_position(done as u64);
        }
    }

    /// Removes the bar (before the command's final line).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// A sample sink that shows each window's last time on a bar, then passes the window on; after
/// a stop signal it fails with [`Interrupted`], which stops the propagation.
pub struct ProgressSink<'a, S: SampleSink> {
    /// The sink the windows go to.
    pub inner: &'a mut S,
    /// The bar.
    pub bar: &'a OrbitBar,
    /// The last sample time [s] (the fraction is `t / t_end_s`).
    pub t_end_s: f64,
}

impl<S: SampleSink> SampleSink for ProgressSink<'_, S> {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        self.inner.on_window(w)?;
        if let Some(&t) = w.t_s.last() {
            self.bar.update(t / self.t_end_s);
        }
        if crate::interrupt::requested() {
            return Err(Box::new(Interrupted));
        }
        Ok(())
    }
}

/// The error of a [`ProgressSink`] stopped by a signal.
#[derive(Debug)]
pub struct Interrupted;

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stopped by a signal")
    }
}

impl std::error::Error for Interrupted {}
