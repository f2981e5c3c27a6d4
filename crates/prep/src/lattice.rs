//! The cubic lattice that every body is cut from, and the rule that picks the lattice particles
//! standing for a thin bar.
//!
//! Along an extent `[min, max]` of length `n dx` the centres are `min + (i + 1/2) dx`, so a box of
//! `n dx` holds exactly `n` particles per side and exactly its volume. We compute them as
//! `c + (i - (n-1)/2) dx` about the midpoint `c`, which is the same number in exact arithmetic and
//! makes a lattice centred on 0 exactly mirror-symmetric in floating point too (so a half model
//! is an exact subset of the full one). An extent that is not a multiple of dx gets
//! `n = round(len/dx)` particles, centred; the summary reports the resulting mass error.
//! Round shapes (cylinder, sphere, ring) use centres `c + (i + 1/2) dx` about their own centre
//! across their section, so they are symmetric about it and no particle sits on a plane through it.

use rcsph_exchange::scene::Shape;

/// Tolerance for "on the lattice" and "within the radius": a billionth of dx.
pub const TOL: f64 = 1e-9;

/// Number of lattice layers in an extent of `len`.
pub fn layers(len: f64, dx: f64) -> usize {
    ((len / dx).round() as usize).max(1)
}

/// True when `len` is a whole number of `dx`.
pub fn is_multiple(len: f64, dx: f64) -> bool {
    ((len / dx) - (len / dx).round()).abs() < 1e-6
}

/// Particle centres across `[min, max]`.
pub fn axis_centres(min: f64, max: f64, dx: f64) -> Vec<f64> {
    let n = layers(max - min, dx);
    let c = 0.5 * (min + max);
    (0..n)
        .map(|i| c + (i as f64 - 0.5 * (n as f64 - 1.0)) * dx)
        .collect()
}

/// Centres `c + (i + 1/2) dx` that lie within `half` of `c` (for round sections).
pub fn offset_centres(c: f64, half: f64, dx: f64) -> Vec<f64> {
    let m = (half / dx).ceil() as i64 + 1;
    (-m..m)
        .map(|i| c + (i as f64 + 0.5) * dx)
        .filter(|v| (v - c).abs() <= half + TOL * dx)
        .collect()
}

/// The cross-section lattice points `(a_i, b_j)` standing for a bar of radius `r` whose axis
/// passes through `(a0, b0)`: every point within `r` of the axis; when none is (a bar thinner
/// than the lattice), the nearest point. Nearest points tied in distance are told apart by
/// their distance to `towards` (the section's centre: the bar moves inwards, into the
/// concrete, never into the cover); points still tied (an axis on a mirror line of the section)
/// are all kept, so a symmetric specimen gives a symmetric model.
pub fn bar_section(
    a: &[f64],
    b: &[f64],
    a0: f64,
    b0: f64,
    r: f64,
    dx: f64,
    towards: (f64, f64),
) -> Vec<(usize, usize)> {
    let mut dist: Vec<(f64, f64, usize, usize)> = Vec::new();
    for (i, &ai) in a.iter().enumerate() {
        for (j, &bj) in b.iter().enumerate() {
            let d = ((ai - a0).powi(2) + (bj - b0).powi(2)).sqrt();
            let c = ((ai - towards.0).powi(2) + (bj - towards.1).powi(2)).sqrt();
            dist.push((d, c, i, j));
        }
    }
    let tol = TOL * dx;
    let within: Vec<(usize, usize)> = dist
        .iter()
        .filter(|d| d.0 <= r + tol)
        .map(|d| (d.2, d.3))
        .collect();
    if !within.is_empty() {
        return within;
    }
    let best = dist.iter().map(|d| d.0).fold(f64::INFINITY, f64::min);
    let nearest: Vec<_> = dist.iter().filter(|d| d.0 <= best + tol).collect();
    let inner = nearest.iter().map(|d| d.1).fold(f64::INFINITY, f64::min);
    nearest
        .iter()
        .filter(|d| d.1 <= inner + tol)
        .map(|d| (d.2, d.3))
        .collect()
}

/// True when `p` lies inside `shape` (boundary included, within TOL dx).
pub fn contains(shape: &Shape, p: &[f64; 3], dx: f64) -> bool {
    shape.contains(p, TOL * dx)
}

