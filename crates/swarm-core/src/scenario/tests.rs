use super::*;
use crate::constants::R_EARTH_M;
use crate::plan::{window_samples, PropagatePlan};
use crate::propagation::DeputyStepper;

const MINIMAL: &str = r#"
[chief]
altitude_km = 500.0
eccentricity = 0.0
inclination_deg = 45.0
raan_deg = 0.0
arg_perigee_deg = 0.0
true_anomaly_deg = 45.0
[dynamics]
model = "j2"
[integrator]
method = "dop853"
rtol = 1e-12
atol = 1e-9
[output]
orbits = 10.0
samples_per_orbit = 60
[[deputy]]
position_m = [100.0, -250.0, 40.0]
velocity_m_s = [0.0, -0.22, 0.0]
"#;

fn err(text: &str) -> ScenarioError {
    parse_scenario(text).expect_err("the scenario should be rejected")
}

#[test]
fn the_contract_example_parses_and_prepares() {
    let s = parse_scenario(MINIMAL).unwrap();
    let p = PropagatePlan::new(&s).unwrap();
    let times = p.times();
    assert_eq!(times.len(), 601);
    assert_eq!(times.at(0), 0.0);
    assert!((times.at(600) - 10.0 * p.period_s()).abs() < 1e-9);
    assert_eq!(
        p.problem.deputies0,
        vec![[100.0, -250.0, 40.0, 0.0, -0.22, 0.0]]
    );
    assert!((p.problem.chief0[0] - (R_EARTH_M + 500e3)).abs() < 1e-6);
}

#[test]
fn errors_name_the_key() {
    let cases: Vec<(String, &str)> = vec![
        (
            MINIMAL.replace("eccentricity = 0.0", "eccentricity = 1.2"),
            "chief.eccentricity",
        ),
        (
            MINIMAL.replace("eccentricity = 0.0", "eccentricity = nan"),
            "chief.eccentricity",
        ),
        (
            MINIMAL.replace("eccentricity = 0.0", "eccentricity = 0.5"),
            "chief.eccentricity",
        ),
        (
            MINIMAL.replace("rtol = 1e-12", "rtol = -1e-12"),
            "integrator.rtol",
        ),
        (
            MINIMAL.replace("atol = 1e-9", "atol = -1.0"),
            "integrator.atol",
        ),
        (
            MINIMAL.replace("altitude_km = 500.0", "altitude = 500.0"),
            "chief",
        ),
        (
            MINIMAL.replace("model = \"j2\"", "model = \"j3\""),
            "dynamics.model",
        ),
        (
            MINIMAL.replace("method = \"dop853\"", "method = \"euler\""),
            "integrator.method",
        ),
        (
            MINIMAL.replace("orbits = 10.0", "orbits = 0.0"),
            "output.orbits",
        ),
        (
            MINIMAL.replace(
                "position_m = [100.0, -250.0, 40.0]",
                "position_m = [100.0, nan, 40.0]",
            ),
            "deputy[0].position_m[1]",
        ),
        (
            MINIMAL.replace(
                "position_m = [100.0, -250.0, 40.0]",
                "position_m = [100.0, 40.0]",
            ),
            "deputy[0].position_m",
        ),
        (format!("{MINIMAL}\n[swarmm]\nx = 1\n"), ""),
    ];
    for (text, key) in cases {
        let e = err(&text);
        assert!(e.key.starts_with(key), "expected key {key:?}, got {e}");
        let line = e.to_string();
        assert!(!line.contains('\n'), "multi-line error: {line}");
        assert!(!line.is_empty());
    }
}

#[test]
fn propagate_needs_deputies_and_no_swarm() {
    let none = parse_scenario(&MINIMAL.replace(
        "[[deputy]]\nposition_m = [100.0, -250.0, 40.0]\nvelocity_m_s = [0.0, -0.22, 0.0]\n",
        "",
    ))
    .unwrap();
    assert_eq!(PropagatePlan::new(&none).unwrap_err().key, "deputy");
    let both = parse_scenario(&format!("{MINIMAL}\n[swarm]\ndeputies = 3\n")).unwrap();
    assert_eq!(PropagatePlan::new(&both).unwrap_err().key, "swarm");
}

