//! A strip-theory cantilever wing with ailerons (beyond the thesis; docs/theory/strip-wing.md).
//!
//! A straight wing, clamped at the root, uniform or piecewise uniform along the span. Its
//! generalized coordinates are `q = [w₁ … w_{n_b}, θ₁ … θ_{n_t}, β₁ … β_{n_a}]`: the
//! amplitudes of the uncoupled bending modes `φᵢ(y)` and torsion modes `ψⱼ(y)` of the uniform
//! clamped–free beam (each normalised to 1 at the tip, so `wᵢ` is a tip deflection in m and
//! `θⱼ` a tip twist in rad) and, per aileron, its rotation `β_l` about its hinge (rad, one
//! rigid surface over a span-wise segment; ailerons do not overlap). At a span station the
//! section displacements of the thesis' typical section (Eq. 3: `h` positive down, `α` nose up,
//! `β` trailing edge down) are `u(y) = N(y) q` with `h = Σ φᵢ wᵢ`, `α = Σ ψⱼ θⱼ`, `β = β_l` on
//! aileron `l`'s segment.
//!
//! The modes are used as **assumed modes with coupling integrals** (Rayleigh–Ritz):
//! `M = ∫ Nᵀ M_s N dy` with the section mass matrix of Eq. 25, `K = ∫ (EI φᵢ'' φⱼ'' +
//! GJ ψᵢ' ψⱼ') dy + Σ_l k_β,l e_l e_lᵀ`, and the generalized aerodynamic forces of strip theory
//! `Q(ik) = ∫ Nᵀ Q_a(i k b(y)/b_ref) N dy` with the section matrix `Q_a` of Eq. 6/31
//! (2 × 2 `h, α` block off the aileron, the 3-DOF block on it). For a uniform wing the
//! bending and torsion blocks of `M` and `K` are diagonal (the modes are the exact uncoupled
//! ones) and the bending–torsion coupling comes from the static moment `S_α`; for a piecewise
//! uniform wing every block is full and the basis still converges because the clamped–free
//! modes are complete for the root conditions.
//!
//! Convention (as in `dynsys::AeroelasticModel`): the generalized aerodynamic force is
//! `q Q(ik) q_gen` with `q = ρV²/2` and `k = ω b_ref / V`, `b_ref` the root semi-chord.
//!
//! Layout: this module holds the wing's parameters and their validation, the [`Wing`] and
//! what it offers (matrices, GAFs, the Roger fit, the modal model); `modes` the assumed modes
//! (clamped–free bending and torsion shapes, the cantilever roots, Gauss–Legendre quadrature);
//! `assemble` the Rayleigh–Ritz integrals that build `M`, `K`, `D` and the strip pieces of
//! `Q(ik)`; `dlm` the same wing's `Q(ik)` by the doublet-lattice method instead of strips. The modes are closed forms tested against tables; the assembly is the one
//! numerical integration and is tested against the typical section and closed-form rows.

#![allow(non_snake_case)]

mod assemble;
pub mod dlm;
mod modes;

use faer::Mat;
use num_complex::Complex64;
use std::f64::consts::PI;

use crate::error::{check, ParamError};
use crate::matrices::AeroMatrices;
use crate::rfa::{RfaSettings, RogerRfa};

use modes::{BendingMode, Cantilever};

pub use modes::{cantilever_root, gauss_legendre, GAUSS_POINTS};

/// One span-wise segment of uniform properties (per unit span, SI).
#[derive(
    Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(deny_unknown_fields)]
pub struct WingSegment {
    /// Span-wise length of the segment \[m\] (segments follow each other from the root).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub length: f64,
    /// Chord \[m\].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub chord: f64,
    /// Elastic axis, as a fraction of the chord from the leading edge, in (0, 1).
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 1))]
    pub elastic_axis: f64,
    /// Centre of gravity, as a fraction of the chord from the leading edge, in (0, 1).
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 1))]
    pub centre_of_gravity: f64,
    /// Mass per unit span [kg/m] (aileron included where there is one, as `m` of Table 1).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub mass: f64,
    /// Pitch inertia about the elastic axis per unit span [kg m²/m] (aileron included, as
    /// `I_α` of Table 1).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub i_alpha: f64,
    /// Bending stiffness EI [N m²].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub ei: f64,
    /// Torsional stiffness GJ [N m²].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub gj: f64,
}

