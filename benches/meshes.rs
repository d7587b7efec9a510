//! What a URDF collision mesh costs (issue 17): reading a binary STL of a 20 480-triangle
//! sphere (r = 0.1 m), building its collider (the loader's triangle mesh, and a convex hull
//! for comparison), and an engine step with it pressed against the ring face, against the
//! primitive ball. `cargo bench --bench meshes`; the figures are in results/bench.md.
use criterion::{criterion_group, criterion_main, Criterion};
use erector::model::{Iso, Shape};
use erector::plant::collider_shape;
use erector::plant::world::World;
use erector::scenario::Scenario;
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;
use std::hint::black_box;

const RADIUS: f64 = 0.1;

/// An icosphere subdivided `levels` times (20 · 4^levels triangles), outward, as binary STL.
fn write_sphere(path: &std::path::Path, levels: usize) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<Vector3<f64>> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Vector3::from(*p).normalize())
    .collect();
    let mut f: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut m = |a: usize, b: usize, v: &mut Vec<Vector3<f64>>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a] + v[b]) / 2.0).normalize());
                v.len() - 1
            })
        };
        f = f
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (m(a, b, &mut v), m(b, c, &mut v), m(c, a, &mut v));
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    let tri = f.iter().map(|t| {
        let p = t.map(|i| v[i] * RADIUS);
        let n = (p[1] - p[0]).cross(&(p[2] - p[0])).normalize();
        let s = |x: Vector3<f64>| stl_io::Vector::new([x.x as f32, x.y as f32, x.z as f32]);
        stl_io::Triangle {
            normal: s(n),
            vertices: [s(p[0]), s(p[1]), s(p[2])],
        }
    });
    let mut file = std::fs::File::create(path).unwrap();
    stl_io::write_stl(&mut file, tri).unwrap();
}

/// A world with the paper's ring and a 20 kg body carrying `shape`, pushed with 200 N into
/// ring piece 2 mid-wall, settled for 0.2 s; the body's collider inserted first, as the
/// plant inserts the robot's.
fn pressed(shape: &Shape) -> World {
    let sc = Scenario::default_named("mesh_bench");
    let sector = erector::scene::Sector::from_segment(&sc.segment);
    let ring = erector::scene::ring(&sc.ring, &sector, sc.segment.pieces, 0.0, &Iso::identity());
    let mut w = World::new(sc.sim.dt_s);
    w.configure(&sc.sim);
    w.gravity = Vector::ZERO;
    let x =
        erector::scene::around(ring.pieces[2].angle) * (sc.segment.r1_m + sc.segment.r2_m) / 2.0;
    let at = ring.X_WR
        * Iso::from_parts(
            Translation3::from(x - Vector3::y() * RADIUS),
            UnitQuaternion::identity(),
        );
    let body = w.bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(at.into())
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                20.0,
                Vector::splat(0.1),
            )),
    );
    let (s, local) = collider_shape(shape);
    let col = ColliderBuilder::new(s).density(0.0).position(local.into());
    w.colliders.insert_with_parent(col, body, &mut w.bodies);
    let rb = w
        .bodies
        .insert(RigidBodyBuilder::fixed().pose(ring.X_WR.into()));
    let ring_col = ColliderBuilder::new(ring.compound());
    w.colliders.insert_with_parent(ring_col, rb, &mut w.bodies);
    let push = ring.X_WR.rotation * Vector3::y() * 200.0;
    w.bodies[body].add_force(Vector::new(push.x, push.y, push.z), true);
    for _ in 0..200 {
        w.step();
    }
    assert!(touching(&w), "the body rests on the ring");
    w
}

/// Whether the body (collider 0) touches the ring (collider 1): a contact point within 1 mm
/// (rapier keeps a resting contact near zero distance, either side).
fn touching(w: &World) -> bool {
    let mut it = w.colliders.iter().map(|(h, _)| h);
    let (a, b) = (it.next().unwrap(), it.next().unwrap());
    w.narrow_phase.contact_pair(a, b).is_some_and(|p| {
        p.manifolds()
            .iter()
            .any(|m| m.points.iter().any(|c| c.dist < 1e-3))
    })
}

fn meshes(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("erector-mesh-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stl = dir.join("sphere.stl");
    write_sphere(&stl, 5);
    let scale = Vector3::repeat(1.0);
    let mut g = c.benchmark_group("mesh");
    g.sample_size(20);
    g.bench_function("read 20480-triangle binary STL", |b| {
        b.iter(|| black_box(erector::model::mesh::read("sphere.stl", &stl, &scale).unwrap()))
    });
    let mesh = erector::model::mesh::read("sphere.stl", &stl, &scale).unwrap();
    assert!(mesh.closed && mesh.triangles.len() == 20480, "{mesh:?}");
    let shape = Shape::Mesh(std::sync::Arc::new(mesh.clone()));
    g.bench_function("trimesh collider (the loader's)", |b| {
        b.iter(|| black_box(collider_shape(&shape)))
    });
    let pts: Vec<Vector> = mesh
        .vertices
        .iter()
        .map(|p| Vector::new(p.x, p.y, p.z))
        .collect();
    g.bench_function("convex hull collider (for comparison)", |b| {
        b.iter(|| black_box(SharedShape::convex_hull(&pts).unwrap()))
    });
    g.finish();
    let mut g = c.benchmark_group("step pressed on the ring");
    for (what, s) in [
        ("ball primitive", Shape::Sphere { radius: RADIUS }),
        ("20480-triangle mesh", shape.clone()),
    ] {
        let mut w = pressed(&s);
        g.bench_function(what, |b| b.iter(|| w.step()));
        assert!(touching(&w), "{what}: still on the ring after the bench");
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, meshes);
criterion_main!(benches);
