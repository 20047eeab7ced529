//! Computes the smoothed atmosphere's table at compile time (`OUT_DIR/atmosphere_tables.rs`),
//! so that no density call allocates or initialises anything at run time.
//!
//! The law comes from `src/atmosphere/vallado_law.rs`, the same source the crate evaluates
//! outside the table, and is evaluated here with the host's math library: the numbers are
//! those the engine computed at run time before the table moved here, bit for bit. Every value
//! is written with Rust's shortest round-trip formatting, so it reads back exactly.

#![allow(dead_code)]

use std::fmt::Write as _;
use std::sync::LazyLock;

/// The functions `vallado_law.rs` calls, from the host (the engine's numbers).
mod m {
    pub fn exp(x: f64) -> f64 {
        x.exp()
    }
    pub fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    pub fn erfc(x: f64) -> f64 {
        libm::erfc(x)
    }
}

include!("src/atmosphere/vallado_law.rs");

static LN_DENSITY: LazyLock<[f64; 28]> = LazyLock::new(|| NOMINAL_DENSITY_KG_M3.map(f64::ln));

fn array(out: &mut String, doc: &str, name: &str, values: &[f64]) {
    let _ = writeln!(out, "/// {doc}");
    let _ = writeln!(out, "pub(crate) static {name}: [f64; {}] = [", values.len());
    for v in values {
        let _ = writeln!(out, "    {v:?},");
    }
    let _ = writeln!(out, "];");
}

fn main() {
    println!("cargo::rerun-if-changed=src/atmosphere/vallado_law.rs");
    println!("cargo::rerun-if-changed=build.rs");
    let n = (SMOOTH_TABLE_TOP_KM / SMOOTH_TABLE_STEP_KM).round() as usize + 1;
    let nodes: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let h = i as f64 * SMOOTH_TABLE_STEP_KM;
            let (ln_rho, slope_per_km) = smooth_log_density(h, band(h));
            let rho = m::exp(ln_rho);
            [rho, rho * slope_per_km * SMOOTH_TABLE_STEP_KM]
        })
        .collect();
    let mut out = String::new();
    array(
        &mut out,
        "ln of Vallado's nominal densities [ln(kg/m^3)].",
        "LN_DENSITY",
        &*LN_DENSITY,
    );
    let _ = writeln!(
        out,
        "/// The smooth model's density at the ends of each 0.1 km interval from 0 to 1100 km, \
         with its change per node step: `[rho_i, rho'_i h, rho_i+1, rho'_i+1 h]` [kg/m^3] \
         (one load per interval)."
    );
    let _ = writeln!(
        out,
        "pub(crate) static SMOOTH_RHO: [[f64; 4]; {}] = [",
        n - 1
    );
    for w in nodes.windows(2) {
        let ([v0, m0], [v1, m1]) = (w[0], w[1]);
        let _ = writeln!(out, "    [{v0:?}, {m0:?}, {v1:?}, {m1:?}],");
    }
    let _ = writeln!(out, "];");
    let dir = std::env::var_os("OUT_DIR").map(std::path::PathBuf::from);
    let Some(dir) = dir else {
        println!("cargo::error=OUT_DIR is not set");
        return;
    };
    if let Err(e) = std::fs::write(dir.join("atmosphere_tables.rs"), out) {
        println!("cargo::error=cannot write the atmosphere table: {e}");
    }
}
