//! Small dense helpers for the 4×4 systems of the velocity model and the mass matrices.

// Index loops mirror the textbook formulas (Jacobi rotations) one to one.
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
#[cfg(test)]
fn hadamard_ratio(m: &DMat4) -> f64 {
    let t = m.transpose();
    ratio_of_rows(&[t.x_axis, t.y_axis, t.z_axis, t.w_axis], m.determinant())
}

/// |det| / Π‖row_i‖ for a matrix given by its rows and its determinant.
fn ratio_of_rows(rows: &[DVec4; 4], det: f64) -> f64 {
    let norms_sq = rows.iter().map(|r| r.length_squared()).product::<f64>();
    if norms_sq > 0.0 {
        det.abs() / norms_sq.sqrt()
    } else {
        0.0
    }
}

/// A matrix given by its rows, inverted by cofactors in one pass with its determinant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RowInverse {
    /// M⁻¹ (not finite when M is singular).
    pub inverse: DMat4,
    pub determinant: f64,
    /// [`hadamard_ratio`] of M.
    pub hadamard_ratio: f64,
}

/// Inverts M = rows (Laplace expansion by 2×2 minors), sharing the minors with det M.
pub(crate) fn invert_rows(rows: &[DVec4; 4]) -> RowInverse {
    let (inverse, determinant) = cofactor_inverse(rows);
    RowInverse {
        inverse,
        determinant,
        hadamard_ratio: ratio_of_rows(rows, determinant),
    }
}

/// M⁻¹ and det M for M = rows, by 2×2 minors of the top two rows and of the bottom two: a
/// shallow expression tree (one division), where elimination runs its pivots in series.
#[inline(always)]
fn cofactor_inverse(rows: &[DVec4; 4]) -> (DMat4, f64) {
    let [r0, r1, r2, r3] = *rows;
    // 2×2 minors of the top two rows (s) and of the bottom two (c).
    let s0 = r0.x * r1.y - r1.x * r0.y;
    let s1 = r0.x * r1.z - r1.x * r0.z;
    let s2 = r0.x * r1.w - r1.x * r0.w;
    let s3 = r0.y * r1.z - r1.y * r0.z;
    let s4 = r0.y * r1.w - r1.y * r0.w;
    let s5 = r0.z * r1.w - r1.z * r0.w;
    let c5 = r2.z * r3.w - r3.z * r2.w;
    let c4 = r2.y * r3.w - r3.y * r2.w;
    let c3 = r2.y * r3.z - r3.y * r2.z;
    let c2 = r2.x * r3.w - r3.x * r2.w;
    let c1 = r2.x * r3.z - r3.x * r2.z;
    let c0 = r2.x * r3.y - r3.x * r2.y;
    let det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
    let k = 1.0 / det;
    // Rows of M⁻¹.
    let i0 = DVec4::new(
        r1.y * c5 - r1.z * c4 + r1.w * c3,
        -r0.y * c5 + r0.z * c4 - r0.w * c3,
        r3.y * s5 - r3.z * s4 + r3.w * s3,
        -r2.y * s5 + r2.z * s4 - r2.w * s3,
    );
    let i1 = DVec4::new(
        -r1.x * c5 + r1.z * c2 - r1.w * c1,
        r0.x * c5 - r0.z * c2 + r0.w * c1,
        -r3.x * s5 + r3.z * s2 - r3.w * s1,
        r2.x * s5 - r2.z * s2 + r2.w * s1,
    );
    let i2 = DVec4::new(
        r1.x * c4 - r1.y * c2 + r1.w * c0,
        -r0.x * c4 + r0.y * c2 - r0.w * c0,
        r3.x * s4 - r3.y * s2 + r3.w * s0,
        -r2.x * s4 + r2.y * s2 - r2.w * s0,
    );
    let i3 = DVec4::new(
        -r1.x * c3 + r1.y * c1 - r1.z * c0,
        r0.x * c3 - r0.y * c1 + r0.z * c0,
        -r3.x * s3 + r3.y * s1 - r3.z * s0,
        r2.x * s3 - r2.y * s1 + r2.z * s0,
    );
    (from_rows([i0 * k, i1 * k, i2 * k, i3 * k]), det)
}

