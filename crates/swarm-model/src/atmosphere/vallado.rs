//! Vallado's exponential table and the smoothed law built from it (the source is shared with
//! `build.rs`, which tabulates the smoothed law when the crate is compiled).

use super::table::LN_DENSITY;
use crate::math as m;

include!("vallado_law.rs");
