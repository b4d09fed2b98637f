//! The scenario of one case of a `map`: the map's scenario with the axes' values applied
//! (a freeplay's size or asymmetry, a friction torque, a freeplay ratio, a hinge stiffness or
//! damping, the air density, an inner simulate's airspeed) and the inner analysis as its only
//! analysis; the axes' names, units and labels.

use super::spec::{MapAxis, MapParameter, MapSpec};
use crate::analysis::context::{Ctx, Res};
use crate::analysis::{Analysis, Scenario};
use crate::spec::{Airfoil, Nonlinearity};

/// The name of case `index` of map `name` with `n` cases: `NAME-case-0042` (zero-padded to
/// the width of the largest index; it names the case's files).
pub fn case_name(name: &str, index: usize, n: usize) -> String {
    let width = n.saturating_sub(1).max(1).to_string().len();
    format!("{name}-case-{index:0width$}")
}

/// The user-facing name of a `map` parameter (`freeplay-size`).
pub fn parameter_name(p: MapParameter) -> String {
    serde_json::to_value(p)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

fn nl_dof(n: &Nonlinearity) -> usize {
    match n {
        Nonlinearity::Freeplay(f) => f.dof,
        Nonlinearity::Friction(f) => f.dof,
    }
}

/// Whether DOF `dof` of the scenario's airfoil takes the metre fields (not an angle).
pub(super) fn lin(s: &Scenario, dof: usize) -> bool {
    !crate::dof::rotation(&s.airfoil)
        .get(dof)
        .copied()
        .unwrap_or(dof != 0)
}

/// A modal model's hinge stiffness or damping of physical DOF `dof` set to `v`: the diagonal
/// entry of a coordinate, or a combination's `k_h` (`d_h`) with its `c cᵀ` term in the matrix.
fn set_modal_spring(
    m: &mut crate::spec::ModalSpec,
    dof: usize,
    v: f64,
    stiffness: bool,
) -> Res<()> {
    use crate::spec::MatrixSource;
    let n = m.names.len();
    let (vector, old) = if dof < n {
        (None, None)
    } else {
        let h = m
            .hinges
            .iter_mut()
            .filter(|h| h.vector.is_some())
            .nth(dof - n)
            .ok_or_else(|| format!("DOF {dof} does not exist"))?;
        let slot = if stiffness {
            &mut h.stiffness
        } else {
            &mut h.damping
        };
        let old = slot.unwrap_or(0.0);
        *slot = Some(v);
        (h.vector.clone(), Some(old))
    };
    let target = if stiffness {
        &mut m.stiffness
    } else {
        &mut m.damping
    };
    if target.is_none() {
        *target = Some(MatrixSource::Inline(vec![vec![0.0; n]; n]));
    }
    let Some(MatrixSource::Inline(rows)) = target else {
        return Err("the modal matrices are not inline".into());
    };
    match (vector, old) {
        (Some(c), Some(old)) => {
            for i in 0..n {
                for k in 0..n {
                    if let Some(x) = rows.get_mut(i).and_then(|r| r.get_mut(k)) {
                        *x += (v - old) * c[i] * c[k];
                    }
                }
            }
        }
        _ => {
            let x = rows
                .get_mut(dof)
                .and_then(|r| r.get_mut(dof))
                .ok_or_else(|| format!("DOF {dof} does not exist"))?;
            *x = v;
        }
    }
    Ok(())
}

/// The unit of an axis' values.
pub fn axis_unit(s: &Scenario, a: &MapAxis) -> &'static str {
    let dof = match a.parameter {
        MapParameter::HingeStiffness | MapParameter::StructuralDamping => a.dof,
        _ => a
            .nonlinearity
            .and_then(|i| s.nonlinearities.get(i))
            .map(nl_dof),
    };
    let plunge = dof.is_some_and(|d| lin(s, d));
    match a.parameter {
        MapParameter::FreeplaySize if plunge => "m",
        MapParameter::FreeplaySize => "deg",
        MapParameter::AsymmetryRatio | MapParameter::FreeplayRatio => "-",
        MapParameter::FrictionTorque if plunge => "N/m",
        MapParameter::FrictionTorque => "N m/m",
        MapParameter::HingeStiffness if plunge => "N/m/m",
        MapParameter::HingeStiffness => "N m/rad/m",
        MapParameter::StructuralDamping if plunge => "N s/m/m",
        MapParameter::StructuralDamping => "N m s/rad/m",
        MapParameter::AirDensity => "kg/m^3",
        MapParameter::Airspeed => "m/s",
    }
}

