//! The tunnel environment: eq. (7)-(8) tip test, eq. (2)-(3) law, and the wrench a held
//! segment feels from the tips and the ring in both contact modes.
use erector::dynamics::{self, crba::crba, DynData};
use erector::plant::{normal_force, switching};
use erector::scenario::{ContactLaw, ContactMode, ContactParams, Scenario};
use erector::scene::{self, tip_can_act, Sector};
use erector::sim::{self, Built};
use nalgebra::Vector3;

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf");

#[test]
fn tip_test_eq7_8_boundaries() {
    let s = Sector {
        r1: 2.35,
        r2: 2.5,
        phi: 44f64.to_radians(),
        w: 1.0,
    };
    let at = |r: f64, th: f64| s.point(r, th, -0.5);
    let h = s.phi / 2.0;
    for (r, th, want) in [
        (2.35, 0.0, true),
        (2.5, 0.0, true),
        (2.35 - 1e-6, 0.0, false),
        (2.5 + 1e-6, 0.0, false),
        (2.425, h, true),
        (2.425, -h, true),
        (2.425, h + 1e-6, false),
        (2.425, -h - 1e-6, false),
        (2.425, 11.25f64.to_radians(), true),
        (2.425, 33.75f64.to_radians(), false),
    ] {
        assert_eq!(tip_can_act(&s, &at(r, th)), want, "r {r}, theta {th}");
    }
    // the paper's layout: 16 cylinders at 11.25° + k 22.5°, two act on the crown segment
    let sc = Scenario::default_named("t");
    let x_wt0 = erector::model::Iso::translation(0.0, -0.5, s.x_c())
        * erector::model::Iso::rotation(Vector3::new(0.0, -std::f64::consts::FRAC_PI_2, 0.0));
    let cyl = scene::cylinders(&sc.cylinders, &sc.segment, &s, &x_wt0, -1.0);
    let acting: Vec<usize> = cyl.iter().filter(|c| c.acts).map(|c| c.index).collect();
    assert_eq!(acting, [0, 15]);
}

#[test]
fn analytic_law_reproduces_eq2_3() {
    let alpha = 1e4;
    // g(x_e) = 1/2, slope alpha/pi at contact, limits 0 and 1
    assert_eq!(switching(alpha, 0.0), 0.5);
    let h = 1e-9;
    let slope = (switching(alpha, h) - switching(alpha, -h)) / (2.0 * h);
    assert!((slope - alpha / std::f64::consts::PI).abs() < 1e-3 * alpha);
    assert!(switching(alpha, 1.0) > 0.9999 && switching(alpha, -1.0) < 1e-4);
    let p = ContactParams {
        alpha_per_m: alpha,
        ke_n_m: 2e6,
        de_n_s_m: 2e4,
    };
    for i in -50..=50 {
        let d = i as f64 * 2e-5;
        for dd in [-0.1, 0.0, 0.05] {
            let g = (alpha * d).atan() / std::f64::consts::PI + 0.5;
            let exact = g * (p.ke_n_m * d + p.de_n_s_m * dd);
            assert_eq!(normal_force(ContactLaw::Exact, &p, d, dd), exact);
            let u = normal_force(ContactLaw::Unilateral, &p, d, dd);
            assert!(u >= 0.0, "unilateral pulled: {u} at {d}, {dd}");
            if d <= 0.0 {
                assert_eq!(u, 0.0);
            } else {
                assert_eq!(u, exact.max(0.0));
            }
        }
    }
    // the exact law pulls before contact
    assert!(normal_force(ContactLaw::Exact, &p, -1e-4, 0.0) < 0.0);
}

#[test]
fn compound_chord_error_is_small() {
    let s = Sector {
        r1: 2.35,
        r2: 2.5,
        phi: 44f64.to_radians(),
        w: 1.0,
    };
    // r2 (1 - cos(phi / 2N)): 0.32 mm at 24 pieces
    let e = s.chord_error(24);
    assert!(
        (e - 2.5 * (1.0 - (s.phi / 48.0).cos())).abs() < 1e-15 && e < 4e-4,
        "{e}"
    );
    // the sector inertia formula reproduces the URDF generator's numbers (independent code)
    let i = s.inertia(1200.0);
    assert!((s.x_c() - 2.366604).abs() < 1e-6);
    for (k, want) in [437.042, 342.524, 105.482].iter().enumerate() {
        assert!((i[(k, k)] - want).abs() < 1e-2, "I[{k}] = {}", i[(k, k)]);
    }
}