/// A trailing-edge aileron over a span-wise segment, hinged on a line of constant chord
/// fraction: one more generalized coordinate, its rotation β about the hinge.
#[derive(
    Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(deny_unknown_fields)]
pub struct Aileron {
    /// Inboard edge, distance from the root \[m\].
    #[schemars(range(min = 0))]
    pub y_start: f64,
    /// Outboard edge, distance from the root \[m\] (`y_start < y_end ≤ semi-span`).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub y_end: f64,
    /// Hinge line as a fraction of the chord from the leading edge (aft of the elastic
    /// axis, `< 1`).
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 1))]
    pub hinge: f64,
    /// Aileron inertia about its hinge per unit span [kg m²/m] (`I_β` of Table 1).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub i_beta: f64,
    /// Aileron static moment about its hinge per unit span [kg m/m], positive with the
    /// aileron's centre of gravity aft of the hinge (`S_β` of Table 1).
    pub s_beta: f64,
    /// Hinge stiffness of the whole aileron [N m/rad] (a discrete spring: actuator and
    /// linkage), the nominal `k_β` a freeplay removes inside its gap.
    #[schemars(range(min = 0))]
    pub k_beta: f64,
    /// Hinge viscous damping of the whole aileron [N m s/rad].
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub d_beta: f64,
}

/// A wing: segments from root to tip, the number of modes, and its ailerons.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WingParams {
    /// Uniform segments from the root outwards (at least one); their lengths add up to the
    /// semi-span.
    #[schemars(length(min = 1))]
    pub segments: Vec<WingSegment>,
    /// Number of bending modes `n_b ≥ 1`.
    #[schemars(range(min = 1, max = MAX_MODES))]
    pub n_bending: usize,
    /// Number of torsion modes `n_t ≥ 1`.
    #[schemars(range(min = 1, max = MAX_MODES))]
    pub n_torsion: usize,
    /// The ailerons (none, one or several), each one more generalized coordinate with its own
    /// hinge stiffness, damping and mass; they must not overlap span-wise (touching edges are
    /// allowed). Coordinates follow this order.
    #[serde(default)]
    pub ailerons: Vec<Aileron>,
}

/// The Goland wing's section (Goland 1945, SI conversion; docs/reproduction.md, `wings`):
/// semi-span 6.096 m (20 ft), chord 1.8288 m (6 ft), elastic axis at 33 % and centre of
/// gravity at 43 % chord, 35.71 kg/m, 8.64 kg m²/m about the elastic axis, EI = 9.77e6 N m²,
/// GJ = 0.987e6 N m².
pub const GOLAND_SEGMENT: WingSegment = WingSegment {
    length: 6.096,
    chord: 1.8288,
    elastic_axis: 0.33,
    centre_of_gravity: 0.43,
    mass: 35.71,
    i_alpha: 8.64,
    ei: 9.77e6,
    gj: 0.987e6,
};

