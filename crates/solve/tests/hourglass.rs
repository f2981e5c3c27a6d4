//! `model.bar_hourglass` at the level of the SPH sums (docs/model.md 24,
//! `equations::hourglass`): on a lattice with one bar line through it, the bar's hourglass
//! springs are silent for any affine motion (stretch, shear and rotation together), and for a
//! bar whose particles zigzag along it they pull each particle back against its offset, act on
//! the bar only, and keep momentum and angular momentum.

use rcsph_solve::neighbours::Neighbours;
use rcsph_solve::passes::{self, Code, Ext, ForceModel, Hourglass, Pairs, Rates};

const N: usize = 9;

/// Lattice points of a 9^3 block (dx = 1) and whether each is on the bar along x through
/// (y, z) = (4, 4).
fn lattice() -> (Vec<[f64; 3]>, Vec<bool>) {
    let mut pos0 = Vec::new();
    let mut bar = Vec::new();
    for k in 0..N {
        for j in 0..N {
            for i in 0..N {
                pos0.push([i as f64, j as f64, k as f64]);
                bar.push(j == 4 && k == 4);
            }
        }
    }
    (pos0, bar)
}

/// The per-particle inputs at positions `pos`, at rest and free of stress: density 2350 and
/// a 3x denser bar (V = 1, h = 1.3, sound speed 1).
struct Block<'a> {
    pos: &'a [[f64; 3]],
    vel: Vec<[f64; 3]>,
    rho: Vec<f64>,
    h: Vec<f64>,
    vol: Vec<f64>,
    c: Vec<f64>,
}

impl<'a> Block<'a> {
    fn new(pos: &'a [[f64; 3]], bar: &[bool]) -> Block<'a> {
        let m = pos.len();
        Block {
            pos,
            vel: vec![[0.0; 3]; m],
            rho: bar
                .iter()
                .map(|&b| if b { 3.0 * 2350.0 } else { 2350.0 })
                .collect(),
            h: vec![1.3; m],
            vol: vec![1.0; m],
            c: vec![1.0; m],
        }
    }

    /// Pass 1's inputs (`sfac` empty) or pass 2's.
    fn ext<'b>(&'b self, sfac: &'b [[f64; 6]], irho: &'b [f64]) -> Ext<'b> {
        Ext {
            pos: self.pos,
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
            group: &[],
            line_c: &[],
        }
    }
}

/// Pass 1, the bars' stretch and pass 2 at positions `pos` (initial `pos0`) with the hourglass
/// factor `gamma`: the accelerations.
fn accelerations(pos0: &[[f64; 3]], pos: &[[f64; 3]], bar: &[bool], gamma: f64) -> Vec<[f64; 3]> {
    let m = pos.len();
    let b = Block::new(pos, bar);
    let group: Vec<u32> = bar.iter().map(|&b| if b { 2 } else { 0 }).collect();
    let axis: Vec<[f64; 3]> = bar
        .iter()
        .map(|&b| if b { [1.0, 0.0, 0.0] } else { [0.0; 3] })
        .collect();
    let hg = |stretch| Hourglass {
        gamma,
        group: &group,
        axis: &axis,
        pos0,
        stretch,
    };
    let mut nb = Neighbours::default();
    nb.build(pos, &b.h, m, 0.0);
    let (mut drho, mut lgrad, mut xsph) = (vec![0.0; m], vec![[0.0; 9]; m], vec![[0.0; 3]; m]);
    let (mut count, mut corr) = (vec![0u32; m], vec![[0.0; 9]; m]);
    let mut pairs = Pairs::default();
    let mut stretch = vec![1.0; m];
    let e = b.ext(&[], &[]);
    let out = Rates {
        drho: &mut drho,
        lgrad: &mut lgrad,
        xsph: &mut xsph,
        count: &mut count,
        corr: &mut corr,
    };
    passes::rates(&nb, &e, out, None, false, true, &mut pairs, Code::Scalar);
    passes::bar_stretch(&pairs, &e, &hg(&[]), &mut stretch);
    let sfac = vec![[0.0; 6]; m];
    let irho: Vec<f64> = b.rho.iter().map(|r| 1.0 / r).collect();
    let e = b.ext(&sfac, &irho);
    let (mut acc, mut visc) = (vec![[0.0; 3]; m], vec![[0.0; 2]; m]);
    let fm = ForceModel {
        alpha: 0.0,
        beta: 0.0,
        artificial_stress: None,
    };
    passes::accelerations(&pairs, &e, fm, &mut acc, &mut visc, Code::fastest());
    passes::bar_hourglass(&pairs, &e, &hg(&stretch), &mut acc, &mut visc);
    acc
}

