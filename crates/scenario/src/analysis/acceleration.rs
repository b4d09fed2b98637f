//! The point whose acceleration a `freeplay-allowable` limits or an `lco-continuation`
//! reports (issue 28, item 3; `studies::acceleration`): one form per model, each turned into
//! the point's displacement per unit displacement of every physical DOF.
//!
//! - **Typical section** (presets, `table1`, `parts`, `nondimensional`, pitch–plunge):
//!   `x_over_b`, the chordwise position in semi-chords from mid-chord, positive aft (−1 the
//!   leading edge, +1 the trailing edge: the convention of the thesis' `a`, `c`, `d`, §2.2.1).
//!   The point moves down by `z = h + b(x − a) α + b(x − c) β + b(x − d) γ`, the last two
//!   terms only aft of the control-surface (tab) hinge: the kinematics whose kinetic energy
//!   gives Eq. 4–5's inertia terms (`S_α = ∫ (x − ab) dm`, the coupling
//!   `I_β + b(c − a) S_β = ∫ (x − ab)(x − cb) dm` over the control surface), with `h` positive
//!   down, `α` nose up and `β`, `γ` trailing edge down (Fig. 2–3).
//! - **Strip-theory wing**: `span_station_m` and `chord_fraction` (from the leading edge, the
//!   segments' convention): [`aeromodel::Wing::point_displacement`].
//! - **Any model** (a modal model, FE modes, NASTRAN): `dof_weights`, the point's displacement
//!   per unit of each physical DOF in order — a grid point's row of the mode shapes (m per
//!   unit modal coordinate), then 0 (or the lever arm) for each combination hinge.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::build::Built;
use crate::checker::Checker;
use crate::problem::Problem;

/// Where the acceleration is read (one form per model: docs/scenario-reference.md,
/// "The acceleration point").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AccelerationPoint {
    /// Typical section: chordwise position in semi-chords from mid-chord, positive aft
    /// (−1 leading edge, +1 trailing edge; the thesis' `a`, `c`, `d` convention).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = -1, max = 1))]
    pub x_over_b: Option<f64>,
    /// Strip-theory wing: span station from the root \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0))]
    pub span_station_m: Option<f64>,
    /// Strip-theory wing: chordwise position as a fraction of the chord from the leading edge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0, max = 1))]
    pub chord_fraction: Option<f64>,
    /// Any model: the point's (downward) displacement per unit displacement of each physical
    /// DOF, in DOF order \[m per m, m per rad, or m per unit modal coordinate\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dof_weights: Option<Vec<f64>>,
}

/// Field checks that need no model beyond the checker's (which form fits the model, finite
/// values in range, the weights' count).
pub(crate) fn validate(c: &mut Checker, path: &str, p: &AccelerationPoint, n_dof: usize) {
    let f = |x: &str| format!("{path}.{x}");
    let section = !c.modal;
    let wing = c.wing_hinges.is_some();
    let given = [
        p.x_over_b.is_some(),
        p.span_station_m.is_some() || p.chord_fraction.is_some(),
        p.dof_weights.is_some(),
    ];
    let forms = given.iter().filter(|g| **g).count();
    let allowed = if section {
        "x_over_b (a typical section) or dof_weights"
    } else if wing {
        "span_station_m with chord_fraction (a strip-theory wing) or dof_weights"
    } else {
        "dof_weights (a modal model's point: its row of the mode shapes)"
    };
    if forms != 1 {
        c.fail(
            path,
            format!("{} forms given: give exactly one, {allowed}", forms),
        );
        return;
    }
    if let Some(x) = p.x_over_b {
        if !section {
            c.fail(
                f("x_over_b"),
                format!("is a typical section's point, not this model's: give {allowed}"),
            );
        } else {
            c.num(
                &f("x_over_b"),
                x,
                |v| (-1.0..=1.0).contains(&v),
                "-1 <= x/b <= 1 (semi-chords from mid-chord: -1 leading edge, +1 trailing edge)",
            );
        }
    }
    if given[1] {
        if !wing {
            c.fail(
                f("span_station_m"),
                format!("span_station_m and chord_fraction are a strip-theory wing's point, not this model's: give {allowed}"),
            );
        } else {
            match (p.span_station_m, p.chord_fraction) {
                (Some(y), Some(x)) => {
                    c.num(&f("span_station_m"), y, |v| v >= 0.0, "0 <= y <= the semi-span [m]");
                    c.num(
                        &f("chord_fraction"),
                        x,
                        |v| (0.0..=1.0).contains(&v),
                        "0 <= x/c <= 1 (leading edge 0, trailing edge 1)",
                    );
                }
                (None, _) => c.fail(f("span_station_m"), "missing: the point's span station from the root [m], with chord_fraction"),
                (_, None) => c.fail(f("chord_fraction"), "missing: the point's chord position from the leading edge (0-1), with span_station_m"),
            }
        }
    }
    if let Some(w) = &p.dof_weights {
        if w.len() != n_dof {
            c.fail(
                f("dof_weights"),
                format!(
                    "{} weights: allowed exactly {n_dof}, one per physical DOF in order",
                    w.len()
                ),
            );
        } else if let Some((i, v)) = w.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            c.fail(
                format!("{path}.dof_weights[{i}]"),
                format!("value {v} is not a finite number"),
            );
        } else if w.iter().all(|v| *v == 0.0) {
            c.fail(
                f("dof_weights"),
                "all zero: the point does not move with any DOF",
            );
        }
    }
}

