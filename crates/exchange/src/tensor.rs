//! Symmetric 3x3 tensors stored as six numbers, the layout of stress and strain in every file.
//!
//! Order: `[xx, yy, zz, xy, yz, zx]`. Tension positive (METHOD.md section 0).

use nalgebra::{Matrix3, SymmetricEigen};

/// A symmetric tensor `[xx, yy, zz, xy, yz, zx]`.
pub type Sym6 = [f64; 6];

pub const ZERO: Sym6 = [0.0; 6];

pub fn to_matrix(t: &Sym6) -> Matrix3<f64> {
    Matrix3::new(t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2])
}

/// The symmetric part of `m` in six-number form.
pub fn from_matrix(m: &Matrix3<f64>) -> Sym6 {
    [
        m[(0, 0)],
        m[(1, 1)],
        m[(2, 2)],
        0.5 * (m[(0, 1)] + m[(1, 0)]),
        0.5 * (m[(1, 2)] + m[(2, 1)]),
        0.5 * (m[(2, 0)] + m[(0, 2)]),
    ]
}

pub fn trace(t: &Sym6) -> f64 {
    t[0] + t[1] + t[2]
}

/// Deviatoric part `t - tr(t)/3 I`.
pub fn deviator(t: &Sym6) -> Sym6 {
    let m = trace(t) / 3.0;
    [t[0] - m, t[1] - m, t[2] - m, t[3], t[4], t[5]]
}

/// Double contraction `a : b`, shear terms counted twice.
pub fn ddot(a: &Sym6, b: &Sym6) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5])
}

/// Second invariant of the deviator, `J2 = s:s / 2`.
pub fn j2(t: &Sym6) -> f64 {
    let s = deviator(t);
    0.5 * ddot(&s, &s)
}

/// Eigenvalues in ascending order, from nalgebra's symmetric eigen-solver (Jacobi-type, accurate
/// for repeated eigenvalues such as the uniaxial states of a bar).
pub fn principal_values(t: &Sym6) -> [f64; 3] {
    let e = SymmetricEigen::new(to_matrix(t));
    let mut v = [e.eigenvalues[0], e.eigenvalues[1], e.eigenvalues[2]];
    v.sort_by(|a, b| a.total_cmp(b));
    v
}

/// Eigenvalues (ascending) and the matching unit eigenvectors as the columns of a matrix.
pub fn principal_frame(t: &Sym6) -> ([f64; 3], Matrix3<f64>) {
    let e = SymmetricEigen::new(to_matrix(t));
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
    let vals = [
        e.eigenvalues[idx[0]],
        e.eigenvalues[idx[1]],
        e.eigenvalues[idx[2]],
    ];
    let vecs = Matrix3::from_columns(&[
        e.eigenvectors.column(idx[0]),
        e.eigenvectors.column(idx[1]),
        e.eigenvectors.column(idx[2]),
    ]);
    (vals, vecs)
}

/// The closed-form spectral split of a symmetric tensor with nonzero shear: the eigenvalue that
/// stands apart from the other two, its unit eigenvector, and the 2x2 block of the other two in
/// an orthonormal basis of the plane normal to it.
///
/// Why this shape: the trigonometric solution of the characteristic cubic gives the eigenvalue
/// far from the other two to rounding, but a nearly repeated pair only to the square root of
/// rounding (4e-9 on `diag(1, 1, 2)` rotated). So only the apart eigenvalue comes from the cubic
/// (the largest where `det` of the deviator is >= 0, where it stands at least `sqrt(3) p` from
/// the others, else the smallest); its eigenvector is the largest cross product of two rows of
/// `dev(t) - l I`, and the pair are the eigenvalues of the 2x2 block, `mean +- hypot`, exact to
/// rounding also when they coincide. All from the deviator, so a large mean costs no accuracy.
struct Split {
    mean: f64,
    /// Apart eigenvalue of the deviator, its eigenvector.
    apart: f64,
    v: [f64; 3],
    /// Basis of the plane normal to `v` and the deviator's block `[[a, b], [b, d]]` in it.
    u: [f64; 3],
    w: [f64; 3],
    block: [f64; 3],
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot3(&a, &a).sqrt();
    a.map(|x| x / n)
}

/// `x^T S y` for the symmetric `S` of rows `rows`.
fn form(rows: &[[f64; 3]; 3], x: &[f64; 3], y: &[f64; 3]) -> f64 {
    x[0] * dot3(&rows[0], y) + x[1] * dot3(&rows[1], y) + x[2] * dot3(&rows[2], y)
}

