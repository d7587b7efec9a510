//! The ring's slots and build order (issue 18): slot 0 the key at `key_angle_deg`, slots
//! 1..n round the ring in +angle; each slot's pitch, the segment's span (its pitch less half
//! the design gap of each of its joints), its sides' tapers (the key narrower towards its
//! leading face, its neighbours' key sides matching), and the order it is built in.
use crate::scenario::RingBuild;
use crate::Real;

/// One slot of the ring.
#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    pub index: usize,
    /// Centre angle around the tunnel (rad, from the crown, about +W.y).
    pub angle: Real,
    /// The segment's span at mid-width (rad) and its sides' tapers (deg; the side at -φ/2 of
    /// T, which is its higher-angle side round the tunnel since T.z = x × y points to
    /// decreasing angle, then the side at +φ/2).
    pub phi: Real,
    pub taper_deg: [Real; 2],
    pub key: bool,
}

/// The slots of `rb` for a segment of mean radius `r_mean`.
pub fn slots(rb: &RingBuild, r_mean: Real) -> Vec<Slot> {
    let n = rb.segments;
    let tau = std::f64::consts::TAU;
    let key_pitch = if rb.key_span_deg > 0.0 {
        rb.key_span_deg.to_radians()
    } else {
        tau / n as Real
    };
    let pitch = (tau - key_pitch) / (n - 1) as Real;
    let key_angle = rb.key_angle_deg.to_radians();
    let (gn, gk) = (rb.joint_gap_m / r_mean, rb.key_clearance_m / r_mean);
    (0..n)
        .map(|k| {
            if k == 0 {
                return Slot {
                    index: 0,
                    angle: key_angle,
                    phi: key_pitch - gk,
                    taper_deg: [rb.key_taper_deg; 2],
                    key: true,
                };
            }
            // half the design gap of each joint (the key's clearance beside the key) off
            // each side: the span shrinks by their sum, the centre moves off the bigger one
            let lo = if k == 1 { gk } else { gn };
            let hi = if k == n - 1 { gk } else { gn };
            let angle = key_angle + key_pitch / 2.0 + pitch * (k as Real - 0.5) + (lo - hi) / 4.0;
            let t = -rb.key_taper_deg;
            Slot {
                index: k,
                angle,
                phi: pitch - (lo + hi) / 2.0,
                taper_deg: [
                    if k == n - 1 { t } else { 0.0 },
                    if k == 1 { t } else { 0.0 },
                ],
                key: false,
            }
        })
        .collect()
}

/// The build order: `rb.order` if given, else the slot opposite the key, then alternating
/// sides outwards from it, the key last; cut to `build_count`.
pub fn order(rb: &RingBuild) -> Vec<usize> {
    let n = rb.segments;
    let mut o = if !rb.order.is_empty() {
        rb.order.clone()
    } else {
        let m = n / 2;
        let mut o = vec![m];
        for d in 1..n {
            for s in [m as isize - d as isize, (m + d) as isize] {
                if s >= 1 && s < n as isize {
                    o.push(s as usize);
                }
            }
        }
        o.push(0);
        o
    };
    if rb.build_count > 0 {
        o.truncate(rb.build_count);
    }
    o
}

/// The slots beside slot `k` (lower and higher angle).
pub fn neighbours(k: usize, n: usize) -> [usize; 2] {
    [(k + n - 1) % n, (k + 1) % n]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eight slots: a key of 22.5°, seven of (360 - 22.5)/7°; the spans fill the ring less
    /// the design gaps (6 joints of 0.2 mm, 2 key joints of 2 mm at r 2.425 m); the key's
    /// neighbours carry its taper on their key side; the default order is 4, 3, 5, 2, 6, 1,
    /// 7, then the key.
    #[test]
    fn eight_slots_fill_the_ring_and_the_key_goes_last() {
        let rb = RingBuild::default();
        let s = slots(&rb, 2.425);
        assert_eq!(s.len(), 8);
        let total: Real = s.iter().map(|x| x.phi).sum();
        let gaps = (6.0 * 0.0002 + 2.0 * 0.002) / 2.425;
        assert!(
            (total + gaps - std::f64::consts::TAU).abs() < 1e-12,
            "{total}"
        );
        assert!((s[0].phi - (22.5f64.to_radians() - 0.002 / 2.425)).abs() < 1e-12);
        assert_eq!(s[0].taper_deg, [5.0, 5.0]);
        assert_eq!(
            s[1].taper_deg,
            [0.0, -5.0],
            "its lower-angle side, towards the key"
        );
        assert_eq!(s[7].taper_deg, [-5.0, 0.0]);
        assert_eq!(s[4].taper_deg, [0.0, 0.0]);
        assert!(
            (s[4].angle - std::f64::consts::PI).abs() < 1e-12,
            "slot 4 at the invert"
        );
        assert_eq!(order(&rb), vec![4, 3, 5, 2, 6, 1, 7, 0]);
        let three = RingBuild {
            segments: 3,
            ..RingBuild::default()
        };
        assert_eq!(order(&three), vec![1, 2, 0]);
        assert_eq!(neighbours(0, 8), [7, 1]);
    }
}
