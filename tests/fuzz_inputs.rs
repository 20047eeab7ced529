//! Property-based fuzzing of every input path (issue 16, item 1; docs/FUZZING.md).
//!
//! Each property feeds random and mutated inputs to exactly what a command checks before it
//! runs, and nothing after (no propagation, which could take unbounded time):
//! - `run` and `propagate`: `deserialize_toml` then `RunPlan::new` / `PropagatePlan::new`, and
//!   the plan's memory estimate (what `check_fits` reads);
//! - `sweep`: `parse_sweep` (the sweep expander) then `SweepPlan::new`, and the largest point's
//!   memory estimate;
//! - `formation`: `parse_formation_scenario` then `FormationScenario::prepare`;
//! - `track`: `parse_tracking_scenario` then `TrackingScenario::prepare`;
//! - the guidance laws: `burn_velocity`, `DeltaV::between` and `BurnLaw::burn` on random chief
//!   states and deputy positions, the way the Python `burn` calls them, and the re-burn
//!   schedule.
//!
//! The inputs are the shipped `examples/*.toml` with one to three mutations each (a key's value
//! replaced by a hostile one, any schema key set, a line deleted or duplicated, an unknown key
//! inserted, a character inserted, deleted or replaced, the file truncated), some fed to another
//! command's parser, and for the sweep files random `[sweep]` tables.
//!
//! The invariant: `Ok`, with no NaN or infinity in the plan, or an error that names a key (a
//! key of the schema or of the input) or, for a syntax error, the line; never a panic.
//!
//! Case counts: `SWARM_FUZZ_CASES` (default [`DEFAULT_CASES`]) is the total over the
//! properties, shared by [`Property::share`]; `SWARM_FUZZ_SEED` (default [`DEFAULT_SEED`])
//! seeds them, so every run is reproducible. Failures are not persisted (no files are
//! written). Run with `-- --nocapture` to see each property's count, time and outcomes. The
//! long run (docs/FUZZING.md):
//!
//! ```text
//! SWARM_FUZZ_CASES=1000000 SWARM_FUZZ_SEED=1000000 \
//!     cargo test --release -p swarm-tests --test fuzz_inputs -- --nocapture
//! ```

use proptest::prelude::*;
use proptest::strategy::BoxedStrategy;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::collections::BTreeMap;
use std::fmt::Debug;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;
use std::time::Instant;
use swarm_core::atmosphere::Atmosphere;
use swarm_core::constants::MU_EARTH_M3_S2;
use swarm_core::control::scenario::parse_formation_scenario;
use swarm_core::dynamics::{ChiefDynamics, Drag, Gravity, GravityField};
use swarm_core::frames::{elements_to_hybrid, ClassicalElements};
use swarm_core::guidance::{
    burn_velocity, BurnLaw, DeltaV, GuidanceLaw, GuidanceOptions, KeplerianEnergyFrame,
};
use swarm_core::plan::{PropagatePlan, RunPlan, SweepPlan};
use swarm_core::propagation::SampleGrid;
use swarm_core::scenario::{deserialize_toml, parse_sweep, Scenario, ScenarioError};
use swarm_core::tracking::parse_tracking_scenario;
use swarm_model::guidance::reburn::ReburnSchedule;

/// Inputs over all properties when `SWARM_FUZZ_CASES` is not set: the bounded run, about 30 s
/// in release mode on two idle cores (docs/FUZZING.md).
const DEFAULT_CASES: u64 = 100_000;

/// The seed when `SWARM_FUZZ_SEED` is not set (property `k` uses seed + k).
const DEFAULT_SEED: u64 = 16;

// ---------------------------------------------------------------------------------------------
// The inputs: the shipped examples.

/// The command an input is meant for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Command {
    Run,
    Propagate,
    Sweep,
    Formation,
    Track,
}

impl Command {
    /// The top-level tables of the command's schema (an error may name one the input lacks).
    fn tables(self) -> &'static [&'static str] {
        match self {
            Command::Run | Command::Propagate | Command::Sweep => &[
                "chief",
                "dynamics",
                "integrator",
                "output",
                "drag",
                "deputy",
                "swarm",
                "guidance",
                "metrics",
                "maneuvers",
                "sweep",
            ],
            Command::Formation => &["chief", "formation", "control", "integrator", "output"],
            Command::Track => &[
                "chief",
                "dynamics",
                "integrator",
                "drag",
                "reference",
                "controller",
                "errors",
                "cases",
                "output",
            ],
        }
    }

    /// The keys of the command's schema, as `table.key` (`deputy` is the first `[[deputy]]`).
    fn keys(self) -> &'static [&'static str] {
        match self {
            Command::Run | Command::Propagate | Command::Sweep => RUN_KEYS,
            Command::Formation => FORMATION_KEYS,
            Command::Track => TRACK_KEYS,
        }
    }
}

struct Example {
    name: &'static str,
    text: &'static str,
    command: Command,
}

macro_rules! example {
    ($name:literal, $command:ident) => {
        Example {
            name: $name,
            text: include_str!(concat!("../examples/", $name, ".toml")),
            command: Command::$command,
        }
    };
}

const EXAMPLES: &[Example] = &[
    example!("nominal", Run),
    example!("drag", Run),
    example!("multiburn", Run),
    example!("heterogeneous", Run),
    example!("large", Run),
    example!("propagate_nominal", Propagate),
    example!("altitude", Sweep),
    example!("eccentricity", Sweep),
    example!("inclination", Sweep),
    example!("methods", Sweep),
    example!("cf_sampling", Sweep),
    example!("vadali_fig1", Formation),
    example!("vadali_fig2", Formation),
    example!("vadali_i42", Formation),
    example!("vadali_i49_balanced", Formation),
    example!("vadali_i49_unbalanced", Formation),
    example!("vadali_i54", Formation),
    example!("vadali_i70_balanced", Formation),
    example!("vadali_i70_unbalanced", Formation),
    example!("tracking", Track),
];

/// The examples of `command`.
fn examples_of(command: Command) -> Vec<&'static Example> {
    EXAMPLES.iter().filter(|e| e.command == command).collect()
}

const RUN_KEYS: &[&str] = &[
    "chief.altitude_km",
    "chief.semi_major_axis_km",
    "chief.eccentricity",
    "chief.inclination_deg",
    "chief.raan_deg",
    "chief.arg_perigee_deg",
    "chief.true_anomaly_deg",
    "dynamics.model",
    "dynamics.formulation",
    "integrator.method",
    "integrator.rtol",
    "integrator.atol",
    "integrator.chief_tol",
    "integrator.step_s",
    "integrator.h_max_s",
    "integrator.block_size",
    "integrator.dense_output",
    "integrator.deputy_stepper",
    "integrator.adams_order",
    "integrator.adams_steps_per_sample",
    "output.orbits",
    "output.samples_per_orbit",
    "output.history",
    "output.states",
    "drag.cd",
    "drag.area_m2",
    "drag.mass_kg",
    "drag.atmosphere",
    "drag.deputy_velocity",
    "drag.cd_sigma",
    "drag.area_sigma_m2",
    "drag.mass_sigma_kg",
    "drag.seed",
    "drag.chief",
    "drag.chief.cd",
    "drag.chief.area_m2",
    "drag.chief.mass_kg",
    "swarm.deputies",
    "swarm.sigma_m",
    "swarm.seed",
    "swarm.spacing",
    "guidance.law",
    "guidance.keplerian_energy_frame",
    "guidance.tan_theta0_limit",
    "metrics.collision_distance_m",
    "metrics.collision_check",
    "metrics.drift",
    "metrics.delta_v",
    "maneuvers.law",
    "maneuvers.schedule",
    "maneuvers.theta_deg",
    "maneuvers.every_orbits",
    "maneuvers.interval_orbits",
    "deputy.position_m",
    "deputy.velocity_m_s",
    "deputy.cd",
    "deputy.area_m2",
    "deputy.mass_kg",
];

