//! The force models a scenario chooses between (`dynamics.model`), and what each means for the
//! chief and the deputies.

use super::gravity::Gravity;
use serde::{Deserialize, Serialize};

/// A dynamics model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Model {
    /// HCW equations (linear, circular reference orbit, no J2; Morgan Eq. 4).
    Hcw,
    /// Nonlinear relative motion about a Keplerian chief.
    Kepler,
    /// Nonlinear relative motion with J2 (Xu & Wang; Morgan Eqs. 62-63 without drag).
    #[default]
    J2,
    /// Nonlinear relative motion with J2 and drag (Morgan Eqs. 62-64).
    J2Drag,
}

impl Model {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Model::Hcw => "hcw",
            Model::Kepler => "kepler",
            Model::J2 => "j2",
            Model::J2Drag => "j2_drag",
        }
    }

    /// The gravity field of the chief and the nonlinear deputies.
    pub fn gravity(self) -> Gravity {
        match self {
            Model::Kepler | Model::Hcw => Gravity::Kepler,
            Model::J2 | Model::J2Drag => Gravity::J2,
        }
    }

    /// True if the model has drag.
    pub fn has_drag(self) -> bool {
        self == Model::J2Drag
    }
}
