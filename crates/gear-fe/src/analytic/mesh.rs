//! Time-varying mesh stiffness of a spur pair by the potential-energy method.
//!
//! At driver rotation theta (from the pitch-point position of `GearPair`), tooth
//! pair k sits at s = r_b1 theta - k p_b on the line of action and is in contact on
//! the theoretical path s_A <= s <= s_E. Each pair is a series of springs, Hertz
//! plus both teeth (bending, shear, axial, foundation), and the pairs in contact act
//! in parallel along the line of action with equal deflection (rigid bodies):
//!
//! ```text
//! 1/k_k = 1/k_h + sum_gears (1/k_b + 1/k_s + 1/k_a + 1/k_f),
//! k(theta) = sum_k k_k,  load share of pair k = k_k / k,  K = k r_b1^2
//! ```
//!
//! The Hertz term is the load-independent 1/k_h = 2/(pi L) sum (1 - nu^2)/E (Yang &
//! Lin 1987; 4 (1 - nu^2)/(pi E L) for one material), so the stiffness is linear:
//! it does not depend on the torque.
//!
//! Tooth numbering: tooth j of a gear is the j-th tooth counter-clockwise from its
//! tooth 0 in its own frame; tooth 0 of both gears is the pair at the pitch point at
//! theta = 0 (k = 0). The driver turns counter-clockwise, so pair k holds driver
//! tooth (-k mod z1); the driven tooth is (k mod z2) when it turns clockwise
//! (external pair) and (-k mod z2) when it turns counter-clockwise (internal pair).

use super::error::{positive, Result, StiffnessError};
use super::tooth::{Crack, Material, ToothCompliance, ToothModel};
use crate::geometry::pair::MAX_MESH_CYCLES;
use crate::geometry::GearPair;

/// The analytical model of a pair: both teeth, healthy and (if any) cracked.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticMesh {
    pub pair: GearPair,
    pub width: f64,
    /// Hertz compliance of one tooth pair (m/N, for `width`).
    pub hertz: f64,
    pub teeth: [ToothModel; 2],
    pub cracked: [Option<(u32, ToothModel)>; 2],
}

/// One curve over driver rotation. Tables over (position, tooth pair) are row-major
/// with `pair_index.len()` columns; a pair out of contact has stiffness and load 0
/// and NaN contact coordinates.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshCurve {
    pub angle: Vec<f64>,
    /// Line-of-action stiffness (N/m).
    pub linear: Vec<f64>,
    /// Torsional stiffness at the driver hub, linear x r_b1^2 (N m/rad).
    pub torsional: Vec<f64>,
    pub pairs_in_contact: Vec<u32>,
    /// Tooth-pair index k of each column (k = 0: the pair at the pitch point at 0).
    pub pair_index: Vec<i64>,
    pub driver_tooth: Vec<u32>,
    pub driven_tooth: Vec<u32>,
    pub pair_stiffness: Vec<f64>,
    pub load_sharing: Vec<f64>,
    /// Line-of-action coordinate of each contact (m from the pitch point).
    pub contact_s: Vec<f64>,
    /// Contact point in the pair frame (x, y), m.
    pub contact_point: Vec<[f64; 2]>,
}

