//! The averaging filter of Vadali et al. (their ref. [34], Eq. 62): the relative state fed back
//! to the LQR with the short-periodic J2 oscillations removed.
//!
//! From the ECI states of the chief and a deputy:
//! 1. both are converted to osculating elements and then to mean elements (the exact inverse of
//!    the first-order Brouwer-Lyddane map, [`crate::formation::osculating_to_mean`]);
//! 2. the mean relative state is the deputy's mean Keplerian state in the chief's mean Keplerian
//!    LVLH frame ([`crate::formation::averaging::mean_relative_state`]);
//! 3. the averaged relative state adds the orbit average of the short-periodic part,
//!    `1/(2 pi) int f_sp dM` (Eq. 62), recomputed from the current mean elements every
//!    `refresh` (it changes on the time scale of the node and perigee drift).
//!
//! The reference's radial offset must match the filter: the averaged state is centred on
//! `x_bias` (Eqs. 63-64), not on the mean `da` (Eq. 31); see [`ReferenceBias`].
//!
//! The correction `<f_sp>` matters for the velocity too: two mean Keplerian orbits whose
//! semi-major axes differ by the rate-matching `da` of Eq. 31 (~3 m) drift apart at
//! `-3/2 n0 da ~ 5 mm/s` as Keplerian orbits, while their J2 motion does not drift; the average
//! of the short-periodic part removes that spurious along-track rate. (Feeding back `f(mean)`
//! alone, tried during development, settled 18 m off the reference and cost 34 % more over 30
//! orbits; docs/FORMATION.md.)

use crate::formation::averaging::{radial_bias_eq64_m, ChiefAverageNodes, AVERAGE_NODES};
use crate::formation::brouwer::{MEAN_MAX_ITERATIONS, MEAN_TOLERANCE};
use crate::formation::elements::wrap_pi;
use crate::formation::pco::{rate_matching_da_eq31_m, LvlhFrame};
use crate::formation::{
    osculating_to_mean, osculating_to_mean_from, ElementsError, J2Model, OrbitElements, PcoDesign,
};
use crate::frames::CartesianState;
use serde::{Deserialize, Serialize};

/// What the feedback sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterKind {
    /// The averaged relative state, `f(mean) + <f_sp>` (Eq. 62): the paper's filter.
    #[default]
    Averaged,
    /// No filter: the osculating (true) relative state, short-periodic terms included.
    Osculating,
}

impl FilterKind {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            FilterKind::Averaged => "averaged",
            FilterKind::Osculating => "osculating",
        }
    }
}

/// The radial offset of the reference motion (Eqs. 50 and 61).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceBias {
    /// `x_bias` of Eq. 64, the orbit average of the radial separation: consistent with the
    /// averaged (and the osculating) state. The paper's choice.
    #[default]
    Eq64,
    /// The mean `da` of Eq. 31, as Eq. 50 prints it: inconsistent with the averaged state by the
    /// `9/4 J2 (R_e/a0)^2 a0 sin 2i0 di` of Eq. 63 (~1.9 m), kept to show its cost.
    Eq31,
}

impl ReferenceBias {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            ReferenceBias::Eq64 => "eq64",
            ReferenceBias::Eq31 => "eq31",
        }
    }

    /// The offset as `(constant, coefficient of cos alpha)` [m] for a deputy of design `design`
    /// with the mean `da_m` of Eq. 31 (the `di` part of both is proportional to
    /// `cos alpha0`; the eccentricity part of Eq. 31, zero for a circular chief, is constant).
    pub fn offset_parts_m(
        self,
        chief_mean: &OrbitElements,
        design: &PcoDesign,
        da_m: f64,
        model: &J2Model,
    ) -> (f64, f64) {
        match self {
            ReferenceBias::Eq31 => {
                let per_cos =
                    rate_matching_da_eq31_m(chief_mean, 0.0, design.rho_m / chief_mean.a_m, model);
                (da_m - per_cos * design.alpha0_rad.cos(), per_cos)
            }
            ReferenceBias::Eq64 => (
                0.0,
                radial_bias_eq64_m(chief_mean, design.rho_m, 0.0, model),
            ),
        }
    }
}

/// The filter: the chief's part of the current update, shared by every deputy, and the chief's
/// quadrature nodes of the short-periodic average.
///
/// One update, for the chief and every deputy:
/// 1. [`AveragingFilter::mean_state`] for each spacecraft (independent: in parallel; each
///    spacecraft keeps its [`MeanHistory`]);
/// 2. [`AveragingFilter::update_chief`] with the chief's result;
/// 3. on refresh, [`AveragingFilter::deputy_average`] for each deputy (in parallel; each
///    deputy keeps its own average between refreshes);
/// 4. [`AveragingFilter::deputy_relative`] for each deputy.
///
/// Nothing is allocated after the first update.
#[derive(Clone, Debug, PartialEq)]
pub struct AveragingFilter {
    /// Which state is produced.
    pub kind: FilterKind,
    /// The J2 model.
    pub model: J2Model,
    /// Quadrature nodes of the average.
    pub nodes: usize,
    chief: Option<ChiefEstimate>,
    average_nodes: ChiefAverageNodes,
}

