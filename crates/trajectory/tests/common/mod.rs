//! Helpers shared by the integration tests.
#![allow(dead_code)] // each test binary uses a different subset

/// SplitMix64: a tiny deterministic generator, so the tests need no `rand`.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Uniform integer in [a, b].
    pub fn int(&mut self, a: usize, b: usize) -> usize {
        a + (self.next_u64() % (b - a + 1) as u64) as usize
    }

    pub fn point(&mut self, dim: usize) -> Vec<f64> {
        (0..dim).map(|_| self.range(-1.0, 1.0)).collect()
    }

    pub fn points(&mut self, count: usize, dim: usize) -> Vec<Vec<f64>> {
        (0..count).map(|_| self.point(dim)).collect()
    }

    /// A random non-decreasing knot vector for `n` control points of degree
    /// `p`: clamped or not, with occasional repeated interior knots.
    pub fn knots(&mut self, n: usize, p: usize, clamped: bool) -> Vec<f64> {
        let m = n + p + 1;
        let mut k: Vec<f64> = (0..m).map(|_| self.range(0.0, 1.0)).collect();
        k.sort_by(|a, b| a.partial_cmp(b).unwrap());
        // Repeat some interior knot (up to multiplicity p).
        if m > 2 * p + 3 && self.unit() < 0.5 {
            let i = self.int(p + 1, m - p - 3);
            let reps = self.int(1, p.max(1));
            for j in 1..reps {
                if i + j < m - p - 1 {
                    k[i + j] = k[i];
                }
            }
            k.sort_by(|a, b| a.partial_cmp(b).unwrap());
        }
        if clamped {
            for x in &mut k[..=p] {
                *x = 0.0;
            }
            for x in &mut k[m - p - 1..] {
                *x = 1.0;
            }
        }
        k
    }
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
