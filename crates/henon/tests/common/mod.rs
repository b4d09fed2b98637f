//! Shared test problems with analytic solutions (thesis §3.1 freeplay, App. B convergence).
#![allow(dead_code)]

use faer::Mat;
use henon::{intervals, AffineSystem, PiecewiseSystem, Rhs, Surface};

/// 1-DOF oscillator with symmetric freeplay, `ẍ + ω² f(x) = 0`, `f = 0` for `|x| < δ`,
/// `f = x ∓ δ` outside (state `[x, ẋ]`, surfaces `x = −δ`, `x = δ`, regions 0/1/2).
#[derive(Clone, Copy, Debug)]
pub struct Freeplay {
    pub omega: f64,
    pub delta: f64,
    /// Initial velocity at `x = 0` (moving right).
    pub v0: f64,
}

impl Freeplay {
    pub fn surfaces(&self) -> Vec<Surface> {
        vec![
            Surface::coordinate(0, -self.delta).unwrap(),
            Surface::coordinate(0, self.delta).unwrap(),
        ]
    }

    pub fn system(&self) -> PiecewiseSystem {
        let (w2, d) = (self.omega * self.omega, self.delta);
        let left = move |_t: f64, x: &[f64], f: &mut [f64]| {
            f[0] = x[1];
            f[1] = -w2 * (x[0] + d);
        };
        let gap = |_t: f64, x: &[f64], f: &mut [f64]| {
            f[0] = x[1];
            f[1] = 0.0;
        };
        let right = move |_t: f64, x: &[f64], f: &mut [f64]| {
            f[0] = x[1];
            f[1] = -w2 * (x[0] - d);
        };
        let regions: Vec<Box<dyn Rhs + Send + Sync>> =
            vec![Box::new(left), Box::new(gap), Box::new(right)];
        PiecewiseSystem::new(2, regions, self.surfaces(), intervals()).unwrap()
    }

    pub fn affine(&self) -> AffineSystem {
        let (w2, d) = (self.omega * self.omega, self.delta);
        let osc = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 1) => 1.0,
            (1, 0) => -w2,
            _ => 0.0,
        });
        // The gap region has a singular (nilpotent) A: the propagator must not invert it.
        let free = Mat::from_fn(2, 2, |i, j| if (i, j) == (0, 1) { 1.0 } else { 0.0 });
        AffineSystem::new(
            vec![
                (osc.clone(), vec![0.0, -w2 * d]),
                (free, vec![0.0, 0.0]),
                (osc, vec![0.0, w2 * d]),
            ],
            self.surfaces(),
            intervals(),
        )
        .unwrap()
    }

    pub fn x0(&self) -> [f64; 2] {
        [0.0, self.v0]
    }

    /// Durations of the phases after the first: right harmonic, gap left, left harmonic,
    /// gap right (then repeat).
    fn phases(&self) -> [f64; 4] {
        let half = std::f64::consts::PI / self.omega;
        let gap = 2.0 * self.delta / self.v0;
        [half, gap, half, gap]
    }

    /// Exact state at time `t` (uniform motion in the gap, harmonic outside).
    pub fn exact(&self, t: f64) -> [f64; 2] {
        let (w, d, v) = (self.omega, self.delta, self.v0);
        let first = d / v;
        if t < first {
            return [v * t, v];
        }
        let mut tau = t - first;
        let ph = self.phases();
        let mut k = 0;
        loop {
            let len = ph[k % 4];
            if tau < len {
                return match k % 4 {
                    0 => [d + v / w * (w * tau).sin(), v * (w * tau).cos()],
                    1 => [d - v * tau, -v],
                    2 => [-d - v / w * (w * tau).sin(), -v * (w * tau).cos()],
                    _ => [-d + v * tau, v],
                };
            }
            tau -= len;
            k += 1;
        }
    }

    /// Exact crossing times in `(0, t_end)`, with the crossed surface (0: `−δ`, 1: `+δ`).
    pub fn crossings(&self, t_end: f64) -> Vec<(f64, usize)> {
        let mut out = Vec::new();
        let mut t = self.delta / self.v0;
        let ph = self.phases();
        let surf = [1, 1, 0, 0];
        let mut k = 0;
        while t < t_end {
            out.push((t, surf[k % 4]));
            t += ph[k % 4];
            k += 1;
        }
        out
    }

    /// Period of the motion.
    pub fn period(&self) -> f64 {
        self.phases().iter().sum()
    }
}

/// Least-squares slope of `log(err)` against `log(h)`.
pub fn slope(h: &[f64], err: &[f64]) -> f64 {
    let lx: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// SplitMix64: a small deterministic generator so the tests need no extra crate.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[a, b)`.
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// Oscillator with a discontinuous (relay) force, `ẍ + ω² x = −F sign(x)` (state `[x, ẋ]`,
/// one surface `x = 0`, regions 0: `x < 0`, 1: `x ≥ 0`). Harmonic about `∓F/ω²` on each
/// side; the force jumps by `2F` at the surface, so a step that uses the wrong region
/// commits an `O(h)` velocity error.
#[derive(Clone, Copy, Debug)]
pub struct Relay {
    pub omega: f64,
    pub force: f64,
    /// Initial velocity at `x = 0` (moving right).
    pub v0: f64,
}

impl Relay {
    pub fn system(&self) -> PiecewiseSystem {
        let (w2, f) = (self.omega * self.omega, self.force);
        let below = move |_t: f64, x: &[f64], d: &mut [f64]| {
            d[0] = x[1];
            d[1] = -w2 * x[0] + f;
        };
        let above = move |_t: f64, x: &[f64], d: &mut [f64]| {
            d[0] = x[1];
            d[1] = -w2 * x[0] - f;
        };
        let regions: Vec<Box<dyn Rhs + Send + Sync>> = vec![Box::new(below), Box::new(above)];
        PiecewiseSystem::new(
            2,
            regions,
            vec![Surface::coordinate(0, 0.0).unwrap()],
            intervals(),
        )
        .unwrap()
    }

    pub fn x0(&self) -> [f64; 2] {
        [0.0, self.v0]
    }

    /// Half of `ω t` spent on one side: `x − c = R cos(θ)`, `θ` from `−φ` to `φ`.
    fn phi(&self) -> f64 {
        (self.v0 / self.omega).atan2(self.force / (self.omega * self.omega))
    }

    /// Time spent on one side per visit.
    pub fn half_period(&self) -> f64 {
        2.0 * self.phi() / self.omega
    }

    pub fn exact(&self, t: f64) -> [f64; 2] {
        let w = self.omega;
        let half = self.half_period();
        let k = (t / half).floor();
        let tau = t - k * half;
        // Each visit starts at x = 0 with speed v0, to the right for even k.
        let sign = if (k as i64) % 2 == 0 { 1.0 } else { -1.0 };
        let c = -self.force / (w * w);
        let x = c * (1.0 - (w * tau).cos()) + self.v0 / w * (w * tau).sin();
        let v = c * w * (w * tau).sin() + self.v0 * (w * tau).cos();
        [sign * x, sign * v]
    }

    pub fn crossings(&self, t_end: f64) -> Vec<(f64, usize)> {
        let half = self.half_period();
        (1..)
            .map(|k| (k as f64 * half, 0))
            .take_while(|c| c.0 < t_end)
            .collect()
    }
}
