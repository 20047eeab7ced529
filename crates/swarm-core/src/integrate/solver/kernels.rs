//! The vectorised inner loops of a step (AVX2 copies dispatched at run time, bit-identical to
//! the portable ones).

swarm_model::avx2_dispatch! {
    /// The squared scaled errors `(e_i / (atol + rtol max(|y_i|, |y_new_i|)))^2` of the error
    /// vectors `e5` and (if not empty) `e3`, in place (Hairer's error norm, before the sums).
    pub(crate) fn scaled_squares(e5: &mut [f64], e3: &mut [f64], y: &[f64], y_new: &[f64], atol: f64, rtol: f64)
        = scaled_squares_portable;
}

/// [`scaled_squares`]' body: branch-free loops over zipped slices, which the compiler
/// vectorises (divisions included).
#[inline(always)]
fn scaled_squares_portable(
    e5: &mut [f64],
    e3: &mut [f64],
    y: &[f64],
    y_new: &[f64],
    atol: f64,
    rtol: f64,
) {
    let n = e5.len();
    let (y, y_new) = (&y[..n], &y_new[..n]);
    let inv = |a: f64, b: f64| 1.0 / (atol + rtol * a.abs().max(b.abs()));
    if e3.is_empty() {
        for ((e, a), b) in e5.iter_mut().zip(y).zip(y_new) {
            *e = (*e * inv(*a, *b)).powi(2);
        }
    } else {
        let e3 = &mut e3[..n];
        for (((e, f), a), b) in e5.iter_mut().zip(e3.iter_mut()).zip(y).zip(y_new) {
            let s = inv(*a, *b);
            *e = (*e * s).powi(2);
            *f = (*f * s).powi(2);
        }
    }
}

swarm_model::avx2_dispatch! {
    /// True if no component of `v` is infinite or NaN.
    pub(super) fn all_finite(v: &[f64]) -> bool = all_finite_portable;
}

/// [`all_finite`]'s body: the exponent field of every component compared with all ones, in a
/// branch-free loop the compiler vectorises.
#[inline(always)]
fn all_finite_portable(v: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    let mut bad = 0u64;
    for x in v {
        bad |= u64::from(x.to_bits() & EXPONENT == EXPONENT);
    }
    bad == 0
}

swarm_model::avx2_dispatch! {
    /// `out = base + h * sum_j c_j k_j` over the nonzero `c_j` (`base` absent: zero), with `k`
    /// the stage matrix of vectors of length `dim`.
    pub(crate) fn lincomb(out: &mut [f64], base: Option<&[f64]>, h: f64, c: &[f64], k: &[f64], dim: usize)
        = lincomb_portable;
}

/// [`lincomb`]'s body. Terms are applied four at a time in one pass over `out`, which the
/// compiler vectorises; no allocation.
#[inline(always)]
fn lincomb_portable(
    out: &mut [f64],
    base: Option<&[f64]>,
    h: f64,
    c: &[f64],
    k: &[f64],
    dim: usize,
) {
    let mut terms: [(f64, usize); 16] = [(0.0, 0); 16];
    let mut nt = 0;
    for (j, cj) in c.iter().enumerate() {
        if *cj != 0.0 {
            terms[nt] = (h * cj, j);
            nt += 1;
        }
    }
    let out = &mut out[..dim];
    let mut groups = terms[..nt].chunks(4);
    // The first group adds to `base` (or to zero) directly: the same sums as copying `base` into
    // `out` first, without the copy.
    match (groups.next(), base) {
        (None, Some(b)) => out.copy_from_slice(&b[..dim]),
        (None, None) => out.fill(0.0),
        (Some(g), Some(b)) => add_terms(out, g, k, dim, |i, _| b[i]),
        (Some(g), None) => add_terms(out, g, k, dim, |_, _| 0.0),
    }
    for g in groups {
        add_terms(out, g, k, dim, |_, o| o);
    }
}

