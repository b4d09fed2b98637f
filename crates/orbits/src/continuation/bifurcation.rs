//! Detection and location of what happens between two continuation points: grazing (the
//! switching sequence changed), folds, multipliers crossing the unit circle (period doubling,
//! Neimark–Sacker, branch points, symmetry-breaking pitchforks), located by bisection or
//! Illinois regula falsi on the arclength. Separate from the step control because each test
//! is a pure function of two points and their orbits.

use num_complex::Complex64;

use super::{family_err, mat_vec, Bifurcation, BifurcationKind, Ctx, Family, Solved};
use crate::error::OrbitError;
use crate::flow::{dot, FlowMap};
use crate::shooting::Orbit;

impl<F: Family> Ctx<'_, F> {
    /// Bisection in `σ ∈ (0, ds)` for the change of `same` (true at `prev`, false at `next`):
    /// the last point where it holds and the first where it does not.
    fn bisect(
        &self,
        prev: &Solved,
        next: &Solved,
        ds: f64,
        same: &dyn Fn(&Solved) -> bool,
    ) -> (Solved, Solved) {
        self.bisect_within(prev, (0.0, prev.clone()), (ds, next.clone()), same)
    }

    /// [`Self::bisect`] accelerated by a continuous test function `g` whose sign agrees with
    /// `same` (the sign at `prev` while `same` holds): Illinois regula falsi on `g(σ)` with
    /// the bracket of `same` kept, and a bisection step whenever two probes in a row shrank
    /// the bracket by less than half. It ends on the same bracket width as the bisection
    /// (`locate_tol`) in typically 8–12 corrector solves instead of 30.
    fn locate(
        &self,
        prev: &Solved,
        next: &Solved,
        ds: f64,
        same: &dyn Fn(&Solved) -> bool,
        g: &dyn Fn(&Solved) -> f64,
    ) -> (Solved, Solved) {
        let (mut g_lo, mut g_hi) = (g(prev), g(next));
        if !(g_lo.is_finite() && g_hi.is_finite()) || g_lo == 0.0 || (g_lo > 0.0) == (g_hi > 0.0) {
            return self.bisect(prev, next, ds, same);
        }
        let positive_lo = g_lo > 0.0;
        let (mut lo, mut hi) = (0.0, ds);
        let (mut p_lo, mut p_hi) = (prev.clone(), next.clone());
        // −1: the last probe replaced `lo`, +1: `hi`.
        let mut last_side = 0i8;
        let mut width_two_ago = f64::INFINITY;
        let mut width_one_ago = hi - lo;
        for _ in 0..80 {
            let width = hi - lo;
            if width < self.s.locate_tol || self.monitor.cancelled() {
                break;
            }
            let secant = lo + width * g_lo / (g_lo - g_hi);
            let slow = width > 0.5 * width_two_ago;
            let mid = if slow || !(secant > lo && secant < hi) {
                0.5 * (lo + hi)
            } else {
                // Not closer to an end than 1e-3 of the bracket: a probe that lands on the
                // bracket end's own solution learns nothing.
                secant.clamp(lo + 1e-3 * width, hi - 1e-3 * width)
            };
            width_two_ago = width_one_ago;
            width_one_ago = width;
            match self.at(prev, mid) {
                Ok(s) => {
                    let gs = g(&s);
                    let in_lo = same(&s);
                    // A test value whose sign disagrees with the predicate (several changes
                    // inside the bracket) carries no secant information: bisect from here.
                    let consistent = gs.is_finite() && ((gs > 0.0) == positive_lo) == in_lo;
                    if in_lo {
                        lo = mid;
                        p_lo = s;
                        g_lo = if consistent { gs } else { 0.5 * g_lo };
                        if last_side == -1 {
                            g_hi *= 0.5;
                        }
                        last_side = -1;
                    } else {
                        hi = mid;
                        p_hi = s;
                        g_hi = if consistent { gs } else { 0.5 * g_hi };
                        if last_side == 1 {
                            g_lo *= 0.5;
                        }
                        last_side = 1;
                    }
                    if !consistent {
                        return self.bisect_within(prev, (lo, p_lo), (hi, p_hi), same);
                    }
                }
                Err(_) => break,
            }
        }
        (p_lo, p_hi)
    }

    /// The bisection of [`Self::bisect`] on a bracket `(σ_lo, σ_hi)` already narrowed.
    fn bisect_within(
        &self,
        prev: &Solved,
        (mut lo, mut p_lo): (f64, Solved),
        (mut hi, mut p_hi): (f64, Solved),
        same: &dyn Fn(&Solved) -> bool,
    ) -> (Solved, Solved) {
        for _ in 0..80 {
            if hi - lo < self.s.locate_tol || self.monitor.cancelled() {
                break;
            }
            let mid = 0.5 * (lo + hi);
            match self.at(prev, mid) {
                Ok(s) if same(&s) => {
                    lo = mid;
                    p_lo = s;
                }
                Ok(s) => {
                    hi = mid;
                    p_hi = s;
                }
                Err(_) => break,
            }
        }
        (p_lo, p_hi)
    }

    /// Detects and locates what happened between `prev` and `next` (`ds`: the step, `None`
    /// for a landing on the parameter bound, which is not bisected). `Some((at, why))` when
    /// the branch ends there, at the point `at`: a grazing into one region.
    pub(super) fn check_step(
        &self,
        prev: &Solved,
        next: &Solved,
        ds: Option<f64>,
        branch: usize,
        found: &mut Vec<Found>,
    ) -> Option<(Solved, String)> {
        let grazing = !same_cycle(&prev.signature, &next.signature);
        let sgn = |s: &Solved| s.tangent[s.tangent.len() - 1] > 0.0;
        let fold = sgn(prev) != sgn(next);
        let crossed = prev.orbit.n_unstable() != next.orbit.n_unstable();
        // Past a grazing into one region (no switchings) the flow is affine: its periodic
        // orbits there are the neutral family of that region's linear system at the
        // parameter value where it has a pair ±iω (A1's in-gap system at its flutter speed:
        // a vertical line down to zero amplitude), not a branch of isolated orbits. The
        // branch ends at the orbit that touches the surface.
        let into_one_region = grazing && next.signature.is_empty() && !prev.signature.is_empty();
        let one_region = |lo: &Solved, located: bool| {
            format!(
                "grazing (switchings per period {} -> 0{}): past it the orbit would lie in one region, where the flow is affine and its periodic orbits are not isolated (the neutral orbits of that region's linear system where it has a pair of imaginary eigenvalues); the branch ends at the orbit that touches the surface",
                lo.signature.len(),
                if located { "" } else { ", not located: between the last step and the bound" }
            )
        };
        let Some(ds) = ds else {
            if into_one_region {
                return Some((prev.clone(), one_region(prev, false)));
            }
            if grazing {
                found.push(self.found(
                    BifurcationKind::Grazing,
                    prev,
                    next,
                    None,
                    branch,
                    detail_grazing(prev, next),
                ));
            }
            return None;
        };
        if grazing {
            let sig = prev.signature.clone();
            let (lo, hi) = self.bisect(prev, next, ds, &|s| same_cycle(&s.signature, &sig));
            if into_one_region && hi.signature.is_empty() {
                let why = one_region(&lo, true);
                return Some((lo, why));
            }
            let mut d = detail_grazing(&lo, &hi);
            if lo.orbit.is_stable() != hi.orbit.is_stable() {
                d.push_str("; stability changes here");
            }
            if fold {
                d.push_str("; the branch turns back here (non-smooth fold)");
            }
            found.push(self.found(BifurcationKind::Grazing, &lo, &hi, None, branch, d));
            return None;
        }
        if fold {
            let s0 = sgn(prev);
            let dp = |s: &Solved| s.tangent[s.tangent.len() - 1];
            let (lo, hi) = self.locate(prev, next, ds, &|s| sgn(s) == s0, &dp);
            found.push(self.found(BifurcationKind::Fold, &lo, &hi, None, branch, String::new()));
        }
        if crossed && !fold {
            let n0 = prev.orbit.n_unstable();
            let n1 = next.orbit.n_unstable();
            // The modulus that crosses 1: of the nontrivial multipliers sorted by decreasing
            // modulus, the (n0+1)-th when one (or a pair) leaves the unit circle, the n0-th
            // when it enters. Continuous along the branch, and > 1 exactly when it is outside.
            let k = if n1 > n0 { n0 } else { n0.saturating_sub(1) };
            let g = |s: &Solved| {
                s.orbit
                    .multipliers
                    .iter()
                    .filter(|m| !m.trivial)
                    .nth(k)
                    .map_or(f64::NAN, |m| m.value.norm().ln())
            };
            let (lo, hi) = self.locate(prev, next, ds, &|s| s.orbit.n_unstable() == n0, &g);
            let mu = critical(&hi.orbit).or_else(|| critical(&lo.orbit));
            let kind = match mu {
                Some(z) if z.im.abs() > 1e-6 * z.norm().max(1.0) => BifurcationKind::NeimarkSacker,
                Some(z) if z.re < 0.0 => BifurcationKind::PeriodDoubling,
                _ => {
                    // Decided on the symmetric side: at a pitchfork the bisection's points
                    // may already lie on the asymmetric pair.
                    let sym_side = if lo.symmetric { &lo } else { prev };
                    if sym_side.symmetric && self.antisymmetric(sym_side).unwrap_or(false) {
                        BifurcationKind::SymmetryBreaking
                    } else {
                        BifurcationKind::BranchPoint
                    }
                }
            };
            let mut f = self.found(kind, &lo, &hi, mu, branch, String::new());
            if kind == BifurcationKind::SymmetryBreaking && !lo.symmetric {
                // Switch from the symmetric side: the asymmetric pair is born there.
                f.at = prev.clone();
            }
            found.push(f);
        }
        None
    }

    fn found(
        &self,
        kind: BifurcationKind,
        lo: &Solved,
        hi: &Solved,
        mu: Option<Complex64>,
        branch: usize,
        detail: String,
    ) -> Found {
        Found {
            bif: Bifurcation {
                kind,
                value: 0.5 * (lo.y.p + hi.y.p),
                branch,
                orbit: lo.orbit.clone(),
                multiplier: mu,
                uncertainty: (hi.y.p - lo.y.p).abs(),
                detail,
                started: None,
            },
            at: lo.clone(),
        }
    }

    /// Whether the critical +1 eigenvector of a symmetric orbit is antisymmetric: the
    /// half-period map `R ∂φ(x₀, T/2)/∂x₀` sends it to about `−v`.
    fn antisymmetric(&self, s: &Solved) -> Result<bool, OrbitError> {
        let Some(R) = &self.sym else {
            return Ok(false);
        };
        let Some(v) = critical_vector(&s.orbit, |z| z.re > 0.0) else {
            return Ok(false);
        };
        let sys = self.family.system(s.y.p).map_err(family_err(s.y.p))?;
        let mut fm = FlowMap::new(
            &sys,
            self.s.shooting.dt(s.y.period),
            self.s.shooting.divergence_bound(),
        )?;
        let half = fm.flow(&s.y.states[0], s.y.period / 2.0, true)?;
        let J = half.jacobian.expect("requested");
        let hv = mat_vec(R, &mat_vec(&J, &v));
        let r = dot(&hv, &v) / dot(&v, &v);

        Ok(r < 0.0)
    }
}