/// Runs `t_end` seconds with the joints held by gravity compensation plus a stiff PD about
/// the start pose (the axial slide q3 only damped if `axial_free`).
fn hold(sc: &Scenario, t_end: f64, axial_free: bool, mut each: impl FnMut(&Built, f64)) -> Built {
    let mut b = sim::build(sc, URDF.as_ref()).unwrap();
    let m = b.nominal.clone();
    let mut d = DynData::new(&m);
    let q_star = b.plant.truth().q();
    let dm = crba(&m, &mut d, &q_star).clone();
    let kp = [0.0, 1e6, 1e6, 2e5, 1e5, 1e5, 1e5];
    let kd: Vec<f64> = (0..7)
        .map(|k| 2.0 * (kp[k] * dm[(k, k)]).sqrt() + if k == 3 && axial_free { 2e4 } else { 0.0 })
        .collect();
    let dt = sc.sim.dt_s;
    let mut g = vec![0.0; 7];
    for step in 0..(t_end / dt).round() as usize {
        let t = step as f64 * dt;
        let (q, qd) = (b.plant.truth().q(), b.plant.truth().qd());
        dynamics::gravity(&m, &mut d, &q, &mut g);
        let tau: Vec<f64> = (0..7)
            .map(|k| {
                let k_p = if k == 3 && axial_free { 0.0 } else { kp[k] };
                g[k] + k_p * (q_star[k] - q[k]) - kd[k] * qd[k]
            })
            .collect();
        b.plant.step(t, &tau);
        each(&b, t + dt);
    }
    b
}

fn press_scenario(mode: ContactMode) -> Scenario {
    let mut sc = Scenario::default_named("press");
    sc.contact = mode;
    sc.cylinders.start_gap_m = 0.01;
    sc.cylinders.speed_m_s = 0.05;
    sc.ring.face_y_m = 1.0; // out of reach
    sc
}

/// One tip pushing off-centre on a held segment: the contact wrench about the COG is
/// `f = F_lim ŷ` and `τ = r × f` (paper eq. 5, Fig. 5) in both modes.
#[test]
fn held_segment_off_centre_tip_gives_r_cross_f_in_both_modes() {
    for mode in [ContactMode::Engine, ContactMode::Analytic] {
        let mut sc = press_scenario(mode);
        sc.cylinders.angle0_deg = 5.0; // tips at 5° (acts) and 27.5°, -17.5° ... : check below
        sc.cylinders.spacing_deg = Some(40.0);
        sc.cylinders.count = 9;
        let b = hold(&sc, 1.5, false, |_, _| {});
        let truth = b.plant.truth();
        assert_eq!(truth.n_tips(), 1, "{mode:?}: exactly one tip must act");
        let x_wt = truth.segment_pose();
        let p_t = x_wt.translation.vector;
        let (f, tau) = truth.wrench_about(&p_t);
        let flim = sc.cylinders.force_limit_n;
        // static equilibrium of a saturated cylinder: contact force = relief force (0.5%);
        // the held segment tilts by up to 1.5 mrad under the 148 N m (PD of 1e5 N m/rad), so
        // the face normal, and with it the force, leans by as much: 0.5% of F sideways
        assert!((f.y - flim).abs() < 5e-3 * flim, "{mode:?}: f = {f}");
        assert!(
            f.x.abs() < 5e-3 * flim && f.z.abs() < 5e-3 * flim,
            "{mode:?}: f = {f}"
        );
        // contact point: the tip's axis meets the rear face
        let c = truth.tip_position(0);
        let rear_y = p_t.y - sc.segment.w_m / 2.0;
        let r = Vector3::new(c.x, rear_y, c.z) - p_t;
        let want = r.cross(&Vector3::new(0.0, flim, 0.0));
        assert!(
            (tau - want).norm() < 5e-3 * r.norm() * flim,
            "{mode:?}: τ = {tau}, r × f = {want}"
        );
        // the tip at 5° is at -W.x... its torque about the radial axis W.z has the sign of r × f
        assert!(
            want.z.signum() == tau.z.signum() && want.z.abs() > 50.0,
            "{mode:?}: torque about W.z {}",
            tau.z
        );
        eprintln!(
            "{mode:?}: f = {:.2} N, τ = {:?} (want {:?})",
            f.y,
            tau.as_slice(),
            want.as_slice()
        );
    }
}

