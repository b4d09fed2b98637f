//! Strip-theory wings as aeroelastic models (beyond the thesis; docs/theory/strip-wing.md).
//!
//! [`aeromodel::Wing`] gives generalized `M`, `D`, `K` and `Q(ik)`; this builds the state
//! space of Eq. 22–24 from them through the generic constructor, with Roger's fit (Eq. 7) of
//! the tabulated `Q(ik_u)`. The coordinates stay the wing's (`T = I`), so every aileron
//! rotation is a physical DOF: freeplay and friction act on it as on a typical section's β.

use aeromodel::{AeroConfig, Wing};
use faer::Mat;

use crate::error::DynError;
use crate::model::AeroelasticModel;

impl AeroelasticModel {
    /// The aeroelastic model of a strip-theory wing: `M q̈ + D q̇ + K q = q_∞ Q_ap(s) q` with
    /// `Q_ap` Roger's fit (Eq. 7) of the wing's `Q(ik)` on the grid and lags of `aero.rfa`,
    /// `k = ω b_ref / V`, density `aero.rho`.
    ///
    /// The nominal "hinge stiffness" of each coordinate is the diagonal of `K`: for the
    /// aileron that is exactly its `k_β` (its rotation is relative to the wing and couples
    /// elastically to nothing else), which a freeplay removes inside its gap.
    pub fn from_wing(wing: &Wing, aero: &AeroConfig) -> Result<Self, DynError> {
        aero.validate()?;
        let rfa = wing.roger(&aero.rfa)?;
        let n = wing.n();
        let (k, d) = (wing.stiffness(), wing.damping());
        Self::from_parts(
            wing.mass().clone(),
            d.clone(),
            k.clone(),
            &rfa,
            wing.b_ref(),
            aero.rho,
            Mat::identity(n, n),
            (0..n).map(|i| k[(i, i)]).collect(),
            (0..n).map(|i| d[(i, i)]).collect(),
            wing.coordinate_names(),
        )
    }
}
