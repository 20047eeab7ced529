//! What the machine lets a run take, compared with the core's estimate of what the run needs
//! ([`swarm_core::plan::MemoryEstimate`]) before anything runs: a run that cannot fit is
//! refused with the key that makes it large, instead of aborting part-way when an allocation
//! fails (issue 16).

use swarm_core::plan::MemoryEstimate;
use swarm_core::scenario::ScenarioError;

/// Address space a process reserves beyond its resident memory (thread stacks, the
/// allocator's per-thread arenas), kept free under an address-space limit (`ulimit -v`).
pub const ADDRESS_SPACE_SLACK_BYTES: u64 = 512 << 20;

/// The most memory a run may take, and where that figure comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MemoryLimit {
    /// The limit [bytes].
    pub bytes: u64,
    /// Where it comes from, for the error message (`--max-memory`, `MemAvailable`, ...).
    pub source: String,
}

impl MemoryLimit {
    /// A limit the user gave (`--max-memory`, `max_memory=`).
    pub fn given(bytes: u64, source: &str) -> Self {
        MemoryLimit {
            bytes,
            source: source.to_string(),
        }
    }

    /// What this process may still allocate: the smallest of the memory the kernel reports
    /// available, the room left under the cgroup's `memory.max`, and the room left under the
    /// address-space and data limits (less [`ADDRESS_SPACE_SLACK_BYTES`]). `None` where none of
    /// these can be read (not Linux).
    pub fn of_machine() -> Option<Self> {
        let mut candidates: Vec<(u64, &str)> = Vec::new();
        let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
        if let Some(kb) = field_kb(&meminfo, "MemAvailable:") {
            candidates.push((kb * 1024, "memory available (MemAvailable, /proc/meminfo)"));
        }
        if let Some(room) = cgroup_room_bytes() {
            candidates.push((room, "memory left under the cgroup's memory.max"));
        }
        let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
        let vm_size = field_kb(&status, "VmSize:").map_or(0, |kb| kb * 1024);
        let vm_data = field_kb(&status, "VmData:").map_or(0, |kb| kb * 1024);
        for (resource, used, source) in [
            (
                Rlimit::AddressSpace,
                vm_size,
                "address space left under the process limit (ulimit -v)",
            ),
            (
                Rlimit::Data,
                vm_data,
                "data segment left under the process limit (ulimit -d)",
            ),
        ] {
            if let Some(limit) = rlimit_bytes(resource) {
                let room = limit
                    .saturating_sub(used)
                    .saturating_sub(ADDRESS_SPACE_SLACK_BYTES);
                candidates.push((room, source));
            }
        }
        candidates
            .into_iter()
            .min_by_key(|(bytes, _)| *bytes)
            .map(|(bytes, source)| MemoryLimit {
                bytes,
                source: source.to_string(),
            })
    }
}

/// Address space one engine thread reserves [bytes]: its stack (`RUST_MIN_STACK` when set, as
/// the standard library reads it, else its 2 MiB default) and one guard page.
pub fn thread_stack_bytes() -> u64 {
    let stack = std::env::var("RUST_MIN_STACK")
        .ok()
        .and_then(|v| v.trim().parse::<u64>().ok())
        .unwrap_or(2 << 20);
    stack.saturating_add(4096)
}

/// The number of threads the engine's pool starts, as rayon resolves it: `RAYON_NUM_THREADS`
/// when it is a positive integer, else one per core.
pub fn engine_threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// What the engine's threads were asked to be, for messages: `RAYON_NUM_THREADS = 8` or `one
/// per core`.
pub fn threads_asked() -> String {
    std::env::var("RAYON_NUM_THREADS").map_or_else(
        |_| "one per core".into(),
        |v| format!("RAYON_NUM_THREADS = {v}"),
    )
}

/// The message of an engine pool the system would not start (`error`, e.g. rayon's), naming
/// the threads asked for and what to change.
pub fn threads_not_started(error: &dyn std::fmt::Display) -> String {
    format!(
        "cannot start the engine's threads ({}): {error}; lower RAYON_NUM_THREADS or raise the \
         process or memory limit",
        threads_asked()
    )
}

/// Refuses, before any thread starts, an engine pool whose thread stacks alone
/// ([`engine_threads`] x [`thread_stack_bytes`]) do not fit in the address space left under
/// the process limit (`ulimit -v`). Starting them would fail part-way, and a thread that does
/// start can then find no memory for its own bookkeeping, which the C library answers by
/// aborting the process, not with an error. A pool that fits here can still fail to start
/// (a process-count limit); the caller reports that separately.
///
/// # Errors
/// The message, naming the thread count, the room needed and the room left.
pub fn check_thread_room() -> Result<(), String> {
    let Some(limit) = rlimit_bytes(Rlimit::AddressSpace) else {
        return Ok(());
    };
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let used = field_kb(&status, "VmSize:").map_or(0, |kb| kb * 1024);
    let room = limit.saturating_sub(used);
    let threads = engine_threads();
    let need = (threads as u64).saturating_mul(thread_stack_bytes());
    if need <= room {
        return Ok(());
    }
    Err(format!(
        "cannot start the engine's threads ({}): {threads} thread stacks need about {} of \
         address space, more than the {} left under the process limit (ulimit -v); lower \
         RAYON_NUM_THREADS or raise the limit",
        threads_asked(),
        show_bytes(need),
        show_bytes(room)
    ))
}

/// The value of a `Name:   123 kB` line of a /proc file [kB].
fn field_kb(text: &str, name: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(name))?;
    line[name.len()..].split_whitespace().next()?.parse().ok()
}

/// The process limits on memory.
#[derive(Clone, Copy)]
enum Rlimit {
    /// `RLIMIT_AS` (`ulimit -v`).
    AddressSpace,
    /// `RLIMIT_DATA` (`ulimit -d`).
    Data,
}

