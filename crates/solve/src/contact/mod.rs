//! Penalty contact with the rigid impactor and the supports (METHOD.md section 7); contact
//! between bodies of particles is [`bodies`].
//!
//! A particle is a cube of side dx; where it overlaps a rigid body by the depth `delta` it gets
//! the normal force `kappa M_a dx delta` (M_a its P-wave modulus) and the body the opposite, so
//! momentum is exchanged exactly. The force derives from the potential `k delta^2 / 2`, which is
//! the contact energy of the energy balance. The impactor moves along z only (its guides take the
//! sideways reactions). Flat faces and the ends of a cylinder have edges: the depth is always
//! that behind the nearest face, so a particle that comes round an edge is pushed out where it
//! entered and the potential never jumps.

pub mod bodies;

use rcsph_exchange::scene::{self, ImpactorShape, SupportShape, SymmetryPlane, Uplift};
use serde::{Deserialize, Serialize};

/// The rigid impactor: its geometry and its vertical motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Impactor {
    pub shape: ImpactorShape,
    pub radius: f64,
    pub size: [f64; 2],
    /// Axis position in x and y.
    pub x: f64,
    pub y: f64,
    /// Height of the lowest point.
    pub z: f64,
    /// Vertical velocity, up positive.
    pub w: f64,
    /// Vertical acceleration of the last force evaluation.
    pub a: f64,
    /// The modelled share of the mass: halved for each symmetry plane through its axis.
    pub mass: f64,
}

impl Impactor {
    /// The impactor of a scene; `default_at` places it when the scene gives no position.
    pub fn from_scene(
        s: &scene::Impactor,
        planes: &[SymmetryPlane],
        default_at: [f64; 3],
    ) -> Impactor {
        let at = s.position.unwrap_or(default_at);
        let mut mass = s.mass;
        for p in planes {
            let c = [at[0], at[1], f64::NAN][p.axis.index()];
            if c == p.at {
                mass *= 0.5;
            }
        }
        Impactor {
            shape: s.shape,
            radius: s.radius,
            size: s.size,
            x: at[0],
            y: at[1],
            z: at[2],
            w: -s.velocity,
            a: 0.0,
            mass,
        }
    }

    /// Overlap depth and outward unit normal (from the impactor to the particle) of a particle's
    /// cube of half-side `half` centred at `p`.
    #[inline]
    fn overlap(&self, p: &[f64; 3], half: f64) -> Option<(f64, [f64; 3])> {
        match self.shape {
            ImpactorShape::Flat => {
                // A box of the face's footprint, open upward. The depth is that of the nearest
                // face: a particle squeezed up beside the impactor is pushed out sideways, never
                // given the whole height it has climbed at once (which would jump the potential).
                let (ax, ay) = (0.5 * self.size[0] + half, 0.5 * self.size[1] + half);
                let faces = [
                    (p[2] + half - self.z, [0.0, 0.0, -1.0]),
                    (ax - (p[0] - self.x), [1.0, 0.0, 0.0]),
                    (ax + (p[0] - self.x), [-1.0, 0.0, 0.0]),
                    (ay - (p[1] - self.y), [0.0, 1.0, 0.0]),
                    (ay + (p[1] - self.y), [0.0, -1.0, 0.0]),
                ];
                nearest_face(&faces)
            }
            ImpactorShape::Cylinder => {
                // Round across, flat at the two ends: the nearer of the round surface and the end
                // face, for the same reason as the flat impactor's sides.
                let d = [p[0] - self.x, 0.0, p[2] - (self.z + self.radius)];
                let (radial, n) = round_overlap(d, self.radius + half)?;
                let dy = p[1] - self.y;
                let end = 0.5 * self.size[1] + half - dy.abs();
                nearest_face(&[(radial, n), (end, [0.0, dy.signum(), 0.0])])
            }
            ImpactorShape::Sphere => {
                let d = [p[0] - self.x, p[1] - self.y, p[2] - (self.z + self.radius)];
                round_overlap(d, self.radius + half)
            }
        }
    }
}

/// The overlap of a convex body given as the depths of a particle behind each of its faces (with
/// the faces' outward normals): none if any depth is not positive, else the smallest.
#[inline]
fn nearest_face(faces: &[(f64, [f64; 3])]) -> Option<(f64, [f64; 3])> {
    let mut best = faces[0];
    for &f in &faces[1..] {
        if f.0 < best.0 {
            best = f;
        }
    }
    (best.0 > 0.0).then_some(best)
}

/// Depth and normal for a round body: `d` from its centre to the particle, `reach` its radius
/// plus the particle half-size.
#[inline]
fn round_overlap(d: [f64; 3], reach: f64) -> Option<(f64, [f64; 3])> {
    let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if r2 >= reach * reach || r2 == 0.0 {
        return None;
    }
    let r = r2.sqrt();
    Some((reach - r, [d[0] / r, d[1] / r, d[2] / r]))
}

