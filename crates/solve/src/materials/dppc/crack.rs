//! The fixed smeared crack (`model.tension_damage = "fixed_crack"`, docs/model.md 9.17): crack
//! axes that are set once and then turn with the material, with a normal cut and a sliding cut
//! on each cracked axis.
//!
//! The crack reading of [`super::damage::Tension::cut`] cuts in the current principal frame of
//! the strain and keeps its damage and opening by rank; when that frame turns after a crack has
//! opened, the opening (a plastic strain left where it was made) loads the concrete elastically
//! and no cut sees the shear it makes (docs/model.md 9.16). Here the frame is the crack's own:
//! the principal frame of the effective stress in the step the particle first reaches its
//! tensile strength (axis 0 the largest principal stress, the first crack's normal; axes 1 and 2
//! the directions of the later, orthogonal cracks), co-rotated with the spin like the stress.
//! Each axis `a` with damage `d_a > 0` is a crack:
//! - its normal stress is held at `(1 - d_a) st` by a plastic strain along `a a` (as the crack
//!   reading's cut); its opening, the sum of those strains, is kept, and a compressive normal
//!   stress first closes it at zero stress (`crack_closure = "opening"` of the crack reading:
//!   without it a crack whose strain falls is in compression at once, and the turn of 9.16 loads
//!   a fixed crack just as it loads the crack reading);
//! - while it is open it slides: the shear stress on its plane, in the crack frame, is held at
//!   the aggregate interlock strength of its width ([`Interlock`], width = opening times the
//!   particle size) by a plastic strain along `sym(a b)`, which changes that shear component
//!   alone (isotropic elasticity, no normal part) and dissipates the strength times the slip. A
//!   closed crack carries shear as intact concrete (the cone limits it).
//!
//! The damage of an axis grows, by the law of [`super::damage::Tension::loss`], from the total
//! normal strain along it, in a step where its normal effective stress is tensile and at its
//! softened strength (or the return went to the tensile side of the cone). Axes 1 and 2 crack
//! only across their own normal stress: a later tension between them is held by the cone, not
//! by a new crack direction (the usual limit of fixed orthogonal cracks).

use super::damage::{Tension, TENSILE_FRACTION};
use crate::materials::StrainStep;
use nalgebra::{Matrix3, Vector3};
use rcsph_exchange::tensor::{from_matrix, principal_frame, to_matrix, Sym6};

/// The shear strength of an open crack by aggregate interlock, after the Modified Compression
/// Field Theory (Vecchio and Collins 1986, from Walraven's tests): a crack of width `w` in
/// concrete of strength `fc` with largest aggregate `a` carries at most
/// `v_max = sqrt(fc) / (0.31 + 24 w / (a + 16))` (MPa, mm), and with a compressive stress `p`
/// across it `v = 0.18 v_max + 1.64 p - 0.82 p^2 / v_max`. An open crack here carries no
/// compression (it closes at zero stress first), so its strength is `0.18 v_max`: for K2000
/// (fc 31.7 MPa, a 20 mm) 3.27 MPa when it has just opened (the cone's own strength in pure
/// shear is 3.3 MPa), 2.69 MPa at 0.1 mm, 1.04 MPa at 1 mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interlock {
    /// `sqrt(fc)` with fc in MPa, as a stress (Pa).
    pub scale: f64,
    /// Largest aggregate size (m).
    pub aggregate_size: f64,
}

impl Interlock {
    /// The shear strength (Pa) of a crack `width` (m) wide.
    pub fn strength(&self, width: f64) -> f64 {
        0.18 * self.scale / (0.31 + 24.0 * width.max(0.0) / (self.aggregate_size + 0.016))
    }
}

/// History numbers of a crack frame: its first two axes (the third is their cross product).
pub const FRAME_LEN: usize = 6;

/// The crack axes kept in `h` (columns 0 and 1), or `None` before the particle has cracked (all
/// zero).
pub fn load(h: &[f64]) -> Option<Matrix3<f64>> {
    if h[..FRAME_LEN].iter().all(|&v| v == 0.0) {
        return None;
    }
    let a = Vector3::new(h[0], h[1], h[2]);
    let b = Vector3::new(h[3], h[4], h[5]);
    Some(Matrix3::from_columns(&[a, b, a.cross(&b)]))
}

pub fn store(frame: &Matrix3<f64>, h: &mut [f64]) {
    for r in 0..3 {
        h[r] = frame[(r, 0)];
        h[3 + r] = frame[(r, 1)];
    }
}

