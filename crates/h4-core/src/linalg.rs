//! Small dense helpers for the 4×4 systems of the velocity model and the mass matrices.

// Index loops mirror the textbook formulas (Jacobi rotations, Cholesky) one to one.
#![allow(clippy::needless_range_loop)]

use glam::{DMat4, DVec4};

/// Builds a matrix from its rows.
pub(crate) fn from_rows(rows: [DVec4; 4]) -> DMat4 {
    DMat4::from_cols(rows[0], rows[1], rows[2], rows[3]).transpose()
}

/// Entry (row, col) of a column-major matrix.
pub(crate) fn at(m: &DMat4, row: usize, col: usize) -> f64 {
    m.col(col)[row]
}

/// Diagonal matrix.
pub(crate) fn diag(d: DVec4) -> DMat4 {
    DMat4::from_diagonal(d)
}

/// Ratio |det M| / Π‖row‖: 1 for orthogonal rows, 0 when singular (Hadamard's inequality).
pub(crate) fn hadamard_ratio(m: &DMat4) -> f64 {
    let t = m.transpose();
    let norms_sq = t.x_axis.length_squared()
        * t.y_axis.length_squared()
        * t.z_axis.length_squared()
        * t.w_axis.length_squared();
    if norms_sq > 0.0 {
        m.determinant().abs() / norms_sq.sqrt()
    } else {
        0.0
    }
}

/// Eigenvalues of a symmetric 4×4 matrix by cyclic Jacobi rotations, ascending.
pub(crate) fn symmetric_eigenvalues(m: &DMat4) -> [f64; 4] {
    let mut a = [[0.0; 4]; 4];
    for (r, row) in a.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = at(m, r, c);
        }
    }
    for _sweep in 0..50 {
        let off: f64 = (0..4)
            .flat_map(|r| (0..4).filter(move |&c| c != r).map(move |c| (r, c)))
            .map(|(r, c)| a[r][c] * a[r][c])
            .sum();
        let scale: f64 = (0..4).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-30 * scale.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..3 {
            for q in (p + 1)..4 {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..4 {
                    let akp = a[k][p];
                    let akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..4 {
                    let apk = a[p][k];
                    let aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut e = [a[0][0], a[1][1], a[2][2], a[3][3]];
    e.sort_by(f64::total_cmp);
    e
}

/// 2-norm condition number σmax/σmin (infinite when singular).
pub(crate) fn condition_number(m: &DMat4) -> f64 {
    let e = symmetric_eigenvalues(&(m.transpose() * *m));
    if e[0] <= 0.0 {
        f64::INFINITY
    } else {
        (e[3] / e[0]).sqrt()
    }
}

/// Lower Cholesky factor L (M = L·Lᵀ) of a symmetric matrix, or None if not positive definite.
fn cholesky(m: &DMat4) -> Option<[[f64; 4]; 4]> {
    let mut l = [[0.0_f64; 4]; 4];
    for i in 0..4 {
        for j in 0..=i {
            let mut sum = at(m, i, j);
            for k in 0..j {
                sum -= l[i][k] * l[j][k];
            }
            if i == j {
                if sum <= 0.0 || !sum.is_finite() {
                    return None;
                }
                l[i][i] = sum.sqrt();
            } else {
                l[i][j] = sum / l[j][j];
            }
        }
    }
    Some(l)
}

/// Solves M·x = b for a symmetric positive definite M; None if M is not.
pub(crate) fn solve_spd(m: &DMat4, b: DVec4) -> Option<DVec4> {
    let l = cholesky(m)?;
    let mut y = [0.0; 4];
    for i in 0..4 {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = [0.0; 4];
    for i in (0..4).rev() {
        let mut s = y[i];
        for k in (i + 1)..4 {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    Some(DVec4::from_array(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_a_known_matrix() {
        let m = from_rows([
            DVec4::new(4.0, 1.0, 0.0, 0.0),
            DVec4::new(1.0, 3.0, 0.0, 0.0),
            DVec4::new(0.0, 0.0, 2.0, 0.0),
            DVec4::new(0.0, 0.0, 0.0, 1.0),
        ]);
        let e = symmetric_eigenvalues(&m);
        let r = (5.0_f64).sqrt();
        let expected = [1.0, 2.0, (7.0 - r) / 2.0, (7.0 + r) / 2.0];
        for (got, want) in e.iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "{e:?}");
        }
        let b = DVec4::new(1.0, -2.0, 0.5, 3.0);
        let x = solve_spd(&m, b).unwrap();
        assert!((m * x - b).length() < 1e-14);
        assert!(solve_spd(&(-m), b).is_none());
    }
}
