//! The analysis kinds, one module each, behind one trait ([`Kind`]) and registered in one
//! place ([`registry!`] below).
//!
//! A kind's module holds everything that is that kind's own: its part of the scenario file
//! (the serde spec type with its defaults), its validation, its cost estimate, its run and its
//! result. What several kinds share stays where it was: the scenario's common settings
//! (integration, LCO detection, initial conditions) in [`crate::spec`], the checker in
//! [`crate::validate`], the run context and the CSV/figure helpers in [`crate::run`], the cost
//! constants in [`crate::cost`].
//!
//! Adding a kind is one new module, one line of the registry, its section of
//! docs/scenario-reference.md and its tests.

use serde_json::Value;

use crate::cost::Estimate;
use crate::run::{Ctx, Produced, Res};
use crate::spec::{Analysis, Nonlinearity};
use crate::validate::Checker;
use crate::Problem;

pub mod bifurcation;
pub mod continuation;
pub mod describing;
pub mod flutter;
pub mod iterative;
pub mod map;
pub mod modes;
pub mod poincare;
pub mod simulate;

/// The results of the analyses that ran before this one, with their analysis (what an
/// `lco-continuation` overlays on its figures).
pub(crate) type Earlier<'a> = [(&'a Analysis, &'a Value)];

/// One analysis kind: its spec (what the scenario file says), its validation, its cost, its
/// run and its result.
pub(crate) trait Kind {
    /// The kind's part of the scenario file (every field but `kind` and `name`).
    type Spec;
    /// The kind's result (the `result` object of its entry in `results.json`).
    type Output: serde::Serialize;

    /// Reads the spec from the analysis' object (without `kind` and `name`); `prefix` is its
    /// JSON path (`analyses[2]`), for the problems.
    fn parse(prefix: &str, rest: Value) -> Result<Self::Spec, Problem>;

    /// Every problem of the spec, at paths under `pre`; `nl` are the scenario's
    /// nonlinearities and `n` its number of DOFs.
    fn validate(c: &mut Checker, pre: &str, spec: &Self::Spec, nl: &[Nonlinearity], n: usize);

    /// The work of the analysis named `name` on a model of `n` states and `n_modes`
    /// structural modes.
    fn estimate(name: &str, spec: &Self::Spec, n: usize, n_modes: usize) -> Estimate;

    /// Runs it; `earlier` holds the results of the analyses run before (see
    /// [`Kind::RUNS_LAST`]).
    fn run(
        ctx: &Ctx,
        a: &Analysis,
        spec: &Self::Spec,
        earlier: &Earlier,
    ) -> Res<Produced<Self::Output>>;

    /// Problems found with the built model before anything runs (what `freeplay check`
    /// reports): an explicit step beyond its stability limit, a start that cannot begin.
    fn check(_ctx: &Ctx, _index: usize, _spec: &Self::Spec) -> Vec<Problem> {
        Vec::new()
    }

    /// Whether the kind integrates in time (and so meets slip-only friction's chatter).
    const TIME_DOMAIN: bool = false;
    /// Whether it runs after every other analysis of the scenario (it overlays their
    /// results).
    const RUNS_LAST: bool = false;
}

