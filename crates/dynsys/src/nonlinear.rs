//! Discontinuous hinge nonlinearities (thesis §2.1, Eq. 1–2) and their state-space forcing
//! (Eq. 10–11, §5.2).

use crate::error::{out_of_range, DynError};
use crate::model::AeroelasticModel;

/// Asymmetric freeplay on one physical DOF (Eq. 1): a gap `−δ_L < u < δ_R` with no stiffness.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Freeplay {
    /// Physical DOF index (`2` for β, `3` for γ).
    pub dof: usize,
    /// Left gap magnitude `δ_L ≥ 0` [rad or m].
    pub delta_left: f64,
    /// Right gap magnitude `δ_R ≥ 0` [rad or m].
    pub delta_right: f64,
}

/// Coulomb friction torque on one physical DOF (Eq. 2), absent inside that DOF's freeplay.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Friction {
    /// Physical DOF index.
    pub dof: usize,
    /// Friction torque amplitude `C ≥ 0` [N m/m].
    pub torque: f64,
}

/// Where a DOF with freeplay sits (the zones A_δ, B_δ, C_δ of Fig. 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Zone {
    /// `u < −δ_L`.
    Left,
    /// `−δ_L < u < δ_R` (zero stiffness, no friction).
    Inside,
    /// `u > δ_R`.
    Right,
}

impl Freeplay {
    /// Symmetric freeplay `δ_L = δ_R = δ`.
    pub fn symmetric(dof: usize, delta: f64) -> Self {
        Self {
            dof,
            delta_left: delta,
            delta_right: delta,
        }
    }

    /// The freeplay band `[−δ_L, δ_R]` moved by `s` (a band offset, issue 29): `δ_L − s`,
    /// `δ_R + s`. The literature's band `[a_f, a_f + δ_tot]` (Lee, Price & Wong 1999) is
    /// `δ_L = −a_f`, `δ_R = a_f + δ_tot`; a band that does not contain `u = 0` has `δ_L < 0` or
    /// `δ_R < 0`, which Eq. 1 (in its zone form) and the surfaces `u = −δ_L`, `u = δ_R` allow.
    pub fn shifted(&self, s: f64) -> Self {
        Self {
            dof: self.dof,
            delta_left: self.delta_left - s,
            delta_right: self.delta_right + s,
        }
    }

    /// Checks `δ_L, δ_R` finite and the band `[−δ_L, δ_R]` not reversed (`δ_L + δ_R ≥ 0`);
    /// either bound may be on either side of zero (a band offset, [`Freeplay::shifted`]).
    pub fn validate(&self) -> Result<(), DynError> {
        for (f, v) in [
            ("delta_left", self.delta_left),
            ("delta_right", self.delta_right),
        ] {
            if !v.is_finite() {
                return Err(out_of_range(f, v, "finite delta"));
            }
        }
        let width = self.delta_left + self.delta_right;
        if width < 0.0 {
            return Err(out_of_range(
                "delta_right",
                self.delta_right,
                format!(
                    "delta_left + delta_right >= 0 (the band [-delta_left, delta_right] = [{}, {}] is reversed)",
                    -self.delta_left, self.delta_right
                ),
            ));
        }
        Ok(())
    }

    /// Zone of displacement `u`; the boundaries belong to the outside zones.
    pub fn zone(&self, u: f64) -> Zone {
        if u < -self.delta_left {
            Zone::Left
        } else if u > self.delta_right {
            Zone::Right
        } else {
            Zone::Inside
        }
    }

    /// Eq. 1: restoring force `f^δ_l(u)` for a hinge of nominal stiffness `k`.
    pub fn force(&self, u: f64, k: f64) -> f64 {
        match self.zone(u) {
            Zone::Left => k * (u + self.delta_left),
            Zone::Inside => 0.0,
            Zone::Right => k * (u - self.delta_right),
        }
    }

