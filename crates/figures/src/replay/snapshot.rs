//! The scene posed at one trace row: every link by forward kinematics of the traced `q`,
//! the segment and the estimate from their traced poses, the tips from their strokes, the
//! contact forces, the constraint frame C and the sensed wrench.
use super::Replay;
use crate::dynamics::{kinematics, DynData};
use crate::model::Iso;
use crate::scene::constraint_frame;
use crate::Real;
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

type V3 = Vector3<Real>;

/// Everything posed at one controller sample (W).
pub struct Snapshot {
    pub t_s: Real,
    pub mode: String,
    /// Pose of every URDF link (by link index).
    pub links_W: Vec<Iso>,
    pub segment_W: Iso,
    pub estimate_W: Iso,
    /// Tip (ball centre) of every cylinder, idle ones at stroke 0.
    pub tips_W: Vec<V3>,
    /// Contact forces on the segment: (name, application point, force) for the ring and
    /// each acting tip.
    pub contacts: Vec<(String, V3, V3)>,
    /// The constraint frame C: origin and axes (columns x, y, z) in W.
    pub p_WC: V3,
    pub R_WC: Matrix3<Real>,
    /// The sensed wrench (environment on the segment, torque about the segment's COG),
    /// turned from C into W.
    pub sensor_force_W: V3,
    pub sensor_torque_W: V3,
    /// The same in C (the trace's `sensor_C_*`).
    pub sensor_C: [Real; 6],
    pub face_angle_rad: Real,
    pub face_gap_m: Real,
}

impl Snapshot {
    /// Whether every pose is finite (a diverged run's last rows may not be).
    pub fn finite(&self) -> bool {
        let ok = |x: &Iso| {
            x.translation.vector.iter().all(|v| v.is_finite())
                && x.rotation.coords.iter().all(|v| v.is_finite())
        };
        self.links_W.iter().all(ok) && ok(&self.segment_W) && ok(&self.estimate_W)
    }
}

impl Replay {
    /// The scene at trace row `i`.
    pub fn snapshot(&self, i: usize, data: &mut DynData) -> Snapshot {
        let r = &self.trace.rows[i];
        let c = &self.trace.cols;
        let s = &self.scene;
        let q: Vec<Real> = c.q.iter().map(|&k| r[k]).collect();
        let links_W = if q.iter().all(|v| v.is_finite()) {
            kinematics::forward_kinematics(&s.model, data, &q);
            (0..s.model.frames.len())
                .map(|f| {
                    let x = kinematics::frame_pose(&s.model, data, f);
                    Iso::from_parts(
                        Translation3::from(x.pos),
                        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                            x.rot,
                        )),
                    )
                })
                .collect()
        } else {
            vec![
                Iso::from_parts(
                    Translation3::new(Real::NAN, 0.0, 0.0),
                    UnitQuaternion::identity()
                );
                s.model.frames.len()
            ]
        };
        let pose = |k: &[usize; 6]| {
            let p = V3::new(r[k[0]], r[k[1]], r[k[2]]);
            let rv = V3::new(r[k[3]], r[k[4]], r[k[5]]);
            Iso::from_parts(
                Translation3::from(p),
                UnitQuaternion::from_scaled_axis(rv) * s.X_WT0.rotation,
            )
        };
        let segment_W = pose(&c.seg);
        let estimate_W = pose(&c.est);
        let tips_W: Vec<V3> = s
            .cylinders
            .iter()
            .map(|cyl| match cyl.acting {
                Some(a) => cyl.p0_W + V3::y() * r[c.cylinders[a][0]],
                None => cyl.p0_W,
            })
            .collect();
        let acting_tips: Vec<V3> = s
            .cylinders
            .iter()
            .zip(&tips_W)
            .filter(|(cyl, _)| cyl.acting.is_some())
            .map(|(_, p)| *p)
            .collect();
        let (p_WC, R_WC) = constraint_frame(&acting_tips, &segment_W.translation.vector);
        let contacts = (self.trace.schema.source_names().into_iter())
            .zip(&c.sources)
            .map(|(n, k)| {
                (
                    n,
                    V3::new(r[k[3]], r[k[4]], r[k[5]]),
                    V3::new(r[k[0]], r[k[1]], r[k[2]]),
                )
            })
            .collect();
        let w: [Real; 6] = std::array::from_fn(|k| r[c.sensor_C[k]]);
        Snapshot {
            t_s: r[c.t],
            mode: self.trace.modes[i].as_str().to_string(),
            links_W,
            segment_W,
            estimate_W,
            tips_W,
            contacts,
            p_WC,
            R_WC,
            sensor_force_W: R_WC * V3::new(w[0], w[1], w[2]),
            sensor_torque_W: R_WC * V3::new(w[3], w[4], w[5]),
            sensor_C: w,
            face_angle_rad: r[c.face_angle()],
            face_gap_m: r[c.face_gap()],
        }
    }
}