/// Signed gap-overlap with a support (positive when overlapping) and the normal into the beam.
#[inline]
fn support_overlap(s: &scene::Support, p: &[f64; 3], half: f64) -> (f64, [f64; 3]) {
    match s.shape {
        SupportShape::Flat => (s.position[2] - (p[2] - half), [0.0, 0.0, 1.0]),
        SupportShape::Cylinder => {
            let d = [p[0] - s.position[0], 0.0, p[2] - (s.position[2] - s.radius)];
            let r = (d[0] * d[0] + d[2] * d[2]).sqrt().max(f64::MIN_POSITIVE);
            (s.radius + half - r, [d[0] / r, 0.0, d[2] / r])
        }
    }
}

/// Which supports hold a particle down (`uplift = "prevented"`): bit s for support s when the
/// particle's cube starts within half a dx of touching it, over the support's footprint.
pub fn held_mask(supports: &[scene::Support], p0: &[f64; 3], dx: f64) -> u8 {
    let mut mask = 0u8;
    for (s, sup) in supports.iter().enumerate().take(8) {
        if sup.uplift != Uplift::Prevented {
            continue;
        }
        let (delta, _) = support_overlap(sup, p0, 0.5 * dx);
        let over = sup.shape == SupportShape::Flat || (p0[0] - sup.position[0]).abs() <= sup.radius;
        if over && delta > -0.5 * dx {
            mask |= 1 << s;
        }
    }
    mask
}

/// Contact forces on one particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ParticleContact {
    /// Force on the particle from the impactor (the impactor gets minus this).
    pub from_impactor: [f64; 3],
    /// Force on the particle from all supports.
    pub from_supports: [f64; 3],
    /// Force on the particle from particles of other bodies (contact between bodies).
    pub from_bodies: [f64; 3],
    /// Penalty energy `k delta^2 / 2` stored in its contacts.
    pub energy: f64,
}

