//! The truth: the erector as a rapier3d-f64 multibody ([`multibody`], built by our own
//! [`loader`] from the validated URDF description), the tunnel scene around it ([`env`]:
//! segment, ring, thrust cylinders, from a [`crate::scene::Layout`]), contact in two modes
//! ([`contact`]), the cylinders' hydraulics ([`cylinders`]), the engine settings ([`world`]).
//!
//! One step path, [`Plant::step`]; one read-only view of the state, [`Truth`], with named
//! accessors. This module and [`crate::scene`] are the only places that convert glam <->
//! nalgebra.
pub mod contact;
pub mod cylinders;
mod dispatch;
pub mod env;
mod flange;
mod loader;
pub mod multibody;
mod probes;
pub mod world;

pub use contact::{normal_force, switching, ContactSource};
pub use loader::{collider_shape, mass_properties};
pub use multibody::Multibody;

use crate::model::{Iso, RobotModel};
use crate::scenario::{ContactMode, Scenario};
use crate::scene::Layout;
use crate::Real;
use env::Environment;
use nalgebra::{Point3, Vector3};
use std::time::{Duration, Instant};

type V3 = Vector3<Real>;

/// The erector and its environment in one rapier world.
pub struct Plant {
    mb: Multibody,
    env: Environment,
    /// Wall time spent inside the engine's own step (`world.step()`), for the benchmark's
    /// loop-overhead figure (not an output of the simulation).
    engine_time: Duration,
    /// Called with `true` just before and `false` just after the engine's own step (for
    /// profiling and allocation accounting: rapier's step allocates inside).
    engine_observer: Option<fn(bool)>,
    /// The flange sensor's payload, tracked every step (see [`Plant::track_flange`]).
    flange: Option<flange::Flange>,
    /// The joints' Coulomb friction (model order, N m or N; empty: none), smoothed as
    /// `c tanh(q̇ / v)`, and the scratch of the efforts it leaves.
    coulomb: Vec<Real>,
    coulomb_v: Real,
    tau_net: Vec<Real>,
}

impl Plant {
    /// Builds the world of a scenario: the multibody of `nominal` (the truth's description)
    /// with `locked` joints held, configured from `sc.sim`, started at `q`, and the scene.
    pub fn build(
        nominal: &RobotModel,
        sc: &Scenario,
        locked: &[(usize, Real)],
        q: &[Real],
        segment_link: usize,
    ) -> Plant {
        let mut mb = Multibody::new(nominal, true, locked, sc.sim.dt_s);
        mb.configure(&sc.sim);
        mb.set_state(q, &vec![0.0; q.len()]);
        let env = Environment::build(&mut mb, sc, segment_link);
        Plant {
            mb,
            env,
            engine_time: Duration::ZERO,
            engine_observer: None,
            flange: None,
            coulomb: Vec::new(),
            coulomb_v: 1.0,
            tau_net: Vec::new(),
        }
    }

    /// The joints' friction beyond the URDF's viscous damping: Coulomb levels `coulomb`
    /// (model order) smoothed over `v` (rad/s or m/s), and the engine's viscous damping
    /// scaled per joint by `viscous_scale`.
    pub fn set_friction(&mut self, coulomb: &[Real], v: Real, viscous_scale: &[Real]) {
        if coulomb.iter().any(|c| *c != 0.0) {
            self.coulomb = coulomb.to_vec();
            self.coulomb_v = v;
            self.tau_net = vec![0.0; coulomb.len()];
        }
        if viscous_scale.iter().any(|s| *s != 1.0) {
            let d: Vec<Real> = self
                .mb
                .damping()
                .iter()
                .zip(viscous_scale)
                .map(|(d, s)| d * s)
                .collect();
            self.mb.set_damping(&d);
        }
    }

    /// Tracks the motion of `payload` (mass properties in the frame of the flange sensor's
    /// link, frame `frame` of `model`, the truth's description: what hangs below it), for
    /// [`Truth::flange_wrench_about`].
    pub fn track_flange(&mut self, model: &RobotModel, frame: usize, payload: &crate::model::Body) {
        let mut f = flange::Flange::new(model, frame, payload);
        f.update(&self.mb, self.mb.dt());
        self.flange = Some(f);
    }

