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

/// Both directions reach the same LCO: same sorted inversion points to 1e-6 rad on every hinge.
pub(super) fn same(a: &Point, b: &Point) -> bool {
    a.class == Classification::Lco
        && b.class == Classification::Lco
        && a.extremes.iter().zip(&b.extremes).all(|(x, y)| {
            let mut x = x.clone();
            let mut y = y.clone();
            x.sort_by(f64::total_cmp);
            y.sort_by(f64::total_cmp);
            x.len() == y.len() && x.iter().zip(&y).all(|(u, v)| (u - v).abs() < 1e-6)
        })
}

/// Per grid speed, whether both directions reach the same LCO.
pub(super) fn same_flags(up: &[Point], down: &[Point]) -> Vec<bool> {
    up.iter().zip(down).map(|(a, b)| same(a, b)).collect()
}

/// An LCO with more than two inversion points per period on some hinge.
pub(super) fn not_simple(p: &Point) -> bool {
    p.class == Classification::Lco && !simple(p)
}

/// Inversion points of every observed DOF, each sorted: an LCO's identity, independent of
/// where its period starts.
pub(super) fn signature(p: &Point) -> Vec<Vec<f64>> {
    p.extremes
        .iter()
        .map(|e| {
            let mut e = e.clone();
            e.sort_by(f64::total_cmp);
            e
        })
        .collect()
}

/// The mirror image of an LCO (every extreme negated).
pub(super) fn mirror(sig: &[Vec<f64>]) -> Vec<Vec<f64>> {
    sig.iter()
        .map(|e| {
            let mut e: Vec<f64> = e.iter().map(|v| -v).collect();
            e.sort_by(f64::total_cmp);
            e
        })
        .collect()
}

pub(super) fn same_signature(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.len() == y.len() && x.iter().zip(y).all(|(u, v)| (u - v).abs() < DISTINCT_TOL)
        })
}
