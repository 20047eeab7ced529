//! `[chief] epoch` and `--oem` (issue 14, items 1 and 3): the epoch reaches the manifest and
//! the summary and reads back to the same instant; the OEM files hold, line for line, the ECI
//! states the same run writes to states.csv (`--frame eci`), at the epoch plus each sample
//! time; a request that cannot be met is refused before anything is written. The independent
//! parser check (the PyPI `oem` package) is python/tests/test_oem.py.

use std::path::Path;
use swarm_core::epoch::RunEpoch;

mod common;
use common::{bin, write};

const EPOCH: &str = "2016-12-31T23:30:00.25 UTC";

fn scenario(dir: &Path, chief_extra: &str, output_extra: &str) -> std::path::PathBuf {
    let text = format!(
        "[chief]\n{chief_extra}\n[swarm]\ndeputies = 6\nsigma_m = 300.0\n[guidance]\n\
         law = \"eq41\"\n[output]\norbits = 1.0\nsamples_per_orbit = 40\n{output_extra}\n"
    );
    write(dir, "s.toml", &text)
}

/// Runs `swarm-cli command input --out out extra...`.
fn cli(command: &str, input: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    bin()
        .args([
            command,
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .unwrap()
}

/// `key = value` lines of the header and metadata.
type Meta = Vec<(String, String)>;
/// State lines: the epoch as written and the six numbers.
type Lines = Vec<(String, [f64; 6])>;

/// The metadata (key = value before META_STOP) and the data lines of an OEM file.
fn read_oem(path: &Path) -> (Meta, Lines) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut meta = Vec::new();
    let mut data = Vec::new();
    let mut in_data = false;
    for line in text.lines() {
        let line = line.trim();
        if line == "META_STOP" {
            in_data = true;
        } else if in_data && !line.is_empty() && !line.starts_with("COMMENT") {
            let mut f = line.split_whitespace();
            let epoch = f.next().unwrap().to_string();
            let v: Vec<f64> = f.map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), 6, "{line}");
            data.push((epoch, std::array::from_fn(|k| v[k])));
        } else if let Some((k, v)) = line.split_once(" = ") {
            meta.push((k.to_string(), v.to_string()));
        }
    }
    (meta, data)
}

fn value<'a>(meta: &'a [(String, String)], key: &str) -> &'a str {
    &meta.iter().find(|(k, _)| k == key).unwrap().1
}

/// The rows of a CSV file of numbers after its header.
fn rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn oem_files_hold_the_eci_states_of_the_run_at_the_epoch_plus_each_sample_time() {
    let d = tempfile::tempdir().unwrap();
    let input = scenario(
        d.path(),
        &format!("epoch = \"{EPOCH}\""),
        "trajectory_every = 3",
    );
    let out = d.path().join("out");
    let o = cli(
        "run",
        &input,
        &out,
        &[
            "--keep-trajectories",
            "--frame",
            "eci",
            "--oem",
            "4,1,4",
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let epoch = RunEpoch::parse(EPOCH).unwrap();

    // The epoch in the manifest (as given) and the summary (canonical) is the same instant.
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let given = manifest["resolved"]["chief"]["epoch"].as_str().unwrap();
    assert_eq!(given, EPOCH);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let canonical = summary["epoch"].as_str().unwrap();
    assert_eq!(canonical, "2016-12-31T23:30:00.250000000 UTC");
    assert_eq!(RunEpoch::parse(canonical).unwrap(), epoch);
    let gmst = summary["gmst_at_epoch_deg"].as_f64().unwrap();
    assert!((gmst - epoch.gmst_at_epoch_rad().to_degrees()).abs() < 1e-12);

    let chief_rows = rows(&out.join("chief.csv"));
    let state_rows = rows(&out.join("states.csv"));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".oem"))
        .collect();
    names.sort();
    assert_eq!(names, ["chief.oem", "deputy_1.oem", "deputy_4.oem"]);
    for (file, object, deputy) in [
        ("chief.oem", "CHIEF", None),
        ("deputy_1.oem", "DEPUTY_1", Some(1.0)),
        ("deputy_4.oem", "DEPUTY_4", Some(4.0)),
    ] {
        let (meta, data) = read_oem(&out.join(file));
        assert_eq!(value(&meta, "CCSDS_OEM_VERS"), "2.0");
        assert_eq!(value(&meta, "OBJECT_NAME"), object);
        assert_eq!(value(&meta, "CENTER_NAME"), "EARTH");
        assert_eq!(value(&meta, "REF_FRAME"), "EME2000");
        assert_eq!(value(&meta, "TIME_SYSTEM"), "UTC");
        let csv: Vec<&Vec<f64>> = match deputy {
            None => chief_rows.iter().collect(),
            Some(j) => state_rows.iter().filter(|r| r[1] == j).collect(),
        };
        // Every 3rd of 41 samples and the last: 15 lines, as in the CSV.
        assert_eq!(data.len(), 15, "{file}");
        assert_eq!(data.len(), csv.len(), "{file}");
        assert_eq!(value(&meta, "START_TIME"), data[0].0);
        assert_eq!(value(&meta, "STOP_TIME"), data[data.len() - 1].0);
        let first = if deputy.is_some() { 2 } else { 1 };
        for ((label, state), row) in data.iter().zip(&csv) {
            assert_eq!(label, &epoch.iso(row[0]), "{file}");
            for k in 0..6 {
                let csv_value = row[first + k];
                // m -> km and back: a rounding or two, far below 1 micrometre.
                let diff = (state[k] * 1000.0 - csv_value).abs();
                assert!(
                    diff <= 1e-9 * csv_value.abs().max(1.0),
                    "{file} {label} {k}"
                );
            }
        }
    }
    // The run crosses the leap second of 2016-12-31T23:59:60 UTC: labels show it.
    let (_, data) = read_oem(&out.join("chief.oem"));
    assert!(data.iter().any(|(l, _)| l.starts_with("2017-01-01T00:")));
}

