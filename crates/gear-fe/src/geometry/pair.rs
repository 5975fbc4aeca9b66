//! Kinematics of a meshing spur pair (external, or internal with one ring gear).
//!
//! Pair frame: the driver's centre is at the origin and the pitch point P at
//! (0, r'_driver) on +y. The driven centre is at (0, a) for an external pair, at
//! (0, -a) when the driver is the pinion of an internal pair and at (0, a) when the
//! driver is the ring. The driver turns counter-clockwise; at driver position
//! theta = 0 the driving flank of driver tooth 0 passes through P.
//!
//! Contact points are located by their coordinate `s` on the line of action,
//! measured from P in the direction the contact travels (s = r_b,driver * theta for
//! tooth 0). Contact runs from s_A (tip of the driven gear) to s_E (tip of the driver).

use std::f64::consts::PI;

use super::gear::Gear;
use super::involute::{inv, pressure_angle_at};
use super::vec2::Vec2;
use crate::error::{positive, GeometryError, Result};

#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    pub driver: Gear,
    pub driven: Gear,
    pub internal: bool,
    /// Operating centre distance (m).
    pub center_distance: f64,
    /// (r1 + r2) for external, |r2 - r1| for internal pairs.
    pub standard_center_distance: f64,
    /// Centre distance at which the backlash is zero.
    pub zero_backlash_center_distance: f64,
    pub operating_pressure_angle: f64,
    /// Operating pitch radii [driver, driven].
    pub operating_pitch_radius: [f64; 2],
    /// Line-of-action coordinates of the tangent points on the base circles.
    pub tangent_point: [f64; 2],
    /// Start (tip of driven) and end (tip of driver) of the path of contact.
    pub path: [f64; 2],
    pub contact_ratio: f64,
}

/// Relative tolerance on base-pitch equality and coaxiality.
const REL_TOL: f64 = 1e-9;

impl GearPair {
    /// Builds and checks a pair; `center_distance = None` means the zero-backlash
    /// operating centre distance.
    pub fn new(driver: Gear, driven: Gear, center_distance: Option<f64>) -> Result<Self> {
        if driver.internal() && driven.internal() {
            return Err(GeometryError::Interference(
                "two internal gears cannot mesh: one gear of the pair must be external".into(),
            ));
        }
        let internal = driver.internal() || driven.internal();
        let (pb1, pb2) = (driver.base_pitch(), driven.base_pitch());
        if (pb1 - pb2).abs() > REL_TOL * pb1 {
            return Err(GeometryError::InvalidParameter {
                param: "module",
                value: driven.spec.module,
                valid: format!(
                    "the base pitches differ ({pb1:.6e} m vs {pb2:.6e} m): module x cos(pressure angle) must match"
                ),
            });
        }
        let (r1, r2) = (driver.pitch_radius, driven.pitch_radius);
        if internal {
            let (ring, pinion) = if driver.internal() {
                (&driver, &driven)
            } else {
                (&driven, &driver)
            };
            if ring.teeth() <= pinion.teeth() {
                return Err(GeometryError::InvalidParameter {
                    param: "teeth",
                    value: ring.teeth() as f64,
                    valid: format!(
                        "the ring gear must have more teeth than the external gear inside it ({})",
                        pinion.teeth()
                    ),
                });
            }
        }
        let standard = if internal { (r2 - r1).abs() } else { r1 + r2 };
        let mut pair = Self {
            driver,
            driven,
            internal,
            center_distance: standard,
            standard_center_distance: standard,
            zero_backlash_center_distance: standard,
            operating_pressure_angle: 0.0,
            operating_pitch_radius: [r1, r2],
            tangent_point: [0.0; 2],
            path: [0.0; 2],
            contact_ratio: 0.0,
        };
        pair.zero_backlash_center_distance = pair.solve_zero_backlash()?;
        let a = match center_distance {
            None => pair.zero_backlash_center_distance,
            Some(a) => positive("center_distance", a)?,
        };
        pair.set_center_distance(a)?;
        pair.check_overlap()?;
        pair.check_clearance()?;
        pair.check_active_profiles()?;
        pair.check_rotating_overlap()?;
        Ok(pair)
    }

    /// Sum (external) or difference (internal) of the base radii.
    fn base_sum(&self) -> f64 {
        let (b1, b2) = (self.driver.base_radius, self.driven.base_radius);
        if self.internal {
            (b2 - b1).abs()
        } else {
            b1 + b2
        }
    }

