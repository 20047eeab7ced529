//! Root finding on a bracket: Brent's method, used to place burns where the chief crosses a
//! scheduled argument of latitude (by the engine on its ephemeris, by an on-board loop on its
//! own propagation) and to locate integration events.

/// Brent's method (R. P. Brent, *Algorithms for Minimization without Derivatives*, 1973,
/// Ch. 4) for a root of `f` in `[a, b]` with `f(a)`, `f(b)` of opposite signs (or one zero),
/// to an interval of half-width `tol`. Returns the best estimate, within `tol` of the root.
pub fn brent_root(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fb == 0.0 {
        return b;
    }
    if fa == 0.0 {
        return a;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_roots_to_tolerance() {
        let f = |t: f64| (t - 1.234_567_89).powi(3) + 0.1 * (t - 1.234_567_89);
        let r = brent_root(f, 0.0, 3.0, f(0.0), f(3.0), 1e-12);
        assert!((r - 1.234_567_89).abs() < 1e-12);
        let g = |t: f64| t.cos();
        let r = brent_root(g, 1.0, 2.0, g(1.0), g(2.0), 1e-14);
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 1e-14);
    }
}
