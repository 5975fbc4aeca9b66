//! Bad input gives a clear error, never a NaN: degenerate or inverted elements,
//! constraint sets that leave rigid-body motion, non-positive-definite matrices,
//! inconsistent constraints and loads, meshing requests that cannot be met.

use std::sync::Arc;

use gear_fe::assembly::{Constraints, Loads, Pilot};
use gear_fe::element::{Material, PlaneKind};
use gear_fe::geometry::{Gear, GearSpec, Vec2};
use gear_fe::mesh::builder::Grading;
use gear_fe::mesh::shapes::rectangle;
use gear_fe::mesh::{GearMesh, GearMeshOptions, Mesh, PinHoles};
use gear_fe::solve::Model;
use gear_fe::FeError;

fn steel() -> Material {
    Material::plane_stress(206e9, 0.3, 0.01).unwrap()
}

fn plate() -> Mesh {
    rectangle(
        0.0,
        0.0,
        0.04,
        0.02,
        4,
        2,
        Grading::Uniform,
        Grading::Uniform,
    )
    .unwrap()
    .mesh
}

fn model(mesh: Mesh, m: Material, cons: Constraints) -> Result<Model, FeError> {
    Model::new(Arc::new(mesh), m, cons)
}

fn left_edge(mesh: &Mesh) -> Vec<u32> {
    mesh.nodes_where(|p| p.x.abs() < 1e-12)
}

#[test]
fn constraints_leaving_rigid_body_motion_are_reported_with_the_free_modes() {
    let mesh = plate();
    let err = |cons: Constraints| match model(mesh.clone(), steel(), cons) {
        Err(FeError::RigidBodyMotion { count, modes, .. }) => (count, modes),
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("accepted a mechanism"),
    };
    assert_eq!(err(Constraints::new()).0, 3);
    let mut one = Constraints::new();
    one.fix_nodes(&[0]);
    let (c, modes) = err(one);
    assert_eq!(c, 1);
    assert!(modes.contains("rotation"), "{modes}");
    let mut ys = Constraints::new();
    for n in left_edge(&mesh) {
        ys.fix_dof(n, 1, 0.0);
    }
    // u_y held along x = 0 stops neither the x-translation nor the rotation about a
    // point of that line.
    let (c, modes) = err(ys);
    assert!(
        c == 2 && modes.contains("x-translation") && modes.contains("rotation"),
        "{c} {modes}"
    );
    // A hub on a frictionless bearing (revolute pilot) leaves the rotation free.
    let mut rev = Constraints::new();
    rev.add_pilot(Pilot::revolute(Vec2::new(0.0, 0.01), left_edge(&mesh)));
    assert_eq!(err(rev).0, 1);
    // The same pilot on a rotational spring is fine, as is a spring-mounted pilot.
    let mut ok = Constraints::new();
    let mut p = Pilot::revolute(Vec2::new(0.0, 0.01), left_edge(&mesh));
    p.k_rotation = 1e3;
    ok.add_pilot(p);
    assert!(model(mesh.clone(), steel(), ok).is_ok());
    let mut sp = Constraints::new();
    let mut p = Pilot::spring(Vec2::new(0.0, 0.01), left_edge(&mesh), 1e7);
    p.k_rotation = 1e3;
    sp.add_pilot(p);
    assert!(model(mesh, steel(), sp).is_ok());
}

#[test]
fn inverted_and_degenerate_elements_are_refused() {
    let mut cons = Constraints::new();
    let base = plate();
    cons.fix_nodes(&left_edge(&base));
    // Inverted: a node pulled through the element.
    let mut inv = base.clone();
    let corner = inv.elements[0].nodes[2] as usize;
    inv.nodes[corner] = Vec2::new(-0.02, -0.02);
    match model(inv, steel(), cons.clone()) {
        Err(FeError::BadElement { element, what, .. }) => {
            println!("inverted: element {element} {what}")
        }
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("accepted an inverted element"),
    }
    // Degenerate: all nodes of an element on a line.
    let mut deg = base.clone();
    for &n in deg.elements[0].node_ids().to_vec().iter() {
        deg.nodes[n as usize].y = 0.0;
    }
    assert!(matches!(
        model(deg, steel(), cons.clone()),
        Err(FeError::BadElement { .. })
    ));
    // Non-finite coordinates.
    let mut nan = base.clone();
    nan.nodes[3].x = f64::NAN;
    assert!(matches!(model(nan, steel(), cons), Err(FeError::Mesh(_))));
}

