//! A branch-light `sin_cos` for joint angles, accurate to about one ulp.
//!
//! The FK hot path spends more time in libm's `sin_cos` (≈9 ns each) than in the matrix
//! products. Joint angles are small, so a Cody–Waite reduction by π/2 and Taylor polynomials
//! on [−π/4, π/4] (truncation below 1e-19) give the same values to ~1e-16 at a fraction of the
//! cost. Arguments beyond ±1e5 rad, and NaN or infinity, go to the standard library.

// π/2 split into 33 + 33 + 53 significant bits: k·P1 and k·P2 are exact for |k| < 2^20.
const P1: f64 = 1.5707963267341256;
const P2: f64 = 6.077100506303966e-11;
const P3: f64 = 2.0222662487959506e-21;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// Adding and subtracting 1.5·2^52 rounds to the nearest integer without a libm call.
const ROUNDER: f64 = 6755399441055744.0;

// Near-minimax polynomials on u = r² ∈ [0, (π/4)²] (Chebyshev fits in 40-digit arithmetic):
// sin r = r + r³·S(u), max error 4.5e-18; cos r = 1 − u/2 + u²·C(u), max error 8.9e-19.
const S: [f64; 7] = [
    -0.16666666666666666,
    0.008333333333333331,
    -0.00019841269841265065,
    2.7557319219339167e-06,
    -2.5052106232447578e-08,
    1.6058531618986147e-10,
    -7.586697117706918e-13,
];
const C: [f64; 6] = [
    0.041666666666666664,
    -0.0013888888888887398,
    2.480158729876569e-05,
    -2.7557317271729793e-07,
    2.08761462684032e-09,
    -1.1382632425521717e-11,
];

/// Whether `x` is finite and small enough for the reduction (false for NaN).
#[inline(always)]
fn fast_range(x: f64) -> bool {
    x.abs() <= 1e5
}

/// Sine and cosine of the reduced argument `r ∈ [−π/4, π/4]`.
#[inline(always)]
fn kernel(r: f64) -> (f64, f64) {
    let u = r * r;
    let ps = S[0] + u * (S[1] + u * (S[2] + u * (S[3] + u * (S[4] + u * (S[5] + u * S[6])))));
    let pc = C[0] + u * (C[1] + u * (C[2] + u * (C[3] + u * (C[4] + u * C[5]))));
    (r + r * u * ps, 1.0 - 0.5 * u + u * u * pc)
}

/// `(sin x, cos x)`, within a few 1e-16 of the correctly rounded values for |x| ≤ 1e5;
/// identical to `f64::sin_cos` outside that range and for NaN/∞ (NaN results).
#[cfg_attr(not(test), allow(dead_code))]
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !fast_range(x) {
        return x.sin_cos();
    }
    let kf = (x * TWO_OVER_PI + ROUNDER) - ROUNDER;
    let r = ((x - kf * P1) - kf * P2) - kf * P3;
    let (sin_r, cos_r) = kernel(r);
    match (kf as i64) & 3 {
        0 => (sin_r, cos_r),
        1 => (cos_r, -sin_r),
        2 => (-sin_r, -cos_r),
        _ => (-cos_r, sin_r),
    }
}

/// [`sin_cos`] of every entry, bit-identical to it, written branch-free over a fixed-size
/// array (quadrant from the low bits of the rounded multiple of π/2, selects and sign flips as
/// integer masks) so that the compiler can keep all lanes in SIMD registers.
#[inline(always)]
pub fn sin_cos_array<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    let mut slow = false;
    for i in 0..N {
        let xi = x[i];
        slow |= !fast_range(xi);
        let t = xi * TWO_OVER_PI + ROUNDER;
        let kf = t - ROUNDER;
        // The low mantissa bits of t are k mod 4 (two's complement).
        let n = t.to_bits();
        let r = ((xi - kf * P1) - kf * P2) - kf * P3;
        let (sr, cr) = kernel(r);
        let (sb, cb) = (sr.to_bits(), cr.to_bits());
        let swap = 0u64.wrapping_sub(n & 1);
        let a = (cb & swap) | (sb & !swap);
        let b = (sb & swap) | (cb & !swap);
        // Negate the sine for n ∈ {2, 3} and the cosine for n ∈ {1, 2}.
        s[i] = f64::from_bits(a ^ (((n >> 1) & 1) << 63));
        c[i] = f64::from_bits(b ^ (((n.wrapping_add(1) >> 1) & 1) << 63));
    }
    if slow {
        for i in 0..N {
            if !fast_range(x[i]) {
                (s[i], c[i]) = x[i].sin_cos();
            }
        }
    }
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::{sin_cos, sin_cos_array};

    #[test]
    fn matches_libm_to_machine_precision() {
        let mut worst = 0.0f64;
        let mut x = -100.0;
        while x < 100.0 {
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 0.000_731;
        }
        assert!(worst <= 3.4e-16, "worst {worst:e}");
        // Quadrant boundaries and large arguments.
        for k in -40_000i64..40_000 {
            let x = k as f64 * std::f64::consts::FRAC_PI_4 * 0.999_999_9;
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= 5e-16 && (c - x.cos()).abs() <= 5e-16,
                "x = {x}"
            );
        }
        for x in [0.0, -0.0, 1e-300, 99_999.9, 1e5, 2e5, 1e300] {
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= 1e-11 && (c - x.cos()).abs() <= 1e-11,
                "x = {x}"
            );
        }
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }

    #[test]
    fn array_form_equals_scalar_form() {
        let mut x = [0.0; 8];
        let mut t = -60.0;
        while t < 60.0 {
            for (i, v) in x.iter_mut().enumerate() {
                *v = t + i as f64 * 0.37;
            }
            x[7] = if t < 0.0 { f64::NAN } else { 3e5 + t };
            let (s, c) = sin_cos_array(&x);
            for i in 0..8 {
                let (ss, cc) = sin_cos(x[i]);
                assert!(
                    s[i].to_bits() == ss.to_bits() && c[i].to_bits() == cc.to_bits(),
                    "x = {}",
                    x[i]
                );
            }
            t += 0.0137;
        }
    }
}
