//! The tables `build.rs` computes when the crate is compiled, from `vallado_law.rs` with the
//! host's math library: ln of Vallado's nominal densities and the smoothed ln(rho) and slope at
//! nodes every 0.1 km (bit-identical to computing them at run time on the host).

include!(concat!(env!("OUT_DIR"), "/atmosphere_tables.rs"));
