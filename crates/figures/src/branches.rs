//! The series of continuation figures (`studies::continuation`): LCO branches in their fixed
//! style, solid where stable and dashed where unstable, and one marker series per located
//! bifurcation kind in its own style and a fixed order (docs/figures.md).

use studies::continuation::{CurvePoint, KindPoints, KIND_ORDER};

use crate::{Mark, Series, Style};

/// The two series of LCO branches in the fixed style of every branch figure
/// ([`Style::LCO_BRANCH`], docs/figures.md): `"stable LCO"`
/// (solid) and `"unstable LCO"` (dashed) over every branch, each branch a run of
/// `(x, y, stable)` points. A line is interrupted (a non-finite point) where the other class
/// takes over, the joining segment drawn in the class before it, so that the curve stays
/// continuous; a class without points gives no series.
pub fn lco_branch_series(branches: &[Vec<(f64, f64, bool)>]) -> Vec<Series> {
    let gap = (f64::NAN, f64::NAN);
    let mut out = Vec::new();
    for stable in [true, false] {
        let mut pts: Vec<(f64, f64)> = Vec::new();
        for b in branches {
            if pts.last().is_some_and(|q| q.0.is_finite()) {
                pts.push(gap);
            }
            for (i, &(x, y, st)) in b.iter().enumerate() {
                if st == stable {
                    pts.push((x, y));
                } else if i > 0 && b[i - 1].2 == stable {
                    // The joining point ends this class's line.
                    pts.push((x, y));
                    pts.push(gap);
                }
            }
        }
        if pts.iter().any(|q| q.0.is_finite()) {
            let label = if stable { "stable LCO" } else { "unstable LCO" };
            out.push(
                Series::new(label, pts)
                    .mark(Mark::Line)
                    .style(Style::LCO_BRANCH)
                    .unstable(!stable),
            );
        }
    }
    out
}

/// [`lco_branch_series`] of the largest value of observed DOF `dof` along every branch of
/// every exploration's curves (`x_scale · value`, `y_scale · max`).
pub fn amplitude_series(
    curves: &[&[Vec<CurvePoint>]],
    dof: usize,
    x_scale: f64,
    y_scale: f64,
) -> Vec<Series> {
    let branches: Vec<Vec<(f64, f64, bool)>> = curves
        .iter()
        .flat_map(|c| c.iter())
        .map(|b| {
            b.iter()
                .map(|p| (x_scale * p.value, y_scale * p.extremes[dof].1, p.stable))
                .collect()
        })
        .collect();
    lco_branch_series(&branches)
}

/// One marker series per bifurcation kind present in `points` (several explorations merged),
/// each in its kind's fixed style ([`Style::bifurcation`]),
/// in the fixed order of the kinds (fold, period doubling, Neimark–Sacker, symmetry
/// breaking, branch point, grazing, then any other kind).
pub fn bifurcation_series(points: &[KindPoints]) -> Vec<Series> {
    let mut kinds: Vec<orbits::BifurcationKind> = KIND_ORDER.to_vec();
    for (k, _) in points {
        if !kinds.contains(k) {
            kinds.push(*k);
        }
    }
    kinds
        .into_iter()
        .filter_map(|k| {
            let pts: Vec<(f64, f64)> = points
                .iter()
                .filter(|(q, _)| *q == k)
                .flat_map(|(_, p)| p.iter().copied())
                .collect();
            (!pts.is_empty()).then(|| {
                Series::new(k.name(), pts)
                    .mark(Mark::Markers)
                    .style(Style::bifurcation(k.name()))
            })
        })
        .collect()
}
