//! Issue 17: a URDF box given as an STL mesh touches the ring face where the primitive box
//! does. The colliders are the plant loader's (`erector::plant::collider_shape`), the ring
//! is the scene's (its convex sector pieces as one compound on a fixed body, as the plant
//! builds it), the engine is configured as a run is (`Sim` defaults), and the box collider
//! is inserted before the ring, as the plant inserts the robot's before the scene's.
//!
//! Tolerance 1e-6 m (and 1e-6 on unit normals): the STL stores its vertices in f32, exact
//! here (±0.5 m times an f64 scale), and the two shapes go through different parry paths
//! (a cuboid against a convex polyhedron; each triangle against it, with the internal-edge
//! fix), which agree to round-off (1e-15 m seen); 1e-6 m is far above that and 500 times
//! below the engine's allowed penetration (0.5 mm), so a wrong vertex, scale, origin or
//! winding (all mm or more) fails it.
use erector::model::{self, Iso, LoadOptions, RobotDescription, Shape};
use erector::plant::collider_shape;
use erector::plant::world::World;
use erector::scenario::Scenario;
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

const URDF_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf");
const TOL: f64 = 1e-6;
/// How far the box is pushed into the face (m).
const DEPTH: f64 = 3e-4;

/// The collision shape of a one-link robot whose collision is `geometry`.
fn link_shape(geometry: &str) -> Shape {
    let text = format!(
        r#"<robot name="r"><link name="box"><inertial><mass value="1"/>
          <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
          <collision><geometry>{geometry}</geometry></collision></link></robot>"#
    );
    let opts = LoadOptions {
        urdf_dir: Some(URDF_DIR.into()),
        ..Default::default()
    };
    let d = RobotDescription::from_urdf_with(&model::parse_urdf(&text).unwrap(), &opts).unwrap();
    d.links[0].collision[0].shape.clone()
}

/// The paper's ring (its misalignment included), for a segment starting at the origin.
fn paper_ring() -> (Scenario, erector::scene::RingGeometry) {
    let sc = Scenario::default_named("mesh_contact");
    let sector = erector::scene::Sector::from_segment(&sc.segment);
    let ring = erector::scene::ring(&sc.ring, &sector, sc.segment.pieces, 0.0, &Iso::identity());
    (sc, ring)
}

/// A contact point on the box (box frame) and its distance (m, < 0 inside).
type BoxPoint = (Vector3<f64>, f64);

/// The touching contacts (distance <= 0) of a box collider held at `pose` with the ring, as
/// the engine's narrow phase finds them in a step: each point on the box (box frame) with
/// its distance, and the pair's normal (W).
fn contacts(s: &Shape, pose: &Iso) -> (Vec<BoxPoint>, Vec<Vector3<f64>>) {
    let (sc, ring) = paper_ring();
    let mut w = World::new(sc.sim.dt_s);
    w.configure(&sc.sim);
    let body = w
        .bodies
        .insert(RigidBodyBuilder::kinematic_position_based().pose((*pose).into()));
    let (shape, local) = collider_shape(s);
    // a kinematic body against a fixed one: contacts computed, nothing moves
    let box_col = ColliderBuilder::new(shape)
        .position(local.into())
        .active_collision_types(ActiveCollisionTypes::all());
    let box_h = w.colliders.insert_with_parent(box_col, body, &mut w.bodies);
    let ring_body = w
        .bodies
        .insert(RigidBodyBuilder::fixed().pose(ring.X_WR.into()));
    let ring_col = ColliderBuilder::new(ring.compound());
    let ring_h = w
        .colliders
        .insert_with_parent(ring_col, ring_body, &mut w.bodies);
    w.step();
    let pair = w
        .narrow_phase
        .contact_pair(box_h, ring_h)
        .expect("the box is near the ring");
    assert_eq!(
        pair.collider1, box_h,
        "the robot's collider is the pair's first"
    );
    let (mut points, mut normals) = (Vec::new(), Vec::new());
    for m in pair.manifolds() {
        let sub = m.subshape_pos1().copied().unwrap_or(Pose::IDENTITY);
        for c in m.points.iter().filter(|c| c.dist <= 0.0) {
            let p = local.inverse()
                * Iso::from(sub)
                * Point3::from(nalgebra::Vector3::new(
                    c.local_p1.x,
                    c.local_p1.y,
                    c.local_p1.z,
                ));
            points.push((p.coords, c.dist));
            normals.push(Vector3::new(
                m.data.normal.x,
                m.data.normal.y,
                m.data.normal.z,
            ));
        }
    }
    (points, normals)
}

