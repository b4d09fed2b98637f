//! Piecewise systems: discrete regions with their own right-hand side, separated by switching
//! surfaces (thesis §3.1: intervals `A_δ, B_δ, C_δ` of freeplay; §3.1.2: the five intervals of
//! freeplay with friction, Fig. 5).
//!
//! The discrete part ([`Switching`]) says which surfaces bound a region and which region follows
//! a crossing. A sign table (region = function of the sides of all surfaces) covers freeplay;
//! hysteretic logic such as a friction stick phase implements [`Switching::transition`] itself.

use faer::linalg::matmul::matmul;
use faer::{Accum, ColMut, ColRef, Mat, MatRef, Par};

use crate::error::{check_finite, HenonError};
use crate::surface::{Side, Surface};

/// A right-hand side `ẋ = f(t, x)` of one region.
pub trait Rhs {
    /// Writes `f(t, x)` into `dxdt` (same length as `x`).
    fn eval(&self, t: f64, x: &[f64], dxdt: &mut [f64]);
}

impl<F> Rhs for F
where
    F: Fn(f64, &[f64], &mut [f64]),
{
    fn eval(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self(t, x, dxdt)
    }
}

/// The discrete part of a piecewise system: regions, switching surfaces and transitions.
///
/// Region indices are `0..n_regions()`. The integrator keeps, for every switching surface, the
/// side the state is on as discrete state (updated only when a crossing is located), so a state
/// landed on a surface is never re-classified by round-off.
pub trait Switching {
    /// Dimension `N` of the state.
    fn n_states(&self) -> usize;
    /// Number of regions.
    fn n_regions(&self) -> usize;
    /// All switching surfaces.
    fn surfaces(&self) -> &[Surface];
    /// Whether `surface` bounds `region` (crossings of inactive surfaces are ignored; e.g. the
    /// surface `u̇_l = 0` while a friction stick phase holds `u̇_l ≡ 0`).
    fn is_active(&self, region: usize, surface: usize) -> bool {
        let _ = (region, surface);
        true
    }
    /// Region of the initial state; `sides[i]` is [`Side::of`] the value of surface `i`.
    fn initial_region(&self, t: f64, x: &[f64], sides: &[Side]) -> usize;
    /// Region entered when surface `crossed` is crossed out of `region` at `(t, x)` (on the
    /// surface); `sides` already holds the new side of `crossed`.
    fn transition(&self, region: usize, crossed: usize, sides: &[Side], t: f64, x: &[f64])
        -> usize;
    /// Side of `surface` when it becomes active on entering `region` at `(t, x)`. `None` (the
    /// default) lets the integrator decide: the sign of `s`, or for `s` at round-off level the
    /// sign of `ṡ`. Override when both vanish, e.g. leaving a friction stick phase into
    /// backward slip at `u̇ = 0`, `ü = 0` (§3.1.2), where only the logic knows the side.
    fn entry_side(&self, region: usize, surface: usize, t: f64, x: &[f64]) -> Option<Side> {
        let _ = (region, surface, t, x);
        None
    }
    /// How crossings of `surface` are handled (default [`SurfaceHandling::Located`]).
    fn handling(&self, surface: usize) -> SurfaceHandling {
        let _ = surface;
        SurfaceHandling::Located
    }
}

/// How the integrator treats crossings of one switching surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SurfaceHandling {
    /// Located exactly inside the step (Hénon's technique, §3.1.1).
    #[default]
    Located,
    /// Noticed only at the step end and applied there, as a conventional integrator does
    /// (e.g. the thesis' "HF" of Fig. 8a: Hénon on the freeplay, not on the friction).
    StepEnd,
    /// Located, but at most once per step; a second crossing in the same step is applied at
    /// the step end. Keeps an ill-posed switching law (slip-only Coulomb friction at a
    /// turning point where the hinge torque is below C) to a bounded number of events, with
    /// the step-scale chattering a fixed-step integrator of Eq. 2 produces.
    OncePerStep,
}

