//! Parameter sweeps: a base scenario plus a `[sweep]` table mapping dotted keys to value lists,
//! expanded into the cartesian product of scenarios (the first key varies slowest).
//!
//! ```toml
//! [sweep]
//! "chief.inclination_deg" = [0, 30, 45, 60, 90]
//! "guidance.law" = ["energy_concentric_pro", "j2_energy_matching"]
//! ```
//!
//! Every point is parsed and validated like a scenario file before anything runs, so a key that
//! does not exist or a value out of range is reported with the key and the point.

use super::{parse_scenario, Scenario, ScenarioError};
use toml::{Table, Value};

/// One point of a sweep: the swept values (as TOML values, in key order) and its scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// Index of the point (row of sweep.csv).
    pub index: usize,
    /// The swept values, one per key.
    pub values: Vec<Value>,
    /// The scenario at this point.
    pub scenario: Scenario,
}

/// A parsed sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The swept dotted keys, in file order.
    pub keys: Vec<String>,
    /// The points, in cartesian order.
    pub points: Vec<SweepPoint>,
}

/// The text of a swept value as it appears in sweep.csv (strings bare, numbers as written).
pub fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Integer(i) => i.to_string(),
        Value::Float(_) => v.to_string(),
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

/// Parses a sweep file and expands and validates all its points.
///
/// # Errors
/// A syntax error, a missing or empty `[sweep]` table, an empty value list, or a point whose
/// scenario is invalid (the error names the sweep key when it is the swept value's fault).
pub fn parse_sweep(text: &str) -> Result<Sweep, ScenarioError> {
    let root: Table = text.parse().map_err(|e: toml::de::Error| {
        ScenarioError::new(
            "",
            e.message().split_whitespace().collect::<Vec<_>>().join(" "),
        )
    })?;
    sweep_of_table(root)
}

/// [`parse_sweep`] of tables already read (a Python dict, say).
///
/// # Errors
/// As [`parse_sweep`].
pub fn sweep_of_table(mut root: Table) -> Result<Sweep, ScenarioError> {
    let Some(sweep) = root.remove("sweep") else {
        return Err(ScenarioError::new("sweep", "the file has no [sweep] table"));
    };
    let Value::Table(sweep) = sweep else {
        return Err(ScenarioError::new(
            "sweep",
            "must be a table of \"dotted.key\" = [values]",
        ));
    };
    if sweep.is_empty() {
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
    let total: usize = lists.iter().map(Vec::len).product();
    if total > 100_000 {
        return Err(ScenarioError::new(
            "sweep",
            format!("{total} points is more than the 100000 allowed"),
        ));
    }
    let mut points = Vec::with_capacity(total);
    for index in 0..total {
        // Cartesian index, first key slowest.
        let mut rem = index;
        let mut values = vec![Value::Boolean(false); keys.len()];
        for d in (0..keys.len()).rev() {
            values[d] = lists[d][rem % lists[d].len()].clone();
            rem /= lists[d].len();
        }
        let mut t = root.clone();
        for (k, v) in keys.iter().zip(&values) {
            set_dotted(&mut t, k, v.clone())?;
        }
        let text = toml::to_string(&t).map_err(|e| ScenarioError::new("sweep", e.to_string()))?;
        let scenario = parse_scenario(&text).map_err(|e| {
            // Point the error at the swept key when it concerns it.
            match keys.iter().zip(&values).find(|(k, _)| {
                e.key.starts_with(k.as_str()) || (!e.key.is_empty() && k.starts_with(&e.key))
            }) {
                Some((k, v)) => ScenarioError::new(
                    &format!("sweep.\"{k}\""),
                    format!("value {} (point {index}): {}", value_text(v), e),
                ),
                None => ScenarioError::new(&e.key, format!("{} (sweep point {index})", e.message)),
            }
        })?;
        points.push(SweepPoint {
            index,
            values,
            scenario,
        });
    }
    Ok(Sweep { keys, points })
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str =
        "[chief]\naltitude_km = 500.0\n[swarm]\ndeputies = 10\n[guidance]\nlaw = \"eq41\"\n";

    #[test]
    fn cartesian_product_in_key_order() {
        let text = format!(
            "{BASE}[sweep]\n\"chief.inclination_deg\" = [0, 45, 90]\n\"guidance.law\" = [\"eq17\", \"j2_energy_matching\"]\n"
        );
        let s = parse_sweep(&text).unwrap();
        assert_eq!(s.keys, vec!["chief.inclination_deg", "guidance.law"]);
        assert_eq!(s.points.len(), 6);
        assert_eq!(s.points[1].scenario.chief.inclination_deg, 0.0);
        assert_eq!(s.points[2].scenario.chief.inclination_deg, 45.0);
        assert_eq!(
            s.points[1].scenario.guidance.as_ref().unwrap().law,
            crate::guidance::GuidanceLaw::J2EnergyMatching
        );
        assert_eq!(value_text(&s.points[0].values[1]), "eq17");
    }

    #[test]
    fn errors_name_the_sweep_key() {
        let bad_key = format!("{BASE}[sweep]\n\"chief.inclination\" = [0, 45]\n");
        let e = parse_sweep(&bad_key).unwrap_err();
        assert!(e.to_string().contains("chief.inclination"), "{e}");
        let empty = format!("{BASE}[sweep]\n\"chief.inclination_deg\" = []\n");
        let e = parse_sweep(&empty).unwrap_err();
        assert_eq!(e.key, "sweep.\"chief.inclination_deg\"");
        let out_of_range = format!("{BASE}[sweep]\n\"chief.inclination_deg\" = [0, 200]\n");
        let e = parse_sweep(&out_of_range).unwrap_err();
        assert!(
            e.to_string().contains("200") && e.key.contains("chief.inclination_deg"),
            "{e}"
        );
        let unknown_law = format!("{BASE}[sweep]\n\"guidance.law\" = [\"eq99\"]\n");
        let e = parse_sweep(&unknown_law).unwrap_err();
        assert!(
            e.to_string().contains("guidance.law") && e.to_string().contains("eq99"),
            "{e}"
        );
        let none = BASE.to_string();
        assert_eq!(parse_sweep(&none).unwrap_err().key, "sweep");
    }
}
