//! Transducers fixed on the rim: radial or tangential displacement, velocity or
//! acceleration, and hoop strain, at any angle and at any radius within the rim
//! (the outer surface for a casing-mounted transducer, inside it for a strain gauge
//! in a groove). A sensor is a linear functional of the nodal DOFs, built from the
//! same shape functions as the loads.

use super::mesh::RingMesh;
use super::section::RingSection;
use crate::error::{DynError, Result};

/// What a sensor reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    RadialDisplacement,
    TangentialDisplacement,
    RadialVelocity,
    TangentialVelocity,
    RadialAcceleration,
    TangentialAcceleration,
    /// Circumferential (hoop) strain, tension positive.
    HoopStrain,
}

impl Quantity {
    pub const ALL: [Quantity; 7] = [
        Quantity::RadialDisplacement,
        Quantity::TangentialDisplacement,
        Quantity::RadialVelocity,
        Quantity::TangentialVelocity,
        Quantity::RadialAcceleration,
        Quantity::TangentialAcceleration,
        Quantity::HoopStrain,
    ];

    pub fn name(&self) -> &'static str {
        match self {
            Quantity::RadialDisplacement => "radial_displacement",
            Quantity::TangentialDisplacement => "tangential_displacement",
            Quantity::RadialVelocity => "radial_velocity",
            Quantity::TangentialVelocity => "tangential_velocity",
            Quantity::RadialAcceleration => "radial_acceleration",
            Quantity::TangentialAcceleration => "tangential_acceleration",
            Quantity::HoopStrain => "hoop_strain",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.name() == name)
    }

    pub fn unit(&self) -> &'static str {
        match self {
            Quantity::RadialDisplacement | Quantity::TangentialDisplacement => "m",
            Quantity::RadialVelocity | Quantity::TangentialVelocity => "m/s",
            Quantity::RadialAcceleration | Quantity::TangentialAcceleration => "m/s²",
            Quantity::HoopStrain => "1",
        }
    }

    /// 0: read from displacements, 1: velocities, 2: accelerations.
    pub fn derivative(&self) -> usize {
        match self {
            Quantity::RadialVelocity | Quantity::TangentialVelocity => 1,
            Quantity::RadialAcceleration | Quantity::TangentialAcceleration => 2,
            _ => 0,
        }
    }
}

/// A transducer at `angle` (rad, the frame of the nodes) and `radius` (m, within
/// the rim).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensor {
    pub angle: f64,
    pub radius: f64,
    pub quantity: Quantity,
}

/// The sensor as weights on nodal DOFs, applied to u, u̇ or ü.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorOperator {
    pub entries: Vec<(usize, f64)>,
    pub derivative: usize,
}

impl SensorOperator {
    /// The reading for the matching state vector (u, u̇ or ü by `derivative`).
    pub fn apply(&self, x: &[f64]) -> f64 {
        self.entries.iter().map(|&(d, w)| w * x[d]).sum()
    }
}

/// Radii within this relative distance of the rim surfaces are on the rim.
const RADIUS_TOL: f64 = 1e-9;

impl Sensor {
    pub(crate) fn operator(
        &self,
        index: usize,
        mesh: &RingMesh,
        section: &RingSection,
    ) -> Result<SensorOperator> {
        if !self.angle.is_finite() {
            return Err(DynError::InvalidParameter {
                param: "sensor angle",
                value: self.angle,
                valid: format!("sensor {index}: must be finite"),
            });
        }
        let (lo, hi) = (section.inner_radius, section.outer_radius);
        let tol = RADIUS_TOL * hi;
        if !(self.radius >= lo - tol && self.radius <= hi + tol) {
            return Err(DynError::InvalidParameter {
                param: "sensor radius",
                value: self.radius,
                valid: format!(
                    "sensor {index} is off the ring: the rim spans radii [{lo}, {hi}] m (root \
                     circle to outer surface)"
                ),
            });
        }
        let offset = self.radius - section.radius();
        // Strain jumps between elements at a node (the membrane strain is constant
        // per element): a sensor on a node reads the mean of both sides. The
        // displacements are continuous, so either side gives them.
        let (e, from_mid) = mesh.locate(self.angle);
        let half = 0.5 * mesh.spacing();
        let mut sides = vec![(e, from_mid)];
        if self.quantity == Quantity::HoopStrain {
            let n = mesh.nodes();
            if (from_mid + half).abs() <= 1e-9 * half {
                sides.push(((e + n - 1) % n, half));
            } else if (from_mid - half).abs() <= 1e-9 * half {
                sides.push(((e + 1) % n, -half));
            }
        }
        let weight = 1.0 / sides.len() as f64;
        let mut entries: Vec<(usize, f64)> = Vec::with_capacity(6 * sides.len());
        for (e, x) in sides {
            let p = mesh.point_in(e, x);
            let (t, r) = p.displacement_at(offset);
            let row = match self.quantity {
                Quantity::HoopStrain => p.strain_at(offset),
                Quantity::RadialDisplacement
                | Quantity::RadialVelocity
                | Quantity::RadialAcceleration => r,
                _ => t,
            };
            for (&dof, &w) in p.dofs.iter().zip(&row) {
                match entries.iter_mut().find(|(d, _)| *d == dof) {
                    Some(entry) => entry.1 += weight * w,
                    None => entries.push((dof, weight * w)),
                }
            }
        }
        entries.retain(|&(_, w)| w != 0.0);
        Ok(SensorOperator {
            entries,
            derivative: self.quantity.derivative(),
        })
    }
}