    /// The constant part of Eq. 1 in a zone, `f^δ = k u + offset`: `+k δ_L` left, `−k δ_R`
    /// right, none inside (where the stiffness itself is removed).
    pub fn offset(&self, zone: Zone, k: f64) -> f64 {
        match zone {
            Zone::Left => k * self.delta_left,
            Zone::Inside => 0.0,
            Zone::Right => -k * self.delta_right,
        }
    }
}

impl Friction {
    /// Checks `C ≥ 0` and finite.
    pub fn validate(&self) -> Result<(), DynError> {
        if self.torque.is_finite() && self.torque >= 0.0 {
            Ok(())
        } else {
            Err(out_of_range("torque", self.torque, "finite C >= 0 N m/m"))
        }
    }

    /// Eq. 2: friction torque `f^C_l(u, u̇)`; zero inside `freeplay` (no contact in the gap)
    /// and, in this slip-only model, `0` at `u̇ = 0` exactly.
    pub fn force(&self, u: f64, udot: f64, freeplay: Option<&Freeplay>) -> f64 {
        if freeplay.is_some_and(|f| f.zone(u) == Zone::Inside) {
            return 0.0;
        }
        if udot > 0.0 {
            self.torque
        } else if udot < 0.0 {
            -self.torque
        } else {
            0.0
        }
    }
}

impl AeroelasticModel {
    /// `c·{M_a⁻¹ Tᵀ w_l, 0, …}`: a hinge load of `c` on physical DOF `l` as a state-space input.
    fn scaled_hinge_load(&self, l: usize, c: f64) -> Result<Vec<f64>, DynError> {
        Ok(self
            .hinge_load_vector(l)?
            .into_iter()
            .map(|x| x * c)
            .collect())
    }

    /// Nominal hinge stiffness `k_l` of physical DOF `l`.
    fn nominal_stiffness(&self, l: usize) -> Result<f64, DynError> {
        self.hinge_stiffness()
            .get(l)
            .copied()
            .ok_or_else(|| out_of_range("dof", l as f64, format!("dof < {}", self.n_phys())))
    }

    /// Eq. 11: `b^δ_l(u_l) = {M_a⁻¹ w_l f^δ_l(u_l), 0, …}`, with the nominal hinge stiffness
    /// of the model's DOF (`ẋ = A_l x − b^δ_l`, `A_l` with zero stiffness on `l`).
    pub fn freeplay_forcing(&self, fp: &Freeplay, u: f64) -> Result<Vec<f64>, DynError> {
        fp.validate()?;
        let k = self.nominal_stiffness(fp.dof)?;
        self.scaled_hinge_load(fp.dof, fp.force(u, k))
    }

    /// Eq. 11: `b^C_l(u̇_l) = {M_a⁻¹ w_l f^C_l, 0, …}`.
    pub fn friction_forcing(
        &self,
        fr: &Friction,
        u: f64,
        udot: f64,
        freeplay: Option<&Freeplay>,
    ) -> Result<Vec<f64>, DynError> {
        fr.validate()?;
        self.scaled_hinge_load(fr.dof, fr.force(u, udot, freeplay))
    }

    /// §5.2: the state-independent forcing `b̄^δ_l` of one freeplay zone, so that in that zone
    /// `ẋ = Ā x + b̄` with `Ā` the nominal `A` outside the gap: `b̄ = ±δ k_l {M_a⁻¹ w_l, 0, …}`
    /// (`+δ_R` right, `−δ_L` left, zero inside). `self` must carry the nominal stiffness
    /// on `fp.dof`.
    pub fn freeplay_affine_forcing(&self, fp: &Freeplay, zone: Zone) -> Result<Vec<f64>, DynError> {
        fp.validate()?;
        let k = self.nominal_stiffness(fp.dof)?;
        // ẋ = A_l x − M_a⁻¹w (k u + offset) = A x − M_a⁻¹w·offset: the k u part lives in A.
        self.scaled_hinge_load(fp.dof, -fp.offset(zone, k))
    }
}