#[test]
fn propagate_writes_the_chief_oem_alone_when_no_deputy_is_named() {
    let d = tempfile::tempdir().unwrap();
    let text = "[chief]\nepoch = \"2025-03-01T12:00:00 TT\"\n[[deputy]]\nposition_m = [100.0, 0.0, 0.0]\nvelocity_m_s = [0.0, 0.0, 0.0]\n\
                [output]\norbits = 0.5\nsamples_per_orbit = 10\n";
    let input = write(d.path(), "p.toml", text);
    let out = d.path().join("out");
    let o = cli("propagate", &input, &out, &["--oem", "-q"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (meta, data) = read_oem(&out.join("chief.oem"));
    assert_eq!(value(&meta, "TIME_SYSTEM"), "TT");
    assert_eq!(data[0].0, "2025-03-01T12:00:00.000000000");
    assert_eq!(data.len(), 6);
    assert!(!out.join("deputy_0.oem").exists());
    // report.json carries the epoch as summary.json does.
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert!(
        report["epoch"]
            .as_str()
            .is_some_and(|e| e.starts_with("2025-03-01T12:00:00") && e.ends_with("TT")),
        "{report}"
    );
    assert!(report["gmst_at_epoch_deg"].as_f64().is_some(), "{report}");
}

#[test]
fn oem_requests_that_cannot_be_met_are_refused_before_anything_is_written() {
    let d = tempfile::tempdir().unwrap();
    for (chief, oem, says) in [
        ("", "0", "chief.epoch: an OEM export needs the epoch"),
        (
            "epoch = \"2025-03-01T12:00:00\"",
            "6",
            "--oem: deputy 6 does not exist",
        ),
        ("epoch = \"2025-03-01T12:00:00 TCB\"", "0", "chief.epoch: "),
        ("epoch = \"next tuesday\"", "0", "chief.epoch: cannot read"),
    ] {
        let input = scenario(d.path(), chief, "");
        let out = d.path().join("refused");
        let o = cli("run", &input, &out, &["--oem", oem, "-q"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{chief} {oem}: {err}");
        assert!(err.contains(says), "{chief} {oem}: {err}");
        assert!(!out.exists(), "{chief} {oem}");
    }
    let input = scenario(d.path(), "", "");
    let out = d.path().join("refused");
    let o = cli("run", &input, &out, &["--czml"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("chief.epoch: a CZML export needs the epoch"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn the_czml_document_holds_every_position_and_recolours_collided_deputies() {
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scenario(d.path(), &format!("epoch = \"{EPOCH}\""), ""))
        .unwrap()
        .replace(
            "[output]",
            "[metrics]\ncollision_distance_m = 150.0\n[output]",
        );
    let input = write(d.path(), "c.toml", &text);
    let out = d.path().join("out");
    let o = cli(
        "run",
        &input,
        &out,
        &["--keep-trajectories", "--frame", "eci", "--czml", "-q"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("swarm.czml")).unwrap()).unwrap();
    let packets = doc.as_array().unwrap();
    assert_eq!(packets.len(), 8, "the document, the chief and 6 deputies");
    let epoch = RunEpoch::parse(EPOCH).unwrap();
    let chief_rows = rows(&out.join("chief.csv"));
    let t_end = chief_rows.last().unwrap()[0];
    assert_eq!(
        packets[0]["clock"]["interval"].as_str().unwrap(),
        format!("{}/{}", epoch.iso_utc(0.0), epoch.iso_utc(t_end))
    );
    let numbers = |p: &serde_json::Value| -> Vec<f64> {
        p["position"]["cartesian"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    // The same f64 as chief.csv and states.csv: both are written in their shortest form.
    let chief = numbers(&packets[1]);
    for (k, row) in chief_rows.iter().enumerate() {
        assert_eq!(&chief[4 * k..4 * k + 4], &row[..4]);
    }
    let state_rows = rows(&out.join("states.csv"));
    let deputies_csv = std::fs::read_to_string(out.join("deputies.csv")).unwrap();
    let mut collided = 0;
    for j in 0..6 {
        let p = &packets[2 + j];
        assert_eq!(p["id"], format!("deputy_{j}"));
        let c = numbers(p);
        let mine: Vec<&Vec<f64>> = state_rows.iter().filter(|r| r[1] == j as f64).collect();
        assert_eq!(c.len(), 4 * mine.len());
        for (k, row) in mine.iter().enumerate() {
            assert_eq!(c[4 * k], row[0]);
            assert_eq!(&c[4 * k + 1..4 * k + 4], &row[2..5]);
        }
        let colour = &p["point"]["color"];
        // deputies.csv: first_collision_s is column 9, empty when none.
        let line = deputies_csv.lines().nth(j + 1).unwrap();
        let first = line.split(',').nth(9).unwrap().to_string();
        if first.is_empty() {
            assert_eq!(colour["rgba"][0], 0, "deputy {j} never collides: cyan");
        } else {
            collided += 1;
            let t: f64 = first.parse().unwrap();
            let turns = if t > 0.0 { &colour[1] } else { colour };
            assert_eq!(turns["rgba"][0], 255, "deputy {j}");
            if t > 0.0 {
                let at = epoch.iso_utc(t);
                assert!(turns["interval"].as_str().unwrap().starts_with(&at));
            }
        }
    }
    assert!(
        collided > 0,
        "X = 150 m makes some deputies collide:\n{deputies_csv}"
    );
}
