//! Parameters of the planetary time-domain model besides the lumped set: the drive
//! line (motor, shafts, load), damping, the load law and the carrier frame.

use crate::error::{non_negative, positive, DynError, Result};
use crate::planetary::lumped::PlanetaryParams;
use crate::planetary::Body;

/// Motor and load inertias and the shafts that join them to the sun and the carrier.
/// The defaults are the thesis's Chapter 4 / Appendix C drive line (Chapter 6 gives
/// no values).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveLine {
    /// Im (kg·m²).
    pub motor_inertia: f64,
    /// Iout (kg·m²).
    pub load_inertia: f64,
    /// kcp, motor to sun (N·m/rad).
    pub input_shaft_stiffness: f64,
    /// qcp (N·m·s/rad).
    pub input_shaft_damping: f64,
    /// kcg, carrier to load (N·m/rad).
    pub output_shaft_stiffness: f64,
    /// qcg (N·m·s/rad).
    pub output_shaft_damping: f64,
}

impl Default for DriveLine {
    fn default() -> Self {
        Self {
            motor_inertia: 0.07,
            load_inertia: 0.07,
            input_shaft_stiffness: 500.0,
            input_shaft_damping: 20.0,
            output_shaft_stiffness: 500.0,
            output_shaft_damping: 20.0,
        }
    }
}

/// The load torque on the output as a function of its speed ω (rad/s).
#[derive(Debug, Clone, PartialEq)]
pub enum LoadLaw {
    /// T = c·ω·|ω| (the thesis's fan load, c = 0.75 N·m·s²/rad²).
    Quadratic { coef: f64 },
    /// T = constant (N·m).
    Constant { torque: f64 },
    /// Piecewise linear through (speed, torque) points, speeds strictly increasing;
    /// a speed outside the table is an error (no extrapolation).
    Table { speed: Vec<f64>, torque: Vec<f64> },
}

impl LoadLaw {
    pub fn validate(&self) -> Result<()> {
        match self {
            LoadLaw::Quadratic { coef } => {
                non_negative("load_coef", *coef)?;
            }
            LoadLaw::Constant { torque } => {
                if !torque.is_finite() {
                    return Err(DynError::InvalidParameter {
                        param: "load_torque",
                        value: *torque,
                        valid: "must be finite".into(),
                    });
                }
            }
            LoadLaw::Table { speed, torque } => {
                if speed.len() < 2 || speed.len() != torque.len() {
                    return Err(DynError::Table(format!(
                        "the load table needs at least 2 (speed, torque) points of equal count, \
                         got {} speeds and {} torques",
                        speed.len(),
                        torque.len()
                    )));
                }
                if let Some(k) = speed.iter().chain(torque).position(|v| !v.is_finite()) {
                    return Err(DynError::Table(format!(
                        "load table entry {k} is not finite"
                    )));
                }
                if let Some(k) = speed.windows(2).position(|w| w[1] <= w[0]) {
                    return Err(DynError::Table(format!(
                        "the load table's speeds must be strictly increasing: speed {} = {} \
                         follows {}",
                        k + 1,
                        speed[k + 1],
                        speed[k]
                    )));
                }
            }
        }
        Ok(())
    }

    /// (T(ω), dT/dω).
    pub fn torque(&self, w: f64) -> Result<(f64, f64)> {
        Ok(match self {
            LoadLaw::Quadratic { coef } => (coef * w * w.abs(), 2.0 * coef * w.abs()),
            LoadLaw::Constant { torque } => (*torque, 0.0),
            LoadLaw::Table { speed, torque } => {
                let n = speed.len();
                if !(w >= speed[0] && w <= speed[n - 1]) {
                    return Err(DynError::OutOfRange {
                        variable: "output speed",
                        value: w,
                        lo: speed[0],
                        hi: speed[n - 1],
                        hint: " (the load table does not extrapolate: extend its speed range)",
                    });
                }
                let j = speed.partition_point(|&s| s <= w).clamp(1, n - 1);
                let slope = (torque[j] - torque[j - 1]) / (speed[j] - speed[j - 1]);
                (torque[j - 1] + slope * (w - speed[j - 1]), slope)
            }
        })
    }

    /// The speed ω ≥ 0 at which T(ω) balances `input_torque` through the speed
    /// `ratio` (output torque = ratio × input torque). A load that cannot balance it is
    /// reported on `input_torque`, the parameter the user gave.
    pub fn balancing_speed(&self, input_torque: f64, ratio: f64) -> Result<f64> {
        let target = input_torque * ratio;
        let none = |why: String| DynError::InvalidParameter {
            param: "input_torque",
            value: input_torque,
            valid: why,
        };
        match self {
            LoadLaw::Quadratic { coef } => {
                if *coef <= 0.0 || target < 0.0 {
                    return Err(none(format!(
                        "no speed balances the required output torque {target:.6} N·m with the \
                         load c·ω² (c = {coef}): a steady start needs c > 0 and a driving input \
                         torque >= 0"
                    )));
                }
                Ok((target / coef).sqrt())
            }
            LoadLaw::Constant { torque } => Err(none(format!(
                "a constant load torque ({torque} N·m) balances the input at every speed or \
                 none: give the start speed through a start state, or a speed-dependent load"
            ))),
            LoadLaw::Table { speed, torque } => {
                for j in 1..speed.len() {
                    let (t0, t1) = (torque[j - 1] - target, torque[j] - target);
                    if t0 == 0.0 {
                        return Ok(speed[j - 1]);
                    }
                    if t0 * t1 <= 0.0 {
                        return Ok(speed[j - 1] - t0 * (speed[j] - speed[j - 1]) / (t1 - t0));
                    }
                }
                Err(none(format!(
                    "the load table never reaches the output torque {target:.6} N·m that \
                     balances the input"
                )))
            }
        }
    }
}