const FORMATION_KEYS: &[&str] = &[
    "chief.semi_major_axis_km",
    "chief.altitude_km",
    "chief.eccentricity",
    "chief.inclination_deg",
    "chief.raan_deg",
    "chief.arg_perigee_deg",
    "chief.mean_anomaly_deg",
    "formation.radius_m",
    "formation.phases_deg",
    "formation.rate_matching",
    "control.phase_rate",
    "control.phase_rate_deg_day",
    "control.radial_thrust",
    "control.feedforward",
    "control.filter",
    "control.reference_bias",
    "control.forcing_phase",
    "control.position_weight",
    "control.rate_weight",
    "control.control_weight",
    "control.updates_per_orbit",
    "control.bias_refresh_orbits",
    "integrator.method",
    "integrator.rtol",
    "integrator.atol",
    "integrator.step_s",
    "integrator.block_size",
    "output.orbits",
    "output.samples_per_orbit",
    "output.history_orbits",
    "output.states",
    "output.history",
];

const TRACK_KEYS: &[&str] = &[
    "chief.altitude_km",
    "chief.semi_major_axis_km",
    "chief.eccentricity",
    "chief.inclination_deg",
    "chief.raan_deg",
    "chief.arg_perigee_deg",
    "chief.true_anomaly_deg",
    "dynamics.model",
    "dynamics.formulation",
    "integrator.method",
    "integrator.rtol",
    "integrator.atol",
    "integrator.chief_tol",
    "integrator.step_s",
    "integrator.h_max_s",
    "integrator.block_size",
    "drag.cd",
    "drag.area_m2",
    "drag.mass_kg",
    "drag.atmosphere",
    "drag.cd_sigma",
    "drag.seed",
    "drag.chief",
    "reference.positions_m",
    "reference.swarm",
    "reference.harmonics",
    "reference.fit_samples_per_orbit",
    "controller.impulses_per_orbit",
    "controller.position_weight_m",
    "controller.velocity_weight_m_s",
    "controller.delta_v_weight_m_s",
    "controller.deadband_m_s",
    "errors.seed",
    "errors.navigation_position_sigma_m",
    "errors.navigation_velocity_sigma_m_s",
    "errors.actuator_magnitude_sigma",
    "errors.actuator_direction_sigma_deg",
    "cases.references",
    "cases.drag",
    "cases.errors",
    "cases.free",
    "output.orbits",
    "output.samples_per_orbit",
    "output.history",
    "output.states",
];

/// Hostile values as TOML text: boundaries, overflows of every integer width, non-finite and
/// subnormal floats, wrong types, every enum name of the schemas (right or wrong key).
const HOSTILE: &[&str] = &[
    "0",
    "-1",
    "1",
    "2",
    "3",
    "4",
    "5",
    "10",
    "11",
    "64",
    "65",
    "360",
    "1000",
    "1001",
    "4096",
    "4097",
    "10000",
    "10001",
    "100000",
    "100001",
    "1000000",
    "1000001",
    "10000000",
    "10000001",
    "2147483647",
    "2147483648",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "-9223372036854775809",
    "18446744073709551615",
    "18446744073709551616",
    "340282366920938463463374607431768211456",
    "0x7fffffffffffffff",
    "0xffffffffffffffff",
    "0o777",
    "0b101",
    "1_000",
    "+1",
    "-0",
    "0.0",
    "-0.0",
    "+0.0",
    "1.0",
    "-1.0",
    "0.5",
    "1e-3",
    "1e-15",
    "1e-16",
    "1e-300",
    "5e-324",
    "1e5",
    "1e6",
    "1e7",
    "1e8",
    "1e12",
    "1e13",
    "1e20",
    "1e100",
    "1e154",
    "1e200",
    "1e300",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "nan",
    "-nan",
    "+nan",
    "inf",
    "-inf",
    "+inf",
    "45.0",
    "63.43494882",
    "90.0",
    "180.0",
    "180.0000001",
    "270.0",
    "359.9999",
    "6378.137",
    "6478.137",
    "1500000.0",
    "1e-6",
    "true",
    "false",
    "\"\"",
    "\"x\"",
    "\" \"",
    "\"\\u00e9\\u2603\"",
    "''",
    "'''multi\nline'''",
    "[]",
    "[[]]",
    "[1.0]",
    "[1.0, 2.0]",
    "[0.0, 0.0, 0.0]",
    "[1e308, 1e308, 1e308]",
    "[-1e308, 1e308, 0.0]",
    "[nan, 0.0, 0.0]",
    "[inf, 0.0, 0.0]",
    "[1, 2, 3]",
    "[1, 2, 3, 4]",
    "[\"a\", \"b\"]",
    "[true, false]",
    "[true, true]",
    "[false]",
    "[1, \"a\"]",
    "[[1.0, 2.0, 3.0]]",
    "[[0.0, 0.0, 0.0]]",
    "[[1e200, 0.0, 0.0]]",
    "[[1.0, 2.0, 3.0], [4.0, 5.0]]",
    "{}",
    "{ a = 1 }",
    "{ cd = 2.2, area_m2 = 0.01, mass_kg = 0.1 }",
    "{ cd = 0.0, area_m2 = -1.0, mass_kg = nan }",
    "{ deputies = 3, sigma_m = 500.0 }",
    "{ deputies = 0, sigma_m = 500.0 }",
    "{ deputies = 10000, sigma_m = 1e308 }",
    "1979-05-27T07:32:00Z",
    "1979-05-27",
    "07:32:00",
    "\"hcw\"",
    "\"kepler\"",
    "\"j2\"",
    "\"j2_drag\"",
    "\"relative\"",
    "\"inertial\"",
    "\"dop853\"",
    "\"rk45\"",
    "\"rk4\"",
    "\"second_order_hermite\"",
    "\"method\"",
    "\"auto\"",
    "\"adams_pece\"",
    "\"exponential_smooth\"",
    "\"exponential\"",
    "\"exact\"",
    "\"paper_eq70\"",
    "\"random\"",
    "\"eq42\"",
    "\"none\"",
    "\"eq5\"",
    "\"eq13\"",
    "\"eq14\"",
    "\"eq17\"",
    "\"eq22\"",
    "\"eq34\"",
    "\"eq41\"",
    "\"EQ41\"",
    "\"j2-energy-matching\"",
    "\"paper\"",
    "\"actual\"",
    "\"sampled\"",
    "\"continuous\"",
    "\"abs_y\"",
    "\"signed_y\"",
    "\"sum_abs\"",
    "\"euclidean\"",
    "\"argument_of_latitude\"",
    "\"interval\"",
    "\"eq31\"",
    "\"secular\"",
    "\"zero\"",
    "\"formation_optimum\"",
    "\"satellite_optimum\"",
    "\"fixed\"",
    "\"averaged\"",
    "\"osculating\"",
    "\"eq64\"",
    "\"initial\"",
    "\"rotating\"",
    "[\"j2_invariant\", \"j2_natural\", \"hcw_pro\"]",
    "[\"hcw_pro\", \"hcw_pro\"]",
    "\"product\"",
    "\"zip\"",
];

/// Values in range for many keys, so that mutated files also reach the plans (and the rules
/// between keys) rather than stopping at a range check.
const PLAUSIBLE: &[&str] = &[
    "0.0",
    "0.001",
    "0.01",
    "0.1",
    "0.2",
    "0.5",
    "1.0",
    "2.0",
    "2.2",
    "3.0",
    "10.0",
    "15.0",
    "20.0",
    "30.0",
    "45.0",
    "60.0",
    "89.0",
    "100.0",
    "135.0",
    "200.0",
    "300.0",
    "500.0",
    "800.0",
    "1000.0",
    "2000.0",
    "7100.0",
    "1e4",
    "1e-12",
    "1e-10",
    "1e-9",
    "1e-7",
    "1e-6",
    "0",
    "1",
    "2",
    "3",
    "4",
    "6",
    "8",
    "10",
    "12",
    "20",
    "25",
    "50",
    "60",
    "100",
    "360",
    "500",
    "true",
    "false",
    "[0.0]",
    "[0.0, 180.0]",
    "[100.0, -250.0, 40.0]",
    "[0.0, -0.22, 0.0]",
    "[[200.0, -400.0, 200.0]]",
    "[0.0, 45.0, 90.0]",
    "[true]",
    "[false, true]",
    "[\"hcw_pro\"]",
];

