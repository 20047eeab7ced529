//! The models, every guidance law and the re-burn decision allocate nothing: 10^5 calls of
//! each under a global allocator that counts the allocations of this thread.
//!
//! The counter is thread-local, so the test harness's own threads do not disturb it, and a
//! control allocation shows that the counter sees allocations at all.

// A global allocator is an `unsafe impl`; it only forwards to the system allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use swarm_model::atmosphere::Atmosphere;
use swarm_model::dynamics::{
    ChiefDynamics, Drag, DragProperties, DragVelocity, Gravity, GravityField, Hcw, RelativeDrag,
    RelativeModel,
};
use swarm_model::frames::{elements_to_hybrid, hybrid_to_eci, ClassicalElements};
use swarm_model::guidance::reburn::{unwrap_angle, BurnLaw, ReburnSchedule};
use swarm_model::guidance::{GuidanceLaw, GuidanceOptions};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: the thread's storage may already be gone while the thread exits.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made by `work` on this thread.
fn allocations(work: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.with(Cell::get);
    work();
    ALLOCATIONS.with(Cell::get) - before
}

const CALLS: usize = 100_000;

fn nominal_chief() -> [f64; 6] {
    elements_to_hybrid(
        &ClassicalElements {
            a_m: 6_878_137.0,
            e: 0.001,
            inc_rad: 45f64.to_radians(),
            raan_rad: 0.3,
            argp_rad: 0.0,
            nu_rad: 45f64.to_radians(),
        },
        3.986_004_418e14,
    )
}

/// A deputy state that changes with `k`, so no call is optimised away.
fn deputy(k: usize) -> [f64; 6] {
    let u = (k % 997) as f64 / 997.0 - 0.5;
    [400.0 * u, -300.0 + u, 120.0 * u, 1e-3 * u, -0.2, 0.05 * u]
}

#[test]
fn the_counter_sees_allocations() {
    let n = allocations(|| {
        let v: Vec<f64> = Vec::with_capacity(std::hint::black_box(8));
        std::hint::black_box(v);
    });
    assert_eq!(n, 1);
}

#[test]
fn dynamics_allocate_nothing() {
    let x = nominal_chief();
    let field = GravityField::earth(Gravity::J2);
    let mut sum = 0.0;
    let n = allocations(|| {
        for atmosphere in [Atmosphere::ExponentialSmooth, Atmosphere::Exponential] {
            let drag = Drag::new(&DragProperties::MORGAN_FEMTOSAT, atmosphere);
            let chief = ChiefDynamics {
                field,
                drag: Some(drag),
            };
            let model = RelativeModel {
                field,
                drag: Some(RelativeDrag {
                    atmosphere,
                    velocity: DragVelocity::Exact,
                }),
            };
            let hcw = Hcw {
                n_rad_s: 1.1e-3,
                n_deputies: 1,
            };
            for k in 0..CALLS {
                let mut xk = x;
                xk[5] += k as f64 * 1e-4;
                let f = chief.frame(&xk).unwrap();
                let a = model.acceleration(&f, 0.011, &deputy(k)).unwrap();
                let h = hcw.acceleration(&deputy(k));
                let (rho, _) = atmosphere.density(300e3 + k as f64);
                sum += a[0] + h[1] + f.xdot[0] + rho;
            }
        }
    });
    std::hint::black_box(sum);
    assert_eq!(n, 0, "{n} allocations in the dynamics");
}