/// `out[i] = start(i, out[i]) + sum_g a_g k_{j_g}[i]` for a group of up to four terms `(a, j)`.
#[inline(always)]
fn add_terms(
    out: &mut [f64],
    g: &[(f64, usize)],
    k: &[f64],
    dim: usize,
    start: impl Fn(usize, f64) -> f64,
) {
    let kv = |j: usize| &k[j * dim..(j + 1) * dim];
    match *g {
        [(a0, j0), (a1, j1), (a2, j2), (a3, j3)] => {
            let (k0, k1, k2, k3) = (kv(j0), kv(j1), kv(j2), kv(j3));
            for (i, o) in out.iter_mut().enumerate() {
                *o = start(i, *o) + (a0 * k0[i] + a1 * k1[i] + a2 * k2[i] + a3 * k3[i]);
            }
        }
        [(a0, j0), (a1, j1), (a2, j2)] => {
            let (k0, k1, k2) = (kv(j0), kv(j1), kv(j2));
            for (i, o) in out.iter_mut().enumerate() {
                *o = start(i, *o) + (a0 * k0[i] + a1 * k1[i] + a2 * k2[i]);
            }
        }
        [(a0, j0), (a1, j1)] => {
            let (k0, k1) = (kv(j0), kv(j1));
            for (i, o) in out.iter_mut().enumerate() {
                *o = start(i, *o) + (a0 * k0[i] + a1 * k1[i]);
            }
        }
        [(a0, j0)] => {
            let k0 = kv(j0);
            for (i, o) in out.iter_mut().enumerate() {
                *o = start(i, *o) + a0 * k0[i];
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::solver::test_support::uniform;

    /// The dispatched stage sum (AVX2 on a CPU that has it) gives the baseline copy's numbers
    /// bit for bit, over the shapes the integrators use (DOP853: 16 stages).
    #[test]
    fn lincomb_copies_agree_bit_for_bit() {
        for dim in [6, 12, 190, 192, 384] {
            let k = uniform(16 * dim, dim as u64);
            let base = uniform(dim, 7);
            let mut c = uniform(16, 3);
            c[2] = 0.0;
            c[5] = 0.0;
            for nc in [1, 3, 9, 12, 16] {
                for b in [Some(&base[..]), None] {
                    let (mut x, mut y) = (vec![0.0; dim], vec![0.0; dim]);
                    lincomb(&mut x, b, 0.37, &c[..nc], &k, dim);
                    lincomb_portable(&mut y, b, 0.37, &c[..nc], &k, dim);
                    assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()));
                }
            }
        }
    }

    /// The error-norm kernel equals the scalar formula bit for bit (AVX2 copy or not), with
    /// and without the second estimate; the finiteness check sees every infinity and NaN.
    #[test]
    fn error_kernels_match_the_scalar_formulas() {
        let (atol, rtol) = (1e-7, 1e-10);
        for dim in [6, 190, 384] {
            let (y, y_new, e) = (uniform(dim, 1), uniform(dim, 2), uniform(dim, 3));
            let want: Vec<f64> = (0..dim)
                .map(|i| (e[i] * (1.0 / (atol + rtol * y[i].abs().max(y_new[i].abs())))).powi(2))
                .collect();
            let (mut e5, mut e3) = (e.clone(), e.clone());
            scaled_squares(&mut e5, &mut e3, &y, &y_new, atol, rtol);
            let mut alone = e.clone();
            scaled_squares(&mut alone, &mut [], &y, &y_new, atol, rtol);
            for got in [&e5, &e3, &alone] {
                assert!(got
                    .iter()
                    .zip(&want)
                    .all(|(p, q)| p.to_bits() == q.to_bits()));
            }
            let mut v = uniform(dim, 4);
            assert!(all_finite(&v) && all_finite_portable(&v));
            for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                for at in [0, dim / 2, dim - 1] {
                    let keep = v[at];
                    v[at] = bad;
                    assert!(!all_finite(&v) && !all_finite_portable(&v), "{bad} at {at}");
                    v[at] = keep;
                }
            }
        }
    }
}
