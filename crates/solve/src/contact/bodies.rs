//! Penalty contact between particles of different bodies, with
//! `model.body_interaction = "contact"` (docs/model.md 17).
//!
//! The SPH sums then skip every pair across bodies ([`crate::neighbours::Neighbours::split_bodies`]),
//! so bodies that touch are not bonded, and this force keeps them apart instead. Each particle is
//! a sphere of diameter dx (the lattice spacing, so the facing rows of two bodies that prep placed
//! side by side just touch): a pair closer than dx overlaps by `delta = dx - r` and repels along
//! the line of centres with `k_ab delta`, frictionless. `k_ab = k_a k_b / (k_a + k_b)` is the
//! series stiffness of the two particles' penalty stiffnesses `kappa M dx` of METHOD.md section
//! 7: against a rigid body a particle is one spring, against another particle two in series.
//! The force derives from the potential `k_ab delta^2 / 2`, of which each particle books half,
//! so the contact energy counts each pair once. Both particles of a pair compute the same force
//! with the opposite sign, bit for bit (`x_ba = -x_ab` exactly and `k_ab` is symmetric), so the
//! exchange conserves momentum to the round-off of the sums.

/// The force on the particle at `pa` (penalty stiffness `ka`) from the particles `across` of
/// other bodies (indices into `pos` and `k`, reals and ghosts), and its half of their energy.
#[inline]
pub fn particle(
    pa: &[f64; 3],
    ka: f64,
    across: &[u32],
    pos: &[[f64; 3]],
    k: &[f64],
    dx: f64,
) -> ([f64; 3], f64) {
    let (mut f, mut energy) = ([0.0; 3], 0.0);
    for &b in across {
        let b = b as usize;
        let x = [pa[0] - pos[b][0], pa[1] - pos[b][1], pa[2] - pos[b][2]];
        let r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        if r2 >= dx * dx || r2 == 0.0 {
            continue;
        }
        let r = r2.sqrt();
        let delta = dx - r;
        let kab = ka * k[b] / (ka + k[b]);
        let s = kab * delta / r;
        for q in 0..3 {
            f[q] += s * x[q];
        }
        energy += 0.25 * kab * delta * delta;
    }
    (f, energy)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two particles pressed together: equal and opposite forces, bit for bit, of the series
    /// stiffness times the overlap, and the pair's energy `k delta^2 / 2` split between them.
    #[test]
    fn a_pair_repels_with_the_series_stiffness_and_conserves_momentum() {
        let dx = 0.01;
        let pos = [[0.0, 0.0, 0.0], [0.006, 0.0052, -0.0031]];
        let k = [3.0e8, 1.1e9];
        let (fa, ea) = particle(&pos[0], k[0], &[1], &pos, &k, dx);
        let (fb, eb) = particle(&pos[1], k[1], &[0], &pos, &k, dx);
        for q in 0..3 {
            assert_eq!(fa[q], -fb[q]);
        }
        let r = (0.006f64.powi(2) + 0.0052f64.powi(2) + 0.0031f64.powi(2)).sqrt();
        let kab = 1.0 / (1.0 / k[0] + 1.0 / k[1]);
        let mag = (fa[0] * fa[0] + fa[1] * fa[1] + fa[2] * fa[2]).sqrt();
        assert!((mag / (kab * (dx - r)) - 1.0).abs() < 1e-12);
        // Pushes a away from b.
        assert!(fa[0] < 0.0 && fa[1] < 0.0 && fa[2] > 0.0);
        assert!(((ea + eb) / (0.5 * kab * (dx - r).powi(2)) - 1.0).abs() < 1e-12);
        // Apart by dx or more: nothing.
        let far = [[0.0, 0.0, 0.0], [dx, 0.0, 0.0]];
        assert_eq!(particle(&far[0], k[0], &[1], &far, &k, dx), ([0.0; 3], 0.0));
    }

    /// The force is minus the gradient of the pair potential `k delta^2 / 2` (central
    /// difference), so leapfrog conserves the energy it books.
    #[test]
    fn the_force_is_the_gradient_of_the_booked_energy() {
        let dx = 0.01;
        let k = [2.0e8, 2.0e8];
        let b = [0.004, -0.003, 0.002];
        let energy = |p: [f64; 3]| {
            let pos = [p, b];
            particle(&pos[0], k[0], &[1], &pos, &k, dx).1 * 2.0
        };
        let a = [0.0, 0.0, 0.0];
        let pos = [a, b];
        let (f, _) = particle(&pos[0], k[0], &[1], &pos, &k, dx);
        let e = 1e-9;
        for q in 0..3 {
            let (mut p, mut m) = (a, a);
            p[q] += e;
            m[q] -= e;
            let grad = (energy(p) - energy(m)) / (2.0 * e);
            assert!(
                (f[q] + grad).abs() < 1e-6 * f[q].abs().max(1.0),
                "{q}: {} vs {}",
                f[q],
                -grad
            );
        }
    }
}
