//! Parameter sweeps: a base `run` scenario plus a `[sweep]` table mapping dotted keys to value
//! lists, expanded into one scenario per point. Keys keep their file order.
//!
//! ```toml
//! [sweep]
//! mode = "product"        # default: the cartesian product, the first key varying slowest;
//!                         # "zip": the i-th value of every list (lists of equal length)
//! replicates = 5          # optional: each grid point N times with derived seeds
//! seed = 7                # optional: the replicates' master seed (default: swarm.seed)
//! "chief.inclination_deg" = [0, 30, 45, 60, 90]
//! "guidance.law" = ["energy_concentric_pro", "j2_energy_matching"]
//! ```
//!
//! Keys without a dot are the sweep's own settings; every dotted key is a scenario value.
//!
//! With `replicates = N`, grid point `g` becomes points `g N .. g N + N - 1` (the replicate
//! varying fastest). Replicate `r` sets `swarm.seed` to [`replicate_seed`]`(master, r)`, the
//! same for every grid point: the grid points of one replicate share their random draws, so
//! their differences are the swept values' and not sampling noise. A `drag.seed` given in the
//! base scenario is replaced the same way from its own value.
//!
//! Expansion only deserializes the points (unknown keys and wrong types are reported here);
//! [`crate::plan::SweepPlan`] validates each point once and names the sweep key at fault.

use super::{deserialize_from, Scenario, ScenarioError};
use serde::Deserialize;
use toml::{Table, Value};

/// The largest number of points a sweep may have.
pub const MAX_SWEEP_POINTS: usize = 100_000;

/// How the value lists combine into grid points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepMode {
    /// The cartesian product, the first key varying slowest.
    #[default]
    Product,
    /// The i-th value of every list: all lists have the same length.
    Zip,
}

impl SweepMode {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            SweepMode::Product => "product",
            SweepMode::Zip => "zip",
        }
    }
}

/// One point of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// Index of the point (its row of the sweep table and its folder `point_NNNN`).
    pub index: usize,
    /// The swept values, one per key, as given in the file.
    pub values: Vec<Value>,
    /// With `replicates`: the replicate number and the seed it set.
    pub replicate: Option<Replicate>,
    /// The scenario at this point (deserialized, not yet validated).
    pub scenario: Scenario,
}

/// The replicate of a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Replicate {
    /// Replicate number, 0-based.
    pub number: u32,
    /// The `swarm.seed` of this replicate ([`replicate_seed`]).
    pub seed: u64,
}

/// A parsed sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The swept dotted keys, in file order.
    pub keys: Vec<String>,
    /// How the lists combine.
    pub mode: SweepMode,
    /// Replicates per grid point (`None` without `replicates`).
    pub replicates: Option<u32>,
    /// The master seed of the replicates.
    pub master_seed: Option<u64>,
    /// The points, in order.
    pub points: Vec<SweepPoint>,
}

/// The seed of replicate `r` from master seed `master`: output `r + 1` of the SplitMix64
/// generator (Steele, Lea and Flood 2014) started at `master`, keeping its top 53 bits so that
/// every tool (JSON readers, pandas, spreadsheets) reads it exactly.
pub fn replicate_seed(master: u64, r: u32) -> u64 {
    let mut z = master.wrapping_add((u64::from(r) + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)) >> 11
}

/// The text of a swept value in a table cell: strings bare, numbers as written, lists and
/// tables as TOML inline values (`[0.0, 180.0]`).
pub fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
        other => other.to_string(),
    }
}

/// Sets `value` at dotted `key` in `table`, creating intermediate tables.
fn set_dotted(table: &mut Table, key: &str, value: Value) -> Result<(), ScenarioError> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) || parts.len() < 2 {
        return Err(ScenarioError::new(
            &format!("sweep.\"{key}\""),
            "a sweep key is a dotted path to a value, like \"chief.inclination_deg\"",
        ));
    }
    let mut t = table;
    for p in &parts[..parts.len() - 1] {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        t = match entry {
            Value::Table(inner) => inner,
            _ => {
                return Err(ScenarioError::new(
                    &format!("sweep.\"{key}\""),
                    format!("'{p}' is not a table in the base scenario"),
                ))
            }
        };
    }
    t.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

