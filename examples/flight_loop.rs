//! A deputy's on-board loop at 1 Hz, written against `swarm-model` alone: each second it reads
//! the chief's ECI state from a feed, keeps its own LVLH state, looks one tick ahead for the
//! chief's crossings of the scheduled arguments of latitude (Morgan et al., Section V.B:
//! theta = k pi), and fires the re-burn of Eq. 41 at the crossing.
//!
//! The ground side (`swarm-core`) runs the engine on the same scenario, for the burns it writes
//! to burns.csv, and serves the feed: the engine's own chief ephemeris, sampled once a second
//! and turned into ECI states.
//!
//! ```text
//! cargo run --release -p swarm-tests --example flight_loop -- [SCENARIO.toml] [ORBITS] [DEPUTY...]
//! ```
//! (default: examples/multiburn.toml, 5 orbits, deputies 0, 1 and 2). It prints, for every
//! burn of each deputy, the engine's time and delta-V beside the loop's, and the loop's
//! decision evaluated with the engine's states at the engine's burn instant.
//! `tests/flight_loop.rs` pins the agreement.

use std::error::Error;
use swarm_core::experiment::{initial_swarm, run, swarm_problem};
use swarm_core::guidance::BurnSchedule;
use swarm_core::plan::RunPlan;
use swarm_core::propagation::{
    propagate_swarm_with_impulses, run_settings, Burn, ChiefTrack, DeputyDynamics, SwarmProblem,
    Trajectory,
};
use swarm_core::scenario::{parse_scenario, Scenario};
// The on-board side: swarm-model only.
use swarm_model::dynamics::{ChiefDynamics, ChiefFrame, DynamicsError, RelativeModel};
use swarm_model::frames::{eci_to_hybrid, hybrid_to_eci, CartesianState};
use swarm_model::guidance::reburn::{unwrap_angle, BurnLaw, ReburnSchedule};
use swarm_model::roots::brent_root;

/// The loop's tick [s].
pub const TICK_S: f64 = 1.0;

/// Arguments of latitude the on-board schedule holds at most.
pub const MAX_THETAS: usize = 8;

/// Half-width of the bracket of a crossing's time within a tick [s] (the engine's is 1e-7 s).
pub const CROSSING_TOL_S: f64 = 1e-9;

/// A burn as the loop made it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnBoardBurn {
    /// Time [s].
    pub t_s: f64,
    /// The change of the LVLH velocity [m/s].
    pub delta_v_m_s: [f64; 3],
}

/// The on-board state and logic of one deputy: the models, the re-burn law and schedule, its
/// own LVLH state, and the chief's unwrapped argument of latitude at the last tick. Nothing
/// here allocates.
pub struct OnBoard {
    chief: ChiefDynamics,
    relative: RelativeModel,
    half_b_m2_kg: f64,
    law: BurnLaw,
    schedule: ReburnSchedule<MAX_THETAS>,
    theta_rad: f64,
    t_s: f64,
    deputy: [f64; 6],
}

/// The 12-state `[chief hybrid elements, deputy LVLH state]` the loop integrates over a tick.
type Joint = [f64; 12];

impl OnBoard {
    /// A deputy at LVLH state `deputy0` at t = 0 (after the initial burn) with `1/2 C_d A / m`
    /// `half_b_m2_kg`, the chief starting at the unwrapped argument of latitude `theta0_rad`.
    pub fn new(
        chief: ChiefDynamics,
        relative: RelativeModel,
        half_b_m2_kg: f64,
        law: BurnLaw,
        schedule: ReburnSchedule<MAX_THETAS>,
        theta0_rad: f64,
        deputy0: [f64; 6],
    ) -> Self {
        OnBoard {
            chief,
            relative,
            half_b_m2_kg,
            law,
            schedule,
            theta_rad: theta0_rad,
            t_s: 0.0,
            deputy: deputy0,
        }
    }

    /// The chief's hybrid elements from its ECI state, the argument of latitude unwrapped
    /// against the last tick's.
    fn chief_state(&self, chief_eci: &CartesianState) -> [f64; 6] {
        let mut x = eci_to_hybrid(chief_eci);
        x[5] = unwrap_angle(self.theta_rad, x[5]);
        x
    }

