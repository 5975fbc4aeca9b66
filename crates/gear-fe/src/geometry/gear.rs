//! A single spur gear: parameters, validation and the exact tooth profile.

use std::f64::consts::PI;

use super::involute::{inv, roll_at_radius, InvoluteFlank};
use super::profile::{Curve, HalfProfile, LinearRelief, RackFillet, Segment, SegmentKind};
use super::vec2::Vec2;
use crate::error::{in_range, positive, GeometryError, Result};

/// Linear tip relief given by the engineer: `amount` (m, normal to the flank at the
/// tip) over `length` (m of roll length along the line of action, ending at the tip).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipRelief {
    pub amount: f64,
    pub length: f64,
}

/// Everything that defines a gear. Lengths in metres, angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct GearSpec {
    pub teeth: u32,
    pub module: f64,
    pub pressure_angle: f64,
    pub face_width: f64,
    pub internal: bool,
    pub addendum_coef: f64,
    pub dedendum_coef: f64,
    /// Cutter tip radius over the module: rack tip round (external) or root fillet arc
    /// (internal).
    pub cutter_tip_radius_coef: f64,
    /// Profile shift coefficient; positive thickens the tooth at the reference circle
    /// for external and internal gears alike (see [`Gear::reference_thickness`]).
    pub profile_shift_coef: f64,
    /// Bore radius of an external gear; `None` gives 0.4 x pitch radius (thesis).
    pub hub_radius: Option<f64>,
    /// Rim outer radius of an internal gear; `None` gives 1.2 x root radius (thesis).
    pub rim_outer_radius: Option<f64>,
    /// Radius of the tip round-off (0: sharp tip corner).
    pub tip_round_radius: f64,
    pub tip_relief: Option<TipRelief>,
}

impl GearSpec {
    /// A standard full-depth gear: addendum 1, dedendum 1.25, cutter tip radius 0.38 m,
    /// no shift, no tip modification.
    pub fn standard(teeth: u32, module: f64, pressure_angle_deg: f64, internal: bool) -> Self {
        Self {
            teeth,
            module,
            pressure_angle: pressure_angle_deg.to_radians(),
            face_width: 17e-3,
            internal,
            addendum_coef: 1.0,
            dedendum_coef: 1.25,
            cutter_tip_radius_coef: 0.38,
            profile_shift_coef: 0.0,
            hub_radius: None,
            rim_outer_radius: None,
            tip_round_radius: 0.0,
            tip_relief: None,
        }
    }
}

/// A validated gear with its derived radii and exact half-tooth profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    pub spec: GearSpec,
    pub pitch_radius: f64,
    pub base_radius: f64,
    /// External: outer radius. Internal: the inner (tip) radius.
    pub tip_radius: f64,
    /// External: root radius. Internal: the outer (root) radius.
    pub root_radius: f64,
    /// Where the involute meets the fillet (usable flank limit).
    pub form_radius: f64,
    /// Hub bore (external) or rim outer circle (internal).
    pub body_radius: f64,
    /// The right flank involute of tooth 0 (unrelieved).
    pub flank: InvoluteFlank,
    pub profile: HalfProfile,
}

fn invalid(param: &'static str, value: f64, valid: impl Into<String>) -> GeometryError {
    GeometryError::InvalidParameter {
        param,
        value,
        valid: valid.into(),
    }
}