/// The value at dotted `key` of `table`, if any.
fn get_dotted<'a>(table: &'a Table, key: &str) -> Option<&'a Value> {
    let mut parts = key.split('.');
    let mut v = table.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// The seed at dotted `key` of the base scenario, which replicates replace by seeds derived
/// from it (so no point's deserialization checks it): `None` if absent.
///
/// # Errors
/// A value that is no integer >= 0, naming `key` (`swarm.seed = -1` was taken as the master
/// seed 2^64 - 1, a string as 1).
fn base_seed(root: &Table, key: &str) -> Result<Option<u64>, ScenarioError> {
    match get_dotted(root, key) {
        None => Ok(None),
        Some(v) => match v.as_integer() {
            Some(n) if n >= 0 => Ok(Some(n as u64)),
            _ => Err(ScenarioError::new(
                key,
                format!("= {v} is out of range (allowed: an integer >= 0)"),
            )),
        },
    }
}

/// Parses a sweep file and expands its points.
///
/// # Errors
/// A syntax error, a missing or empty `[sweep]` table, an empty value list, a setting out of
/// range, lists of different lengths under `zip`, or a point that does not deserialize (the
/// error names the sweep key when it is the swept value's fault).
pub fn parse_sweep(text: &str) -> Result<Sweep, ScenarioError> {
    // A syntax error gives its line, and an integer beyond 64 bits its key, as in every other
    // scenario file (the fuzzer found both without: "expected `.`, `=`").
    let root: Table = text
        .parse()
        .map_err(|e: toml::de::Error| ScenarioError::from_toml_at(String::new(), e, text))?;
    sweep_of_table(root)
}

/// The sweep's own settings (the keys of `[sweep]` without a dot).
struct Settings {
    mode: SweepMode,
    replicates: Option<u32>,
    seed: Option<u64>,
}

fn settings_of(sweep: &mut Table) -> Result<Settings, ScenarioError> {
    let mut s = Settings {
        mode: SweepMode::Product,
        replicates: None,
        seed: None,
    };
    let own: Vec<String> = sweep.keys().filter(|k| !k.contains('.')).cloned().collect();
    for key in own {
        let value = sweep.remove(&key).unwrap_or(Value::Boolean(false));
        let at = format!("sweep.{key}");
        match key.as_str() {
            "mode" => {
                s.mode = match value.as_str() {
                    Some("product") => SweepMode::Product,
                    Some("zip") => SweepMode::Zip,
                    _ => {
                        return Err(ScenarioError::new(
                            &at,
                            format!("{value} is not a mode; allowed: \"product\", \"zip\""),
                        ))
                    }
                }
            }
            "replicates" => match value.as_integer() {
                Some(n) if (1..=MAX_SWEEP_POINTS as i64).contains(&n) => {
                    s.replicates = Some(n as u32)
                }
                _ => {
                    return Err(ScenarioError::new(
                        &at,
                        format!("{value} is out of range; allowed: an integer in 1..={MAX_SWEEP_POINTS}"),
                    ))
                }
            },
            "seed" => match value.as_integer() {
                Some(n) if n >= 0 => s.seed = Some(n as u64),
                _ => {
                    return Err(ScenarioError::new(
                        &at,
                        format!("{value} is out of range; allowed: an integer >= 0"),
                    ))
                }
            },
            _ => {
                return Err(ScenarioError::new(
                    &at,
                    "unknown sweep setting; allowed: mode, replicates, seed, and \"dotted.key\" = [values]",
                ))
            }
        }
    }
    if s.seed.is_some() && s.replicates.is_none() {
        return Err(ScenarioError::new(
            "sweep.seed",
            "a master seed needs sweep.replicates",
        ));
    }
    Ok(s)
}