/// Characters for the character edits: TOML's structure, quotes, escapes, controls, non-ASCII.
const SPECIAL_CHARS: &[char] = &[
    '[',
    ']',
    '{',
    '}',
    '=',
    '"',
    '\'',
    '#',
    '\n',
    '\r',
    '\t',
    ' ',
    ',',
    '.',
    '-',
    '+',
    '_',
    '\\',
    '\0',
    '\u{7f}',
    '\u{feff}',
    'e',
    'E',
    '0',
    '9',
    'x',
    'é',
    '☃',
    '\u{10ffff}',
];

// ---------------------------------------------------------------------------------------------
// Strategies.

/// A float as TOML writes it (`nan`, `inf`, `-inf`, or Rust's shortest round trip).
fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

/// A hostile or ordinary float.
fn any_float() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => prop::sample::select(vec![
            0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, 5e-324, -5e-324, 1e3, 1e6, 1e7, 1e20, 1e154,
            1e155, 1e200, 1e300, f64::MAX, -f64::MAX, f64::MIN_POSITIVE, f64::NAN, f64::INFINITY,
            f64::NEG_INFINITY, 500.0, -250.0, 7e6, 6.9e6,
        ]),
        2 => any::<f64>(),
        3 => -1e4..1e4f64,
    ]
    .boxed()
}

/// A TOML value: hostile constants, random numbers of every width, strings, arrays, tables.
fn toml_value() -> BoxedStrategy<String> {
    prop_oneof![
        10 => prop::sample::select(HOSTILE).prop_map(String::from),
        6 => prop::sample::select(PLAUSIBLE).prop_map(String::from),
        3 => any::<f64>().prop_map(toml_float),
        3 => (-1e3..1e3f64).prop_map(toml_float),
        2 => (0u32..200).prop_map(|n| n.to_string()),
        1 => any::<i64>().prop_map(|n| n.to_string()),
        1 => any::<u64>().prop_map(|n| n.to_string()),
        1 => any::<u128>().prop_map(|n| n.to_string()),
        1 => (1usize..400).prop_map(|n| format!("1{}", "0".repeat(n))),
        1 => "[a-z_0-9]{0,16}".prop_map(|s| format!("\"{s}\"")),
        1 => (0usize..20_000).prop_map(|n| format!("\"{}\"", "a".repeat(n))),
        1 => prop::collection::vec(any_float().prop_map(toml_float), 0..6)
            .prop_map(|v| format!("[{}]", v.join(", "))),
        1 => prop::collection::vec(
            prop::collection::vec(any_float().prop_map(toml_float), 0..5),
            0..4
        )
        .prop_map(|v| {
            let rows: Vec<String> = v.iter().map(|r| format!("[{}]", r.join(", "))).collect();
            format!("[{}]", rows.join(", "))
        }),
        1 => (0usize..2_000, prop::sample::select(vec!["1.0", "0", "\"a\"", "true", "[]"]))
            .prop_map(|(n, v)| format!("[{}]", vec![v; n].join(","))),
        1 => (0usize..64).prop_map(|d| format!("{}1{}", "[".repeat(d), "]".repeat(d))),
    ]
    .boxed()
}

/// A key name for an inserted unknown key (or a real key in the wrong table).
fn key_name() -> BoxedStrategy<String> {
    prop_oneof![
        2 => "[a-z_]{1,12}",
        1 => prop::sample::select(
            [RUN_KEYS, FORMATION_KEYS, TRACK_KEYS]
                .concat()
                .iter()
                .map(|k| k.rsplit('.').next().unwrap_or(k).to_string())
                .collect::<Vec<_>>()
        ),
        1 => Just("\"chief.altitude_km\"".to_string()),
        1 => Just("a.b.c".to_string()),
    ]
    .boxed()
}

/// A character for the edits.
fn edit_char() -> BoxedStrategy<char> {
    prop_oneof![3 => prop::sample::select(SPECIAL_CHARS), 1 => any::<char>()].boxed()
}

/// One edit of a scenario file.
#[derive(Clone, Debug)]
enum Mutation {
    /// The value of the n-th `key = value` line replaced.
    SetValue { line: usize, value: String },
    /// A key of the command's schema set (replaced in its table, inserted into it, or the
    /// table appended).
    SetKey { key: usize, value: String },
    /// The n-th line deleted.
    DeleteLine { line: usize },
    /// The n-th line written twice.
    DuplicateLine { line: usize },
    /// `key = value` inserted after the n-th line.
    InsertKey {
        line: usize,
        key: String,
        value: String,
    },
    /// A character inserted before the n-th character.
    InsertChar { at: usize, c: char },
    /// The n-th character deleted.
    DeleteChar { at: usize },
    /// The n-th character replaced.
    ReplaceChar { at: usize, c: char },
    /// The file cut after the n-th character.
    Truncate { at: usize },
}

fn mutation() -> BoxedStrategy<Mutation> {
    prop_oneof![
        6 => (any::<usize>(), toml_value()).prop_map(|(line, value)| Mutation::SetValue { line, value }),
        6 => (any::<usize>(), toml_value()).prop_map(|(key, value)| Mutation::SetKey { key, value }),
        1 => any::<usize>().prop_map(|line| Mutation::DeleteLine { line }),
        1 => any::<usize>().prop_map(|line| Mutation::DuplicateLine { line }),
        1 => (any::<usize>(), key_name(), toml_value())
            .prop_map(|(line, key, value)| Mutation::InsertKey { line, key, value }),
        1 => (any::<usize>(), edit_char()).prop_map(|(at, c)| Mutation::InsertChar { at, c }),
        1 => any::<usize>().prop_map(|at| Mutation::DeleteChar { at }),
        1 => (any::<usize>(), edit_char()).prop_map(|(at, c)| Mutation::ReplaceChar { at, c }),
        1 => any::<usize>().prop_map(|at| Mutation::Truncate { at }),
    ]
    .boxed()
}

/// The `key` of a `key = value` line (bare or quoted), if the line is one.
fn line_key(line: &str) -> Option<&str> {
    let t = line.trim_start();
    if t.starts_with('#') || t.starts_with('[') {
        return None;
    }
    let (lhs, _) = t.split_once('=')?;
    let lhs = lhs.trim();
    let bare = !lhs.is_empty()
        && lhs
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.');
    let quoted = lhs.len() >= 2 && lhs.starts_with('"') && lhs.ends_with('"');
    (bare || quoted).then_some(lhs)
}

/// The table a header line opens (`[chief]` -> `chief`, `[[deputy]]` -> `deputy`).
fn header(line: &str) -> Option<&str> {
    let t = line.trim();
    let t = t.split('#').next()?.trim();
    let inner = t.strip_prefix("[[").and_then(|r| r.strip_suffix("]]"));
    let inner = inner.or_else(|| t.strip_prefix('[').and_then(|r| r.strip_suffix(']')))?;
    Some(inner.trim())
}

/// `text` with `key` (dotted: table path, then the key) set to `value`.
fn set_key(text: &str, dotted: &str, value: &str) -> String {
    let (table, key) = dotted.rsplit_once('.').unwrap_or(("", dotted));
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let start = lines.iter().position(|l| header(l) == Some(table));
    let Some(start) = start else {
        return format!("{text}\n[{table}]\n{key} = {value}\n");
    };
    let end = lines[start + 1..]
        .iter()
        .position(|l| header(l).is_some())
        .map_or(lines.len(), |i| start + 1 + i);
    match (start + 1..end).find(|&i| line_key(&lines[i]) == Some(key)) {
        Some(i) => lines[i] = format!("{key} = {value}"),
        None => lines.insert(start + 1, format!("{key} = {value}")),
    }
    lines.join("\n") + "\n"
}

