//! `swarm-cli`: propagate spacecraft swarms from TOML scenario files.
//!
//! Exit codes: 0 success; 1 an integration failure, 3 a re-entry, 4 an output failure, 130
//! cancelled (the files written so far are kept with a `.partial` suffix, the metrics up to the
//! failure in summary.json); 2 bad input (nothing is written); 70 an internal error
//! (`swarm_cli::error::exit_code`).

fn main() {
    std::process::exit(swarm_cli::run_cli(std::env::args_os()));
}