    /// One plant step of `dt` from time `t` with the joint efforts `tau`: cylinder targets,
    /// joint efforts, analytic contact (if selected), engine step, contact and cylinder
    /// read-back.
    pub fn step(&mut self, t: Real, tau: &[Real]) {
        if self.coulomb.is_empty() {
            self.mb.set_torques(tau);
        } else {
            // explicit, from the velocity at the start of the step: the tanh's slope c / v
            // times dt over the joint's inertia stays far below 1 (issue 16's levels)
            self.mb.qd_into(&mut self.tau_net);
            for (k, t) in self.tau_net.iter_mut().enumerate() {
                *t = tau[k] - self.coulomb[k] * (*t / self.coulomb_v).tanh();
            }
            self.mb.set_torques(&self.tau_net);
        }
        self.env.command_cylinders(&mut self.mb, t);
        self.mb.apply_torques();
        if self.env.mode == ContactMode::Analytic {
            self.env.apply_analytic(&mut self.mb);
        }
        if let Some(f) = self.engine_observer {
            f(true);
        }
        let t0 = Instant::now();
        self.mb.world.step();
        self.engine_time += t0.elapsed();
        if let Some(f) = self.engine_observer {
            f(false);
        }
        if self.env.mode == ContactMode::Engine {
            self.env.read_engine_contacts(&self.mb);
        }
        self.env.read_cylinders(&self.mb);
        if let Some(f) = &mut self.flange {
            f.update(&self.mb, self.mb.dt());
        }
    }

    /// The engine step alone, as the loop's step takes it (for the benchmark).
    pub fn engine_step(&mut self) {
        self.mb.activate_limits();
        self.mb.world.step();
    }

    pub fn truth(&self) -> Truth<'_> {
        Truth { p: self }
    }

    /// At the start: the leading face's depth in the ring and the acting tips' in the
    /// segment (m), `(source, depth)` for each that overlaps (source 0 the ring, 1.. tips).
    pub fn start_overlaps(&self) -> Vec<(usize, Real)> {
        self.env.start_overlaps(&self.mb)
    }

    pub fn engine_time(&self) -> Duration {
        self.engine_time
    }

    pub fn multibody(&self) -> &Multibody {
        &self.mb
    }

    /// See the field `engine_observer`.
    pub fn set_engine_observer(&mut self, f: Option<fn(bool)>) {
        self.engine_observer = f;
    }

    /// Keep rapier's joint-limit constraints only near the limits (default), or all.
    pub fn set_limit_active_set(&mut self, on: bool) {
        self.mb.limit_active_set = on;
    }
}

/// A read-only view of the plant's state: what the sensors measure and the metrics judge.
/// Acting tips are indexed `a = 0..n_tips()` (the trace's `tip0`, `tip1`, ...).
#[derive(Clone, Copy)]
pub struct Truth<'a> {
    p: &'a Plant,
}