impl Gear {
    pub fn new(spec: GearSpec) -> Result<Self> {
        let z = spec.teeth;
        let min_teeth = if spec.internal { 12 } else { 4 };
        if z < min_teeth || z > 10_000 {
            return Err(invalid(
                "teeth",
                z as f64,
                format!("must be an integer in [{min_teeth}, 10000]"),
            ));
        }
        let m = positive("module", spec.module)?;
        let alpha = in_range(
            "pressure_angle_deg",
            spec.pressure_angle.to_degrees(),
            5.0,
            45.0,
        )?
        .to_radians();
        positive("face_width", spec.face_width)?;
        let ha = in_range("addendum_coef", spec.addendum_coef, 0.0, 3.0)?;
        let hf = in_range("dedendum_coef", spec.dedendum_coef, 0.0, 3.0)?;
        let rho_c = in_range(
            "cutter_tip_radius_coef",
            spec.cutter_tip_radius_coef,
            0.0,
            1.0,
        )?;
        let x = in_range("profile_shift_coef", spec.profile_shift_coef, -2.0, 2.0)?;
        if ha <= 0.0 {
            return Err(invalid("addendum_coef", ha, "must be > 0"));
        }
        if hf <= ha - 0.5 {
            return Err(invalid(
                "dedendum_coef",
                hf,
                format!("must exceed addendum_coef - 0.5 = {}", ha - 0.5),
            ));
        }
        let tip_round = in_range("tip_round_radius", spec.tip_round_radius, 0.0, 0.5 * m)?;

        let zf = z as f64;
        let r = 0.5 * m * zf;
        let rb = r * alpha.cos();
        let mut gear = if spec.internal {
            Self::build_internal(&spec, r, rb, m, alpha, ha, hf, rho_c, x)?
        } else {
            Self::build_external(&spec, r, rb, m, alpha, ha, hf, rho_c, x)?
        };
        gear.apply_tip_modifications(tip_round)?;
        gear.set_body()?;
        Ok(gear)
    }