/// Exact volume of a shape (for the nominal mass).
pub fn volume(shape: &Shape) -> f64 {
    use std::f64::consts::PI;
    match shape {
        Shape::Box { min, max } => (0..3).map(|k| max[k] - min[k]).product(),
        Shape::Sphere { radius, .. } => 4.0 / 3.0 * PI * radius.powi(3),
        Shape::Cylinder { radius, length, .. } => PI * radius * radius * length,
        Shape::Ring {
            inner_radius,
            outer_radius,
            thickness,
            ..
        } => PI * (outer_radius * outer_radius - inner_radius * inner_radius) * thickness,
    }
}

/// Lattice particle centres filling `shape`, in x-major order (x outermost, z innermost).
pub fn fill(shape: &Shape, dx: f64) -> Vec<[f64; 3]> {
    let coords: [Vec<f64>; 3] = match shape {
        Shape::Box { min, max } => [0, 1, 2].map(|k| axis_centres(min[k], max[k], dx)),
        Shape::Sphere { centre, radius } => {
            [0, 1, 2].map(|k| offset_centres(centre[k], *radius, dx))
        }
        Shape::Cylinder {
            centre,
            radius,
            length,
            axis,
        }
        | Shape::Ring {
            centre,
            outer_radius: radius,
            thickness: length,
            axis,
            ..
        } => {
            let (ax, _, _) = axis.frame();
            [0, 1, 2].map(|k| {
                if k == ax {
                    axis_centres(centre[k] - 0.5 * length, centre[k] + 0.5 * length, dx)
                } else {
                    offset_centres(centre[k], *radius, dx)
                }
            })
        }
    };
    let mut out = Vec::with_capacity(coords[0].len() * coords[1].len() * coords[2].len());
    for &x in &coords[0] {
        for &y in &coords[1] {
            for &z in &coords[2] {
                let p = [x, y, z];
                if contains(shape, &p, dx) {
                    out.push(p);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rcsph_exchange::scene::Axis;

    #[test]
    fn centred_axis_is_mirror_exact() {
        for n in [1usize, 2, 7, 24, 240] {
            let dx = 0.0125;
            let c = axis_centres(-(n as f64) * dx / 2.0, n as f64 * dx / 2.0, dx);
            assert_eq!(c.len(), n);
            for i in 0..n {
                assert_eq!(c[i], -c[n - 1 - i], "n = {n}, i = {i}");
            }
            assert!((c[0] - (-(n as f64) * dx / 2.0 + 0.5 * dx)).abs() < 1e-15);
        }
    }

    #[test]
    fn thin_bar_takes_the_nearest_point_inwards() {
        let a = axis_centres(0.0, 0.1, 0.01);
        let c = (0.05, 0.05);
        // Axis halfway between four lattice points at (0.015|0.025, 0.015|0.025): the inner one.
        assert_eq!(
            bar_section(&a, &a, 0.02, 0.02, 0.003, 0.01, c),
            vec![(2, 2)]
        );
        assert_eq!(
            bar_section(&a, &a, 0.08, 0.02, 0.003, 0.01, c),
            vec![(7, 2)]
        );
        // On the section's mirror line a = 0.05 the two inner points stay tied: both are kept.
        assert_eq!(
            bar_section(&a, &a, 0.05, 0.02, 0.003, 0.01, c),
            vec![(4, 2), (5, 2)]
        );
        // Off-centre thin bar: the single nearest point.
        assert_eq!(
            bar_section(&a, &a, 0.046, 0.052, 0.003, 0.01, c),
            vec![(4, 5)]
        );
        // A bar wider than the lattice: every point within its radius.
        assert_eq!(bar_section(&a, &a, 0.055, 0.055, 0.0115, 0.01, c).len(), 5);
        assert_eq!(bar_section(&a, &a, 0.055, 0.055, 0.015, 0.01, c).len(), 9);
    }

    #[test]
    fn round_shapes_are_symmetric_about_their_centre() {
        let s = Shape::Cylinder {
            centre: [0.0, 0.0, 0.02],
            radius: 0.0032,
            length: 0.0324,
            axis: Axis::Z,
        };
        let p = fill(&s, 0.0004);
        assert!(
            p.iter().all(|q| q[0] != 0.0 && q[1] != 0.0),
            "no particle on the planes x = 0, y = 0"
        );
        let sum: [f64; 2] = p.iter().fold([0.0; 2], |s, q| [s[0] + q[0], s[1] + q[1]]);
        assert!(sum[0].abs() < 1e-12 && sum[1].abs() < 1e-12);
        assert_eq!(
            p.iter().filter(|q| q[0] > 0.0 && q[1] > 0.0).count() * 4,
            p.len()
        );
    }
}