/// Eigenvalues of a symmetric 4×4 matrix, ascending.
pub(crate) fn symmetric_eigenvalues(m: &DMat4) -> [f64; 4] {
    let mut a = [[0.0; 4]; 4];
    for (r, row) in a.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = at(m, r, c);
        }
    }
    symmetric_eigen(a).0
}

/// Eigenvalues (ascending) and unit eigenvectors (`vectors[k]` belongs to `values[k]`) of a
/// symmetric N×N matrix, by cyclic Jacobi rotations.
pub(crate) fn symmetric_eigen<const N: usize>(mut a: [[f64; N]; N]) -> ([f64; N], [[f64; N]; N]) {
    // v accumulates the rotations: its columns are the eigenvectors.
    let mut v = [[0.0; N]; N];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..50 {
        let off: f64 = (0..N)
            .flat_map(|r| (0..N).filter(move |&c| c != r).map(move |c| (r, c)))
            .map(|(r, c)| a[r][c] * a[r][c])
            .sum();
        let scale: f64 = (0..N).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-30 * scale.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..N {
            for q in (p + 1)..N {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..N {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                    let (vkp, vkq) = (v[k][p], v[k][q]);
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
                for k in 0..N {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut order: [usize; N] = std::array::from_fn(|i| i);
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let values = order.map(|i| a[i][i]);
    let vectors = order.map(|i| std::array::from_fn(|k| v[k][i]));
    (values, vectors)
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

/// The inverse of a 4×4 symmetric positive definite M (the plant's mass matrix, at every
/// stage), checked positive definite by Sylvester's criterion on its leading minors. By
/// cofactors: each solve is then one matrix product, and no step waits on another's pivot
/// (L·D·Lᵀ's four pivots and its triangular solves run in series; a default cycle's plant steps
/// took about 3 % longer with it, BENCHMARKS.md). M must be exactly symmetric (the plant builds
/// it as half + halfᵀ + D). Built once, it solves for every right-hand side at that M
/// (two Nyström stages share one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PositiveDefiniteInverse(DMat4);

impl PositiveDefiniteInverse {
    /// M⁻¹, or None if M is not positive definite (or not finite).
    #[inline]
    pub(crate) fn new(m: &DMat4) -> Option<Self> {
        // M is symmetric: its columns are its rows.
        let (inverse, det) = cofactor_inverse(&[m.x_axis, m.y_axis, m.z_axis, m.w_axis]);
        let leading_2 = m.x_axis.x * m.y_axis.y - m.y_axis.x * m.x_axis.y;
        // (M⁻¹)₃₃ = det(M's leading 3×3)/det M.
        let leading_3 = inverse.w_axis.w * det;
        let definite = m.x_axis.x > 0.0 && leading_2 > 0.0 && leading_3 > 0.0 && det > 0.0;
        (definite && inverse.is_finite()).then_some(Self(inverse))
    }

    /// x with M·x = b.
    #[inline]
    pub(crate) fn solve(&self, b: DVec4) -> DVec4 {
        self.0 * b
    }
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
        // Each eigenvector satisfies M·v = λ·v.
        let (values, vectors) =
            symmetric_eigen([[4.0, 1.0, 0.5], [1.0, 3.0, -0.2], [0.5, -0.2, 2.0]]);
        let mat = glam::DMat3::from_cols_array(&[4.0, 1.0, 0.5, 1.0, 3.0, -0.2, 0.5, -0.2, 2.0]);
        for (lambda, vector) in values.iter().zip(vectors) {
            let v = glam::DVec3::from_array(vector);
            assert!((v.length() - 1.0).abs() < 1e-12);
            assert!((mat * v - *lambda * v).length() < 1e-12, "{lambda}");
        }
        let b = DVec4::new(1.0, -2.0, 0.5, 3.0);
        let x = PositiveDefiniteInverse::new(&m).unwrap().solve(b);
        assert!((m * x - b).length() < 1e-14);
        assert!(PositiveDefiniteInverse::new(&(-m)).is_none());
        // Symmetric with a positive first pivot, indefinite further down.
        for k in 1..4 {
            let mut indefinite = m;
            indefinite.col_mut(k)[k] = -1.0;
            assert!(
                PositiveDefiniteInverse::new(&indefinite).is_none(),
                "pivot {k}"
            );
        }
    }

    /// Each of Sylvester's leading minors is checked on its own: each matrix has a positive
    /// determinant and fails exactly one minor (M₀₀; the leading 2×2; the leading 3×3, whose
    /// trailing 3×3 minor is positive, so reading the wrong entry of M⁻¹ would pass it).
    #[test]
    fn each_leading_minor_is_checked() {
        for (diagonal, fails) in [
            ([-1.0, -1.0, 1.0, 1.0], "M00"),
            ([1.0, -1.0, -1.0, 1.0], "the leading 2x2 minor"),
            ([1.0, 1.0, -1.0, -1.0], "the leading 3x3 minor"),
        ] {
            let m = diag(DVec4::from_array(diagonal));
            assert!(m.determinant() > 0.0);
            assert!(PositiveDefiniteInverse::new(&m).is_none(), "{fails}");
        }
        assert!(PositiveDefiniteInverse::new(&DMat4::IDENTITY).is_some());
    }

    /// The inverse solves dense symmetric positive definite systems of mixed scales (like a mass
    /// matrix, with its rotor inertias beside the plate's mass) to rounding, and refuses a
    /// positive semi-definite one.
    #[test]
    fn positive_definite_inverse_solves_dense_systems() {
        let mut next = crate::test_noise::uniform_noise(0x9e37_79b9_7f4a_7c15_u64);
        for _ in 0..200 {
            let g = DMat4::from_cols_array(&std::array::from_fn(|_| next()));
            let scales = diag(DVec4::new(1.0, 0.1, 0.01, 1e-3));
            let m = scales * (g.transpose() * g + DMat4::IDENTITY * 0.05) * scales;
            let b = DVec4::new(next(), next(), next(), next());
            let x = PositiveDefiniteInverse::new(&m).unwrap().solve(b);
            let want = m.inverse() * b;
            assert!((x - want).length() < 1e-9 * want.length(), "{x} vs {want}");
            assert!((m * x - b).length() < 1e-12 * b.length().max(1.0));
        }
        let v = DVec4::new(1.0, -2.0, 0.5, 3.0);
        let rank_one = DMat4::from_cols(v * v.x, v * v.y, v * v.z, v * v.w);
        assert!(PositiveDefiniteInverse::new(&rank_one).is_none());
    }

    /// The cofactor inverse agrees with glam's on matrices with mixed scales, like A.
    #[test]
    fn row_inverse_matches_glam() {
        let mut next = crate::test_noise::uniform_noise(0x2545_f491_4f6c_dd1d_u64);
        for _ in 0..200 {
            let rows: [DVec4; 4] =
                std::array::from_fn(|_| DVec4::new(next(), next(), next(), 0.1 * next()));
            let m = from_rows(rows);
            let got = invert_rows(&rows);
            let want = m.inverse();
            assert!((got.determinant - m.determinant()).abs() < 1e-14);
            assert!((got.hadamard_ratio - hadamard_ratio(&m)).abs() < 1e-12);
            let scale = want
                .to_cols_array()
                .iter()
                .fold(1.0_f64, |a, v| a.max(v.abs()));
            for (g, w) in got.inverse.to_cols_array().iter().zip(want.to_cols_array()) {
                assert!((g - w).abs() < 1e-11 * scale, "{g} vs {w}");
            }
        }
    }
}
