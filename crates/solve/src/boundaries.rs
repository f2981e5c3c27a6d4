//! Boundary conditions that act through the particles: clamps and symmetry planes.
//!
//! Clamped particles get the clamp's velocity at every kick. A symmetry plane is represented by
//! mirror ghosts of the particles within one support radius of it: reflected position, velocity
//! with the normal component negated, stress with the shear components that carry one normal
//! index negated. Several planes of different axes also make corner ghosts (reflected in each of
//! them), as the quarter model needs; two parallel planes (a plane-strain slab) each reflect on
//! their own, so the slab must be at least one support radius thick. A particle exactly on a plane
//! gets no ghost of itself.

use rcsph_exchange::particles::NO_CLAMP;
use rcsph_exchange::scene::{Clamp, Side, SymmetryPlane};
use rcsph_exchange::tensor::Sym6;

/// The mirror planes of a model and the ghosts of the current step.
#[derive(Debug, Default)]
pub struct Mirrors {
    planes: Vec<SymmetryPlane>,
    /// Sets of planes (bit p for plane p) a ghost may be reflected in: one plane per axis at most.
    subsets: Vec<u32>,
    /// Ghost g mirrors real particle `source[g]`.
    pub source: Vec<u32>,
    /// Axes reflected for ghost g (bit 0 x, 1 y, 2 z).
    pub axes: Vec<u8>,
    /// Planes ghost g is reflected in (bit p for plane p).
    sets: Vec<u32>,
}

/// Negates the shear components of `t` that carry the normal index of each axis in `axes`.
#[inline]
pub fn reflect_sym(t: &Sym6, axes: u8) -> Sym6 {
    let mut s = *t;
    // Shear [xy, yz, zx] carries one x index in xy and zx, one y in xy and yz, one z in yz and zx.
    if axes & 1 != 0 {
        s[3] = -s[3];
        s[5] = -s[5];
    }
    if axes & 2 != 0 {
        s[3] = -s[3];
        s[4] = -s[4];
    }
    if axes & 4 != 0 {
        s[4] = -s[4];
        s[5] = -s[5];
    }
    s
}

/// A row-major 3x3 matrix (not symmetric in general: `sigma B / rho^2` of the corrected
/// gradient) of a ghost: component (r, c) changes sign when exactly one of r, c is the normal of
/// a plane in `axes`, i.e. `R P R` with `R` the reflection.
#[inline]
pub fn reflect_mat(p: &[f64; 9], axes: u8) -> [f64; 9] {
    let s = [0, 1, 2].map(|k| if axes & (1 << k) != 0 { -1.0 } else { 1.0 });
    let mut out = *p;
    for r in 0..3 {
        for c in 0..3 {
            out[3 * r + c] *= s[r] * s[c];
        }
    }
    out
}

#[inline]
pub fn reflect_vec(v: &[f64; 3], axes: u8) -> [f64; 3] {
    let mut out = *v;
    for (k, c) in out.iter_mut().enumerate() {
        if axes & (1 << k) != 0 {
            *c = -*c;
        }
    }
    out
}

impl Mirrors {
    pub fn new(planes: &[SymmetryPlane]) -> Result<Mirrors, String> {
        if planes.len() > 12 {
            return Err(format!(
                "{} symmetry planes; at most 12 are supported",
                planes.len()
            ));
        }
        let mut subsets = Vec::new();
        for set in 1u32..(1 << planes.len()) {
            let mut axes = 0u8;
            let mut ok = true;
            for (p, plane) in planes.iter().enumerate() {
                if set & (1 << p) != 0 {
                    let bit = 1 << plane.axis.index();
                    ok &= axes & bit == 0;
                    axes |= bit;
                }
            }
            if ok {
                subsets.push(set);
            }
        }
        Ok(Mirrors {
            planes: planes.to_vec(),
            subsets,
            source: Vec::new(),
            axes: Vec::new(),
            sets: Vec::new(),
        })
    }

    pub fn is_empty(&self) -> bool {
        self.planes.is_empty()
    }