/// Our aileron for the Goland wing (not a published configuration; docs/theory/strip-wing.md
/// says why these values): the outboard 60–85 % of the semi-span (3.658–5.182 m, where
/// ailerons of straight wings sit), hinge at 75 % chord (a 25 % chord aileron, `c = 0.5`),
/// 5 kg/m of aileron (about 14 % of the section's 35.71 kg/m, included in it) distributed
/// like a uniform plate over its chord `c_β = 0.4572` m — `S_β = m c_β/2 = 1.143` kg m/m and
/// `I_β = m c_β²/3 = 0.348` kg m²/m about the hinge, not mass balanced — and a hinge
/// stiffness that puts the uncoupled aileron rotation at 30 Hz, `k_β = I_β ℓ (2π · 30 Hz)²`
/// = 18.9 kN m/rad: between the wing's first (13.9 Hz) and second (41.6 Hz) uncoupled
/// torsion modes, above the first bending mode (7.9 Hz), as actuator stiffness requirements
/// place it.
pub fn goland_aileron() -> Aileron {
    let (y0, y1) = (0.60 * 6.096, 0.85 * 6.096);
    let (mass, chord) = (5.0, 0.25 * 1.8288);
    let i_beta = mass * chord * chord / 3.0;
    let f = 30.0;
    Aileron {
        y_start: y0,
        y_end: y1,
        hinge: 0.75,
        i_beta,
        s_beta: mass * chord / 2.0,
        k_beta: i_beta * (y1 - y0) * (2.0 * PI * f).powi(2),
        d_beta: 0.0,
    }
}

impl WingParams {
    /// A uniform wing of one segment.
    pub fn uniform(segment: WingSegment, n_bending: usize, n_torsion: usize) -> Self {
        Self {
            segments: vec![segment],
            n_bending,
            n_torsion,
            ailerons: Vec::new(),
        }
    }

    /// The Goland wing ([`GOLAND_SEGMENT`]) with `n_b` bending and `n_t` torsion modes.
    pub fn goland(n_bending: usize, n_torsion: usize) -> Self {
        Self::uniform(GOLAND_SEGMENT, n_bending, n_torsion)
    }

    /// The Goland wing with our aileron ([`goland_aileron`]), the one-aileron variant.
    pub fn goland_with_aileron(n_bending: usize, n_torsion: usize) -> Self {
        Self::goland(n_bending, n_torsion).with_aileron(goland_aileron())
    }

    /// The Goland wing with our aileron's span (60–85 % of the semi-span) split into `count`
    /// equal, touching ailerons, each with the section properties of [`goland_aileron`] and its
    /// own hinge spring for the same uncoupled 30 Hz, `k_β,l = I_β ℓ_l (2π · 30 Hz)²`
    /// (`count = 1` is [`WingParams::goland_with_aileron`]).
    pub fn goland_with_ailerons(n_bending: usize, n_torsion: usize, count: usize) -> Self {
        let a = goland_aileron();
        let span = a.y_end - a.y_start;
        let mut p = Self::goland(n_bending, n_torsion);
        for l in 0..count {
            let y0 = a.y_start + span * l as f64 / count as f64;
            let y1 = if l + 1 == count {
                a.y_end
            } else {
                a.y_start + span * (l + 1) as f64 / count as f64
            };
            p = p.with_aileron(Aileron {
                y_start: y0,
                y_end: y1,
                k_beta: a.k_beta * (y1 - y0) / span,
                ..a
            });
        }
        p
    }

    /// The same wing with one more aileron (after the existing ones).
    pub fn with_aileron(mut self, aileron: Aileron) -> Self {
        self.ailerons.push(aileron);
        self
    }

    /// Semi-span: the sum of the segment lengths \[m\].
    pub fn semi_span(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }

    /// Checks every field; field names as serialised (`segments[1].gj`, `ailerons[0].hinge`, …).
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.segments.is_empty() {
            return Err(ParamError::BadLength {
                field: "segments".into(),
                len: 0,
                allowed: "at least one segment".into(),
            });
        }
        for (i, s) in self.segments.iter().enumerate() {
            let f = |name: &str| format!("segments[{i}].{name}");
            let pos = |v: f64| v > 0.0;
            let frac = |v: f64| v > 0.0 && v < 1.0;
            check(&f("length"), s.length, pos, "length > 0 m")?;
            check(&f("chord"), s.chord, pos, "chord > 0 m")?;
            check(
                &f("elastic_axis"),
                s.elastic_axis,
                frac,
                "0 < elastic_axis < 1 (chord fraction)",
            )?;
            check(
                &f("centre_of_gravity"),
                s.centre_of_gravity,
                frac,
                "0 < centre_of_gravity < 1 (chord fraction)",
            )?;
            check(&f("mass"), s.mass, pos, "mass > 0 kg/m")?;
            check(&f("ei"), s.ei, pos, "ei > 0 N m^2")?;
            check(&f("gj"), s.gj, pos, "gj > 0 N m^2")?;
            // I_α about the elastic axis cannot be below the parallel-axis term m d².
            let d = (s.centre_of_gravity - s.elastic_axis) * s.chord;
            let min = s.mass * d * d;
            check(&f("i_alpha"), s.i_alpha, |v| v > min, &format!(
                "i_alpha > mass * (distance EA-CG)^2 = {min:.6e} kg m^2/m (positive inertia about the centre of gravity)"
            ))?;
        }
        let nonzero = |field: &str, n: usize| {
            if (1..=MAX_MODES).contains(&n) {
                Ok(())
            } else {
                Err(ParamError::OutOfRange {
                    field: field.into(),
                    value: n as f64,
                    allowed: format!("1 <= {field} <= {MAX_MODES}"),
                })
            }
        };
        nonzero("n_bending", self.n_bending)?;
        nonzero("n_torsion", self.n_torsion)?;
        if self.ailerons.len() > MAX_AILERONS {
            return Err(ParamError::BadLength {
                field: "ailerons".into(),
                len: self.ailerons.len(),
                allowed: format!("at most {MAX_AILERONS} ailerons"),
            });
        }
        let span = self.semi_span();
        for (l, a) in self.ailerons.iter().enumerate() {
            let f = |name: &str| format!("ailerons[{l}].{name}");
            check(
                &f("y_start"),
                a.y_start,
                |v| v >= 0.0 && v < span,
                &format!("0 <= y_start < semi-span = {span} m"),
            )?;
            check(
                &f("y_end"),
                a.y_end,
                |v| v > a.y_start && v <= span * (1.0 + 1e-12),
                &format!("y_start = {} < y_end <= semi-span = {span} m", a.y_start),
            )?;
            let ea_max = self
                .segments_over(a.y_start, a.y_end)
                .map(|s| s.elastic_axis)
                .fold(0.0f64, f64::max);
            check(
                &f("hinge"),
                a.hinge,
                |v| v > ea_max && v < 1.0,
                &format!("elastic axis ({ea_max}) < hinge < 1 (chord fraction)"),
            )?;
            check(&f("i_beta"), a.i_beta, |v| v > 0.0, "i_beta > 0 kg m^2/m")?;
            crate::error::finite(&f("s_beta"), a.s_beta)?;
            check(&f("k_beta"), a.k_beta, |v| v >= 0.0, "k_beta >= 0 N m/rad")?;
            check(
                &f("d_beta"),
                a.d_beta,
                |v| v >= 0.0,
                "d_beta >= 0 N m s/rad",
            )?;
            // Span-wise overlap with an earlier aileron: one rigid surface per station.
            if let Some((k, b)) = self.ailerons[..l]
                .iter()
                .enumerate()
                .find(|(_, b)| a.y_start < b.y_end && b.y_start < a.y_end)
            {
                return Err(ParamError::OutOfRange {
                    field: f("y_start"),
                    value: a.y_start,
                    allowed: format!(
                        "an aileron clear of ailerons[{k}] ({} to {} m): ailerons must not overlap span-wise (y_start >= {} or y_end <= {})",
                        b.y_start, b.y_end, b.y_end, b.y_start
                    ),
                });
            }
        }
        Ok(())
    }

    /// The segments that overlap `[y0, y1]`.
    fn segments_over(&self, y0: f64, y1: f64) -> impl Iterator<Item = &WingSegment> {
        let mut start = 0.0;
        self.segments.iter().filter(move |s| {
            let (a, b) = (start, start + s.length);
            start = b;
            b > y0 && a < y1
        })
    }
}

/// Largest number of bending (or torsion) modes: beyond it the beam modes' hyperbolic terms
/// lose accuracy and the quadrature cost grows without use for strip theory.
pub const MAX_MODES: usize = 60;

/// Largest number of ailerons of one wing (each one coordinate; far beyond real wings).
pub const MAX_AILERONS: usize = 32;

