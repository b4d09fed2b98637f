//! Detection and location of what happens between two continuation points: grazing (the
//! switching sequence changed), folds, multipliers crossing the unit circle (period doubling,
//! Neimark–Sacker, branch points, symmetry-breaking pitchforks), located by bisection or
//! Illinois regula falsi on the arclength. Separate from the step control because each test
//! is a pure function of two points and their orbits.

use faer::Mat;
use num_complex::Complex64;

use super::{family_err, Bifurcation, BifurcationKind, Ctx, EndReason, Family, Solved};
use crate::error::OrbitError;
use crate::flow::FlowMap;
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
    /// for a landing on the parameter bound, which is not bisected). `Some((at, end))` when
    /// the branch ends there, with the last point `at` to add (if any): a grazing into one
    /// region, or a tangent that turned back where the orbits do not (no fold).
    pub(super) fn check_step(
        &self,
        prev: &Solved,
        next: &Solved,
        ds: Option<f64>,
        branch: usize,
        found: &mut Vec<Found>,
    ) -> Option<(Option<Solved>, EndReason)> {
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
                return Some((None, EndReason::NonSmooth(one_region(prev, false))));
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
                return Some((Some(lo), EndReason::NonSmooth(why)));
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
            // A smooth fold of periodic orbits has a second multiplier at +1 (the monodromy's
            // Jordan block there: the fold's null vector). Where the tangent's `p` entry
            // changed sign with every multiplier away from +1, the orbits did not turn back
            // — only the walk's tangent did (issue 24: a phase condition that let `x₀` slide
            // along the orbit) — and going on would retrace the branch: the walk stops there
            // and says so, instead of reporting a fold.
            let mu = near_one(&lo.orbit).min(near_one(&hi.orbit));
            if mu.is_nan() || mu >= FOLD_MULTIPLIER {
                return Some((
                    None,
                    EndReason::StepFailed(format!(
                        "the tangent turned back in the parameter near {} where no nontrivial Floquet multiplier is near +1 (nearest |mu - 1| = {mu:.3e}): not a fold of the orbits; the walk stops rather than retrace the branch",
                        lo.y.p
                    )),
                ));
            }
            found.push(self.found(BifurcationKind::Fold, &lo, &hi, None, branch, String::new()));
        }
        if crossed && !fold {
            if let Some(f) = self.locate_pitchfork(prev, next, ds, branch) {
                found.push(f);
                return None;
            }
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
                step: None,
                step_fraction: None,
            },
            at: lo.clone(),
        }
    }

    /// Whether the critical +1 multiplier of a symmetric orbit belongs to an antisymmetric
    /// eigenvector: the half-period map `H = R ∂φ(x₀, T/2)/∂x₀` (with `H² = M`) has an
    /// eigenvalue at −1 (a pitchfork of the symmetric orbit), not a second one at +1 (a fold
    /// or branch point of symmetric orbits; the first +1 of `H` is the trivial one, `H f = f`).
    ///
    /// Why `H`'s eigenvalues, not `H v` of the critical eigenvector `v` of `M`: at the located
    /// point the critical multiplier and the trivial one are both 1 to about 1e-9, so `M`'s
    /// eigenvectors for them are any two independent vectors of their two-dimensional
    /// eigenspace — `v` mixed `f` (`H f = +f`) and the antisymmetric vector (`H v = −v`) in
    /// proportions set by round-off, and the sign of `⟨H v, v⟩` with them (A1's pitchforks
    /// at 13.0134 and 18.0431 m/s swapped their names between two phase conditions). `H`
    /// keeps the two apart: +1 and −1.
    fn antisymmetric(&self, s: &Solved) -> Result<bool, OrbitError> {
        let Some(H) = self.half_map(s)? else {
            return Ok(false);
        };
        let ev = H.eigenvalues().map_err(|_| OrbitError::Eigen)?;
        let one = Complex64::new(1.0, 0.0);
        let Some(trivial) =
            (0..ev.len()).min_by(|&a, &b| (ev[a] - one).norm().total_cmp(&(ev[b] - one).norm()))
        else {
            return Ok(false);
        };
        let others = || (0..ev.len()).filter(|&k| k != trivial).map(|k| ev[k]);
        let minus = others()
            .map(|z| (z + one).norm())
            .fold(f64::INFINITY, f64::min);
        let plus = others()
            .map(|z| (z - one).norm())
            .fold(f64::INFINITY, f64::min);
        Ok(minus < plus)
    }

    /// A symmetry-breaking pitchfork between two symmetric orbits, located on its own test
    /// function: `ln |λ|` of the half-period map's real eigenvalue nearest −1 (`M = H²`, so
    /// the critical multiplier `μ = λ²` crosses +1 exactly where `λ` crosses −1). Why not the
    /// count of `M`'s unstable multipliers: at the pitchfork `M` has two eigenvalues at 1
    /// (this one and the trivial one), which of them is called trivial flickers with
    /// round-off, and the bisection on the count stalls on a wide bracket (A2's pitchfork:
    /// ±0.039 m/s); `H` has them at −1 and +1, apart. `None` when the change of stability is
    /// not that crossing (the old path then classifies it).
    fn locate_pitchfork(
        &self,
        prev: &Solved,
        next: &Solved,
        ds: f64,
        branch: usize,
    ) -> Option<Found> {
        if !(prev.symmetric && next.symmetric) {
            return None;
        }
        let g0 = self.minus_one_test(prev)?;
        let g1 = self.minus_one_test(next)?;
        if g0 == 0.0 || (g0 > 0.0) == (g1 > 0.0) {
            return None;
        }
        let positive = g0 > 0.0;
        let g = |s: &Solved| self.minus_one_test(s).unwrap_or(f64::NAN);
        let same = |s: &Solved| {
            s.symmetric
                && self
                    .minus_one_test(s)
                    .is_some_and(|v| (v > 0.0) == positive)
        };
        let (lo, hi) = self.locate(prev, next, ds, &same, &g);
        let mu = critical(&lo.orbit).or_else(|| critical(&hi.orbit));
        let mut f = self.found(
            BifurcationKind::SymmetryBreaking,
            &lo,
            &hi,
            mu,
            branch,
            String::new(),
        );
        if !lo.symmetric {
            f.at = prev.clone();
        }
        Some(f)
    }

    /// `ln |λ|` of the real eigenvalue of `H` (negative real part) nearest −1 of a symmetric
    /// orbit; `None` for an asymmetric orbit, without a symmetry, or without such an
    /// eigenvalue.
    fn minus_one_test(&self, s: &Solved) -> Option<f64> {
        if !s.symmetric {
            return None;
        }
        let H = self.half_map(s).ok()??;
        let ev = H.eigenvalues().ok()?;
        let minus = Complex64::new(-1.0, 0.0);
        ev.iter()
            .filter(|z| z.re < 0.0 && z.im.abs() <= 1e-6 * z.norm().max(1.0))
            .min_by(|a, b| (**a - minus).norm().total_cmp(&(**b - minus).norm()))
            .map(|z| z.norm().ln())
    }

    /// The half-period map `H = R ∂φ(x₀, T/2)/∂x₀` of a symmetric orbit (`None` without a
    /// symmetry).
    fn half_map(&self, s: &Solved) -> Result<Option<Mat<f64>>, OrbitError> {
        let Some(R) = &self.sym else {
            return Ok(None);
        };
        let sys = self.family.system(s.y.p).map_err(family_err(s.y.p))?;
        let mut fm = FlowMap::new(
            &sys,
            self.s.shooting.dt(s.y.period),
            self.s.shooting.divergence_bound(),
        )?;
        let half = fm.flow(&s.y.states[0], s.y.period / 2.0, true)?;
        let J = half.jacobian.expect("requested");
        Ok(Some(R * &J))
    }

    /// The antisymmetric critical vector of a symmetric orbit at a pitchfork: the real
    /// eigenvector of the half-period map `H` for its eigenvalue nearest −1. Why not `M`'s
    /// eigenvector for the critical multiplier near +1: there `M` has two eigenvalues at 1
    /// (this one and the trivial one), and its eigenvector for either mixes the other's (the
    /// flow direction `f`, a time shift) in proportions set by round-off; a start along `f`
    /// converges back to the symmetric orbit, and the asymmetric branch is lost (A1 from the
    /// DF root 0 at 23 m/s: the pitchfork at 13.0134 m/s). `H` has them at +1 and −1.
    pub(super) fn antisymmetric_vector(&self, s: &Solved) -> Option<Vec<f64>> {
        let H = self.half_map(s).ok()??;
        let evd = H.eigen().ok()?;
        let ev = evd.S().column_vector();
        let u = evd.U();
        let n = H.nrows();
        let minus = Complex64::new(-1.0, 0.0);
        let k =
            (0..n).min_by(|&a, &b| (ev[a] - minus).norm().total_cmp(&(ev[b] - minus).norm()))?;
        real_vector(u, k, n)
    }
}