/// The problem of analysis `index`'s `acceleration_at` that only the built model can see (a
/// span station beyond the wing): the `check` of every kind that takes the point.
pub(crate) fn placement_problems(
    built: &Built,
    index: usize,
    point: Option<&AccelerationPoint>,
) -> Vec<Problem> {
    point
        .and_then(|pt| weights(built, &format!("analyses[{index}].acceleration_at"), pt).err())
        .into_iter()
        .collect()
}

/// The point's displacement per unit of each physical DOF (internal units: m per m, m per
/// rad), or the problem at `path`.
pub(crate) fn weights(
    built: &Built,
    path: &str,
    p: &AccelerationPoint,
) -> Result<Vec<f64>, Problem> {
    let n = built.n_dof();
    if let Some(w) = &p.dof_weights {
        if w.len() != n {
            return Err(Problem::new(
                format!("{path}.dof_weights"),
                format!(
                    "{} weights: allowed exactly {n}, one per physical DOF",
                    w.len()
                ),
            ));
        }
        return Ok(w.clone());
    }
    if let Some(x) = p.x_over_b {
        let Some(s) = built.params.as_ref() else {
            return Err(Problem::new(format!("{path}.x_over_b"), "is a typical section's point: this model is not a typical section (give dof_weights)"));
        };
        // z = h + b(x − a)α + b(x − c)β + b(x − d)γ, the hinge terms aft of the hinge only.
        let mut w = vec![1.0, s.b * (x - s.a)];
        if let Some(c) = s.c {
            w.push(if x > c { s.b * (x - c) } else { 0.0 });
        }
        if let Some(t) = &s.tab {
            w.push(if x > t.d { s.b * (x - t.d) } else { 0.0 });
        }
        if w.len() != n {
            return Err(Problem::new(
                format!("{path}.x_over_b"),
                format!(
                    "the section's {} DOFs are not the model's {n} physical DOFs: give dof_weights",
                    w.len()
                ),
            ));
        }
        return Ok(w);
    }
    match (&built.wing, p.span_station_m, p.chord_fraction) {
        (Some(wing), Some(y), Some(x)) => {
            let w = wing.point_displacement(y, x).map_err(|e| {
                let field = match &e {
                    aeromodel::ParamError::OutOfRange { field, .. } => field.clone(),
                    _ => "span_station_m".into(),
                };
                Problem::from_error(format!("{path}.{field}"), e)
            })?;
            if w.len() != n {
                return Err(Problem::new(
                    format!("{path}.span_station_m"),
                    format!("the wing's {} coordinates are not the model's {n} physical DOFs: give dof_weights", w.len()),
                ));
            }
            Ok(w)
        }
        _ => Err(Problem::new(
            path,
            "no point this model can place: give x_over_b (a typical section), span_station_m with chord_fraction (a strip-theory wing) or dof_weights",
        )),
    }
}
