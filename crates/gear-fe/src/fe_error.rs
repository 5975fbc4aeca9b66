//! Errors of the finite-element core (meshing, assembly, factorisation). The binding
//! crate maps each variant to an `oxgear.errors` class.

use thiserror::Error;

use crate::GeometryError;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum FeError {
    /// A parameter outside its valid range.
    #[error("{param} = {}: {valid}", crate::error::g6(*.value))]
    InvalidParameter {
        param: &'static str,
        value: f64,
        valid: String,
    },
    /// The gear geometry could not be built or queried.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// An element whose isoparametric map folds over (det J <= 0 somewhere inside) or
    /// collapses to zero area.
    #[error("element {element} is {what}: det J = {det_j:.3e} at (xi, eta) = ({xi:.3}, {eta:.3})")]
    BadElement {
        element: usize,
        what: &'static str,
        det_j: f64,
        xi: f64,
        eta: f64,
    },
    /// A crack that does not fit in the tooth it is placed on.
    #[error("crack: {0}")]
    Crack(String),
    /// A mesh that cannot be built as requested (inconsistent sizes, holes that do
    /// not fit, ...).
    #[error("mesh: {0}")]
    Mesh(String),
    /// Boundary conditions that reference missing nodes or contradict each other.
    #[error("constraints: {0}")]
    Constraint(String),
    /// The constraints leave a rigid-body motion of (part of) the body free.
    #[error("the constraints leave {count} rigid-body mode(s) free ({modes}) on a body of {nodes} nodes: fix or spring-support more degrees of freedom")]
    RigidBodyMotion {
        count: usize,
        modes: String,
        nodes: usize,
    },
    /// The reduced stiffness matrix is not positive definite.
    #[error("the stiffness matrix is not positive definite (non-positive pivot at reduced dof {pivot}); check the material, the element shapes and the supports")]
    NotPositiveDefinite { pivot: usize },
    /// Loads that do not match the model.
    #[error("load: {0}")]
    Load(String),
    /// Writing an output file failed.
    #[error("io: {0}")]
    Io(String),
    /// A request whose memory estimate exceeds the limit, refused before it starts.
    #[error("{what} needs about {estimate}, more than the memory limit of {limit} (OXGEAR_MAX_MEMORY, default 3/4 of the physical memory): use a coarser refinement level or fewer detailed teeth, or raise the limit")]
    MemoryLimit {
        what: String,
        estimate: String,
        limit: String,
    },
    /// A contact problem that could not be solved (no convergence, no contact able to
    /// carry the load, penetration left outside the candidate strips): says where and
    /// what to change.
    #[error("contact: {0}")]
    Contact(String),
    /// A request refused up front because it would need too much memory.
    #[error("resources: {0}")]
    Resource(String),
    /// A failure inside the sparse linear algebra (memory, index overflow).
    #[error("linear algebra: {0}")]
    LinearAlgebra(String),
}

pub type FeResult<T> = std::result::Result<T, FeError>;

pub(crate) fn invalid(param: &'static str, value: f64, valid: impl Into<String>) -> FeError {
    FeError::InvalidParameter {
        param,
        value,
        valid: valid.into(),
    }
}