/// A piece of span with uniform properties and a fixed aileron presence, and its spatial
/// integrals.
#[derive(Debug, Clone)]
struct Piece {
    /// Semi-chord \[m\].
    b: f64,
    /// Section aerodynamics (Eq. 31) of the piece; 3-DOF on the aileron.
    aero: AeroMatrices,
    /// Section mass matrix (Eq. 25), 2 × 2 or 3 × 3.
    mass: Mat<f64>,
    /// `G[r][s] = ∫ N_rᵀ N_s dy` over the piece (n × n), `r, s ∈ {h, α, β}`.
    G: Vec<Vec<Mat<f64>>>,
}

/// A validated strip-theory wing: generalized `M`, `D`, `K` and `Q(ik)`.
#[derive(Debug, Clone)]
pub struct Wing {
    params: WingParams,
    b_ref: f64,
    M: Mat<f64>,
    D: Mat<f64>,
    K: Mat<f64>,
    pieces: Vec<Piece>,
}

impl Wing {
    /// Validates `params` and assembles `M`, `D`, `K` and the spatial integrals of the GAFs.
    pub fn new(params: WingParams) -> Result<Self, ParamError> {
        params.validate()?;
        let length = params.semi_span();
        let nb = params.n_bending;
        let nt = params.n_torsion;
        let n = nb + nt + params.ailerons.len();
        let shapes = Cantilever {
            bending: (1..=nb).map(|i| BendingMode::new(i, length)).collect(),
            n_t: nt,
            length,
            n,
        };
        // A panel per half-wave of the highest mode, and at least 4 per piece.
        let panels_per_length = (2 * nb.max(nt) + 4) as f64 / length;
        Ok(Self::assemble(params, &shapes, panels_per_length))
    }

    /// The validated parameters.
    pub fn params(&self) -> &WingParams {
        &self.params
    }

    /// Number of generalized coordinates `n_b + n_t (+ 1)`.
    pub fn n(&self) -> usize {
        self.M.nrows()
    }

    /// Reference semi-chord `b_ref` (the root's) \[m\]: `k = ω b_ref / V`.
    pub fn b_ref(&self) -> f64 {
        self.b_ref
    }

    /// Generalized mass `M = ∫ Nᵀ M_s N dy` (Eq. 25 per station).
    pub fn mass(&self) -> &Mat<f64> {
        &self.M
    }

    /// Generalized stiffness `K = ∫ (EI φ'' φ''ᵀ + GJ ψ' ψ'ᵀ) dy + k_β`.
    pub fn stiffness(&self) -> &Mat<f64> {
        &self.K
    }

    /// Generalized damping (the aileron's hinge damping; the wing's structure is undamped).
    pub fn damping(&self) -> &Mat<f64> {
        &self.D
    }

    /// Index of the first aileron's coordinate, if any (the one-aileron wing's hinge).
    pub fn hinge_index(&self) -> Option<usize> {
        self.hinge_indices().first().copied()
    }

    /// Indices of the aileron coordinates, in the order of `WingParams::ailerons` (the last
    /// `n_a` coordinates).
    pub fn hinge_indices(&self) -> Vec<usize> {
        let na = self.params.ailerons.len();
        (self.n() - na..self.n()).collect()
    }

    /// Names of the aileron coordinates: `aileron` for a single aileron, `aileron_1 …
    /// aileron_{n_a}` (in the order of `WingParams::ailerons`) for several.
    pub fn aileron_names(ailerons: usize) -> Vec<String> {
        match ailerons {
            1 => vec!["aileron".to_string()],
            n => (1..=n).map(|l| format!("aileron_{l}")).collect(),
        }
    }

    /// Coordinate names: `bending_1 …`, `torsion_1 …`, then [`Wing::aileron_names`].
    pub fn coordinate_names(&self) -> Vec<String> {
        let p = &self.params;
        (1..=p.n_bending)
            .map(|i| format!("bending_{i}"))
            .chain((1..=p.n_torsion).map(|j| format!("torsion_{j}")))
            .chain(Self::aileron_names(p.ailerons.len()))
            .collect()
    }

