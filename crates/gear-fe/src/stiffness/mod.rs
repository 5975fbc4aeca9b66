//! FE contact mesh stiffness of gear pairs (issue 4): K(theta) = T / delta theta at the
//! driver hub, external and internal pairs, healthy or cracked, at any centre distance
//! and torque.
//!
//! ```text
//! PairModel::new     per gear: mesh (loaded teeth in detail) -> supports -> one Cholesky
//!                    -> unit loads on every loaded-flank node -> influence coefficients
//! PairModel::sweep   per position (rayon): closest approach of each tooth pair on the
//!                    exact profiles -> strips -> compliance (FE far field + Flamant near
//!                    field) -> contact problem with the driver rotation -> refine
//! ```
//!
//! * [`outline`]: exact tooth outlines (projection, line intersection).
//! * [`body`]: a gear body with its factorisation and influence coefficients.
//! * [`zones`]: candidate contact zones and strips of one position.
//! * [`position`]: the adaptive contact solution of one position.
//! * [`sweep`]: the pair model, sweeps over positions, the result curve.

pub mod body;
pub mod outline;
pub mod position;
pub mod sweep;
pub mod zones;

pub use body::{BodySpec, BodyStats, GearBody, Support};
pub use position::{PositionResult, StripSettings, ZoneResult};
pub use sweep::{positions, Accuracy, FeMeshCurve, PairCrack, PairModel, PairSpec};
pub use zones::Hub;