impl AnalyticMesh {
    /// Builds the teeth of both gears. `cracks` are (driver, driven); a crack's tooth
    /// number must exist on its gear.
    pub fn new(
        pair: &GearPair,
        materials: [Material; 2],
        cracks: [Option<Crack>; 2],
    ) -> Result<Self> {
        let width = pair.driver.spec.face_width.min(pair.driven.spec.face_width);
        let gears = [&pair.driver, &pair.driven];
        let teeth = [
            ToothModel::new(gears[0], materials[0], width)?,
            ToothModel::new(gears[1], materials[1], width)?,
        ];
        let mut cracked: [Option<(u32, ToothModel)>; 2] = [None, None];
        for i in 0..2 {
            if let Some(c) = &cracks[i] {
                let z = gears[i].teeth();
                if c.tooth >= z {
                    return Err(StiffnessError::Crack(format!(
                        "tooth = {} on the {} gear: must lie in [0, {}]",
                        c.tooth,
                        ["driver", "driven"][i],
                        z - 1
                    )));
                }
                cracked[i] = Some((c.tooth, teeth[i].cracked(gears[i], c)?));
            }
        }
        let hertz = 2.0 / (std::f64::consts::PI * width)
            * materials
                .iter()
                .map(|m| (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus)
                .sum::<f64>();
        Ok(Self {
            pair: pair.clone(),
            width,
            hertz,
            teeth,
            cracked,
        })
    }

    /// Driver and driven tooth numbers of tooth pair `k`. Teeth are numbered in the
    /// order they pass through the mesh (tooth 1 meshes one cycle after tooth 0);
    /// [`GearPair::frame_tooth`] gives their index in the gear's own frame.
    pub fn teeth_of_pair(&self, k: i64) -> [u32; 2] {
        let z1 = self.pair.driver.teeth() as i64;
        let z2 = self.pair.driven.teeth() as i64;
        [k.rem_euclid(z1) as u32, k.rem_euclid(z2) as u32]
    }

    fn tooth(&self, gear: usize, number: u32) -> &ToothModel {
        match &self.cracked[gear] {
            Some((n, t)) if *n == number => t,
            _ => &self.teeth[gear],
        }
    }

    /// Compliances of the driver and driven tooth of pair `k` in contact at `s`.
    pub fn tooth_compliances(&self, k: i64, s: f64) -> Result<[ToothCompliance; 2]> {
        let numbers = self.teeth_of_pair(k);
        let mut out = [ToothCompliance::default(); 2];
        for (i, c) in out.iter_mut().enumerate() {
            let r = self.pair.contact_radius(i, s);
            *c = self.tooth(i, numbers[i]).compliance(r, self.width)?;
        }
        Ok(out)
    }

    /// Stiffness (N/m) of tooth pair `k` in contact at line-of-action coordinate `s`.
    pub fn pair_stiffness(&self, k: i64, s: f64) -> Result<f64> {
        let [c1, c2] = self.tooth_compliances(k, s)?;
        Ok(1.0 / (self.hertz + c1.total() + c2.total()))
    }

    /// The curve at the given driver rotations (rad from the pitch point).
    pub fn curve(&self, angles: &[f64]) -> Result<MeshCurve> {
        self.pair.check_rotations("angle", angles)?;
        let ranges: Vec<(i64, i64)> = angles
            .iter()
            .map(|&a| self.pair.tooth_pairs_in_contact(a))
            .collect();
        let k_min = ranges.iter().map(|r| r.0).min().expect("non-empty");
        let k_max = ranges.iter().map(|r| r.1).max().expect("non-empty");
        let pair_index: Vec<i64> = (k_min..=k_max).collect();
        let ncol = pair_index.len();
        let npos = angles.len();
        check_tables("the analytic stiffness curve", npos, ncol)?;
        let rb1 = self.pair.driver.base_radius;
        let pb = self.pair.base_pitch();
        let mut out = MeshCurve {
            angle: angles.to_vec(),
            linear: vec![0.0; npos],
            torsional: vec![0.0; npos],
            pairs_in_contact: vec![0; npos],
            driver_tooth: pair_index
                .iter()
                .map(|&k| self.teeth_of_pair(k)[0])
                .collect(),
            driven_tooth: pair_index
                .iter()
                .map(|&k| self.teeth_of_pair(k)[1])
                .collect(),
            pair_index,
            pair_stiffness: table(npos * ncol, 0.0)?,
            load_sharing: table(npos * ncol, 0.0)?,
            contact_s: table(npos * ncol, f64::NAN)?,
            contact_point: table(npos * ncol, [f64::NAN; 2])?,
        };
        for (p, (&theta, &(lo, hi))) in angles.iter().zip(&ranges).enumerate() {
            let mut total = 0.0;
            for k in lo..=hi {
                let s = rb1 * theta - k as f64 * pb;
                let kk = self.pair_stiffness(k, s)?;
                let col = (k - k_min) as usize;
                out.pair_stiffness[p * ncol + col] = kk;
                out.contact_s[p * ncol + col] = s;
                let q = self.pair.point_on_line_of_action(s);
                out.contact_point[p * ncol + col] = [q.x, q.y];
                total += kk;
            }
            if total <= 0.0 {
                return Err(StiffnessError::Unsupported(format!(
                    "no tooth pair in contact at driver angle {theta:e} rad"
                )));
            }
            for k in lo..=hi {
                let col = (k - k_min) as usize;
                out.load_sharing[p * ncol + col] = out.pair_stiffness[p * ncol + col] / total;
            }
            out.pairs_in_contact[p] = (hi - lo + 1) as u32;
            out.linear[p] = total;
            out.torsional[p] = total * rb1 * rb1;
        }
        Ok(out)
    }
}

/// Driver rotations of `positions` equal steps over `cycles` mesh cycles, starting at
/// the pitch point and excluding the end (so that the samples are periodic).
pub fn mesh_angles(pair: &GearPair, positions: usize, cycles: f64) -> Result<Vec<f64>> {
    if positions == 0 {
        return Err(StiffnessError::InvalidParameter {
            param: "positions",
            value: 0.0,
            valid: "must be >= 1".into(),
        });
    }
    positive("cycles", cycles)?;
    if cycles > MAX_MESH_CYCLES {
        return Err(StiffnessError::InvalidParameter {
            param: "cycles",
            value: cycles,
            valid: format!(
                "must be <= {} (beyond it the contact coordinate is lost to round-off)",
                crate::error::g6(MAX_MESH_CYCLES)
            ),
        });
    }
    let span = cycles * pair.mesh_cycle();
    Ok((0..positions)
        .map(|i| span * i as f64 / positions as f64)
        .collect())
}

/// Bytes per (position, tooth pair) cell of a stiffness curve with the copies made on
/// the way to Python: four f64 tables, the contact points (two f64) and the contact
/// forces computed from the load shares.
const CURVE_BYTES_PER_CELL: usize = 8 * 8;

/// Refuses a curve whose (position, tooth pair) tables would not fit in memory: the
/// pairs grow with the number of mesh cycles, so a long window at many positions asks
/// for positions × cycles cells before any stiffness is computed.
pub fn check_tables(what: &str, positions: usize, pairs: usize) -> Result<()> {
    use crate::solve::memory::{human, memory_limit};
    let bytes = positions
        .saturating_mul(pairs)
        .saturating_mul(CURVE_BYTES_PER_CELL);
    let limit = memory_limit().map_err(|e| StiffnessError::Resource(e.to_string()))?;
    if bytes > limit {
        return Err(StiffnessError::Resource(format!(
            "{what} ({positions} positions x {pairs} tooth pairs) needs about {}, more than \
             the memory limit of {} (OXGEAR_MAX_MEMORY, default 3/4 of the physical memory): \
             use fewer positions or fewer cycles",
            human(bytes),
            human(limit)
        )));
    }
    Ok(())
}

/// A table of `cells` copies of `fill`, allocated fallibly: running out of memory (the
/// estimate of [`check_tables`] passed, but other allocations hold the rest) is an
/// error the caller sees, not an abort of the process.
pub fn table<T: Clone>(cells: usize, fill: T) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(cells).map_err(|_| {
        StiffnessError::Resource(format!(
            "a stiffness table of {cells} cells could not be allocated: use fewer positions \
             or fewer cycles"
        ))
    })?;
    v.resize(cells, fill);
    Ok(v)
}
