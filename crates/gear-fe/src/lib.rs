//! gear-fe: the static side of the oxgear engine.
//!
//! * [`geometry`]: exact spur-gear tooth profiles (involute, trochoidal or arc root
//!   fillet, tip round, tip relief), gear pairs and planetary sets with their
//!   kinematics, mesh phasing and validity checks.
//! * [`analytic`]: potential-energy time-varying mesh stiffness (with root cracks),
//!   ISO 6336-1 stiffness and the Kiekbusch et al. fit.
//!
//! Every public constructor validates its input and returns a [`GeometryError`]
//! naming the offending parameter, its value and the valid range; nothing here
//! clamps or extrapolates silently.

pub mod analytic;
pub mod error;
pub mod geometry;

pub use analytic::StiffnessError;
pub use error::GeometryError;

// FE core (issue 3): element -> mesh -> assembly -> solve -> io.
pub mod assembly;
pub mod element;
pub mod fe_error;
pub mod io;
pub mod mesh;
pub mod solve;

// FE contact and mesh stiffness (issue 4).
pub mod contact;
pub mod stiffness;

// The whole planetary set in FE (issue 5).
pub mod set;

pub use fe_error::FeError;