/// A spacecraft's mean elements and the ECI state of those elements taken as Keplerian
/// elements: the filter's work for one spacecraft, independent of the others.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeanState {
    /// Mean elements (the exact inverse of the Brouwer-Lyddane map).
    pub elements: OrbitElements,
    /// ECI state of the mean elements as Keplerian elements [m, m/s].
    pub eci: CartesianState,
}

/// A spacecraft's last two mean states (nonsingular elements and times), from which the next
/// osculating-to-mean inversion starts: linearly extrapolated, the mean elements are within
/// about `1e-6 (n dt)^2` of the answer (the O(J2^2) residual oscillation of the mean elements
/// over a control step `dt`), against O(J2^2) ~ 1e-6 for the first-order inverse, so the
/// iteration needs 2 forward maps instead of 4.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeanHistory {
    /// `(t [s], [a, i, Omega, q1, q2, lambda])`, oldest first.
    points: [(f64, [f64; 6]); 2],
    /// Points held (0 to 2).
    len: usize,
}

impl MeanHistory {
    /// The starting guess at `t_s` (None with fewer than two points).
    fn guess(&self, t_s: f64) -> Option<OrbitElements> {
        let [(t0, x0), (t1, x1)] = self.points;
        if self.len < 2 || t1 <= t0 {
            return None;
        }
        let s = (t_s - t1) / (t1 - t0);
        let mut x = [0.0; 6];
        for k in 0..6 {
            let d = if matches!(k, 2 | 5) {
                wrap_pi(x1[k] - x0[k])
            } else {
                x1[k] - x0[k]
            };
            x[k] = x1[k] + s * d;
        }
        Some(OrbitElements::from_nonsingular(&x))
    }

    /// Records the mean elements at `t_s`.
    fn push(&mut self, t_s: f64, mean: &OrbitElements) {
        self.points = [self.points[1], (t_s, mean.to_nonsingular())];
        self.len = (self.len + 1).min(2);
    }
}

/// The chief's part of one filter update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChiefEstimate {
    /// The chief's mean state (`None` for [`FilterKind::Osculating`], which does not need it).
    pub mean: Option<MeanState>,
    /// The LVLH frame of the chief's mean state (the frame of the mean relative state).
    pub mean_frame: Option<LvlhFrame>,
    /// The J2 LVLH frame of the chief's true state (the frame of the osculating relative
    /// state).
    pub true_frame: LvlhFrame,
}

impl AveragingFilter {
    /// A filter of kind `kind` with [`AVERAGE_NODES`] quadrature nodes.
    pub fn new(kind: FilterKind, model: J2Model) -> Self {
        AveragingFilter {
            kind,
            model,
            nodes: AVERAGE_NODES,
            chief: None,
            average_nodes: ChiefAverageNodes::default(),
        }
    }

    /// The chief's part of the last update (None before the first).
    pub fn chief(&self) -> Option<&ChiefEstimate> {
        self.chief.as_ref()
    }

    /// The mean state of a spacecraft's ECI state at `t_s` (`None` for the osculating filter),
    /// the inversion starting from the spacecraft's `history` (updated here).
    ///
    /// # Errors
    /// Elements outside the domain of the Brouwer-Lyddane map.
    pub fn mean_state(
        &self,
        eci: &CartesianState,
        t_s: f64,
        history: &mut MeanHistory,
    ) -> Result<Option<MeanState>, ElementsError> {
        if self.kind == FilterKind::Osculating {
            return Ok(None);
        }
        let mu = self.model.mu_m3_s2;
        let osc = OrbitElements::from_eci(eci, mu);
        let warm = history.guess(t_s).and_then(|guess| {
            osculating_to_mean_from(
                &osc,
                &guess,
                &self.model,
                MEAN_TOLERANCE,
                MEAN_MAX_ITERATIONS,
            )
            .ok()
        });
        let elements = match warm {
            Some(m) => m,
            None => osculating_to_mean(&osc, &self.model)?,
        };
        history.push(t_s, &elements);
        Ok(Some(MeanState {
            elements,
            eci: elements.to_eci(mu),
        }))
    }

    /// The chief's part of an update from its true ECI state and its
    /// [`AveragingFilter::mean_state`]; `refresh` recomputes the chief's quadrature nodes of
    /// the short-periodic average (always done at the first call).
    ///
    /// # Errors
    /// Elements outside the domain of the Brouwer-Lyddane map, a degenerate state, or a
    /// missing mean state for the averaged filter.
    pub fn update_chief(
        &mut self,
        chief: &CartesianState,
        mean: Option<MeanState>,
        refresh: bool,
    ) -> Result<&ChiefEstimate, ElementsError> {
        let model = &self.model;
        let true_frame = LvlhFrame::j2(chief, model).map_err(|_| ElementsError::DegenerateState)?;
        let estimate = match self.kind {
            FilterKind::Osculating => ChiefEstimate {
                mean: None,
                mean_frame: None,
                true_frame,
            },
            FilterKind::Averaged => {
                let mean = mean.ok_or(ElementsError::DegenerateState)?;
                if refresh || self.average_nodes.is_empty() {
                    self.average_nodes
                        .refresh(&mean.elements, model, self.nodes)?;
                }
                ChiefEstimate {
                    mean: Some(mean),
                    mean_frame: Some(LvlhFrame::keplerian(&mean.eci)),
                    true_frame,
                }
            }
        };
        Ok(self.chief.insert(estimate))
    }