    /// Completes a profile that runs from the root space to the form radius with the
    /// involute up to the tip circle.
    fn from_parts(
        spec: &GearSpec,
        [r, rb, ra, rf]: [f64; 4],
        form_radius: f64,
        flank: InvoluteFlank,
        mut segments: Vec<Segment>,
    ) -> Self {
        segments.push(Segment {
            kind: SegmentKind::Involute,
            curve: Curve::Involute {
                flank: flank.clone(),
                u0: roll_at_radius(rb, form_radius),
                u1: roll_at_radius(rb, ra),
                relief: None,
            },
        });
        Self {
            spec: spec.clone(),
            pitch_radius: r,
            base_radius: rb,
            tip_radius: ra,
            root_radius: rf,
            form_radius,
            body_radius: 0.0,
            flank,
            profile: HalfProfile { segments },
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn build_external(
        spec: &GearSpec,
        r: f64,
        rb: f64,
        m: f64,
        alpha: f64,
        ha: f64,
        hf: f64,
        rho_c: f64,
        x: f64,
    ) -> Result<Self> {
        let z = spec.teeth as f64;
        let (sa, ca, ta) = (alpha.sin(), alpha.cos(), alpha.tan());
        let s = 0.5 * PI * m + 2.0 * x * m * ta;
        let ra = r + (ha + x) * m;
        let rf = r - (hf - x) * m;
        if rf <= 0.0 {
            return Err(invalid(
                "dedendum_coef",
                hf,
                format!("root radius {rf:.6e} m is not positive"),
            ));
        }
        // Rack cutter: tip line depth hf*m below the rack reference line (which sits
        // x*m outside the pitch circle); tip round radius rho.
        let rho = rho_c * m;
        let yc = r + x * m - hf * m + rho;
        let xc = 0.25 * PI * m + hf * m * ta + rho * (1.0 - sa) / ca;
        if xc > 0.5 * PI * m * (1.0 + 1e-12) {
            let max = (0.25 * PI - hf * ta) * ca / (1.0 - sa);
            return Err(invalid(
                "cutter_tip_radius_coef",
                rho_c,
                format!("the rack tip rounds overlap; must be <= {max:.4} for this dedendum and pressure angle"),
            ));
        }
        if r - yc <= 0.0 {
            return Err(invalid(
                "profile_shift_coef",
                x,
                "too large for the cutter: the rack tip-round centre lies outside the pitch circle",
            ));
        }
        // Depth below the pitch line of the lowest point of the straight rack flank.
        let h = (hf - x) * m - rho * (1.0 - sa);
        if h > r * sa * sa {
            let x_min = hf - rho_c * (1.0 - sa) - 0.5 * z * sa * sa;
            return Err(GeometryError::Undercut(format!(
                "teeth = {} with profile_shift_coef = {} is undercut by the rack cutter of \
                 cutter_tip_radius_coef = {} and dedendum_coef = {} (straight flank reaches \
                 {:.4e} m below the pitch line, interference point at {:.4e} m); \
                 use profile_shift_coef >= {x_min:.4}, a larger cutter_tip_radius_coef or more teeth",
                spec.teeth,
                crate::error::g6(x),
                crate::error::g6(rho_c),
                crate::error::g6(hf),
                h,
                r * sa * sa
            )));
        }
        let form_radius = ((h / ta).powi(2) + (r - h).powi(2)).sqrt();
        let flank = InvoluteFlank {
            rb,
            psi_b: s / (2.0 * r) + inv(alpha),
            sigma: -1.0,
        };
        let tip_half_angle = flank.angle_at_radius(ra);
        if tip_half_angle <= 0.0 {
            return Err(GeometryError::PointedTip(format!(
                "tooth thickness at the tip circle is {:.4e} m <= 0; reduce addendum_coef ({ha}) \
                 or profile_shift_coef ({x})",
                2.0 * ra * tip_half_angle
            )));
        }
        if form_radius >= ra {
            return Err(invalid(
                "addendum_coef",
                ha,
                format!("tip radius {ra:.6e} m does not exceed the form radius {form_radius:.6e} m: no involute left"),
            ));
        }
        let fillet = RackFillet { r, xc, yc, rho };
        let psi_root = xc / r; // fillet meets the root circle here
        let mut segments = Vec::new();
        if psi_root < PI / z - 1e-12 {
            segments.push(Segment {
                kind: SegmentKind::RootArc,
                curve: Curve::Arc {
                    center: Vec2::default(),
                    radius: rf,
                    a0: 0.5 * PI - PI / z,
                    a1: 0.5 * PI - psi_root,
                },
            });
        }
        segments.push(Segment {
            kind: SegmentKind::Fillet,
            curve: Curve::Trochoid {
                fillet,
                beta0: 0.5 * PI,
                beta1: alpha,
            },
        });
        Ok(Self::from_parts(
            spec,
            [r, rb, ra, rf],
            form_radius,
            flank,
            segments,
        ))
    }

    #[allow(clippy::too_many_arguments)]
    fn build_internal(
        spec: &GearSpec,
        r: f64,
        rb: f64,
        m: f64,
        alpha: f64,
        ha: f64,
        hf: f64,
        rho_c: f64,
        x: f64,
    ) -> Result<Self> {
        let z = spec.teeth as f64;
        let ta = alpha.tan();
        let e = 0.5 * PI * m - 2.0 * x * m * ta; // space width on the reference circle
        let ra = r - (ha + x) * m;
        let rf = r + (hf - x) * m;
        if ra <= rb {
            return Err(invalid(
                "addendum_coef",
                ha,
                format!(
                    "the internal tip radius {ra:.6e} m lies inside the base circle {rb:.6e} m, \
                     where no involute exists; reduce addendum_coef (or profile_shift_coef)"
                ),
            ));
        }
        let flank = InvoluteFlank {
            rb,
            psi_b: PI / z - e / (2.0 * r) - inv(alpha),
            sigma: 1.0,
        };
        let tip_half_angle = flank.angle_at_radius(ra);
        if tip_half_angle <= 0.0 {
            return Err(GeometryError::PointedTip(format!(
                "internal tooth thickness at the tip circle is {:.4e} m <= 0; reduce \
                 addendum_coef ({ha}) or profile_shift_coef ({x})",
                2.0 * ra * tip_half_angle
            )));
        }
        let space_half_angle_root = PI / z - flank.angle_at_radius(rf);
        if space_half_angle_root <= 0.0 {
            return Err(invalid(
                "dedendum_coef",
                hf,
                "the tooth spaces close before the root circle (pointed space)",
            ));
        }
        let involute_full = Segment {
            kind: SegmentKind::Involute,
            curve: Curve::Involute {
                flank: flank.clone(),
                u0: roll_at_radius(rb, rf),
                u1: roll_at_radius(rb, ra),
                relief: None,
            },
        };
        let rho = rho_c * m;
        let mut segments = Vec::new();
        let form_radius;
        if rho > 0.0 {
            // Fillet arc tangent to the root circle (centre at rf - rho) and to the
            // flank on the space side.
            let t = tangent_circle_param(&involute_full, rho, 1.0, rf - rho).ok_or_else(|| {
                invalid(
                    "cutter_tip_radius_coef",
                    rho_c,
                    "no root fillet arc of this radius fits between the flank and the root circle",
                )
            })?;
            let p = involute_full.point(t);
            let c = p + involute_full.outward_normal(t) * rho;
            let q = c * (rf / c.norm());
            if c.x.atan2(c.y) >= PI / z {
                return Err(invalid(
                    "cutter_tip_radius_coef",
                    rho_c,
                    "the root fillet arcs of neighbouring teeth overlap; reduce the fillet radius",
                ));
            }
            form_radius = p.norm();
            segments.push(Segment {
                kind: SegmentKind::RootArc,
                curve: Curve::Arc {
                    center: Vec2::default(),
                    radius: rf,
                    a0: 0.5 * PI - PI / z,
                    a1: q.angle(),
                },
            });
            segments.push(Segment {
                kind: SegmentKind::Fillet,
                curve: arc_between(c, q, p),
            });
        } else {
            form_radius = rf;
            segments.push(Segment {
                kind: SegmentKind::RootArc,
                curve: Curve::Arc {
                    center: Vec2::default(),
                    radius: rf,
                    a0: 0.5 * PI - PI / z,
                    a1: 0.5 * PI - flank.angle_at_radius(rf),
                },
            });
        }
        Ok(Self::from_parts(
            spec,
            [r, rb, ra, rf],
            form_radius,
            flank,
            segments,
        ))
    }

    /// Adds tip relief, tip round and the tip arc to a profile that ends with the
    /// involute at the tip circle.
    fn apply_tip_modifications(&mut self, tip_round: f64) -> Result<()> {
        let ra = self.tip_radius;
        let rb = self.base_radius;
        let internal = self.spec.internal;
        let mut inv_seg = self
            .profile
            .segments
            .pop()
            .expect("profile ends with the involute");
        if let Some(rel) = self.spec.tip_relief {
            positive("tip_relief.amount", rel.amount)?;
            positive("tip_relief.length", rel.length)?;
            let (u_form, u_tip) = (roll_at_radius(rb, self.form_radius), roll_at_radius(rb, ra));
            let roll_len = rb * (u_tip - u_form).abs();
            if rel.length >= roll_len {
                return Err(invalid(
                    "tip_relief.length",
                    rel.length,
                    format!("must be shorter than the involute's roll length {roll_len:.4e} m"),
                ));
            }
            if rel.amount >= 0.25 * self.spec.module {
                return Err(invalid(
                    "tip_relief.amount",
                    rel.amount,
                    format!(
                        "must be below 0.25 x module = {:.4e} m",
                        0.25 * self.spec.module
                    ),
                ));
            }
            // Roll length runs with u; for internal gears the tip has the smaller u.
            let sign = if internal { -1.0 } else { 1.0 };
            if let Curve::Involute { relief, .. } = &mut inv_seg.curve {
                *relief = Some(LinearRelief {
                    start_roll: rb * u_tip - sign * rel.length,
                    tip_roll: rb * u_tip,
                    amount: rel.amount,
                });
            }
        }
        let mut end = inv_seg.point(1.0);
        if tip_round > 0.0 {
            let target = if internal {
                ra + tip_round
            } else {
                ra - tip_round
            };
            let t = tangent_circle_param(&inv_seg, tip_round, -1.0, target).ok_or_else(|| {
                invalid(
                    "tip_round_radius",
                    tip_round,
                    "no tip round of this radius fits between the flank and the tip circle",
                )
            })?;
            let p = inv_seg.point(t);
            let c = p - inv_seg.outward_normal(t) * tip_round;
            if c.x <= 0.0 {
                return Err(invalid(
                    "tip_round_radius",
                    tip_round,
                    "wider than half the tooth tip; reduce it",
                ));
            }
            let q = c * (ra / c.norm());
            if let Curve::Involute { u0, u1, .. } = &mut inv_seg.curve {
                *u1 = *u0 + (*u1 - *u0) * t;
            }
            self.profile.segments.push(inv_seg);
            self.profile.segments.push(Segment {
                kind: SegmentKind::TipRound,
                curve: arc_between(c, p, q),
            });
            end = q;
        } else {
            self.profile.segments.push(inv_seg);
        }
        if end.x <= 0.0 {
            return Err(GeometryError::PointedTip(
                "the tip relief consumes the whole tooth tip".into(),
            ));
        }
        self.profile.segments.push(Segment {
            kind: SegmentKind::TipArc,
            curve: Curve::Arc {
                center: Vec2::default(),
                radius: ra,
                a0: end.angle(),
                a1: 0.5 * PI,
            },
        });
        Ok(())
    }

    fn set_body(&mut self) -> Result<()> {
        let (r, rf) = (self.pitch_radius, self.root_radius);
        if self.spec.internal {
            let ro = self.spec.rim_outer_radius.unwrap_or(1.2 * rf);
            positive("rim_outer_radius", ro)?;
            if ro <= rf {
                return Err(invalid(
                    "rim_outer_radius",
                    ro,
                    format!("must exceed the root radius {rf:.6e} m"),
                ));
            }
            self.body_radius = ro;
        } else {
            let rh = self.spec.hub_radius.unwrap_or(0.4 * r);
            positive("hub_radius", rh)?;
            if rh >= rf {
                return Err(invalid(
                    "hub_radius",
                    rh,
                    format!("must be smaller than the root radius {rf:.6e} m"),
                ));
            }
            self.body_radius = rh;
        }
        Ok(())
    }

    pub fn teeth(&self) -> u32 {
        self.spec.teeth
    }

    pub fn internal(&self) -> bool {
        self.spec.internal
    }

    /// Angular pitch 2 pi / z.
    pub fn angular_pitch(&self) -> f64 {
        2.0 * PI / self.spec.teeth as f64
    }

    /// Base pitch pi m cos(alpha).
    pub fn base_pitch(&self) -> f64 {
        PI * self.spec.module * self.spec.pressure_angle.cos()
    }

    /// Circular tooth thickness on the reference circle: pi m / 2 + 2 x m tan(alpha).
    pub fn reference_thickness(&self) -> f64 {
        0.5 * PI * self.spec.module
            + 2.0 * self.spec.profile_shift_coef * self.spec.module * self.spec.pressure_angle.tan()
    }

    /// Half tooth angle of the (unrelieved) involute at radius `r`, extended
    /// analytically beyond the active flank.
    pub fn involute_half_angle(&self, r: f64) -> f64 {
        self.flank.angle_at_radius(r)
    }

    /// Circular tooth thickness (arc) at radius `r` on the involute.
    pub fn tooth_thickness_at(&self, r: f64) -> f64 {
        2.0 * r * self.involute_half_angle(r)
    }

    /// Circular space width (arc) at radius `r` on the involute.
    pub fn space_width_at(&self, r: f64) -> f64 {
        r * self.angular_pitch() - self.tooth_thickness_at(r)
    }

    /// Signed depth of point `p` (gear frame, tooth 0 along +y) inside the tooth
    /// material: positive inside, negative outside. Inside the tooth band it is the
    /// arc distance to the nearest flank; outside it the radial distance to the
    /// root / tip circle. The bore of an external gear counts as material: this is a
    /// tooth-contact measure.
    pub fn material_depth(&self, p: Vec2) -> f64 {
        let r = p.norm();
        let (ra, rf) = (self.tip_radius, self.root_radius);
        let pitch = self.angular_pitch();
        let psi = p.x.atan2(p.y);
        let psi_t = (psi - (psi / pitch).round() * pitch).abs();
        if self.spec.internal {
            if r < ra {
                return r - ra;
            }
            if r >= rf {
                return r - rf;
            }
        } else {
            if r > ra {
                return ra - r;
            }
            if r <= rf {
                return rf - r;
            }
        }
        match self.profile.angle_at_radius(r) {
            Some(half) => r * (half - psi_t),
            // Between rf and the lowest flank point only the root arc exists: a
            // point there is in the space unless it is under the fillet start.
            None => -r * (0.5 * pitch - psi_t).abs().min(1.0),
        }
    }

    /// The closed outline of all teeth, counter-clockwise, starting in the middle of
    /// the space before tooth 0; `spacing` is the target point spacing (m).
    pub fn outline(&self, spacing: f64) -> Vec<Vec2> {
        let half = self.profile.sample(spacing, 4);
        let mut tooth: Vec<Vec2> = half.clone();
        // Left half: mirror, traversed from the tip back to the root space.
        tooth.extend(half.iter().rev().skip(1).map(|p| p.mirror_x()));
        tooth.pop(); // the next tooth starts where this one ends
        let z = self.spec.teeth as usize;
        let mut pts = Vec::with_capacity(z * tooth.len() + 1);
        for k in 0..z {
            let a = k as f64 * self.angular_pitch();
            pts.extend(tooth.iter().map(|p| p.rotated(a)));
        }
        pts.push(pts[0]);
        pts
    }

    /// The point on the right-flank fillet of tooth 0 where a tangent inclined at
    /// `angle` (rad) to the tooth centre line touches it (the 30-degree tangent
    /// "German practice" critical section for `angle` = 30 degrees).
    pub fn fillet_tangent_point(&self, angle: f64) -> Result<Vec2> {
        let t = self.fillet_tangent_param(angle)?;
        let fillet = self.profile.segment(SegmentKind::Fillet).expect("checked");
        Ok(fillet.point(t))
    }

    /// Parameter on the fillet segment of [`Self::fillet_tangent_point`].
    pub fn fillet_tangent_param(&self, angle: f64) -> Result<f64> {
        let fillet = self
            .profile
            .segment(SegmentKind::Fillet)
            .ok_or_else(|| invalid("cutter_tip_radius_coef", 0.0, "the gear has no root fillet"))?;
        // Inclination of the tangent to the centre line (+y): 90 deg at the root.
        let incl = |t: f64| {
            let d = fillet.derivative(t);
            (d.y.abs() / d.norm()).clamp(0.0, 1.0).acos()
        };
        let (mut a, mut b) = (0.0, 1.0);
        let (fa, fb) = (incl(a) - angle, incl(b) - angle);
        if fa.signum() == fb.signum() {
            return Err(invalid(
                "angle_deg",
                angle.to_degrees(),
                format!(
                    "the fillet tangent inclination spans only [{:.2}, {:.2}] degrees",
                    incl(1.0).to_degrees().min(incl(0.0).to_degrees()),
                    incl(1.0).to_degrees().max(incl(0.0).to_degrees())
                ),
            ));
        }
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if (incl(m) - angle).signum() == fa.signum() {
                a = m;
            } else {
                b = m;
            }
        }
        Ok(0.5 * (a + b))
    }
}

/// Parameter `t` of `seg` where a circle of radius `rho`, offset along the outward
/// normal by `side*rho` (side = +1 away from the material, -1 into it), has its centre
/// at radius `center_radius`. Bisection on the sign change; `None` if there is none.
fn tangent_circle_param(seg: &Segment, rho: f64, side: f64, center_radius: f64) -> Option<f64> {
    let g = |t: f64| (seg.point(t) + seg.outward_normal(t) * (side * rho)).norm() - center_radius;
    let n = 256;
    let mut prev = g(0.0);
    for k in 1..=n {
        let t1 = k as f64 / n as f64;
        let cur = g(t1);
        if prev == 0.0 {
            return Some((k - 1) as f64 / n as f64);
        }
        if prev.signum() != cur.signum() {
            let (mut a, mut b, mut ga) = ((k - 1) as f64 / n as f64, t1, prev);
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                let gm = g(m);
                if gm.signum() == ga.signum() {
                    a = m;
                    ga = gm;
                } else {
                    b = m;
                }
            }
            return Some(0.5 * (a + b));
        }
        prev = cur;
    }
    None
}

/// The minor circular arc about `c` from `p` to `q`.
fn arc_between(c: Vec2, p: Vec2, q: Vec2) -> Curve {
    let a0 = (p - c).angle();
    let mut d = (q - c).angle() - a0;
    while d > PI {
        d -= 2.0 * PI;
    }
    while d <= -PI {
        d += 2.0 * PI;
    }
    Curve::Arc {
        center: c,
        radius: (p - c).norm(),
        a0,
        a1: a0 + d,
    }
}
