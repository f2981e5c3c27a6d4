//! A bar that strains along itself (`model.bar_strain = "line"`, docs/model.md 23): the strain
//! rate of a steel-alone bar particle from its own bar's neighbours, and the pair weights that
//! keep the stress term its work conjugate.
//!
//! Why: a bar one particle across has 29 % of the weight of its SPH velocity gradient on its own
//! bar and the rest on the concrete around it, so where the bar's particles move
//! apart through the concrete the stress that follows that gradient does not see it (at 10 mm
//! 28 % of the K2000 bar's elongation was stress-free, docs/validation.md, "The bars' strain and
//! their own length"). Here a bar particle `a` (group `g_a != 0`) takes
//!
//! `L_a = c_a sum_{b in g_a} V_b (v_b - v_a) (x) grad_a W_ab`, with
//! `c_a = 1 / (d . sum_{b in g_a} V_b (x_b - x_a) (x) grad_a W_ab . d)`,
//!
//! over its own bar's neighbours only, `d` the bar's initial axis: `d . L_a . d` is then exact
//! for a velocity linear along the bar (the 1-D corrected gradient), whatever the concrete does.
//! For the power of its stress `V_a sigma_a : L_a` to be what the forces do, `sigma_a` enters the
//! pair term `V_a V_b (sigma_a + sigma_b) . grad` only with its bar neighbours, scaled by `c_a`,
//! and not with the concrete ([`pair_factors`]); the concrete holds the bar through the
//! concrete's own stress, whose velocity gradient sees the bar's particles as before. Every pair
//! term stays antisymmetric, so momentum is conserved. Experimental: in the 25 mm K2000 beam the
//! bond through the concrete's stress alone is weaker than the default's, and the beam deflects
//! 39 % further (docs/model.md 23).

/// The factors `(f_a, f_b)` on `sigma_a` and `sigma_b` in the stress term of the pair a-b, for
/// bar groups `g` (0: not a bar of its own) and axial corrections `c`.
#[inline]
pub fn pair_factors(g_a: u8, g_b: u8, c_a: f64, c_b: f64) -> (f64, f64) {
    let side = |g: u8, other: u8, c: f64| {
        if g == 0 {
            1.0
        } else if g == other {
            c
        } else {
            0.0
        }
    };
    (side(g_a, g_b, c_a), side(g_b, g_a, c_b))
}

/// `c = 1 / (d . m . d)` for the row-major moment sum `m = sum_b V_b x_ba (x) grad`; 0 where the
/// particle has no bar neighbour along its axis (its stress then acts on nothing and its strain
/// rate is zero: a bar particle left alone).
#[inline]
pub fn axial_correction(m: &[f64; 9], d: &[f64; 3]) -> f64 {
    let mut s = 0.0;
    for r in 0..3 {
        for c in 0..3 {
            s += d[r] * m[3 * r + c] * d[c];
        }
    }
    if s > 1e-12 {
        1.0 / s
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bar_acts_on_its_own_bar_only() {
        assert_eq!(pair_factors(0, 0, 0.0, 0.0), (1.0, 1.0));
        assert_eq!(pair_factors(2, 2, 3.0, 4.0), (3.0, 4.0));
        // Bar and concrete: only the concrete's stress.
        assert_eq!(pair_factors(2, 0, 3.0, 0.0), (0.0, 1.0));
        assert_eq!(pair_factors(0, 2, 0.0, 4.0), (1.0, 0.0));
        // Two different bars (a main bar and a link): neither acts on the other.
        assert_eq!(pair_factors(2, 3, 3.0, 4.0), (0.0, 0.0));
    }

    #[test]
    fn the_correction_normalises_the_axial_moment() {
        let m = [2.0, 0.1, 0.0, 0.1, 0.5, 0.0, 0.0, 0.0, 0.25];
        assert_eq!(axial_correction(&m, &[1.0, 0.0, 0.0]), 0.5);
        assert_eq!(axial_correction(&m, &[0.0, 0.0, 1.0]), 4.0);
        assert_eq!(axial_correction(&[0.0; 9], &[1.0, 0.0, 0.0]), 0.0);
    }
}