/// The frame the translations are measured in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CarrierFrame {
    /// Lin & Parker: the frame turns at a constant speed Ω (rad/s; `None` = the
    /// balancing speed of the load), and the carrier's deviation from it acts through
    /// the planet bearings. Gyroscopic and centripetal terms are constant.
    Nominal { speed: Option<f64> },
    /// The frame is the carrier itself (Ω = θ̇c of the solution): the carrier's
    /// rotation enters the mesh deflections (−r_c cos α θ_c, as thesis eqs. 6.2-6.5),
    /// the planets ride on it as masses, and the gyroscopic and centripetal terms
    /// follow the current carrier speed. Needed for run-ups and large speed changes.
    Solution,
}

/// Translational bearing damping of each body (N·s/m; the planet's is its bearing on
/// the pin) and torsional damping to ground on u = r θ (N·s/m) of sun, ring and
/// carrier.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SupportDamping {
    pub bearing: Body<f64>,
    pub torsional: Body<f64>,
}

/// Every physical parameter of the time-domain planetary model.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanetaryDynamicsParams {
    /// The lumped set (masses, I/r², base radii, bearings, ring torsional stiffness,
    /// pressure angles; the mean mesh stiffnesses are replaced by the curves' means).
    pub lumped: PlanetaryParams,
    /// Tooth numbers [sun, planet, ring] (the mesh kinematics).
    pub teeth: [u32; 3],
    /// γ_rs: ring-planet mesh 1 lags sun-planet mesh 1 by this many mesh cycles.
    pub ring_sun_phase: f64,
    pub drive: DriveLine,
    pub damping: SupportDamping,
    /// ζ of the mesh damping c = 2ζ √(k m_e) (thesis Appendix C: 0.03).
    pub mesh_damping_ratio: f64,
    /// Tin on the motor (N·m).
    pub input_torque: f64,
    pub load: LoadLaw,
}

impl PlanetaryDynamicsParams {
    /// Checks the values that the lumped model does not check itself.
    pub fn validate(&self) -> Result<()> {
        let d = &self.drive;
        positive("motor_inertia", d.motor_inertia)?;
        positive("load_inertia", d.load_inertia)?;
        positive("input_shaft_stiffness", d.input_shaft_stiffness)?;
        positive("output_shaft_stiffness", d.output_shaft_stiffness)?;
        non_negative("input_shaft_damping", d.input_shaft_damping)?;
        non_negative("output_shaft_damping", d.output_shaft_damping)?;
        for (what, b) in [
            ("bearing_damping", &self.damping.bearing),
            ("torsional_damping", &self.damping.torsional),
        ] {
            for (body, v) in b.named() {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(DynError::InvalidParameter {
                        param: what,
                        value: v,
                        valid: format!("{body}: must be a finite number >= 0"),
                    });
                }
            }
        }
        non_negative("mesh_damping_ratio", self.mesh_damping_ratio)?;
        if !self.input_torque.is_finite() {
            return Err(DynError::InvalidParameter {
                param: "input_torque",
                value: self.input_torque,
                valid: "must be finite".into(),
            });
        }
        if !(0.0..1.0).contains(&self.ring_sun_phase) {
            return Err(DynError::InvalidParameter {
                param: "ring_sun_phase",
                value: self.ring_sun_phase,
                valid: "must lie in [0, 1) mesh cycles".into(),
            });
        }
        if self.teeth.contains(&0) {
            return Err(DynError::InvalidParameter {
                param: "teeth",
                value: 0.0,
                valid: "every gear needs at least 1 tooth".into(),
            });
        }
        // The kinematics (look-up angles, the rigid rotation) use tooth ratios and base
        // radii interchangeably: they must describe the same gears.
        let [zs, zp, zr] = self.teeth.map(f64::from);
        let r = &self.lumped.base_radius;
        for (name, z, rb) in [("planet", zp, r.planet), ("ring", zr, r.ring)] {
            let expected = r.sun * z / zs;
            if (rb - expected).abs() > 1e-6 * expected {
                return Err(DynError::InvalidParameter {
                    param: "base_radius",
                    value: rb,
                    valid: format!(
                        "{name}: the teeth [{}, {}, {}] and the sun's base radius {:.9e} m \
                         give {expected:.9e} m (equal base pitches)",
                        self.teeth[0], self.teeth[1], self.teeth[2], r.sun
                    ),
                });
            }
        }
        self.load.validate()
    }
}
