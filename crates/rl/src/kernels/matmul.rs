//! `C = A·B` (or `C += A·B`) on row-major `f32` slices, either operand read transposed, one
//! thread: `gemm`'s kernel, the one Burn's CPU backend calls for its matmuls.

/// A row-major matrix operand: `rows × cols` values, read as its transpose when `transposed`
/// (then `data` holds the `cols × rows` matrix row-major).
#[derive(Clone, Copy)]
pub(crate) struct Operand<'a> {
    pub data: &'a [f32],
    pub rows: usize,
    pub cols: usize,
    pub transposed: bool,
}

impl<'a> Operand<'a> {
    /// The `rows × cols` matrix stored row-major in `data`.
    pub fn plain(data: &'a [f32], rows: usize, cols: usize) -> Self {
        Self {
            data,
            rows,
            cols,
            transposed: false,
        }
    }

    /// The transpose of the `cols × rows` matrix stored row-major in `data`: a `rows × cols`
    /// operand.
    pub fn transpose_of(data: &'a [f32], rows: usize, cols: usize) -> Self {
        Self {
            data,
            rows,
            cols,
            transposed: true,
        }
    }

    /// (row stride, column stride) of the operand as read.
    fn strides(&self) -> (isize, isize) {
        if self.transposed {
            (1, self.rows as isize)
        } else {
            (self.cols as isize, 1)
        }
    }
}

/// `dst = a·b`, or `dst += a·b` when `accumulate`; `dst` is `a.rows × b.cols` row-major.
///
/// # Panics
/// If the shapes do not chain or a slice is shorter than its shape.
pub(crate) fn matmul(dst: &mut [f32], a: Operand<'_>, b: Operand<'_>, accumulate: bool) {
    let (m, k, n) = (a.rows, a.cols, b.cols);
    assert_eq!(b.rows, k, "matmul: inner sizes {k} and {} differ", b.rows);
    assert!(a.data.len() >= m * k, "matmul: left operand too short");
    assert!(b.data.len() >= k * n, "matmul: right operand too short");
    assert!(dst.len() >= m * n, "matmul: destination too short");
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        if !accumulate {
            dst[..m * n].fill(0.0);
        }
        return;
    }
    // SAFETY: the asserts above keep every element gemm reads (`a`: m × k, `b`: k × n at the
    // strides of their layouts) and writes (`dst`: m × n, row-major) inside the slices, and
    // `dst` is borrowed mutably, so it overlaps neither operand.
    unsafe { gemm_into(dst.as_mut_ptr(), a, b, accumulate) }
}

/// `a·b` as a new `a.rows × b.cols` row-major buffer, which the kernel writes without its being
/// zeroed first (a parameter's gradient, handed to the optimizer).
///
/// # Panics
/// If the shapes do not chain or an operand is shorter than its shape.
pub(crate) fn product(a: Operand<'_>, b: Operand<'_>) -> Vec<f32> {
    let (m, k, n) = (a.rows, a.cols, b.cols);
    assert_eq!(b.rows, k, "product: inner sizes {k} and {} differ", b.rows);
    assert!(a.data.len() >= m * k, "product: left operand too short");
    assert!(b.data.len() >= k * n, "product: right operand too short");
    if m == 0 || n == 0 || k == 0 {
        return vec![0.0; m * n];
    }
    let mut out = Vec::with_capacity(m * n);
    // SAFETY: the operands are inside their slices (asserts above); `out` has room for the
    // m × n values, which gemm writes every one of (m, n, k > 0, the destination not read:
    // `accumulate` false), so all `m · n` are initialised before `set_len`.
    unsafe {
        gemm_into(out.as_mut_ptr(), a, b, false);
        out.set_len(m * n);
    }
    out
}

/// gemm on row-major `dst` (`a.rows × b.cols`): `dst = a·b`, or `dst += a·b`.
///
/// # Safety
/// `dst` must be valid for writes (and, when `accumulate`, reads) of `a.rows × b.cols` values,
/// overlap neither operand, and the operands must hold their shapes; `a.rows`, `a.cols` and
/// `b.cols` must be positive.
unsafe fn gemm_into(dst: *mut f32, a: Operand<'_>, b: Operand<'_>, accumulate: bool) {
    let (m, k, n) = (a.rows, a.cols, b.cols);
    let (a_rs, a_cs) = a.strides();
    let (b_rs, b_cs) = b.strides();
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            dst,
            1,
            n as isize,
            accumulate,
            a.data.as_ptr(),
            a_cs,
            a_rs,
            b.data.as_ptr(),
            b_cs,
            b_rs,
            if accumulate { 1.0 } else { 0.0 },
            1.0,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(n: usize, seed: u32) -> Vec<f32> {
        (0..n)
            .map(|i| (((i as u32).wrapping_mul(2654435761) ^ seed) % 1000) as f32 / 500.0 - 1.0)
            .collect()
    }

    /// `A·B` in f64 by the definition, for row-major `A` (m × k) and `B` (k × n).
    fn reference(a: &[f32], b: &[f32], m: usize, k: usize, n: usize) -> Vec<f64> {
        let mut c = vec![0.0f64; m * n];
        for i in 0..m {
            for j in 0..n {
                c[i * n + j] = (0..k)
                    .map(|p| f64::from(a[i * k + p]) * f64::from(b[p * n + j]))
                    .sum();
            }
        }
        c
    }

    fn transposed(x: &[f32], rows: usize, cols: usize) -> Vec<f32> {
        let mut t = vec![0.0; x.len()];
        for r in 0..rows {
            for c in 0..cols {
                t[c * rows + r] = x[r * cols + c];
            }
        }
        t
    }

    /// Every combination of transposed operands, plain and accumulated, odd sizes: the f64
    /// product by the definition to f32 rounding.
    #[test]
    fn products_equal_the_definition() {
        let (m, k, n) = (37, 19, 23);
        let (a, b) = (values(m * k, 1), values(k * n, 2));
        let want = reference(&a, &b, m, k, n);
        let (at, bt) = (transposed(&a, m, k), transposed(&b, k, n));
        for (ta, tb) in [(false, false), (true, false), (false, true), (true, true)] {
            let lhs = if ta {
                Operand::transpose_of(&at, m, k)
            } else {
                Operand::plain(&a, m, k)
            };
            let rhs = if tb {
                Operand::transpose_of(&bt, k, n)
            } else {
                Operand::plain(&b, k, n)
            };
            let mut c = vec![f32::NAN; m * n];
            matmul(&mut c, lhs, rhs, false);
            let mut acc = vec![0.5f32; m * n];
            matmul(&mut acc, lhs, rhs, true);
            let new = product(lhs, rhs);
            assert_eq!(new, c, "product equals matmul, bit for bit");
            for i in 0..m * n {
                assert!((f64::from(c[i]) - want[i]).abs() < 1e-5, "{ta} {tb} [{i}]");
                assert!(
                    (f64::from(acc[i]) - 0.5 - want[i]).abs() < 1e-5,
                    "{ta} {tb} accumulated [{i}]"
                );
            }
        }
    }

    /// An empty inner size gives zeros, or leaves an accumulated destination as it was.
    #[test]
    fn empty_inner_size_is_the_zero_product() {
        let mut c = vec![3.0f32; 6];
        matmul(
            &mut c,
            Operand::plain(&[], 2, 0),
            Operand::plain(&[], 0, 3),
            true,
        );
        assert_eq!(c, vec![3.0; 6]);
        matmul(
            &mut c,
            Operand::plain(&[], 2, 0),
            Operand::plain(&[], 0, 3),
            false,
        );
        assert_eq!(c, vec![0.0; 6]);
    }
}
