//! `model.bar_strain = "line"` at the level of the SPH sums (docs/model.md 23,
//! `equations::bar_line`): on a lattice with one bar line through it, the bar's strain rate is
//! its own line's to round-off while the neighbourhood's gradient dilutes it, and the stress
//! term with the bar's pair weights conserves momentum and does the work that the bar's and the
//! concrete's stresses do on their strain rates.

use rcsph_solve::equations::velocity_gradient;
use rcsph_solve::neighbours::Neighbours;
use rcsph_solve::passes::{self, Code, Ext, ForceModel, Pairs, Rates};

const N: usize = 9;

/// A 9^3 lattice (dx = 1, h = 1.3, density 2350 and a 3x denser bar) with the bar along x
/// through (y, z) = (4, 4), group 2; `vel` of each particle from its position and whether it is
/// bar.
struct Lattice {
    pos: Vec<[f64; 3]>,
    vel: Vec<[f64; 3]>,
    rho: Vec<f64>,
    group: Vec<u8>,
    /// h = 1.3, m = rho (V = 1), sound speed 1.
    h: Vec<f64>,
    vol: Vec<f64>,
    c: Vec<f64>,
}

impl Lattice {
    /// The passes' inputs: pass 1's with `sfac` empty, pass 2's with the stress factors, `1 / rho`
    /// and the bars' corrections.
    fn ext<'a>(&'a self, sfac: &'a [[f64; 6]], irho: &'a [f64], line_c: &'a [f64]) -> Ext<'a> {
        Ext {
            pos: &self.pos,
            vel: &self.vel,
            rho: &self.rho,
            h: &self.h,
            mass: &self.rho,
            vol: if sfac.is_empty() { &self.vol } else { &[] },
            c: &self.c,
            sfac,
            irho,
            rs: &[],
            pr2: &[],
            group: &self.group,
            line_c,
        }
    }
}

fn lattice(vel: impl Fn([f64; 3], bool) -> [f64; 3]) -> Lattice {
    let (mut pos, mut v, mut rho, mut group) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for k in 0..N {
        for j in 0..N {
            for i in 0..N {
                let x = [i as f64, j as f64, k as f64];
                let bar = j == 4 && k == 4;
                pos.push(x);
                v.push(vel(x, bar));
                rho.push(if bar { 3.0 * 2350.0 } else { 2350.0 });
                group.push(if bar { 2 } else { 0 });
            }
        }
    }
    let m = pos.len();
    Lattice {
        pos,
        vel: v,
        rho,
        group,
        h: vec![1.3; m],
        vol: vec![1.0; m],
        c: vec![1.0; m],
    }
}

/// What pass 1 and the bars' own rates give.
struct Rated {
    /// The neighbourhood's velocity gradient.
    lgrad: Vec<[f64; 9]>,
    /// The bars' own, and their axial corrections.
    line_l: Vec<[f64; 9]>,
    line_c: Vec<f64>,
    pairs: Pairs,
}

fn rates(l: &Lattice) -> Rated {
    let m = l.pos.len();
    let mut nb = Neighbours::default();
    nb.build(&l.pos, &l.h, m, 0.0);
    let e = l.ext(&[], &[], &[]);
    let (mut drho, mut lgrad, mut xsph) = (vec![0.0; m], vec![[0.0; 9]; m], vec![[0.0; 3]; m]);
    let (mut count, mut corr) = (vec![0u32; m], vec![[0.0; 9]; m]);
    let mut pairs = Pairs::default();
    let out = Rates {
        drho: &mut drho,
        lgrad: &mut lgrad,
        xsph: &mut xsph,
        count: &mut count,
        corr: &mut corr,
    };
    passes::rates(&nb, &e, out, None, false, true, &mut pairs, Code::Scalar);
    let axis = vec![[1.0, 0.0, 0.0]; m];
    let (mut line_l, mut line_c) = (vec![[0.0; 9]; m], vec![0.0; m]);
    passes::line_rates(&pairs, &e, &axis, &mut line_l, &mut line_c);
    Rated {
        lgrad,
        line_l,
        line_c,
        pairs,
    }
}

fn index(i: usize, j: usize, k: usize) -> usize {
    (k * N + j) * N + i
}

