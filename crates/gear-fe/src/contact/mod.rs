//! Contact of elastic FE bodies on a small set of unknowns (issue 4).
//!
//! * [`surface`]: loaded surfaces (chains of quadratic boundary edges) and points on
//!   them.
//! * [`halfplane`]: Flamant kernels, the analytical near field under a contact strip.
//! * [`influence`]: per-body influence coefficients computed once by superposition on
//!   the body's factorisation, and the compliance of any set of strips (FE far field
//!   at a matching depth plus the half-plane near-field correction).
//! * [`solver`]: the frictionless contact problem of one position with rigid-body
//!   unknowns and their loads.
//!
//! Bodies, surfaces and strips are generic: the gear-pair sweeps of
//! [`crate::stiffness`] use one driver and one driven body; a planetary set (issue 5)
//! uses several bodies, several meshes per body and several rigid unknowns.

pub mod halfplane;
pub mod influence;
pub mod solver;
pub mod surface;

pub use halfplane::HalfPlane;
pub use influence::{
    BodyInfluence, InfluenceOptions, LoadedSurface, NodeLoad, Observation, StripLoad,
};
pub use solver::{solve_contact, ContactFailure, ContactSolution};
pub use surface::{LoadSurface, SurfacePoint};