    /// A deputy's orbit average of the short-periodic part of its relative state,
    /// `<f_sp>` of Eq. 62, at its mean state (zero for the osculating filter), after
    /// [`AveragingFilter::update_chief`] [m, m/s].
    ///
    /// # Errors
    /// Elements outside the domain of the Brouwer-Lyddane map.
    pub fn deputy_average(&self, mean: Option<&MeanState>) -> Result<[f64; 6], ElementsError> {
        match mean {
            Some(m) if self.kind == FilterKind::Averaged => {
                self.average_nodes.deputy_average(&m.elements, &self.model)
            }
            _ => Ok([0.0; 6]),
        }
    }

    /// The filtered relative state `[x, y, z, x', y', z']` [m, m/s] of a deputy, after
    /// [`AveragingFilter::update_chief`] for the same time: `f(mean) + <f_sp>` (Eq. 62) from
    /// its mean state and its `average`, or the true LVLH state of `deputy` for the
    /// osculating filter.
    ///
    /// # Errors
    /// No chief update yet, or a missing mean state for the averaged filter.
    pub fn deputy_relative(
        &self,
        deputy: &CartesianState,
        mean: Option<&MeanState>,
        average: &[f64; 6],
    ) -> Result<[f64; 6], ElementsError> {
        let chief = self.chief.as_ref().ok_or(ElementsError::DegenerateState)?;
        let Some(frame) = chief.mean_frame else {
            return Ok(chief.true_frame.relative(deputy));
        };
        let mean = mean.ok_or(ElementsError::DegenerateState)?;
        let mut rel = frame.relative(&mean.eci);
        for k in 0..6 {
            rel[k] += average[k];
        }
        Ok(rel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formation::averaging::short_period_average;
    use crate::formation::pco::{pco_formation, RateMatching};
    use crate::formation::{mean_to_osculating, PcoDesign};

    /// The averaged state of a PCO deputy at t = 0 is its mean Keplerian relative state plus
    /// the quadrature average of Eq. 62, and the osculating filter returns the true LVLH state.
    #[test]
    fn filter_is_mean_state_plus_average() {
        // Round-off of metre-level states through two element conversions.
        const SAME_M: f64 = 1e-6;
        let model = J2Model::EARTH;
        let chief = OrbitElements::circular(7.1e6, 49.11f64.to_radians());
        let designs = [0.0f64, 1.0].map(|a| PcoDesign {
            rho_m: 1000.0,
            alpha0_rad: a,
        });
        let f = pco_formation(&chief, &designs, &model, RateMatching::Eq31).unwrap();
        let mut filter = AveragingFilter::new(FilterKind::Averaged, model);
        let chief_mean = filter
            .mean_state(&f.chief.eci, 0.0, &mut MeanHistory::default())
            .unwrap();
        filter
            .update_chief(&f.chief.eci, chief_mean, false)
            .unwrap();
        let mu = model.mu_m3_s2;
        let cm = osculating_to_mean(&OrbitElements::from_eci(&f.chief.eci, mu), &model).unwrap();
        assert_eq!(chief_mean.map(|m| m.elements), Some(cm));
        for d in &f.deputies {
            let mean = filter
                .mean_state(&d.eci, 0.0, &mut MeanHistory::default())
                .unwrap();
            let average = filter.deputy_average(mean.as_ref()).unwrap();
            let got = filter
                .deputy_relative(&d.eci, mean.as_ref(), &average)
                .unwrap();
            let dm = osculating_to_mean(&OrbitElements::from_eci(&d.eci, mu), &model).unwrap();
            let avg = short_period_average(&cm, &dm, &model, AVERAGE_NODES).unwrap();
            let want = crate::formation::averaging::mean_relative_state(&cm, &dm, &model);
            for k in 0..6 {
                assert!((got[k] - want[k] - avg[k]).abs() < SAME_M, "{k}");
            }
            assert_eq!(average, avg);
        }
        let mut osc = AveragingFilter::new(FilterKind::Osculating, model);
        assert_eq!(
            osc.mean_state(&f.chief.eci, 0.0, &mut MeanHistory::default())
                .unwrap(),
            None
        );
        osc.update_chief(&f.chief.eci, None, true).unwrap();
        for (d, want) in f.deputies.iter().zip(&f.lvlh) {
            let got = osc.deputy_relative(&d.eci, None, &[0.0; 6]).unwrap();
            for k in 0..6 {
                assert!((got[k] - want[k]).abs() < SAME_M, "{k}");
            }
        }
        // The chief's osculating state is the Brouwer image of its mean elements.
        let back = mean_to_osculating(&cm, &model).unwrap();
        assert!((back.a_m - OrbitElements::from_eci(&f.chief.eci, mu).a_m).abs() < SAME_M);
    }
}
