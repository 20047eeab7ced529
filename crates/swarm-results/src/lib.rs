//! Result folders of swarmrs, shared by `swarm-cli` and the Python bindings so that both write
//! the same files:
//!
//! - [`folder`]: opening an output folder (fresh, `--force`, `--resume`): never two runs mixed;
//! - [`manifest`]: manifest.json, what produced a folder and the status of every output;
//! - [`run_folder`]: the files of one run (what `swarm-cli run` and every sweep point write);
//! - [`point`], [`sweep`], [`table`]: sweeps whose points commit atomically and resume;
//! - [`columnar`]: Parquet outputs;
//! - [`oem`], [`czml`]: CCSDS OEM files of the chief and chosen deputies, a CZML document of
//!   the swarm for Cesium;
//! - [`files`]: files that appear under their name only when complete;
//! - [`limits`]: the memory a run may take, checked against the core's estimate.

pub mod columnar;
pub mod curve_files;
pub mod czml;
pub mod files;
pub mod folder;
pub mod limits;
pub mod manifest;
pub mod oem;
pub mod output_size;
pub mod point;
pub mod run_folder;
pub mod sweep;
pub mod table;