/// Two tips press the held segment (free axially) against an aligned ring: the tips stay at
/// their limit, the ring pushes back with their sum near the face centre, the segment does
/// not tunnel, and the two modes agree.
#[test]
fn tips_press_segment_on_ring_both_modes_agree() {
    let mut out = vec![];
    for mode in [ContactMode::Engine, ContactMode::Analytic] {
        let mut sc = press_scenario(mode);
        sc.ring.face_y_m = 0.02;
        sc.ring.rot_x_rad = 0.0;
        let mut max_pen: f64 = 0.0;
        let mut min_cyl = f64::INFINITY;
        let b = hold(&sc, 2.0, true, |b, t| {
            let truth = b.plant.truth();
            max_pen = max_pen.max(truth.ring().penetration_m);
            if t > 1.5 {
                for a in 0..truth.n_tips() {
                    min_cyl = min_cyl.min(truth.cylinder_force(a));
                }
            }
        });
        let flim = sc.cylinders.force_limit_n;
        let truth = b.plant.truth();
        assert_eq!(truth.n_tips(), 2);
        let ring = *truth.ring();
        let tips: f64 = truth.sources()[1..].iter().map(|s| s.force_W.y).sum();
        assert!(
            (tips - 2.0 * flim).abs() < 0.01 * 2.0 * flim,
            "{mode:?}: tips push {tips}"
        );
        assert!(
            (min_cyl - flim).abs() < 0.01 * flim,
            "{mode:?}: cylinder force fell to {min_cyl}"
        );
        assert!(
            (ring.force_W.y + tips).abs() < 0.02 * tips,
            "{mode:?}: ring {} vs tips {tips}",
            ring.force_W.y
        );
        // no tunnelling: penetration stays below rapier's allowed error scale (5 mm) / the
        // analytic spring's F/k
        assert!(max_pen < 5e-3, "{mode:?}: penetration {max_pen}");
        out.push((ring.force_W, ring.point_W, max_pen));
        eprintln!(
            "{mode:?}: ring force {:?} at {:?}, max penetration {max_pen:.2e} m",
            ring.force_W.as_slice(),
            ring.point_W.as_slice()
        );
    }
    let (e, a) = (&out[0], &out[1]);
    assert!(
        (e.0 - a.0).norm() < 0.02 * e.0.norm(),
        "ring force engine {} vs analytic {}",
        e.0,
        a.0
    );
    // the application point: tangentially (W.x here) and axially within 1 cm; radially the
    // rigid engine contact is statically indeterminate across the wall (its impulses sit on
    // the r1/r2 vertices in whatever ratio the solver ends with), so only within the wall
    let (dx, dy, dz) = (
        (e.1.x - a.1.x).abs(),
        (e.1.y - a.1.y).abs(),
        (e.1.z - a.1.z).abs(),
    );
    assert!(
        dx < 0.01 && dy < 0.01 && dz < 0.15,
        "application point engine {} vs analytic {}",
        e.1,
        a.1
    );
}

/// The probes decide "ring material here" by the half-space test of the ring's convex
/// pieces (`Environment::ring_contains`) instead of parry's GJK `contains_point` on the ring
/// compound. The two must agree on every point not within 1 µm of the ring's surface (a
/// point that close can go either way by round-off): 20 000 random points in and around
/// the pieces (their joint gaps included), on a misaligned ring so no face is axis-aligned.
#[test]
fn ring_half_space_test_agrees_with_parry() {
    use rand::{Rng, SeedableRng};
    use rapier3d_f64::prelude::*;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let sc = erector::scenario::load_scenario(
        path.as_ref(),
        &["ring.rot_x_rad=0.05".into(), "ring.rot_z_rad=-0.03".into()],
    )
    .unwrap();
    let b = sim::build(&sc, &sim::setup::resolve_urdf(&sc, path.as_ref())).unwrap();
    let truth = b.plant.truth();
    let col = truth.ring_collider();
    let aabb = col.compute_aabb();
    let (lo, hi) = (aabb.mins, aabb.maxs);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let (mut inside, mut outside, mut near) = (0, 0, 0);
    for _ in 0..20_000 {
        let p = nalgebra::Vector3::new(
            rng.random_range(lo.x - 0.05..hi.x + 0.05),
            rng.random_range(lo.y - 0.05..hi.y + 0.05),
            rng.random_range(lo.z - 0.05..hi.z + 0.05),
        );
        let pv = rapier3d_f64::math::Vector::new(p.x, p.y, p.z);
        let proj = col.shape().project_point(col.position(), pv, false);
        if (proj.point - pv).length() < 1e-6 {
            near += 1;
            continue;
        }
        let want = col.shape().contains_point(col.position(), pv);
        assert_eq!(truth.ring_contains(&p), want, "at {p:?}");
        if want {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    eprintln!("{inside} inside, {outside} outside, {near} within 1 µm");
    // the ring fills a few % of its bounding box: both answers must be well represented
    assert!(
        inside > 200 && outside > 200,
        "{inside} inside, {outside} outside"
    );
}