    /// Units of the coordinates: `m` (tip deflection of a bending mode), `rad` (tip twist of
    /// a torsion mode, aileron rotation).
    pub fn coordinate_units(&self) -> Vec<&'static str> {
        let p = &self.params;
        std::iter::repeat_n("m", p.n_bending)
            .chain(std::iter::repeat_n("rad", p.n_torsion))
            .chain(std::iter::repeat_n("rad", p.ailerons.len()))
            .collect()
    }

    /// Strip-theory generalized aerodynamic forces at reduced frequency `k = ω b_ref / V`:
    /// `Q(ik) = Σ_pieces Σ_{r,s} Q_a[r,s](i k b/b_ref) G_rs` with `Q_a` of Eq. 6 (Eq. 31's
    /// matrices with the Hadamard product by `p = [1 b b]`), so that the generalized
    /// aerodynamic force is `q Q(ik) q_gen`.
    pub fn gaf(&self, k: f64) -> Mat<Complex64> {
        let n = self.n();
        let mut q = Mat::<Complex64>::zeros(n, n);
        for p in &self.pieces {
            let qa = p.aero.qa(k * p.b / self.b_ref);
            let nd = p.mass.nrows();
            for r in 0..nd {
                for s in 0..nd {
                    let c = qa[(r, s)];
                    let g = &p.G[r][s];
                    for i in 0..n {
                        for j in 0..n {
                            let gij = g[(i, j)];
                            if gij != 0.0 {
                                q[(i, j)] += c * gij;
                            }
                        }
                    }
                }
            }
        }
        q
    }

    /// `Q(ik)` on the grid of `settings` and its Roger fit (Eq. 7) with the settings' lags.
    pub fn roger(&self, settings: &RfaSettings) -> Result<RogerRfa, ParamError> {
        settings.validate()?;
        let ks = settings.grid();
        let targets: Vec<Mat<Complex64>> = ks.iter().map(|&k| self.gaf(k)).collect();
        Ok(RogerRfa::fit_samples(&ks, &targets, &settings.lags))
    }

    /// Static divergence speed [m/s] at density `rho`: the lowest `V` with `K − q Q(0)`
    /// singular (`Q(0)` exact, `C(0) = 1`), from the eigenvalues `μ = 1/q` of `K⁻¹ Q(0)`;
    /// `None` when no real positive `μ` exists.
    pub fn divergence_speed(&self, rho: f64) -> Option<f64> {
        use faer::linalg::solvers::Solve;
        let n = self.n();
        let q0 = self.gaf(0.0);
        let q0r = Mat::from_fn(n, n, |i, j| q0[(i, j)].re);
        let a = self.K.partial_piv_lu().solve(&q0r);
        let ev = a.eigenvalues().ok()?;
        let mu = ev
            .iter()
            .filter(|z| z.re > 0.0 && z.im.abs() <= 1e-9 * z.norm())
            .map(|z| z.re)
            .fold(0.0f64, f64::max);
        (mu > 0.0).then(|| (2.0 / (rho * mu)).sqrt())
    }

    /// The wing as a modal model ([`crate::modal::ModalModel`]): its `M`, `D`, `K`, names,
    /// units (bending tip deflections in m, torsion tip twists and the ailerons in rad),
    /// `b_ref`, `Q(ik)` at the reduced frequencies `k` (ascending, from 0), and each aileron
    /// as a coordinate hinge.
    pub fn modal_model(&self, k: &[f64]) -> crate::modal::ModalModel {
        self.modal_model_with(k, k.iter().map(|&kk| self.gaf(kk)).collect())
    }

    /// [`Wing::modal_model`] with the GAF table `gaf` at `k` (strip theory's or the doublet
    /// lattice's).
    pub fn modal_model_with(
        &self,
        k: &[f64],
        gaf: Vec<Mat<Complex64>>,
    ) -> crate::modal::ModalModel {
        use crate::modal::{CoordinateUnit, Hinge, HingeKind, ModalModel};
        let units = self
            .coordinate_units()
            .into_iter()
            .map(|u| {
                if u == "m" {
                    CoordinateUnit::Metre
                } else {
                    CoordinateUnit::Rad
                }
            })
            .collect();
        let names = self.coordinate_names();
        let hinges = self
            .hinge_indices()
            .into_iter()
            .map(|j| Hinge {
                name: names[j].clone(),
                kind: HingeKind::Coordinate(j),
            })
            .collect();
        ModalModel {
            names,
            units,
            mass: self.M.clone(),
            damping: self.D.clone(),
            stiffness: self.K.clone(),
            b_ref: self.b_ref,
            k: k.to_vec(),
            gaf,
            hinges,
        }
    }

    /// The displacement of one point of the wing per unit of each generalized coordinate: at
    /// span station `y` (from the root, m) and chord position `chord_fraction` (from the
    /// leading edge, the segments' `elastic_axis` convention), the point moves down by
    /// `z = Σ wᵢ zᵢ` with `z = h(y) + (x − x_ea) α(y) + (x − x_h) β_l` (`x` along the chord in
    /// metres; the last term on aileron `l`'s span and aft of its hinge): the typical
    /// section's kinematics (Eq. 4's inertia terms are `∫ z̈ ∂z/∂u dm` of this `z`) with the
    /// assumed modes `h = Σ φᵢ wᵢ`, `α = Σ ψⱼ θⱼ` of the module documentation. A point on a
    /// segment or aileron edge takes the inboard segment (the modes are continuous there; the
    /// chord and the aileron term may not be).
    ///
    /// # Errors
    /// `y` outside `[0, semi-span]`, `chord_fraction` outside `[0, 1]`.
    pub fn point_displacement(&self, y: f64, chord_fraction: f64) -> Result<Vec<f64>, ParamError> {
        let length = self.params.semi_span();
        check(
            "span_station_m",
            y,
            |v| (0.0..=length).contains(&v),
            &format!("0 <= y <= semi-span {length} m"),
        )?;
        check(
            "chord_fraction",
            chord_fraction,
            |v| (0.0..=1.0).contains(&v),
            "0 <= x/c <= 1 (leading edge 0, trailing edge 1)",
        )?;
        let p = &self.params;
        let nb = p.n_bending;
        let shapes = Cantilever {
            bending: (1..=nb).map(|i| BendingMode::new(i, length)).collect(),
            n_t: p.n_torsion,
            length,
            n: self.n(),
        };
        let n = self.n();
        let (mut nh, mut na, mut dh, mut da) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        modes::Shapes::eval(&shapes, y, &mut nh, &mut na, &mut dh, &mut da);
        let mut y0 = 0.0;
        let seg = p
            .segments
            .iter()
            .find(|s| {
                y0 += s.length;
                y <= y0
            })
            .unwrap_or(&p.segments[p.segments.len() - 1]);
        let x = chord_fraction * seg.chord;
        let arm = x - seg.elastic_axis * seg.chord;
        let mut z: Vec<f64> = (0..n).map(|i| nh[i] + arm * na[i]).collect();
        let hinges = self.hinge_indices();
        for (a, &j) in p.ailerons.iter().zip(&hinges) {
            if y >= a.y_start && y <= a.y_end && chord_fraction > a.hinge {
                z[j] = (chord_fraction - a.hinge) * seg.chord;
            }
        }
        Ok(z)
    }

    /// Natural frequencies of the structure [rad/s], ascending (eigenvalues of `M⁻¹ K`).
    pub fn natural_frequencies(&self) -> Vec<f64> {
        use faer::linalg::solvers::Solve;
        let a = self.M.partial_piv_lu().solve(&self.K);
        let mut w: Vec<f64> = a
            .eigenvalues()
            .map(|ev| ev.iter().map(|z| z.re.max(0.0).sqrt()).collect())
            .unwrap_or_default();
        w.sort_by(f64::total_cmp);
        w
    }
}
