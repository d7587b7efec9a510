use rapier3d_f64::prelude::*;
fn main() {
    let sc = erector::scenario::load_scenario(
        "scenarios/paper.toml".as_ref(),
        &[
            "model_error.enabled=false".into(),
            "sim.t_end_s=9.97".into(),
        ],
    )
    .unwrap();
    let mut b = erector::sim::build(&sc, "models/erector.urdf".as_ref()).unwrap();
    let r = erector::sim::run::run(&mut b, None, |_| {}).unwrap();
    println!("{:?}", r.summary.face_angle_final_rad);
    let w = &b.plant.world;
    for pair in w.narrow_phase.contact_pairs_with(b.env.segment_collider) {
        let other = if pair.collider1 == b.env.segment_collider {
            pair.collider2
        } else {
            pair.collider1
        };
        println!(
            "pair with {:?} (ring {:?}) seg is 1: {}",
            other,
            b.env.ring_collider,
            pair.collider1 == b.env.segment_collider
        );
        for m in pair.solver_manifolds() {
            for sc in &m.data.solver_contacts {
                let id = (sc.contact_id[0] & 0x7fff_ffff) as usize;
                let (p1, p2) = m.data.solver_contact_world_points(sc, &w.bodies);
                println!(
                    "  n {:?} imp {:.3} p {:?} sub {:?}",
                    m.data.normal,
                    m.points[id].data.impulse,
                    p1,
                    (m.subshape1, m.subshape2)
                );
            }
        }
    }
}