pub(super) struct Found {
    pub(super) bif: Bifurcation,
    pub(super) at: Solved,
}

/// Equal up to a cyclic shift (the phase point may move across a switching).
fn same_cycle(a: &[(usize, usize, usize)], b: &[(usize, usize, usize)]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    if a.is_empty() {
        return true;
    }
    (0..a.len()).any(|s| (0..a.len()).all(|i| a[(i + s) % a.len()] == b[i]))
}

fn detail_grazing(lo: &Solved, hi: &Solved) -> String {
    format!(
        "switchings per period {} -> {}",
        lo.signature.len(),
        hi.signature.len()
    )
}

/// The nontrivial multiplier closest to the unit circle.
fn critical(o: &Orbit) -> Option<Complex64> {
    o.multipliers
        .iter()
        .filter(|m| !m.trivial)
        .min_by(|a, b| {
            (a.value.norm() - 1.0)
                .abs()
                .total_cmp(&(b.value.norm() - 1.0).abs())
        })
        .map(|m| m.value)
}

/// A real eigenvector of the monodromy for the nontrivial real multiplier closest to the unit
/// circle among those with `want(μ)`.
pub(super) fn critical_vector(o: &Orbit, want: impl Fn(Complex64) -> bool) -> Option<Vec<f64>> {
    let M = &o.monodromy;
    let evd = M.eigen().ok()?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let n = M.nrows();
    // The trivial multiplier is the eigenvalue nearest the recorded one (recomputed with the
    // eigenvectors it differs by round-off, which can exceed the distance of a critical
    // multiplier from 1 at the located point).
    let trivial = o.multipliers.iter().find(|m| m.trivial)?.value;
    let k_trivial =
        (0..n).min_by(|&a, &b| (s[a] - trivial).norm().total_cmp(&(s[b] - trivial).norm()))?;
    let k = (0..n)
        .filter(|&k| want(s[k]) && k != k_trivial)
        .filter(|&k| s[k].im.abs() <= 1e-6 * s[k].norm().max(1.0))
        .min_by(|&a, &b| {
            (s[a].norm() - 1.0)
                .abs()
                .total_cmp(&(s[b].norm() - 1.0).abs())
        })?;
    // A real eigenvalue's eigenvector is real up to a complex factor: rotate it real.
    let big = (0..n).max_by(|&a, &b| u[(a, k)].norm().total_cmp(&u[(b, k)].norm()))?;
    let phase = u[(big, k)].conj() / u[(big, k)].norm();
    let v: Vec<f64> = (0..n).map(|i| (u[(i, k)] * phase).re).collect();
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (norm > 0.0).then(|| v.iter().map(|x| x / norm).collect())
}
