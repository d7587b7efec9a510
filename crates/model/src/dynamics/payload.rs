//! The wrench a rigid payload exerts on its support (a flange F/T sensor), from its
//! Newton-Euler equations (Featherstone, RBDA §2.13): the support holds it against gravity
//! and makes it accelerate, so it feels `f = m (g − a)` and, about the support point `o`,
//! `τ_o = (c − o) × f − (I α + ω × I ω)`, everything in W (`I` about the COM `c`). The
//! flange truth (contact wrench added) and the controller's payload model both use it.
use super::spatial::V3;
use nalgebra::Matrix3;

/// `(f, τ_o)` the payload transmits to its support at `o`: mass `m`, COM `c`, inertia
/// `i_w` about the COM (W axes), COM acceleration `a`, angular acceleration `alpha`, angular
/// velocity `omega`, gravity `g`.
#[allow(clippy::too_many_arguments)]
pub fn transmitted_wrench(
    m: crate::Real,
    c: &V3,
    o: &V3,
    i_w: &Matrix3<crate::Real>,
    a: &V3,
    alpha: &V3,
    omega: &V3,
    g: &V3,
) -> (V3, V3) {
    let f = (g - a) * m;
    let t = (c - o).cross(&f) - (i_w * alpha + omega.cross(&(i_w * omega)));
    (f, t)
}
