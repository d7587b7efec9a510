//! The segment's section: a hollow-cylinder sector (paper Fig. 6), its mass properties in
//! closed form, and the shapes made of it (the plant's triangle-mesh collider, the former
//! compound, the ring pieces' hulls, the face sample points).
use crate::scenario::Segment;
use crate::Real;
use nalgebra::{Matrix3, Vector3};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::{Compound, CompoundFlags, SharedShape, TriMeshFlags};

/// Hollow-cylinder sector geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sector {
    pub r1: Real,
    pub r2: Real,
    /// Span (rad).
    pub phi: Real,
    pub w: Real,
}

impl Sector {
    pub fn from_segment(s: &Segment) -> Sector {
        Sector {
            r1: s.r1_m,
            r2: s.r2_m,
            phi: s.phi_deg.to_radians(),
            w: s.w_m,
        }
    }

    /// Distance of the centre of gravity from the cylinder axis:
    /// `x_c = (2/3)(r2³ - r1³)/(r2² - r1²) · sin(φ/2)/(φ/2)`.
    pub fn x_c(&self) -> Real {
        let h = self.phi / 2.0;
        2.0 / 3.0 * (self.r2.powi(3) - self.r1.powi(3)) / (self.r2.powi(2) - self.r1.powi(2))
            * h.sin()
            / h
    }

    /// Inertia about the COG in T axes (x radial, y axial, z tangential) for a uniform
    /// sector of mass `m` (closed form; products vanish by symmetry).
    pub fn inertia(&self, m: Real) -> Matrix3<Real> {
        let (r1, r2, phi, w) = (self.r1, self.r2, self.phi, self.w);
        let rho = m / (phi / 2.0 * (r2 * r2 - r1 * r1) * w);
        let ixx = rho * w * (r2.powi(4) - r1.powi(4)) / 4.0 * (phi / 2.0 + phi.sin() / 2.0);
        let izz = rho * w * (r2.powi(4) - r1.powi(4)) / 4.0 * (phi / 2.0 - phi.sin() / 2.0);
        let yy = m * w * w / 12.0;
        let xc = self.x_c();
        let sxx = ixx - m * xc * xc;
        Matrix3::from_diagonal(&Vector3::new(yy + izz, sxx + izz, sxx + yy))
    }

    /// Point at radius `r`, arc angle `theta` (from the sector's centre line), axial `y`, in T.
    pub fn point(&self, r: Real, theta: Real, y: Real) -> Vector3<Real> {
        Vector3::new(r * theta.cos() - self.x_c(), y, r * theta.sin())
    }