    fn derivative(&self, y: &Joint) -> Result<Joint, DynamicsError> {
        let xc = [y[0], y[1], y[2], y[3], y[4], y[5]];
        let d = [y[6], y[7], y[8], y[9], y[10], y[11]];
        let f = self.chief.frame(&xc)?;
        let a = self.relative.acceleration(&f, self.half_b_m2_kg, &d)?;
        let mut out = [0.0; 12];
        out[..6].copy_from_slice(&f.xdot);
        out[6..9].copy_from_slice(&d[3..]);
        out[9..].copy_from_slice(&a);
        Ok(out)
    }

    /// One classical Runge-Kutta step of `h` [s].
    fn rk4(&self, y: &Joint, h: f64) -> Result<Joint, DynamicsError> {
        let stage = |base: &Joint, k: &Joint, c: f64| -> Joint {
            std::array::from_fn(|i| base[i] + c * k[i])
        };
        let k1 = self.derivative(y)?;
        let k2 = self.derivative(&stage(y, &k1, 0.5 * h))?;
        let k3 = self.derivative(&stage(y, &k2, 0.5 * h))?;
        let k4 = self.derivative(&stage(y, &k3, h))?;
        Ok(std::array::from_fn(|i| {
            y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        }))
    }

    /// `y` propagated by `h` [s] in `substeps` equal RK4 steps.
    fn propagate(&self, y: &Joint, h: f64, substeps: usize) -> Result<Joint, DynamicsError> {
        let mut y = *y;
        for _ in 0..substeps {
            y = self.rk4(&y, h / substeps as f64)?;
        }
        Ok(y)
    }

    /// The burn the loop would make with the chief at `chief_eci` and the deputy at `deputy`
    /// (the law only, no schedule), the chief's argument of latitude unwrapped near
    /// `theta_near_rad` as the loop's is after its ticks: its delta-V [m/s].
    ///
    /// # Errors
    /// The law has no finite burn, or the chief's state is degenerate.
    pub fn burn_at(
        &self,
        chief_eci: &CartesianState,
        theta_near_rad: f64,
        deputy: &[f64; 6],
    ) -> Result<[f64; 3], Box<dyn Error>> {
        let mut x = eci_to_hybrid(chief_eci);
        x[5] = unwrap_angle(theta_near_rad, x[5]);
        let f: ChiefFrame = self.chief.frame(&x)?;
        Ok(self.law.burn(&f, deputy)?.delta_v.vector_m_s)
    }

    /// One tick: the chief at `chief_eci` now (from the feed); the deputy is propagated to the
    /// next tick, burning at every scheduled crossing inside the tick. `substeps` RK4 steps
    /// span a tick. Returns the burn made, if any.
    ///
    /// # Errors
    /// A dynamics failure (a re-entry), or a law without a finite burn.
    pub fn tick(
        &mut self,
        chief_eci: &CartesianState,
        substeps: usize,
    ) -> Result<Option<OnBoardBurn>, Box<dyn Error>> {
        let xc = self.chief_state(chief_eci);
        let mut y: Joint = std::array::from_fn(|i| if i < 6 { xc[i] } else { self.deputy[i - 6] });
        let mut done_s = 0.0;
        let mut burn = None;
        // Look a tick ahead: does the chief cross a scheduled argument of latitude?
        let mut ahead = self.propagate(&y, TICK_S, substeps)?;
        while let Some(crossing) = self.schedule.next_crossing(ahead[5]) {
            // Where in the tick: theta(tau) = target on the chief's own propagation.
            let theta_at = |tau: f64| {
                self.propagate(&y, tau - done_s, substeps)
                    .map_or(f64::NAN, |z| z[5] - crossing.theta_rad)
            };
            let (g0, g1) = (y[5] - crossing.theta_rad, ahead[5] - crossing.theta_rad);
            let tau = brent_root(theta_at, done_s, TICK_S, g0, g1, CROSSING_TOL_S);
            y = self.propagate(&y, tau - done_s, substeps)?;
            done_s = tau;
            if self.schedule.pass(&crossing) {
                let xc: [f64; 6] = std::array::from_fn(|i| y[i]);
                let d: [f64; 6] = std::array::from_fn(|i| y[6 + i]);
                let b = self.law.burn(&self.chief.frame(&xc)?, &d)?;
                y[9..].copy_from_slice(&b.velocity_m_s);
                burn = Some(OnBoardBurn {
                    t_s: self.t_s + tau,
                    delta_v_m_s: b.delta_v.vector_m_s,
                });
            }
            ahead = self.propagate(&y, TICK_S - done_s, substeps)?;
        }
        self.deputy = std::array::from_fn(|i| ahead[6 + i]);
        self.theta_rad = ahead[5];
        self.t_s += TICK_S;
        Ok(burn)
    }
}

