//! The strip wing's generalised aerodynamic forces by the doublet-lattice method (beyond the
//! thesis; docs/theory/strip-wing.md, "Doublet-lattice aerodynamics", and docs/theory/dlm.md).
//!
//! The wing's assumed modes are known at every point of the planform, so no spline is needed:
//! the box lattice of the planform (crate `dlm`) gets, at each box's force and collocation
//! points, the displacement `h(x, y)` (positive down, the thesis' Eq. 3) and its streamwise
//! slope `∂h/∂x` of every generalized coordinate,
//!
//! - bending `wᵢ`: `h = φᵢ(y)`, `∂h/∂x = 0`;
//! - torsion `θⱼ`: `h = x ψⱼ(y)`, `∂h/∂x = ψⱼ(y)` (nose up about the elastic axis, which is
//!   the line `x = 0`: each segment's leading edge lies at `x = −x_ea c`);
//! - aileron `β_l`: the unit rotation about its hinge line of the boxes behind it
//!   ([`dlm::control_modes`]: `h = x − x_hinge`, `∂h/∂x = 1`), the control-surface box set of
//!   the aileron's span;
//!
//! and `Q(ik) = Φ_kᵀ S Q_jj D(ik) Φ_j` ([`dlm::generalized_forces`]) in the convention of the
//! strip wing's [`Wing::gaf`]: generalized force `q Q(ik) q_gen`, `k = ω b_ref/V` with
//! `c_ref = 2 b_ref` the root chord. The lattice is a half model with a symmetric image in
//! the root plane `y = 0` (the wall a cantilever is clamped to), as the 3-D Goland results
//! are computed.
//!
//! Box edges: every hinge line is a chordwise box edge and every segment end and aileron edge
//! a spanwise one (the `chordwise` × `spanwise` boxes are shared among those pieces in
//! proportion to their lengths, at least one each), so a control surface is an exact box set
//! and the modes' kinks fall on box edges.

use faer::Mat;
use num_complex::Complex64;

use crate::error::{check, ParamError};
use crate::modal::ModalModel;

use super::modes::{BendingMode, Cantilever, Shapes};
use super::Wing;

/// The doublet-lattice settings of a wing: Mach number, box counts and the reduced
/// frequencies of the GAF table.
#[derive(Debug, Clone, PartialEq)]
pub struct DlmSettings {
    /// Mach number, `0 ≤ M < 1` (one Mach number for the whole table: a flutter search over
    /// speed at fixed M, NASTRAN's non-matched-point practice).
    pub mach: f64,
    /// Chordwise boxes, `≥ 1` (at least one ahead of and one behind every hinge line).
    pub chordwise: usize,
    /// Spanwise strips over the semi-span, `≥ 1` (at least one per piece between segment ends
    /// and aileron edges).
    pub spanwise: usize,
    /// Reduced frequencies `k = ω b_ref/V` of the table, `≥ 0`, strictly increasing.
    pub k_values: Vec<f64>,
}

/// Largest box count per direction (a 1000 × 1000 lattice would need 10⁶ boxes: far beyond
/// what a dense AIC can hold).
pub const MAX_BOXES: usize = 400;

impl DlmSettings {
    /// Checks every field; names `mach`, `boxes.chordwise`, `boxes.spanwise`, `k_values[i]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        check(
            "mach",
            self.mach,
            |m| (0.0..1.0).contains(&m),
            "0 <= mach < 1 (subsonic doublet lattice)",
        )?;
        for (name, n) in [
            ("boxes.chordwise", self.chordwise),
            ("boxes.spanwise", self.spanwise),
        ] {
            if !(1..=MAX_BOXES).contains(&n) {
                return Err(ParamError::OutOfRange {
                    field: name.into(),
                    value: n as f64,
                    allowed: format!("1 <= {name} <= {MAX_BOXES}"),
                });
            }
        }
        if self.k_values.is_empty() {
            return Err(ParamError::BadLength {
                field: "k_values".into(),
                len: 0,
                allowed: "at least one reduced frequency for the doublet lattice".into(),
            });
        }
        for (i, &k) in self.k_values.iter().enumerate() {
            let field = format!("k_values[{i}]");
            check(&field, k, |k| k >= 0.0, "k >= 0")?;
            // Both finite here (checked in order).
            if i > 0 && k <= self.k_values[i - 1] {
                return Err(ParamError::OutOfRange {
                    field,
                    value: k,
                    allowed: format!(
                        "k > k_values[{}] = {} (strictly increasing)",
                        i - 1,
                        self.k_values[i - 1]
                    ),
                });
            }
        }
        Ok(())
    }
}