#[test]
fn a_non_positive_definite_stiffness_is_reported_not_solved() {
    let mesh = plate();
    let mut cons = Constraints::new();
    cons.fix_nodes(&left_edge(&mesh));
    // Material::new refuses E <= 0; a hand-built one with E < 0 reaches the solver.
    assert!(Material::new(-1.0, 0.3, 0.01, PlaneKind::Stress).is_err());
    let bad = Material {
        youngs_modulus: -206e9,
        poisson_ratio: 0.3,
        thickness: 0.01,
        plane: PlaneKind::Stress,
    };
    let m = model(mesh, bad, cons).unwrap();
    match m.factorize(&m.assemble().unwrap()) {
        Err(FeError::NotPositiveDefinite { pivot }) => println!("pivot {pivot}"),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("factorised an indefinite matrix"),
    }
}

#[test]
fn inconsistent_constraints_and_loads_are_refused() {
    let mesh = plate();
    let n = mesh.n_nodes() as u32;
    let mut c = Constraints::new();
    c.fix_nodes(&[n + 5]);
    assert!(matches!(
        model(mesh.clone(), steel(), c),
        Err(FeError::Constraint(_))
    ));
    let mut c = Constraints::new();
    c.fix_dof(0, 0, 0.0).fix_dof(0, 0, 1e-3);
    assert!(matches!(
        model(mesh.clone(), steel(), c),
        Err(FeError::Constraint(_))
    ));
    let mut c = Constraints::new();
    c.fix_nodes(&left_edge(&mesh));
    c.add_pilot(Pilot::fixed(Vec2::default(), left_edge(&mesh)));
    assert!(matches!(
        model(mesh.clone(), steel(), c),
        Err(FeError::Constraint(_))
    ));
    let mut c = Constraints::new();
    c.fix_nodes(&left_edge(&mesh));
    let m = model(mesh, steel(), c).unwrap();
    let mut l = Loads::new();
    l.force(n, Vec2::new(1.0, 0.0));
    assert!(matches!(m.solve(&l), Err(FeError::Load(_))));
    let mut l = Loads::new();
    l.force(1, Vec2::new(f64::NAN, 0.0));
    assert!(matches!(m.solve(&l), Err(FeError::Load(_))));
    assert!(Material::new(206e9, 0.5, 0.01, PlaneKind::Strain).is_err());
    assert!(Material::new(206e9, 0.3, 0.0, PlaneKind::Stress).is_err());
}

#[test]
fn meshing_requests_that_cannot_be_met_are_refused() {
    let mut s = GearSpec::standard(99, 10e-3, 20.0, true);
    s.addendum_coef = 0.849;
    s.rim_outer_radius = Some(0.533);
    let ring = Gear::new(s).unwrap();
    for level in [0, 9] {
        let r = GearMesh::build(
            &ring,
            &GearMeshOptions {
                level,
                ..Default::default()
            },
        );
        assert!(matches!(
            r,
            Err(FeError::InvalidParameter { param: "level", .. })
        ));
    }
    for d in [0.0, -1e-3, 0.03, f64::NAN] {
        let r = GearMesh::build(
            &ring,
            &GearMeshOptions {
                transition_depth: Some(d),
                ..Default::default()
            },
        );
        assert!(
            matches!(
                r,
                Err(FeError::InvalidParameter {
                    param: "transition_depth",
                    ..
                })
            ),
            "{d}"
        );
    }
    // Holes too large for the thin rim.
    let big = GearMeshOptions {
        pins: Some(PinHoles::equally_spaced(11, 12e-3)),
        ..Default::default()
    };
    assert!(matches!(
        GearMesh::build(&ring, &big),
        Err(FeError::Mesh(_))
    ));
    // Pins so many that the holes overlap.
    let crowded = GearMeshOptions {
        pins: Some(PinHoles::equally_spaced(200, 5e-3)),
        ..Default::default()
    };
    assert!(GearMesh::build(&ring, &crowded).is_err());
    // Pin holes on an external gear.
    let sun = Gear::new(GearSpec::standard(21, 10e-3, 20.0, false)).unwrap();
    let pins = GearMeshOptions {
        pins: Some(PinHoles::equally_spaced(3, 5e-3)),
        ..Default::default()
    };
    assert!(matches!(
        GearMesh::build(&sun, &pins),
        Err(FeError::Mesh(_))
    ));
}

#[test]
fn a_factorisation_over_the_memory_limit_is_refused_before_it_starts() {
    let mesh = plate();
    let mut cons = Constraints::new();
    cons.fix_nodes(&left_edge(&mesh));
    let m = model(mesh, steel(), cons).unwrap();
    let need = m.factorization_bytes();
    // The factor holds at least one value per unknown.
    assert!(
        need >= 8 * m.n_reduced(),
        "{need} bytes for {} unknowns",
        m.n_reduced()
    );
    let k = m.assemble().unwrap();
    match m.clone().with_memory_limit(need - 1).factorize(&k) {
        Err(FeError::MemoryLimit {
            what,
            estimate,
            limit,
        }) => assert!(what.contains("unknowns") && !estimate.is_empty() && !limit.is_empty()),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("factorised beyond the memory limit"),
    }
    assert!(m.with_memory_limit(need).factorize(&k).is_ok());
}