/// The frame turned by the spin increment `W dt` (`a + W a`, the vector form of the Jaumann
/// rotation the stress gets), made orthonormal again (Gram-Schmidt, axis 0 first).
pub fn turn(frame: &Matrix3<f64>, spin: &Matrix3<f64>) -> Matrix3<f64> {
    let t = frame + spin * frame;
    let a = t.column(0).normalize();
    let b0 = t.column(1) - a * a.dot(&t.column(1));
    let b = b0.normalize();
    Matrix3::from_columns(&[a, b, a.cross(&b)])
}

/// The crack frame of a particle that cracks now: the principal frame of its effective stress,
/// largest principal stress first, right-handed.
pub fn onset(sigma_bar: &Sym6) -> Matrix3<f64> {
    let (_, v) = principal_frame(sigma_bar);
    let a = v.column(2).into_owned();
    let b = v.column(1).into_owned();
    Matrix3::from_columns(&[a, b, a.cross(&b)])
}

/// The fixed crack's laws for one concrete: its tensile softening, its interlock and its
/// elasticity (Lame constants).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Law {
    pub tension: Tension,
    pub interlock: Interlock,
    pub lambda: f64,
    pub mu: f64,
}

impl Law {
    /// Raises the damage of each crack axis from the total strain along it, where its normal
    /// effective stress is tensile and at its softened strength (`at_strength`), or anywhere tensile
    /// when the return went to the tensile side of the cone (`cone_tension`). Returns whether any
    /// grew.
    pub fn grow(
        &self,
        d: &mut [f64],
        sigma_bar: &Sym6,
        frame: &Matrix3<f64>,
        step: &StrainStep,
        cone_tension: bool,
    ) -> bool {
        let t = &self.tension;
        let sb = frame.transpose() * to_matrix(sigma_bar) * frame;
        let eps = frame.transpose() * to_matrix(&step.strain) * frame;
        let mut grew = false;
        for a in 0..3 {
            let snn = sb[(a, a)];
            if snn <= TENSILE_FRACTION * t.st {
                continue;
            }
            if !cone_tension && snn < t.st * (1.0 - d[a]) * (1.0 - 1e-9) {
                continue;
            }
            let loss = t.loss(eps[(a, a)], step.dx);
            if loss > d[a] {
                d[a] = loss;
                grew = true;
            }
        }
        grew
    }