/// `text` with `m` applied (`command` names the schema of `SetKey`).
fn apply(text: &str, m: &Mutation, command: Command) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let n_lines = lines.len().max(1);
    let chars: Vec<char> = text.chars().collect();
    let n_chars = chars.len().max(1);
    let join = |v: Vec<String>| v.join("\n") + "\n";
    match m {
        Mutation::SetValue { line, value } => {
            let keyed: Vec<usize> = (0..lines.len())
                .filter(|&i| line_key(lines[i]).is_some())
                .collect();
            if keyed.is_empty() {
                return text.to_string();
            }
            let i = keyed[line % keyed.len()];
            let key = line_key(lines[i]).unwrap_or("x");
            let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            out[i] = format!("{key} = {value}");
            join(out)
        }
        Mutation::SetKey { key, value } => {
            let keys = command.keys();
            set_key(text, keys[key % keys.len()], value)
        }
        Mutation::DeleteLine { line } => {
            let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            if !out.is_empty() {
                out.remove(line % n_lines);
            }
            join(out)
        }
        Mutation::DuplicateLine { line } => {
            let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            if !out.is_empty() {
                let i = line % n_lines;
                out.insert(i, out[i].clone());
            }
            join(out)
        }
        Mutation::InsertKey { line, key, value } => {
            let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            let i = (line % (out.len() + 1)).min(out.len());
            out.insert(i, format!("{key} = {value}"));
            join(out)
        }
        Mutation::InsertChar { at, c } => {
            let mut out = chars.clone();
            out.insert(at % (chars.len() + 1), *c);
            out.into_iter().collect()
        }
        Mutation::DeleteChar { at } => {
            let mut out = chars.clone();
            if !out.is_empty() {
                out.remove(at % n_chars);
            }
            out.into_iter().collect()
        }
        Mutation::ReplaceChar { at, c } => {
            let mut out = chars.clone();
            if !out.is_empty() {
                out[at % n_chars] = *c;
            }
            out.into_iter().collect()
        }
        Mutation::Truncate { at } => chars[..at % (chars.len() + 1)].iter().collect(),
    }
}

/// An input for `command`: one of its examples (or, one time in eight, any example: a file
/// of another command) with one to three mutations.
#[derive(Clone, Debug)]
struct Mutated {
    example: usize,
    own: bool,
    mutations: Vec<Mutation>,
}

fn mutated() -> BoxedStrategy<Mutated> {
    (
        any::<usize>(),
        prop::bool::weighted(0.875),
        prop_oneof![
            3 => prop::collection::vec(mutation(), 1..=1),
            1 => prop::collection::vec(mutation(), 2..=3)
        ],
    )
        .prop_map(|(example, own, mutations)| Mutated {
            example,
            own,
            mutations,
        })
        .boxed()
}

impl Mutated {
    /// The example's name and the mutated text.
    fn text(&self, command: Command) -> (&'static str, String) {
        let own = examples_of(command);
        let e = if self.own {
            own[self.example % own.len()]
        } else {
            &EXAMPLES[self.example % EXAMPLES.len()]
        };
        let mut text = e.text.to_string();
        for m in &self.mutations {
            text = apply(&text, m, command);
        }
        (e.name, text)
    }
}

/// A generated `[sweep]` table replacing a sweep file's own.
#[derive(Clone, Debug)]
struct SweepTable {
    example: usize,
    mode: Option<String>,
    replicates: Option<String>,
    seed: Option<String>,
    /// Dotted keys and their value lists (TOML text of each value).
    lists: Vec<(String, Vec<String>)>,
    /// A mutation of the base scenario too.
    base: Option<Mutation>,
}

/// Sweep keys: every run key, and malformed or unknown ones.
fn sweep_key() -> BoxedStrategy<String> {
    prop_oneof![
        6 => prop::sample::select(RUN_KEYS).prop_map(String::from),
        1 => prop::sample::select(vec![
            "chief", "nodot", ".x", "chief.", "chief..x", "a.b.c", "chief.altitude_km.x",
            "sweep.mode", "swarm.deputies.n", "chief.nope", "guidance", "output.orbits",
            "deputy.position_m", "drag.chief.cd", "drag.seed", "swarm.seed", "mode",
            "replicates", "seed", "colour",
        ])
        .prop_map(String::from),
        1 => "[a-z]{1,6}\\.[a-z_]{1,10}",
    ]
    .boxed()
}

/// Sweep keys with values each takes.
const COHERENT: &[(&str, &[&str])] = &[
    ("chief.altitude_km", &["300.0", "500.0", "800", "1000.0"]),
    ("chief.inclination_deg", &["0", "45.0", "90.0", "135"]),
    ("chief.eccentricity", &["0.0", "0.001", "0.01"]),
    ("chief.true_anomaly_deg", &["0.0", "45.0", "180.0"]),
    (
        "guidance.law",
        &[
            "\"eq5\"",
            "\"eq17\"",
            "\"eq41\"",
            "\"none\"",
            "\"j2_energy_matching\"",
        ],
    ),
    ("guidance.tan_theta0_limit", &["1.0", "10.0"]),
    ("swarm.seed", &["1", "2", "3", "0"]),
    ("swarm.deputies", &["1", "10", "100"]),
    ("swarm.sigma_m", &["100.0", "500.0", "5000.0"]),
    ("swarm.spacing", &["\"random\"", "\"eq42\""]),
    (
        "metrics.collision_check",
        &["\"sampled\"", "\"continuous\""],
    ),
    ("metrics.collision_distance_m", &["1.0", "10.0"]),
    ("integrator.method", &["\"dop853\"", "\"rk45\"", "\"rk4\""]),
    ("integrator.rtol", &["1e-10", "1e-12", "1e-8"]),
    (
        "integrator.deputy_stepper",
        &["\"auto\"", "\"method\"", "\"adams_pece\""],
    ),
    (
        "dynamics.model",
        &["\"hcw\"", "\"kepler\"", "\"j2\"", "\"j2_drag\""],
    ),
    ("dynamics.formulation", &["\"relative\"", "\"inertial\""]),
    ("output.orbits", &["1.0", "10.0", "0.5"]),
    ("output.samples_per_orbit", &["20", "60", "100"]),
    ("drag.cd", &["2.0", "2.2"]),
    ("drag.cd_sigma", &["0.0", "0.1"]),
    ("drag.seed", &["1", "5"]),
    ("maneuvers.theta_deg", &["[0.0]", "[0.0, 180.0]", "[90.0]"]),
    ("maneuvers.every_orbits", &["1", "2"]),
];

/// A value of a sweep list: mostly values that parse for some key, sometimes hostile.
fn sweep_value() -> BoxedStrategy<String> {
    prop_oneof![
        1 => toml_value(),
        1 => prop::sample::select(vec![
            "0", "1", "2", "3", "10", "45.0", "90.0", "500.0", "1e-10", "\"eq41\"", "\"j2\"",
            "\"rk4\"", "\"continuous\"", "[0.0]", "[0.0, 180.0]", "true",
        ])
        .prop_map(String::from),
    ]
    .boxed()
}

