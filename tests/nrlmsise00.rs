//! NRLMSISE-00 (`swarm_model::atmosphere::nrlmsise00`) against NRL's Fortran as the PyPI
//! package pymsis runs it (version 0): `tests/reference/nrlmsise00_pymsis.csv`, written by
//! `tests/reference/nrlmsise00_pymsis.py`, altitudes 100-1000 km, latitudes -80 to 85 deg, the
//! local solar time around the day, four seasons, quiet to stormy activity.
//!
//! Tolerances: pymsis computes in single precision (7 digits), and the model's own inputs are
//! rounded there (the constants of its Fortran REAL code); a faithful implementation in double
//! precision therefore agrees to a few parts in 1e6, not to the last bit (measured: 3e-6 in
//! mass density, 5e-7 in temperature, 2e-5 in any species). The acceptance is 1 % in
//! total mass density; the test holds the mass density and temperature to 2e-5 and every
//! species to 1e-4 where it is above 1e-20 of the total (smaller ones are below single
//! precision's reach in the sum): 500 times tighter, so that a wrong term (0.6 % in He at
//! 200 km from one comparison written `<` instead of `<=`) fails it.

use swarm_model::atmosphere::nrlmsise00::{evaluate, Composition, Conditions};

struct Row {
    conditions: Conditions,
    reference: [f64; 10],
}

fn fixture() -> Vec<Row> {
    let text = include_str!("reference/nrlmsise00_pymsis.csv");
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().expect("a number"))
            .collect();
        assert_eq!(v.len(), 18, "{line}");
        let (ut_s, lon_deg) = (v[1], v[4]);
        rows.push(Row {
            conditions: Conditions {
                day_of_year: v[0],
                ut_s,
                alt_km: v[2],
                lat_deg: v[3],
                lon_deg,
                // pymsis's local solar time: universal time plus longitude, unwrapped.
                lst_h: ut_s / 3600.0 + lon_deg / 15.0,
                f107_sfu: v[5],
                f107a_sfu: v[6],
                ap: v[7],
            },
            reference: v[8..18].try_into().expect("ten outputs"),
        });
    }
    rows
}

fn outputs(c: &Composition) -> [f64; 10] {
    [
        c.mass_density_kg_m3,
        c.temperature_k,
        c.he_m3,
        c.o_m3,
        c.n2_m3,
        c.o2_m3,
        c.ar_m3,
        c.h_m3,
        c.n_m3,
        c.anomalous_o_m3,
    ]
}

const NAMES: [&str; 10] = [
    "mass density",
    "temperature",
    "He",
    "O",
    "N2",
    "O2",
    "Ar",
    "H",
    "N",
    "anomalous O",
];

#[test]
fn matches_pymsis_on_the_fixture_grid() {
    let rows = fixture();
    assert!(rows.len() > 1000);
    let mut worst = [(0.0f64, 0usize); 10];
    for (k, row) in rows.iter().enumerate() {
        let ours = outputs(&evaluate(&row.conditions));
        // Number density of the whole gas, for the species' floor.
        let total: f64 = row.reference[2..].iter().sum();
        for q in 0..10 {
            let (a, b) = (ours[q], row.reference[q]);
            if q >= 2 && b < 1e-20 * total {
                continue;
            }
            let rel = ((a - b) / b).abs();
            assert!(
                rel.is_finite(),
                "{} at {:?}: ours {a:e}, pymsis {b:e}",
                NAMES[q],
                row.conditions
            );
            if rel > worst[q].0 {
                worst[q] = (rel, k);
            }
        }
    }
    for q in 0..10 {
        let (rel, k) = worst[q];
        println!(
            "{:>12}: worst relative difference {rel:.2e} at {:?}",
            NAMES[q], rows[k].conditions
        );
        let tolerance = if q < 2 { 2e-5 } else { 1e-4 };
        assert!(
            rel < tolerance,
            "{}: {rel:e} at {:?}: ours {:e}, pymsis {:e}",
            NAMES[q],
            rows[k].conditions,
            outputs(&evaluate(&rows[k].conditions))[q],
            rows[k].reference[q]
        );
    }
}