#[test]
fn unknown_keys_are_named() {
    let e = err(&MINIMAL.replace("altitude_km = 500.0", "altitude_kmm = 500.0"));
    assert!(e.to_string().contains("altitude_kmm"), "{e}");
    let e = err(&format!("{MINIMAL}\n[swarmm]\nx = 1\n"));
    assert!(e.to_string().contains("swarmm"), "{e}");
}

#[test]
fn perigee_below_surface_is_rejected() {
    let e = err(&MINIMAL.replace("eccentricity = 0.0", "eccentricity = 0.1"));
    assert_eq!(e.key, "chief.eccentricity");
    assert!(e.message.contains("perigee"), "{e}");
}

#[test]
fn drag_defaults_and_chief_mean() {
    let text = MINIMAL.replace("model = \"j2\"", "model = \"j2_drag\"")
        + "[[deputy]]\nposition_m = [0.0, 10.0, 0.0]\nmass_kg = 0.2\n";
    let s = parse_scenario(&text).unwrap();
    let p = PropagatePlan::new(&s).unwrap();
    let [b0, b1] = p.problem.deputy_half_cd_a_over_m_m2_kg[..] else {
        panic!("two deputies")
    };
    assert!((b0 - 0.11).abs() < 1e-12);
    assert!((b1 - 0.055).abs() < 1e-12);
    // The chief flies the deputies' mean (Morgan et al., Section V.A).
    let chief = p.problem.chief_dynamics.drag.unwrap();
    assert!((chief.half_cd_a_over_m_m2_kg - 0.5 * (b0 + b1)).abs() < 1e-15);
}

#[test]
fn window_size_bounds_memory() {
    assert_eq!(window_samples(60, 500), 60);
    assert_eq!(window_samples(60, 10_000), 60);
    assert_eq!(window_samples(60, 100_000), 6);
    assert_eq!(window_samples(60, 10_000_000), 1);
}

/// A deployed-swarm scenario (`run`) for the `[maneuvers]` and drag-spread checks.
fn swarm_run(model: &str, extra: &str) -> String {
    format!(
        "[dynamics]\nmodel = \"{model}\"\n[swarm]\ndeputies = 10\n[guidance]\nlaw = \"eq41\"\n{extra}"
    )
}

