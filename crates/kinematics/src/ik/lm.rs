//! Levenberg–Marquardt with Sugihara's damping (SPEC Eq. 3.30–3.32).

use super::Step;
use crate::{Jacobian, MAX_JOINTS};
use nalgebra::Vector6;

/// `Δθ = (J̃ᵀJ̃ + W_n)⁻¹·J̃ᵀẽ` with `W_n = (E + w̃)·I` (Eq. 3.31–3.32), `J̃`, `ẽ` already weighted
/// by `W_e^{1/2}`; only the first `n` joints (columns of `jac`) take part, the rest of the step
/// is zero.
///
/// Solved in task space as `J̃ᵀ·(J̃J̃ᵀ + (E + w̃)·I₆)⁻¹·ẽ` — the same vector by the push-through
/// identity, but a 6×6 system for any joint count. The symmetric product is formed on one
/// triangle only and factorised by a fixed-size, allocation-free LDLᵀ (square-root-free
/// Cholesky) on the stack — the same solution as a general Cholesky, to rounding. `None`
/// when the damped matrix is not positive definite (only possible with w̃ = 0 at a
/// singularity) or holds NaN.
#[inline]
#[allow(clippy::needless_range_loop)] // index loops read as the formulas
pub fn step(jac: &Jacobian, e: &Vector6<f64>, big_e: f64, bias: f64, n: usize) -> Option<Step> {
    let n = n.min(MAX_JOINTS);
    let damping = big_e + bias;
    // Lower triangle of A = J̃J̃ᵀ + damping·I, a[r][c] for c ≤ r, summed over the joints.
    let mut a = [[0.0f64; 6]; 6];
    for k in 0..n {
        let col = jac.fixed_view::<6, 1>(0, k);
        for r in 0..6 {
            let jr = col[r];
            for c in 0..=r {
                a[r][c] += jr * col[c];
            }
        }
    }
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += damping;
    }
    // In place: A = L·D·Lᵀ (LDLᵀ: a Cholesky without its square roots, which sit on the
    // factorisation's serial dependency chain), L's strict lower part in `a`, 1/D in `inv`.
    let mut inv = [0.0f64; 6];
    for j in 0..6 {
        // Row j of the strict lower part holds L[j][k]·D[k] until it is scaled here.
        let mut d = a[j][j];
        for k in 0..j {
            let ld = a[j][k];
            a[j][k] *= inv[k];
            d -= a[j][k] * ld;
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        inv[j] = 1.0 / d;
        a[j][j] = d;
        for i in j + 1..6 {
            // a[i][k] (k < j) is still L[i][k]·D[k]; a[j][k] is L[j][k].
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s;
        }
    }
    // L·z = ẽ, D·w = z, Lᵀ·y = w.
    let mut y = [0.0f64; 6];
    for i in 0..6 {
        let mut s = e[i];
        for k in 0..i {
            s -= a[i][k] * y[k];
        }
        y[i] = s;
    }
    for i in (0..6).rev() {
        let mut s = y[i] * inv[i];
        for k in i + 1..6 {
            s -= a[k][i] * y[k];
        }
        y[i] = s;
    }
    // Δθ = J̃ᵀ·y.
    let mut out = Step::zeros();
    for k in 0..n {
        let col = jac.fixed_view::<6, 1>(0, k);
        let mut s = 0.0;
        for r in 0..6 {
            s += col[r] * y[r];
        }
        out[k] = s;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix6;

    /// The reference: nalgebra's Cholesky of the full product, as the step was first written.
    fn reference(jac: &Jacobian, e: &Vector6<f64>, damping: f64) -> Option<Step> {
        let mut a: Matrix6<f64> = jac * jac.transpose();
        for i in 0..6 {
            a[(i, i)] += damping;
        }
        let y = a.cholesky()?.solve(e);
        Some(jac.transpose() * y)
    }

    fn pseudo_random(seed: u64, len: usize) -> Vec<f64> {
        let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..len)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect()
    }

    #[test]
    fn matches_nalgebra_cholesky_to_rounding() {
        for (seed, n) in (0..200u64).map(|s| (s, 3 + (s as usize % 6))) {
            let v = pseudo_random(seed, 6 * MAX_JOINTS + 6);
            let mut jac = Jacobian::zeros();
            for k in 0..n {
                for r in 0..6 {
                    jac[(r, k)] = v[k * 6 + r];
                }
            }
            let e = Vector6::from_column_slice(&v[6 * MAX_JOINTS..]);
            for &(big_e, bias) in &[(0.0, 1e-4), (0.3, 1e-4), (1e-20, 1e-4), (2.0, 0.0)] {
                let want = reference(&jac, &e, big_e + bias);
                let got = step(&jac, &e, big_e, bias, n);
                match (want, got) {
                    (Some(w), Some(g)) => {
                        let scale = w.norm().max(1.0);
                        assert!(
                            (w - g).norm() <= 1e-9 * scale,
                            "seed {seed} n {n}: {w} vs {g}"
                        );
                        assert!(g.iter().skip(n).all(|v| *v == 0.0));
                    }
                    (None, None) => {}
                    other => panic!("seed {seed} n {n}: {other:?}"),
                }
            }
        }
    }

    #[test]
    fn rejects_singular_and_nan() {
        // Rank-deficient J with no damping: not positive definite.
        let jac = Jacobian::zeros();
        assert!(step(&jac, &Vector6::repeat(1.0), 0.0, 0.0, 6).is_none());
        let mut jac = Jacobian::identity();
        jac[(0, 0)] = f64::NAN;
        assert!(step(&jac, &Vector6::repeat(1.0), 0.0, 1e-4, 6).is_none());
        // Damped: the zero Jacobian gives a zero step.
        let s = step(&Jacobian::zeros(), &Vector6::repeat(1.0), 0.5, 1e-4, 6);
        assert_eq!(s, Some(Step::zeros()));
    }
}