fn index(i: usize, j: usize, k: usize) -> usize {
    (k * N + j) * N + i
}

/// The bar's particles offset along it by +-u in turn, the rest at rest on the lattice.
fn zigzag(pos0: &[[f64; 3]], bar: &[bool], u: f64) -> Vec<[f64; 3]> {
    pos0.iter()
        .zip(bar)
        .map(|(x, &b)| {
            let s = if (x[0] as usize).is_multiple_of(2) {
                u
            } else {
                -u
            };
            [x[0] + if b { s } else { 0.0 }, x[1], x[2]]
        })
        .collect()
}

fn largest(acc: &[[f64; 3]]) -> f64 {
    acc.iter().flatten().fold(0.0f64, |m, a| m.max(a.abs()))
}

#[test]
fn the_springs_are_silent_for_an_affine_motion() {
    let (pos0, bar) = lattice();
    let scale = largest(&accelerations(&pos0, &zigzag(&pos0, &bar, 0.05), &bar, 1.0));
    // A 2 % stretch along the bar, shear, and a rotation of 0.3 rad about z, together.
    let (c, s) = (0.3f64.cos(), 0.3f64.sin());
    let g = [[1.02, 0.01, 0.0], [0.0, 0.99, 0.02], [0.0, 0.0, 1.0]];
    let f = [0, 1, 2].map(|r| {
        [0, 1, 2].map(|col| {
            let rot = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
            (0..3).map(|k| rot[r][k] * g[k][col]).sum::<f64>()
        })
    });
    let pos: Vec<[f64; 3]> = pos0
        .iter()
        .map(|x| [0, 1, 2].map(|r| (0..3).map(|k| f[r][k] * x[k]).sum()))
        .collect();
    let acc = accelerations(&pos0, &pos, &bar, 1.0);
    let a = largest(&acc);
    println!("affine: largest hourglass acceleration {a:.3e}, zigzag's {scale:.3e}");
    assert!(a < 1e-12 * scale, "affine motion: {a} against {scale}");
}

#[test]
fn a_zigzag_is_pulled_back_on_the_bar_only_with_momentum_kept() {
    let (pos0, bar) = lattice();
    let u = 0.05;
    let pos = zigzag(&pos0, &bar, u);
    let acc = accelerations(&pos0, &pos, &bar, 1.0);
    let off = accelerations(&pos0, &pos, &bar, 0.0);
    let rho = |i: usize| if bar[i] { 3.0 * 2350.0 } else { 2350.0 };
    // Force and moment sums of the hourglass part (m = rho, V = 1).
    let (mut p, mut l) = ([0.0; 3], [0.0; 3]);
    let mut scale = 0.0f64;
    for i in 0..pos.len() {
        let f: [f64; 3] = [0, 1, 2].map(|k| rho(i) * (acc[i][k] - off[i][k]));
        let x = pos[i];
        let cross = [
            x[1] * f[2] - x[2] * f[1],
            x[2] * f[0] - x[0] * f[2],
            x[0] * f[1] - x[1] * f[0],
        ];
        for k in 0..3 {
            p[k] += f[k];
            l[k] += cross[k];
        }
        scale = scale.max(f[0].abs());
        if !bar[i] {
            assert_eq!(
                acc[i], off[i],
                "concrete particle {i} feels the bar's springs"
            );
        }
    }
    for k in 0..3 {
        assert!(
            p[k].abs() < 1e-12 * scale,
            "net force {p:?} against {scale}"
        );
        assert!(l[k].abs() < 1e-12 * scale * N as f64, "net moment {l:?}");
    }
    // The bar's particles two or more from its ends are pushed against their offsets, along x.
    for i in 2..N - 2 {
        let a = index(i, 4, 4);
        let offset = pos[a][0] - pos0[a][0];
        let da = acc[a][0] - off[a][0];
        assert!(
            da * offset < 0.0,
            "bar particle {i}: offset {offset}, push {da}"
        );
        assert!((acc[a][1] - off[a][1]).abs() < 1e-12 * scale);
    }
    println!("zigzag u = {u}: largest hourglass force {scale:.4e} (gamma 1, M = rho c^2)");
}
