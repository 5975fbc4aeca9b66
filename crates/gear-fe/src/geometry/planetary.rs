//! Planetary set: assembly, kinematics, mesh phasing and characteristic orders.
//!
//! Conventions: planets are numbered counter-clockwise, planet n at angle psi_n from
//! planet 1; relative to the carrier the sun turns counter-clockwise (it drives the
//! reducer). The mesh phase of a mesh is the fraction of a mesh cycle by which its
//! tooth-pair passage through the pitch point lags that of sun-planet mesh 1
//! (Parker & Lin 2004; thesis eqs. 3.1, 3.35): k_n(t) = k_1(t - gamma_n T_m).

use std::f64::consts::PI;

use super::gear::Gear;
use super::pair::GearPair;
use super::vec2::Vec2;
use crate::error::{GeometryError, Result};

/// A central member of the set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Member {
    Sun,
    Ring,
    Carrier,
}

#[derive(Debug, Clone, PartialEq)]
pub struct MeshPhases {
    /// gamma_sn: sun-planet mesh n relative to sun-planet mesh 1, in [0, 1).
    pub sun: Vec<f64>,
    /// gamma_rn: ring-planet mesh n relative to ring-planet mesh 1, in [0, 1).
    pub ring: Vec<f64>,
    /// gamma_rs: ring-planet mesh 1 relative to sun-planet mesh 1, in [0, 1).
    pub ring_sun: f64,
}

/// Characteristic orders per carrier revolution with the ring held.
#[derive(Debug, Clone, PartialEq)]
pub struct Orders {
    pub carrier: f64,
    pub mesh: f64,
    pub sun_absolute: f64,
    pub planet_absolute: f64,
    pub sun_relative: f64,
    pub planet_relative: f64,
    pub planet_pass: f64,
    pub sun_fault: f64,
    pub planet_fault: f64,
    pub planet_fault_both_flanks: f64,
    pub ring_fault: f64,
}

