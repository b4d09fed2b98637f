//! The airfoils of the thesis (Table 2), defined by round uncoupled frequencies.
//!
//! Table 2 prints rounded stiffnesses. They come from `k = I (2πf)²` (§2.4) with round
//! uncoupled frequencies (shared/SPEC-NOTES.md): A1 `f_h, f_α, f_β = 3, 10, 14 Hz`;
//! A2 `3, 7, 18 Hz`; A3 `3, 10, 14, 18 Hz`. The presets use those frequencies, which reproduce
//! A3's `V_F = 24.81 m/s` and `f_F = 25.9 Hz`; with Table 2's rounded `k_γ = 0.36` the
//! flutter speed is about 0.25 % higher. The test `presets_round_to_table2_stiffnesses`
//! (tests/presets.rs) checks that the presets round to Table 2.

use std::f64::consts::PI;

use crate::error::ParamError;
use crate::section::{SectionParams, StructuralDamping, TabParams};

/// A built-in airfoil of Table 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Preset {
    /// 3-DOF, Conner et al. (1997) levels; `V_F = 47.09 m/s` (Fig. 20).
    A1,
    /// 3-DOF with higher harmonics; `V_F = 18.70 m/s` (§4.3).
    A2,
    /// 4-DOF, A1 with a tab; `V_F = 24.81 m/s` (Table 5).
    A3,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 3] = [Preset::A1, Preset::A2, Preset::A3];

    /// Name as used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Preset::A1 => "A1",
            Preset::A2 => "A2",
            Preset::A3 => "A3",
        }
    }

    /// Looks a preset up by name (case-insensitive).
    pub fn from_name(name: &str) -> Result<Self, ParamError> {
        Self::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(name))
            .ok_or_else(|| ParamError::UnknownPreset {
                name: name.to_string(),
                allowed: "A1, A2, A3".into(),
            })
    }

    /// Round uncoupled frequencies \[Hz\] that define the stiffnesses, in DOF order.
    pub fn uncoupled_frequencies_hz(self) -> &'static [f64] {
        match self {
            Preset::A1 => &[3.0, 10.0, 14.0],
            Preset::A2 => &[3.0, 7.0, 18.0],
            Preset::A3 => &[3.0, 10.0, 14.0, 18.0],
        }
    }

    /// The stiffnesses as printed (rounded) in Table 2, in DOF order.
    pub fn table2_stiffness(self) -> &'static [f64] {
        match self {
            Preset::A1 => &[2669.12, 188.47, 2.82],
            Preset::A2 => &[854.81, 26.80, 1.0312],
            Preset::A3 => &[2669.12, 188.47, 6.54, 0.36],
        }
    }

    /// Table 2 parameters with stiffnesses from [`Preset::uncoupled_frequencies_hz`].
    pub fn params(self) -> SectionParams {
        let w = |f: f64| (2.0 * PI * f).powi(2);
        let f = self.uncoupled_frequencies_hz();
        let mut p = match self {
            Preset::A1 => SectionParams {
                span: 0.5,
                b: 0.15,
                a: -0.4,
                c: Some(0.6),
                m: 7.5122,
                i_alpha: 4.7741e-2,
                i_beta: Some(3.6423e-4),
                s_alpha: 0.276426,
                s_beta: Some(0.011187),
                k_h: 0.0,
                k_alpha: 0.0,
                k_beta: None,
                tab: None,
                damping: StructuralDamping::default(),
            },
            Preset::A2 => SectionParams {
                span: 0.3,
                b: 0.115,
                a: -0.42609,
                c: Some(0.64783),
                m: 2.40585,
                i_alpha: 1.38524e-2,
                i_beta: Some(8.06206e-5),
                s_alpha: 0.114219,
                s_beta: Some(0.003264),
                k_h: 0.0,
                k_alpha: 0.0,
                k_beta: None,
                tab: None,
                damping: StructuralDamping::default(),
            },
            Preset::A3 => SectionParams {
                span: 0.5,
                b: 0.15,
                a: -0.4,
                c: Some(0.5),
                m: 7.5122,
                i_alpha: 4.7741e-2,
                i_beta: Some(8.4467e-4),
                s_alpha: 0.276426,
                s_beta: Some(0.020980),
                k_h: 0.0,
                k_alpha: 0.0,
                k_beta: None,
                tab: Some(TabParams {
                    d: 0.8,
                    i_gamma: 2.8042e-5,
                    s_gamma: 0.001681,
                    k_gamma: 0.0,
                }),
                damping: StructuralDamping::default(),
            },
        };
        p.k_h = p.m * w(f[0]);
        p.k_alpha = p.i_alpha * w(f[1]);
        p.k_beta = p.i_beta.map(|i| i * w(f[2]));
        if let Some(t) = p.tab.as_mut() {
            t.k_gamma = t.i_gamma * w(f[3]);
        }
        p
    }
}