/// The engine's run of a scenario, and the feed of its chief.
pub struct Ground {
    /// The engine's plan of the scenario.
    pub plan: RunPlan,
    /// The propagation problem (the deputies after their initial burn).
    pub problem: SwarmProblem,
    /// Every re-burn of the engine (burns.csv).
    pub burns: Vec<Burn>,
    track: ChiefTrack,
}

impl Ground {
    /// Runs the engine on `scenario` and starts the feed.
    ///
    /// # Errors
    /// The scenario is invalid or the run fails.
    pub fn new(scenario: &Scenario) -> Result<Self, Box<dyn Error>> {
        let plan = RunPlan::new(scenario)?;
        let mut trajectory = Trajectory::default();
        run(&plan, Some(&mut trajectory), &mut |_| true)?;
        let problem = swarm_problem(&plan, &initial_swarm(&plan)?);
        let t_final = plan.shared.t_end_s();
        let settings = run_settings(&plan.shared.settings, t_final)?;
        let track = ChiefTrack::start(&problem, &settings, t_final)?;
        Ok(Ground {
            plan,
            problem,
            burns: trajectory.burns,
            track,
        })
    }

    /// The chief's ECI state at `t_s` [s], from the engine's ephemeris.
    ///
    /// # Errors
    /// The chief's integration failing.
    pub fn chief_eci(&mut self, t_s: f64) -> Result<CartesianState, Box<dyn Error>> {
        Ok(hybrid_to_eci(&self.track.state_at(t_s)?))
    }

    /// The engine's chief ECI state and deputy states right before each burn instant `times`
    /// (a second engine propagation sampled there: a sample at a burn time holds the state
    /// before the burn).
    ///
    /// # Errors
    /// The run fails.
    pub fn states_at_burns(
        &self,
        times: &[f64],
    ) -> Result<(Vec<CartesianState>, Trajectory), Box<dyn Error>> {
        let mut reburns = self.plan.reburn_hook().ok_or("no [maneuvers]")?;
        let mut sample_times = times.to_vec();
        sample_times.push(self.plan.shared.t_end_s());
        let mut t = Trajectory::default();
        propagate_swarm_with_impulses(
            &self.problem,
            Some(&mut reburns),
            &self.plan.shared.settings,
            &sample_times,
            &mut t,
        )?;
        let chief = t.chief.iter().map(hybrid_to_eci).collect();
        Ok((chief, t))
    }

    /// The on-board loop of deputy `j`, set up as the engine set it up at t = 0.
    ///
    /// # Errors
    /// The scenario has no `[maneuvers]`, or a schedule the loop cannot hold.
    pub fn on_board(&self, j: usize) -> Result<OnBoard, Box<dyn Error>> {
        let reburns = self.plan.reburns.as_ref().ok_or("no [maneuvers]")?;
        let BurnSchedule::ArgumentOfLatitude { theta_rad, every } = &reburns.plan.schedule else {
            return Err("the loop schedules by argument of latitude only".into());
        };
        let DeputyDynamics::Nonlinear(relative) = self.problem.deputy_dynamics else {
            return Err("the loop needs a nonlinear model".into());
        };
        let theta0 = self.plan.shared.chief0[5];
        Ok(OnBoard::new(
            self.problem.chief_dynamics,
            relative,
            self.problem.deputy_half_cd_a_over_m_m2_kg[j],
            reburns.plan.burn_law(),
            ReburnSchedule::new(theta_rad, *every, theta0)?,
            theta0,
            self.problem.deputies0[j],
        ))
    }
}

/// Flies deputy `j`'s loop for the whole run at 1 Hz with `substeps` RK4 steps per tick.
///
/// # Errors
/// As [`OnBoard::tick`] and [`Ground::chief_eci`].
pub fn fly(
    ground: &mut Ground,
    j: usize,
    substeps: usize,
) -> Result<Vec<OnBoardBurn>, Box<dyn Error>> {
    let mut board = ground.on_board(j)?;
    let t_end = ground.plan.shared.t_end_s();
    let ticks = (t_end / TICK_S).floor() as usize;
    let mut burns = Vec::new();
    for k in 0..ticks {
        let chief = ground.chief_eci(k as f64 * TICK_S)?;
        if let Some(b) = board.tick(&chief, substeps)? {
            burns.push(b);
        }
    }
    Ok(burns)
}