/// A wing's box lattice and its mode shapes at the boxes.
#[derive(Debug, Clone)]
pub struct WingLattice {
    /// The boxes (half model, symmetric image in `y = 0`) and the ailerons' control surfaces.
    pub mesh: dlm::Mesh,
    /// `h` and `∂h/∂x` of every generalized coordinate at the boxes (columns in the wing's
    /// coordinate order).
    pub modes: dlm::Modes,
    /// Chordwise box edges as chord fractions (the same on every strip).
    pub chord_fractions: Vec<f64>,
    /// Spanwise strip edges \[m from the root\].
    pub span_stations: Vec<f64>,
}

impl WingLattice {
    /// Number of boxes (of the half model).
    pub fn len(&self) -> usize {
        self.mesh.len()
    }

    /// Whether the lattice has no box (never for a lattice built by [`Wing::lattice`]).
    pub fn is_empty(&self) -> bool {
        self.mesh.is_empty()
    }

    /// Box aspect ratios (span width over streamwise chord).
    pub fn aspect_ratios(&self) -> Vec<f64> {
        self.mesh.aspect_ratios()
    }

    /// The longest streamwise box chord \[m\].
    pub fn max_box_chord(&self) -> f64 {
        self.mesh.panels.iter().map(|p| p.chord).fold(0.0, f64::max)
    }
}

/// `n` boxes shared among the intervals of `edges` (increasing) in proportion to their
/// lengths, at least one each (largest remainders), as the box edges of every interval.
/// `None` when `n` is smaller than the number of intervals.
fn share(edges: &[f64], n: usize) -> Option<Vec<f64>> {
    let parts = edges.len() - 1;
    if n < parts {
        return None;
    }
    let total = edges[parts] - edges[0];
    let ideal: Vec<f64> = edges
        .windows(2)
        .map(|w| (w[1] - w[0]) / total * n as f64)
        .collect();
    let mut count: Vec<usize> = ideal.iter().map(|&x| (x.floor() as usize).max(1)).collect();
    // Adjust to n: add to the largest remainders, take from the largest counts.
    while count.iter().sum::<usize>() < n {
        let i = (0..parts)
            .max_by(|&a, &b| (ideal[a] - count[a] as f64).total_cmp(&(ideal[b] - count[b] as f64)))
            .expect("intervals");
        count[i] += 1;
    }
    while count.iter().sum::<usize>() > n {
        let i = (0..parts)
            .filter(|&i| count[i] > 1)
            .max_by(|&a, &b| (count[a] as f64 - ideal[a]).total_cmp(&(count[b] as f64 - ideal[b])))
            .expect("n >= intervals");
        count[i] -= 1;
    }
    let mut out = vec![edges[0]];
    for (w, &c) in edges.windows(2).zip(&count) {
        for s in 1..=c {
            out.push(if s == c {
                w[1]
            } else {
                w[0] + (w[1] - w[0]) * s as f64 / c as f64
            });
        }
    }
    Some(out)
}

/// Sorted, de-duplicated breakpoints (relative tolerance 1e-12 of the last).
fn breakpoints(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    let scale = v.last().copied().unwrap_or(1.0).abs().max(1e-300);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * scale);
    v
}

fn dlm_problem(e: dlm::DlmError) -> ParamError {
    match e {
        dlm::DlmError::OutOfRange {
            field,
            value,
            allowed,
        } => ParamError::OutOfRange {
            field,
            value,
            allowed: allowed.into(),
        },
        dlm::DlmError::NotFinite { field } => ParamError::NotFinite {
            field,
            value: f64::NAN,
        },
        other => ParamError::OutOfRange {
            field: "boxes".into(),
            value: f64::NAN,
            allowed: format!("a lattice the doublet-lattice method can solve ({other})"),
        },
    }
}

impl Wing {
    fn shapes(&self) -> Cantilever {
        let p = &self.params;
        let length = p.semi_span();
        Cantilever {
            bending: (1..=p.n_bending)
                .map(|i| BendingMode::new(i, length))
                .collect(),
            n_t: p.n_torsion,
            length,
            n: self.n(),
        }
    }

