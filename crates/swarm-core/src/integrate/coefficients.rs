//! Runge-Kutta coefficient tables for the two Dormand-Prince pairs used by
//! the explicit integrators: DOPRI5 (order 5(4), Shampine dense output of
//! order 4) and DOP853 (order 8(5,3), dense output of order 7).
//!
//! All numbers are transcribed from E. Hairer's and G. Wanner's Fortran codes
//! `dopri5.f` (subroutine `CDOPRI`) and `dop853.f` (the `PARAMETER` blocks at
//! the top of subroutine `DP86CO`), versions of April 25, 1996 (dopri5.f with
//! the August 8, 2005 correction, dop853.f with the March 4, 2002
//! corrections). The DOP853 literals were cross-checked digit by digit against
//! SciPy's `scipy/integrate/_ivp/dop853_coefficients.py`, which holds the same
//! literals.
//!
//! Conventions shared by both modules:
//!
//! * Stages are numbered from 0 here; Hairer's stage `k_s` (1-based) is index
//!   `s - 1`.
//! * `S` counts every stage that has coefficients: the step stages, the
//!   first-same-as-last (FSAL) stage `f(t + h, y_new)` (with `c = 1` and
//!   `a_{S_fsal, j} = b_j`), and, for DOP853, the three extra stages that are
//!   only evaluated for dense output.
//! * `A[s][j]` holds `a_{s,j}` for `j < s` and zero elsewhere, so that
//!   stage `s` is evaluated at `t + C[s] * h` with
//!   `y + h * sum_j A[s][j] * k_j`.
//! * `B` holds the propagating (higher-order) weights, zero beyond the step
//!   stages.
//! * Dense output follows Hairer's `CONTD5`/`CONTD8`: with `s = (t - t0) / h`
//!   and `s1 = 1 - s`,
//!   `r1 = y0`, `r2 = y1 - y0`, `r3 = h * f0 - r2`, `r4 = r2 - h * f1 - r3`
//!   (`f0 = k_1`, `f1` = the FSAL stage), `r(5 + m) = h * sum_j D[m][j] * k_j`
//!   and
//!   `y(s) = r1 + s*(r2 + s1*(r3 + s*(r4 + s1*(r5 + s*(r6 + s1*(r7 + s*r8))))))`
//!   (DOPRI5 stops at `r5`: `y(s) = r1 + s*(r2 + s1*(r3 + s*(r4 + s1*r5)))`).

#![allow(clippy::excessive_precision, clippy::unreadable_literal)]

/// Dormand-Prince 5(4) ("DOPRI5") with Shampine's dense output.
///
/// Source: `dopri5.f`, subroutine `CDOPRI` ("RUNGE-KUTTA COEFFICIENTS OF
/// DORMAND AND PRINCE (1980)" and "DENSE OUTPUT OF SHAMPINE (1986)").
/// In `DOPCOR` the seventh stage `f(x + h, y1)` is stored in `K2` and becomes
/// `k_1` of the next step (FSAL).
#[allow(dead_code)]
pub(crate) mod dopri5 {
    /// Number of stages: 6 step stages plus the FSAL stage `f(t + h, y_new)`
    /// (index 6).
    pub const S: usize = 7;

    /// Nodes `c_1..c_7` (`C2..C5` of `CDOPRI`; `c_6 = c_7 = 1` because
    /// `DOPCOR` evaluates stages 6 and 7 at `XPH = X + H`).
    pub const C: [f64; S] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];

    /// Runge-Kutta matrix: rows 2..6 are `A21..A65` of `CDOPRI`; row 7 is
    /// `A71..A76`, which equal the weights `B` (the FSAL stage).
    pub const A: [[f64; S]; S] = [
        // stage 1
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        // stage 2
        [0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        // stage 3
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        // stage 4
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        // stage 5
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 6
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
            0.0,
        ],
        // stage 7 (FSAL: a_7j = b_j)
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
            0.0,
        ],
    ];

    /// Fifth-order weights `b_j` (= `A71..A76` of `CDOPRI`; `b_2 = b_7 = 0`).
    pub const B: [f64; S] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ];

    /// Error weights `E1..E7` of `CDOPRI`: `E = b - bhat` (fifth-order minus
    /// embedded fourth-order weights). `DOPCOR` forms the local error
    /// estimate as `h * sum_j E[j] * k_j`, with `k_7` the FSAL stage.
    pub const E: [f64; S] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];

    /// Number of dense-output coefficient rows beyond `r1..r4`.
    pub const M: usize = 1;

    /// Shampine's dense-output weights `D1..D7` of `CDOPRI`:
    /// `r5 = h * sum_j D[0][j] * k_j` (`CONT(4*NRD+J)` in `DOPCOR`).
    pub const D: [[f64; S]; M] = [
        // r5
        [
            -12715105075.0 / 11282082432.0,
            0.0,
            87487479700.0 / 32700410799.0,
            -10690763975.0 / 1880347072.0,
            701980252875.0 / 199316789632.0,
            -1453857185.0 / 822651844.0,
            69997945.0 / 29380423.0,
        ],
    ];
}