/// The registry: each kind's variant of [`AnalysisSpec`], its `kind` tag and its module's
/// [`Kind`]. Everything that dispatches on the kind is generated from this one list.
macro_rules! registry {
    ($($(#[$doc:meta])* $variant:ident($spec:ty) = $tag:literal by $kind:ty,)*) => {
        /// The analysis kinds (the `kind` tag of an analysis in the scenario file).
        #[derive(Debug, Clone, PartialEq, serde::Serialize)]
        #[serde(tag = "kind", rename_all = "kebab-case")]
        pub enum AnalysisSpec {
            $($(#[$doc])* $variant($spec),)*
        }

        /// Every analysis kind tag, in the registry's order.
        pub const ANALYSIS_KINDS: &[&str] = &[$($tag,)*];

        impl AnalysisSpec {
            /// The `kind` tag.
            pub fn kind(&self) -> &'static str {
                match self {
                    $(AnalysisSpec::$variant(_) => $tag,)*
                }
            }

            /// Reads the spec of kind `kind` (one of [`ANALYSIS_KINDS`]) from an analysis'
            /// object without its `kind` and `name`.
            pub(crate) fn parse(prefix: &str, kind: &str, rest: Value) -> Result<Self, Problem> {
                match kind {
                    $($tag => <$kind as Kind>::parse(prefix, rest).map(AnalysisSpec::$variant),)*
                    _ => Err(Problem::new(
                        format!("{prefix}.kind"),
                        format!("unknown kind {kind:?}: allowed {}", ANALYSIS_KINDS.join(", ")),
                    )),
                }
            }

            pub(crate) fn validate(&self, c: &mut Checker, pre: &str, nl: &[Nonlinearity], n: usize) {
                match self {
                    $(AnalysisSpec::$variant(s) => <$kind as Kind>::validate(c, pre, s, nl, n),)*
                }
            }

            /// The estimate of this analysis, named `name`.
            pub(crate) fn estimate(&self, name: &str, n: usize, n_modes: usize) -> Estimate {
                match self {
                    $(AnalysisSpec::$variant(s) => <$kind as Kind>::estimate(name, s, n, n_modes),)*
                }
            }

            /// Runs it; the typed result is turned into the JSON of `results.json` here.
            pub(crate) fn run(
                &self,
                ctx: &Ctx,
                a: &Analysis,
                earlier: &Earlier,
            ) -> Res<Produced<Value>> {
                match self {
                    $(AnalysisSpec::$variant(s) => <$kind as Kind>::run(ctx, a, s, earlier)
                        .and_then(Produced::into_json),)*
                }
            }

            pub(crate) fn check(&self, ctx: &Ctx, index: usize) -> Vec<Problem> {
                match self {
                    $(AnalysisSpec::$variant(s) => <$kind as Kind>::check(ctx, index, s),)*
                }
            }

            /// Whether the kind integrates in time ([`Kind::TIME_DOMAIN`]).
            pub fn time_domain(&self) -> bool {
                match self {
                    $(AnalysisSpec::$variant(_) => <$kind as Kind>::TIME_DOMAIN,)*
                }
            }

            /// Whether it runs after the others ([`Kind::RUNS_LAST`]).
            pub fn runs_last(&self) -> bool {
                match self {
                    $(AnalysisSpec::$variant(_) => <$kind as Kind>::RUNS_LAST,)*
                }
            }
        }
    };
}

registry! {
    /// V-g-f and every `g = 0` crossing.
    Flutter(flutter::FlutterSpec) = "flutter" by flutter::Flutter,
    /// One time history.
    Simulate(simulate::SimulateSpec) = "simulate" by simulate::Simulate,
    /// A bifurcation sweep.
    Bifurcation(bifurcation::BifurcationSpec) = "bifurcation" by bifurcation::Bifurcation,
    /// A Poincaré section.
    Poincare(poincare::PoincareSpec) = "poincare" by poincare::Poincare,
    /// Classic ELT with Eq. 16's DF.
    DescribingFunction(describing::EltSpec) = "describing-function" by describing::DescribingFunction,
    /// ELT with HB3 amplitudes.
    Hb3(describing::EltSpec) = "hb3" by describing::Hb3,
    /// Iterative ELT with friction.
    IterativeElt(iterative::IterativeSpec) = "iterative-elt" by iterative::IterativeElt,
    /// A parameter map: an inner analysis in every case of an outer grid.
    Map(map::MapSpec) = "map" by map::Map,
    /// LCO branches by shooting and pseudo-arclength continuation.
    LcoContinuation(continuation::ContinuationSpec) = "lco-continuation" by continuation::LcoContinuation,
    /// The eigenvalues and mode shapes of `A(V)` at given speeds.
    Modes(modes::ModesSpec) = "modes" by modes::Modes,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tag serde writes for each variant is the registry's: one spelling of each kind.
    #[test]
    fn serde_tags_are_the_registry_tags() {
        for kind in ANALYSIS_KINDS {
            let spec = match AnalysisSpec::parse("a", kind, minimal(kind)) {
                Ok(s) => s,
                Err(p) => panic!("{kind}: {p}"),
            };
            assert_eq!(spec.kind(), *kind);
            let v = serde_json::to_value(&spec).unwrap();
            assert_eq!(v["kind"], *kind, "{kind}");
        }
    }

    /// The smallest object each kind parses from.
    fn minimal(kind: &str) -> Value {
        serde_json::from_str(match kind {
            "simulate" => r#"{"speed_m_s": 10}"#,
            "poincare" => r#"{"speed_m_s": 10, "section": {"dof": 1, "quantity": "displacement"}}"#,
            "bifurcation" => r#"{"parameter": "airspeed", "values": [10]}"#,
            "iterative-elt" => r#"{"v_max_m_s": 20}"#,
            "describing-function" | "hb3" => r#"{"v_max_m_s": 20}"#,
            "map" => {
                r#"{"axes": [{"parameter": "freeplay-size", "nonlinearity": 0, "values": [0.5]}],
                    "inner": {"kind": "simulate", "speed_m_s": 10}}"#
            }
            "lco-continuation" => {
                r#"{"parameter": "airspeed", "from": 10, "to": 20, "start": {"speed_m_s": 15}}"#
            }
            "modes" => r#"{"speeds_m_s": [10]}"#,
            _ => "{}",
        })
        .unwrap()
    }
}
