//! The no_std flight library embeds: `examples/flight-ffi` (swarm-model, `#![no_std]`,
//! `panic = "abort"`, its own panic handler) builds as a static library, a C program links it
//! through the checked-in header `include/swarm_flight.h`, no panic machinery is reachable in
//! the linked program, and every number the C program gets equals swarm-model's own.
//!
//! The library is built by a nested `cargo build` into `<target dir>/flight-ffi` (it is its own
//! workspace: in this one swarm-model would get `std`), and the C program by `cc`. The numbers
//! come from `libm` in the library and from the host's math library here: they agree to
//! [`LIBM_RTOL`].

use std::path::{Path, PathBuf};
use std::process::Command;
use swarm_model::atmosphere::Atmosphere;
use swarm_model::dynamics::{
    ChiefDynamics, Drag, DragVelocity, Gravity, GravityField, RelativeDrag, RelativeModel,
};
use swarm_model::guidance::reburn::BurnLaw;
use swarm_model::guidance::{GuidanceLaw, GuidanceOptions};

/// The library's sin, cos, exp and atan (libm, musl's algorithms) and the host's may differ by
/// an ulp; through the models' formulas that is below 1e-13 relative. On this project's x86-64
/// Linux machines they agree exactly (the test prints the largest difference: 0); 1e-12 leaves
/// room for other hosts' math libraries.
const LIBM_RTOL: f64 = 1e-12;

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// `<target dir>/flight-ffi`: next to this test's own build (which follows CARGO_TARGET_DIR).
fn scratch() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    // .../<target>/<profile>/deps/flight_ffi-<hash>
    let target = exe.ancestors().nth(3).unwrap().to_path_buf();
    target.join("flight-ffi")
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Builds the library and the C program; returns the program's path.
fn build() -> PathBuf {
    let root = repository();
    let ffi = root.join("examples/flight-ffi");
    let dir = scratch();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    run(Command::new(cargo)
        .args(["build", "--release", "--locked", "--manifest-path"])
        .arg(ffi.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&dir)
        .env_remove("RUSTFLAGS"));
    let lib = dir.join("release/libswarm_flight.a");
    let exe = dir.join("link_check");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    run(Command::new(cc)
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-I"])
        .arg(ffi.join("include"))
        .arg(ffi.join("tests/link_check.c"))
        .arg(&lib)
        .args(["-lm", "-Wl,--gc-sections", "-o"])
        .arg(&exe));
    exe
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace()
        .map(|w| w.parse().unwrap_or_else(|_| panic!("not a number: {w}")))
        .collect()
}

fn models(m: usize) -> (ChiefDynamics, RelativeModel) {
    let j2 = GravityField::earth(Gravity::J2);
    let atmosphere = Atmosphere::ExponentialSmooth;
    match m {
        0 => {
            let field = GravityField::earth(Gravity::Kepler);
            (
                ChiefDynamics { field, drag: None },
                RelativeModel { field, drag: None },
            )
        }
        1 => (
            ChiefDynamics {
                field: j2,
                drag: None,
            },
            RelativeModel {
                field: j2,
                drag: None,
            },
        ),
        _ => (
            ChiefDynamics {
                field: j2,
                drag: Some(Drag {
                    half_cd_a_over_m_m2_kg: 0.11,
                    atmosphere,
                }),
            },
            RelativeModel {
                field: j2,
                drag: Some(RelativeDrag {
                    atmosphere,
                    velocity: DragVelocity::Exact,
                }),
            },
        ),
    }
}

fn six(v: &[f64]) -> [f64; 6] {
    std::array::from_fn(|k| v[k])
}

/// Largest relative difference of `got` from `want`, relative to the larger of each value and
/// `floor` (components that are rounding noise around zero, like a circular chief's r'', are
/// compared on the scale of their terms).
fn worst(got: &[f64], want: &[f64], floor: f64) -> f64 {
    assert_eq!(got.len(), want.len());
    got.iter()
        .zip(want)
        .map(|(g, w)| (g - w).abs() / w.abs().max(floor))
        .fold(0.0, f64::max)
}

