//! A small complex FFT: iterative radix-2 for powers of two, Bluestein's chirp-z
//! algorithm (on a radix-2 transform of length ≥ 2n − 1) for every other length.
//!
//! Forward transform, no normalization: X_k = Σ_j x_j e^(−2πi jk/n). Twiddles come from
//! `libm::sin`/`libm::cos` evaluated directly (no recurrences), so results are
//! bit-identical natively and in WebAssembly.

use core::f64::consts::PI;
use core::ops::{Add, Mul, Sub};

/// A complex number.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// `re + i·im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }

    /// e^(iφ).
    pub(crate) fn cis(phi: f64) -> Self {
        Complex::new(libm::cos(phi), libm::sin(phi))
    }

    /// Complex conjugate.
    pub fn conj(self) -> Self {
        Complex::new(self.re, -self.im)
    }

    /// |z|².
    pub(crate) fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
}

impl Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}

impl Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

/// Radix-2 plan: twiddles e^(−2πik/n), k < n/2, and the bit-reversal swaps.
#[derive(Debug, Clone)]
struct Radix2 {
    twiddles: Vec<Complex>,
    swaps: Vec<(usize, usize)>,
}

impl Radix2 {
    fn new(n: usize) -> Self {
        let twiddles = (0..n / 2)
            .map(|k| Complex::cis(-2.0 * PI * k as f64 / n as f64))
            .collect();
        Radix2 {
            twiddles,
            swaps: bit_reversal_swaps(n),
        }
    }

    /// In-place transform of `buf` (length n, a power of two).
    fn process(&self, buf: &mut [Complex]) {
        let n = buf.len();
        for &(i, j) in &self.swaps {
            buf.swap(i, j);
        }
        let mut half = 1;
        while half < n {
            let stride = n / (2 * half);
            for block in buf.chunks_exact_mut(2 * half) {
                let (lo, hi) = block.split_at_mut(half);
                let twiddles = self.twiddles.iter().step_by(stride);
                for ((u, v), &w) in lo.iter_mut().zip(hi.iter_mut()).zip(twiddles) {
                    let t = w * *v;
                    let a = *u;
                    *u = a + t;
                    *v = a - t;
                }
            }
            half *= 2;
        }
    }
}

/// The pairs (i, j), i < j, that bit reversal of n indices exchanges.
fn bit_reversal_swaps(n: usize) -> Vec<(usize, usize)> {
    let mut swaps = Vec::new();
    let mut j = 0usize;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            swaps.push((i, j));
        }
    }
    swaps
}

/// Bluestein plan: chirp c_k = e^(−iπk²/n) and the transform of the conjugate chirp
/// filter, so X_k = c_k Σ_j (x_j c_j) conj(c_{k−j}).
#[derive(Debug, Clone)]
struct Bluestein {
    inner: Radix2,
    chirp: Vec<Complex>,
    filter: Vec<Complex>,
}

impl Bluestein {
    fn new(n: usize) -> Self {
        let len = (2 * n - 1).next_power_of_two();
        let inner = Radix2::new(len);
        // k² mod 2n keeps the angle small and exact before the multiplication by π/n.
        let chirp: Vec<Complex> = (0..n as u128)
            .map(|k| {
                let r = (k * k) % (2 * n as u128);
                Complex::cis(-PI * r as f64 / n as f64)
            })
            .collect();
        let mut filter = vec![Complex::default(); len];
        filter[0] = chirp[0].conj();
        for k in 1..n {
            filter[k] = chirp[k].conj();
            filter[len - k] = chirp[k].conj();
        }
        inner.process(&mut filter);
        Bluestein {
            inner,
            chirp,
            filter,
        }
    }

    fn process(&self, buf: &mut [Complex], scratch: &mut Vec<Complex>) {
        let len = self.filter.len();
        scratch.clear();
        scratch.extend(buf.iter().zip(&self.chirp).map(|(&x, &c)| x * c));
        scratch.resize(len, Complex::default());
        self.inner.process(scratch);
        // Inverse transform via conj(FFT(conj(·)))/len.
        for (s, &f) in scratch.iter_mut().zip(&self.filter) {
            *s = (*s * f).conj();
        }
        self.inner.process(scratch);
        let inv = 1.0 / len as f64;
        for (k, x) in buf.iter_mut().enumerate() {
            let conv = scratch[k].conj();
            *x = self.chirp[k] * Complex::new(conv.re * inv, conv.im * inv);
        }
    }
}

