//! Test systems with independent references: 2-state oscillators `ẍ + 2ζ(x)ẋ + k(x) = 0`
//! whose damping (a jump of the rate: `S ≠ I`) or stiffness (a kink: `S = I`) changes on
//! surfaces `x = c`, solved piecewise in closed form.

#![allow(non_snake_case)]
#![allow(dead_code)]

use faer::Mat;
use henon::{intervals, AffineSystem, Surface};

/// `ẍ + 2ζẋ + k x = k c₀` as `(A, b)`.
pub fn region(zeta: f64, k: f64, c0: f64) -> (Mat<f64>, Vec<f64>) {
    let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 1) => 1.0,
        (1, 0) => -k,
        (1, 1) => -2.0 * zeta,
        _ => 0.0,
    });
    (a, vec![0.0, k * c0])
}

/// Damping `ζ_out` for `|x| > 1`, `ζ_in` inside, unit stiffness.
pub fn damping_switch(zeta_in: f64, zeta_out: f64) -> AffineSystem {
    AffineSystem::new(
        vec![
            region(zeta_out, 1.0, 0.0),
            region(zeta_in, 1.0, 0.0),
            region(zeta_out, 1.0, 0.0),
        ],
        vec![
            Surface::coordinate(0, -1.0).unwrap(),
            Surface::coordinate(0, 1.0).unwrap(),
        ],
        intervals(),
    )
    .unwrap()
}

/// [`damping_switch`] with an extra stiffness `k_g` beyond `|x| = c` (`c > 1`; continuous
/// restoring force: a kink, as at a freeplay boundary).
pub fn with_stop(zeta_in: f64, zeta_out: f64, c: f64, k_g: f64) -> AffineSystem {
    // Beyond c: ẍ + 2ζẋ + x + k_g (x − c) = 0, i.e. stiffness 1 + k_g, offset k_g c.
    let kk = 1.0 + k_g;
    AffineSystem::new(
        vec![
            region(zeta_out, kk, -k_g * c / kk),
            region(zeta_out, 1.0, 0.0),
            region(zeta_in, 1.0, 0.0),
            region(zeta_out, 1.0, 0.0),
            region(zeta_out, kk, k_g * c / kk),
        ],
        vec![
            Surface::coordinate(0, -c).unwrap(),
            Surface::coordinate(0, -1.0).unwrap(),
            Surface::coordinate(0, 1.0).unwrap(),
            Surface::coordinate(0, c).unwrap(),
        ],
        intervals(),
    )
    .unwrap()
}

/// Three damping zones: `ζ1` for `|x| < 1`, `ζ2` for `1 < |x| < a`, `ζ3` beyond.
pub fn three_zones(z1: f64, z2: f64, z3: f64, a: f64) -> AffineSystem {
    AffineSystem::new(
        vec![
            region(z3, 1.0, 0.0),
            region(z2, 1.0, 0.0),
            region(z1, 1.0, 0.0),
            region(z2, 1.0, 0.0),
            region(z3, 1.0, 0.0),
        ],
        vec![
            Surface::coordinate(0, -a).unwrap(),
            Surface::coordinate(0, -1.0).unwrap(),
            Surface::coordinate(0, 1.0).unwrap(),
            Surface::coordinate(0, a).unwrap(),
        ],
        intervals(),
    )
    .unwrap()
}

/// Closed-form solution of `ẍ + 2ζẋ + x = 0` (`|ζ| < 1`) from `(x0, v0)` at time `t`.
pub fn damped(zeta: f64, x0: f64, v0: f64, t: f64) -> (f64, f64) {
    let w = (1.0 - zeta * zeta).sqrt();
    let (c, s) = ((w * t).cos(), (w * t).sin());
    let e = (-zeta * t).exp();
    let b = (v0 + zeta * x0) / w;
    let x = e * (x0 * c + b * s);
    let v = e * (-zeta * (x0 * c + b * s) + (-x0 * w * s + b * w * c));
    (x, v)
}

/// First `t > 0` where `g(t) = 0`, scanning by `h` and bisecting to round-off.
pub fn first_root(g: impl Fn(f64) -> f64, h: f64, t_max: f64) -> f64 {
    try_first_root(g, h, t_max).unwrap_or_else(|| panic!("no root before {t_max}"))
}

/// [`first_root`], `None` when there is none before `t_max`.
pub fn try_first_root(g: impl Fn(f64) -> f64, h: f64, t_max: f64) -> Option<f64> {
    let mut a = 1e-9;
    let mut ga = g(a);
    while a < t_max {
        let b = a + h;
        let gb = g(b);
        if (ga < 0.0) != (gb < 0.0) {
            let (mut lo, mut hi, mut glo) = (a, b, ga);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                let gm = g(mid);
                if (gm < 0.0) == (glo < 0.0) {
                    lo = mid;
                    glo = gm;
                } else {
                    hi = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        a = b;
        ga = gb;
    }
    None
}

/// The symmetric LCO of [`damping_switch`] in closed form: the state `(1, v*)` where it leaves
/// `|x| < 1`, the period, and the largest `x`.
pub struct Reference {
    pub v_exit: f64,
    pub period: f64,
    pub x_max: f64,
}

pub fn reference(zeta_in: f64, zeta_out: f64) -> Reference {
    // Half-map: (1, v) → outside arc back to x = 1 → inside arc to x = −1, velocity −v'.
    let half = |v: f64| -> Option<(f64, f64, f64)> {
        let t_out = try_first_root(|t| damped(zeta_out, 1.0, v, t).0 - 1.0, 1e-3, 50.0)?;
        let (_, v1) = damped(zeta_out, 1.0, v, t_out);
        let t_in = try_first_root(|t| damped(zeta_in, 1.0, v1, t).0 + 1.0, 1e-3, 50.0)?;
        let (_, v2) = damped(zeta_in, 1.0, v1, t_in);
        Some((-v2, t_out, t_in))
    };
    // NaN where the arc inside does not reach the other side.
    let g = |v: f64| half(v).map_or(f64::NAN, |h| h.0 - v);
    // Bracket the fixed point of the half-map (stable or unstable orbit alike).
    let mut lo = 0.05;
    // A sign change between lo and lo + 0.05 (NaN, an arc that does not reach, is none).
    let bracketed = |lo: f64| g(lo).signum() * g(lo + 0.05).signum() < 0.0;
    while !bracketed(lo) {
        lo += 0.05;
        assert!(lo < 20.0, "no LCO bracket");
    }
    let mut hi = lo + 0.05;
    let s_lo = g(lo).signum();
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid).signum() == s_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let v = 0.5 * (lo + hi);
    let (_, t_out, t_in) = half(v).expect("bracketed");
    // x_max on the outside arc: where ẋ = 0.
    let t_peak = first_root(|t| damped(zeta_out, 1.0, v, t).1, 1e-3, 50.0);
    Reference {
        v_exit: v,
        period: 2.0 * (t_out + t_in),
        x_max: damped(zeta_out, 1.0, v, t_peak).0,
    }
}