    /// Distance of `p` from plane `plane` into the kept side (negative outside).
    #[inline]
    fn depth(plane: &SymmetryPlane, p: &[f64; 3]) -> f64 {
        let d = p[plane.axis.index()] - plane.at;
        match plane.keep {
            Side::Positive => d,
            Side::Negative => -d,
        }
    }

    /// Finds the ghosts of the real particles at `pos` within `reach` of the planes and appends
    /// their positions to `pos` (which then holds reals followed by ghosts).
    pub fn build(&mut self, pos: &mut Vec<[f64; 3]>, reach: f64) {
        self.source.clear();
        self.axes.clear();
        self.sets.clear();
        if self.planes.is_empty() {
            return;
        }
        let n = pos.len();
        for i in 0..n {
            let p = pos[i];
            for &set in &self.subsets {
                let mut q = p;
                let mut axes = 0u8;
                let mut ok = true;
                for (k, plane) in self.planes.iter().enumerate() {
                    if set & (1 << k) == 0 {
                        continue;
                    }
                    let d = Self::depth(plane, &p);
                    if !(d > 0.0 && d < reach) {
                        ok = false;
                        break;
                    }
                    let a = plane.axis.index();
                    q[a] = 2.0 * plane.at - p[a];
                    axes |= 1 << a;
                }
                if ok {
                    self.source.push(i as u32);
                    self.axes.push(axes);
                    self.sets.push(set);
                    pos.push(q);
                }
            }
        }
    }

    /// Moves the ghosts (`pos[n..]`) with their sources (`pos[..n]`). False when a source is no
    /// longer strictly inside the kept side of a plane it is mirrored in: the ghost set must
    /// then be built again.
    pub fn refresh_positions(&self, pos: &mut [[f64; 3]], n: usize) -> bool {
        let mut ok = true;
        for (g, (&s, &set)) in self.source.iter().zip(&self.sets).enumerate() {
            let p = pos[s as usize];
            let mut q = p;
            for (k, plane) in self.planes.iter().enumerate() {
                if set & (1 << k) != 0 {
                    ok &= Self::depth(plane, &p) > 0.0;
                    let a = plane.axis.index();
                    q[a] = 2.0 * plane.at - p[a];
                }
            }
            pos[n + g] = q;
        }
        ok
    }

    /// Appends the ghosts' copies of points of the reals (reference positions), reflected in
    /// the ghosts' planes as `build` reflects the current positions.
    pub fn extend_points(&self, v: &mut Vec<[f64; 3]>) {
        for (&s, &set) in self.source.iter().zip(&self.sets) {
            let mut q = v[s as usize];
            for (k, plane) in self.planes.iter().enumerate() {
                if set & (1 << k) != 0 {
                    let a = plane.axis.index();
                    q[a] = 2.0 * plane.at - q[a];
                }
            }
            v.push(q);
        }
    }

    /// Appends the ghosts' copies of a scalar per-particle array.
    pub fn extend_scalar<T: Copy>(&self, v: &mut Vec<T>) {
        for &s in &self.source {
            v.push(v[s as usize]);
        }
    }
    /// Overwrites the ghost part `v[n..]` of a scalar array from the reals.
    pub fn refresh_scalar(&self, v: &mut [f64], n: usize) {
        for (g, &s) in self.source.iter().enumerate() {
            v[n + g] = v[s as usize];
        }
    }
    /// Appends the ghosts' copies of a vector array, reflected.
    pub fn extend_vec(&self, v: &mut Vec<[f64; 3]>) {
        for (g, &s) in self.source.iter().enumerate() {
            v.push(reflect_vec(&v[s as usize], self.axes[g]));
        }
    }
    /// Overwrites the ghost part of a symmetric-tensor array from the reals, reflected.
    pub fn refresh_sym(&self, v: &mut [Sym6], n: usize) {
        for (g, &s) in self.source.iter().enumerate() {
            v[n + g] = reflect_sym(&v[s as usize], self.axes[g]);
        }
    }

