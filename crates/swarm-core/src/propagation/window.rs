//! The samples of one output window and the sinks that consume them.

use super::failure::SinkError;
use super::impulse::Burn;
use crate::samples::Samples;
use std::ops::Deref;

/// The samples of one output window: the deputies' states ([`Samples`], which the window
/// dereferences to), the chief's hybrid elements at the same times, and the burns of the
/// window.
#[derive(Debug)]
pub struct SampleWindow<'a> {
    samples: Samples<'a>,
    /// Chief hybrid elements at each sample.
    pub chief: &'a [[f64; 6]],
    burns: &'a [Burn],
}

impl<'a> SampleWindow<'a> {
    /// A window over `states`, laid out block by block (`block_size` deputies per block), each
    /// block as `[sample][deputy][6]` ([`Samples::new`]), with the chief at each sample.
    pub fn new(
        first_sample: usize,
        t_s: &'a [f64],
        chief: &'a [[f64; 6]],
        states: &'a [f64],
        block_size: usize,
        n_deputies: usize,
    ) -> Self {
        SampleWindow {
            samples: Samples::new(first_sample, t_s, states, block_size, n_deputies),
            chief,
            burns: &[],
        }
    }

    /// The same window with the burns that happened during it (after the previous window's last
    /// sample, up to and including this window's last sample time).
    pub fn with_burns(self, burns: &'a [Burn]) -> Self {
        SampleWindow { burns, ..self }
    }

    /// The burns of this window, by time then deputy. A sample at the time of a burn holds the
    /// state before the burn.
    pub fn burns(&self) -> &'a [Burn] {
        self.burns
    }

    /// The deputies' states.
    pub fn samples(&self) -> &Samples<'a> {
        &self.samples
    }
}

impl<'a> Deref for SampleWindow<'a> {
    type Target = Samples<'a>;
    fn deref(&self) -> &Samples<'a> {
        &self.samples
    }
}

/// A consumer of sample windows, called in time order (from a worker thread, while the next
/// window is being integrated: hence `Send`).
pub trait SampleSink: Send {
    /// Receives one window.
    ///
    /// # Errors
    /// Whatever the sink fails with; the propagation stops.
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError>;
}