#[test]
fn the_no_std_library_links_into_c_and_matches_swarm_model() {
    let exe = build();
    // No panic is reachable from any exported function: the linker keeps nothing of the panic
    // machinery (with --gc-sections it drops every section nothing refers to).
    let symbols = run(Command::new("nm").arg(&exe));
    for forbidden in [
        "panicking",
        "panic_fmt",
        "panic_bounds",
        "rust_begin_unwind",
    ] {
        assert!(
            !symbols.contains(forbidden),
            "the linked program holds `{forbidden}`: a panic is reachable"
        );
    }

    let output = run(&mut Command::new(&exe));
    let mut seen = std::collections::BTreeMap::<&str, usize>::new();
    let mut rel = 0.0f64;
    let mut reburn_thetas = Vec::new();
    for line in output.lines() {
        let (head, outputs) = line.split_once(" | ").unwrap_or((line, ""));
        let mut words = head.split_whitespace();
        let name = words.next().unwrap();
        *seen.entry(name).or_default() += 1;
        let rest: Vec<&str> = words.collect();
        if name == "error" {
            let code: i32 = rest[1].parse().unwrap();
            let want = match rest[0] {
                "null" => 1,
                "bad_law" | "bad_model" | "bad_theta" => 2,
                "below_surface" => 3,
                "degenerate" => 4,
                other => panic!("unknown error case {other}"),
            };
            assert_eq!(code, want, "{line}");
            continue;
        }
        let status: i32 = rest[0].parse().unwrap();
        assert_eq!(status, 0, "{line}");
        let inputs = numbers(&rest[1..].join(" "));
        let got = numbers(outputs);
        match name {
            "chief_derivative" => {
                let (chief, _) = models(inputs[0] as usize);
                let f = chief.frame(&six(&inputs[1..7])).unwrap();
                rel = rel.max(worst(&got, &f.xdot, 1e-9));
            }
            "relative_derivative" => {
                let (chief, relative) = models(inputs[0] as usize);
                let half_b = inputs[1];
                let f = chief.frame(&six(&inputs[2..8])).unwrap();
                let s = six(&inputs[8..14]);
                let a = relative.acceleration(&f, half_b, &s).unwrap();
                let want = [s[3], s[4], s[5], a[0], a[1], a[2]];
                rel = rel.max(worst(&got, &want, 1e-9));
            }
            "burn" | "reburn_decide" => {
                let (law, chief_at) = if name == "burn" {
                    (GuidanceLaw::ALL[inputs[0] as usize], 1)
                } else {
                    // reburn_decide <status> <due> <wrapped theta> <chief> <deputy>
                    assert_eq!(inputs[0], 1.0, "{line}");
                    reburn_thetas.push(inputs[2 + 5]);
                    (GuidanceLaw::J2EnergyMatching, 2)
                };
                let (chief, relative) = models(1);
                let f = chief.frame(&six(&inputs[chief_at..chief_at + 6])).unwrap();
                let burn = BurnLaw {
                    law,
                    options: GuidanceOptions::default(),
                    field: relative.field,
                };
                let b = burn
                    .burn(&f, &six(&inputs[chief_at + 6..chief_at + 12]))
                    .unwrap();
                let mut want = b.velocity_m_s.to_vec();
                want.extend(b.delta_v.vector_m_s);
                rel = rel.max(worst(&got, &want, 1e-9));
            }
            "reburn_schedule_init" => {}
            other => panic!("unknown line {other}"),
        }
    }
    assert!(
        rel <= LIBM_RTOL,
        "the library's numbers differ from swarm-model's by {rel:e} relative"
    );
    eprintln!("largest difference of the C program's numbers from swarm-model's: {rel:e}");
    assert_eq!(seen.get("chief_derivative"), Some(&3));
    assert_eq!(seen.get("relative_derivative"), Some(&12));
    assert_eq!(seen.get("burn"), Some(&8));
    assert_eq!(seen.get("error"), Some(&6));
    // Two orbits from theta = 45 deg in 0.01 rad steps cross theta = k pi four times; each burn
    // comes at the first step at or after its crossing.
    assert_eq!(reburn_thetas.len(), 4, "{reburn_thetas:?}");
    for (k, theta) in reburn_thetas.iter().enumerate() {
        let crossing = (k + 1) as f64 * std::f64::consts::PI;
        assert!(
            *theta >= crossing && *theta < crossing + 0.01 + 1e-12,
            "burn {k} at theta {theta}"
        );
    }
}