/// Column `k` of the eigenvectors `u` (of a real eigenvalue) rotated real and normalised.
fn real_vector(u: faer::MatRef<'_, Complex64>, k: usize, n: usize) -> Option<Vec<f64>> {
    let big = (0..n).max_by(|&a, &b| u[(a, k)].norm().total_cmp(&u[(b, k)].norm()))?;
    let phase = u[(big, k)].conj() / u[(big, k)].norm();
    let v: Vec<f64> = (0..n).map(|i| (u[(i, k)] * phase).re).collect();
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (norm > 0.0).then(|| v.iter().map(|x| x / norm).collect())
}

pub(super) struct Found {
    pub(super) bif: Bifurcation,
    pub(super) at: Solved,
}

/// Largest `|μ − 1|` of the nontrivial multiplier nearest +1 at a located fold. Why 1e-2:
/// that multiplier passes through 1 linearly in the arclength, and the fold is located to
/// 1e-10 of it (|μ − 1| of the thesis sections' folds: below 1e-6); the multipliers of an
/// orbit where only the tangent turned back are generic, O(0.1) and more away from 1.
const FOLD_MULTIPLIER: f64 = 1e-2;

/// `min |μ − 1|` over the nontrivial multipliers (∞ without one).
fn near_one(o: &Orbit) -> f64 {
    o.multipliers
        .iter()
        .filter(|m| !m.trivial)
        .map(|m| (m.value - 1.0).norm())
        .fold(f64::INFINITY, f64::min)
}

/// Equal up to a cyclic shift (the phase point may move across a switching).
pub(super) fn same_cycle(a: &[(usize, usize, usize)], b: &[(usize, usize, usize)]) -> bool {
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
