//! A ring segment with tapered sides (issue 18: the key and its neighbours): each side a
//! plane through the radial line of the mean sector's side at mid-width, turned by the
//! taper angle β about that line, so that at axial `y` (T) it sits `y tan β` along the arc
//! from the untapered side (inwards for β > 0). The T frame stays the mean sector's (the
//! frame the cylinders, the metrics and the controller use); the centre of gravity moves off
//! it and is computed with the inertia by quadrature.
use super::Sector;
use crate::Real;
use nalgebra::{Matrix3, Vector3};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::SharedShape;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tapered {
    /// The mean (untapered) sector: its frame is T.
    pub sector: Sector,
    /// Taper of the side at -φ/2 and of the side at +φ/2 (rad).
    pub taper: [Real; 2],
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, Golub-Welsch not needed).
fn gauss_legendre(n: usize) -> Vec<(Real, Real)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as Real + 0.75) / (n as Real + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = k as Real;
                    let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as Real * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

impl Tapered {
    pub fn new(sector: Sector, taper_deg: [Real; 2]) -> Tapered {
        Tapered {
            sector,
            taper: taper_deg.map(Real::to_radians),
        }
    }

    /// Arc angle (from the centre line) of side `s` (0: at -φ/2, 1: at +φ/2) at radius `r`,
    /// axial `y` (T): the side plane's point at that radius.
    pub fn side_angle(&self, s: usize, r: Real, y: Real) -> Real {
        let h = self.sector.phi / 2.0;
        let shift = (y * self.taper[s].tan() / r).asin();
        if s == 0 {
            -h + shift
        } else {
            h - shift
        }
    }

    /// Arc angle of column `i` of `pieces` facets at `(r, y)`.
    fn column(&self, i: usize, pieces: usize, r: Real, y: Real) -> Real {
        let (a, b) = (self.side_angle(0, r, y), self.side_angle(1, r, y));
        a + (b - a) * i as Real / pieces as Real
    }

    fn vertices(&self, pieces: usize) -> Vec<PVec> {
        let s = &self.sector;
        let hw = s.w / 2.0;
        let mut v = Vec::with_capacity(4 * (pieces + 1));
        for i in 0..=pieces {
            for r in [s.r1, s.r2] {
                for y in [-hw, hw] {
                    let p = s.point(r, self.column(i, pieces, r, y), y);
                    v.push(PVec::new(p.x, p.y, p.z));
                }
            }
        }
        v
    }

    /// The surface as a closed, oriented triangle mesh with parry's internal-edge fix (the
    /// same topology as [`Sector::trimesh`]), in T.
    pub fn trimesh(&self, pieces: usize) -> SharedShape {
        super::sector::closed_mesh(self.vertices(pieces), pieces + 1)
    }

    /// A compound of one convex hull per facet (chord error `r (1 − cos(φ/2N))` on the
    /// arcs, the sides and faces exact), in T: a placed segment's collider. Not one hull of
    /// the whole: its inner chord would bulge 18 cm into the tunnel at 45°, in the way of the
    /// next segment's lift.
    pub fn compound(&self, pieces: usize) -> SharedShape {
        let v = self.vertices(pieces);
        let parts = (0..pieces)
            .map(|i| {
                let hull = SharedShape::convex_hull(&v[4 * i..4 * i + 8])
                    .expect("a segment piece has volume");
                (parry3d_f64::math::Pose::IDENTITY, hull)
            })
            .collect();
        SharedShape::compound(parts)
    }

    /// Volume (m³), centre of gravity in T, and inertia about it (T axes) for mass `m`: the
    /// arc integrals in closed form, radius and width by 24-point Gauss-Legendre.
    pub fn mass_properties(&self, m: Real) -> (Real, Vector3<Real>, Matrix3<Real>) {
        let s = &self.sector;
        let gl = gauss_legendre(24);
        let (rm, rh) = ((s.r1 + s.r2) / 2.0, (s.r2 - s.r1) / 2.0);
        let hw = s.w / 2.0;
        let mut vol = 0.0;
        let mut first = Vector3::zeros();
        let mut second = Matrix3::zeros();
        for &(u, wu) in &gl {
            let r = rm + rh * u;
            for &(t, wt) in &gl {
                let y = hw * t;
                let wgt = wu * wt * rh * hw * r;
                let (a, b) = (self.side_angle(0, r, y), self.side_angle(1, r, y));
                let (sa, sb, ca, cb) = (a.sin(), b.sin(), a.cos(), b.cos());
                let l = b - a;
                let ix = r * (sb - sa);
                let iz = r * (ca - cb);
                let s2 = ((2.0 * b).sin() - (2.0 * a).sin()) / 4.0;
                let ixx = r * r * (l / 2.0 + s2);
                let izz = r * r * (l / 2.0 - s2);
                let ixz = r * r * (sb * sb - sa * sa) / 2.0;
                vol += wgt * l;
                first += wgt * Vector3::new(ix, y * l, iz);
                second += wgt
                    * Matrix3::new(
                        ixx,
                        y * ix,
                        ixz,
                        y * ix,
                        y * y * l,
                        y * iz,
                        ixz,
                        y * iz,
                        izz,
                    );
            }
        }
        let c = first / vol;
        let sc = second / vol - c * c.transpose();
        let inertia = m * (Matrix3::identity() * sc.trace() - sc);
        (vol, c - Vector3::new(s.x_c(), 0.0, 0.0), inertia)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Sector {
        Sector {
            r1: 2.35,
            r2: 2.5,
            phi: 44f64.to_radians(),
            w: 1.0,
        }
    }

    /// Without taper the quadrature is the closed form: COG at T's origin, the sector's
    /// inertia (1e-9 relative: the quadrature is exact to round-off for these polynomials).
    #[test]
    fn untapered_is_the_closed_form() {
        let s = paper();
        let (v, c, i) = Tapered::new(s, [0.0; 2]).mass_properties(1200.0);
        let v_exact = s.phi / 2.0 * (s.r2 * s.r2 - s.r1 * s.r1) * s.w;
        assert!((v - v_exact).abs() < 1e-12 * v_exact);
        assert!(c.norm() < 1e-12, "{c}");
        let e = (i - s.inertia(1200.0)).abs().max();
        assert!(e < 1e-9 * i.max(), "{e}");
    }

    /// A taper of β on both sides: each side is a plane (its four corners coplanar) lying
    /// `y tan β` inside the untapered side's radial plane at every radius; the volume is the
    /// mean sector's (the taper is odd in y), the COG moves to the wide (rear) end, as the
    /// first moment of a linearly varying span predicts: `ȳ = -(w²/12) (2 tan β / r̄) / φ`
    /// with `r̄ = (2/3)(r2³-r1³)/(r2²-r1²)`.
    #[test]
    fn tapered_key_narrows_forward_and_its_cog_moves_back() {
        let s = paper();
        let beta = 5f64.to_radians();
        let k = Tapered::new(s, [5.0, 5.0]);
        for r in [s.r1, s.r2] {
            for y in [-0.5, 0.5] {
                let inside = r * (s.phi / 2.0 - k.side_angle(1, r, y)).sin();
                assert!((inside - y * beta.tan()).abs() < 1e-12);
            }
        }
        let c = |r: Real, y: Real| s.point(r, k.side_angle(1, r, y), y);
        let (a, b, d, e) = (c(s.r1, -0.5), c(s.r2, -0.5), c(s.r1, 0.5), c(s.r2, 0.5));
        let n = (b - a).cross(&(d - a)).normalize();
        assert!(n.dot(&(e - a)).abs() < 1e-12, "the side is a plane");
        let (v, c, _) = k.mass_properties(1200.0);
        let v0 = s.phi / 2.0 * (s.r2 * s.r2 - s.r1 * s.r1) * s.w;
        assert!((v - v0).abs() < 1e-5 * v0, "{v} {v0}");
        let rg = 2.0 / 3.0 * (s.r2.powi(3) - s.r1.powi(3)) / (s.r2.powi(2) - s.r1.powi(2));
        let y = -(s.w * s.w / 12.0) * (2.0 * beta.tan() / rg) / s.phi;
        assert!((c.y - y).abs() < 2e-4, "{} against {y}", c.y);
        assert!(
            c.z.abs() < 1e-12,
            "symmetric tapers keep the COG on the centre line"
        );
    }
}
