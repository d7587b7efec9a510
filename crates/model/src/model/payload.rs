//! The payload below a link: the links rigidly attached under it (by fixed joints), as one
//! mass. What a flange F/T sensor at that link carries: its weight and inertial wrench are
//! in the reading and must be compensated (issue 15).
use super::{add_mass, Body, Iso, JointKind, RobotDescription};

impl RobotDescription {
    /// The mass properties (mass, COM and inertia about it, in `link`'s frame) of every link
    /// strictly below `link`. Err names the movable joint when the payload is not rigid.
    pub fn payload(&self, link: usize) -> Result<Body, String> {
        let mut acc = Body {
            name: format!("payload below {}", self.links[link].name),
            mass: 0.0,
            com: nalgebra::Vector3::zeros(),
            inertia: nalgebra::Matrix3::zeros(),
        };
        // depth-first from `link`, each child placed by the fixed joints above it
        let mut stack = vec![(link, Iso::identity())];
        while let Some((l, x)) = stack.pop() {
            for j in self.joints.iter().filter(|j| j.parent == l) {
                if j.kind != JointKind::Fixed {
                    return Err(format!(
                        "joint '{}' below link '{}' moves: a flange sensor needs a rigid payload",
                        j.name, self.links[link].name
                    ));
                }
                let xc = x * j.origin;
                let c = &self.links[j.child];
                add_mass(&mut acc, c.mass, &c.com, &c.inertia, &xc);
                stack.push((j.child, xc));
            }
        }
        Ok(acc)
    }
}

#[cfg(test)]
mod tests {
    use crate::model::RobotModel;

    /// The erector's flange carries the segment link alone: 1200 kg at 0.166 m along the
    /// sensor's x (the URDF's `segment_clamp`), its inertia unchanged by the pure
    /// translation. A payload computed from the wrong subtree (the sensor's own 25 kg, or
    /// the head above it) fails this.
    #[test]
    fn the_erector_flange_carries_the_segment() {
        let m = RobotModel::from_file(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/erector.urdf"
        ))
        .unwrap();
        let d = &m.description;
        let s = d.links.iter().position(|l| l.name == "sensor").unwrap();
        let seg = d.links.iter().position(|l| l.name == "segment").unwrap();
        let p = d.payload(s).unwrap();
        assert_eq!(p.mass, 1200.0);
        assert!((p.com - nalgebra::Vector3::new(0.166, 0.0, 0.0)).norm() < 1e-12);
        assert!((p.inertia - d.links[seg].inertia).norm() < 1e-9);
        // above a movable joint it is refused
        let head = d.links.iter().position(|l| l.name == "head_pitch").unwrap();
        assert!(d.payload(head).unwrap_err().contains("q6_yaw"));
        // below the segment: nothing
        assert_eq!(d.payload(seg).unwrap().mass, 0.0);
    }
}
