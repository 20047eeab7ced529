//! The G(L) expansions of NRLMSISE-00: a parameter's relative variation with latitude, season,
//! local time, solar flux, geomagnetic activity, longitude and universal time (Hedin, J.
//! Geophys. Res. 96(A2), 1991, appendix; Picone et al., 2002), as the sum of the model's
//! terms with every switch on and the daily-Ap form of the geomagnetic term (switch 9 = 1).
//!
//! [`upper`] is the thermospheric expansion (the Fortran GLOBE7), [`lower`] the reduced one of
//! the lower thermosphere's node temperatures (GLOB7S). Coefficient indices are those of the
//! published arrays, 0-based.

use super::Conditions;
use crate::math;

/// Degrees to radians, as the model was fitted with (1.74533E-2, not pi/180).
pub(super) const DEG_TO_RAD: f64 = 1.74533e-2;
/// One day of year in radians of the annual cycle (2 pi / 365).
pub(super) const DAY_TO_RAD: f64 = 1.72142e-2;
/// One hour of local time in radians of the diurnal cycle.
pub(super) const HOUR_TO_RAD: f64 = 0.2618;
/// One second of universal time in radians of the diurnal cycle.
pub(super) const SECOND_TO_RAD: f64 = 7.2722e-5;

/// What every expansion of one evaluation shares: associated Legendre functions of the
/// latitude, the harmonics of local time, the seasonal cosines' argument and the solar and
/// geomagnetic drivers.
pub(super) struct Basis {
    /// `plg[m][n]`: P_n^m(sin latitude) as the model normalises them.
    plg: [[f64; 8]; 4],
    /// sin and cos of 1, 2 and 3 times the local-time angle.
    sin_lt: [f64; 3],
    cos_lt: [f64; 3],
    /// Local solar time [h], day of year, universal time [s], longitude [deg].
    lst_h: f64,
    doy: f64,
    ut_s: f64,
    lon_deg: f64,
    /// Daily F10.7 minus its 81-day mean, and the mean minus 150.
    df: f64,
    pub(super) dfa: f64,
    /// Daily Ap minus 4.
    ap_minus_4: f64,
    cos_lon: f64,
    sin_lon: f64,
}

impl Basis {
    /// The basis at the conditions `c`.
    pub(super) fn new(c: &Conditions) -> Self {
        let (x, s) = (
            math::sin(c.lat_deg * DEG_TO_RAD),
            math::cos(c.lat_deg * DEG_TO_RAD),
        );
        let (x2, s2) = (x * x, s * s);
        let x4 = x2 * x2;
        let mut plg = [[0.0; 8]; 4];
        plg[0][1] = x;
        plg[0][2] = 0.5 * (3.0 * x2 - 1.0);
        plg[0][3] = 0.5 * (5.0 * x * x2 - 3.0 * x);
        plg[0][4] = (35.0 * x4 - 30.0 * x2 + 3.0) / 8.0;
        plg[0][5] = (63.0 * x2 * x2 * x - 70.0 * x2 * x + 15.0 * x) / 8.0;
        plg[0][6] = (11.0 * x * plg[0][5] - 5.0 * plg[0][4]) / 6.0;
        plg[1][1] = s;
        plg[1][2] = 3.0 * x * s;
        plg[1][3] = 1.5 * (5.0 * x2 - 1.0) * s;
        plg[1][4] = 2.5 * (7.0 * x2 * x - 3.0 * x) * s;
        plg[1][5] = 1.875 * (21.0 * x4 - 14.0 * x2 + 1.0) * s;
        plg[1][6] = (11.0 * x * plg[1][5] - 6.0 * plg[1][4]) / 5.0;
        plg[2][2] = 3.0 * s2;
        plg[2][3] = 15.0 * s2 * x;
        plg[2][4] = 7.5 * (7.0 * x2 - 1.0) * s2;
        plg[2][5] = 3.0 * x * plg[2][4] - 2.0 * plg[2][3];
        plg[2][6] = (11.0 * x * plg[2][5] - 7.0 * plg[2][4]) / 4.0;
        plg[2][7] = (13.0 * x * plg[2][6] - 8.0 * plg[2][5]) / 5.0;
        plg[3][3] = 15.0 * s2 * s;
        plg[3][4] = 105.0 * s2 * s * x;
        plg[3][5] = (9.0 * x * plg[3][4] - 7.0 * plg[3][3]) / 2.0;
        plg[3][6] = (11.0 * x * plg[3][5] - 8.0 * plg[3][4]) / 3.0;
        let mut sin_lt = [0.0; 3];
        let mut cos_lt = [0.0; 3];
        for k in 0..3 {
            let angle = (k + 1) as f64 * HOUR_TO_RAD * c.lst_h;
            sin_lt[k] = math::sin(angle);
            cos_lt[k] = math::cos(angle);
        }
        Basis {
            plg,
            sin_lt,
            cos_lt,
            lst_h: c.lst_h,
            doy: c.day_of_year,
            ut_s: c.ut_s,
            lon_deg: c.lon_deg,
            df: c.f107_sfu - c.f107a_sfu,
            dfa: c.f107a_sfu - 150.0,
            ap_minus_4: c.ap - 4.0,
            cos_lon: math::cos(DEG_TO_RAD * c.lon_deg),
            sin_lon: math::sin(DEG_TO_RAD * c.lon_deg),
        }
    }