impl Orders {
    pub fn named(&self) -> [(&'static str, f64); 11] {
        [
            ("carrier", self.carrier),
            ("mesh", self.mesh),
            ("sun_absolute", self.sun_absolute),
            ("planet_absolute", self.planet_absolute),
            ("sun_relative", self.sun_relative),
            ("planet_relative", self.planet_relative),
            ("planet_pass", self.planet_pass),
            ("sun_fault", self.sun_fault),
            ("planet_fault", self.planet_fault),
            ("planet_fault_both_flanks", self.planet_fault_both_flanks),
            ("ring_fault", self.ring_fault),
        ]
    }
}

/// Positions of all members in the carrier frame (planet 1 on +y).
#[derive(Debug, Clone, PartialEq)]
pub struct SetPlacement {
    /// Orientation (counter-clockwise rotation of the gear frame) of the sun.
    pub sun: f64,
    /// Orientation of the ring.
    pub ring: f64,
    /// Centre and orientation of each planet.
    pub planets: Vec<(Vec2, f64)>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PlanetarySet {
    pub sun: Gear,
    pub planet: Gear,
    pub ring: Gear,
    /// Planet angles (rad), planet 1 first, counter-clockwise.
    pub planet_angles: Vec<f64>,
    /// Sun drives planet.
    pub sun_planet: GearPair,
    /// Planet drives ring.
    pub planet_ring: GearPair,
    /// Radius of the circle through the planet centres.
    pub carrier_radius: f64,
}

/// How close (in teeth) an angle must be to a valid assembly position.
const ASSEMBLY_TOL: f64 = 1e-6;

impl PlanetarySet {
    pub fn new(
        sun: Gear,
        planet: Gear,
        ring: Gear,
        n_planets: usize,
        planet_angles: Option<Vec<f64>>,
    ) -> Result<Self> {
        for (name, g, want_internal) in [
            ("sun", &sun, false),
            ("planet", &planet, false),
            ("ring", &ring, true),
        ] {
            if g.internal() != want_internal {
                return Err(GeometryError::InvalidParameter {
                    param: "internal",
                    value: g.internal() as u8 as f64,
                    valid: format!(
                        "the {name} gear must be {}",
                        if want_internal {
                            "internal"
                        } else {
                            "external"
                        }
                    ),
                });
            }
        }
        if ring.teeth() <= planet.teeth() + sun.teeth() {
            return Err(GeometryError::InvalidParameter {
                param: "ring.teeth",
                value: ring.teeth() as f64,
                valid: format!(
                    "a ring with {} teeth is too small for a {}-tooth sun and {}-tooth planets",
                    ring.teeth(),
                    sun.teeth(),
                    planet.teeth()
                ),
            });
        }
        if n_planets == 0 || n_planets > 64 {
            return Err(GeometryError::InvalidParameter {
                param: "n_planets",
                value: n_planets as f64,
                valid: "must be an integer in [1, 64]".into(),
            });
        }
        let sun_planet =
            GearPair::new(sun.clone(), planet.clone(), None).map_err(in_pair("sun-planet"))?;
        let a = sun_planet.center_distance;
        // Coaxiality: the ring-planet pair must work at the same centre distance.
        let a_rp = GearPair::new(planet.clone(), ring.clone(), None)
            .map_err(in_pair("ring-planet"))?
            .center_distance;
        let coaxial = (a - a_rp).abs() <= 1e-9 * a;
        if !coaxial {
            let (zs, zp, zr) = (sun.teeth(), planet.teeth(), ring.teeth());
            return Err(GeometryError::Assembly(format!(
                "the sun-planet centre distance {a:.6e} m and the ring-planet centre distance \
                 {a_rp:.6e} m differ, so the set is not coaxial; without profile shift the ring \
                 needs Zs + 2 Zp = {} teeth (ring.teeth = {zr})",
                zs + 2 * zp
            )));
        }
        let planet_ring =
            GearPair::new(planet.clone(), ring.clone(), Some(a)).map_err(in_pair("ring-planet"))?;
        let zsum = (sun.teeth() + ring.teeth()) as f64;
        let angles = match planet_angles {
            None => {
                if (sun.teeth() + ring.teeth()) % n_planets as u32 != 0 {
                    return Err(GeometryError::Assembly(format!(
                        "n_planets = {n_planets} equally spaced planets need (Zs + Zr) / N to be an \
                         integer, but ({} + {}) / {n_planets} = {:.4}; give planet_angles_deg \
                         explicitly (multiples of 360/(Zs+Zr) = {:.4} deg) or change n_planets",
                        sun.teeth(),
                        ring.teeth(),
                        zsum / n_planets as f64,
                        360.0 / zsum
                    )));
                }
                (0..n_planets)
                    .map(|k| 2.0 * PI * k as f64 / n_planets as f64)
                    .collect::<Vec<_>>()
            }
            Some(v) => {
                if v.len() != n_planets {
                    return Err(GeometryError::InvalidParameter {
                        param: "planet_angles_deg",
                        value: v.len() as f64,
                        valid: format!("must hold n_planets = {n_planets} angles"),
                    });
                }
                for (i, &psi) in v.iter().enumerate() {
                    if !psi.is_finite() {
                        return Err(GeometryError::InvalidParameter {
                            param: "planet_angles_deg",
                            value: psi,
                            valid: format!("angle {i} must be finite"),
                        });
                    }
                    let k = (psi - v[0]) * zsum / (2.0 * PI);
                    if (k - k.round()).abs() > ASSEMBLY_TOL {
                        let step = 360.0 / zsum;
                        return Err(GeometryError::Assembly(format!(
                            "planet {} at {:.6} deg cannot be assembled: its angle from planet 1 must \
                             be a multiple of 360/(Zs+Zr) = {step:.6} deg (nearest {:.6} deg)",
                            i + 1,
                            psi.to_degrees(),
                            (v[0].to_degrees() + k.round() * step)
                        )));
                    }
                }
                v
            }
        };
        let set = Self {
            sun,
            planet,
            ring,
            planet_angles: angles,
            sun_planet,
            planet_ring,
            carrier_radius: a,
        };
        set.check_planet_clearance()?;
        Ok(set)
    }

