//! Aerodynamic drag: `a_drag = -1/2 C_d (A/m) rho |V_a| V_a` with `V_a` the velocity relative to
//! an atmosphere that co-rotates with the Earth (Morgan et al. Eqs. 55-56, 64).

use crate::atmosphere::Atmosphere;

/// A spacecraft's drag properties.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DragProperties {
    /// Drag coefficient C_d [-].
    pub cd: f64,
    /// Cross-sectional area A [m^2].
    pub area_m2: f64,
    /// Mass m [kg].
    pub mass_kg: f64,
}

impl DragProperties {
    /// The paper's femtosat (Morgan et al., Section V.A): a sphere of A = 0.01 m^2, m = 0.1 kg.
    /// The paper does not state C_d; 2.2, the usual value for a body in free-molecular flow, is
    /// assumed here.
    pub const MORGAN_FEMTOSAT: DragProperties = DragProperties {
        cd: 2.2,
        area_m2: 0.01,
        mass_kg: 0.1,
    };

    /// `1/2 C_d A / m` [m^2/kg]: the paper's `C` (Eq. 55) divided by the density.
    pub fn half_cd_area_over_mass_m2_kg(&self) -> f64 {
        0.5 * self.cd * self.area_m2 / self.mass_kg
    }
}

/// Drag model parameters for one spacecraft: its `1/2 C_d A/m` and the atmosphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    /// `1/2 C_d A / m` [m^2/kg].
    pub half_cd_a_over_m_m2_kg: f64,
    /// Density model.
    pub atmosphere: Atmosphere,
}

impl Drag {
    /// From drag properties and an atmosphere.
    pub fn new(p: &DragProperties, atmosphere: Atmosphere) -> Self {
        Drag {
            half_cd_a_over_m_m2_kg: p.half_cd_area_over_mass_m2_kg(),
            atmosphere,
        }
    }
}