/// [`parse_sweep`] of tables already read (a Python dict, say).
///
/// # Errors
/// As [`parse_sweep`].
pub fn sweep_of_table(mut root: Table) -> Result<Sweep, ScenarioError> {
    let Some(sweep) = root.remove("sweep") else {
        return Err(ScenarioError::new("sweep", "the file has no [sweep] table"));
    };
    let Value::Table(mut sweep) = sweep else {
        return Err(ScenarioError::new(
            "sweep",
            "must be a table of \"dotted.key\" = [values]",
        ));
    };
    let settings = settings_of(&mut sweep)?;
    if sweep.is_empty() && settings.replicates.is_none() {
        return Err(ScenarioError::new(
            "sweep",
            "the [sweep] table names no parameter",
        ));
    }
    let mut keys = Vec::new();
    let mut lists = Vec::new();
    for (k, v) in sweep {
        let Value::Array(list) = v else {
            return Err(ScenarioError::new(
                &format!("sweep.\"{k}\""),
                "must be a list of values",
            ));
        };
        if list.is_empty() {
            return Err(ScenarioError::new(
                &format!("sweep.\"{k}\""),
                "the list of values is empty",
            ));
        }
        keys.push(k);
        lists.push(list);
    }
    let grid = match settings.mode {
        SweepMode::Product => lists.iter().try_fold(1usize, |n, l| n.checked_mul(l.len())),
        SweepMode::Zip => {
            let n = lists.first().map_or(1, Vec::len);
            if let Some((k, l)) = keys.iter().zip(&lists).find(|(_, l)| l.len() != n) {
                return Err(ScenarioError::new(
                    &format!("sweep.\"{k}\""),
                    format!(
                        "has {} values where \"{}\" has {n}; mode = \"zip\" needs lists of equal length",
                        l.len(),
                        keys[0]
                    ),
                ));
            }
            Some(n)
        }
    };
    let replicates = settings.replicates.unwrap_or(1) as usize;
    let total = grid.and_then(|g| g.checked_mul(replicates));
    let total = match total {
        Some(n) if n <= MAX_SWEEP_POINTS => n,
        _ => {
            // The count as a reader would check it: the lists' lengths multiplied without
            // overflow (u128 saturates far above any count a file can spell).
            let lengths: Vec<String> = lists.iter().map(|l| l.len().to_string()).collect();
            let count = match settings.mode {
                SweepMode::Product => lists
                    .iter()
                    .fold(1u128, |n, l| n.saturating_mul(l.len() as u128)),
                SweepMode::Zip => lists.first().map_or(1, |l| l.len() as u128),
            }
            .saturating_mul(replicates as u128);
            return Err(ScenarioError::new(
                "sweep",
                format!(
                    "has {count} points ({} value lists of lengths {}{}), more than the \
                     {MAX_SWEEP_POINTS} allowed",
                    settings.mode.name(),
                    lengths.join(" x "),
                    if replicates > 1 {
                        format!(", x {replicates} replicates")
                    } else {
                        String::new()
                    }
                ),
            ));
        }
    };
    let master_seed = match settings.replicates {
        None => None,
        Some(_) => {
            if keys.iter().any(|k| k == "swarm.seed" || k == "drag.seed") {
                return Err(ScenarioError::new(
                    "sweep.replicates",
                    "replicates derive swarm.seed (and drag.seed); do not sweep the seeds too",
                ));
            }
            Some(match settings.seed {
                Some(s) => s,
                None => base_seed(&root, "swarm.seed")?.unwrap_or(1),
            })
        }
    };
    let drag_master = match settings.replicates {
        None => None,
        Some(_) => base_seed(&root, "drag.seed")?,
    };
    let mut points = Vec::with_capacity(total);
    for index in 0..total {
        let (g, r) = (index / replicates, index % replicates);
        let mut values = vec![Value::Boolean(false); keys.len()];
        match settings.mode {
            SweepMode::Product => {
                let mut rem = g;
                for d in (0..keys.len()).rev() {
                    values[d] = lists[d][rem % lists[d].len()].clone();
                    rem /= lists[d].len();
                }
            }
            SweepMode::Zip => {
                for d in 0..keys.len() {
                    values[d] = lists[d][g].clone();
                }
            }
        }
        let mut t = root.clone();
        for (k, v) in keys.iter().zip(&values) {
            set_dotted(&mut t, k, v.clone())?;
        }
        let replicate = master_seed.map(|master| Replicate {
            number: r as u32,
            seed: replicate_seed(master, r as u32),
        });
        if let Some(rep) = replicate {
            set_dotted(&mut t, "swarm.seed", Value::Integer(rep.seed as i64))?;
            if let Some(d) = drag_master {
                let seed = replicate_seed(d, rep.number);
                set_dotted(&mut t, "drag.seed", Value::Integer(seed as i64))?;
            }
        }
        let scenario: Scenario =
            deserialize_from(Value::Table(t)).map_err(|e| blame(&keys, &values, index, e))?;
        points.push(SweepPoint {
            index,
            values,
            replicate,
            scenario,
        });
    }
    Ok(Sweep {
        keys,
        mode: settings.mode,
        replicates: settings.replicates,
        master_seed,
        points,
    })
}