    /// The normal cuts (and closures), then the sliding cuts, of the cracked axes of `frame` (damage
    /// `d` by axis), on the stress `sigma`, for particles of size `dx`. `opening`, where openings are tracked, holds each axis's
    /// opening strain: a normal cut adds its `dlambda`, a closure (`dlambda < 0`, at most the opening
    /// left) takes it back. Returns the cut stress and its plastic work, each flow read at the stress
    /// it leaves (never negative).
    pub fn cut(
        &self,
        d: &[f64],
        sigma: &Sym6,
        frame: &Matrix3<f64>,
        dx: f64,
        mut opening: Option<&mut [f64]>,
    ) -> (Sym6, f64) {
        let (t, lambda, mu) = (&self.tension, self.lambda, self.mu);
        let mut m = frame.transpose() * to_matrix(sigma) * frame;
        let stiff = lambda + 2.0 * mu;
        let mut work = 0.0;
        for a in 0..3 {
            if d[a] <= 0.0 {
                continue;
            }
            let snn = m[(a, a)];
            let excess = snn - t.st * (1.0 - d[a]);
            let dl = match opening.as_deref() {
                _ if excess > 0.0 => excess / stiff,
                Some(o) if o[a] > 0.0 && snn < 0.0 => (snn / stiff).max(-o[a]),
                _ => continue,
            };
            // A plastic strain dl a a in the crack frame.
            for k in 0..3 {
                m[(k, k)] -= lambda * dl;
            }
            m[(a, a)] -= 2.0 * mu * dl;
            work += m[(a, a)] * dl;
            if let Some(o) = opening.as_deref_mut() {
                o[a] = (o[a] + dl).max(0.0);
            }
        }
        // Sliding: the shear between axes a and b is limited by the weaker of the open cracks among
        // the two (either crack's sliding relieves it).
        let open = |a: usize, m: &Matrix3<f64>| {
            d[a] > 0.0
                && match opening.as_deref() {
                    Some(o) => o[a] > 0.0,
                    None => m[(a, a)] > 0.0,
                }
        };
        for (a, b) in [(0, 1), (1, 2), (0, 2)] {
            let limit = [a, b]
                .into_iter()
                .filter(|&k| open(k, &m))
                .map(|k| {
                    self.interlock
                        .strength(opening.as_deref().map_or(0.0, |o| o[k]) * dx)
                })
                .fold(f64::INFINITY, f64::min);
            if m[(a, b)].abs() > limit {
                // Sliding `dgamma = (|tau| - limit) / mu`, read at the limit.
                work += limit * (m[(a, b)].abs() - limit) / mu;
                let v = limit.copysign(m[(a, b)]);
                m[(a, b)] = v;
                m[(b, a)] = v;
            }
        }
        (from_matrix(&(frame * m * frame.transpose())), work)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::dppc::damage::Reading;

    fn tension() -> Tension {
        Tension::new(20.5e9, 3.16e6, 50.0, Reading::FixedCrack)
    }

    #[test]
    fn the_frame_round_trips_through_the_history_and_turns_rigidly() {
        let f = onset(&[1e6, -2e6, 0.5e6, 0.3e6, 0.0, -0.2e6]);
        assert!((f.transpose() * f - Matrix3::identity()).norm() < 1e-12);
        assert!((f.determinant() - 1.0).abs() < 1e-12);
        let mut h = [0.0; FRAME_LEN];
        assert!(load(&h).is_none());
        store(&f, &mut h);
        assert!((load(&h).unwrap() - f).norm() < 1e-15);
        // 1000 small spins of 1e-3 rad about z turn axis 0 by 1 rad (to first order per step,
        // renormalised: the angle is atan(1e-3) per step).
        let w = Matrix3::new(0.0, -1e-3, 0.0, 1e-3, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut g = Matrix3::identity();
        for _ in 0..1000 {
            g = turn(&g, &w);
        }
        let angle = g[(1, 0)].atan2(g[(0, 0)]);
        assert!((angle - 1000.0 * 1e-3f64.atan()).abs() < 1e-9, "{angle}");
        assert!((g.transpose() * g - Matrix3::identity()).norm() < 1e-12);
    }

    const K2000: Interlock = Interlock {
        scale: 5.628e6,
        aggregate_size: 0.02,
    };

    #[test]
    fn interlock_strength_falls_with_the_crack_width_as_mcft_has_it() {
        // 0.18 sqrt(31.68) / 0.31 = 3.268 MPa just opened, / (0.31 + 24 * 0.1 / 36) at 0.1 mm,
        // and at 1 mm.
        assert!((K2000.strength(0.0) - 3.268e6).abs() < 1e3);
        assert!((K2000.strength(1e-4) - 2.689e6).abs() < 1e3);
        assert!((K2000.strength(1e-3) - 1.037e6).abs() < 1e3);
    }

    #[test]
    fn an_open_crack_slides_and_a_closed_one_holds_shear() {
        let t = tension();
        let (lambda, mu) = crate::materials::lame(20.5e9, 0.17);
        let frame = Matrix3::identity();
        let d = [0.5, 0.0, 0.0];
        let run = |sigma: Sym6, opening: f64| {
            let mut o = [opening, 0.0, 0.0];
            let law = Law {
                tension: t,
                interlock: K2000,
                lambda,
                mu,
            };
            let (s, w) = law.cut(&d, &sigma, &frame, 0.01, Some(&mut o));
            (s, w, o[0])
        };
        // A crack across x opened by 10 % of a 10 mm particle (1 mm wide) under 1 MPa across it
        // (below its softened 1.58 MPa): it slides to its interlock strength at 1 mm, the cut
        // changes nothing but that shear, and it dissipates the strength times the slip.
        let v = K2000.strength(1e-3);
        let (s, w, o) = run([1e6, 0.0, 0.0, 0.0, 0.0, 8e6], 0.1);
        assert!((s[5] - v).abs() < 1e-6, "{s:?}");
        assert!(
            s[0] == 1e6 && s[1] == 0.0 && s[3] == 0.0 && o == 0.1,
            "{s:?}"
        );
        assert!((w - v * (8e6 - v) / mu).abs() < 1e-9 * w, "{w}");
        // Under compression it first closes at zero normal stress and, still open, slides.
        let (s, w, o) = run([-1e6, 0.0, 0.0, 0.0, 0.0, 8e6], 0.1);
        assert!(s[0].abs() < 1e-6 && (s[5] - v).abs() < 1e-3 * v, "{s:?}");
        assert!(o > 0.099 && o < 0.1 && w > 0.0, "{o} {w}");
        // A compression that uses up its opening closes it: it then holds its shear as intact
        // concrete, and stays in compression.
        let (s, w, o) = run([-10e6, 0.0, 0.0, 0.0, 0.0, 8e6], 1e-5);
        assert!(
            o == 0.0 && s[5] == 8e6 && s[0] < -5e6 && w > 0.0,
            "{s:?} {o} {w}"
        );
    }
}
