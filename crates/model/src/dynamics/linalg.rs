//! Small dense solves on the stack, for the controller's 6×6 systems.
use crate::Real;
use nalgebra::{Matrix6, Vector6};

/// Solves `a x = b` for a 6×6 `a` by Gaussian elimination with partial pivoting, on the
/// stack (nalgebra's generic LU with its permutation bookkeeping was a tenth of the
/// controller update). `None` if a pivot is exactly zero, as nalgebra's `LU::solve`.
pub fn solve6(a: &Matrix6<Real>, b: &Vector6<Real>) -> Option<Vector6<Real>> {
    let mut m = [[0.0; 7]; 6];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().take(6).enumerate() {
            *v = a[(r, c)];
        }
        row[6] = b[r];
    }
    for k in 0..6 {
        let p = (k..6)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap_or(k);
        if m[p][k] == 0.0 {
            return None;
        }
        m.swap(k, p);
        let inv = 1.0 / m[k][k];
        for i in k + 1..6 {
            let f = m[i][k] * inv;
            if f != 0.0 {
                for c in k + 1..7 {
                    m[i][c] -= f * m[k][c];
                }
            }
        }
    }
    let mut x = Vector6::zeros();
    for k in (0..6).rev() {
        let mut acc = m[k][6];
        for c in k + 1..6 {
            acc -= m[k][c] * x[c];
        }
        x[k] = acc / m[k][k];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// `solve6` against nalgebra's LU on random and badly scaled 6×6 systems: the residual
    /// `|A x - b|` within 1e-9 of `|A| |x|` (round-off of partial pivoting at these
    /// condition numbers, below 1e6), and `None` exactly when a row is zero.
    #[test]
    fn solve6_matches_lu_and_reports_a_singular_matrix() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for k in 0..500 {
            let mut a = Matrix6::from_fn(|_, _| rng.random_range(-1.0..1.0));
            if k % 5 == 0 {
                // rows of the erector's J differ by 10³ (m/rad against rad/rad)
                for c in 0..6 {
                    a[(0, c)] *= 1e3;
                }
            }
            let b = Vector6::from_fn(|_, _| rng.random_range(-10.0..10.0));
            let x = solve6(&a, &b).expect("a random matrix is regular");
            let y = a.lu().solve(&b).unwrap();
            let scale = a.abs().max() * x.abs().max();
            assert!((a * x - b).abs().max() < 1e-9 * scale, "residual, draw {k}");
            assert!(
                (x - y).abs().max() < 1e-6 * y.abs().max(),
                "vs LU, draw {k}"
            );
        }
        let mut a = Matrix6::<Real>::identity();
        a.row_mut(4).fill(0.0);
        assert!(solve6(&a, &Vector6::repeat(1.0)).is_none());
        assert!(a.lu().solve(&Vector6::repeat(1.0)).is_none());
    }
}