    /// Row-major 3x3 matrices of the ghosts, reflected from their sources (`R P R`).
    pub fn refresh_mat(&self, v: &mut [[f64; 9]], n: usize) {
        for (g, &s) in self.source.iter().enumerate() {
            v[n + g] = reflect_mat(&v[s as usize], self.axes[g]);
        }
    }
}

/// Prescribed velocity of a particle: its clamp's, if it has one.
#[inline]
pub fn clamp_velocity(clamps: &[Clamp], clamp: u16) -> Option<[f64; 3]> {
    (clamp != NO_CLAMP).then(|| clamps[clamp as usize].velocity)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rcsph_exchange::scene::Axis;

    #[test]
    fn matrix_reflection_agrees_with_the_symmetric_one() {
        // Mirror in y: entries (0,1), (1,0), (1,2), (2,1) change sign, as xy and yz of a Sym6.
        let p = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
        assert_eq!(
            reflect_mat(&p, 2),
            [1.0, -2.0, 3.0, -4.0, 5.0, -6.0, 7.0, -8.0, 9.0]
        );
        let t: Sym6 = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let full = |t: &Sym6| [t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2]];
        for axes in 0..8u8 {
            assert_eq!(reflect_mat(&full(&t), axes), full(&reflect_sym(&t, axes)));
        }
    }

    #[test]
    fn quarter_model_gets_corner_ghosts_and_plane_particles_none() {
        let planes = [
            SymmetryPlane {
                axis: Axis::X,
                at: 0.0,
                keep: Side::Positive,
            },
            SymmetryPlane {
                axis: Axis::Y,
                at: 0.0,
                keep: Side::Positive,
            },
        ];
        let mut m = Mirrors::new(&planes).unwrap();
        let mut pos = vec![[0.5, 0.5, 0.0], [0.0, 0.5, 0.0], [5.0, 5.0, 0.0]];
        m.build(&mut pos, 1.0);
        // Particle 0: x ghost, y ghost, corner ghost. Particle 1 is on x = 0: only its y ghost.
        assert_eq!(m.source, vec![0, 0, 0, 1]);
        assert_eq!(
            &pos[3..],
            &[
                [-0.5, 0.5, 0.0],
                [0.5, -0.5, 0.0],
                [-0.5, -0.5, 0.0],
                [0.0, -0.5, 0.0]
            ]
        );
        assert_eq!(m.axes, vec![1, 2, 3, 2]);
        // Other points of the same particles (their initial positions) go to their ghosts
        // through the same planes: here the positions themselves, so the ghosts' own.
        let mut refs = pos[..3].to_vec();
        m.extend_points(&mut refs);
        assert_eq!(refs, pos);
        let mut moved = vec![[1.5, 2.0, 7.0], [3.0, 0.25, -1.0], [9.0, 9.0, 9.0]];
        m.extend_points(&mut moved);
        assert_eq!(
            &moved[3..],
            &[
                [-1.5, 2.0, 7.0],
                [1.5, -2.0, 7.0],
                [-1.5, -2.0, 7.0],
                [3.0, -0.25, -1.0]
            ]
        );
        // Reflecting twice in x and once in y keeps xy (two normal indices) and flips the rest.
        assert_eq!(
            reflect_sym(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], 3),
            [1.0, 2.0, 3.0, 4.0, -5.0, -6.0]
        );
    }

    #[test]
    fn parallel_planes_reflect_separately() {
        let planes = [
            SymmetryPlane {
                axis: Axis::Y,
                at: 0.0,
                keep: Side::Positive,
            },
            SymmetryPlane {
                axis: Axis::Y,
                at: 1.0,
                keep: Side::Negative,
            },
        ];
        let mut m = Mirrors::new(&planes).unwrap();
        let mut pos = vec![[0.0, 0.25, 0.0], [0.0, 0.75, 0.0]];
        m.build(&mut pos, 1.0);
        assert_eq!(
            &pos[2..],
            &[
                [0.0, -0.25, 0.0],
                [0.0, 1.75, 0.0],
                [0.0, -0.75, 0.0],
                [0.0, 1.25, 0.0]
            ]
        );
    }
}