/// The concrete stretches at G_xx = 1e-3 /s and the bar's particles slide apart through it at
/// a further 4e-3 /s: the bar's own L_xx is 5e-3 to round-off, the neighbourhood's, which
/// METHOD.md's bar particle strains by, reads the concrete's plus a share of the bar's.
#[test]
fn the_bars_strain_rate_is_its_own_lines() {
    let l = lattice(|x, bar| {
        let extra = if bar { 4e-3 * x[0] } else { 0.0 };
        [1e-3 * x[0] + extra, -2e-4 * x[1], 5e-4 * x[0]]
    });
    let Rated {
        lgrad,
        line_l,
        line_c,
        ..
    } = rates(&l);
    let a = index(4, 4, 4);
    assert!(
        (line_l[a][0] - 5e-3).abs() < 1e-15,
        "bar's own L_xx {}",
        line_l[a][0]
    );
    // d v_z / d x along the bar is the concrete's, and the bar sees it along itself too.
    assert!((line_l[a][6] - 5e-4).abs() < 1e-15, "{:?}", line_l[a]);
    let share = (lgrad[a][0] - 1e-3) / 4e-3;
    println!(
        "neighbourhood L_xx {:.4e}: {share:.3} of the bar's own stretch; c = {:.4}",
        lgrad[a][0], line_c[a]
    );
    assert!(share > 0.2 && share < 0.4, "share {share}");
    // Concrete particles have no line rate.
    assert_eq!(line_l[index(4, 3, 4)], [0.0; 9]);
    assert_eq!(line_c[index(4, 3, 4)], 0.0);
}

/// Pass 2 with the bars' pair weights: momentum is conserved, and the power of the forces is
/// minus the stresses' power on the strain rates they are conjugate to, the bar's own for the
/// bar and the neighbourhood's for the concrete, to round-off, for an arbitrary velocity field
/// and stresses (a bar's along its axis).
#[test]
fn the_bars_stress_term_is_conjugate_and_conserves_momentum() {
    // A smooth but non-affine velocity field and a bar that slides a little on its own.
    let l = lattice(|x, bar| {
        let s = if bar { 1.5 } else { 1.0 };
        [
            1e-3 * (0.7 * x[0]).sin() * s,
            2e-3 * (0.3 * x[1] + 0.2 * x[0]).cos(),
            -1e-3 * (0.5 * x[2] * x[0]).sin(),
        ]
    });
    let Rated {
        lgrad,
        line_l,
        line_c,
        pairs,
    } = rates(&l);
    let m = l.pos.len();
    // Stresses: the concrete's varies in space, the bar's is axial.
    let stress: Vec<[f64; 6]> = (0..m)
        .map(|i| {
            let x = l.pos[i];
            if l.group[i] != 0 {
                [3e8 + 1e7 * x[0], 0.0, 0.0, 0.0, 0.0, 0.0]
            } else {
                [
                    1e6 * x[0].cos(),
                    -2e6 + 1e5 * x[1],
                    5e5 * x[2],
                    3e5,
                    -1e5 * x[0],
                    2e5,
                ]
            }
        })
        .collect();
    let sfac: Vec<[f64; 6]> = (0..m).map(|i| stress[i].map(|s| s / l.rho[i])).collect();
    let irho: Vec<f64> = l.rho.iter().map(|r| 1.0 / r).collect();
    let e = l.ext(&sfac, &irho, &line_c);
    let (mut acc, mut visc) = (vec![[0.0; 3]; m], vec![[0.0; 2]; m]);
    let fm = ForceModel {
        alpha: 0.0,
        beta: 0.0,
        artificial_stress: None,
    };
    passes::accelerations(&pairs, &e, fm, &mut acc, &mut visc, Code::fastest());
    let (mut p, mut scale_p) = ([0.0; 3], 0.0f64);
    let (mut force_power, mut stress_power, mut scale_w) = (0.0, 0.0, 0.0f64);
    for i in 0..m {
        let lg = if l.group[i] != 0 { line_l[i] } else { lgrad[i] };
        // sigma : L with V = 1, the symmetric part (sigma is symmetric).
        let (d, _) = velocity_gradient::split(&lg, 1.0);
        let s = &stress[i];
        let w = s[0] * d[0]
            + s[1] * d[1]
            + s[2] * d[2]
            + 2.0 * (s[3] * d[3] + s[4] * d[4] + s[5] * d[5]);
        stress_power += w;
        scale_w = scale_w.max(w.abs());
        for k in 0..3 {
            p[k] += l.rho[i] * acc[i][k];
            scale_p = scale_p.max((l.rho[i] * acc[i][k]).abs());
            force_power += l.rho[i] * acc[i][k] * l.vel[i][k];
        }
    }
    for k in 0..3 {
        assert!(p[k].abs() < 1e-12 * scale_p * m as f64, "momentum {p:?}");
    }
    println!("force power {force_power:.6e}, stress power {stress_power:.6e}");
    assert!(
        (force_power + stress_power).abs() < 1e-10 * scale_w * m as f64,
        "force power {force_power} against stress power {stress_power}"
    );
    // Against the neighbourhood's strain rate for the bar the balance fails: the weights matter.
    let wrong: f64 = (0..m)
        .filter(|&i| l.group[i] != 0)
        .map(|i| {
            let (d, _) = velocity_gradient::split(&lgrad[i], 1.0);
            let (dl, _) = velocity_gradient::split(&line_l[i], 1.0);
            stress[i][0] * (d[0] - dl[0])
        })
        .sum();
    assert!(wrong.abs() > 1e-3 * scale_w, "{wrong}");
}