/// Dormand-Prince 8(5,3) ("DOP853") with its order-7 dense output.
///
/// Source: `dop853.f`, `PARAMETER` statements at the top of subroutine
/// `DP86CO` (names `c2..c16`, `a21..a1615`, `b1..b12`, `bhh1..bhh3`,
/// `er1..er12`, `d41..d716`). In `DP86CO` the work arrays are reused:
/// `K2` holds `k_11`, `K3` holds `k_12`, `K4` holds the FSAL stage `k_13`
/// after acceptance, and for dense output `K10`, `K2`, `K3` are overwritten
/// by `k_14`, `k_15`, `k_16`.
#[allow(dead_code)]
pub(crate) mod dop853 {
    /// Number of stages: 12 step stages (indices 0..=11), the FSAL stage
    /// `f(t + h, y_new)` (index 12) and three dense-output stages
    /// (indices 13..=15).
    pub const S: usize = 16;

    /// Number of stages evaluated in every step (the FSAL stage excluded).
    pub const STEP_STAGES: usize = 12;

    /// Nodes: `c2..c11`, `c14..c16` of `DP86CO`; `c_12 = c_13 = 1` (stage 12
    /// and the FSAL stage are evaluated at `XPH = X + H`).
    pub const C: [f64; S] = [
        0.0,
        0.526001519587677318785587544488e-1,
        0.789002279381515978178381316732e-1,
        0.118350341907227396726757197510,
        0.281649658092772603273242802490,
        0.333333333333333333333333333333,
        0.25,
        0.307692307692307692307692307692,
        0.651282051282051282051282051282,
        0.6,
        0.857142857142857142857142857142,
        1.0,
        1.0,
        0.1,
        0.2,
        0.777777777777777777777777777778,
    ];