    /// cos of the annual phase `k * (doy - day)` for `k` = 1 or 2.
    fn seasonal(&self, k: f64, day: f64) -> f64 {
        math::cos(k * DAY_TO_RAD * (self.doy - day))
    }
}

/// The saturating function of the daily Ap (Hedin 1991, appendix) with shape coefficients
/// `rate` and `ratio`, at `apd` = Ap - 4.
fn daily_ap_function(rate: f64, ratio: f64, apd: f64) -> f64 {
    let rate = if rate < 0.0 { 1.0e-5 } else { rate };
    apd + (ratio - 1.0) * (apd + (math::exp(-rate * apd) - 1.0) / rate)
}

/// The thermospheric expansion G(L) with coefficients `p` (GLOBE7): its value, the relative
/// variation of the parameter `p` describes.
pub(super) fn upper(p: &[f64; 150], b: &Basis) -> f64 {
    let plg = &b.plg;
    let cd32 = b.seasonal(1.0, p[31]);
    let cd18 = b.seasonal(2.0, p[17]);
    let cd14 = b.seasonal(1.0, p[13]);
    let cd39 = b.seasonal(2.0, p[38]);
    let (df, dfa) = (b.df, b.dfa);

    // Solar flux.
    let flux = p[19] * df * (1.0 + p[59] * dfa) + p[20] * df * df + p[21] * dfa + p[29] * dfa * dfa;
    let f1 = 1.0 + p[47] * dfa + p[19] * df + p[20] * df * df;
    let f2 = 1.0 + p[49] * dfa + p[19] * df + p[20] * df * df;
    // Time independent, then the annual and semiannual terms, symmetric and not.
    let zonal = p[1] * plg[0][2]
        + p[2] * plg[0][4]
        + p[22] * plg[0][6]
        + p[14] * plg[0][2] * dfa
        + p[26] * plg[0][1];
    let annual = p[18] * cd32;
    let semiannual = (p[15] + p[16] * plg[0][2]) * cd18;
    let asym_annual = f1 * (p[9] * plg[0][1] + p[10] * plg[0][3]) * cd14;
    let asym_semiannual = p[37] * plg[0][1] * cd39;
    // Diurnal, semidiurnal and terdiurnal tides.
    let diurnal = f2
        * ((p[3] * plg[1][1] + p[4] * plg[1][3] + p[27] * plg[1][5] + p[11] * plg[1][2] * cd14)
            * b.cos_lt[0]
            + (p[6] * plg[1][1] + p[7] * plg[1][3] + p[28] * plg[1][5] + p[12] * plg[1][2] * cd14)
                * b.sin_lt[0]);
    let semidiurnal = f2
        * ((p[5] * plg[2][2] + p[41] * plg[2][4] + (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14)
            * b.cos_lt[1]
            + (p[8] * plg[2][2]
                + p[42] * plg[2][4]
                + (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14)
                * b.sin_lt[1]);
    let terdiurnal = f2
        * ((p[39] * plg[3][3] + (p[93] * plg[3][4] + p[46] * plg[3][6]) * cd14) * b.sin_lt[2]
            + (p[40] * plg[3][3] + (p[94] * plg[3][4] + p[48] * plg[3][6]) * cd14) * b.cos_lt[2]);
    // Geomagnetic activity from the daily Ap (a saturating function of Ap - 4).
    let apdf = daily_ap_function(p[43], p[44], b.ap_minus_4);
    let magnetic = apdf
        * (p[32]
            + p[45] * plg[0][2]
            + p[34] * plg[0][4]
            + (p[100] * plg[0][1] + p[101] * plg[0][3] + p[102] * plg[0][5]) * cd14
            + (p[121] * plg[1][1] + p[122] * plg[1][3] + p[123] * plg[1][5])
                * math::cos(HOUR_TO_RAD * (b.lst_h - p[124])));
    // Longitude.
    let longitude = (1.0 + p[80] * dfa)
        * ((p[64] * plg[1][2]
            + p[65] * plg[1][4]
            + p[66] * plg[1][6]
            + p[103] * plg[1][1]
            + p[104] * plg[1][3]
            + p[105] * plg[1][5]
            + (p[109] * plg[1][1] + p[110] * plg[1][3] + p[111] * plg[1][5]) * cd14)
            * b.cos_lon
            + (p[90] * plg[1][2]
                + p[91] * plg[1][4]
                + p[92] * plg[1][6]
                + p[106] * plg[1][1]
                + p[107] * plg[1][3]
                + p[108] * plg[1][5]
                + (p[112] * plg[1][1] + p[113] * plg[1][3] + p[114] * plg[1][5]) * cd14)
                * b.sin_lon);
    // Universal time, and universal time mixed with longitude.
    let ut = (1.0 + p[95] * plg[0][1])
        * (1.0 + p[81] * dfa)
        * (1.0 + p[119] * plg[0][1] * cd14)
        * ((p[68] * plg[0][1] + p[69] * plg[0][3] + p[70] * plg[0][5])
            * math::cos(SECOND_TO_RAD * (b.ut_s - p[71])))
        + (p[76] * plg[2][3] + p[77] * plg[2][5] + p[78] * plg[2][7])
            * math::cos(SECOND_TO_RAD * (b.ut_s - p[79]) + 2.0 * DEG_TO_RAD * b.lon_deg)
            * (1.0 + p[137] * dfa);
    // Geomagnetic activity mixed with longitude and universal time.
    let magnetic_lon_ut = apdf
        * (1.0 + p[120] * plg[0][1])
        * ((p[60] * plg[1][2] + p[61] * plg[1][4] + p[62] * plg[1][6])
            * math::cos(DEG_TO_RAD * (b.lon_deg - p[63])))
        + apdf
            * (p[115] * plg[1][1] + p[116] * plg[1][3] + p[117] * plg[1][5])
            * cd14
            * math::cos(DEG_TO_RAD * (b.lon_deg - p[118]))
        + apdf
            * (p[83] * plg[0][1] + p[84] * plg[0][3] + p[85] * plg[0][5])
            * math::cos(SECOND_TO_RAD * (b.ut_s - p[75]));

    flux + zonal
        + annual
        + semiannual
        + asym_annual
        + asym_semiannual
        + diurnal
        + semidiurnal
        + magnetic
        + longitude
        + ut
        + magnetic_lon_ut
        + terdiurnal
}

/// The lower thermosphere's expansion with coefficients `p` (GLOB7S), for the node
/// temperatures and gradient below the lower boundary.
pub(super) fn lower(p: &[f64; 100], b: &Basis) -> f64 {
    let plg = &b.plg;
    let cd32 = b.seasonal(1.0, p[31]);
    let cd18 = b.seasonal(2.0, p[17]);
    let cd14 = b.seasonal(1.0, p[13]);
    let cd39 = b.seasonal(2.0, p[38]);
    let dfa = b.dfa;
    // The geomagnetic function has the shape of the lower-boundary temperature's expansion (the
    // last thermospheric expansion evaluated before these, whose function they reuse).
    let tlb = &super::coefficients::PD[3];
    let apdf = daily_ap_function(tlb[43], tlb[44], b.ap_minus_4);

    let flux = p[21] * dfa;
    let zonal = p[1] * plg[0][2]
        + p[2] * plg[0][4]
        + p[22] * plg[0][6]
        + p[26] * plg[0][1]
        + p[14] * plg[0][3]
        + p[59] * plg[0][5];
    let annual = (p[18] + p[47] * plg[0][2] + p[29] * plg[0][4]) * cd32;
    let semiannual = (p[15] + p[16] * plg[0][2] + p[30] * plg[0][4]) * cd18;
    let asym_annual = (p[9] * plg[0][1] + p[10] * plg[0][3] + p[20] * plg[0][5]) * cd14;
    let asym_semiannual = p[37] * plg[0][1] * cd39;
    let diurnal = (p[3] * plg[1][1] + p[4] * plg[1][3] + p[11] * plg[1][2] * cd14) * b.cos_lt[0]
        + (p[6] * plg[1][1] + p[7] * plg[1][3] + p[12] * plg[1][2] * cd14) * b.sin_lt[0];
    let semidiurnal = (p[5] * plg[2][2]
        + p[41] * plg[2][4]
        + (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14)
        * b.cos_lt[1]
        + (p[8] * plg[2][2] + p[42] * plg[2][4] + (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14)
            * b.sin_lt[1];
    let terdiurnal = p[39] * plg[3][3] * b.sin_lt[2] + p[40] * plg[3][3] * b.cos_lt[2];
    let magnetic = apdf * (p[32] + p[45] * plg[0][2]);
    let longitude = (1.0
        + plg[0][1] * (p[80] * b.seasonal(1.0, p[81]) + p[85] * b.seasonal(2.0, p[86]))
        + p[83] * b.seasonal(1.0, p[84])
        + p[87] * b.seasonal(2.0, p[88]))
        * ((p[64] * plg[1][2]
            + p[65] * plg[1][4]
            + p[66] * plg[1][6]
            + p[74] * plg[1][1]
            + p[75] * plg[1][3]
            + p[76] * plg[1][5])
            * b.cos_lon
            + (p[90] * plg[1][2]
                + p[91] * plg[1][4]
                + p[92] * plg[1][6]
                + p[77] * plg[1][1]
                + p[78] * plg[1][3]
                + p[79] * plg[1][5])
                * b.sin_lon);

    flux + zonal
        + annual
        + semiannual
        + asym_annual
        + asym_semiannual
        + diurnal
        + semidiurnal
        + magnetic
        + longitude
        + terdiurnal
}
