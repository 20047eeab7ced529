//! The vertical structure of NRLMSISE-00: the Bates temperature profile above the lower
//! boundary, a cubic spline of 1/T through the lower thermosphere's nodes below it, each
//! species' density in diffusive equilibrium on that profile, and the corrections that join it
//! to full mixing below the turbopause and to the chemistry of the lower thermosphere (Hedin,
//! J. Geophys. Res. 92(A5), 1987 and 96(A2), 1991; the Fortran DENSU, DNET, CCOR, CCOR2,
//! SCALH, GLATF and the spline routines). Lengths in km, gravity in cm/s^2, as the model.

use crate::math;

/// The gas constant in the model's units (km, cm/s^2, K): the scale height is
/// `GAS_CONSTANT * T / (g * m)` km for a molecular mass `m`.
const GAS_CONSTANT: f64 = 831.4;

/// The number of lower-thermosphere nodes.
const NODES: usize = 5;

/// Gravity at the surface [cm/s^2] and the effective Earth radius [km] at geodetic latitude
/// `lat_deg` (GLATF).
pub(super) fn surface_gravity(lat_deg: f64) -> (f64, f64) {
    let c2 = math::cos(2.0 * super::expansion::DEG_TO_RAD * lat_deg);
    let g_cm_s2 = 980.616 * (1.0 - 0.0026373 * c2);
    let radius_km = 2.0 * g_cm_s2 / (3.085462e-6 + 2.27e-9 * c2) * 1.0e-5;
    (g_cm_s2, radius_km)
}

/// The temperature profile of one evaluation and what every species' density needs from it.
pub(super) struct Profile {
    /// Surface gravity [cm/s^2] and effective radius [km] at the latitude.
    pub(super) g_surface_cm_s2: f64,
    pub(super) radius_km: f64,
    /// Exospheric temperature and temperature at the lower boundary [K].
    pub(super) t_inf_k: f64,
    pub(super) t_lb_k: f64,
    /// Shape of the Bates profile [1/km] and the lower boundary's altitude [km].
    pub(super) shape_per_km: f64,
    pub(super) z_lb_km: f64,
    /// Node altitudes [km], top (the spline's joining altitude) to bottom (72.5 km).
    pub(super) nodes_km: [f64; NODES],
    /// Node temperatures [K]; the first is the Bates profile's at the top node, set per call.
    pub(super) node_t_k: [f64; NODES],
    /// Temperature gradient at the bottom node [K/km].
    pub(super) bottom_gradient_k_km: f64,
}

/// The spline of 1/T below the joining altitude, as one density or temperature needs it.
struct LowerSpline {
    xs: [f64; NODES],
    ys: [f64; NODES],
    second: [f64; NODES],
    /// Normalised position of the altitude, geopotential span of the nodes [km].
    x: f64,
    span_km: f64,
}

impl Profile {
    /// Geopotential height of `z_km` above `z_ref_km` [km].
    fn zeta(&self, z_km: f64, z_ref_km: f64) -> f64 {
        (z_km - z_ref_km) * (self.radius_km + z_ref_km) / (self.radius_km + z_km)
    }

    /// The pressure scale height [km] of molecular mass `mass` at `alt_km` and `temp_k`.
    pub(super) fn scale_height_km(&self, alt_km: f64, mass: f64, temp_k: f64) -> f64 {
        let r = 1.0 + alt_km / self.radius_km;
        let g = self.g_surface_cm_s2 / (r * r);
        GAS_CONSTANT * temp_k / (g * mass)
    }

    /// Temperature [K] at `alt_km` on the profile.
    pub(super) fn temperature_k(&self, alt_km: f64) -> f64 {
        self.evaluate(alt_km, 1.0, self.t_inf_k, self.t_lb_k, 0.0, 0.0)
            .1
    }

    /// Density (in the units of `density_lb`) at `alt_km` of a gas of molecular mass `mass`
    /// and thermal-diffusion coefficient `alpha` in diffusive equilibrium, `density_lb` at the
    /// lower boundary.
    pub(super) fn diffusive(&self, alt_km: f64, density_lb: f64, mass: f64, alpha: f64) -> f64 {
        self.evaluate(alt_km, density_lb, self.t_inf_k, self.t_lb_k, mass, alpha)
            .0
    }

    /// [`Self::diffusive`] on an isothermal profile at `temp_k` above the lower boundary (the
    /// anomalous oxygen's).
    pub(super) fn diffusive_isothermal(
        &self,
        alt_km: f64,
        density_lb: f64,
        temp_k: f64,
        mass: f64,
        alpha: f64,
    ) -> f64 {
        self.evaluate(alt_km, density_lb, temp_k, temp_k, mass, alpha)
            .0
    }

