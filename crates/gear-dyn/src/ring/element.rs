//! The two-node straight Euler–Bernoulli frame element in its local frame.
//!
//! Local x runs along the chord from node 1 to node 2, local y = ẑ × x (towards the
//! ring centre), so the frame is right-handed and the section rotation is θ = dv/dx
//! (counter-clockwise). Local DOFs (u₁, v₁, θ₁, u₂, v₂, θ₂): axial displacement
//! interpolated linearly, transverse displacement by the cubic Hermite functions of
//! thesis eq. 6.10 (N₂, N₃, N₅, N₆), ξ = x/L.

pub(crate) type Mat6 = [[f64; 6]; 6];
pub(crate) type Row6 = [f64; 6];

/// Section and length of one element.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub length: f64,
    /// E·A (N).
    pub axial_rigidity: f64,
    /// E·I (N·m²).
    pub bending_rigidity: f64,
    /// ρ·A (kg/m).
    pub mass_per_length: f64,
}

impl Frame {
    /// Axial part of the stiffness (EA/L on u₁, u₂).
    pub fn stiffness_axial(&self) -> Mat6 {
        let k = self.axial_rigidity / self.length;
        let mut m = [[0.0; 6]; 6];
        m[0][0] = k;
        m[3][3] = k;
        m[0][3] = -k;
        m[3][0] = -k;
        m
    }

    /// Bending part of the stiffness (EI/L³ times the classical 4×4 block on v, θ).
    pub fn stiffness_bending(&self) -> Mat6 {
        let l = self.length;
        let c = self.bending_rigidity / (l * l * l);
        let b = [
            [12.0, 6.0 * l, -12.0, 6.0 * l],
            [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
            [-12.0, -6.0 * l, 12.0, -6.0 * l],
            [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
        ];
        embed_bending(&b, c)
    }

    /// Consistent mass: ρAL/6·[[2, 1], [1, 2]] axially, ρAL/420·(the Hermite block)
    /// transversely. Rotary inertia is left out, as in the thin-ring theory the model
    /// is checked against.
    pub fn mass(&self) -> Mat6 {
        let l = self.length;
        let total = self.mass_per_length * l;
        let b = [
            [156.0, 22.0 * l, 54.0, -13.0 * l],
            [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
            [54.0, 13.0 * l, 156.0, -22.0 * l],
            [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
        ];
        let mut m = embed_bending(&b, total / 420.0);
        m[0][0] = total / 3.0;
        m[3][3] = total / 3.0;
        m[0][3] = total / 6.0;
        m[3][0] = total / 6.0;
        m
    }
}

fn embed_bending(b: &[[f64; 4]; 4], scale: f64) -> Mat6 {
    const IDX: [usize; 4] = [1, 2, 4, 5];
    let mut m = [[0.0; 6]; 6];
    for (i, &p) in IDX.iter().enumerate() {
        for (j, &q) in IDX.iter().enumerate() {
            m[p][q] = scale * b[i][j];
        }
    }
    m
}

/// Interpolation rows at ξ ∈ [0, 1] of an element of length `l`: each row maps the
/// local DOFs to one field value.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ShapeRows {
    /// Axial displacement u(ξ).
    pub axial: Row6,
    /// Transverse displacement v(ξ) (towards the centre).
    pub transverse: Row6,
    /// Section rotation θ(ξ) = dv/dx.
    pub rotation: Row6,
    /// Axial (membrane) strain du/dx.
    pub membrane_strain: Row6,
    /// d²v/dx²: the bending strain at a distance e outwards from the mid-line is
    /// e·d²v/dx² (local y = −e).
    pub curvature: Row6,
}

pub(crate) fn shape_rows(xi: f64, l: f64) -> ShapeRows {
    let (x, x2, x3) = (xi, xi * xi, xi * xi * xi);
    ShapeRows {
        axial: [1.0 - x, 0.0, 0.0, x, 0.0, 0.0],
        transverse: [
            0.0,
            1.0 - 3.0 * x2 + 2.0 * x3,
            l * (x - 2.0 * x2 + x3),
            0.0,
            3.0 * x2 - 2.0 * x3,
            l * (x3 - x2),
        ],
        rotation: [
            0.0,
            6.0 * (x2 - x) / l,
            1.0 - 4.0 * x + 3.0 * x2,
            0.0,
            6.0 * (x - x2) / l,
            3.0 * x2 - 2.0 * x,
        ],
        membrane_strain: [-1.0 / l, 0.0, 0.0, 1.0 / l, 0.0, 0.0],
        curvature: [
            0.0,
            (12.0 * x - 6.0) / (l * l),
            (6.0 * x - 4.0) / l,
            0.0,
            (6.0 - 12.0 * x) / (l * l),
            (6.0 * x - 2.0) / l,
        ],
    }
}

/// a·x + b·y for rows.
pub(crate) fn combine(a: f64, x: &Row6, b: f64, y: &Row6) -> Row6 {
    std::array::from_fn(|i| a * x[i] + b * y[i])
}

/// r·T: a row over local DOFs mapped to the DOFs T transforms from.
pub(crate) fn row_times(r: &Row6, t: &Mat6) -> Row6 {
    std::array::from_fn(|j| (0..6).map(|i| r[i] * t[i][j]).sum())
}

/// Tᵀ·K·T.
pub(crate) fn congruence(k: &Mat6, t: &Mat6) -> Mat6 {
    let mut kt = [[0.0; 6]; 6];
    for i in 0..6 {
        kt[i] = row_times(&k[i], t);
    }
    let mut out = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            out[i][j] = (0..6).map(|p| t[p][i] * kt[p][j]).sum();
        }
    }
    out
}