/// A pose of the box (half extents `h`) on ring piece 2, mid-wall, `DEPTH` into the face,
/// turned by `tilt` (about its radial, then its tangential axis).
fn pose(h: &Vector3<f64>, tilt: [f64; 2]) -> Iso {
    let (sc, ring) = paper_ring();
    let x = erector::scene::around(ring.pieces[2].angle);
    let (y, z) = (Vector3::y(), x.cross(&Vector3::y()));
    let frame =
        nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[x, y, z]));
    let turn = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(x), tilt[0])
        * UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(z), tilt[1]);
    let rot = turn * UnitQuaternion::from_rotation_matrix(&frame);
    // the box's deepest point along the ring's axis y_R sits DEPTH past the face y_R = 0
    let reach: f64 = (0..3)
        .map(|k| (rot * Vector3::ith(k, 1.0)).y.abs() * h[k])
        .sum();
    let r_mean = (sc.segment.r1_m + sc.segment.r2_m) / 2.0;
    ring.X_WR * Iso::from_parts(Translation3::from(x * r_mean - y * (reach - DEPTH)), rot)
}

/// A contact case: its name, the box's tilt and the box coordinates fixed on the feature
/// that touches (index, value).
type Case<'a> = (&'a str, [f64; 2], &'a [(usize, f64)]);

#[test]
fn an_stl_box_touches_the_ring_face_where_the_primitive_box_does() {
    let size = [0.1, 0.2, 0.3];
    let h = Vector3::from(size) / 2.0;
    let prim = link_shape(&format!(
        r#"<box size="{} {} {}"/>"#,
        size[0], size[1], size[2]
    ));
    let stl = link_shape(&format!(
        r#"<mesh filename="pkg/my_erector/meshes/collision/cube.stl" scale="{} {} {}"/>"#,
        size[0], size[1], size[2]
    ));
    // (case, tilt, the box coordinates fixed on its touching feature: its face y = h.y, the
    // edge also z = -h.z, the corner also x = +h.x)
    let cases: [Case; 3] = [
        ("face", [0.0, 0.0], &[(1, h.y)]),
        ("edge", [0.2, 0.0], &[(1, h.y), (2, -h.z)]),
        ("corner", [0.2, 0.1], &[(1, h.y), (2, -h.z), (0, h.x)]),
    ];
    for (case, tilt, feature) in cases {
        let x = pose(&h, tilt);
        let (a, na) = contacts(&prim, &x);
        let (b, nb) = contacts(&stl, &x);
        assert!(
            !a.is_empty() && !b.is_empty(),
            "{case}: no contact: {a:?} {b:?}"
        );
        // the same normal, depth and touching feature for both
        for n in na.iter().chain(&nb) {
            let d = (n - na[0]).norm();
            assert!(d < TOL, "{case}: normals differ by {d:e}: {na:?} {nb:?}");
        }
        for (who, pts) in [("primitive", &a), ("STL", &b)] {
            for (p, dist) in pts.iter() {
                assert!((dist + DEPTH).abs() < TOL, "{case}: {who} depth {dist}");
                for &(k, v) in feature {
                    assert!(
                        (p[k] - v).abs() < TOL,
                        "{case}: {who} point {p:?} off the feature"
                    );
                }
                for k in 0..3 {
                    assert!(
                        p[k].abs() <= h[k] + TOL,
                        "{case}: {who} point {p:?} off the box"
                    );
                }
            }
        }
        // every primitive point is one of the STL's (the STL's triangles add the corners of
        // their clipped features where the cuboid gives one point)
        for (p, _) in &a {
            let near = b
                .iter()
                .map(|(q, _)| (p - q).norm())
                .fold(f64::MAX, f64::min);
            assert!(
                near < TOL,
                "{case}: primitive point {p:?} is {near:e} m from the STL's"
            );
        }
    }
    // a corner is one point: the same for both
    let (a, _) = contacts(&prim, &pose(&h, [0.2, 0.1]));
    let (b, _) = contacts(&stl, &pose(&h, [0.2, 0.1]));
    let corner = Vector3::new(h.x, h.y, -h.z);
    for (p, _) in a.iter().chain(&b) {
        assert!(
            (p - corner).norm() < TOL,
            "corner contact at {p:?}, not {corner:?}"
        );
    }
}