/// Points an error of point `index` at the swept key it concerns, if any.
pub fn blame(keys: &[String], values: &[Value], index: usize, e: ScenarioError) -> ScenarioError {
    match keys.iter().zip(values).find(|(k, _)| {
        e.key.starts_with(k.as_str()) || (!e.key.is_empty() && k.starts_with(&e.key))
    }) {
        Some((k, v)) => ScenarioError::new(
            &format!("sweep.\"{k}\""),
            format!("value {} (point {index}): {}", value_text(v), e),
        ),
        None => ScenarioError::new(&e.key, format!("{} (sweep point {index})", e.message)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str =
        "[chief]\naltitude_km = 500.0\n[swarm]\ndeputies = 10\n[guidance]\nlaw = \"eq41\"\n";

    #[test]
    fn cartesian_product_in_file_order() {
        let text = format!(
            "{BASE}[sweep]\n\"guidance.law\" = [\"eq17\", \"j2_energy_matching\"]\n\"chief.inclination_deg\" = [0, 45, 90]\n"
        );
        let s = parse_sweep(&text).unwrap();
        assert_eq!(s.keys, vec!["guidance.law", "chief.inclination_deg"]);
        assert_eq!(s.points.len(), 6);
        assert_eq!(s.points[1].scenario.chief.inclination_deg, 45.0);
        assert_eq!(s.points[3].scenario.chief.inclination_deg, 0.0);
        assert_eq!(
            s.points[3].scenario.guidance.as_ref().unwrap().law,
            crate::guidance::GuidanceLaw::J2EnergyMatching
        );
        assert_eq!(value_text(&s.points[0].values[0]), "eq17");
        assert!(s.points.iter().all(|p| p.replicate.is_none()));
    }

    #[test]
    fn zip_pairs_the_lists_and_refuses_unequal_lengths() {
        let text = format!(
            "{BASE}[sweep]\nmode = \"zip\"\n\"chief.inclination_deg\" = [0, 45, 90]\n\"maneuvers.theta_deg\" = [[0.0], [0.0, 180.0], [90.0]]\n"
        );
        let s = parse_sweep(&text).unwrap();
        assert_eq!(s.mode, SweepMode::Zip);
        assert_eq!(s.points.len(), 3);
        assert_eq!(s.points[1].scenario.chief.inclination_deg, 45.0);
        assert_eq!(value_text(&s.points[1].values[1]), "[0.0, 180.0]");
        let bad = text.replace("[0, 45, 90]", "[0, 45]");
        let e = parse_sweep(&bad).unwrap_err();
        assert_eq!(e.key, "sweep.\"maneuvers.theta_deg\"", "{e}");
        assert!(e.message.contains("equal length"), "{e}");
    }

    #[test]
    fn replicates_derive_the_same_seeds_for_every_grid_point() {
        let text = format!("{BASE}[sweep]\nreplicates = 3\n\"chief.inclination_deg\" = [30, 60]\n");
        let s = parse_sweep(&text).unwrap();
        assert_eq!(s.points.len(), 6);
        assert_eq!(s.master_seed, Some(1), "the default master is swarm.seed");
        let seeds: Vec<u64> = s
            .points
            .iter()
            .map(|p| p.scenario.swarm.as_ref().unwrap().seed)
            .collect();
        assert_eq!(seeds[..3], seeds[3..]);
        assert!(seeds[0] != seeds[1] && seeds[1] != seeds[2]);
        assert_eq!(seeds[2], replicate_seed(1, 2));
        assert_eq!(
            s.points[4].replicate,
            Some(Replicate {
                number: 1,
                seed: seeds[1]
            })
        );
        assert_eq!(s.points[4].scenario.chief.inclination_deg, 60.0);
        // SplitMix64's published outputs from seed 0 (0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4),
        // and from seed 1 by an independent implementation, top 53 bits.
        assert_eq!(replicate_seed(0, 0), 0xe220_a839_7b1d_cdaf >> 11);
        assert_eq!(replicate_seed(0, 1), 0x6e78_9e6a_a1b9_65f4 >> 11);
        assert_eq!(replicate_seed(1, 0), 0x910a_2dec_8902_5cc1 >> 11);
        assert_eq!(replicate_seed(1, 1), 0xbeeb_8da1_658e_ec67 >> 11);
        assert!(seeds.iter().all(|s| *s < 1 << 53));
        let own = parse_sweep(&text.replace("replicates = 3", "replicates = 3\nseed = 9")).unwrap();
        assert_eq!(
            own.points[0].scenario.swarm.as_ref().unwrap().seed,
            replicate_seed(9, 0)
        );
        // Replicates alone are a sweep too.
        let alone = parse_sweep(&format!("{BASE}[sweep]\nreplicates = 4\n")).unwrap();
        assert_eq!(alone.points.len(), 4);
        assert!(alone.keys.is_empty());
    }

    #[test]
    fn errors_name_the_sweep_key() {
        let bad_key = format!("{BASE}[sweep]\n\"chief.inclination\" = [0, 45]\n");
        let e = parse_sweep(&bad_key).unwrap_err();
        assert!(e.to_string().contains("chief.inclination"), "{e}");
        let empty = format!("{BASE}[sweep]\n\"chief.inclination_deg\" = []\n");
        let e = parse_sweep(&empty).unwrap_err();
        assert_eq!(e.key, "sweep.\"chief.inclination_deg\"");
        let unknown_law = format!("{BASE}[sweep]\n\"guidance.law\" = [\"eq99\"]\n");
        let e = parse_sweep(&unknown_law).unwrap_err();
        assert!(
            e.to_string().contains("guidance.law") && e.to_string().contains("eq99"),
            "{e}"
        );
        let none = BASE.to_string();
        assert_eq!(parse_sweep(&none).unwrap_err().key, "sweep");
        for (setting, key) in [
            ("mode = \"diagonal\"", "sweep.mode"),
            ("replicates = 0", "sweep.replicates"),
            ("seed = 3", "sweep.seed"),
            ("colour = 1", "sweep.colour"),
        ] {
            let text = format!("{BASE}[sweep]\n{setting}\n\"chief.inclination_deg\" = [0]\n");
            assert_eq!(parse_sweep(&text).unwrap_err().key, key, "{setting}");
        }
        let seeds = format!("{BASE}[sweep]\nreplicates = 2\n\"swarm.seed\" = [1, 2]\n");
        assert_eq!(parse_sweep(&seeds).unwrap_err().key, "sweep.replicates");
    }

    #[test]
    fn a_count_beyond_64_bits_is_refused_with_the_count() {
        // 16 lists of 16 values: 2^64 points, which wraps to 0 in u64 arithmetic.
        let list = format!(
            "[{}]",
            (0..16)
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
        let keys: String = (0..16)
            .map(|k| format!("\"drag.seed{k}\" = {list}\n"))
            .collect();
        let e = parse_sweep(&format!("{BASE}[sweep]\n{keys}")).unwrap_err();
        assert_eq!(e.key, "sweep");
        assert!(e.message.contains("18446744073709551616 points"), "{e}");
        assert!(e.message.contains("16 x 16"), "{e}");
        let e = parse_sweep(&format!(
            "{BASE}[sweep]\nreplicates = 100000\n\"chief.inclination_deg\" = [0, 1]\n"
        ))
        .unwrap_err();
        assert!(e.message.contains("200000 points"), "{e}");
    }
}