fn sweep_table() -> BoxedStrategy<SweepTable> {
    // Lists whose product is small (the points are planned: each costs a plan), or whose
    // product is beyond the 100000 allowed, up to beyond 2^64 and 2^128.
    let small = prop::collection::vec(
        (sweep_key(), prop::collection::vec(sweep_value(), 0..=4)),
        0..=4,
    );
    let huge = (2usize..=40, 2usize..=64).prop_flat_map(|(n, len)| {
        prop::collection::vec(
            (
                sweep_key(),
                Just((0..len).map(|v| v.to_string()).collect::<Vec<_>>()),
            ),
            n..=n,
        )
    });
    // Lists of values each key takes, so that the expansion (zip, replicates) reaches plans.
    let coherent = prop::collection::vec(
        prop::sample::select(COHERENT).prop_flat_map(|(key, pool)| {
            (
                Just(key.to_string()),
                prop::sample::subsequence(pool.to_vec(), 1..=pool.len().min(3))
                    .prop_map(|v| v.into_iter().map(String::from).collect::<Vec<_>>()),
            )
        }),
        1..=3,
    );
    let lists = prop_oneof![4 => small, 4 => coherent, 1 => huge];
    let setting = |values: Vec<&'static str>| {
        prop::option::weighted(
            0.2,
            prop_oneof![
                3 => prop::sample::select(values).prop_map(String::from),
                1 => toml_value()
            ],
        )
    };
    (
        any::<usize>(),
        setting(vec!["\"product\"", "\"zip\"", "\"diagonal\""]),
        setting(vec!["1", "2", "3", "0", "100001", "4294967297"]),
        prop::option::weighted(
            0.1,
            prop::sample::select(vec!["0", "7", "-1", "18446744073709551615"])
                .prop_map(String::from),
        ),
        lists,
        prop::option::weighted(0.2, mutation()),
    )
        .prop_map(
            |(example, mode, replicates, seed, lists, base)| SweepTable {
                example,
                mode,
                replicates,
                seed,
                lists,
                base,
            },
        )
        .boxed()
}

impl SweepTable {
    fn text(&self) -> (&'static str, String) {
        let files = examples_of(Command::Sweep);
        let e = files[self.example % files.len()];
        // The base scenario: the file without its [sweep] table.
        let lines: Vec<&str> = e.text.lines().collect();
        let cut = lines
            .iter()
            .position(|l| header(l) == Some("sweep"))
            .unwrap_or(lines.len());
        let mut text = lines[..cut].join("\n") + "\n";
        if let Some(m) = &self.base {
            text = apply(&text, m, Command::Run);
        }
        text.push_str("\n[sweep]\n");
        for (key, value) in [
            ("mode", &self.mode),
            ("replicates", &self.replicates),
            ("seed", &self.seed),
        ] {
            if let Some(v) = value {
                text.push_str(&format!("{key} = {v}\n"));
            }
        }
        let mut seen = Vec::new();
        for (key, values) in &self.lists {
            if seen.contains(key) {
                continue;
            }
            seen.push(key.clone());
            text.push_str(&format!("\"{key}\" = [{}]\n", values.join(", ")));
        }
        (e.name, text)
    }
}

// ---------------------------------------------------------------------------------------------
// The invariant.

/// Why `e` does not name a key, if it does not: the key must be non-empty and start with a
/// table of the schema or a word of the input; an error without a key must be a syntax error
/// that gives its line; the message is one non-empty line.
fn unnamed(e: &ScenarioError, input: &str, command: Command) -> Option<String> {
    if e.message.trim().is_empty() {
        return Some("the error has no message".into());
    }
    if e.message.contains('\n') || e.key.contains('\n') {
        return Some("the error is not one line".into());
    }
    if !e.key.is_empty() {
        let first = e
            .key
            .split(['.', '['])
            .next()
            .unwrap_or("")
            .trim_matches('"');
        if first.is_empty() {
            return Some(format!("the key `{}` starts with no name", e.key));
        }
        if command.tables().contains(&first) || input.contains(first) {
            return None;
        }
        return Some(format!(
            "the key `{}` is neither a table of the schema nor in the input",
            e.key
        ));
    }
    if gives_line(&e.message) {
        return None;
    }
    Some("the error names no key and no line".into())
}

/// True if `message` says `line N`.
fn gives_line(message: &str) -> bool {
    message.match_indices("line ").any(|(i, m)| {
        message[i + m.len()..]
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit())
    })
}

/// The non-finite numbers in `value`'s `Debug` text (`NaN`, `inf`), if any.
fn non_finite(value: &impl Debug) -> Option<String> {
    let text = format!("{value:?}");
    let bad = text
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .any(|w| w == "NaN" || w == "inf");
    bad.then(|| {
        let shown: String = text.chars().take(4000).collect();
        format!("a NaN or infinity in the Ok value: {shown}")
    })
}

/// Finite numbers only, in a vector of any length.
fn all_finite(name: &str, v: &[f64]) -> Result<(), String> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!("{name}[{i}] = {} in the Ok plan", v[i])),
    }
}

/// Sample times as the propagator requires them: finite, >= 0, never decreasing, ending after
/// t = 0. (They start at t = 0 unless `orbits x samples_per_orbit` is below 1e-9, when the end
/// is the only sample.)
fn check_times(grid: SampleGrid) -> Result<(), String> {
    // Every sample of a grid up to 10^6 samples; beyond, the first and last two (the samples
    // between are k dt, increasing when dt is finite and >= 0, which these show).
    let times = if grid.len() <= 1_000_000 {
        grid.to_vec()
    } else {
        let n = grid.len();
        [0, 1, n - 2, n - 1].map(|k| grid.at(k)).to_vec()
    };
    let times = &times[..];
    all_finite("shared.times", times)?;
    if !times.last().is_some_and(|t| *t > 0.0) || times.iter().any(|t| *t < 0.0) {
        return Err(format!(
            "the sample times run from {:?} to {:?}",
            times.first(),
            times.last()
        ));
    }
    match times.windows(2).position(|w| w[1] < w[0]) {
        None => Ok(()),
        Some(i) => Err(format!(
            "the sample times decrease at {i}: {} then {}",
            times[i],
            times[i + 1]
        )),
    }
}

/// A problem with an Ok run plan: a non-finite number, or a memory estimate that saturates.
fn check_run_plan(mut plan: RunPlan) -> Result<(), String> {
    let estimate = plan.memory_estimate();
    if estimate.total_bytes() == u64::MAX {
        return Err(format!("the memory estimate saturates: {estimate:?}"));
    }
    // The large vectors are checked as numbers, the rest through its Debug text.
    check_times(plan.shared.times)?;
    all_finite(
        "deputy_half_cd_a_over_m_m2_kg",
        &std::mem::take(&mut plan.deputy_half_cd_a_over_m_m2_kg),
    )?;
    // No cap on tan(theta0) is an infinite limit, by design (GuidanceOptions).
    for o in std::iter::once(&mut plan.guidance_options)
        .chain(plan.reburns.as_mut().map(|r| &mut r.plan.options))
    {
        if o.tan_theta0_limit == f64::INFINITY {
            o.tan_theta0_limit = 0.0;
        }
    }
    non_finite(&plan).map_or(Ok(()), Err)
}

fn check_propagate_plan(plan: PropagatePlan) -> Result<(), String> {
    let estimate = plan.memory_estimate();
    if estimate.total_bytes() == u64::MAX {
        return Err(format!("the memory estimate saturates: {estimate:?}"));
    }
    check_times(plan.shared.times)?;
    non_finite(&plan).map_or(Ok(()), Err)
}

/// What a validation path made of an input: Ok (checked), or the error.
type Outcome = Result<Result<(), String>, ScenarioError>;

/// `run`: what `swarm-cli run` checks before it writes anything.
fn run_path(text: &str) -> Outcome {
    let scenario: Scenario = deserialize_toml(text)?;
    let plan = RunPlan::new(&scenario)?;
    Ok(check_run_plan(plan))
}

/// `propagate`.
fn propagate_path(text: &str) -> Outcome {
    let scenario: Scenario = deserialize_toml(text)?;
    let plan = PropagatePlan::new(&scenario)?;
    Ok(check_propagate_plan(plan))
}

/// `sweep`: the expander, the plan of every point, the largest point's estimate.
fn sweep_path(text: &str) -> Outcome {
    let sweep = parse_sweep(text)?;
    let plan = SweepPlan::new(sweep)?;
    if plan.plans.len() != plan.sweep.points.len() || plan.plans.is_empty() {
        return Ok(Err(format!(
            "{} plans for {} points",
            plan.plans.len(),
            plan.sweep.points.len()
        )));
    }
    if let Some(p) = plan
        .plans
        .iter()
        .max_by_key(|p| p.memory_estimate().total_bytes())
    {
        let jobs = plan.plans.len().min(2) as u64;
        let e = p.memory_estimate().times_jobs(jobs);
        if e.total_bytes() == u64::MAX {
            return Ok(Err(format!("the memory estimate saturates: {e:?}")));
        }
    }
    for p in plan.plans {
        if let Err(e) = check_run_plan(p) {
            return Ok(Err(e));
        }
    }
    Ok(Ok(()))
}

