//! gear-dyn: time integration of gear dynamics (lumped-parameter spur pair and
//! planetary models, ring beam under moving loads). Stiffness curves arrive as plain
//! arrays or tables, so this crate does not depend on gear-fe.
//!
//! * [`planetary`]: the lumped planetary model and its modal analysis.
//! * [`integrate`]: Newmark / HHT-α / generalised-α for time- and state-dependent
//!   systems, with a per-step fixed-point iteration.
//! * [`table`]: periodic 1-D and 2-D (angle × centre-distance offset) stiffness tables
//!   with spline interpolation and an explicit out-of-range policy.
//! * [`spur`]: the flexibly supported spur pair of thesis Chapter 4 (6 DOF), Model I
//!   (K(θ)) and Model II (K(θ, Δd) with the centre-distance iteration).
//! * [`ring`]: the flexible ring gear under moving planet loads (thesis §6.3), its
//!   supports, modes and rim sensors.

pub mod error;
pub mod integrate;
pub mod planetary;
pub mod ring;
pub mod spur;
pub mod table;

pub use error::{DynError, ModelError};