#[test]
fn bad_maneuver_tables_name_the_key() {
    let cases = [
        (
            swarm_run("j2", "[maneuvers]\nlaw = \"eq99\"\n"),
            "maneuvers.law",
            "unknown guidance law",
        ),
        (
            swarm_run("j2", "[maneuvers]\nlaw = \"none\"\n"),
            "maneuvers.law",
            "no burn",
        ),
        (
            swarm_run(
                "j2",
                "[maneuvers]\nschedule = \"interval\"\ninterval_orbits = -1.0\n",
            ),
            "maneuvers.interval_orbits",
            ">= 0.001",
        ),
        (
            swarm_run("j2", "[maneuvers]\nschedule = \"interval\"\n"),
            "maneuvers.interval_orbits",
            "is required",
        ),
        (
            swarm_run("j2", "[maneuvers]\nevery_orbits = 0\n"),
            "maneuvers.every_orbits",
            "1 to 1000000",
        ),
        (
            swarm_run("j2", "[maneuvers]\nevery_orbits = -2\n"),
            "maneuvers.every_orbits",
            "1 to 1000000",
        ),
        (
            swarm_run("j2", "[maneuvers]\ntheta_deg = [0.0, 400.0]\n"),
            "maneuvers.theta_deg[1]",
            "0 <= theta < 360",
        ),
        (
            swarm_run("j2", "[maneuvers]\ntheta_deg = []\n"),
            "maneuvers.theta_deg",
            "1 to 360",
        ),
        (
            swarm_run("j2", "[maneuvers]\ninterval_orbits = 2.0\n"),
            "maneuvers.interval_orbits",
            "does not apply",
        ),
        (
            swarm_run("j2", "[maneuvers]\nschedule = \"sometimes\"\n"),
            "maneuvers.schedule",
            "unknown variant",
        ),
        (
            swarm_run("j2", "[maneuvers]\nperiod = 3.0\n"),
            "maneuvers.period",
            "unknown field",
        ),
        (
            swarm_run("j2", "[maneuvers]\n").replace(
                "model = \"j2\"",
                "model = \"j2\"\nformulation = \"inertial\"",
            ),
            "maneuvers",
            "relative",
        ),
        // Eq. 41's -n z tan(theta) diverges at theta = 90 deg: refused unless capped.
        (
            swarm_run("j2", "[maneuvers]\ntheta_deg = [0.0, 90.0]\n"),
            "maneuvers.theta_deg[1]",
            "diverges",
        ),
        (
            swarm_run(
                "j2",
                "[maneuvers]\nschedule = \"interval\"\ninterval_orbits = 1.0\n",
            ),
            "maneuvers.schedule",
            "guidance.tan_theta0_limit",
        ),
        // A drag spread needs a model with drag.
        (
            swarm_run("j2", "[drag]\ncd_sigma = 0.1\n"),
            "drag.cd_sigma",
            "j2_drag",
        ),
        (
            swarm_run("j2_drag", "[drag]\nmass_sigma_kg = 0.2\n"),
            "drag.mass_sigma_kg",
            "half the mean",
        ),
        (
            swarm_run("j2_drag", "[drag]\narea_sigma_m2 = -0.001\n"),
            "drag.area_sigma_m2",
            ">= 0",
        ),
    ];
    for (text, key, words) in cases {
        let e = err(&text);
        assert_eq!(e.key, key, "{text}: {e}");
        assert!(e.to_string().contains(words), "{key}: {e}");
    }
    // With the cap, or with a law without the tan term, the same schedules are accepted.
    for text in [
        swarm_run(
            "j2",
            "tan_theta0_limit = 1.0\n[maneuvers]\ntheta_deg = [90.0]\n",
        ),
        swarm_run(
            "j2",
            "tan_theta0_limit = 1.0\n[maneuvers]\nschedule = \"interval\"\ninterval_orbits = 1.0\n",
        ),
        swarm_run("j2", "[maneuvers]\nlaw = \"eq14\"\ntheta_deg = [90.0]\n"),
    ] {
        parse_scenario(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
    }
    // [maneuvers] belongs to `run`.
    let p = parse_scenario(&format!("{MINIMAL}\n[maneuvers]\n")).unwrap();
    assert_eq!(PropagatePlan::new(&p).unwrap_err().key, "maneuvers");
}

/// `integrator.deputy_stepper = "adams_pece"`: steps per sample chosen from the stability limit
/// (one for the circular nominal chief at 60 samples per orbit, more for an eccentric one or
/// coarser samples), a too-small explicit value and every bad key rejected by name.
#[test]
fn adams_settings_are_chosen_and_checked() {
    let adams = |extra: &str| {
        MINIMAL.replace(
            "atol = 1e-9",
            &format!("atol = 1e-9\ndeputy_stepper = \"adams_pece\"\n{extra}"),
        )
    };
    let stepper = |text: &str| {
        parse_scenario(text)
            .and_then(|s| PropagatePlan::new(&s))
            .map(|p| p.shared.settings.deputy_stepper)
    };
    assert_eq!(
        stepper(&adams("")).unwrap(),
        DeputyStepper::AdamsPece {
            order: 10,
            steps_per_sample: 1
        }
    );
    // The default, `auto`: Adams at DOP853 with relative dynamics, with steps that meet the
    // tolerance (two per sample at rtol 1e-12, one at 1e-10); the method otherwise.
    assert_eq!(
        stepper(MINIMAL).unwrap(),
        DeputyStepper::AdamsPece {
            order: 10,
            steps_per_sample: 2
        }
    );
    assert_eq!(
        stepper(&MINIMAL.replace("rtol = 1e-12", "rtol = 1e-10")).unwrap(),
        DeputyStepper::AdamsPece {
            order: 10,
            steps_per_sample: 1
        }
    );
    for other in [
        MINIMAL.replace("atol = 1e-9", "atol = 1e-9\ndeputy_stepper = \"method\""),
        MINIMAL.replace("method = \"dop853\"", "method = \"rk45\""),
        MINIMAL.replace(
            "model = \"j2\"",
            "model = \"j2\"\nformulation = \"inertial\"",
        ),
    ] {
        assert_eq!(stepper(&other).unwrap(), DeputyStepper::Method, "{other}");
    }
    // h omega = 2 pi / 20 = 0.31 needs 3 steps of order 10 (limit 0.144, 3/4 of it 0.108).
    let coarse = adams("").replace("samples_per_orbit = 60", "samples_per_orbit = 20");
    assert_eq!(
        stepper(&coarse).unwrap(),
        DeputyStepper::AdamsPece {
            order: 10,
            steps_per_sample: 3
        }
    );
    // e = 0.05: perigee rate 1.11 n, h omega 0.116.
    let eccentric = adams("").replace("eccentricity = 0.0", "eccentricity = 0.05");
    match stepper(&eccentric).unwrap() {
        DeputyStepper::AdamsPece {
            steps_per_sample, ..
        } => assert_eq!(steps_per_sample, 2),
        other => panic!("{other:?}"),
    }
    let e = stepper(&eccentric.replace(
        "deputy_stepper",
        "adams_steps_per_sample = 1\ndeputy_stepper",
    ))
    .unwrap_err();
    assert_eq!(e.key, "integrator.adams_steps_per_sample");
    assert!(e.to_string().contains(">= 2"), "{e}");
    for (text, key) in [
        (adams("adams_order = 4"), "integrator.adams_order"),
        (adams("adams_order = 12"), "integrator.adams_order"),
        (
            adams("adams_steps_per_sample = 0"),
            "integrator.adams_steps_per_sample",
        ),
        (
            MINIMAL.replace("atol = 1e-9", "atol = 1e-9\ndeputy_stepper = \"adams\""),
            "integrator.deputy_stepper",
        ),
        (
            adams("").replace(
                "model = \"j2\"",
                "model = \"j2\"\nformulation = \"inertial\"",
            ),
            "integrator.deputy_stepper",
        ),
    ] {
        let e = stepper(&text).unwrap_err();
        assert!(e.key.starts_with(key), "expected key {key:?}, got {e}");
        assert!(!e.to_string().contains('\n'), "multi-line error: {e}");
    }
    let reburns = swarm_run(
        "j2",
        "[integrator]\ndeputy_stepper = \"adams_pece\"\n[maneuvers]\nlaw = \"eq41\"\n",
    );
    // `auto` keeps the method for re-burns every orbit, takes Adams for one per 3 orbits.
    let run_stepper = |extra: &str| {
        parse_scenario(&swarm_run(
            "j2",
            &format!("[integrator]\nrtol = 1e-10\n{extra}"),
        ))
        .and_then(|s| crate::plan::RunPlan::new(&s))
        .map(|p| p.shared.settings.deputy_stepper)
        .unwrap()
    };
    let every = |m: u32| format!("[maneuvers]\nlaw = \"eq41\"\nevery_orbits = {m}\n");
    assert_eq!(run_stepper(&every(1)), DeputyStepper::Method);
    assert_eq!(run_stepper(&every(2)), DeputyStepper::Method);
    assert!(matches!(
        run_stepper(&every(3)),
        DeputyStepper::AdamsPece { .. }
    ));
    assert!(matches!(run_stepper(""), DeputyStepper::AdamsPece { .. }));
    // Re-burns restart the Adams history after each burn (propagation/block.rs).
    let plan = parse_scenario(&reburns).and_then(|s| crate::plan::RunPlan::new(&s));
    assert!(matches!(
        plan.unwrap().shared.settings.deputy_stepper,
        DeputyStepper::AdamsPece { .. }
    ));
}

#[test]
fn an_integer_beyond_64_bits_names_its_key_and_value() {
    let e = err(&swarm_run("j2", "").replace("deputies = 10", "seed = 99999999999999999999"));
    assert_eq!(e.key, "swarm.seed", "{e}");
    assert!(
        e.message.contains("99999999999999999999") && e.message.contains("9223372036854775807"),
        "{e}"
    );
    // In an array of tables the key carries the table's index.
    let two =
        format!("{MINIMAL}[[deputy]]\nposition_m = [1.0, 2.0, 3.0]\ncd = 18446744073709551616\n");
    assert_eq!(err(&two).key, "deputy[1].cd");
    // At the top level, without a table.
    let top = format!("deputies = 18446744073709551616 # comment\n{MINIMAL}");
    let e = err(&top);
    assert_eq!(e.key, "deputies", "{e}");
    assert!(
        e.message.contains("= 18446744073709551616 is out of range"),
        "{e}"
    );
}

#[test]
fn orbits_beyond_the_hill_sphere_are_refused() {
    let alt = |v: &str| err(&MINIMAL.replace("altitude_km = 500.0", v));
    let e = alt("altitude_km = 1e9");
    assert_eq!(e.key, "chief.altitude_km");
    assert!(e.message.contains("Hill sphere"), "{e}");
    assert_eq!(alt("altitude_km = -7000.0").key, "chief.altitude_km");
    assert_eq!(
        alt("semi_major_axis_km = 2e6").key,
        "chief.semi_major_axis_km"
    );
    // An apogee pushed out by the eccentricity names the eccentricity.
    let e = err(&MINIMAL
        .replace("altitude_km = 500.0", "altitude_km = 900000.0")
        .replace("eccentricity = 0.0", "eccentricity = 0.9"));
    assert_eq!(e.key, "chief.eccentricity");
    assert!(e.message.contains("apogee"), "{e}");
    // The Moon's distance is still allowed.
    parse_scenario(&MINIMAL.replace("altitude_km = 500.0", "altitude_km = 378000.0")).unwrap();
}

#[test]
fn an_initial_burn_where_tan_theta0_diverges_is_refused() {
    let at = |nu: f64, extra: &str| {
        parse_scenario(&format!(
            "[chief]\ntrue_anomaly_deg = {nu}\n{}",
            swarm_run("j2", extra)
        ))
    };
    for nu in [90.0, 270.0, 85.0, 95.0] {
        let e = at(nu, "").unwrap_err();
        assert_eq!(e.key, "chief.true_anomaly_deg", "{e}");
        assert!(e.message.contains("tan(theta0)"), "{e}");
    }
    // The re-burns' limit: |tan| <= 10 (5.71 deg from 90) passes, as do laws without the term
    // and a capped term.
    at(84.0, "").unwrap();
    at(90.0, "tan_theta0_limit = 1.0\n").unwrap();
    parse_scenario(&format!(
        "[chief]\ntrue_anomaly_deg = 90.0\n{}",
        swarm_run("j2", "").replace("eq41", "eq13")
    ))
    .unwrap();
    // The argument of latitude is arg_perigee + true anomaly.
    let e = parse_scenario(&format!(
        "[chief]\neccentricity = 0.01\narg_perigee_deg = 60.0\ntrue_anomaly_deg = 30.0\n{}",
        swarm_run("j2", "")
    ))
    .unwrap_err();
    assert_eq!(e.key, "chief.true_anomaly_deg");
}

#[test]
fn steps_that_cannot_finish_are_refused_by_name() {
    let plan = |integrator: &str, orbits: f64| {
        let text = MINIMAL
            .replace("method = \"dop853\"", integrator)
            .replace("orbits = 10.0", &format!("orbits = {orbits}"));
        // The plan itself is not kept: a failing assertion must not print 10^6 orbits of
        // sample times.
        parse_scenario(&text).and_then(|s| PropagatePlan::new(&s).map(|_| ()))
    };
    let e = plan("method = \"rk4\"\nstep_s = 1e-6", 10.0).unwrap_err();
    assert_eq!(e.key, "integrator.step_s");
    assert!(e.message.contains("steps per orbit"), "{e}");
    let e = plan("method = \"dop853\"\nh_max_s = 1e-3", 10.0).unwrap_err();
    assert_eq!(e.key, "integrator.h_max_s");
    // 0.5 s steps: 11,354 per orbit, fine for 10 orbits, too many in all for 10^6 orbits.
    plan("method = \"rk4\"\nstep_s = 0.5", 10.0).unwrap();
    let e = plan("method = \"rk4\"\nstep_s = 0.5", 1e6).unwrap_err();
    assert!(e.message.contains("in the run"), "{e}");
    // The smallest step named is allowed.
    plan("method = \"rk4\"\nstep_s = 0.0057", 10.0).unwrap();
}

/// `drag.atmosphere = "nrlmsise00"`: needs the epoch, checks the space weather's ranges, takes
/// `[drag.space_weather]` only with NRLMSISE-00, builds the run's clock from the epoch, and is
/// refused by `track`.
#[test]
fn nrlmsise00_needs_an_epoch_and_checks_the_space_weather() {
    use crate::atmosphere::Atmosphere;
    let nrl = |chief: &str, weather: &str| {
        format!(
            "[chief]\n{chief}\n{}[drag]\natmosphere = \"nrlmsise00\"\n{weather}",
            swarm_run("j2_drag", "")
        )
    };
    let epoch = "epoch = \"2024-12-31T18:00:00 UTC\"";
    for (text, key, says) in [
        (nrl("", ""), "drag.atmosphere", "needs chief.epoch"),
        (
            nrl(epoch, "[drag.space_weather]\nf107_sfu = 20.0\n"),
            "drag.space_weather.f107_sfu",
            "50 to 400",
        ),
        (
            nrl(epoch, "[drag.space_weather]\nap = 401.0\n"),
            "drag.space_weather.ap",
            "0 to 400",
        ),
        (
            nrl(epoch, "[drag.space_weather]\nf10 = 1.0\n"),
            "drag.space_weather.f10",
            "unknown field",
        ),
        (
            nrl(epoch, "[drag.space_weather]\nap = 4.0\n")
                .replace("\"nrlmsise00\"", "\"exponential\""),
            "drag.space_weather",
            "nrlmsise00",
        ),
    ] {
        let e = err(&text);
        assert_eq!(e.key, key, "{text}: {e}");
        assert!(e.to_string().contains(says), "{text}: {e}");
    }
    // Without drag in the model the atmosphere is not used, and needs no epoch.
    assert!(parse_scenario(&nrl("", "").replace("j2_drag", "j2")).is_ok());
    let s = parse_scenario(&nrl(epoch, "[drag.space_weather]\nf107_sfu = 70.0\n")).unwrap();
    let drag = s.drag.as_ref().unwrap();
    let epoch = s.chief.run_epoch().unwrap().unwrap();
    let Atmosphere::Nrlmsise00(th) = drag.atmosphere(Some(&epoch)).unwrap() else {
        panic!("NRLMSISE-00")
    };
    // 2024 is a leap year: 31 December is day 366, and 18:00 is 0.75 of it.
    assert_eq!(th.clock.day_of_year0, 366.75);
    assert_eq!(th.clock.days_in_year, 366.0);
    assert_eq!(
        th.clock.earth_rotation_angle0_rad,
        epoch.earth_rotation_angle_rad(0.0)
    );
    assert_eq!(th.weather.f107_sfu, 70.0);
    assert_eq!(th.weather.f107a_sfu, 150.0);
}

/// `output.time_utc` needs the epoch, and belongs to the commands that write trajectories.
#[test]
fn time_utc_needs_an_epoch() {
    let e = err(&swarm_run("j2", "[output]\ntime_utc = true\n"));
    assert_eq!(e.key, "output.time_utc");
    assert!(e.to_string().contains("needs chief.epoch"), "{e}");
    let with_epoch = format!(
        "[chief]\nepoch = \"2025-03-01T12:00:00 UTC\"\n{}",
        swarm_run("j2", "[output]\ntime_utc = true\n")
    );
    let s = parse_scenario(&with_epoch).unwrap();
    assert_eq!(s.output.time_utc, Some(true));
}