/// Contact of the particle at `p` (initially at `p0`) with penalty stiffness `k` (`kappa M_a dx`).
///
/// A support pushes where the cube overlaps it. A hold-down (bit s of `held`) also pulls, with the
/// same stiffness, once the particle lifts off beyond where it started (`delta < min(delta0, 0)`),
/// so a particle that starts just clear of a round support is not pulled onto it.
#[inline]
pub fn particle(
    p: &[f64; 3],
    p0: &[f64; 3],
    half: f64,
    k: f64,
    imp: Option<&Impactor>,
    supports: &[scene::Support],
    held: u8,
) -> ParticleContact {
    let mut out = ParticleContact::default();
    if let Some(imp) = imp {
        if let Some((delta, n)) = imp.overlap(p, half) {
            let f = k * delta;
            out.from_impactor = [f * n[0], f * n[1], f * n[2]];
            out.energy += 0.5 * k * delta * delta;
        }
    }
    for (s, sup) in supports.iter().enumerate() {
        let (delta, n) = support_overlap(sup, p, half);
        let stretch = if delta > 0.0 {
            delta
        } else if s < 8 && held & (1 << s) != 0 {
            let anchor = support_overlap(sup, p0, half).0.min(0.0);
            (delta - anchor).min(0.0)
        } else {
            0.0
        };
        if stretch != 0.0 {
            let f = k * stretch;
            for c in 0..3 {
                out.from_supports[c] += f * n[c];
            }
            out.energy += 0.5 * k * stretch * stretch;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_is_minus_gradient_of_energy() {
        let imp = Impactor {
            shape: ImpactorShape::Sphere,
            radius: 0.1,
            size: [0.0; 2],
            x: 0.0,
            y: 0.0,
            z: 0.2,
            w: 0.0,
            a: 0.0,
            mass: 1.0,
        };
        let sup = scene::Support {
            position: [0.3, 0.0, 0.0],
            shape: SupportShape::Cylinder,
            radius: 0.05,
            uplift: Uplift::Free,
        };
        for p in [[0.01, 0.02, 0.2], [0.29, 0.0, 0.001]] {
            let c = particle(
                &p,
                &p,
                0.005,
                1e6,
                Some(&imp),
                std::slice::from_ref(&sup),
                0,
            );
            let e = 1e-7;
            for k in 0..3 {
                let mut a = p;
                let mut b = p;
                a[k] += e;
                b[k] -= e;
                let ea = particle(
                    &a,
                    &p,
                    0.005,
                    1e6,
                    Some(&imp),
                    std::slice::from_ref(&sup),
                    0,
                )
                .energy;
                let eb = particle(
                    &b,
                    &p,
                    0.005,
                    1e6,
                    Some(&imp),
                    std::slice::from_ref(&sup),
                    0,
                )
                .energy;
                let f = c.from_impactor[k] + c.from_supports[k];
                assert!(
                    (-(ea - eb) / (2.0 * e) - f).abs() < 1e-4 * f.abs().max(1.0),
                    "{k}: {f}"
                );
            }
            assert!(c.energy > 0.0);
        }
    }

    #[test]
    fn hold_down_pulls_only_after_lift_off() {
        let sup = scene::Support {
            position: [0.0, 0.0, 0.0],
            shape: SupportShape::Cylinder,
            radius: 0.02,
            uplift: Uplift::Prevented,
        };
        let sups = std::slice::from_ref(&sup);
        // Starts just clear of the roller (offset in x): held, but no force where it started.
        let p0 = [0.004, 0.0, 0.005];
        let held = held_mask(sups, &p0, 0.01);
        assert_eq!(held, 1);
        assert_eq!(
            particle(&p0, &p0, 0.005, 1e6, None, sups, held),
            ParticleContact::default()
        );
        // Lifted by 1 mm: pulled back down, about k * 1 mm.
        let up = [0.004, 0.0, 0.006];
        let c = particle(&up, &p0, 0.005, 1e6, None, sups, held);
        assert!(
            c.from_supports[2] < -900.0 && c.from_supports[2] > -1000.0,
            "{:?}",
            c.from_supports
        );
        // Free roller: nothing.
        assert_eq!(
            particle(&up, &p0, 0.005, 1e6, None, sups, 0),
            ParticleContact::default()
        );
        // The second layer is not held.
        assert_eq!(held_mask(sups, &[0.0, 0.0, 0.015], 0.01), 0);
    }

    /// A particle that climbs beside a flat impactor, or sits beyond a cylinder's end, and then
    /// moves under it: the contact energy must change continuously (before, the depth jumped
    /// from nothing to the whole height climbed, and a 12.5 mm beam run blew up on it), and the
    /// force must still be minus its gradient on the side and end faces.
    #[test]
    fn energy_is_continuous_round_the_edges() {
        let imp = |shape| Impactor {
            shape,
            radius: 0.1,
            size: [0.2, 0.2],
            x: 0.0,
            y: 0.0,
            z: 0.25,
            w: 0.0,
            a: 0.0,
            mass: 1.0,
        };
        let (half, k) = (0.00625, 1e6);
        let e_at = |shape, p: [f64; 3]| particle(&p, &p, half, k, Some(&imp(shape)), &[], 0);
        // Flat: 8 mm above the face, from 2 mm outside the footprint (plus half) inwards in x.
        // Cylinder: level with the lowest point plus 8 mm, from beyond its end inwards in y.
        type Path = Box<dyn Fn(f64) -> [f64; 3]>;
        let paths: [(ImpactorShape, Path); 2] = [
            (
                ImpactorShape::Flat,
                Box::new(move |s| [0.1 + half + 0.002 - s, 0.0, 0.258]),
            ),
            (
                ImpactorShape::Cylinder,
                Box::new(move |s| [0.0, 0.1 + half + 0.002 - s, 0.258]),
            ),
        ];
        for (shape, at) in paths {
            let step = 1e-5;
            let mut prev = e_at(shape, at(0.0));
            assert_eq!(prev.energy, 0.0, "{shape:?} starts clear");
            let mut touched = false;
            for i in 1..=1000 {
                let c = e_at(shape, at(i as f64 * step));
                let f = c.from_impactor.iter().map(|x| x * x).sum::<f64>().sqrt();
                // |dE| <= |f| ds along a path of step ds, with slack for the kink at the edge.
                assert!(
                    (c.energy - prev.energy).abs() <= 1.01 * f * step + 1e-12,
                    "{shape:?} jumps at step {i}: {} -> {}",
                    prev.energy,
                    c.energy
                );
                touched |= c.energy > 0.0;
                prev = c;
            }
            assert!(touched, "{shape:?}: the path enters the impactor");
            // On the side (end) face: the push is sideways and is minus the energy's gradient.
            let p = at(0.004);
            let c = e_at(shape, p);
            let axis = if shape == ImpactorShape::Flat { 0 } else { 1 };
            assert!(
                c.from_impactor[axis] > 0.0 && c.from_impactor[2] == 0.0,
                "{c:?}"
            );
            let e = 1e-7;
            for q in 0..3 {
                let (mut a, mut b) = (p, p);
                a[q] += e;
                b[q] -= e;
                let g = -(e_at(shape, a).energy - e_at(shape, b).energy) / (2.0 * e);
                assert!(
                    (g - c.from_impactor[q]).abs() < 1e-4 * c.from_impactor[axis],
                    "{q}: {g}"
                );
            }
        }
    }
}