    /// Density and temperature at `alt_km` on the Bates profile from `t_lb` to `t_inf`, joined
    /// below the top node to the spline through the node temperatures (DENSU). A `mass` of 0
    /// returns the temperature as both.
    fn evaluate(
        &self,
        alt_km: f64,
        density_lb: f64,
        t_inf: f64,
        t_lb: f64,
        mass: f64,
        alpha: f64,
    ) -> (f64, f64) {
        let z_top = self.nodes_km[0];
        let s = self.shape_per_km;
        let zg_lb = self.zeta(alt_km.max(z_top), self.z_lb_km);
        let t_bates = t_inf - (t_inf - t_lb) * math::exp(-s * zg_lb);
        let spline = (alt_km < z_top).then(|| self.lower_spline(alt_km, t_inf, t_bates));
        let temp = match &spline {
            Some(sp) => 1.0 / splint(&sp.xs, &sp.ys, &sp.second, sp.x),
            None => t_bates,
        };
        if mass == 0.0 {
            return (temp, temp);
        }
        let r_lb = 1.0 + self.z_lb_km / self.radius_km;
        let g_lb = self.g_surface_cm_s2 / (r_lb * r_lb);
        let gamma = mass * g_lb / (s * GAS_CONSTANT * t_inf);
        let mut factor = math::exp(-s * gamma * zg_lb);
        if factor > 50.0 || t_bates <= 0.0 {
            factor = 50.0;
        }
        let above = density_lb * math::powf(t_lb / t_bates, 1.0 + alpha + gamma) * factor;
        let Some(sp) = spline else {
            return (above, temp);
        };
        let r_top = 1.0 + z_top / self.radius_km;
        let g_top = self.g_surface_cm_s2 / (r_top * r_top);
        let gamma_low = mass * g_top * sp.span_km / GAS_CONSTANT;
        let mut exponent = gamma_low * splini(&sp.xs, &sp.ys, &sp.second, sp.x);
        if exponent > 50.0 || temp <= 0.0 {
            exponent = 50.0;
        }
        // Below the top node the Bates temperature above is the top node's.
        (
            above * math::powf(t_bates / temp, 1.0 + alpha) * math::exp(-exponent),
            temp,
        )
    }

    /// The spline of 1/T through the nodes for an altitude below the top node, the top node on
    /// the Bates profile (`t_top`, gradient from it) and the bottom gradient given.
    fn lower_spline(&self, alt_km: f64, t_inf: f64, t_top: f64) -> LowerSpline {
        let nodes = &self.nodes_km;
        let (z1, z2) = (nodes[0], nodes[NODES - 1]);
        let ratio = (self.radius_km + self.z_lb_km) / (self.radius_km + z1);
        let top_gradient = (t_inf - t_top) * self.shape_per_km * ratio * ratio;
        let mut temps = self.node_t_k;
        temps[0] = t_top;
        let span_km = self.zeta(z2, z1);
        let mut xs = [0.0; NODES];
        let mut ys = [0.0; NODES];
        for k in 0..NODES {
            xs[k] = self.zeta(nodes[k], z1) / span_km;
            ys[k] = 1.0 / temps[k];
        }
        let (t1, t2) = (temps[0], temps[NODES - 1]);
        let end_ratio = (self.radius_km + z2) / (self.radius_km + z1);
        let slope_top = -top_gradient / (t1 * t1) * span_km;
        let slope_bottom = -self.bottom_gradient_k_km / (t2 * t2) * span_km * end_ratio * end_ratio;
        let second = spline(&xs, &ys, slope_top, slope_bottom);
        let x = self.zeta(alt_km.max(z2), z1) / span_km;
        LowerSpline {
            xs,
            ys,
            second,
            x,
            span_km,
        }
    }
}

