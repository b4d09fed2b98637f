//! Aeroelastic state-space models (thesis §2.3, App. A.1–A.2), sub-linear systems (§5.2,
//! Table 4), hinge nonlinearities and their forcing (Eq. 1–2, 10–11), V-g-f analysis with mode
//! tracking and flutter search (§4.1.2, Fig. 19–20), and the MGCS transform (§3.1.3, Eq. 14).
//!
//! ```
//! use aeromodel::{AeroConfig, Preset, TypicalSection};
//! use dynsys::{AeroelasticModel, SweepSettings};
//! let section = TypicalSection::new(Preset::A1.params()).unwrap();
//! let model = AeroelasticModel::from_section(&section, &AeroConfig::default()).unwrap();
//! let analysis = model.flutter_analysis(&SweepSettings::new(1.0, 60.0, 120), 1e-6).unwrap();
//! let vf = analysis.flutter().unwrap();
//! assert!((vf.speed - 47.09).abs() < 0.5);
//! ```

pub mod divergence;
pub mod eigen;
pub mod error;
pub mod exact;
pub mod flutter;
pub mod mgcs;
pub mod modal;
pub mod model;
pub mod nonlinear;
pub mod piecewise;
pub mod steady;
pub mod sublinear;
pub mod tracking;
pub mod wing;

pub use divergence::{divergence_speed, has_divergence_root};
pub use eigen::{damping_g, eigenpairs, mac, oscillatory_modes, Mode};
pub use error::DynError;
pub use exact::{exact_flutter_points, ExactFlutterPoint};
pub use flutter::{
    changes_sign, find_crossings, flutter_onset, refine_crossing, Crossing, Direction,
};
pub use mgcs::{inverse_sqrt, Mgcs};
pub use modal::{HingeReduction, ReductionInfo};
pub use model::{AeroelasticModel, FitSummary, LagStates};
pub use nonlinear::{Freeplay, Friction, Zone};
pub use piecewise::{
    AeroPiecewise, FrictionModel, FrictionState, Nonlinearities, RegionKey, SurfaceRole,
};
pub use steady::{Equilibrium, SteadyLoads};
pub use sublinear::{FlutterAnalysis, SubLinearSystem};
pub use tracking::{vgf_sweep, Branch, BranchPoint, SweepSettings, VgfSweep};
