//! The typical section in the literature's nondimensional parameters (beyond the thesis,
//! whose sections are dimensional, Table 1–2).
//!
//! The convention is that of Lee, Price & Wong (1999, Prog. Aerosp. Sci. 35, §2, Eq. 1–6),
//! which is Fung's (1955, §6.9) and Bisplinghoff, Ashley & Halfman's (1955, §5-6) for the
//! pitch–plunge section, with Theodorsen's (1935) control-surface terms:
//!
//! | symbol | definition | field |
//! |---|---|---|
//! | `b` | semi-chord \[m\] | `b` |
//! | `ω_α` | `√(k_α / I_α)`, uncoupled pitch frequency \[rad/s\] | `omega_alpha_rad_s` |
//! | `μ` | `m / (π ρ b²)`, mass ratio (ρ the scenario's air density) | `mu` |
//! | `ω̄` | `ω_h / ω_α`, `ω_h = √(k_h / m)` | `omega_bar` |
//! | `a_h` | elastic axis from mid-chord, semi-chords, positive aft (Table 1's `a`) | `a_h` |
//! | `x_α` | `S_α / (m b)`, centre of gravity aft of the elastic axis | `x_alpha` |
//! | `r_α` | `√(I_α / (m b²))`, radius of gyration about the elastic axis | `r_alpha` |
//! | `ζ_h`, `ζ_α` | `d_h / (2 m ω_h)`, `d_α / (2 I_α ω_α)` | `zeta_h`, `zeta_alpha` |
//! | `c` | control-surface hinge from mid-chord, semi-chords | `c` |
//! | `x_β` | `S_β / (m b)` (CS static moment about its hinge, over the *total* mass) | `x_beta` |
//! | `r_β` | `√(I_β / (m b²))` (CS inertia about its hinge, over the total mass) | `r_beta` |
//! | `ω_β / ω_α` | `ω_β = √(k_β / I_β)` | `omega_beta_bar` |
//! | `ζ_β` | `d_β / (2 I_β ω_β)` | `zeta_beta` |
//!
//! `h` is positive down and `α`, `β` nose (trailing edge) up/down as in the thesis (Eq. 4), so
//! `S_α = m x_α b` and `I_α = m r_α² b²` are Table 1's entries. The literature's speed and
//! frequency are `U* = V / (b ω_α)` and `ω / ω_α` ([`LiteratureScale`]); the reduced frequency
//! is `k = ω b / V = (ω/ω_α) / U*`. docs/theory/pitch-plunge.md gives the conversions to the
//! other conventions (chord-based reduced velocity, `ω_h`-based frequency ratios).

use std::f64::consts::PI;

use crate::error::{check, ParamError};
use crate::section::{SectionParams, StructuralDamping};

/// A typical section in the literature's nondimensional parameters (module docs). Without the
/// control-surface fields it is the 2-DOF pitch–plunge section; with `c`, `x_beta`, `r_beta`
/// and `omega_beta_bar` (all four) a 3-DOF section.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NondimensionalParams {
    /// Span \[m\] (informational: the equations are per unit span; default 1).
    #[serde(default = "one")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub span: f64,
    /// Semi-chord `b` \[m\].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub b: f64,
    /// Uncoupled pitch frequency `ω_α = √(k_α/I_α)` \[rad/s\].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub omega_alpha_rad_s: f64,
    /// Mass ratio `μ = m / (π ρ b²)`, with the scenario's air density.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub mu: f64,
    /// Frequency ratio `ω̄ = ω_h / ω_α` (`ω_h = √(k_h/m)`).
    #[schemars(range(min = 0))]
    pub omega_bar: f64,
    /// Elastic axis from mid-chord [semi-chords, positive aft], `|a_h| < 1`.
    pub a_h: f64,
    /// `x_α = S_α / (m b)`: centre of gravity aft of the elastic axis [semi-chords].
    pub x_alpha: f64,
    /// `r_α = √(I_α / (m b²))`: radius of gyration about the elastic axis [semi-chords],
    /// `r_α > |x_α|` (positive definite mass).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub r_alpha: f64,
    /// Plunge damping ratio `ζ_h = d_h / (2 m ω_h)` (default 0).
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub zeta_h: f64,
    /// Pitch damping ratio `ζ_α = d_α / (2 I_α ω_α)` (default 0).
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub zeta_alpha: f64,
    /// Control-surface hinge from mid-chord [semi-chords], `|c| < 1` (absent: 2-DOF).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c: Option<f64>,
    /// `x_β = S_β / (m b)`, the control surface's static moment about its hinge over the
    /// total mass (with `c`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x_beta: Option<f64>,
    /// `r_β = √(I_β / (m b²))`, about the hinge, over the total mass (with `c`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub r_beta: Option<f64>,
    /// `ω_β / ω_α` with `ω_β = √(k_β / I_β)` (with `c`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0))]
    pub omega_beta_bar: Option<f64>,
    /// Control-surface damping ratio `ζ_β = d_β / (2 I_β ω_β)` (with `c`; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0))]
    pub zeta_beta: Option<f64>,
}

