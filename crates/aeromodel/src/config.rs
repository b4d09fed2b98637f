//! Flow and aerodynamic-model settings (thesis §2.4).

use crate::error::{check, ParamError};
use crate::rfa::RfaSettings;

/// Sea-level air density used throughout the thesis (§2.4) [kg/m³].
pub const RHO_SEA_LEVEL: f64 = 1.225;

/// Air density and Roger-fit settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroConfig {
    /// Air density ρ > 0 [kg/m³].
    pub rho: f64,
    /// Roger approximation settings (lags and reduced-frequency grid).
    #[serde(default)]
    pub rfa: RfaSettings,
}

impl Default for AeroConfig {
    fn default() -> Self {
        Self {
            rho: RHO_SEA_LEVEL,
            rfa: RfaSettings::default(),
        }
    }
}

impl AeroConfig {
    /// Checks ρ and the fit settings.
    pub fn validate(&self) -> Result<(), ParamError> {
        check("rho", self.rho, |v| v > 0.0, "rho > 0 kg/m^3")?;
        self.rfa.validate()
    }
}
