//! Property tests over the geometry and the mesher: any parameter set either builds
//! finite geometry (and a valid mesh) or returns an error; nothing panics or gives NaN.

use gear_fe::geometry::{Gear, GearPair, GearSpec};
use gear_fe::mesh::gear::{GearMesh, GearMeshOptions};
use proptest::prelude::*;

fn spec_strategy() -> impl Strategy<Value = GearSpec> {
    (
        3u32..160,
        1e-4f64..0.05,
        12.0f64..32.0,
        any::<bool>(),
        0.5f64..1.4,
        0.9f64..1.6,
        0.0f64..0.5,
        -0.6f64..0.9,
        0.0f64..0.05,
    )
        .prop_map(|(z, m, a, internal, ha, hf, rho, x, tip)| {
            let mut s = GearSpec::standard(z, m, a, internal);
            s.addendum_coef = ha;
            s.dedendum_coef = hf;
            s.cutter_tip_radius_coef = rho;
            s.profile_shift_coef = x;
            s.tip_round_radius = tip * m;
            s
        })
}

fn finite_gear(g: &Gear) {
    for r in [
        g.pitch_radius,
        g.base_radius,
        g.tip_radius,
        g.root_radius,
        g.form_radius,
        g.body_radius,
    ] {
        assert!(r.is_finite() && r > 0.0, "{r}");
    }
    for p in g.outline(g.spec.module / 8.0) {
        assert!(p.x.is_finite() && p.y.is_finite());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn gears_build_or_fail_cleanly(spec in spec_strategy()) {
        if let Ok(g) = Gear::new(spec) {
            finite_gear(&g);
        }
    }

    #[test]
    fn pairs_build_or_fail_cleanly(z1 in 8u32..60, z2 in 8u32..140, dd in -0.2f64..0.6,
                                   x1 in -0.3f64..0.6, internal in any::<bool>()) {
        let m = 0.004;
        let mut s1 = GearSpec::standard(z1, m, 20.0, false);
        s1.profile_shift_coef = x1;
        let s2 = GearSpec::standard(z2, m, 20.0, internal);
        let (Ok(g1), Ok(g2)) = (Gear::new(s1), Gear::new(s2)) else { return Ok(()) };
        let a0 = if internal { (z2 as f64 - z1 as f64).abs() } else { (z1 + z2) as f64 } * m / 2.0;
        if let Ok(p) = GearPair::new(g1, g2, Some(a0 + dd * m)) {
            prop_assert!(p.contact_ratio >= 1.0 && p.contact_ratio.is_finite());
            prop_assert!(p.backlash() >= -1e-9 * m);
            prop_assert!(p.operating_pressure_angle.is_finite());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn meshes_build_valid_elements_or_fail_cleanly(spec in spec_strategy(), level in 1u32..=3) {
        let Ok(g) = Gear::new(spec) else { return Ok(()) };
        let opts = GearMeshOptions { level, ..GearMeshOptions::default() };
        if let Ok(mesh) = GearMesh::build(&g, &opts) {
            let q = mesh.quality();
            prop_assert!(q.min_jacobian_ratio > 0.0, "inverted element: {}", q.min_jacobian_ratio);
            prop_assert!(q.max_aspect_ratio.is_finite());
            prop_assert!(q.n_dofs > 0);
        }
    }
}
