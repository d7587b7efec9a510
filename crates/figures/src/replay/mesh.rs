//! Meshes for drawing: convex planar polygons (boxes, cylinders, spheres, the segment
//! sector, a URDF mesh's triangles) in the frame of whatever they belong to, and the links'
//! visual or collision shapes.
use crate::model::Iso;
use crate::scene::Sector;
use crate::Real;
use nalgebra::{Point3, Vector3};

type V3 = Vector3<Real>;

/// A convex, planar polygon mesh (faces as vertex index loops, counter-clockwise seen from
/// outside), in the frame of whatever it belongs to.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    pub vertices: Vec<V3>,
    pub faces: Vec<Vec<usize>>,
}

impl Mesh {
    /// Adds a face from points, flipped if needed so that its normal points along `outward`.
    fn face(&mut self, pts: &[V3], outward: &V3) {
        let n = (pts[1] - pts[0]).cross(&(pts[2] - pts[0]));
        let base = self.vertices.len();
        let mut idx: Vec<usize> = (base..base + pts.len()).collect();
        if n.dot(outward) < 0.0 {
            idx.reverse();
        }
        self.vertices.extend_from_slice(pts);
        self.faces.push(idx);
    }

    pub fn transformed(&self, x: &Iso) -> Mesh {
        Mesh {
            vertices: self
                .vertices
                .iter()
                .map(|v| x.transform_point(&Point3::from(*v)).coords)
                .collect(),
            faces: self.faces.clone(),
        }
    }

    pub fn append(&mut self, other: &Mesh) {
        let base = self.vertices.len();
        self.vertices.extend_from_slice(&other.vertices);
        self.faces.extend(
            other
                .faces
                .iter()
                .map(|f| f.iter().map(|i| i + base).collect()),
        );
    }

    /// Unit normal of face `f` (Newell's method).
    pub fn normal(&self, f: &[usize]) -> V3 {
        let mut n = V3::zeros();
        for (k, &i) in f.iter().enumerate() {
            let a = self.vertices[i];
            let b = self.vertices[f[(k + 1) % f.len()]];
            n += a.cross(&b);
        }
        n.try_normalize(1e-15).unwrap_or_else(V3::z)
    }

    /// Flat-shaded triangles: (positions, normals, triangle indices), each face's vertices
    /// its own so that every triangle carries its face normal.
    pub fn triangles(&self) -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<[u32; 3]>) {
        let (mut p, mut n, mut t) = (Vec::new(), Vec::new(), Vec::new());
        for f in &self.faces {
            let nf = self.normal(f);
            let base = p.len() as u32;
            for &i in f {
                let v = self.vertices[i];
                p.push([v.x as f32, v.y as f32, v.z as f32]);
                n.push([nf.x as f32, nf.y as f32, nf.z as f32]);
            }
            for k in 1..f.len() as u32 - 1 {
                t.push([base, base + k, base + k + 1]);
            }
        }
        (p, n, t)
    }
}

/// A box of half extents `h` centred at the origin.
pub fn box_mesh(h: &V3) -> Mesh {
    let mut m = Mesh::default();
    for axis in 0..3 {
        for s in [-1.0, 1.0] {
            let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut out = V3::zeros();
            out[axis] = s;
            let pts: Vec<V3> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(a, b)| {
                    let mut p = V3::zeros();
                    p[axis] = s * h[axis];
                    p[u] = a * h[u];
                    p[w] = b * h[w];
                    p
                })
                .collect();
            m.face(&pts, &out);
        }
    }
    m
}