    /// Arc angles of the piece boundaries.
    pub fn piece_angles(&self, pieces: usize) -> impl Iterator<Item = Real> + '_ {
        (0..=pieces).map(move |i| -self.phi / 2.0 + self.phi * i as Real / pieces as Real)
    }

    /// The sector as a compound of `pieces` convex hulls (8 vertices each), in T; with
    /// `fix_internal_edges`, parry's `CompoundFlags::FIX_INTERNAL_EDGES` marks the faces where
    /// neighbours meet as interior. Not the plant's collider any more (the triangle mesh is):
    /// the plain compound's contact depends on where the cuts fall, and with the flags the
    /// first corner contact against the tilted ring was lost (results/convergence/).
    pub fn compound_with(&self, pieces: usize, fix_internal_edges: bool) -> SharedShape {
        let th: Vec<Real> = self.piece_angles(pieces).collect();
        let parts = th
            .windows(2)
            .map(|a| {
                let mut pts = Vec::with_capacity(8);
                for &t in a {
                    for r in [self.r1, self.r2] {
                        for y in [-self.w / 2.0, self.w / 2.0] {
                            let p = self.point(r, t, y);
                            pts.push(PVec::new(p.x, p.y, p.z));
                        }
                    }
                }
                let hull = SharedShape::convex_hull(&pts).expect("a sector piece has volume");
                (parry3d_f64::math::Pose::IDENTITY, hull)
            })
            .collect();
        let flags = if fix_internal_edges {
            CompoundFlags::FIX_INTERNAL_EDGES
        } else {
            CompoundFlags::empty()
        };
        SharedShape::new(Compound::with_flags(parts, flags, None))
    }

    /// The sector's surface as a triangle mesh (`pieces` facets along each arc), outward
    /// oriented, with parry's internal-edge fix (`TriMeshFlags::FIX_INTERNAL_EDGES`: contact
    /// normals at the edges between coplanar triangles are those of the face, so a tip or
    /// the ring crossing them sees one flat face), in T.
    pub fn trimesh(&self, pieces: usize) -> SharedShape {
        let hw = self.w / 2.0;
        let mut v = Vec::with_capacity(4 * (pieces + 1));
        for t in self.piece_angles(pieces) {
            for r in [self.r1, self.r2] {
                for y in [-hw, hw] {
                    let p = self.point(r, t, y);
                    v.push(PVec::new(p.x, p.y, p.z));
                }
            }
        }
        closed_mesh(v, pieces + 1)
    }

    /// The convex hull of the sector (`pieces` facets along the outer arc): exact on the
    /// faces `y = ±w/2` within the wall, the inner arc replaced by its chord. Used for the
    /// ring segments, whose flat face must be one convex face: a compound's internal piece
    /// faces at the contact face give the solver tangential contact normals at piece
    /// boundaries (seen: 6 kN tangential spikes on the segment's corner).
    pub fn hull(&self, pieces: usize) -> SharedShape {
        let mut pts = Vec::new();
        for t in self.piece_angles(pieces) {
            for r in [self.r1, self.r2] {
                for y in [-self.w / 2.0, self.w / 2.0] {
                    let p = self.point(r, t, y);
                    pts.push(PVec::new(p.x, p.y, p.z));
                }
            }
        }
        SharedShape::convex_hull(&pts).expect("a sector has volume")
    }

    /// Largest distance between the true outer arc and the piece chords (m): the chord
    /// error of the compound, `r2 (1 - cos(φ / 2N))`.
    pub fn chord_error(&self, pieces: usize) -> Real {
        self.r2 * (1.0 - (self.phi / (2.0 * pieces as Real)).cos())
    }

    /// The reference point of the face at axial `y` (leading face: `+w/2`): on the centre
    /// line at the mean radius, in T. The in-plane error is this point's offset from the slot.
    pub fn face_centre(&self, y: Real) -> Vector3<Real> {
        self.point((self.r1 + self.r2) / 2.0, 0.0, y)
    }

    /// Sample points of the face at axial `y` (leading face: `+w/2`), in T: at every piece
    /// boundary angle, on two radii inset by 10% of the wall from `r1` and `r2`. The inset
    /// keeps the nearest surface of an environment flush with `r1`/`r2` (the ring) the face
    /// ahead, not the cylindrical surfaces, for penetrations below it (15 mm by default).
    pub fn face_points(&self, pieces: usize, y: Real) -> Vec<Vector3<Real>> {
        let e = 0.1 * (self.r2 - self.r1);
        self.piece_angles(pieces)
            .flat_map(|t| [self.point(self.r1 + e, t, y), self.point(self.r2 - e, t, y)])
            .collect()
    }
}

/// The closed, oriented triangle mesh of a segment whose vertices `v` come in `n` columns
/// along the arcs, four a column (index `4i + 2r + y`: r = 0 inner / 1 outer, y = 0 rear / 1
/// leading), with parry's internal-edge fix (`TriMeshFlags::FIX_INTERNAL_EDGES`: contact
/// normals at the edges between coplanar triangles are those of the face).
pub(super) fn closed_mesh(v: Vec<PVec>, n: usize) -> SharedShape {
    let idx = |i: usize, r: usize, y: usize| (4 * i + 2 * r + y) as u32;
    let mut tri = Vec::new();
    // a quad a-b-c-d listed clockwise seen from outside: two counter-clockwise triangles
    let mut quad = |a: u32, b: u32, c: u32, d: u32| {
        tri.push([a, c, b]);
        tri.push([a, d, c]);
    };
    for i in 0..n - 1 {
        let j = i + 1;
        // outer (r2) and inner (r1) arcs, leading (+w/2) and rear (-w/2) faces
        quad(idx(i, 1, 0), idx(j, 1, 0), idx(j, 1, 1), idx(i, 1, 1));
        quad(idx(i, 0, 0), idx(i, 0, 1), idx(j, 0, 1), idx(j, 0, 0));
        quad(idx(i, 0, 1), idx(i, 1, 1), idx(j, 1, 1), idx(j, 0, 1));
        quad(idx(i, 0, 0), idx(j, 0, 0), idx(j, 1, 0), idx(i, 1, 0));
    }
    // the end caps
    let (a, b) = (0, n - 1);
    quad(idx(a, 0, 0), idx(a, 1, 0), idx(a, 1, 1), idx(a, 0, 1));
    quad(idx(b, 0, 0), idx(b, 0, 1), idx(b, 1, 1), idx(b, 1, 0));
    let flags = TriMeshFlags::ORIENTED | TriMeshFlags::FIX_INTERNAL_EDGES;
    SharedShape::trimesh_with_flags(v, tri, flags).expect("a closed, oriented segment mesh")
}
