//! J2-invariant reference orbits and tracking control (Morgan et al., Section V.C, Eqs. 43-44).
