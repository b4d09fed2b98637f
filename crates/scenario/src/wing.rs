//! Strip-theory wings in scenario files (`"airfoil": {"wing": …}`; docs/theory/strip-wing.md,
//! docs/scenario-reference.md "Wings"): the preset or the given segments as
//! [`aeromodel::WingParams`], the wing's DOF names and units, and its problems on JSON paths.
//!
//! **DOF names.** The wing's generalized coordinates, in order: `bending_1 … bending_{n_b}`
//! (tip deflections, m), `torsion_1 … torsion_{n_t}` (tip twists, rad), then the ailerons'
//! hinge rotations (rad): `aileron` when there is one, `aileron_1 … aileron_{n_a}` in the
//! order of `ailerons` when there are several ([`aeromodel::Wing::aileron_names`]).

use aeromodel::{ParamError, Wing, WingParams};

use super::spec::WingSpec;
use crate::problem::Problem;

/// Path prefix of a wing in a scenario.
pub const PREFIX: &str = "airfoil.wing";

/// The wing presets and their default mode counts: the converged counts of
/// docs/reproduction.md (`wings`): the Goland V_F and ω_F are within 1e-4 of 12 + 12 modes
/// from 2 + 2 (`goland.n_modes_converged`); with the aileron's 30 Hz mode 6 + 6 are within
/// 1e-4 of 8 + 8 (`goland_aileron.V_F_rel_change_8_modes`).
pub const PRESETS: &[(&str, usize)] = &[("goland", 2), ("goland-aileron", 6)];

fn path(field: &str) -> String {
    format!("{PREFIX}.{field}")
}

/// The wing's parameters from its spec (not yet validated: see [`validate`]); the preset's
/// segments and ailerons, or the given ones.
pub fn params(spec: &WingSpec) -> Result<WingParams, Problem> {
    let counts = |default: Option<usize>| -> Result<(usize, usize), Problem> {
        let get = |v: Option<usize>, field: &str| {
            v.or(default).ok_or_else(|| {
                Problem::new(
                    path(field),
                    format!(
                        "missing: give {field} (1 <= {field} <= {}) with the wing's segments",
                        aeromodel::wing::MAX_MODES
                    ),
                )
            })
        };
        Ok((
            get(spec.n_bending, "n_bending")?,
            get(spec.n_torsion, "n_torsion")?,
        ))
    };
    let mut p = match &spec.preset {
        Some(name) => {
            let Some(&(preset, n)) = PRESETS.iter().find(|(p, _)| p == name) else {
                return Err(Problem::new(
                    path("preset"),
                    format!(
                        "value {name:?} is not a wing preset: allowed {}",
                        PRESETS
                            .iter()
                            .map(|(p, _)| format!("{p:?}"))
                            .collect::<Vec<_>>()
                            .join(" or ")
                    ),
                ));
            };
            if !spec.segments.is_empty() {
                return Err(Problem::new(
                    path("segments"),
                    "not allowed with a preset: give either `preset` or `segments`",
                ));
            }
            let (nb, nt) = counts(Some(n))?;
            if preset == "goland" {
                WingParams::goland(nb, nt)
            } else {
                WingParams::goland_with_aileron(nb, nt)
            }
        }
        None => {
            if spec.segments.is_empty() {
                return Err(Problem::new(
                    path("segments"),
                    "missing: give `preset` (\"goland\" or \"goland-aileron\") or at least one segment",
                ));
            }
            let (nb, nt) = counts(None)?;
            WingParams {
                segments: spec.segments.clone(),
                n_bending: nb,
                n_torsion: nt,
                ailerons: Vec::new(),
            }
        }
    };
    if let Some(a) = &spec.ailerons {
        p.ailerons = a.clone();
    }
    Ok(p)
}

/// A wing parameter problem on its JSON path (`segments[1].gj` → `airfoil.wing.segments[1].gj`).
pub fn param_problem(e: &ParamError) -> Problem {
    let field = match e {
        ParamError::NotFinite { field, .. }
        | ParamError::OutOfRange { field, .. }
        | ParamError::BadLength { field, .. }
        | ParamError::Duplicate { field, .. }
        | ParamError::IllConditioned { field, .. } => Some(field.as_str()),
        ParamError::MassNotPositiveDefinite { .. } | ParamError::UnknownPreset { .. } => None,
    };
    Problem::new(
        field.map_or_else(|| PREFIX.to_string(), path),
        e.to_string(),
    )
}

/// The validated wing parameters.
pub fn validate(spec: &WingSpec) -> Result<WingParams, Problem> {
    let p = params(spec)?;
    p.validate().map_err(|e| param_problem(&e))?;
    Ok(p)
}

/// The DOF names (see the module documentation); `None` when the spec is incomplete.
pub fn dof_names(spec: &WingSpec) -> Option<Vec<String>> {
    let p = params(spec).ok()?;
    // Counts out of range have no DOFs to name (validation reports them).
    if !(1..=aeromodel::wing::MAX_MODES).contains(&p.n_bending)
        || !(1..=aeromodel::wing::MAX_MODES).contains(&p.n_torsion)
        || p.n_bending > aeromodel::wing::MAX_MODES
        || p.n_torsion > aeromodel::wing::MAX_MODES
        || p.ailerons.len() > aeromodel::wing::MAX_AILERONS
    {
        return None;
    }
    Some(
        (1..=p.n_bending)
            .map(|i| format!("bending_{i}"))
            .chain((1..=p.n_torsion).map(|j| format!("torsion_{j}")))
            .chain(Wing::aileron_names(p.ailerons.len()))
            .collect(),
    )
}

/// Whether each DOF is an angle (torsion and aileron coordinates) or a length (bending).
pub fn dof_rotation(spec: &WingSpec) -> Vec<bool> {
    match params(spec) {
        Ok(p) if dof_names(spec).is_some() => std::iter::repeat_n(false, p.n_bending)
            .chain(std::iter::repeat_n(true, p.n_torsion + p.ailerons.len()))
            .collect(),
        _ => Vec::new(),
    }
}

/// The aileron behind physical DOF `dof`, if it is one: its index in `ailerons`.
pub fn aileron_of(p: &WingParams, dof: usize) -> Option<usize> {
    let first = p.n_bending + p.n_torsion;
    (dof >= first && dof < first + p.ailerons.len()).then(|| dof - first)
}
