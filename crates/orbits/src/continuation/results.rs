//! The results of a continuation: branches of periodic orbits, their points, the bifurcations
//! found on them and why each branch ended. Separate from the algorithm because these are the
//! public types a caller reads (and serialises); they hold no numerics.

use num_complex::Complex64;

use crate::shooting::Orbit;

/// Why a branch (in one direction) ended. None of these is an error.
#[derive(Debug, Clone, PartialEq)]
pub enum EndReason {
    /// The parameter reached `from` or `to` (the last point is solved there).
    ParameterBound,
    /// The point budget was used.
    MaxPoints,
    /// The branch came back to its first point (a closed loop, an isola).
    ClosedLoop,
    /// No step, down to the smallest, converged (the branch ends in a singular point, grows
    /// without bound, or collapses), or the walk stopped making progress; what happened.
    StepFailed(String),
    /// The branch ends where it is not smooth and cannot go on as isolated orbits: a grazing
    /// after which the orbit would lie in one region (where the flow is affine, so its
    /// periodic orbits are a neutral family, not a branch). The last point is the orbit that
    /// touches the surface; the detail says which.
    NonSmooth(String),
    /// The monitor stopped the exploration
    /// ([`Monitor::cancelled`](crate::Monitor::cancelled)); never in a returned
    /// [`Exploration`].
    Cancelled,
}

/// How a branch began.
#[derive(Debug, Clone, PartialEq)]
pub enum BranchOrigin {
    /// From the start orbit.
    Start,
    /// The doubled orbit born at a period doubling of branch `parent`.
    PeriodDoubling {
        /// Parent branch id.
        parent: usize,
        /// Parameter value of the bifurcation.
        value: f64,
    },
    /// The asymmetric orbit born at a symmetry-breaking pitchfork of branch `parent`.
    SymmetryBreaking {
        /// Parent branch id.
        parent: usize,
        /// Parameter value.
        value: f64,
    },
    /// The mirror image `R x` of branch `of`.
    Mirror {
        /// The mirrored branch.
        of: usize,
    },
}

/// One point of a branch.
#[derive(Debug, Clone)]
pub struct BranchPoint {
    /// Parameter value.
    pub value: f64,
    /// The orbit.
    pub orbit: Orbit,
    /// Whether the orbit is its own image under the family's involution (`x(t + T/2) = R
    /// x(t)`); `false` without one.
    pub symmetric: bool,
    /// `dp/ds` of the unit (scaled) tangent.
    pub tangent_dp: f64,
}

/// A branch of periodic orbits.
#[derive(Debug, Clone)]
pub struct Branch {
    /// Id (index into [`Exploration::branches`]).
    pub id: usize,
    /// How it began.
    pub origin: BranchOrigin,
    /// Points in arclength order.
    pub points: Vec<BranchPoint>,
    /// Why each end stopped (the first entry is the end at `points[0]` for a start branch).
    pub ends: Vec<EndReason>,
}

/// Kinds of bifurcation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BifurcationKind {
    /// Saddle-node of cycles (a fold of the branch).
    Fold,
    /// A multiplier through −1.
    PeriodDoubling,
    /// A complex pair through the unit circle.
    NeimarkSacker,
    /// A multiplier through +1 of a symmetric orbit with an antisymmetric eigenvector.
    SymmetryBreaking,
    /// A multiplier through +1 without a fold, not a symmetry breaking (transcritical or
    /// pitchfork of an asymmetric orbit).
    BranchPoint,
    /// The number or order of switchings per period changed (discontinuity-induced).
    Grazing,
    /// The end of a branch.
    BranchEnd,
}

impl BifurcationKind {
    /// The name used in results (`fold`, `period-doubling`, `neimark-sacker`,
    /// `symmetry-breaking`, `branch-point`, `grazing`, `branch-end`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Fold => "fold",
            Self::PeriodDoubling => "period-doubling",
            Self::NeimarkSacker => "neimark-sacker",
            Self::SymmetryBreaking => "symmetry-breaking",
            Self::BranchPoint => "branch-point",
            Self::Grazing => "grazing",
            Self::BranchEnd => "branch-end",
        }
    }
}

/// A located bifurcation.
#[derive(Debug, Clone)]
pub struct Bifurcation {
    /// Kind.
    pub kind: BifurcationKind,
    /// Parameter value.
    pub value: f64,
    /// Branch id.
    pub branch: usize,
    /// The orbit at the located point (on the side of the branch reached first).
    pub orbit: Orbit,
    /// The critical multiplier (for multiplier crossings).
    pub multiplier: Option<Complex64>,
    /// Width of the final bracket in the parameter.
    pub uncertainty: f64,
    /// Switchings per period before and after (grazing), or other detail.
    pub detail: String,
    /// Id of the branch started here, if any.
    pub started: Option<usize>,
    /// The step of its branch it was located in: between `points[step]` and
    /// `points[step + 1]` (`None` for a branch end). Why: after folds a branch passes the same
    /// parameter value several times, and the value alone does not say which passage a
    /// bifurcation is on.
    pub step: Option<usize>,
    /// Where in that step: the fraction of its arclength from `points[step]` (the
    /// arclength condition's own measure, `⟨t, y − y₀⟩_w`), for the order of several
    /// bifurcations in one step.
    pub step_fraction: Option<f64>,
}

/// Every branch and bifurcation found from one start.
#[derive(Debug, Clone)]
pub struct Exploration {
    /// Branches; `branches[0]` is the start branch.
    pub branches: Vec<Branch>,
    /// Bifurcations in order of discovery (branch by branch, along each branch).
    pub bifurcations: Vec<Bifurcation>,
}