/// A piecewise system whose regions have a general right-hand side `f_r(t, x)`; integrated by
/// [`crate::RkHenon`]. `f_r` must be defined (smoothly extended) a little beyond region `r`:
/// an RK step that crosses a surface evaluates it there before the crossing is located.
pub trait PiecewiseRhs: Switching {
    /// Writes `f_region(t, x)` into `dxdt`.
    fn rhs(&self, region: usize, t: f64, x: &[f64], dxdt: &mut [f64]);
}

/// A piecewise system whose regions are affine, `ẋ = A_r x + b_r`; integrated exactly by
/// [`crate::ExactAffine`].
pub trait PiecewiseAffine: Switching {
    /// `A_r` (`N × N`).
    fn matrix(&self, region: usize) -> MatRef<'_, f64>;
    /// `b_r` (length `N`).
    fn offset(&self, region: usize) -> &[f64];
}

/// Maps the sides of all switching surfaces to a region index.
pub type Classifier = Box<dyn Fn(&[Side]) -> usize + Send + Sync>;

/// Classifier for breakpoints `c_1 < c_2 < … < c_m` on one coordinate (surfaces listed in
/// ascending order): the region is the number of surfaces the state is above, so region `0` is
/// `x_k < c_1` and region `m` is `x_k ≥ c_m` (e.g. `A_δ, B_δ, C_δ` of §3.1 for `m = 2`).
pub fn intervals() -> Classifier {
    Box::new(|sides: &[Side]| sides.iter().filter(|s| **s == Side::Above).count())
}

/// Region by a full sign table: `table[p]` is the region for the sign pattern `p`, whose bit `i`
/// is set when the state is above surface `i` (`table.len() = 2^m`).
pub fn sign_table(table: Vec<usize>) -> Classifier {
    Box::new(move |sides: &[Side]| {
        let p =
            sides.iter().enumerate().fold(
                0usize,
                |p, (i, s)| if *s == Side::Above { p | (1 << i) } else { p },
            );
        table.get(p).copied().unwrap_or(usize::MAX)
    })
}

fn check_surfaces(surfaces: &[Surface], n: usize) -> Result<(), HenonError> {
    for s in surfaces {
        s.check_dimension("switching surface", n)?;
    }
    if surfaces.len() > 64 {
        return Err(HenonError::IndexOutOfRange {
            field: "number of switching surfaces",
            value: surfaces.len(),
            allowed: "<= 64".into(),
        });
    }
    Ok(())
}

/// A piecewise system with general right-hand sides and a sign-table classifier.
pub struct PiecewiseSystem {
    n: usize,
    regions: Vec<Box<dyn Rhs + Send + Sync>>,
    surfaces: Vec<Surface>,
    classify: Classifier,
}

impl std::fmt::Debug for PiecewiseSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PiecewiseSystem")
            .field("n", &self.n)
            .field("n_regions", &self.regions.len())
            .field("surfaces", &self.surfaces)
            .finish_non_exhaustive()
    }
}

impl PiecewiseSystem {
    /// A system of dimension `n` with one right-hand side per region, the switching surfaces,
    /// and the classifier from their sides to a region (see [`intervals`], [`sign_table`]).
    pub fn new(
        n: usize,
        regions: Vec<Box<dyn Rhs + Send + Sync>>,
        surfaces: Vec<Surface>,
        classify: Classifier,
    ) -> Result<Self, HenonError> {
        if n == 0 {
            return Err(HenonError::IndexOutOfRange {
                field: "n (state dimension)",
                value: 0,
                allowed: ">= 1".into(),
            });
        }
        if regions.is_empty() {
            return Err(HenonError::IndexOutOfRange {
                field: "number of regions",
                value: 0,
                allowed: ">= 1".into(),
            });
        }
        check_surfaces(&surfaces, n)?;
        Ok(Self {
            n,
            regions,
            surfaces,
            classify,
        })
    }
}

impl Switching for PiecewiseSystem {
    fn n_states(&self) -> usize {
        self.n
    }
    fn n_regions(&self) -> usize {
        self.regions.len()
    }
    fn surfaces(&self) -> &[Surface] {
        &self.surfaces
    }
    fn initial_region(&self, _t: f64, _x: &[f64], sides: &[Side]) -> usize {
        (self.classify)(sides)
    }
    fn transition(
        &self,
        _region: usize,
        _crossed: usize,
        sides: &[Side],
        _t: f64,
        _x: &[f64],
    ) -> usize {
        (self.classify)(sides)
    }
}