/// The soft limit of `which` [bytes] from /proc/self/limits, `None` when unlimited or
/// unreadable.
fn rlimit_bytes(which: Rlimit) -> Option<u64> {
    let name = match which {
        Rlimit::AddressSpace => "Max address space",
        Rlimit::Data => "Max data size",
    };
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = limits.lines().find(|l| l.starts_with(name))?;
    line[name.len()..].split_whitespace().next()?.parse().ok()
}

/// The room left under this process's cgroup v2 `memory.max` [bytes], `None` without a limit.
fn cgroup_room_bytes() -> Option<u64> {
    let cgroup = std::fs::read_to_string("/proc/self/cgroup").ok()?;
    let path = cgroup.lines().find_map(|l| l.strip_prefix("0::"))?.trim();
    let dir = std::path::Path::new("/sys/fs/cgroup").join(path.trim_start_matches('/'));
    let max: u64 = std::fs::read_to_string(dir.join("memory.max"))
        .ok()?
        .trim()
        .parse()
        .ok()?;
    let current: u64 = std::fs::read_to_string(dir.join("memory.current"))
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(0);
    Some(max.saturating_sub(current))
}

/// Bytes as a reader would write them: `3.1 GB`, `250 MB` (powers of 1000).
pub fn show_bytes(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", b / 1e3)
    }
}

/// A size as given on a command line or in Python: bytes, or a number with `K`, `M`, `G` or
/// `T` (powers of 1024, an optional `B` or `iB` after it), e.g. `4G`, `512MiB`, `1.5 GB`.
///
/// # Errors
/// The text, when it is not such a size.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let unit = unit.trim().to_ascii_uppercase();
    let unit = unit.trim_end_matches('B').trim_end_matches('I');
    let scale: f64 = match unit {
        "" => 1.0,
        "K" => 1024.0,
        "M" => 1024.0 * 1024.0,
        "G" => 1024.0 * 1024.0 * 1024.0,
        "T" => 1024.0 * 1024.0 * 1024.0 * 1024.0,
        _ => return Err(format!("{text:?} is not a size (e.g. 4G, 512M, 1000000)")),
    };
    match number.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v * scale < 1.8e19 => Ok((v * scale) as u64),
        _ => Err(format!("{text:?} is not a size (e.g. 4G, 512M, 1000000)")),
    }
}

/// Refuses a run whose `estimate` exceeds `limit`, naming the scenario key that makes it large
/// (`deputies`, the key of the swarm's size and the number of deputies, or `step_key` for a
/// forced chief step), the estimate and the
/// limit; `override_hint` says how to lift the limit (`--max-memory`).
///
/// # Errors
/// The estimate is over the limit.
pub fn check_memory(
    estimate: &MemoryEstimate,
    limit: &MemoryLimit,
    deputies: (&'static str, usize),
    step_key: &'static str,
    override_hint: &str,
) -> Result<(), ScenarioError> {
    let total = estimate.total_bytes();
    if total <= limit.bytes {
        return Ok(());
    }
    let key = estimate.dominant_key(deputies.0, step_key);
    let value = if key == deputies.0 {
        format!("with {} deputies ", deputies.1)
    } else {
        String::new()
    };
    Err(ScenarioError::new(
        key,
        format!(
            "{value}makes the run need about {} of memory (estimate: deputies {}, sample windows {}, \
             chief {}{}{}), more than the {} of {} (allowed: a run that fits; \
             {override_hint} overrides)",
            show_bytes(total),
            show_bytes(estimate.deputies_bytes),
            show_bytes(estimate.windows_bytes),
            show_bytes(estimate.chief_bytes),
            if estimate.curves_bytes > 0 {
                format!(", curves {}", show_bytes(estimate.curves_bytes))
            } else {
                String::new()
            },
            if estimate.kept_samples_bytes > 0 {
                format!(", samples kept {}", show_bytes(estimate.kept_samples_bytes))
            } else {
                String::new()
            },
            show_bytes(limit.bytes),
            limit.source
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_binary_units() {
        assert_eq!(parse_size("1000"), Ok(1000));
        assert_eq!(parse_size("4G"), Ok(4 << 30));
        assert_eq!(parse_size("512MiB"), Ok(512 << 20));
        assert_eq!(parse_size("1.5 GB"), Ok(3 << 29));
        for bad in ["", "G", "-1G", "4X", "1e999", "0"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_machine_limit_is_read_on_linux() {
        let limit = MemoryLimit::of_machine().expect("Linux reports MemAvailable");
        assert!(limit.bytes > 0, "{limit:?}");
    }

    #[test]
    fn an_estimate_over_the_limit_names_the_key_and_both_sizes() {
        let estimate = MemoryEstimate {
            base_bytes: 1,
            deputies_bytes: 3_000_000_000,
            windows_bytes: 1,
            curves_bytes: 1,
            chief_bytes: 1,
            kept_samples_bytes: 0,
        };
        let limit = MemoryLimit::given(2 << 30, "--max-memory");
        let e = check_memory(
            &estimate,
            &limit,
            ("swarm.deputies", 1_000_000),
            "integrator.step_s",
            "--max-memory",
        )
        .unwrap_err();
        assert_eq!(e.key, "swarm.deputies");
        assert!(e.message.starts_with("with 1000000 deputies makes"), "{e}");
        assert!(
            e.message.contains("3.0 GB") && e.message.contains("2.1 GB of --max-memory"),
            "{e}"
        );
        assert!(check_memory(
            &estimate,
            &MemoryLimit::given(4 << 30, "x"),
            ("swarm.deputies", 1_000_000),
            "integrator.step_s",
            "--max-memory"
        )
        .is_ok());
    }
}