    fn check_planet_clearance(&self) -> Result<()> {
        let tip_d = 2.0 * self.planet.tip_radius;
        let n = self.planet_angles.len();
        for i in 0..n {
            for j in (i + 1)..n {
                let d = (self.planet_angles[j] - self.planet_angles[i]).rem_euclid(2.0 * PI);
                let dist = 2.0 * self.carrier_radius * (0.5 * d).sin().abs();
                if dist <= tip_d {
                    return Err(GeometryError::Assembly(format!(
                        "planets {} and {} collide: their centres are {dist:.6e} m apart but the \
                         planet tip diameter is {tip_d:.6e} m",
                        i + 1,
                        j + 1
                    )));
                }
            }
        }
        Ok(())
    }

    pub fn n_planets(&self) -> usize {
        self.planet_angles.len()
    }

    /// Mesh phases (thesis eqs. 3.1, 3.15). gamma_rs follows from the planet: it
    /// links the sun mesh (its flanks on one side) and the ring mesh (the other side,
    /// diametrically opposite), see docs/validation.md for the derivation and the
    /// equivalence with the thesis's construction (3.3)-(3.15).
    pub fn mesh_phases(&self) -> MeshPhases {
        let (zs, zp, zr) = (
            self.sun.teeth() as f64,
            self.planet.teeth() as f64,
            self.ring.teeth() as f64,
        );
        let psi1 = self.planet_angles[0];
        let frac = |v: f64| {
            let f = v - v.floor();
            // Values a hair below an integer are that integer.
            if !(1e-9..=1.0 - 1e-9).contains(&f) {
                0.0
            } else {
                f
            }
        };
        let sun = self
            .planet_angles
            .iter()
            .map(|&p| frac(zs * (p - psi1) / (2.0 * PI)))
            .collect();
        let ring = self
            .planet_angles
            .iter()
            .map(|&p| frac(-zr * (p - psi1) / (2.0 * PI)))
            .collect();
        let ds = self
            .planet
            .involute_half_angle(self.sun_planet.operating_pitch_radius[1]);
        let dr = self
            .planet
            .involute_half_angle(self.planet_ring.operating_pitch_radius[0]);
        let ring_sun = frac(-zp * (PI + ds + dr) / (2.0 * PI));
        MeshPhases {
            sun,
            ring,
            ring_sun,
        }
    }

    /// Where every member sits when the sun has turned by `sun_rotation` (rad,
    /// counter-clockwise, relative to the carrier) from the instant a tooth pair of
    /// sun-planet mesh 1 passes its pitch point. The sun drives (reducer): the loaded
    /// flanks are the sun's leading flanks and the planets' flanks facing the ring's
    /// relative motion. With zero backlash every mesh touches on both flanks.
    pub fn placement(&self, sun_rotation: f64) -> SetPlacement {
        let (zs, zp, zr) = (
            self.sun.teeth() as f64,
            self.planet.teeth() as f64,
            self.ring.teeth() as f64,
        );
        let [(_, o_sun), (_, o_p1)] = self.sun_planet.placement(sun_rotation);
        // The ring's trailing flank (its gear-frame left flank) passes the ring-planet
        // pitch point gamma_rs sun mesh cycles after the sun mesh does.
        let rw_ring = self.planet_ring.operating_pitch_radius[1];
        let gamma_rs = self.mesh_phases().ring_sun;
        let ring = -self.ring.involute_half_angle(rw_ring)
            - zs / zr * (sun_rotation - gamma_rs * 2.0 * PI / zs);
        let psi1 = self.planet_angles[0];
        let planets = self
            .planet_angles
            .iter()
            .map(|&psi| {
                let d = psi - psi1;
                // Turn the whole set by d, then turn sun and ring back by whole
                // tooth pitches through the planet (assembly condition).
                let ds = -d + 2.0 * PI * (zs * d / (2.0 * PI)).round() / zs;
                let dp = -zs / zp * ds;
                let centre = Vec2::from_angle(0.5 * PI + d) * self.carrier_radius;
                (centre, o_p1 + d + dp)
            })
            .collect();
        SetPlacement {
            sun: o_sun,
            ring,
            planets,
        }
    }