    /// The wing's box lattice with `chordwise` × `spanwise` boxes (see the module
    /// documentation for the edges) and its modes at the boxes.
    pub fn lattice(&self, chordwise: usize, spanwise: usize) -> Result<WingLattice, ParamError> {
        let p = &self.params;
        let span = p.semi_span();
        let hinges = breakpoints(
            [0.0, 1.0]
                .into_iter()
                .chain(p.ailerons.iter().map(|a| a.hinge))
                .collect(),
        );
        let chord_fractions = share(&hinges, chordwise).ok_or_else(|| ParamError::OutOfRange {
            field: "boxes.chordwise".into(),
            value: chordwise as f64,
            allowed: format!(
                "boxes.chordwise >= {} (a box edge on every hinge line: at least one box ahead of and behind each)",
                hinges.len() - 1
            ),
        })?;
        let mut cuts = vec![0.0];
        let mut y = 0.0;
        for s in &p.segments {
            y += s.length;
            cuts.push(y);
        }
        for a in &p.ailerons {
            cuts.push(a.y_start);
            cuts.push(a.y_end.min(span));
        }
        let cuts = breakpoints(cuts);
        let span_stations = share(&cuts, spanwise).ok_or_else(|| ParamError::OutOfRange {
            field: "boxes.spanwise".into(),
            value: spanwise as f64,
            allowed: format!(
                "boxes.spanwise >= {} (a strip edge on every segment end and aileron edge)",
                cuts.len() - 1
            ),
        })?;
        // One surface per piece between breakpoints: uniform chord, elastic axis and aileron.
        let mut surfaces = Vec::new();
        let mut controls = Vec::new();
        // Per aileron, its control surfaces (one per piece it covers).
        let mut aileron_sets: Vec<Vec<usize>> = vec![Vec::new(); p.ailerons.len()];
        for w in cuts.windows(2) {
            let (y0, y1) = (w[0], w[1]);
            let ym = 0.5 * (y0 + y1);
            let seg = p.segments[self.segment_at(ym)];
            let strips: Vec<f64> = span_stations
                .iter()
                .copied()
                .filter(|&s| s >= y0 - 1e-12 * span && s <= y1 + 1e-12 * span)
                .map(|s| ((s - y0) / (y1 - y0)).clamp(0.0, 1.0))
                .collect();
            let mut strips = breakpoints(strips);
            strips[0] = 0.0;
            *strips.last_mut().expect("two stations") = 1.0;
            let x_le = -seg.elastic_axis * seg.chord;
            let si = surfaces.len();
            surfaces.push(dlm::Surface {
                name: format!("wing {y0:.4}-{y1:.4} m"),
                root_leading_edge: [x_le, y0, 0.0],
                root_chord: seg.chord,
                tip_leading_edge: [x_le, y1, 0.0],
                tip_chord: seg.chord,
                chordwise: dlm::Division::Fractions(chord_fractions.clone()),
                spanwise: dlm::Division::Fractions(strips),
            });
            if let Some(l) = p
                .ailerons
                .iter()
                .position(|a| ym > a.y_start && ym < a.y_end)
            {
                aileron_sets[l].push(controls.len());
                controls.push(dlm::ControlSurface {
                    name: Wing::aileron_names(p.ailerons.len())[l].clone(),
                    surface: si,
                    span_start: 0.0,
                    span_end: 1.0,
                    hinge_inner: p.ailerons[l].hinge,
                    hinge_outer: p.ailerons[l].hinge,
                });
            }
        }
        let mesh =
            dlm::Mesh::new(&surfaces, &controls, dlm::Symmetry::Symmetric).map_err(dlm_problem)?;
        // Bending and torsion at every point; the ailerons' columns from their box sets.
        let shapes = self.shapes();
        let n = self.n();
        let first_hinge = n - p.ailerons.len();
        let eval = |point: dlm::Point| {
            let (mut n_h, mut n_a, mut d_h, mut d_a) =
                (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            shapes.eval(point[1], &mut n_h, &mut n_a, &mut d_h, &mut d_a);
            // h = φ w + x ψ θ (positive down, α nose up about x = 0), ∂h/∂x = ψ θ.
            let h: Vec<f64> = (0..n).map(|j| n_h[j] + point[0] * n_a[j]).collect();
            (h, n_a)
        };
        let boxes = mesh.len();
        let mut modes = dlm::Modes {
            force_displacement: Mat::zeros(boxes, n),
            displacement: Mat::zeros(boxes, n),
            slope: Mat::zeros(boxes, n),
        };
        for (b, panel) in mesh.panels.iter().enumerate() {
            let (hf, _) = eval(panel.force_point);
            let (hc, sc) = eval(panel.collocation);
            for j in 0..first_hinge {
                modes.force_displacement[(b, j)] = hf[j];
                modes.displacement[(b, j)] = hc[j];
                modes.slope[(b, j)] = sc[j];
            }
        }
        let control = dlm::control_modes(&mesh);
        for (l, sets) in aileron_sets.iter().enumerate() {
            for &c in sets {
                for b in 0..boxes {
                    let j = first_hinge + l;
                    modes.force_displacement[(b, j)] += control.force_displacement[(b, c)];
                    modes.displacement[(b, j)] += control.displacement[(b, c)];
                    modes.slope[(b, j)] += control.slope[(b, c)];
                }
            }
        }
        Ok(WingLattice {
            mesh,
            modes,
            chord_fractions,
            span_stations,
        })
    }

    /// Index of the segment at span station `y`.
    fn segment_at(&self, y: f64) -> usize {
        let mut acc = 0.0;
        for (i, s) in self.params.segments.iter().enumerate() {
            acc += s.length;
            if y < acc {
                return i;
            }
        }
        self.params.segments.len() - 1
    }

    /// Doublet-lattice generalized aerodynamic forces at reduced frequency `k = ω b_ref/V`
    /// and Mach number `mach` on `lattice` (NASTRAN's method: vortex lattice for the steady
    /// part, quartic numerator; [`dlm::Method::QUARTIC`]), in the convention of
    /// [`Wing::gaf`].
    pub fn dlm_gaf(
        &self,
        lattice: &WingLattice,
        mach: f64,
        k: f64,
    ) -> Result<Mat<Complex64>, ParamError> {
        let condition = dlm::Condition {
            mach,
            reduced_frequency: k,
            reference_chord: 2.0 * self.b_ref,
        };
        dlm::generalized_forces(
            &lattice.mesh,
            &lattice.modes,
            &condition,
            dlm::Method::QUARTIC,
        )
        .map_err(dlm_problem)
    }

    /// The wing as a modal model ([`Wing::modal_model`]) whose GAF table is the doublet
    /// lattice's at `settings.k_values`, and the lattice it was computed on.
    pub fn dlm_modal_model(
        &self,
        settings: &DlmSettings,
    ) -> Result<(ModalModel, WingLattice), ParamError> {
        settings.validate()?;
        let lattice = self.lattice(settings.chordwise, settings.spanwise)?;
        let gaf = settings
            .k_values
            .iter()
            .map(|&k| self.dlm_gaf(&lattice, settings.mach, k))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((self.modal_model_with(&settings.k_values, gaf), lattice))
    }
}

impl Wing {
    /// `Δc_p` at every box of `lattice` due to a unit amplitude of generalized coordinate
    /// `coordinate` oscillating at reduced frequency `k = ω b_ref/V`: the normalwash
    /// `w/V = D(ik) Φ_j` of that column (`dlm::downwash`) through the lattice's AIC
    /// (`dlm::pressure`, the method of [`Wing::dlm_gaf`]). Per unit coordinate: 1/m for a
    /// bending coordinate, 1/rad for torsion and the ailerons.
    pub fn dlm_pressure(
        &self,
        lattice: &WingLattice,
        mach: f64,
        k: f64,
        coordinate: usize,
    ) -> Result<Vec<Complex64>, ParamError> {
        if coordinate >= self.n() {
            return Err(ParamError::OutOfRange {
                field: "coordinate".into(),
                value: coordinate as f64,
                allowed: format!("0 <= coordinate < {}", self.n()),
            });
        }
        check("k", k, |k| k >= 0.0, "k >= 0")?;
        let condition = dlm::Condition {
            mach,
            reduced_frequency: k,
            reference_chord: 2.0 * self.b_ref,
        };
        let w = dlm::downwash(&lattice.modes, k, 2.0 * self.b_ref);
        let column: Vec<Complex64> = (0..lattice.len()).map(|b| w[(b, coordinate)]).collect();
        dlm::pressure(&lattice.mesh, &condition, dlm::Method::QUARTIC, &column).map_err(dlm_problem)
    }
}