fn one() -> f64 {
    1.0
}

impl NondimensionalParams {
    /// The control surface `(c, x_β, r_β, ω_β/ω_α)`, when all four are given.
    pub fn control_surface(&self) -> Option<(f64, f64, f64, f64)> {
        Some((self.c?, self.x_beta?, self.r_beta?, self.omega_beta_bar?))
    }

    /// Checks every field (names as serialised); the mass matrix is left to
    /// [`SectionParams::validate`] through [`NondimensionalParams::to_section`].
    pub fn validate(&self) -> Result<(), ParamError> {
        let pos = |v: f64| v > 0.0;
        let nonneg = |v: f64| v >= 0.0;
        check("span", self.span, pos, "span > 0 m")?;
        check("b", self.b, pos, "b > 0 m")?;
        check(
            "omega_alpha_rad_s",
            self.omega_alpha_rad_s,
            pos,
            "omega_alpha > 0 rad/s",
        )?;
        check("mu", self.mu, pos, "mu > 0")?;
        check("omega_bar", self.omega_bar, nonneg, "omega_bar >= 0")?;
        check(
            "a_h",
            self.a_h,
            |v| v.abs() < 1.0,
            "-1 < a_h < 1 (semi-chords)",
        )?;
        check("x_alpha", self.x_alpha, |_| true, "any finite value")?;
        check("r_alpha", self.r_alpha, pos, "r_alpha > 0")?;
        if self.r_alpha.abs() <= self.x_alpha.abs() {
            return Err(ParamError::OutOfRange {
                field: "r_alpha".into(),
                value: self.r_alpha,
                allowed: format!(
                    "r_alpha > |x_alpha| = {} (I_alpha > S_alpha^2/m: a positive definite mass)",
                    self.x_alpha.abs()
                ),
            });
        }
        check("zeta_h", self.zeta_h, nonneg, "zeta_h >= 0")?;
        check("zeta_alpha", self.zeta_alpha, nonneg, "zeta_alpha >= 0")?;
        let cs = [
            ("c", self.c),
            ("x_beta", self.x_beta),
            ("r_beta", self.r_beta),
            ("omega_beta_bar", self.omega_beta_bar),
        ];
        if let Some(&(given, _)) = cs.iter().find(|f| f.1.is_some()) {
            if let Some(&(missing, _)) = cs.iter().find(|f| f.1.is_none()) {
                return Err(ParamError::Missing {
                    field: missing.into(),
                    why: format!(
                        "{given} is given: a control surface needs c, x_beta, r_beta and omega_beta_bar (leave all four out for a 2-DOF pitch-plunge section)"
                    ),
                });
            }
        } else if self.zeta_beta.is_some() {
            return Err(ParamError::Missing {
                field: "c".into(),
                why: "zeta_beta is given: it needs a control surface (c, x_beta, r_beta, omega_beta_bar)".into(),
            });
        }
        if let Some((c, x_beta, r_beta, w_beta)) = self.control_surface() {
            check("c", c, |v| v.abs() < 1.0, "-1 < c < 1 (semi-chords)")?;
            check("x_beta", x_beta, |_| true, "any finite value")?;
            check("r_beta", r_beta, pos, "r_beta > 0")?;
            check("omega_beta_bar", w_beta, nonneg, "omega_beta_bar >= 0")?;
            check(
                "zeta_beta",
                self.zeta_beta.unwrap_or(0.0),
                nonneg,
                "zeta_beta >= 0",
            )?;
        }
        Ok(())
    }