/// A short label of an axis: `freeplay-size (beta)`.
pub(super) fn axis_label(ctx: &Ctx, a: &MapAxis) -> String {
    let target = match a.parameter {
        MapParameter::HingeStiffness | MapParameter::StructuralDamping => a.dof,
        MapParameter::AirDensity | MapParameter::Airspeed => None,
        _ => a
            .nonlinearity
            .and_then(|i| ctx.scenario.nonlinearities.get(i))
            .map(nl_dof),
    };
    let name = parameter_name(a.parameter);
    match target {
        Some(d) => format!("{name} ({})", ctx.name(d)),
        None => name,
    }
}

/// The scenario of one case: the map's scenario with the axes' `values` applied in axis order
/// and the inner analysis, named `name`, as its only analysis. Running it on its own gives
/// the case's entry in the map (a test checks it).
///
/// # Errors
/// A message when an axis does not fit the scenario (an index that is no freeplay, say);
/// validation refuses those before a run.
pub fn case_scenario(base: &Scenario, name: &str, m: &MapSpec, values: &[f64]) -> Res<Scenario> {
    let mut s = base.clone();
    let rot = crate::dof::rotation(&base.airfoil);
    let is_lin = |d: usize| !rot.get(d).copied().unwrap_or(d != 0);
    let mut inner = (*m.inner).clone();
    // A continuation in a map reports its envelope (onset, amplitudes, triggers): what the
    // map's envelope table is read from.
    if let crate::analysis::AnalysisSpec::LcoContinuation(k) = &mut inner {
        k.envelope = true;
    }
    s.analyses = vec![Analysis {
        name: name.to_string(),
        spec: inner,
    }];
    for (k, (a, &v)) in m.axes.iter().zip(values).enumerate() {
        let nl_index = a.nonlinearity.unwrap_or(usize::MAX);
        match a.parameter {
            // The asymmetry-ratio axis on the same freeplay sets the gap from both values,
            // in whichever order the axes come.
            MapParameter::FreeplaySize if m.split_by_asymmetry(k) => {}
            MapParameter::FreeplaySize
            | MapParameter::AsymmetryRatio
            | MapParameter::FreeplayRatio => {
                let reference = match a.parameter {
                    MapParameter::FreeplayRatio => {
                        let r = a.reference.unwrap_or(usize::MAX);
                        match s.nonlinearities.get(r) {
                            Some(Nonlinearity::Freeplay(f)) => {
                                if is_lin(f.dof) {
                                    f.delta_right_m.or(f.delta_m)
                                } else {
                                    f.delta_right_deg.or(f.delta_deg)
                                }
                            }
                            _ => None,
                        }
                        .ok_or_else(|| format!("reference {r} is not a freeplay"))?
                    }
                    _ => 0.0,
                };
                let Some(Nonlinearity::Freeplay(f)) = s.nonlinearities.get_mut(nl_index) else {
                    return Err(format!("nonlinearity {nl_index} is not a freeplay").into());
                };
                let (sym, l, r) = match a.parameter {
                    MapParameter::FreeplaySize => (Some(v), None, None),
                    MapParameter::FreeplayRatio => (Some(v * reference), None, None),
                    _ => {
                        // δ_L + δ_R: twice the size axis' δ on the same freeplay, or the
                        // axis' own total.
                        let total = match m.size_partner(k) {
                            Some(j) => values.get(j).map(|d| 2.0 * d),
                            None if is_lin(f.dof) => a.total_m,
                            None => a.total_deg,
                        };
                        let total = total.ok_or("asymmetry-ratio without its total gap")?;
                        (None, Some((1.0 - v) * total), Some(v * total))
                    }
                };
                if is_lin(f.dof) {
                    (f.delta_m, f.delta_left_m, f.delta_right_m) = (sym, l, r);
                } else {
                    (f.delta_deg, f.delta_left_deg, f.delta_right_deg) = (sym, l, r);
                }
            }
            MapParameter::FrictionTorque => {
                let Some(Nonlinearity::Friction(f)) = s.nonlinearities.get_mut(nl_index) else {
                    return Err(format!("nonlinearity {nl_index} is not a friction").into());
                };
                if is_lin(f.dof) {
                    f.force_n_per_m = Some(v);
                } else {
                    f.torque_nm_per_m = Some(v);
                }
            }
            MapParameter::HingeStiffness | MapParameter::StructuralDamping
                if matches!(s.airfoil, Airfoil::Modal(_)) =>
            {
                let Airfoil::Modal(m) = &mut s.airfoil else {
                    return Err("no modal model".into());
                };
                let stiffness = a.parameter == MapParameter::HingeStiffness;
                set_modal_spring(m, a.dof.unwrap_or(usize::MAX), v, stiffness)?;
            }
            MapParameter::HingeStiffness | MapParameter::StructuralDamping
                if matches!(s.airfoil, Airfoil::Wing(_)) =>
            {
                let Airfoil::Wing(w) = &mut s.airfoil else {
                    return Err("no wing".into());
                };
                // The preset's ailerons written out, so that one of them can be set.
                let p = crate::wing::params(w)?;
                let dof = a.dof.unwrap_or(usize::MAX);
                let l = crate::wing::aileron_of(&p, dof)
                    .ok_or_else(|| format!("DOF {dof} is not an aileron of the wing"))?;
                let mut ailerons = p.ailerons;
                if a.parameter == MapParameter::HingeStiffness {
                    ailerons[l].k_beta = v;
                } else {
                    ailerons[l].d_beta = v;
                }
                w.ailerons = Some(ailerons);
            }
            MapParameter::HingeStiffness | MapParameter::StructuralDamping => {
                // Every form of airfoil becomes its Table 1 parameters (damping included), so
                // that one of them can be set.
                if !matches!(s.airfoil, Airfoil::Table1(_)) || s.structural_damping.is_some() {
                    let p = crate::build::section_params(&s)?;
                    s.airfoil = Airfoil::Table1(p);
                    s.structural_damping = None;
                }
                let Airfoil::Table1(p) = &mut s.airfoil else {
                    return Err("no Table 1 parameters".into());
                };
                let dof = a.dof.unwrap_or(usize::MAX);
                let slot = match (a.parameter, dof) {
                    (MapParameter::HingeStiffness, 0) => &mut p.k_h,
                    (MapParameter::HingeStiffness, 1) => &mut p.k_alpha,
                    (MapParameter::HingeStiffness, 2) => match &mut p.k_beta {
                        Some(k) => k,
                        None => return Err("DOF 2 needs a control surface".into()),
                    },
                    (MapParameter::HingeStiffness, 3) => match &mut p.tab {
                        Some(t) => &mut t.k_gamma,
                        None => return Err("DOF 3 needs a tab".into()),
                    },
                    (_, 0) => &mut p.damping.d_h,
                    (_, 1) => &mut p.damping.d_alpha,
                    (_, 2) => &mut p.damping.d_beta,
                    (_, 3) => &mut p.damping.d_gamma,
                    _ => return Err(format!("DOF {dof} does not exist").into()),
                };
                *slot = v;
            }
            MapParameter::AirDensity => {
                // A nondimensional section's mass is mu·pi·rho·b² at the scenario's density:
                // the structure stays that one while the air changes.
                if matches!(s.airfoil, Airfoil::Nondimensional(_)) {
                    let p = crate::build::section_params(&s)?;
                    s.airfoil = Airfoil::Table1(p);
                    s.structural_damping = None;
                }
                s.aerodynamics.rho_kg_m3 = v
            }
            MapParameter::Airspeed => match s.analyses.first_mut().map(|a| &mut a.spec) {
                Some(crate::analysis::AnalysisSpec::Simulate(x)) => x.speed_m_s = Some(v),
                _ => return Err("an airspeed axis needs an inner simulate".into()),
            },
        }
    }
    Ok(s)
}