/// Which algorithm a plan uses.
#[derive(Debug, Clone)]
enum Algorithm {
    Radix2(Radix2),
    Bluestein(Bluestein),
}

/// A forward FFT of one length, planned once and reused.
#[derive(Debug, Clone)]
pub struct Fft {
    n: usize,
    algorithm: Algorithm,
    scratch: Vec<Complex>,
}

impl Fft {
    /// Plans a transform of length `n` (n ≥ 1).
    pub fn new(n: usize) -> Self {
        let algorithm = if n.is_power_of_two() {
            Algorithm::Radix2(Radix2::new(n))
        } else {
            Algorithm::Bluestein(Bluestein::new(n))
        };
        Fft {
            n,
            algorithm,
            scratch: Vec::new(),
        }
    }

    /// Transform length.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for the (trivial) length-0 plan.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// In-place forward transform.
    ///
    /// ```
    /// use gyroarray::analysis::psd::fft::{Complex, Fft};
    /// let mut x = [Complex::new(1.0, 0.0), Complex::new(0.0, 0.0), Complex::new(0.0, 0.0)];
    /// Fft::new(3).process(&mut x);
    /// assert!(x.iter().all(|z| (z.re - 1.0).abs() < 1e-15 && z.im.abs() < 1e-15));
    /// ```
    ///
    /// # Panics
    /// If `buf.len()` differs from the planned length (an internal contract).
    pub fn process(&mut self, buf: &mut [Complex]) {
        assert_eq!(buf.len(), self.n, "FFT planned for another length");
        match &self.algorithm {
            Algorithm::Radix2(r) => r.process(buf),
            Algorithm::Bluestein(b) => b.process(buf, &mut self.scratch),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::allan::testdata::white;

    /// Direct O(n²) DFT with exact angle reduction (jk mod n).
    fn naive_dft(x: &[Complex]) -> Vec<Complex> {
        let n = x.len();
        (0..n)
            .map(|k| {
                x.iter()
                    .enumerate()
                    .fold(Complex::default(), |acc, (j, &v)| {
                        let r = (j * k) % n;
                        acc + v * Complex::cis(-2.0 * PI * r as f64 / n as f64)
                    })
            })
            .collect()
    }

    #[test]
    fn matches_naive_dft_for_many_sizes() {
        // Both algorithms have errors of order ε·log n·‖x‖₁ (radix-2, Bluestein) and
        // ε·n·‖x‖₁ (naive); 1e-12·‖x‖₁ is ≥ 100× that for n ≤ 1024.
        let sizes = (1..=80).chain([96, 97, 127, 128, 250, 251, 256, 509, 512, 1000, 1024]);
        for n in sizes {
            let re = white(n, 1.0, n as u64);
            let im = white(n, 1.0, 5000 + n as u64);
            let x: Vec<Complex> = re
                .iter()
                .zip(&im)
                .map(|(&a, &b)| Complex::new(a, b))
                .collect();
            let norm1: f64 = x.iter().map(|z| z.norm_sqr().sqrt()).sum();
            let want = naive_dft(&x);
            let mut got = x.clone();
            Fft::new(n).process(&mut got);
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                let err = (*g - *w).norm_sqr().sqrt();
                assert!(err <= 1e-12 * norm1, "n {n} k {k}: {g:?} vs {w:?}");
            }
        }
    }

    #[test]
    fn plan_is_reusable() {
        let mut fft = Fft::new(12);
        let mut a = vec![Complex::new(1.0, 0.0); 12];
        fft.process(&mut a);
        let mut b = vec![Complex::new(1.0, 0.0); 12];
        fft.process(&mut b);
        assert_eq!(a, b);
        assert!((a[0].re - 12.0).abs() < 1e-12 && a[1].norm_sqr() < 1e-24);
    }
}