    /// The dimensional Table 1 parameters at air density `rho` [kg/m³] (module docs'
    /// definitions solved for the dimensional ones): `m = μπρb²`, `S_α = m x_α b`,
    /// `I_α = m r_α² b²`, `k_α = I_α ω_α²`, `k_h = m (ω̄ ω_α)²`, `d_h = 2 ζ_h m ω̄ ω_α`,
    /// `d_α = 2 ζ_α I_α ω_α`; with a control surface `S_β = m x_β b`, `I_β = m r_β² b²`,
    /// `k_β = I_β ω_β²`, `d_β = 2 ζ_β I_β ω_β`. Validated.
    pub fn to_section(&self, rho: f64) -> Result<SectionParams, ParamError> {
        self.validate()?;
        check("rho", rho, |v| v > 0.0, "rho > 0 kg/m^3")?;
        let (b, wa) = (self.b, self.omega_alpha_rad_s);
        let m = self.mu * PI * rho * b * b;
        let i_alpha = m * self.r_alpha * self.r_alpha * b * b;
        let w_h = self.omega_bar * wa;
        let cs = self.control_surface().map(|(c, x_beta, r_beta, w_bar)| {
            let i_beta = m * r_beta * r_beta * b * b;
            let w_beta = w_bar * wa;
            let d_beta = 2.0 * self.zeta_beta.unwrap_or(0.0) * i_beta * w_beta;
            (c, i_beta, m * x_beta * b, i_beta * w_beta * w_beta, d_beta)
        });
        let p = SectionParams {
            span: self.span,
            b,
            a: self.a_h,
            c: cs.map(|x| x.0),
            m,
            i_alpha,
            i_beta: cs.map(|x| x.1),
            s_alpha: m * self.x_alpha * b,
            s_beta: cs.map(|x| x.2),
            k_h: m * w_h * w_h,
            k_alpha: i_alpha * wa * wa,
            k_beta: cs.map(|x| x.3),
            tab: None,
            damping: StructuralDamping {
                d_h: 2.0 * self.zeta_h * m * w_h,
                d_alpha: 2.0 * self.zeta_alpha * i_alpha * wa,
                d_beta: cs.map_or(0.0, |x| x.4),
                d_gamma: 0.0,
            },
        };
        p.validate()?;
        Ok(p)
    }
}

/// The literature's scales of a typical section: semi-chord `b` and uncoupled pitch frequency
/// `ω_α = √(k_α/I_α)`, for `U* = V/(b ω_α)` and `ω/ω_α` (Lee, Price & Wong 1999).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiteratureScale {
    /// Semi-chord \[m\].
    pub b: f64,
    /// `ω_α` \[rad/s\].
    pub omega_alpha: f64,
}

impl LiteratureScale {
    /// The scales of a section; `None` when `ω_α` is not positive and finite (`k_α = 0`).
    pub fn of(p: &SectionParams) -> Option<Self> {
        let omega_alpha = (p.k_alpha / p.i_alpha).sqrt();
        (omega_alpha.is_finite() && omega_alpha > 0.0).then_some(Self {
            b: p.b,
            omega_alpha,
        })
    }

    /// `U* = V / (b ω_α)`.
    pub fn u_star(&self, speed_m_s: f64) -> f64 {
        speed_m_s / (self.b * self.omega_alpha)
    }

    /// `ω / ω_α` of a frequency in Hz.
    pub fn omega_ratio(&self, freq_hz: f64) -> f64 {
        2.0 * PI * freq_hz / self.omega_alpha
    }
}