    /// Runge-Kutta matrix: rows 2..12 from `a21..a1211`, row 13 = `b1..b12`
    /// (FSAL), rows 14..16 from `a141..a1413`, `a151..a1514`,
    /// `a161..a1615` of `DP86CO`.
    pub const A: [[f64; S]; S] = [
        // stage 1
        [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ],
        // stage 2
        [
            5.26001519587677318785587544488e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 3
        [
            1.97250569845378994544595329183e-2,
            5.91751709536136983633785987549e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 4
        [
            2.95875854768068491816892993775e-2,
            0.0,
            8.87627564304205475450678981324e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 5
        [
            2.41365134159266685502369798665e-1,
            0.0,
            -8.84549479328286085344864962717e-1,
            9.24834003261792003115737966543e-1,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 6
        [
            3.7037037037037037037037037037e-2,
            0.0,
            0.0,
            1.70828608729473871279604482173e-1,
            1.25467687566822425016691814123e-1,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 7
        [
            3.7109375e-2,
            0.0,
            0.0,
            1.70252211019544039314978060272e-1,
            6.02165389804559606850219397283e-2,
            -1.7578125e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 8
        [
            3.70920001185047927108779319836e-2,
            0.0,
            0.0,
            1.70383925712239993810214054705e-1,
            1.07262030446373284651809199168e-1,
            -1.53194377486244017527936158236e-2,
            8.27378916381402288758473766002e-3,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 9
        [
            6.24110958716075717114429577812e-1,
            0.0,
            0.0,
            -3.36089262944694129406857109825,
            -8.68219346841726006818189891453e-1,
            2.75920996994467083049415600797e1,
            2.01540675504778934086186788979e1,
            -4.34898841810699588477366255144e1,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 10
        [
            4.77662536438264365890433908527e-1,
            0.0,
            0.0,
            -2.48811461997166764192642586468,
            -5.90290826836842996371446475743e-1,
            2.12300514481811942347288949897e1,
            1.52792336328824235832596922938e1,
            -3.32882109689848629194453265587e1,
            -2.03312017085086261358222928593e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 11
        [
            -9.3714243008598732571704021658e-1,
            0.0,
            0.0,
            5.18637242884406370830023853209,
            1.09143734899672957818500254654,
            -8.14978701074692612513997267357,
            -1.85200656599969598641566180701e1,
            2.27394870993505042818970056734e1,
            2.49360555267965238987089396762,
            -3.0467644718982195003823669022,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 12
        [
            2.27331014751653820792359768449,
            0.0,
            0.0,
            -1.05344954667372501984066689879e1,
            -2.00087205822486249909675718444,
            -1.79589318631187989172765950534e1,
            2.79488845294199600508499808837e1,
            -2.85899827713502369474065508674,
            -8.87285693353062954433549289258,
            1.23605671757943030647266201528e1,
            6.43392746015763530355970484046e-1,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 13: FSAL, f(t + h, y_new), a_13j = b_j
        [
            5.42937341165687622380535766363e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            4.45031289275240888144113950566,
            1.89151789931450038304281599044,
            -5.8012039600105847814672114227,
            3.1116436695781989440891606237e-1,
            -1.52160949662516078556178806805e-1,
            2.01365400804030348374776537501e-1,
            4.47106157277725905176885569043e-2,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // stage 14: dense-output stage (A141..)
        [
            5.61675022830479523392909219681e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            2.53500210216624811088794765333e-1,
            -2.46239037470802489917441475441e-1,
            -1.24191423263816360469010140626e-1,
            1.5329179827876569731206322685e-1,
            8.20105229563468988491666602057e-3,
            7.56789766054569976138603589584e-3,
            -8.298e-3,
            0.0,
            0.0,
            0.0,
        ],
        // stage 15: dense-output stage (A151..)
        [
            3.18346481635021405060768473261e-2,
            0.0,
            0.0,
            0.0,
            0.0,
            2.83009096723667755288322961402e-2,
            5.35419883074385676223797384372e-2,
            -5.49237485713909884646569340306e-2,
            0.0,
            0.0,
            -1.08347328697249322858509316994e-4,
            3.82571090835658412954920192323e-4,
            -3.40465008687404560802977114492e-4,
            1.41312443674632500278074618366e-1,
            0.0,
            0.0,
        ],
        // stage 16: dense-output stage (A161..)
        [
            -4.28896301583791923408573538692e-1,
            0.0,
            0.0,
            0.0,
            0.0,
            -4.69762141536116384314449447206,
            7.68342119606259904184240953878,
            4.06898981839711007970213554331,
            3.56727187455281109270669543021e-1,
            0.0,
            0.0,
            0.0,
            -1.39902416515901462129418009734e-3,
            2.9475147891527723389556272149,
            -9.15095847217987001081870187138,
            0.0,
        ],
    ];

    /// Eighth-order weights `b1, b6..b12` of `DP86CO` (`b_2..b_5 = 0`).
    pub const B: [f64; S] = [
        5.42937341165687622380535766363e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        4.45031289275240888144113950566,
        1.89151789931450038304281599044,
        -5.8012039600105847814672114227,
        3.1116436695781989440891606237e-1,
        -1.52160949662516078556178806805e-1,
        2.01365400804030348374776537501e-1,
        4.47106157277725905176885569043e-2,
        0.0,
        0.0,
        0.0,
        0.0,
    ];

    /// Fifth-order error weights `er1, er6..er12` of `DP86CO`:
    /// `err5_i = sum_j E5[j] * k_j` (multiplied by `|h|` only at the end of
    /// the error norm, see `DP86CO`).
    pub const E5: [f64; S] = [
        0.1312004499419488073250102996e-1,
        0.0,
        0.0,
        0.0,
        0.0,
        -0.1225156446376204440720569753e1,
        -0.4957589496572501915214079952,
        0.1664377182454986536961530415e1,
        -0.3503288487499736816886487290,
        0.3341791187130174790297318841,
        0.8192320648511571246570742613e-1,
        -0.2235530786388629525884427845e-1,
        0.0,
        0.0,
        0.0,
        0.0,
    ];

    /// Third-order error weights: `B` minus `bhh1, bhh2, bhh3` of `DP86CO` at
    /// stages 1, 9 and 12, so that `err3_i = sum_j E3[j] * k_j` equals
    /// Hairer's `K4(I) - BHH1*K1(I) - BHH2*K9(I) - BHH3*K3(I)` (where `K4`
    /// holds `sum_j b_j k_j` and `K3` holds `k_12`).
    pub const E3: [f64; S] = [
        5.42937341165687622380535766363e-2 - 0.244094488188976377952755905512,
        0.0,
        0.0,
        0.0,
        0.0,
        4.45031289275240888144113950566,
        1.89151789931450038304281599044,
        -5.8012039600105847814672114227,
        3.1116436695781989440891606237e-1 - 0.733846688281611857341361741547,
        -1.52160949662516078556178806805e-1,
        2.01365400804030348374776537501e-1,
        4.47106157277725905176885569043e-2 - 0.220588235294117647058823529412e-1,
        0.0,
        0.0,
        0.0,
        0.0,
    ];

    /// Weights `bhh1, bhh2, bhh3` of `DP86CO` placed at stages 1, 9 and 12
    /// (a third-order quadrature-type formula; `E3 = B - BHH`).
    pub const BHH: [f64; S] = [
        0.244094488188976377952755905512,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.733846688281611857341361741547,
        0.0,
        0.0,
        0.220588235294117647058823529412e-1,
        0.0,
        0.0,
        0.0,
        0.0,
    ];

    /// Number of dense-output coefficient rows beyond `r1..r4`.
    pub const M: usize = 4;

    /// Dense-output weights `d41..d416`, `d51..d516`, `d61..d616`,
    /// `d71..d716` of `DP86CO`: `r(5 + m) = h * sum_j D[m][j] * k_j` over
    /// `k_1, k_6..k_16` (`CONT(J+NRD*4)..CONT(J+NRD*7)`), with `k_13` the FSAL
    /// stage and `k_14..k_16` the extra dense-output stages.
    pub const D: [[f64; S]; M] = [
        // r5 (d4*)
        [
            -0.84289382761090128651353491142e1,
            0.0,
            0.0,
            0.0,
            0.0,
            0.56671495351937776962531783590,
            -0.30689499459498916912797304727e1,
            0.23846676565120698287728149680e1,
            0.21170345824450282767155149946e1,
            -0.87139158377797299206789907490,
            0.22404374302607882758541771650e1,
            0.63157877876946881815570249290,
            -0.88990336451333310820698117400e-1,
            0.18148505520854727256656404962e2,
            -0.91946323924783554000451984436e1,
            -0.44360363875948939664310572000e1,
        ],
        // r6 (d5*)
        [
            0.10427508642579134603413151009e2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.24228349177525818288430175319e3,
            0.16520045171727028198505394887e3,
            -0.37454675472269020279518312152e3,
            -0.22113666853125306036270938578e2,
            0.77334326684722638389603898808e1,
            -0.30674084731089398182061213626e2,
            -0.93321305264302278729567221706e1,
            0.15697238121770843886131091075e2,
            -0.31139403219565177677282850411e2,
            -0.93529243588444783865713862664e1,
            0.35816841486394083752465898540e2,
        ],
        // r7 (d6*)
        [
            0.19985053242002433820987653617e2,
            0.0,
            0.0,
            0.0,
            0.0,
            -0.38703730874935176555105901742e3,
            -0.18917813819516756882830838328e3,
            0.52780815920542364900561016686e3,
            -0.11573902539959630126141871134e2,
            0.68812326946963000169666922661e1,
            -0.10006050966910838403183860980e1,
            0.77771377980534432092869265740,
            -0.27782057523535084065932004339e1,
            -0.60196695231264120758267380846e2,
            0.84320405506677161018159903784e2,
            0.11992291136182789328035130030e2,
        ],
        // r8 (d7*)
        [
            -0.25693933462703749003312586129e2,
            0.0,
            0.0,
            0.0,
            0.0,
            -0.15418974869023643374053993627e3,
            -0.23152937917604549567536039109e3,
            0.35763911791061412378285349910e3,
            0.93405324183624310003907691704e2,
            -0.37458323136451633156875139351e2,
            0.10409964950896230045147246184e3,
            0.29840293426660503123344363579e2,
            -0.43533456590011143754432175058e2,
            0.96324553959188282948394950600e2,
            -0.39177261675615439165231486172e2,
            -0.14972683625798562581422125276e3,
        ],
    ];
}

#[cfg(test)]
mod tests {
    use super::{dop853, dopri5};

    // ------------------------------------------------------------------
    // Rooted trees and elementary weights (Butcher order conditions).
    // ------------------------------------------------------------------

    /// A rooted tree given by its order `|t|`, its density `gamma(t)` and
    /// the indices (into the same list) of the subtrees hanging off the root.
    struct Tree {
        order: usize,
        gamma: f64,
        children: Vec<usize>,
    }

    /// All rooted trees with at most `p` vertices (1, 1, 2, 4, 9, 20, 48,
    /// 115, ... of each order).
    fn trees_up_to(p: usize) -> Vec<Tree> {
        let mut list = vec![Tree {
            order: 1,
            gamma: 1.0,
            children: Vec::new(),
        }];
        for n in 2..=p {
            let mut fresh = Vec::new();
            let mut current = Vec::new();
            collect_forests(&list, 0, n - 1, n, &mut current, &mut fresh);
            list.extend(fresh);
        }
        list
    }

    /// Enumerates the multisets (non-decreasing index sequences) of trees
    /// whose orders add up to `remaining`; each one, grafted on a new root,
    /// is a tree of order `n`.
    fn collect_forests(
        list: &[Tree],
        start: usize,
        remaining: usize,
        n: usize,
        current: &mut Vec<usize>,
        out: &mut Vec<Tree>,
    ) {
        if remaining == 0 {
            let gamma = current.iter().fold(n as f64, |g, &c| g * list[c].gamma);
            out.push(Tree {
                order: n,
                gamma,
                children: current.clone(),
            });
            return;
        }
        for idx in start..list.len() {
            if list[idx].order <= remaining {
                current.push(idx);
                collect_forests(list, idx, remaining - list[idx].order, n, current, out);
                current.pop();
            }
        }
    }

    /// Stage vectors `g(t)` with `g(root) = 1` and
    /// `g(t)_i = prod_children (A g(u))_i`; the order condition of `t` for
    /// weights `w` reads `w . g(t) = 1 / gamma(t)`.
    fn stage_vectors<const S: usize>(a: &[[f64; S]; S], trees: &[Tree]) -> Vec<[f64; S]> {
        let mut g: Vec<[f64; S]> = Vec::with_capacity(trees.len());
        for t in trees {
            let mut v = [1.0; S];
            for &c in &t.children {
                let gc = g[c];
                for i in 0..S {
                    let mut sum = 0.0;
                    for j in 0..S {
                        sum += a[i][j] * gc[j];
                    }
                    v[i] *= sum;
                }
            }
            g.push(v);
        }
        g
    }

    fn dot<const S: usize>(x: &[f64; S], y: &[f64; S]) -> f64 {
        x.iter().zip(y.iter()).map(|(a, b)| a * b).sum()
    }

    /// Largest `|w . g(t) - theta^|t| / gamma(t)|` over trees of exactly
    /// order `order`.
    fn max_defect<const S: usize>(
        w: &[f64; S],
        trees: &[Tree],
        g: &[[f64; S]],
        order: usize,
        theta: f64,
    ) -> f64 {
        trees
            .iter()
            .zip(g.iter())
            .filter(|(t, _)| t.order == order)
            .map(|(t, gt)| (dot(w, gt) - theta.powi(order as i32) / t.gamma).abs())
            .fold(0.0, f64::max)
    }

    /// Largest `|w . g(t)|` over trees of exactly order `order` (for error
    /// weights, which must annihilate the low-order conditions).
    fn max_annihilation<const S: usize>(
        w: &[f64; S],
        trees: &[Tree],
        g: &[[f64; S]],
        order: usize,
    ) -> f64 {
        trees
            .iter()
            .zip(g.iter())
            .filter(|(t, _)| t.order == order)
            .map(|(_, gt)| dot(w, gt).abs())
            .fold(0.0, f64::max)
    }

    fn check_row_sums<const S: usize>(c: &[f64; S], a: &[[f64; S]; S]) {
        for s in 0..S {
            let sum: f64 = a[s].iter().sum();
            assert!(
                (c[s] - sum).abs() <= 1e-14,
                "stage {}: c = {:e}, sum of a = {:e}",
                s,
                c[s],
                sum
            );
            for j in s..S {
                assert_eq!(
                    a[s][j], 0.0,
                    "A[{}][{}] must be zero (explicit method)",
                    s, j
                );
            }
        }
    }

    #[test]
    fn tree_counts() {
        let trees = trees_up_to(8);
        let mut count = [0usize; 9];
        for t in &trees {
            count[t.order] += 1;
        }
        assert_eq!(&count[1..], &[1, 1, 2, 4, 9, 20, 48, 115]);
    }

    // ------------------------------------------------------------------
    // Dense output in Hairer's nested form (CONTD5 / CONTD8).
    // ------------------------------------------------------------------

    /// `CONTD5` of dopri5.f with `r = [CON(I), CON(ND+I), ..., CON(4*ND+I)]`.
    fn contd5(r: &[f64; 5], s: f64) -> f64 {
        let s1 = 1.0 - s;
        r[0] + s * (r[1] + s1 * (r[2] + s * (r[3] + s1 * r[4])))
    }

    /// `CONTD8` of dop853.f with `r = [CON(I), ..., CON(I+ND*7)]`.
    fn contd8(r: &[f64; 8], s: f64) -> f64 {
        let s1 = 1.0 - s;
        let conpar = r[4] + s * (r[5] + s1 * (r[6] + s * r[7]));
        r[0] + s * (r[1] + s1 * (r[2] + s * (r[3] + s1 * conpar)))
    }

    /// Evaluates every stage (step, FSAL and dense stages) of a scalar ODE
    /// `y' = f(t, y)` for one step of size `h` from `(t0, y0)`.
    fn all_stages<const S: usize>(
        f: &dyn Fn(f64, f64) -> f64,
        c: &[f64; S],
        a: &[[f64; S]; S],
        t0: f64,
        y0: f64,
        h: f64,
    ) -> [f64; S] {
        let mut k = [0.0; S];
        for s in 0..S {
            let mut incr = 0.0;
            for j in 0..s {
                incr += a[s][j] * k[j];
            }
            k[s] = f(t0 + c[s] * h, y0 + h * incr);
        }
        k
    }

    /// Hairer's first four dense coefficients from `y0`, `y1`, `f0 = k_1`
    /// and `f1` = FSAL stage.
    fn first_four(y0: f64, y1: f64, f0: f64, f1: f64, h: f64) -> [f64; 4] {
        let ydiff = y1 - y0;
        let bspl = h * f0 - ydiff;
        [y0, ydiff, bspl, ydiff - h * f1 - bspl]
    }

    fn dopri5_dense(y0: f64, k: &[f64; dopri5::S], h: f64) -> (f64, [f64; 5]) {
        let y1 = y0 + h * dot(&dopri5::B, k);
        let r = first_four(y0, y1, k[0], k[6], h);
        let r5 = h * dot(&dopri5::D[0], k);
        (y1, [r[0], r[1], r[2], r[3], r5])
    }

    fn dop853_dense(y0: f64, k: &[f64; dop853::S], h: f64) -> (f64, [f64; 8]) {
        let y1 = y0 + h * dot(&dop853::B, k);
        let r = first_four(y0, y1, k[0], k[12], h);
        let mut out = [r[0], r[1], r[2], r[3], 0.0, 0.0, 0.0, 0.0];
        for m in 0..dop853::M {
            out[4 + m] = h * dot(&dop853::D[m], k);
        }
        (y1, out)
    }

    /// Weights `b_j(theta)` of the continuous extension
    /// `y(theta) = y0 + h * sum_j b_j(theta) k_j`, obtained by feeding the
    /// (linear) dense coefficients of each `k_j` through `contd`.
    fn continuous_weights<const S: usize>(
        b: &[f64; S],
        d: &[[f64; S]],
        fsal: usize,
        theta: f64,
        contd: &dyn Fn(&[f64], f64) -> f64,
    ) -> [f64; S] {
        let mut w = [0.0; S];
        for j in 0..S {
            let e0 = if j == 0 { 1.0 } else { 0.0 };
            let ef = if j == fsal { 1.0 } else { 0.0 };
            let r3 = e0 - b[j];
            let mut r = vec![0.0, b[j], r3, b[j] - ef - r3];
            for row in d {
                r.push(row[j]);
            }
            w[j] = contd(&r, theta);
        }
        w
    }

    fn contd5_slice(r: &[f64], s: f64) -> f64 {
        contd5(&[r[0], r[1], r[2], r[3], r[4]], s)
    }

    fn contd8_slice(r: &[f64], s: f64) -> f64 {
        contd8(&[r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7]], s)
    }

    const THETAS: [f64; 6] = [0.0, 0.1, 0.3, 0.5, 0.77, 1.0];

    // ------------------------------------------------------------------
    // DOPRI5
    // ------------------------------------------------------------------

    #[test]
    fn dopri5_weights_sum_to_one() {
        let sum: f64 = dopri5::B.iter().sum();
        assert!((sum - 1.0).abs() <= 1e-15, "sum b = {:e}", sum);
        let sum_e: f64 = dopri5::E.iter().sum();
        assert!(sum_e.abs() <= 1e-16, "sum e = {:e}", sum_e);
    }

    #[test]
    fn dopri5_nodes_are_row_sums() {
        // No stage of dopri5.f violates c_s = sum_j a_sj.
        check_row_sums(&dopri5::C, &dopri5::A);
    }

    #[test]
    fn dopri5_fsal_stage() {
        assert_eq!(dopri5::C[6], 1.0);
        assert_eq!(dopri5::C[5], 1.0);
        for j in 0..dopri5::S {
            assert_eq!(dopri5::A[6][j], dopri5::B[j]);
        }
        assert_eq!(dopri5::B[1], 0.0);
        assert_eq!(dopri5::B[6], 0.0);
    }

    #[test]
    fn dopri5_order_conditions() {
        let trees = trees_up_to(6);
        let g = stage_vectors(&dopri5::A, &trees);
        for order in 1..=5 {
            let d = max_defect(&dopri5::B, &trees, &g, order, 1.0);
            assert!(d <= 1e-14, "order {}: defect {:e}", order, d);
        }
        // The method is of order exactly 5.
        assert!(max_defect(&dopri5::B, &trees, &g, 6, 1.0) > 1e-4);

        // Embedded solution bhat = b - e is of order exactly 4.
        let mut bhat = [0.0; dopri5::S];
        for j in 0..dopri5::S {
            bhat[j] = dopri5::B[j] - dopri5::E[j];
        }
        for order in 1..=4 {
            let d = max_defect(&bhat, &trees, &g, order, 1.0);
            assert!(d <= 1e-14, "embedded order {}: defect {:e}", order, d);
            let z = max_annihilation(&dopri5::E, &trees, &g, order);
            assert!(z <= 1e-14, "E . g(t) for order {}: {:e}", order, z);
        }
        assert!(max_defect(&bhat, &trees, &g, 5, 1.0) > 1e-4);
        // Hairer's bhat_7 = 1/40 (e7 = -1/40 since b_7 = 0).
        assert!((bhat[6] - 1.0 / 40.0).abs() <= 1e-17);
    }

    #[test]
    fn dopri5_dense_output_endpoints() {
        // Arbitrary stage values: s = 0 returns y0 and s = 1 returns y_new.
        let k = [0.3, -1.2, 2.5, 0.7, -0.4, 1.9, -2.2];
        let (y0, h) = (1.25, 0.37);
        let (y1, r) = dopri5_dense(y0, &k, h);
        assert_eq!(contd5(&r, 0.0), y0);
        assert!((contd5(&r, 1.0) - y1).abs() <= 1e-15 * y1.abs().max(1.0));
    }

    #[test]
    fn dopri5_dense_output_exact_for_polynomials() {
        // y' = t^k, y(t0) = y0: the dense output (continuous order 4) is exact
        // for k <= 3, i.e. polynomial solutions of degree <= 4.
        let (t0, y0, h) = (0.3, 0.5, 0.7);
        let mut first_failure = 0.0;
        for p in 0..=4 {
            let f = move |t: f64, _y: f64| t.powi(p);
            let k = all_stages(&f, &dopri5::C, &dopri5::A, t0, y0, h);
            let (y1, r) = dopri5_dense(y0, &k, h);
            let exact = |t: f64| y0 + (t.powi(p + 1) - t0.powi(p + 1)) / (p + 1) as f64;
            // the step itself is of order 5: exact up to t^4
            assert!((y1 - exact(t0 + h)).abs() <= 1e-14, "p = {}: y1 error", p);
            let mut worst: f64 = 0.0;
            for &s in &THETAS {
                worst = worst.max((contd5(&r, s) - exact(t0 + s * h)).abs());
            }
            if p <= 3 {
                assert!(worst <= 1e-14, "p = {}: dense error {:e}", p, worst);
            } else {
                first_failure = worst;
            }
        }
        // k = 4 (solution of degree 5) is beyond the interpolant's degree.
        assert!(
            first_failure > 1e-6,
            "dense output unexpectedly exact for t^4"
        );
    }

    #[test]
    fn dopri5_dense_output_order_conditions() {
        let trees = trees_up_to(5);
        let g = stage_vectors(&dopri5::A, &trees);
        for &theta in &THETAS {
            let w = continuous_weights(&dopri5::B, &dopri5::D, 6, theta, &contd5_slice);
            for order in 1..=4 {
                let d = max_defect(&w, &trees, &g, order, theta);
                assert!(d <= 1e-14, "theta {} order {}: {:e}", theta, order, d);
            }
        }
        // continuous order is exactly 4
        let w = continuous_weights(&dopri5::B, &dopri5::D, 6, 0.5, &contd5_slice);
        assert!(max_defect(&w, &trees, &g, 5, 0.5) > 1e-6);
    }

    // ------------------------------------------------------------------
    // DOP853
    // ------------------------------------------------------------------

    #[test]
    fn dop853_weights_sum_to_one() {
        let sum: f64 = dop853::B.iter().sum();
        assert!((sum - 1.0).abs() <= 1e-14, "sum b = {:e}", sum);
        for j in dop853::STEP_STAGES..dop853::S {
            assert_eq!(dop853::B[j], 0.0);
            assert_eq!(dop853::E5[j], 0.0);
            assert_eq!(dop853::E3[j], 0.0);
        }
    }

    #[test]
    fn dop853_nodes_are_row_sums() {
        // No stage of dop853.f (including the dense stages 14..16) violates
        // c_s = sum_j a_sj; the 30-digit literals agree to about 1e-29.
        check_row_sums(&dop853::C, &dop853::A);
    }

    #[test]
    fn dop853_fsal_stage() {
        assert_eq!(dop853::C[11], 1.0);
        assert_eq!(dop853::C[12], 1.0);
        for j in 0..dop853::S {
            assert_eq!(dop853::A[12][j], dop853::B[j]);
        }
        for j in 1..5 {
            assert_eq!(dop853::B[j], 0.0);
        }
    }

    #[test]
    fn dop853_quadrature_conditions() {
        for k in 0..=7 {
            let sum: f64 = (0..dop853::S)
                .map(|i| dop853::B[i] * dop853::C[i].powi(k))
                .sum();
            let want = 1.0 / (k + 1) as f64;
            assert!((sum - want).abs() <= 1e-14, "k = {}: {:e}", k, sum - want);
        }
        let sum8: f64 = (0..dop853::S)
            .map(|i| dop853::B[i] * dop853::C[i].powi(8))
            .sum();
        assert!((sum8 - 1.0 / 9.0).abs() > 1e-7);
    }

    #[test]
    fn dop853_order_conditions() {
        // All 200 order conditions up to order 8 (1+1+2+4+9+20+48+115 trees).
        let trees = trees_up_to(8);
        let g = stage_vectors(&dop853::A, &trees);
        for order in 1..=8 {
            let d = max_defect(&dop853::B, &trees, &g, order, 1.0);
            assert!(d <= 1e-13, "order {}: defect {:e}", order, d);
        }
        let trees9 = trees_up_to(9);
        let g9 = stage_vectors(&dop853::A, &trees9);
        assert!(max_defect(&dop853::B, &trees9, &g9, 9, 1.0) > 1e-7);
    }

    #[test]
    fn dop853_error_estimators() {
        let trees = trees_up_to(6);
        let g = stage_vectors(&dop853::A, &trees);
        // err5 = sum E5 k: B - E5 is a fifth-order formula, so E5 annihilates
        // every condition up to order 5 (and not order 6).
        for order in 1..=5 {
            let z = max_annihilation(&dop853::E5, &trees, &g, order);
            assert!(z <= 1e-13, "E5 order {}: {:e}", order, z);
        }
        assert!(max_annihilation(&dop853::E5, &trees, &g, 6) > 1e-5);
        // err3 = sum E3 k with E3 = B - BHH: BHH (stages 1, 9, 12) is of
        // order 3.
        for order in 1..=3 {
            let z = max_annihilation(&dop853::E3, &trees, &g, order);
            assert!(z <= 1e-14, "E3 order {}: {:e}", order, z);
            let d = max_defect(&dop853::BHH, &trees, &g, order, 1.0);
            assert!(d <= 1e-14, "BHH order {}: {:e}", order, d);
        }
        assert!(max_annihilation(&dop853::E3, &trees, &g, 4) > 1e-3);
        for j in 0..dop853::S {
            let bhh = dop853::B[j] - dop853::E3[j];
            assert!((bhh - dop853::BHH[j]).abs() <= 1e-16, "stage {}", j);
            if ![0, 8, 11].contains(&j) {
                assert_eq!(dop853::BHH[j], 0.0);
            }
        }
        // E5 is non-zero exactly at stages 1, 6..12.
        for j in 0..dop853::S {
            let nonzero = j == 0 || (5..=11).contains(&j);
            assert_eq!(dop853::E5[j] != 0.0, nonzero, "stage {}", j);
        }
    }

    #[test]
    fn dop853_dense_output_endpoints() {
        let mut k = [0.0; dop853::S];
        for (j, kj) in k.iter_mut().enumerate() {
            *kj = ((j as f64) * 0.7).sin() + 0.1 * j as f64;
        }
        let (y0, h) = (-0.75, 0.21);
        let (y1, r) = dop853_dense(y0, &k, h);
        assert_eq!(contd8(&r, 0.0), y0);
        assert!((contd8(&r, 1.0) - y1).abs() <= 1e-15 * y1.abs().max(1.0));
        // D uses k_1, k_6..k_16 only.
        for m in 0..dop853::M {
            for j in 1..5 {
                assert_eq!(dop853::D[m][j], 0.0);
            }
        }
    }

    #[test]
    fn dop853_dense_output_exact_for_polynomials() {
        // y' = t^k: the continuous extension (order 7, degree 7 in s) is
        // exact for k <= 6, i.e. polynomial solutions of degree <= 7.
        let (t0, y0, h) = (0.3, 0.5, 0.7);
        let mut first_failure = 0.0;
        for p in 0..=7 {
            let f = move |t: f64, _y: f64| t.powi(p);
            let k = all_stages(&f, &dop853::C, &dop853::A, t0, y0, h);
            let (y1, r) = dop853_dense(y0, &k, h);
            let exact = |t: f64| y0 + (t.powi(p + 1) - t0.powi(p + 1)) / (p + 1) as f64;
            assert!((y1 - exact(t0 + h)).abs() <= 1e-14, "p = {}: y1 error", p);
            let mut worst: f64 = 0.0;
            for &s in &THETAS {
                worst = worst.max((contd8(&r, s) - exact(t0 + s * h)).abs());
            }
            if p <= 6 {
                assert!(worst <= 1e-14, "p = {}: dense error {:e}", p, worst);
            } else {
                first_failure = worst;
            }
        }
        assert!(
            first_failure > 1e-9,
            "dense output unexpectedly exact for t^7"
        );
    }

    #[test]
    fn dop853_dense_output_order_conditions() {
        let trees = trees_up_to(8);
        let g = stage_vectors(&dop853::A, &trees);
        for &theta in &THETAS {
            let w = continuous_weights(&dop853::B, &dop853::D, 12, theta, &contd8_slice);
            for order in 1..=7 {
                let d = max_defect(&w, &trees, &g, order, theta);
                assert!(d <= 1e-13, "theta {} order {}: {:e}", theta, order, d);
            }
        }
        let w = continuous_weights(&dop853::B, &dop853::D, 12, 0.5, &contd8_slice);
        assert!(max_defect(&w, &trees, &g, 8, 0.5) > 1e-9);
    }

    #[test]
    fn dop853_nonlinear_step_is_eighth_order() {
        // y' = y on [0, h]: the local error of one step must shrink like h^9.
        let f = |_t: f64, y: f64| y;
        let err = |h: f64| {
            let k = all_stages(&f, &dop853::C, &dop853::A, 0.0, 1.0, h);
            (1.0 + h * dot(&dop853::B, &k) - h.exp()).abs()
        };
        let (e1, e2) = (err(0.8), err(0.4));
        let rate = (e1 / e2).log2();
        assert!(rate > 8.5 && rate < 9.5, "observed rate {}", rate);
    }
}
