//! Spatial algebra on 3-vector pairs (Featherstone 2008, ch. 2), no 6x6 matrices.
//! Motion vectors are `(w, v)`: angular velocity and the linear velocity of the point at the
//! frame origin; force vectors `(n, f)`: moment about the origin and force. Both expressed in
//! the frame's axes.
use crate::Real;
use nalgebra::{Matrix3, Vector3};

pub type V3 = Vector3<Real>;
pub type M3 = Matrix3<Real>;

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    pub w: V3,
    pub v: V3,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    pub n: V3,
    pub f: V3,
}

/// Rigid transform `X_AB`: the pose of frame B in frame A (`rot` = B's axes in A, `pos` = B's
/// origin in A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xform {
    pub rot: M3,
    pub pos: V3,
}

impl Default for Xform {
    fn default() -> Self {
        Xform::IDENTITY
    }
}

impl Motion {
    pub const ZERO: Motion = Motion {
        w: V3::new(0.0, 0.0, 0.0),
        v: V3::new(0.0, 0.0, 0.0),
    };
    /// Motion cross product `self ×m m`.
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            w: self.w.cross(&m.w),
            v: self.w.cross(&m.v) + self.v.cross(&m.w),
        }
    }
    /// Force cross product `self ×f f`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: self.w.cross(&f.n) + self.v.cross(&f.f),
            f: self.w.cross(&f.f),
        }
    }
    #[inline]
    pub fn scale(&self, s: Real) -> Motion {
        Motion {
            w: self.w * s,
            v: self.v * s,
        }
    }
    #[inline]
    pub fn add(&self, o: &Motion) -> Motion {
        Motion {
            w: self.w + o.w,
            v: self.v + o.v,
        }
    }
    /// `self · f` (power pairing).
    #[inline]
    pub fn dot(&self, f: &Force) -> Real {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }
}

impl Force {
    pub const ZERO: Force = Force {
        n: V3::new(0.0, 0.0, 0.0),
        f: V3::new(0.0, 0.0, 0.0),
    };
    #[inline]
    pub fn add(&self, o: &Force) -> Force {
        Force {
            n: self.n + o.n,
            f: self.f + o.f,
        }
    }
}

impl Xform {
    pub const IDENTITY: Xform = Xform {
        rot: M3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        pos: V3::new(0.0, 0.0, 0.0),
    };

    pub fn from_iso(x: &crate::model::Iso) -> Xform {
        Xform {
            rot: *x.rotation.to_rotation_matrix().matrix(),
            pos: x.translation.vector,
        }
    }

    /// `X_AC = X_AB * X_BC`.
    #[inline]
    pub fn compose(&self, bc: &Xform) -> Xform {
        Xform {
            rot: self.rot * bc.rot,
            pos: self.pos + self.rot * bc.pos,
        }
    }

    #[inline]
    pub fn point(&self, p: &V3) -> V3 {
        self.pos + self.rot * p
    }

    /// With `self = X_PC`: a motion given in P (at P's origin) expressed in C (at C's origin).
    #[inline]
    pub fn motion_to_child(&self, m: &Motion) -> Motion {
        Motion {
            w: self.rot.tr_mul(&m.w),
            v: self.rot.tr_mul(&(m.v + m.w.cross(&self.pos))),
        }
    }

    /// With `self = X_PC`: a motion given in C expressed in P.
    #[inline]
    pub fn motion_to_parent(&self, m: &Motion) -> Motion {
        let w = self.rot * m.w;
        Motion {
            w,
            v: self.rot * m.v - w.cross(&self.pos),
        }
    }

    /// With `self = X_PC`: a force given in C expressed in P.
    #[inline]
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let ff = self.rot * f.f;
        Force {
            n: self.rot * f.n + self.pos.cross(&ff),
            f: ff,
        }
    }
}

/// Spatial inertia of a rigid body: mass, COM `c` and inertia about the COM `ic`, in the
/// frame's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    pub m: Real,
    pub c: V3,
    pub ic: M3,
}

/// `|d|^2 I - d d^T` (parallel-axis term per unit mass).
#[inline]
pub fn shift(d: &V3) -> M3 {
    M3::identity() * d.norm_squared() - d * d.transpose()
}

impl Inertia {
    /// Momentum `I * m`.
    #[inline]
    pub fn mul(&self, mo: &Motion) -> Force {
        let f = (mo.v + mo.w.cross(&self.c)) * self.m;
        Force {
            n: self.ic * mo.w + self.c.cross(&f),
            f,
        }
    }
}

/// A spatial inertia about the frame's origin: mass, first moment `h = m c` and rotational
/// inertia `io` about the origin (all in the frame's axes). The CRBA's composite inertias
/// use this form: adding two is a plain sum, where the COM form needs the combined COM and
/// two parallel-axis shifts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OriginInertia {
    pub m: Real,
    pub h: V3,
    pub io: M3,
}

impl OriginInertia {
    pub const ZERO: OriginInertia = OriginInertia {
        m: 0.0,
        h: V3::new(0.0, 0.0, 0.0),
        io: M3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    pub fn from_com(i: &Inertia) -> OriginInertia {
        OriginInertia {
            m: i.m,
            h: i.c * i.m,
            io: i.ic + shift(&i.c) * i.m,
        }
    }

    /// Momentum `I * m` of a motion `(w, v)` (v of the origin): `(io w + h × v, m v + w × h)`.
    #[inline]
    pub fn mul(&self, mo: &Motion) -> Force {
        Force {
            n: self.io * mo.w + self.h.cross(&mo.v),
            f: mo.v * self.m + mo.w.cross(&self.h),
        }
    }

    /// With `x = X_PC` and `self` in C: the same inertia in P. With `g = R h`:
    /// `io_P = R io Rᵀ + (2 g·p + m|p|²) 1 - (g pᵀ + p gᵀ) - m p pᵀ`, `h_P = g + m p`.
    #[inline]
    pub fn to_parent(&self, x: &Xform) -> OriginInertia {
        let (r, p) = (&x.rot, &x.pos);
        let g = r * self.h;
        let mp = p * self.m;
        let rir = r * self.io * r.transpose();
        let d = 2.0 * g.dot(p) + mp.dot(p);
        let gp = g * p.transpose();
        OriginInertia {
            m: self.m,
            h: g + mp,
            io: rir + M3::identity() * d - gp - gp.transpose() - mp * p.transpose(),
        }
    }

    #[inline]
    pub fn add(&self, o: &OriginInertia) -> OriginInertia {
        OriginInertia {
            m: self.m + o.m,
            h: self.h + o.h,
            io: self.io + o.io,
        }
    }
}