/// `formation`.
fn formation_path(text: &str) -> Outcome {
    let scenario = parse_formation_scenario(text)?;
    let sim = scenario.prepare()?;
    let period = scenario.period_s();
    if !period.is_finite() {
        return Ok(Err(format!("period_s() = {period}")));
    }
    Ok(non_finite(&sim).map_or(Ok(()), Err))
}

/// `track`.
fn track_path(text: &str) -> Outcome {
    let scenario = parse_tracking_scenario(text)?;
    let prepared = scenario.prepare()?;
    Ok(non_finite(&prepared).map_or(Ok(()), Err))
}

/// Tallies of a property's outcomes, shown at the end.
#[derive(Default)]
struct Tally {
    ok: u64,
    errors: BTreeMap<String, u64>,
}

impl Tally {
    fn summary(&self) -> String {
        let err: u64 = self.errors.values().sum();
        let mut top: Vec<(&String, &u64)> = self.errors.iter().collect();
        top.sort_by(|a, b| b.1.cmp(a.1));
        let top: Vec<String> = top
            .iter()
            .take(6)
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        format!(
            "{} Ok, {err} errors naming {} distinct keys (most: {})",
            self.ok,
            self.errors.len(),
            top.join(", ")
        )
    }
}

/// Runs `path` on `text` under `catch_unwind` and checks the invariant.
fn check_input(
    path: fn(&str) -> Outcome,
    command: Command,
    name: &str,
    text: &str,
    tally: &Mutex<Tally>,
) -> Result<(), TestCaseError> {
    let shown = || {
        let t: String = text.chars().take(6000).collect();
        format!("{command:?} input from {name}:\n----\n{t}\n----")
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| path(text)))
        .map_err(|p| TestCaseError::fail(format!("PANIC: {}\n{}", panic_text(&p), shown())))?;
    let mut tally = tally.lock().unwrap_or_else(|e| e.into_inner());
    match outcome {
        Ok(Ok(())) => {
            tally.ok += 1;
            Ok(())
        }
        Ok(Err(problem)) => Err(TestCaseError::fail(format!("{problem}\n{}", shown()))),
        Err(e) => {
            if let Some(why) = unnamed(&e, text, command) {
                return Err(TestCaseError::fail(format!(
                    "UNNAMED ERROR ({why}): key `{}`, message `{}`\n{}",
                    e.key,
                    e.message,
                    shown()
                )));
            }
            let key = e.key.split('[').next().unwrap_or("").to_string();
            *tally.errors.entry(key).or_default() += 1;
            Ok(())
        }
    }
}

fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(non-string panic)".into())
}

// ---------------------------------------------------------------------------------------------
// The runner.

/// The properties and their shares of `SWARM_FUZZ_CASES` [percent].
#[derive(Clone, Copy, Debug)]
enum Property {
    Run,
    Propagate,
    SweepMutated,
    SweepTables,
    Formation,
    Track,
    Guidance,
}

impl Property {
    fn share(self) -> u64 {
        match self {
            Property::Run => 18,
            Property::Propagate => 12,
            Property::SweepMutated => 6,
            Property::SweepTables => 12,
            Property::Formation => 15,
            Property::Track => 15,
            Property::Guidance => 22,
        }
    }

    fn index(self) -> u64 {
        self as u64
    }
}

fn env_u64(name: &str, default: u64) -> u64 {
    match std::env::var(name) {
        Ok(v) => v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("{name} = {v:?} is not a non-negative integer")),
        Err(_) => default,
    }
}