impl PiecewiseRhs for PiecewiseSystem {
    fn rhs(&self, region: usize, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.regions[region].eval(t, x, dxdt)
    }
}

/// A piecewise-affine system `ẋ = A_r x + b_r` with a sign-table classifier. Usable both by the
/// RK + Hénon integrator ([`PiecewiseRhs`]) and by the exact propagator ([`PiecewiseAffine`]).
pub struct AffineSystem {
    n: usize,
    a: Vec<Mat<f64>>,
    b: Vec<Vec<f64>>,
    surfaces: Vec<Surface>,
    classify: Classifier,
}

impl std::fmt::Debug for AffineSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AffineSystem")
            .field("n", &self.n)
            .field("n_regions", &self.a.len())
            .field("surfaces", &self.surfaces)
            .finish_non_exhaustive()
    }
}

impl AffineSystem {
    /// Regions given as `(A_r, b_r)` pairs; all `A_r` square of the same size `N`, `b_r` of
    /// length `N`, all entries finite. `A_r` may be singular.
    pub fn new(
        regions: Vec<(Mat<f64>, Vec<f64>)>,
        surfaces: Vec<Surface>,
        classify: Classifier,
    ) -> Result<Self, HenonError> {
        let Some(first) = regions.first() else {
            return Err(HenonError::IndexOutOfRange {
                field: "number of regions",
                value: 0,
                allowed: ">= 1".into(),
            });
        };
        let n = first.0.nrows();
        if n == 0 {
            return Err(HenonError::IndexOutOfRange {
                field: "n (state dimension)",
                value: 0,
                allowed: ">= 1".into(),
            });
        }
        let mut a = Vec::with_capacity(regions.len());
        let mut b = Vec::with_capacity(regions.len());
        for (ar, br) in regions {
            if ar.nrows() != n || ar.ncols() != n {
                return Err(HenonError::DimensionMismatch {
                    field: "A_r (rows and columns)",
                    expected: n,
                    found: if ar.nrows() != n {
                        ar.nrows()
                    } else {
                        ar.ncols()
                    },
                });
            }
            check_matrix_finite("A_r", ar.as_ref())?;
            crate::error::check_len("b_r", &br, n)?;
            check_finite("b_r", &br)?;
            a.push(ar);
            b.push(br);
        }
        check_surfaces(&surfaces, n)?;
        Ok(Self {
            n,
            a,
            b,
            surfaces,
            classify,
        })
    }
}

pub(crate) fn check_matrix_finite(
    field: &'static str,
    a: MatRef<'_, f64>,
) -> Result<(), HenonError> {
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let v = a[(i, j)];
            if !v.is_finite() {
                return Err(HenonError::NonFinite {
                    field,
                    index: i + j * a.nrows(),
                    value: v,
                });
            }
        }
    }
    Ok(())
}

impl Switching for AffineSystem {
    fn n_states(&self) -> usize {
        self.n
    }
    fn n_regions(&self) -> usize {
        self.a.len()
    }
    fn surfaces(&self) -> &[Surface] {
        &self.surfaces
    }
    fn initial_region(&self, _t: f64, _x: &[f64], sides: &[Side]) -> usize {
        (self.classify)(sides)
    }
    fn transition(
        &self,
        _region: usize,
        _crossed: usize,
        sides: &[Side],
        _t: f64,
        _x: &[f64],
    ) -> usize {
        (self.classify)(sides)
    }
}

impl PiecewiseRhs for AffineSystem {
    fn rhs(&self, region: usize, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        dxdt.copy_from_slice(&self.b[region]);
        matmul(
            ColMut::from_slice_mut(dxdt),
            Accum::Add,
            self.a[region].as_ref(),
            ColRef::from_slice(x),
            1.0,
            Par::Seq,
        );
    }
}

impl PiecewiseAffine for AffineSystem {
    fn matrix(&self, region: usize) -> MatRef<'_, f64> {
        self.a[region].as_ref()
    }
    fn offset(&self, region: usize) -> &[f64] {
        &self.b[region]
    }
}
