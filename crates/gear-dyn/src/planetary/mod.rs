//! Planetary gear dynamics: the planar lumped-parameter model in the rotating
//! carrier frame (Lin & Parker 1999) for any number of planets, its modal matrices
//! ([`lumped`]), and the time-domain drive line built on it (thesis Chapter 6):
//!
//! * [`params`]: drive line, damping, load law, carrier frame;
//! * [`meshes`]: mesh-stiffness curves read at the kinematic look-up angles (phasing,
//!   cracked and pin-modulated curves);
//! * [`model`]: [`PlanetarySystem`], the [`DynamicSystem`](crate::integrate::DynamicSystem);
//! * [`simulate`]: equilibria and the time response.

pub mod lumped;
pub mod meshes;
pub mod model;
pub mod params;
pub mod simulate;

pub use lumped::{Body, LumpedPlanetary, PlanetaryParams};
pub use meshes::{Mesh, MeshCurves, MeshKind};
pub use model::{MeshState, ModalMatrices, PlanetaryOptions, PlanetarySystem};
pub use params::{CarrierFrame, DriveLine, LoadLaw, PlanetaryDynamicsParams, SupportDamping};
pub use simulate::{Equilibrium, PlanetaryResponse, Start};