    /// omega_input / omega_output with the third member held.
    pub fn speed_ratio(&self, input: Member, output: Member) -> Result<f64> {
        let (zs, zr) = (self.sun.teeth() as f64, self.ring.teeth() as f64);
        // Willis: (ws - wc) = -(Zr/Zs) (wr - wc). Speeds with the third member at 0.
        let speeds = |fixed: Member| -> (f64, f64, f64) {
            match fixed {
                Member::Ring => (1.0 + zr / zs, 0.0, 1.0),
                Member::Sun => (0.0, 1.0 + zs / zr, 1.0),
                Member::Carrier => (-zr / zs, 1.0, 0.0),
            }
        };
        let fixed = match (input, output) {
            (Member::Sun, Member::Carrier) | (Member::Carrier, Member::Sun) => Member::Ring,
            (Member::Ring, Member::Carrier) | (Member::Carrier, Member::Ring) => Member::Sun,
            (Member::Sun, Member::Ring) | (Member::Ring, Member::Sun) => Member::Carrier,
            _ => {
                return Err(GeometryError::InvalidParameter {
                    param: "output",
                    value: f64::NAN,
                    valid: "input and output must be different members".into(),
                })
            }
        };
        let (s, r, c) = speeds(fixed);
        let w = |m: Member| match m {
            Member::Sun => s,
            Member::Ring => r,
            Member::Carrier => c,
        };
        Ok(w(input) / w(output))
    }

    /// Characteristic orders per carrier revolution, ring held (thesis eqs. 7.1-7.6).
    pub fn orders(&self) -> Orders {
        let (zs, zp, zr) = (
            self.sun.teeth() as f64,
            self.planet.teeth() as f64,
            self.ring.teeth() as f64,
        );
        let n = self.n_planets() as f64;
        Orders {
            carrier: 1.0,
            mesh: zr,
            sun_absolute: (zr + zs) / zs,
            planet_absolute: (zr - zp) / zp,
            sun_relative: zr / zs,
            planet_relative: zr / zp,
            planet_pass: n,
            sun_fault: n * zr / zs,
            planet_fault: zr / zp,
            planet_fault_both_flanks: 2.0 * zr / zp,
            ring_fault: n,
        }
    }
}

/// Names the mesh a pair error comes from ("ring-planet pair: contact ratio ...").
fn in_pair(name: &'static str) -> impl Fn(GeometryError) -> GeometryError {
    move |e| {
        let tag = |s: String| format!("{name} pair: {s}");
        match e {
            GeometryError::InvalidParameter {
                param,
                value,
                valid,
            } => GeometryError::InvalidParameter {
                param,
                value,
                valid: tag(valid),
            },
            GeometryError::Undercut(s) => GeometryError::Undercut(tag(s)),
            GeometryError::PointedTip(s) => GeometryError::PointedTip(tag(s)),
            GeometryError::Interference(s) => GeometryError::Interference(tag(s)),
            GeometryError::ContactRatio { value, detail } => GeometryError::ContactRatio {
                value,
                detail: tag(detail),
            },
            GeometryError::Assembly(s) => GeometryError::Assembly(tag(s)),
        }
    }
}