/// A cylinder of radius `r` along local z from `-half` to `+half` (`sides` facets).
pub fn cylinder_mesh(r: Real, half: Real, sides: usize) -> Mesh {
    let mut m = Mesh::default();
    let ring = |z: Real| -> Vec<V3> {
        (0..sides)
            .map(|k| {
                let a = std::f64::consts::TAU * k as Real / sides as Real;
                V3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    let (lo, hi) = (ring(-half), ring(half));
    for k in 0..sides {
        let j = (k + 1) % sides;
        let mid = (lo[k] + lo[j]) / 2.0;
        m.face(&[lo[k], lo[j], hi[j], hi[k]], &V3::new(mid.x, mid.y, 0.0));
    }
    m.face(&hi, &V3::z());
    m.face(&lo, &-V3::z());
    m
}

/// A sphere of radius `r` (latitude-longitude facets).
pub fn sphere_mesh(r: Real, n: usize) -> Mesh {
    let mut m = Mesh::default();
    let p = |i: usize, j: usize| {
        let th = std::f64::consts::PI * i as Real / n as Real;
        let ph = std::f64::consts::TAU * j as Real / (2 * n) as Real;
        V3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()) * r
    };
    for i in 0..n {
        for j in 0..2 * n {
            let q = [p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)];
            let out = (q[0] + q[2]) / 2.0;
            if i == 0 {
                m.face(&[q[0], q[1], q[2]], &out);
            } else if i + 1 == n {
                m.face(&[q[0], q[1], q[3]], &out);
            } else {
                m.face(&q, &out);
            }
        }
    }
    m
}

/// A hollow-cylinder sector in its own frame (T axes: x radial, y axial, z tangential,
/// origin at the COG), `pieces` facets along the arcs.
pub fn sector_mesh(s: &Sector, pieces: usize) -> Mesh {
    let mut m = Mesh::default();
    let th: Vec<Real> = s.piece_angles(pieces.max(1)).collect();
    let hw = s.w / 2.0;
    let axis = V3::new(-s.x_c(), 0.0, 0.0); // the tunnel axis in T
    for a in th.windows(2) {
        let (t0, t1) = (a[0], a[1]);
        let radial = s.point(1.0, (t0 + t1) / 2.0, 0.0) - axis;
        for (r, out) in [(s.r2, radial), (s.r1, -radial)] {
            m.face(
                &[
                    s.point(r, t0, -hw),
                    s.point(r, t1, -hw),
                    s.point(r, t1, hw),
                    s.point(r, t0, hw),
                ],
                &out,
            );
        }
        for y in [-hw, hw] {
            m.face(
                &[
                    s.point(s.r1, t0, y),
                    s.point(s.r2, t0, y),
                    s.point(s.r2, t1, y),
                    s.point(s.r1, t1, y),
                ],
                &V3::new(0.0, y, 0.0),
            );
        }
    }
    for (t, sign) in [(th[0], -1.0), (th[th.len() - 1], 1.0)] {
        let tangent = V3::new(-t.sin(), 0.0, t.cos()) * sign;
        m.face(
            &[
                s.point(s.r1, t, -hw),
                s.point(s.r2, t, -hw),
                s.point(s.r2, t, hw),
                s.point(s.r1, t, hw),
            ],
            &tangent,
        );
    }
    m
}

/// One URDF `<visual>` or `<collision>` shape as a mesh in its link's frame.
pub struct LinkShape {
    /// URDF link index (= frame index of the model).
    pub link: usize,
    pub name: String,
    pub mesh: Mesh,
}

/// A primitive URDF shape (or a read mesh) as a drawing mesh in its own frame.
fn shape_mesh(s: &crate::model::Shape) -> Mesh {
    use crate::model::Shape;
    match s {
        Shape::Box { size } => box_mesh(&(size * 0.5)),
        Shape::Cylinder { radius, length } => cylinder_mesh(*radius, length / 2.0, 24),
        // drawn as its cylinder with the caps' length
        Shape::Capsule { radius, length } => cylinder_mesh(*radius, length / 2.0 + radius, 24),
        Shape::Sphere { radius } => sphere_mesh(*radius, 8),
        Shape::Mesh(m) => triangles_mesh(m),
    }
}

/// A read URDF mesh as triangle faces.
fn triangles_mesh(m: &crate::model::MeshShape) -> Mesh {
    Mesh {
        vertices: m.vertices.iter().map(|p| p.coords).collect(),
        faces: m
            .triangles
            .iter()
            .map(|t| t.iter().map(|&i| i as usize).collect())
            .collect(),
    }
}

/// A link's `<visual>` elements as meshes, their mesh files read now; the first that
/// cannot be read is the error.
fn visual_meshes(link: &crate::model::LinkSpec) -> Result<Vec<Mesh>, String> {
    use crate::model::VisualGeometry;
    link.visual
        .iter()
        .map(|v| {
            let mesh = match &v.geometry {
                VisualGeometry::Shape(s) => shape_mesh(s),
                VisualGeometry::Mesh {
                    filename,
                    path,
                    scale,
                } => {
                    let read = path
                        .clone()
                        .and_then(|p| crate::model::mesh::read(filename, &p, scale));
                    let m = read.map_err(|e| format!("visual mesh '{filename}': {e}"))?;
                    triangles_mesh(&m)
                }
            };
            Ok(mesh.transformed(&v.origin))
        })
        .collect()
}

/// What the replay draws of each link: its `<visual>` elements (as RViz does), else its
/// collision shapes (as the plant's colliders are made from them). A link whose visual mesh
/// cannot be read is drawn by its collisions; the second value says so, one line a link.
pub fn link_shapes(desc: &crate::model::RobotDescription) -> (Vec<LinkShape>, Vec<String>) {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    for (l, link) in desc.links.iter().enumerate() {
        let visual = match visual_meshes(link) {
            Ok(v) => v,
            Err(why) => {
                notes.push(format!(
                    "link '{}': {why}; drawn by its collision shapes",
                    link.name
                ));
                Vec::new()
            }
        };
        let meshes = if visual.is_empty() {
            let c = link.collision.iter();
            c.map(|c| shape_mesh(&c.shape).transformed(&c.origin))
                .collect()
        } else {
            visual
        };
        out.extend(meshes.into_iter().map(|mesh| LinkShape {
            link: l,
            name: link.name.clone(),
            mesh,
        }));
    }
    (out, notes)
}