impl Truth<'_> {
    pub fn layout(&self) -> &Layout {
        &self.p.env.layout
    }

    pub fn q_into(&self, out: &mut [Real]) {
        self.p.mb.q_into(out)
    }

    /// Joint positions (model order; locked joints report their value).
    pub fn q(&self) -> Vec<Real> {
        self.p.mb.q()
    }

    /// Joint velocities (model order; 0 for locked joints).
    pub fn qd(&self) -> Vec<Real> {
        self.p.mb.qd()
    }

    pub fn qd_into(&self, out: &mut [Real]) {
        self.p.mb.qd_into(out)
    }

    /// World pose of URDF link `l` (description index).
    pub fn link_pose(&self, l: usize) -> Iso {
        self.p.mb.link_pose(l)
    }

    /// Pose of the segment frame T in W.
    pub fn segment_pose(&self) -> Iso {
        self.p.env.segment_pose(&self.p.mb)
    }

    /// Pose of the ring frame (face plane `y_R = 0`; it moves on its mount in engine mode).
    pub fn ring_pose(&self) -> Iso {
        self.p.env.ring_pose(&self.p.mb)
    }

    /// The ring's collider (its compound of pieces, at the ring body's pose).
    pub fn ring_collider(&self) -> &rapier3d_f64::prelude::Collider {
        &self.p.mb.world.colliders[self.p.env.ring_collider]
    }

    /// Whether the ring has material at `p` (W): the probes' half-space test.
    pub fn ring_contains(&self, p: &V3) -> bool {
        let x_wr = *self.p.mb.world.bodies[self.p.env.ring_body].position();
        self.p.env.ring_contains(&x_wr, p)
    }

    /// Number of cylinders acting on the segment.
    pub fn n_tips(&self) -> usize {
        self.p.env.acting.len()
    }

    /// The placed neighbours' contact on the segment (a ring build), of the last step.
    pub fn neighbours(&self) -> Option<&ContactSource> {
        let e = &self.p.env;
        (!e.placed_colliders.is_empty()).then(|| &e.sources[1 + e.acting.len()])
    }

    /// Every contact source of the last step: `[ring, tip0, tip1, ...]`.
    pub fn sources(&self) -> &[ContactSource] {
        &self.p.env.sources
    }

    pub fn ring(&self) -> &ContactSource {
        &self.p.env.sources[0]
    }

    pub fn tip(&self, a: usize) -> &ContactSource {
        &self.p.env.sources[1 + a]
    }

    /// Ball centre of acting tip `a` (W).
    pub fn tip_position(&self, a: usize) -> V3 {
        self.p.env.tip_position(&self.p.mb, self.p.env.acting[a])
    }

    /// Stroke of acting cylinder `a` (m): the tip's travel along its axis from stroke 0.
    pub fn stroke(&self, a: usize) -> Real {
        let c = &self.p.env.tips[self.p.env.acting[a]].cylinder;
        self.tip_position(a).y - c.p0_W.y
    }

    /// The force the plant applied to acting tip `a`'s body over the last step (W): in
    /// analytic contact the reaction of the tip's contact force, zero without contact (a
    /// rapier user force persists until reset); in engine contact zero (the solver's own).
    pub fn tip_applied_force(&self, a: usize) -> V3 {
        let b = self.p.env.tips[self.p.env.acting[a]].body;
        let f = self.p.mb.world.bodies[b].user_force();
        V3::new(f.x, f.y, f.z)
    }

    /// Acting cylinder `a`'s own force (N, from its motor impulse over the last step).
    pub fn cylinder_force(&self, a: usize) -> Real {
        self.p.env.tips[self.p.env.acting[a]].cylinder_force_n
    }

    /// Sum of the contact wrench on the segment about the point `p` (W): (force, torque).
    pub fn wrench_about(&self, p: &V3) -> (V3, V3) {
        let mut f = V3::zeros();
        let mut t = V3::zeros();
        for s in &self.p.env.sources {
            f += s.force_W;
            t += (s.point_W - p).cross(&s.force_W);
        }
        (f, t)
    }

    /// The wrench the flange sensor's payload transmits to it, about `o` (W): the contact
    /// wrench plus the payload's weight, less its inertial wrench over the last step. The
    /// contact wrench alone where no flange is tracked.
    pub fn flange_wrench_about(&self, o: &V3) -> (V3, V3) {
        let c = self.wrench_about(o);
        match &self.p.flange {
            Some(f) => {
                let g = self.p.mb.world.gravity;
                f.wrench_about(o, c, &V3::new(g.x, g.y, g.z))
            }
            None => c,
        }
    }

    /// The in-plane offset of the leading face's centre (of the segment at pose `X_WT`) from
    /// its slot on the ring face: radial and tangential, in the ring face's plane.
    pub fn in_plane(&self, X_WT: &Iso) -> crate::scene::InPlane {
        let l = self.layout();
        let p = X_WT.transform_point(&Point3::from(l.sector.face_centre(l.sector.w / 2.0)));
        l.ring.in_plane(&self.ring_pose(), &p.coords)
    }

    /// The alignment sensor (issue 18): two laser line sensors at the ends of the leading face's
    /// mean arc read each end's radial step against the ring behind (the ring frame's axis),
    /// at `res`; returns their mean (m) and the roll about T.y it shows (rad, a
    /// positive rotation about T.y raising the +z end).
    pub fn alignment_step(&self, res: Real) -> (Real, Real) {
        let s = &self.layout().sector;
        let (x_wt, x_rw) = (self.segment_pose(), self.ring_pose().inverse());
        let rm = (s.r1 + s.r2) / 2.0;
        let step = |th: Real| {
            let p = x_rw * x_wt * nalgebra::Point3::from(s.point(rm, th, s.w / 2.0));
            let d = p.x.hypot(p.z) - rm;
            if res > 0.0 {
                (d / res).round() * res
            } else {
                d
            }
        };
        let (d0, d1) = (step(-s.phi / 2.0), step(s.phi / 2.0));
        (
            (d0 + d1) / 2.0,
            (d1 - d0) / (2.0 * rm * (s.phi / 2.0).sin()),
        )
    }

    /// Face angle and gap of the segment's leading face against the ring face: the angle
    /// between their normals, and the largest distance of the face's four corners from the
    /// ring-face plane.
    pub fn face_metrics(&self) -> (Real, Real) {
        let x_wt = self.segment_pose();
        let n_t = x_wt.rotation * V3::y();
        let x_wr = self.ring_pose();
        let n_r = x_wr.rotation * V3::y();
        let angle = n_t.dot(&n_r).clamp(-1.0, 1.0).acos();
        let p_r = x_wr.translation.vector;
        let s = &self.layout().sector;
        let mut gap: Real = 0.0;
        for r in [s.r1, s.r2] {
            for th in [-s.phi / 2.0, s.phi / 2.0] {
                let c = x_wt
                    .transform_point(&Point3::from(s.point(r, th, s.w / 2.0)))
                    .coords;
                gap = gap.max(n_r.dot(&(c - p_r)).abs());
            }
        }
        (angle, gap)
    }
}