/// Runs `test` on `strategy` for the property's share of the cases, with its fixed seed.
fn fuzz<S: Strategy>(
    property: Property,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S::Value: Debug,
{
    let total = env_u64("SWARM_FUZZ_CASES", DEFAULT_CASES);
    let cases = (total * property.share() / 100).max(1);
    let seed = env_u64("SWARM_FUZZ_SEED", DEFAULT_SEED).wrapping_add(property.index());
    let config = Config {
        cases: u32::try_from(cases).unwrap_or(u32::MAX),
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        max_shrink_iters: 2_000,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let start = Instant::now();
    let result = runner.run(&strategy, test);
    let wall = start.elapsed().as_secs_f64();
    eprintln!("fuzz {property:?}: {cases} cases, seed {seed}, {wall:.1} s");
    if let Err(e) = result {
        panic!("fuzz {property:?} (seed {seed}) failed: {e}");
    }
}

fn fuzz_command(property: Property, command: Command, path: fn(&str) -> Outcome) {
    let tally = Mutex::new(Tally::default());
    fuzz(property, mutated(), |m| {
        let (name, text) = m.text(command);
        check_input(path, command, name, &text, &tally)
    });
    eprintln!(
        "fuzz {property:?}: {}",
        tally.lock().unwrap_or_else(|e| e.into_inner()).summary()
    );
}

#[test]
fn fuzz_run() {
    fuzz_command(Property::Run, Command::Run, run_path);
}

#[test]
fn fuzz_propagate() {
    fuzz_command(Property::Propagate, Command::Propagate, propagate_path);
}

#[test]
fn fuzz_sweep_mutated() {
    fuzz_command(Property::SweepMutated, Command::Sweep, sweep_path);
}

#[test]
fn fuzz_sweep_tables() {
    let tally = Mutex::new(Tally::default());
    fuzz(Property::SweepTables, sweep_table(), |s| {
        let (name, text) = s.text();
        check_input(sweep_path, Command::Sweep, name, &text, &tally)
    });
    eprintln!(
        "fuzz SweepTables: {}",
        tally.lock().unwrap_or_else(|e| e.into_inner()).summary()
    );
}

#[test]
fn fuzz_formation() {
    fuzz_command(Property::Formation, Command::Formation, formation_path);
}

#[test]
fn fuzz_track() {
    fuzz_command(Property::Track, Command::Track, track_path);
}

// ---------------------------------------------------------------------------------------------
// The guidance laws.

/// A chief: classical elements (converted to hybrid elements) or hybrid elements as given.
#[derive(Clone, Debug)]
enum ChiefInput {
    Elements([f64; 6]),
    Hybrid([f64; 6]),
}

fn chief_input() -> BoxedStrategy<ChiefInput> {
    let a = prop_oneof![3 => 6.5e6..4.3e7f64, 1 => any_float()];
    let e = prop_oneof![3 => 0.0..0.9f64, 1 => any_float()];
    let angle = || prop_oneof![3 => -7.0..7.0f64, 1 => any_float()];
    let elements = (a, e, angle(), angle(), angle(), angle())
        .prop_map(|(a, e, i, o, w, nu)| ChiefInput::Elements([a, e, i, o, w, nu]));
    let hybrid = prop::array::uniform6(any_float()).prop_map(ChiefInput::Hybrid);
    prop_oneof![3 => elements, 1 => hybrid].boxed()
}

#[derive(Clone, Debug)]
struct GuidanceCase {
    chief: ChiefInput,
    /// 0: Kepler, 1: J2, 2: J2 with the chief's drag.
    field: u8,
    law: usize,
    actual_frame: bool,
    tan_theta0_limit: f64,
    position_m: [f64; 3],
    velocity_m_s: [f64; 3],
    /// The re-burn schedule: arguments of latitude, every m-th, the chief's theta0, a theta.
    schedule: (Vec<f64>, u32, f64, f64),
}

fn guidance_case() -> BoxedStrategy<GuidanceCase> {
    let position = prop_oneof![
        3 => prop::array::uniform3(-2e4..2e4f64),
        1 => prop::array::uniform3(any_float()),
        1 => Just([0.0; 3]),
    ];
    let velocity = prop_oneof![
        3 => prop::array::uniform3(-1.0..1.0f64),
        1 => prop::array::uniform3(any_float()),
    ];
    let schedule = (
        prop::collection::vec(any_float(), 0..10),
        prop_oneof![Just(0u32), Just(1), 2u32..5, any::<u32>()],
        any_float(),
        any_float(),
    );
    (
        chief_input(),
        0u8..3,
        0..GuidanceLaw::ALL.len(),
        any::<bool>(),
        prop_oneof![Just(f64::INFINITY), Just(1.0), any_float()],
        position,
        velocity,
        schedule,
    )
        .prop_map(
            |(chief, field, law, actual_frame, tan_theta0_limit, p, v, schedule)| GuidanceCase {
                chief,
                field,
                law,
                actual_frame,
                tan_theta0_limit,
                position_m: p,
                velocity_m_s: v,
                schedule,
            },
        )
        .boxed()
}

/// A problem with the outcome of `c`, if any (a non-finite value in an Ok).
fn guidance_problem(c: &GuidanceCase) -> Option<String> {
    let x = match c.chief {
        ChiefInput::Elements([a_m, e, inc_rad, raan_rad, argp_rad, nu_rad]) => {
            let el = ClassicalElements {
                a_m,
                e,
                inc_rad,
                raan_rad,
                argp_rad,
                nu_rad,
            };
            elements_to_hybrid(&el, MU_EARTH_M3_S2)
        }
        ChiefInput::Hybrid(x) => x,
    };
    let field = GravityField::earth(if c.field == 0 {
        Gravity::Kepler
    } else {
        Gravity::J2
    });
    let drag = (c.field == 2).then_some(Drag {
        half_cd_a_over_m_m2_kg: 0.11,
        atmosphere: Atmosphere::default(),
    });
    // The re-burn schedule accepts or refuses; it never panics.
    let (theta, every, theta0, now) = &c.schedule;
    if let Ok(mut s) = ReburnSchedule::<8>::new(theta, *every, *theta0) {
        if let Some(crossing) = s.next_crossing(*now) {
            s.pass(&crossing);
        }
    }
    // Python's `burn` and the propagator: a chief frame (Ok or Err), then the law.
    let Ok(frame) = (ChiefDynamics { field, drag }).frame(&x) else {
        return None;
    };
    let law = GuidanceLaw::ALL[c.law];
    let options = GuidanceOptions {
        keplerian_energy_frame: if c.actual_frame {
            KeplerianEnergyFrame::Actual
        } else {
            KeplerianEnergyFrame::Paper
        },
        tan_theta0_limit: c.tan_theta0_limit,
    };
    let (p, v) = (c.position_m, c.velocity_m_s);
    if let Some(after) = burn_velocity(law, &field, &frame, &p, &v, &options) {
        let dv = DeltaV::between(&v, &after);
        let values = after
            .iter()
            .chain(&dv.vector_m_s)
            .chain([&dv.euclidean_m_s, &dv.sum_abs_m_s]);
        if values.clone().any(|v| !v.is_finite()) {
            return Some(format!(
                "burn_velocity gave Some({after:?}), a burn of {dv:?}"
            ));
        }
    }
    let burn = BurnLaw {
        law,
        options,
        field,
    };
    let state = [p[0], p[1], p[2], v[0], v[1], v[2]];
    if let Ok(outcome) = burn.burn(&frame, &state) {
        if non_finite(&outcome).is_some() {
            return Some(format!("BurnLaw::burn gave Ok({outcome:?})"));
        }
    }
    // Law names: any text is a law or not, never a panic.
    let _ = GuidanceLaw::from_name(&format!("{:?}", c.schedule.2));
    None
}

#[test]
fn fuzz_guidance() {
    fuzz(Property::Guidance, guidance_case(), |c| {
        let problem = catch_unwind(AssertUnwindSafe(|| guidance_problem(&c)))
            .map_err(|p| TestCaseError::fail(format!("PANIC: {}\n{c:?}", panic_text(&p))))?;
        match problem {
            None => Ok(()),
            Some(why) => Err(TestCaseError::fail(format!("{why}\n{c:?}"))),
        }
    });
}

// ---------------------------------------------------------------------------------------------
// The fuzzer's own checks.

/// Every shipped example passes its own path unchanged (the fuzzer starts from valid input).
#[test]
fn the_examples_are_valid_inputs() {
    for e in EXAMPLES {
        let path = match e.command {
            Command::Run => run_path,
            Command::Propagate => propagate_path,
            Command::Sweep => sweep_path,
            Command::Formation => formation_path,
            Command::Track => track_path,
        };
        match path(e.text) {
            Ok(Ok(())) => {}
            Ok(Err(problem)) => panic!("{}: {problem}", e.name),
            Err(err) => panic!("{}: {err}", e.name),
        }
    }
}

/// The mutations do what they say.
#[test]
fn mutations_edit_the_text() {
    let text = "[chief]\naltitude_km = 500.0 # km\n[output]\norbits = 1.0\n";
    let set = |key: usize| {
        apply(
            text,
            &Mutation::SetValue {
                line: key,
                value: "nan".into(),
            },
            Command::Run,
        )
    };
    assert!(set(0).contains("altitude_km = nan\n"), "{}", set(0));
    assert!(set(1).contains("orbits = nan\n"), "{}", set(1));
    let k = RUN_KEYS
        .iter()
        .position(|k| *k == "output.samples_per_orbit")
        .unwrap();
    let t = apply(
        text,
        &Mutation::SetKey {
            key: k,
            value: "0".into(),
        },
        Command::Run,
    );
    assert!(
        t.contains("[output]\nsamples_per_orbit = 0\norbits = 1.0"),
        "{t}"
    );
    let k = RUN_KEYS
        .iter()
        .position(|k| *k == "swarm.deputies")
        .unwrap();
    let t = apply(
        text,
        &Mutation::SetKey {
            key: k,
            value: "3".into(),
        },
        Command::Run,
    );
    assert!(t.ends_with("[swarm]\ndeputies = 3\n"), "{t}");
    let t = apply(text, &Mutation::Truncate { at: 7 }, Command::Run);
    assert_eq!(t, "[chief]");
}

// ---------------------------------------------------------------------------------------------
// Regressions: each input the fuzzer found, as a plain test (docs/FUZZING.md lists them).

/// `example`'s text with `from` replaced by `to` (which must occur).
fn edited(example: &str, from: &str, to: &str) -> String {
    let e = EXAMPLES
        .iter()
        .find(|e| e.name == example)
        .unwrap_or_else(|| panic!("no example {example}"));
    assert!(e.text.contains(from), "{example} has no `{from}`");
    e.text.replacen(from, to, 1)
}

/// A sweep file's syntax error gave no key and no line: "expected `.`, `=`".
#[test]
fn a_sweep_syntax_error_gives_its_line() {
    let text = edited("methods", "\"guidance.law\" = [", "\"guidance.law\" = 0");
    let e = parse_sweep(&text).unwrap_err();
    assert!(e.message.contains("(line 36)"), "{e}");
    assert_eq!(unnamed(&e, &text, Command::Sweep), None, "{e}");
}

/// An integer beyond 64 bits in a sweep file gave "number too large to fit in target type",
/// naming no key (the other commands named it already).
#[test]
fn a_sweep_integer_beyond_64_bits_names_its_key() {
    let text = edited(
        "altitude",
        "deputies = 500",
        "deputies = 18446744073709551616",
    );
    let e = parse_sweep(&text).unwrap_err();
    assert_eq!(e.key, "swarm.deputies", "{e}");
    assert!(e.message.contains("18446744073709551616"), "{e}");
}

/// A deputy moving at 1e155 m/s got a finite velocity from Eq. 5 whose change, the burn,
/// had an infinite norm (Python's `burn` returned it).
#[test]
fn a_burn_whose_change_overflows_is_no_finite_burn() {
    let field = GravityField::earth(Gravity::Kepler);
    let el = ClassicalElements {
        a_m: 31_092_431.162_599_333,
        e: 0.0,
        inc_rad: 0.0,
        raan_rad: 0.0,
        argp_rad: 0.0,
        nu_rad: 0.0,
    };
    let x = elements_to_hybrid(&el, MU_EARTH_M3_S2);
    let frame = ChiefDynamics { field, drag: None }.frame(&x).unwrap();
    let law = GuidanceLaw::HcwPeriodMatching;
    let options = GuidanceOptions::default();
    let v = [0.0, 0.0, 1e155];
    assert_eq!(
        burn_velocity(law, &field, &frame, &[0.0; 3], &v, &options),
        None
    );
    let burn = BurnLaw {
        law,
        options,
        field,
    };
    assert!(burn
        .burn(&frame, &[0.0, 0.0, 0.0, v[0], v[1], v[2]])
        .is_err());
    // An ordinary velocity still burns.
    let ok = burn_velocity(law, &field, &frame, &[100.0, 0.0, 0.0], &[0.0; 3], &options);
    assert!(ok.is_some_and(|v| v.iter().all(|c| c.is_finite())));
}

/// A formation chief at semi_major_axis_km = 1e100 was accepted with an infinite period,
/// duration and control step.
#[test]
fn a_formation_chief_beyond_the_hill_sphere_is_refused() {
    let text = edited(
        "vadali_i42",
        "semi_major_axis_km = 7100.0",
        "semi_major_axis_km = 1e100",
    );
    let e = parse_formation_scenario(&text).unwrap_err();
    assert_eq!(e.key, "chief.semi_major_axis_km", "{e}");
    assert!(e.message.contains("Hill sphere"), "{e}");
    let text = edited(
        "vadali_i42",
        "semi_major_axis_km = 7100.0",
        "altitude_km = 1e100",
    );
    let e = parse_formation_scenario(&text).unwrap_err();
    assert_eq!(e.key, "chief.altitude_km", "{e}");
    // The shipped chief is unchanged.
    let sim = parse_formation_scenario(&edited("vadali_i42", "", ""))
        .unwrap()
        .prepare()
        .unwrap();
    assert!(sim.duration_s.is_finite() && sim.control_step_s > 0.0);
}

/// `area_m2 = 1e308` (or a mass of 5e-324 kg) made 1/2 C_d A/m infinite in an accepted plan,
/// for `propagate`, `run`, `sweep` and `track` alike.
#[test]
fn an_infinite_ballistic_coefficient_is_refused() {
    let text = edited(
        "propagate_nominal",
        "position_m = [100.0, -250.0, 40.0]",
        "area_m2 = 1e308\nposition_m = [100.0, -250.0, 40.0]",
    );
    let e = propagate_path(&text).unwrap_err();
    assert_eq!(e.key, "deputy[0].area_m2", "{e}");
    assert!(e.message.contains("1/2 C_d A/m = inf"), "{e}");
    let text = edited("drag", "mass_kg = 0.1", "mass_kg = 5e-324");
    let e = run_path(&text).unwrap_err();
    assert_eq!(e.key, "drag.mass_kg", "{e}");
    let text = edited(
        "altitude",
        "[dynamics]",
        "[drag]\narea_m2 = 1e308\n[dynamics]",
    );
    let e = sweep_path(&text).unwrap_err();
    assert!(e.key.starts_with("drag.area_m2"), "{e}");
    let text = edited("tracking", "area_m2 = 0.01", "area_m2 = 1e308");
    let e = track_path(&text).unwrap_err();
    assert_eq!(e.key, "drag.area_m2", "{e}");
    // The paper's femtosat is far inside the range.
    assert!(run_path(&edited("drag", "", "")).is_ok());
}

/// `output.orbits = 1e6` in examples/altitude.toml (40 points) planned 480 MB of sample
/// times per point, 19 GB in all, before the memory check could refuse it. Plans compute their
/// sample times now: the same sweep plans in a few kilobytes per point. What plans still keep,
/// the drag of every deputy, is bounded: 80 points of 10^7 deputies (6 GiB) are refused.
#[test]
fn a_sweep_whose_plans_would_not_fit_is_refused_before_planning() {
    let text = edited("altitude", "orbits = 500.0", "orbits = 1e6");
    let plan = SweepPlan::new(parse_sweep(&text).unwrap()).unwrap();
    assert_eq!(plan.plans.len(), 40);
    assert_eq!(plan.plans[0].shared.times.len(), 60_000_001);
    let text = edited("altitude", "deputies = 500", "deputies = 10000000").replacen(
        "\"swarm.seed\" = [1, 2, 3, 4, 5]",
        "\"swarm.seed\" = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]",
        1,
    );
    let e = sweep_path(&text).unwrap_err();
    assert_eq!(e.key, "sweep", "{e}");
    assert!(
        e.message.contains("80 points") && e.message.contains("GiB"),
        "{e}"
    );
    assert!(e.message.contains("10000000 deputies"), "{e}");
}

/// `output.history_orbits = 1e308` made the formation's history end infinite in an accepted
/// simulation.
#[test]
fn a_formation_history_beyond_any_run_is_refused() {
    let text = edited(
        "vadali_i42",
        "history_orbits = 15.0",
        "history_orbits = 1e308",
    );
    let e = parse_formation_scenario(&text).unwrap_err();
    assert_eq!(e.key, "output.history_orbits", "{e}");
    assert!(e.message.contains("<= 1e6"), "{e}");
}

/// A multi-line string (`mode = '''multi\nline'''`) or a value with a line break in a sweep
/// list (`"co\ntinuous"`) made the error two lines.
#[test]
fn an_error_quoting_a_line_break_stays_one_line() {
    let text = edited("altitude", "[sweep]", "[sweep]\nmode = '''multi\nline'''");
    let e = parse_sweep(&text).unwrap_err();
    assert_eq!(e.key, "sweep.mode", "{e}");
    assert_eq!(unnamed(&e, &text, Command::Sweep), None, "{e}");
    assert!(e.message.contains("multi\\nline"), "{e}");
    let text = edited(
        "methods",
        "\"metrics.collision_check\" = [\"sampled\", \"continuous\"]",
        "\"metrics.collision_check\" = [\"sampled\", \"co\\ntinuous\"]",
    );
    let e = sweep_path(&text).unwrap_err();
    assert_eq!(e.key, "sweep.\"metrics.collision_check\"", "{e}");
    assert_eq!(unnamed(&e, &text, Command::Sweep), None, "{e}");
    // A quoted key with a line break, unknown to the schema.
    let text = edited("nominal", "[swarm]", "[swarm]\n\"a\\nb\" = 1");
    let e = run_path(&text).unwrap_err();
    assert_eq!(e.key, "swarm.a\\nb", "{e}");
}

/// With replicates, the base scenario's `swarm.seed` and `drag.seed` are replaced by derived
/// seeds, so no point checked them: `swarm.seed = -1` became the master seed 2^64 - 1 and a
/// string became 1, silently. (Found reading the expander for this fuzzer.)
#[test]
fn a_replicated_sweep_refuses_a_base_seed_out_of_range() {
    for (base, key) in [
        ("seed = -1", "swarm.seed"),
        ("seed = \"7\"", "swarm.seed"),
        ("seed = 1\n[drag]\nseed = -3", "drag.seed"),
    ] {
        let text = edited("altitude", "seed = 1", base);
        let text = text.replace("\"swarm.seed\" = [1, 2, 3, 4, 5]", "replicates = 2");
        let e = parse_sweep(&text).unwrap_err();
        assert_eq!(e.key, key, "{base}: {e}");
        assert!(e.message.contains(">= 0"), "{e}");
    }
    // A valid base seed is still the master seed.
    let text = edited(
        "altitude",
        "\"swarm.seed\" = [1, 2, 3, 4, 5]",
        "replicates = 2",
    );
    let s = parse_sweep(&text).unwrap();
    assert_eq!(s.master_seed, Some(1));
}