/// Second derivatives of the cubic spline through `(x, y)` with end slopes `slope_0`,
/// `slope_n` (Press et al., *Numerical Recipes*, Sec. 3.3; slopes of 1e30 or more give a
/// natural end).
fn spline(x: &[f64; NODES], y: &[f64; NODES], slope_0: f64, slope_n: f64) -> [f64; NODES] {
    let mut y2 = [0.0; NODES];
    let mut u = [0.0; NODES];
    if slope_0 <= 0.99e30 {
        y2[0] = -0.5;
        u[0] = (3.0 / (x[1] - x[0])) * ((y[1] - y[0]) / (x[1] - x[0]) - slope_0);
    }
    for i in 1..NODES - 1 {
        let sig = (x[i] - x[i - 1]) / (x[i + 1] - x[i - 1]);
        let p = sig * y2[i - 1] + 2.0;
        y2[i] = (sig - 1.0) / p;
        let curvature =
            (y[i + 1] - y[i]) / (x[i + 1] - x[i]) - (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
        u[i] = (6.0 * curvature / (x[i + 1] - x[i - 1]) - sig * u[i - 1]) / p;
    }
    let n = NODES - 1;
    let (qn, un) = if slope_n > 0.99e30 {
        (0.0, 0.0)
    } else {
        (
            0.5,
            (3.0 / (x[n] - x[n - 1])) * (slope_n - (y[n] - y[n - 1]) / (x[n] - x[n - 1])),
        )
    };
    y2[n] = (un - qn * u[n - 1]) / (qn * y2[n - 1] + 1.0);
    for k in (0..n).rev() {
        y2[k] = y2[k] * y2[k + 1] + u[k];
    }
    y2
}

/// The cubic spline's value at `x` (bisection for the interval, then the cubic; the indices
/// are clamped to the nodes, a no-op that lets the compiler drop the bounds checks).
fn splint(xa: &[f64; NODES], ya: &[f64; NODES], y2a: &[f64; NODES], x: f64) -> f64 {
    let (mut lo, mut hi) = (0, NODES - 1);
    while hi - lo > 1 {
        let k = ((hi + lo) / 2).min(NODES - 1);
        if xa[k] > x {
            hi = k;
        } else {
            lo = k;
        }
    }
    let (lo, hi) = (lo.min(NODES - 1), hi.min(NODES - 1));
    let h = xa[hi] - xa[lo];
    let a = (xa[hi] - x) / h;
    let b = (x - xa[lo]) / h;
    a * ya[lo] + b * ya[hi] + ((a * a * a - a) * y2a[lo] + (b * b * b - b) * y2a[hi]) * h * h / 6.0
}

/// The cubic spline's integral from `xa[0]` to `x`.
fn splini(xa: &[f64; NODES], ya: &[f64; NODES], y2a: &[f64; NODES], x: f64) -> f64 {
    let mut total = 0.0;
    for lo in 0..NODES - 1 {
        let hi = lo + 1;
        if x.is_nan() || x <= xa[lo] {
            break;
        }
        let xx = if hi < NODES - 1 { x.min(xa[hi]) } else { x };
        let h = xa[hi] - xa[lo];
        let a = (xa[hi] - xx) / h;
        let b = (xx - xa[lo]) / h;
        let (a2, b2) = (a * a, b * b);
        total += ((1.0 - a2) * ya[lo] / 2.0
            + b2 * ya[hi] / 2.0
            + ((-(1.0 + a2 * a2) / 4.0 + a2 / 2.0) * y2a[lo]
                + (b2 * b2 / 4.0 - b2 / 2.0) * y2a[hi])
                * h
                * h
                / 6.0)
            * h;
    }
    total
}

/// The chemistry and dissociation correction factor at `alt_km` toward the ratio `exp(r)`
/// below `z_half_km`, over a transition of `h_km` (CCOR).
pub(super) fn chemistry(alt_km: f64, r: f64, h_km: f64, z_half_km: f64) -> f64 {
    let e = (alt_km - z_half_km) / h_km;
    if e > 70.0 {
        1.0
    } else if e < -70.0 {
        math::exp(r)
    } else {
        math::exp(r / (1.0 + math::exp(e)))
    }
}

/// [`chemistry`] with two transition lengths (CCOR2).
pub(super) fn chemistry2(alt_km: f64, r: f64, h1_km: f64, z_half_km: f64, h2_km: f64) -> f64 {
    let e1 = (alt_km - z_half_km) / h1_km;
    let e2 = (alt_km - z_half_km) / h2_km;
    if e1 > 70.0 || e2 > 70.0 {
        1.0
    } else if e1 < -70.0 && e2 < -70.0 {
        math::exp(r)
    } else {
        math::exp(r / (1.0 + 0.5 * (math::exp(e1) + math::exp(e2))))
    }
}

/// The turbopause blend of a diffusive density `diffusive` and a fully mixed one `mixed` of a
/// species of mass `mass` in air of mean mass `mean_mass`, over the length `zhm` (DNET).
pub(super) fn turbopause(diffusive: f64, mixed: f64, zhm: f64, mean_mass: f64, mass: f64) -> f64 {
    let a = zhm / (mean_mass - mass);
    if !(mixed > 0.0 && diffusive > 0.0) {
        if mixed == 0.0 {
            return if diffusive == 0.0 { 1.0 } else { diffusive };
        }
        if diffusive == 0.0 {
            return mixed;
        }
    }
    let ylog = a * math::ln(mixed / diffusive);
    if ylog < -10.0 {
        diffusive
    } else if ylog > 10.0 {
        mixed
    } else {
        diffusive * math::powf(1.0 + math::exp(ylog), 1.0 / a)
    }
}
