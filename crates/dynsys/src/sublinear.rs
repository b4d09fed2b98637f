//! Sub-linear systems of freeplay zones (thesis §5.2, Eq. 21, Table 4) and the linear flutter
//! analysis of any of them.
//!
//! Each combination of freeplay zones is an affine system `ẋ = Ā x + b̄`: `Ā` has zero
//! stiffness on every DOF inside its gap, `b̄ = Σ_outside ±δ k_l {M_a⁻¹ w_l, 0, …}`.

use crate::error::DynError;
use crate::flutter::{find_crossings, flutter_onset, Crossing};
use crate::model::AeroelasticModel;
use crate::nonlinear::{Freeplay, Zone};
use crate::tracking::{vgf_sweep, SweepSettings, VgfSweep};

/// One region of a piecewise-linear system with freeplay.
#[derive(Debug, Clone)]
pub struct SubLinearSystem {
    /// Zone of each freeplay, in the order given.
    pub zones: Vec<Zone>,
    /// Model whose dynamic matrix is `Ā(V)` (zero stiffness on the DOFs inside their gap).
    pub model: AeroelasticModel,
    /// `b̄` (`N` entries, independent of V because `M_a` is).
    pub bbar: Vec<f64>,
}

/// A V-g-f sweep and all its refined `g = 0` crossings.
#[derive(Debug, Clone)]
pub struct FlutterAnalysis {
    /// The tracked modes.
    pub sweep: VgfSweep,
    /// Every crossing, sorted by speed.
    pub crossings: Vec<Crossing>,
}

impl FlutterAnalysis {
    /// The lowest destabilising crossing.
    pub fn flutter(&self) -> Option<&Crossing> {
        flutter_onset(&self.crossings)
    }
}

impl AeroelasticModel {
    /// The sub-linear system with freeplay `fps[i]` in zone `zones[i]`; `self` carries the
    /// nominal stiffnesses.
    pub fn sublinear(&self, fps: &[Freeplay], zones: &[Zone]) -> Result<SubLinearSystem, DynError> {
        if fps.len() != zones.len() {
            return Err(DynError::Dimension {
                what: "zones".into(),
                expected: format!("{} (one per freeplay)", fps.len()),
                got: zones.len().to_string(),
            });
        }
        let mut model = self.clone();
        let mut bbar = vec![0.0; self.n_states()];
        for (fp, &z) in fps.iter().zip(zones) {
            if z == Zone::Inside {
                model.set_hinge_stiffness(fp.dof, 0.0)?;
            } else {
                let b = self.freeplay_affine_forcing(fp, z)?;
                bbar.iter_mut().zip(b).for_each(|(x, y)| *x += y);
            }
        }
        Ok(SubLinearSystem {
            zones: zones.to_vec(),
            model,
            bbar,
        })
    }

    /// V-g-f sweep of `A(V)` and every `g = 0` crossing refined to `tol` m/s.
    pub fn flutter_analysis(
        &self,
        settings: &SweepSettings,
        tol: f64,
    ) -> Result<FlutterAnalysis, DynError> {
        let system = |v: f64| self.dynamic_matrix(v);
        let sweep = vgf_sweep(system, settings)?;
        let crossings = find_crossings(system, &sweep, tol)?;
        Ok(FlutterAnalysis { sweep, crossings })
    }
}