/// The split of `t / size`, `size` its largest entry in magnitude (nonzero), so that `p^3` below
/// neither underflows nor overflows; the callers scale back.
fn split(t: &Sym6, size: f64) -> Split {
    let t = &t.map(|x| x / size);
    let mean = trace(t) / 3.0;
    let dev = [
        [t[0] - mean, t[3], t[5]],
        [t[3], t[1] - mean, t[4]],
        [t[5], t[4], t[2] - mean],
    ];
    let off = t[3] * t[3] + t[4] * t[4] + t[5] * t[5];
    let (d0, d1, d2) = (dev[0][0], dev[1][1], dev[2][2]);
    let p = ((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * off) / 6.0).sqrt();
    let det = d0 * (d1 * d2 - t[4] * t[4]) - t[3] * (t[3] * d2 - t[4] * t[5])
        + t[5] * (t[3] * t[4] - d1 * t[5]);
    let r = (0.5 * det / (p * p * p)).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let apart = if r >= 0.0 {
        2.0 * p * phi.cos()
    } else {
        2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos()
    };
    let m = [0, 1, 2].map(|i| {
        let mut row = dev[i];
        row[i] -= apart;
        row
    });
    let c = [
        cross(&m[0], &m[1]),
        cross(&m[0], &m[2]),
        cross(&m[1], &m[2]),
    ];
    let v = unit(
        *c.iter()
            .max_by(|x, y| dot3(x, x).total_cmp(&dot3(y, y)))
            .expect("three cross products"),
    );
    let u = unit(if v[0].abs() > v[1].abs() {
        [-v[2], 0.0, v[0]]
    } else {
        [0.0, v[2], -v[1]]
    });
    let w = cross(&v, &u);
    let block = [form(&dev, &u, &u), form(&dev, &u, &w), form(&dev, &w, &w)];
    Split {
        mean,
        apart,
        v,
        u,
        w,
        block,
    }
}

/// Eigenvalues of the block `[[a, b], [b, d]]`, smaller first.
fn block_values(block: &[f64; 3]) -> (f64, f64) {
    let [a, b, d] = *block;
    let (m, h) = (0.5 * (a + d), (0.5 * (a - d)).hypot(b));
    (m - h, m + h)
}

/// `k (x (x) y + y (x) x) / 2` added to `out` (`k x (x) x` when `x = y`).
fn add_dyad(out: &mut Sym6, k: f64, x: &[f64; 3], y: &[f64; 3]) {
    out[0] += k * x[0] * y[0];
    out[1] += k * x[1] * y[1];
    out[2] += k * x[2] * y[2];
    out[3] += 0.5 * k * (x[0] * y[1] + x[1] * y[0]);
    out[4] += 0.5 * k * (x[1] * y[2] + x[2] * y[1]);
    out[5] += 0.5 * k * (x[2] * y[0] + x[0] * y[2]);
}

/// The tensile part `sum_i max(l_i, 0) n_i (x) n_i` of `t` (eigenvalues `l_i`, unit
/// eigenvectors `n_i`), in closed form (the private `Split`): the apart eigenvalue's share along its
/// eigenvector, plus the tensile part of the 2x2 block (the block itself, nothing, or its larger
/// eigenvalue along the block's eigenvector at angle `atan2(2b, a - d) / 2`).
pub fn tensile_part(t: &Sym6) -> Sym6 {
    if t[3] == 0.0 && t[4] == 0.0 && t[5] == 0.0 {
        return [t[0].max(0.0), t[1].max(0.0), t[2].max(0.0), 0.0, 0.0, 0.0];
    }
    let size = t.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let s = split(t, size);
    let mut out = ZERO;
    let apart = s.apart + s.mean;
    if apart > 0.0 {
        add_dyad(&mut out, apart, &s.v, &s.v);
    }
    let (lo, hi) = block_values(&s.block);
    let [a, b, d] = s.block;
    if lo + s.mean >= 0.0 {
        add_dyad(&mut out, a + s.mean, &s.u, &s.u);
        add_dyad(&mut out, d + s.mean, &s.w, &s.w);
        add_dyad(&mut out, 2.0 * b, &s.u, &s.w);
    } else if hi + s.mean > 0.0 {
        let theta = 0.5 * (2.0 * b).atan2(a - d);
        let (sn, cs) = theta.sin_cos();
        let e = [0, 1, 2].map(|k| cs * s.u[k] + sn * s.w[k]);
        add_dyad(&mut out, hi + s.mean, &e, &e);
    }
    out.map(|x| x * size)
}

/// Largest principal value (the crack-map quantity for a strain tensor).
pub fn max_principal(t: &Sym6) -> f64 {
    principal_values(t)[2]
}

pub fn add_scaled(a: &mut Sym6, b: &Sym6, s: f64) {
    for k in 0..6 {
        a[k] += s * b[k];
    }
}