/// One burn of one deputy, as the engine made it and as the loop made it.
#[derive(Clone, Debug, PartialEq)]
pub struct BurnComparison {
    /// The deputy.
    pub deputy: usize,
    /// The engine's burn (burns.csv).
    pub engine: Burn,
    /// The loop's own burn, flown from its own state (`None`: the loop made fewer burns).
    pub flown: Option<OnBoardBurn>,
    /// The loop's burn evaluated at the engine's instant with the engine's states, the chief
    /// from the feed (ECI, converted on board) [m/s].
    pub at_engine_instant_m_s: [f64; 3],
    /// The same with the engine's chief hybrid elements as they are (no ECI round trip) [m/s].
    pub at_engine_instant_hybrid_m_s: [f64; 3],
    /// The chief's inertial speed at the burn [m/s] (the scale of the law's rounding).
    pub chief_speed_m_s: f64,
}

/// Flies the loop of each of `deputies` with `substeps` RK4 steps per tick and pairs its burns
/// with the engine's; the second value counts the deputies whose loop made a different number
/// of burns than the engine.
///
/// # Errors
/// As [`fly`] and [`Ground::states_at_burns`].
pub fn compare(
    ground: &mut Ground,
    deputies: &[usize],
    substeps: usize,
) -> Result<(Vec<BurnComparison>, usize), Box<dyn Error>> {
    let mut times: Vec<f64> = ground.burns.iter().map(|b| b.t_s).collect();
    times.dedup();
    let (chief_at_burns, engine_states) = ground.states_at_burns(&times)?;
    let mut rows = Vec::new();
    let mut mismatched = 0;
    for &j in deputies {
        let flown = fly(ground, j, substeps)?;
        let board = ground.on_board(j)?;
        let engine: Vec<Burn> = ground
            .burns
            .iter()
            .filter(|b| b.deputy == j)
            .copied()
            .collect();
        if engine.len() != flown.len() {
            mismatched += 1;
        }
        for (k, e) in engine.iter().enumerate() {
            let d: [f64; 6] = std::array::from_fn(|i| engine_states.deputy(k, j)[i]);
            let x = engine_states.chief[k];
            let hybrid = board
                .law
                .burn(&board.chief.frame(&x)?, &d)?
                .delta_v
                .vector_m_s;
            rows.push(BurnComparison {
                deputy: j,
                engine: *e,
                flown: flown.get(k).copied(),
                at_engine_instant_m_s: board.burn_at(&chief_at_burns[k], x[5], &d)?,
                at_engine_instant_hybrid_m_s: hybrid,
                chief_speed_m_s: chief_at_burns[k].v_m_s.norm(),
            });
        }
    }
    Ok((rows, mismatched))
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "examples/multiburn.toml".to_string());
    let orbits: f64 = args.next().map_or(Ok(5.0), |s| s.parse())?;
    let deputies: Vec<usize> = args.map(|s| s.parse()).collect::<Result<_, _>>()?;
    let deputies = if deputies.is_empty() {
        vec![0, 1, 2]
    } else {
        deputies
    };
    let mut scenario = parse_scenario(&std::fs::read_to_string(&path)?)?;
    scenario.output.orbits = orbits;
    let mut ground = Ground::new(&scenario)?;
    let substeps: usize = std::env::var("FLIGHT_SUBSTEPS").map_or(Ok(4), |s| s.parse())?;
    let (rows, mismatched) = compare(&mut ground, &deputies, substeps)?;
    println!(
        "deputy,engine_t_s,loop_t_s,engine_dv_m_s,loop_dv_rel,at_engine_instant_m_s,\
         at_engine_instant_hybrid_m_s"
    );
    for r in &rows {
        let e = &r.engine.delta_v_m_s;
        let (t, rel) = r.flown.map_or((f64::NAN, f64::NAN), |f| {
            (f.t_s, relative(&f.delta_v_m_s, e))
        });
        println!(
            "{},{},{t},{:.6e},{rel:.2e},{:.2e},{:.2e}",
            r.deputy,
            r.engine.t_s,
            norm(e),
            norm(&difference(&r.at_engine_instant_m_s, e)),
            norm(&difference(&r.at_engine_instant_hybrid_m_s, e)),
        );
    }
    if mismatched > 0 {
        println!("{mismatched} deputies: the loop made a different number of burns");
    }
    Ok(())
}

/// `a - b`.
pub fn difference(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `|v|`.
pub fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// `|a - b| / |b|`.
pub fn relative(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    norm(&difference(a, b)) / norm(b)
}