#[test]
fn every_law_and_the_reburn_decision_allocate_nothing() {
    let x = nominal_chief();
    let field = GravityField::earth(Gravity::J2);
    let chief = ChiefDynamics { field, drag: None };
    let mut sum = 0.0;
    let n = allocations(|| {
        for law in GuidanceLaw::ALL {
            let burn = BurnLaw {
                law,
                options: GuidanceOptions::default(),
                field,
            };
            for k in 0..CALLS {
                let f = chief.frame(&x).unwrap();
                if let Ok(b) = burn.burn(&f, &deputy(k)) {
                    sum += b.delta_v.sum_abs_m_s;
                }
            }
        }
        // The decision of an on-board loop: the chief's theta stepped through 20 orbits,
        // crossings passed, and the Eq. 41 burn where one is due.
        let mut schedule = ReburnSchedule::<4>::new(&[0.0, std::f64::consts::PI], 1, x[5]).unwrap();
        let burn = BurnLaw {
            law: GuidanceLaw::J2EnergyMatching,
            options: GuidanceOptions::default(),
            field,
        };
        let mut theta = x[5];
        let mut burns = 0;
        for k in 0..CALLS {
            let wrapped = (x[5] + k as f64 * 1.3e-3) % std::f64::consts::TAU;
            theta = unwrap_angle(theta, wrapped);
            while let Some(c) = schedule.next_crossing(theta) {
                if schedule.pass(&c) {
                    let mut xk = x;
                    xk[5] = theta;
                    let f = chief.frame(&xk).unwrap();
                    sum += burn.burn(&f, &deputy(k)).unwrap().delta_v.euclidean_m_s;
                    burns += 1;
                }
            }
        }
        assert!(burns >= 40, "{burns} burns");
        // Frames too.
        for k in 0..CALLS {
            let mut xk = x;
            xk[5] += k as f64 * 1e-4;
            sum += hybrid_to_eci(&xk).r_m.x;
        }
    });
    std::hint::black_box(sum);
    assert_eq!(n, 0, "{n} allocations in the guidance");
}

#[test]
fn nrlmsise00_allocates_nothing() {
    use swarm_model::atmosphere::nrlmsise00::{evaluate, Conditions, SpaceWeather};
    let mut sum = 0.0;
    let n = allocations(|| {
        for k in 0..CALLS / 10 {
            let r = [6.9e6, 1.0e5 * (k as f64 * 1e-3).sin(), 2.0e6];
            let c = Conditions::at_eci(&r, k as f64 * 1e-4, 80.0, 3600.0, &SpaceWeather::HIGH);
            sum += evaluate(&c).mass_density_kg_m3;
        }
    });
    assert_eq!(n, 0);
    assert!(sum > 0.0 && sum.is_finite());
}

/// The chief's frame with NRLMSISE-00 (its local model of the density, 15 evaluations) and
/// a deputy's drag from it allocate nothing.
#[test]
fn nrlmsise00_frame_and_drag_allocate_nothing() {
    use swarm_model::atmosphere::nrlmsise00::SpaceWeather;
    use swarm_model::atmosphere::thermosphere::{EarthClock, Thermosphere};
    let atmosphere = Atmosphere::Nrlmsise00(Thermosphere {
        weather: SpaceWeather::LOW,
        clock: EarthClock {
            earth_rotation_angle0_rad: 0.5,
            day_of_year0: 100.25,
            days_in_year: 365.0,
        },
    });
    let field = GravityField::earth(Gravity::J2);
    let chief = ChiefDynamics {
        field,
        drag: Some(Drag::new(&DragProperties::MORGAN_FEMTOSAT, atmosphere)),
    };
    let model = RelativeModel {
        field,
        drag: Some(RelativeDrag {
            atmosphere,
            velocity: DragVelocity::Exact,
        }),
    };
    let mut sum = 0.0;
    let n = allocations(|| {
        for k in 0..CALLS / 100 {
            let x = [6.9e6, 1.0, 5.25e10, 0.2, 0.9, 1e-3 * k as f64];
            let f = chief.frame_at(10.0 * k as f64, &x).unwrap();
            let a = model
                .acceleration(&f, 0.11, &[100.0, -200.0, 50.0, 0.0, 0.1, 0.0])
                .unwrap();
            sum += a[0] + a[1] + a[2];
        }
    });
    assert_eq!(n, 0);
    assert!(sum.is_finite());
}