    /// Circumferential backlash on the operating pitch circle at centre distance `a`.
    pub fn backlash_at(&self, a: f64) -> f64 {
        let cos_w = self.base_sum() / a;
        let rp = |g: &Gear| g.base_radius / cos_w;
        let (g1, g2) = (&self.driver, &self.driven);
        let pitch = 2.0 * PI * rp(g1) / g1.teeth() as f64;
        if self.internal {
            let (ring, pinion) = if g1.internal() { (g1, g2) } else { (g2, g1) };
            ring.space_width_at(rp(ring)) - pinion.tooth_thickness_at(rp(pinion))
        } else {
            pitch - g1.tooth_thickness_at(rp(g1)) - g2.tooth_thickness_at(rp(g2))
        }
    }

    /// Circumferential backlash at the operating centre distance (m, on the driver's
    /// operating pitch circle).
    pub fn backlash(&self) -> f64 {
        self.backlash_at(self.center_distance)
    }

    fn solve_zero_backlash(&self) -> Result<f64> {
        let lo_limit = self.base_sum() * (1.0 + 1e-9);
        let a0 = self.standard_center_distance.max(lo_limit * 1.0001);
        let f = |a: f64| self.backlash_at(a);
        // Backlash grows with a for external pairs and shrinks for internal ones.
        let (mut lo, mut hi) = (lo_limit, a0);
        let sign = if self.internal { -1.0 } else { 1.0 };
        let g = |a: f64| sign * f(a);
        let mut k = 0;
        while g(hi) < 0.0 {
            hi *= 1.05;
            k += 1;
            if k > 200 {
                return Err(GeometryError::Interference(
                    "no centre distance gives non-negative backlash: the teeth are too thick"
                        .into(),
                ));
            }
        }
        if g(lo) > 0.0 {
            return Err(GeometryError::Interference(
                "the teeth are too thin to close the backlash at any centre distance".into(),
            ));
        }
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if g(m) < 0.0 {
                lo = m;
            } else {
                hi = m;
            }
            if hi - lo < 1e-15 * hi {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    fn set_center_distance(&mut self, a: f64) -> Result<()> {
        let bsum = self.base_sum();
        if a <= bsum {
            return Err(GeometryError::InvalidParameter {
                param: "center_distance",
                value: a,
                valid: format!(
                    "must exceed the base-radius {} {bsum:.6e} m",
                    if self.internal { "difference" } else { "sum" }
                ),
            });
        }
        let alpha_w = (bsum / a).acos();
        let tw = alpha_w.tan();
        self.center_distance = a;
        self.operating_pressure_angle = alpha_w;
        let (g1, g2) = (&self.driver, &self.driven);
        self.operating_pitch_radius = [
            g1.base_radius / alpha_w.cos(),
            g2.base_radius / alpha_w.cos(),
        ];
        // Signed positions of the tangent points T1, T2 on the line of action.
        let k1 = if g1.internal() { 1.0 } else { -1.0 };
        let k2 = if !self.internal || g1.internal() {
            1.0
        } else {
            -1.0
        };
        self.tangent_point = [k1 * g1.base_radius * tw, k2 * g2.base_radius * tw];
        // Length of the path from P to where a gear's tip circle cuts the line.
        let tip_path = |g: &Gear| {
            let d = (g.tip_radius.powi(2) - g.base_radius.powi(2)).sqrt();
            if g.internal() {
                g.base_radius * tw - d
            } else {
                d - g.base_radius * tw
            }
        };
        self.path = [-tip_path(g2), tip_path(g1)];
        self.contact_ratio = (self.path[1] - self.path[0]) / self.base_pitch();
        if self.contact_ratio < 1.0 {
            return Err(GeometryError::ContactRatio {
                value: self.contact_ratio,
                detail: format!(
                    "at center_distance = {a:.6e} m the path of contact ({:.4e} m) is shorter than \
                     the base pitch ({:.4e} m); reduce the centre distance or raise the addenda",
                    self.path[1] - self.path[0],
                    self.base_pitch()
                ),
            });
        }
        Ok(())
    }

    fn check_overlap(&self) -> Result<()> {
        let j = self.backlash();
        let tol = 1e-9 * self.driver.spec.module;
        if j < -tol {
            let a0 = self.zero_backlash_center_distance;
            return Err(GeometryError::Interference(format!(
                "center_distance = {:.6e} m makes the teeth overlap (backlash {j:.3e} m); the \
                 zero-backlash centre distance is {a0:.6e} m and the centre distance must be {} it",
                self.center_distance,
                if self.internal { "at most" } else { "at least" }
            )));
        }
        Ok(())
    }

    fn check_clearance(&self) -> Result<()> {
        let a = self.center_distance;
        let (g1, g2) = (&self.driver, &self.driven);
        let name = |g: &Gear| {
            if g.internal() {
                "ring"
            } else if std::ptr::eq(g, g1) {
                "driver"
            } else {
                "driven"
            }
        };
        let mut checks: Vec<(f64, &Gear, &Gear)> = Vec::new();
        if self.internal {
            let (ring, pin) = if g1.internal() { (g1, g2) } else { (g2, g1) };
            checks.push((ring.root_radius - (a + pin.tip_radius), pin, ring));
            checks.push((ring.tip_radius - (a + pin.root_radius), ring, pin));
        } else {
            checks.push((a - g1.tip_radius - g2.root_radius, g1, g2));
            checks.push((a - g2.tip_radius - g1.root_radius, g2, g1));
        }
        for (c, tip, root) in checks {
            if c <= 0.0 {
                return Err(GeometryError::Interference(format!(
                    "the tip circle of the {} gear ({} teeth, {:.6e} m) reaches the root circle of \
                     the {} gear ({:.6e} m): radial clearance {c:.3e} m <= 0; reduce addendum_coef \
                     or increase dedendum_coef",
                    name(tip),
                    tip.teeth(),
                    tip.tip_radius,
                    name(root),
                    root.root_radius
                )));
            }
        }
        Ok(())
    }

    /// Radius of the contact point at line-of-action coordinate `s` on gear `i`.
    pub fn contact_radius(&self, i: usize, s: f64) -> f64 {
        let g = if i == 0 { &self.driver } else { &self.driven };
        (g.base_radius.powi(2) + (s - self.tangent_point[i]).powi(2)).sqrt()
    }

    fn check_active_profiles(&self) -> Result<()> {
        let [sa, se] = self.path;
        for (i, g) in [&self.driver, &self.driven].into_iter().enumerate() {
            let t = self.tangent_point[i];
            let (ra, re) = (self.contact_radius(i, sa), self.contact_radius(i, se));
            let role = if i == 0 { "driver" } else { "driven" };
            let other = if i == 0 { "driven" } else { "driver" };
            if g.internal() {
                let r_max = ra.max(re);
                if r_max > g.form_radius * (1.0 + 1e-12) {
                    return Err(GeometryError::Interference(format!(
                        "the tip of the {other} gear contacts the {role} ring gear at radius {r_max:.6e} m, \
                         beyond the end of its involute (form radius {:.6e} m): the tip digs into the \
                         ring's root fillet; reduce the {other} gear's addendum_coef",
                        g.form_radius
                    )));
                }
            } else {
                let r_min = if (sa..=se).contains(&t) {
                    g.base_radius
                } else {
                    ra.min(re)
                };
                if r_min < g.form_radius * (1.0 - 1e-12) {
                    return Err(GeometryError::Interference(format!(
                        "involute interference: the tip of the {other} gear contacts the {role} gear \
                         ({} teeth) at radius {r_min:.6e} m, below its form radius {:.6e} m (start of \
                         the involute); reduce the {other} gear's addendum_coef or shift the {role} \
                         gear's profile positively",
                        g.teeth(),
                        g.form_radius
                    )));
                }
            }
        }
        Ok(())
    }

    /// Index, in gear `gear`'s own frame (tooth k's centre line at k x 2 pi / z
    /// counter-clockwise from tooth 0), of the `n`-th tooth to pass through the mesh
    /// after tooth 0. The driver turns counter-clockwise, so its next tooth comes from
    /// the clockwise side; an external driven gear turns clockwise, a driven ring
    /// counter-clockwise.
    pub fn frame_tooth(&self, gear: usize, n: i64) -> u32 {
        let g = if gear == 0 {
            &self.driver
        } else {
            &self.driven
        };
        let counter_clockwise = gear == 0 || self.internal;
        let k = if counter_clockwise { -n } else { n };
        k.rem_euclid(g.teeth() as i64) as u32
    }

    /// Driver rotation per mesh cycle (rad).
    pub fn mesh_cycle(&self) -> f64 {
        self.driver.angular_pitch()
    }

    /// Checks the driver rotations of a stiffness curve (see [`check_rotations`]).
    pub fn check_rotations(&self, param: &'static str, angles: &[f64]) -> Result<()> {
        check_rotations(param, angles, self.mesh_cycle())
    }

    pub fn base_pitch(&self) -> f64 {
        self.driver.base_pitch()
    }

    /// Speed ratio |omega_driven / omega_driver| = z1 / z2.
    pub fn ratio(&self) -> f64 {
        self.driver.teeth() as f64 / self.driven.teeth() as f64
    }

    /// The contact ratio as the thesis's MATLAB code computes it: the path length
    /// over pi m cos(alpha') (operating instead of generating pressure angle in the
    /// base pitch). Not a standard quantity; kept to reproduce thesis Chapter 4.
    pub fn contact_ratio_thesis_code(&self) -> f64 {
        (self.path[1] - self.path[0])
            / (PI * self.driver.spec.module * self.operating_pressure_angle.cos())
    }

    /// Driver rotation (from the pitch-point position) at which tooth 0 enters and
    /// leaves contact.
    pub fn contact_roll_limits(&self) -> [f64; 2] {
        let rb = self.driver.base_radius;
        [self.path[0] / rb, self.path[1] / rb]
    }

    /// The single-tooth-contact interval of driver rotation nearest the pitch point,
    /// `None` when the contact ratio is 2 or more.
    pub fn single_contact_zone(&self) -> Option<[f64; 2]> {
        let pb = self.base_pitch();
        let (lo, hi) = (self.path[1] - pb, self.path[0] + pb);
        if hi <= lo {
            return None;
        }
        let rb = self.driver.base_radius;
        Some([lo / rb, hi / rb])
    }

    /// Number of tooth pairs on the theoretical path at driver rotation `theta`.
    pub fn pairs_in_contact(&self, theta: f64) -> usize {
        let (k_lo, k_hi) = self.tooth_pairs_in_contact(theta);
        (k_hi - k_lo + 1).max(0) as usize
    }

    /// First and last index k of the tooth pairs on the theoretical path at driver
    /// rotation `theta`; pair k (k > 0 follows pair 0) sits at s = r_b1 theta - k p_b.
    pub fn tooth_pairs_in_contact(&self, theta: f64) -> (i64, i64) {
        let pb = self.base_pitch();
        let s0 = self.driver.base_radius * theta;
        let [sa, se] = self.path;
        (
            ((s0 - se) / pb).ceil() as i64,
            ((s0 - sa) / pb).floor() as i64,
        )
    }

    /// Unit vector along the line of action in the direction contact travels.
    ///
    /// The driving flank of a counter-clockwise external (or pinion) driver is its
    /// left flank, whose normals touch the base circle on the +x side of the pitch
    /// point, so contact runs up and to the left; a ring driver pushes with its left
    /// flank towards its own tangent point on the -x side.
    pub fn line_of_action_direction(&self) -> Vec2 {
        let a = self.operating_pressure_angle;
        if self.driver.internal() {
            Vec2::new(-a.cos(), -a.sin())
        } else {
            Vec2::new(-a.cos(), a.sin())
        }
    }

    /// Pair-frame point at line-of-action coordinate `s`.
    pub fn point_on_line_of_action(&self, s: f64) -> Vec2 {
        Vec2::new(0.0, self.operating_pitch_radius[0]) + self.line_of_action_direction() * s
    }

    /// Centre and orientation (counter-clockwise rotation of the gear frame) of the
    /// driver and the driven gear at driver position `theta` (rad from the pitch
    /// point).
    pub fn placement(&self, theta: f64) -> [(Vec2, f64); 2] {
        let a = self.center_distance;
        let [rw1, rw2] = self.operating_pitch_radius;
        let (g1, g2) = (&self.driver, &self.driven);
        let u = self.ratio();
        let h1 = g1.involute_half_angle(rw1);
        let h2 = g2.involute_half_angle(rw2);
        if !self.internal {
            [
                (Vec2::default(), -h1 + theta),
                (Vec2::new(0.0, a), PI - h2 - u * theta),
            ]
        } else if !g1.internal() {
            [
                (Vec2::default(), -h1 + theta),
                (Vec2::new(0.0, -a), h2 + u * theta),
            ]
        } else {
            [
                (Vec2::default(), -h1 + theta),
                (Vec2::new(0.0, a), h2 + u * theta),
            ]
        }
    }

    /// Rigid conjugate rotation over one mesh cycle must not press any tooth point of
    /// one gear into the other: catches tip fouling of internal pairs and any fillet
    /// interference that the path-of-contact checks cannot see.
    fn check_rotating_overlap(&self) -> Result<()> {
        let m = self.driver.spec.module;
        let tol = 1e-6 * m;
        let gears = [&self.driver, &self.driven];
        let outlines: Vec<Vec<Vec2>> = gears.iter().map(|g| g.outline(m / 40.0)).collect();
        let steps = 96;
        for k in 0..steps {
            let theta = self.mesh_cycle() * k as f64 / steps as f64;
            let place = self.placement(theta);
            for (i, j) in [(0usize, 1usize), (1, 0)] {
                let (ci, oi) = place[i];
                let (cj, oj) = place[j];
                // One rotation maps gear i's frame straight into gear j's frame.
                let (sn, cs) = (oi - oj).sin_cos();
                let offset = (ci - cj).rotated(-oj);
                let reach = gears[j].tip_radius;
                let reach2 = reach * reach;
                for p in &outlines[i] {
                    let local = Vec2::new(cs * p.x - sn * p.y, sn * p.x + cs * p.y) + offset;
                    let r2 = local.dot(local);
                    let near = if gears[j].internal() {
                        r2 >= reach2
                    } else {
                        r2 <= reach2
                    };
                    if !near {
                        continue;
                    }
                    let depth = gears[j].material_depth(local);
                    if depth > tol {
                        let part = if (p.norm() > gears[i].pitch_radius) != gears[i].internal() {
                            "tip"
                        } else {
                            "root"
                        };
                        return Err(GeometryError::Interference(format!(
                            "in rotation the {part} region of the {} gear ({} teeth) cuts {depth:.3e} m \
                             into the teeth of the {} gear ({} teeth) at driver angle {:.4} deg: the \
                             gears cannot turn together (tip interference); reduce the addenda, \
                             change the tooth numbers or apply profile shift",
                            if i == 0 { "driver" } else { "driven" },
                            gears[i].teeth(),
                            if j == 0 { "driver" } else { "driven" },
                            gears[j].teeth(),
                            theta.to_degrees()
                        )));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Operating pressure angle for a centre distance, for external pairs: a helper for
/// the dynamics (thesis eq. 4.18): acos((rb1 + rb2) / a).
pub fn operating_pressure_angle(rb_sum: f64, a: f64) -> f64 {
    pressure_angle_at(rb_sum, a)
}

/// Involute-function form of the zero-backlash condition for external pairs,
/// inv(alpha') = inv(alpha) + 2 tan(alpha) (x1 + x2) / (z1 + z2).
pub fn zero_backlash_inv(alpha: f64, x_sum: f64, z_sum: f64) -> f64 {
    inv(alpha) + 2.0 * alpha.tan() * x_sum / z_sum
}

/// Largest rotation a stiffness curve may span, in mesh cycles from the pitch-point
/// position. The contact coordinate of tooth pair k is r_b·θ − k·p_b: at 10⁶ cycles the
/// round-off of that difference is about 10⁻¹⁰ of a base pitch, beyond it the contact
/// point (and the tooth-pair tables, one column per cycle) would be meaningless.
pub const MAX_MESH_CYCLES: f64 = 1e6;

/// Checks the rotations (rad) of a stiffness curve: at least one, every one finite
/// and within [`MAX_MESH_CYCLES`] mesh cycles (of `mesh_cycle` rad) of the pitch point.
pub fn check_rotations(param: &'static str, angles: &[f64], mesh_cycle: f64) -> Result<()> {
    if angles.is_empty() {
        return Err(GeometryError::InvalidParameter {
            param: "positions",
            value: 0.0,
            valid: "must be >= 1".into(),
        });
    }
    let limit = MAX_MESH_CYCLES * mesh_cycle;
    match angles.iter().find(|a| !(a.is_finite() && a.abs() <= limit)) {
        None => Ok(()),
        Some(&a) => Err(GeometryError::InvalidParameter {
            param,
            value: a,
            valid: format!(
                "rotations (rad) must be finite and within {} mesh cycles ({} rad) of the \
                 pitch point, i.e. cycles <= {}",
                crate::error::g6(MAX_MESH_CYCLES),
                crate::error::g6(limit),
                crate::error::g6(MAX_MESH_CYCLES)
            ),
        }),
    }
}
