//! `ch5`: what an LCO is in chapter 5's readouts (§5.3): its amplitude per hinge, simple
//! (two inversion points per period on every observed hinge) or complex, and its identity —
//! the sorted inversion points, independent of where its period starts — with its mirror
//! image.

use super::DISTINCT_TOL;
use crate::ReproError;
use studies::sweep::{Classification, Point};

pub(super) fn sweep_err(e: studies::sweep::SweepError) -> ReproError {
    ReproError::Integration(e.to_string())
}

/// Largest |inversion point| of observed hinge `j` [deg], if the point has a steady motion.
pub(super) fn amplitude(p: &Point, j: usize) -> Option<f64> {
    if matches!(p.class, Classification::Divergent | Classification::Decay) {
        return None;
    }
    let e = p.extremes.get(j)?;
    (!e.is_empty()).then(|| e.iter().map(|v| v.abs()).fold(0.0, f64::max).to_degrees())
}

/// A simple LCO: an LCO with two inversion points per period on every observed hinge.
pub(super) fn simple(p: &Point) -> bool {
    p.class == Classification::Lco && p.extremes.iter().all(|e| e.len() == 2)
}

pub(super) fn complex(p: &Point) -> bool {
    p.class == Classification::Lco && p.extremes.first().is_some_and(|e| e.len() > 2)
}

/// Both directions reach the same LCO when they reach the same orbit: on every observed
/// hinge the smallest and largest inversion points agree to [`DISTINCT_TOL`] rad, and the
/// frequencies to [`FREQ_TOL`] (relative). The *number* of inversion points is not compared:
/// a small secondary extreme that one run resolves and the other does not (it appears and
/// disappears as the orbit grazes a zero of the rate) would otherwise split one orbit in two
/// (§5.4, scenario iii).
pub fn same(a: &Point, b: &Point) -> bool {
    a.class == Classification::Lco
        && b.class == Classification::Lco
        && same_signature(&signature(a), &signature(b))
}

/// Relative tolerance on the frequency of two runs of one LCO (the detector's frequencies of
/// one orbit agree to ~1e-8; distinct LCOs of chapter 5 differ by per cents).
pub const FREQ_TOL: f64 = 1e-4;

/// The LCO's frequency: the detector's (events), else the spectrum's.
fn frequency(p: &Point) -> f64 {
    p.lco_frequency_hz.unwrap_or(p.f1_hz)
}

/// Per grid speed, whether both directions reach the same LCO.
pub(super) fn same_flags(up: &[Point], down: &[Point]) -> Vec<bool> {
    up.iter().zip(down).map(|(a, b)| same(a, b)).collect()
}

/// An LCO with more than two inversion points per period on some hinge.
pub(super) fn not_simple(p: &Point) -> bool {
    p.class == Classification::Lco && !simple(p)
}

/// An LCO's identity, independent of where its period starts: per observed DOF the smallest
/// and largest inversion point `[min, max]`, then `[f]`, the frequency.
pub fn signature(p: &Point) -> Vec<Vec<f64>> {
    let mut sig: Vec<Vec<f64>> = p
        .extremes
        .iter()
        .map(|e| {
            let lo = e.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            vec![lo, hi]
        })
        .collect();
    sig.push(vec![frequency(p)]);
    sig
}

/// The mirror image of an LCO (every extreme negated; the frequency kept).
pub fn mirror(sig: &[Vec<f64>]) -> Vec<Vec<f64>> {
    sig.iter()
        .map(|e| {
            if e.len() == 1 {
                return e.clone();
            }
            let mut e: Vec<f64> = e.iter().map(|v| -v).collect();
            e.sort_by(f64::total_cmp);
            e
        })
        .collect()
}

/// Same orbit: extremes to [`DISTINCT_TOL`] rad, frequency to [`FREQ_TOL`] (see [`same`]).
pub fn same_signature(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| match (x.as_slice(), y.as_slice()) {
                ([f], [g]) => (f - g).abs() <= FREQ_TOL * f.abs().max(g.abs()),
                _ => {
                    x.len() == y.len() && x.iter().zip(y).all(|(u, v)| (u - v).abs() < DISTINCT_TOL)
                }
            })
}