pub fn scale(a: &Sym6, s: f64) -> Sym6 {
    [a[0] * s, a[1] * s, a[2] * s, a[3] * s, a[4] * s, a[5] * s]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The eigenvalues of [`Split`] (the closed form [`tensile_part`] is built on), ascending,
    /// to check it against nalgebra's.
    fn principal_values_closed(t: &Sym6) -> [f64; 3] {
        if t[3] == 0.0 && t[4] == 0.0 && t[5] == 0.0 {
            let mut v = [t[0], t[1], t[2]];
            v.sort_by(|a, b| a.total_cmp(b));
            return v;
        }
        let size = t.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let s = split(t, size);
        let (lo, hi) = block_values(&s.block);
        let mut v = [s.apart, lo, hi].map(|x| (x + s.mean) * size);
        v.sort_by(|a, b| a.total_cmp(b));
        v
    }

    #[test]
    fn repeated_eigenvalues_are_exact() {
        // diag(1,1,2) rotated: a uniaxial-type state with a repeated eigenvalue.
        let r = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
        let m = r * Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, 2.0)) * r.transpose();
        let v = principal_values(&from_matrix(&m));
        for (got, want) in v.iter().zip([1.0, 1.0, 2.0]) {
            assert!((got - want).abs() < 1e-12, "{v:?}");
        }
        assert!((principal_values(&[1.0, 1.0, 2.0, 0.0, 0.0, 0.0])[2] - 2.0).abs() < 1e-15);
    }

    /// Random symmetric tensors of every sign pattern, and rotated ones with repeated and
    /// near-repeated eigenvalues: the closed forms agree with nalgebra's eigen-solver.
    #[test]
    fn closed_form_values_and_tensile_part_match_the_eigen_solver() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut cases: Vec<Sym6> = (0..2000).map(|_| [0; 6].map(|_| rnd())).collect();
        for diag in [
            [1.0, 1.0, 2.0],
            [-1.0, 2.0, 2.0],
            [3.0, 3.0, 3.0],
            [0.0, 0.0, 5.0],
            [-1.0, 1e-12, 1.0],
            [1.0, 1.0 + 1e-9, -4.0],
            [-2.0, -2.0 + 1e-10, 7.0],
            [1e-300, 2e-300, -1e-300],
        ] {
            for _ in 0..50 {
                let r =
                    nalgebra::Rotation3::from_euler_angles(3.0 * rnd(), 3.0 * rnd(), 3.0 * rnd())
                        .into_inner();
                let d = nalgebra::Vector3::new(diag[0], diag[1], diag[2]);
                cases.push(from_matrix(
                    &(r * Matrix3::from_diagonal(&d) * r.transpose()),
                ));
            }
        }
        cases.push([2.0, -1.0, 0.0, 0.0, 0.0, 0.0]);
        for t in &cases {
            let size = t.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let want = principal_values(t);
            let got = principal_values_closed(t);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() <= 1e-13 * size,
                    "{t:?}: {got:?} {want:?}"
                );
            }
            // The tensile part T of A: A - T and T share eigenvectors, so T (A - T) = 0, and
            // T's eigenvalues are max(l_i, 0). (nalgebra's eigenvectors of close eigenvalues
            // are good to ~1e-10 only, so they are the looser reference.)
            let got = tensile_part(t);
            let (a, g) = (to_matrix(t), to_matrix(&got));
            let resid = (g * (a - g)).norm();
            assert!(resid <= 1e-13 * size * size, "{t:?}: T (A - T) = {resid:e}");
            let pos = want.map(|v| v.max(0.0));
            let vals = principal_values(&got);
            for k in 0..3 {
                assert!(
                    (vals[k] - pos[k]).abs() <= 1e-12 * size,
                    "{t:?}: {vals:?} {pos:?}"
                );
            }
            let (vals, q) = principal_frame(t);
            let pos = vals.map(|v| v.max(0.0));
            let d = nalgebra::Vector3::new(pos[0], pos[1], pos[2]);
            let reference = from_matrix(&(q * Matrix3::from_diagonal(&d) * q.transpose()));
            for k in 0..6 {
                assert!(
                    (got[k] - reference[k]).abs() <= 1e-9 * size,
                    "{t:?}: {got:?}"
                );
            }
        }
    }

    #[test]
    fn invariants() {
        let t = [1.0, 2.0, 3.0, 0.5, -0.25, 0.125];
        assert_eq!(trace(&t), 6.0);
        assert!(trace(&deviator(&t)).abs() < 1e-15);
        let m = to_matrix(&t);
        assert_eq!(from_matrix(&m), t);
        // J2 of a pure shear tau is tau^2.
        assert!((j2(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0]) - 4.0).abs() < 1e-14);
        let (vals, vecs) = principal_frame(&t);
        for (k, &val) in vals.iter().enumerate() {
            let v = vecs.column(k);
            assert!(((m * v) - v * val).norm() < 1e-12);
        }
    }
}
