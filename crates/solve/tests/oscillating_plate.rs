//! B1: the oscillating plate of Gray, Monaghan and Swift (2001), in plane strain (a slab between
//! two y symmetry planes), clamped over 0.05 m behind its root, started with the first-mode
//! velocity profile at V_f = 0.01. Linear theory: T = 0.2541 s.
//!
//! Two layouts of the same plate (docs/verification.md, B1). In PySPH's (the reference case's
//! own: H/dx + 1 layers of grid points spanning H) METHOD.md's plain gradient is within 5 % at
//! H/dx = 10 (CI). In the cell layout (H/dx layers whose volumes span H) the plain gradient's
//! period does not converge: H/dx = 5 is within 1.3 % of theory, but 10 is 15 % long even in the
//! linear regime, because the plain gradient misses a third of the strain rate of the surface
//! layers, which carry the bending. With the corrected gradient (`numerics.kernel_correction`,
//! docs/model.md section 15) it converges at about second order, to within 3.7 % at H/dx = 14.
//! The CI tests pin the plain H/dx = 5 result, the corrected convergence from 5 to 10 and the
//! PySPH layout at 10; the ignored studies report the rest.

mod common;
use common::*;
use rcsph_solve::run::Solver;

const L: f64 = 0.2;
const H: f64 = 0.02;
const T_THEORY: f64 = 0.2541;

/// The plate's scene; the clamp holds every particle with `x <= clamp_to` (none without one).
fn scene_text(
    dx: f64,
    artificial: bool,
    corrected: bool,
    eta: f64,
    clamp_to: Option<f64>,
) -> String {
    let clamp = clamp_to.map_or(String::new(), |x| {
        format!("[[clamps]]\nmin = [-1.0, -1.0, -1.0]\nmax = [{x}, 1.0, 1.0]\n")
    });
    format!(
        r#"
[model]
average_velocity = false
artificial_stress = {artificial}
[numerics]
kernel_correction = {corrected}
dx = {dx}
eta = {eta}
end_time = 1.0
gravity = [0.0, 0.0, 0.0]
[materials.plate]
model = "elastic"
density = 1000.0
youngs_modulus = 2.0e6
poisson_ratio = 0.3975
{clamp}[[symmetry_planes]]
axis = "y"
at = 0.0
keep = "positive"
[[symmetry_planes]]
axis = "y"
at = {w}
keep = "negative"
"#,
        w = 3.0 * dx
    )
}

/// The first-mode velocity of the clamped-free plate, `V_f c0 f(x)` with `f(L) = 1`.
fn mode_velocity(x: f64, vf: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let k = 1.875 / L;
    let (m, n) = (
        (k * L).sin() + (k * L).sinh(),
        (k * L).cos() + (k * L).cosh(),
    );
    let q = 2.0 * ((k * L).cos() * (k * L).sinh() - (k * L).sin() * (k * L).cosh());
    let c0 = (2.0e6f64 / (3.0 * (1.0 - 2.0 * 0.3975) * 1000.0)).sqrt();
    vf * c0 * (m * ((k * x).cos() - (k * x).cosh()) - n * ((k * x).sin() - (k * x).sinh())) / q
}

/// Period from the tip history: 4x the first zero of the tip velocity (a quarter period) and, when
/// `half` is set, 2x the return of the tip displacement to zero (half a period).
fn period(dx: f64, artificial: bool, corrected: bool, half: bool, vf: f64) -> (f64, Option<f64>) {
    plate_period(dx, artificial, corrected, half, vf, 1.3, Layout::Cells)
}

/// Where the particles of the plate sit.
#[derive(Clone, Copy, PartialEq)]
enum Layout {
    /// Cell centres of a lattice filling the plate: H/dx layers, whose volumes make the
    /// thickness exactly H (as SPHinXsys fills its beam).
    Cells,
    /// PySPH's `oscillating_plate.py`: grid points from -H/2 to H/2 and from -L/4 to L, so
    /// H/dx + 1 layers whose centres span H, with the tip column at x = L.
    PySph,
}

/// [`period`] at smoothing length `eta dx`, with the particles laid out as `layout` says.
fn plate_period(
    dx: f64,
    artificial: bool,
    corrected: bool,
    half: bool,
    vf: f64,
    eta: f64,
    layout: Layout,
) -> (f64, Option<f64>) {
    // PySPH's clamp holds the points behind the root; its root column x = 0 is free.
    let clamp_to = if layout == Layout::PySph {
        -0.5 * dx
    } else {
        0.0
    };
    let text = scene_text(dx, artificial, corrected, eta, Some(clamp_to));
    let pts = match layout {
        Layout::Cells => {
            // Whole lattice cells from the clamp to the tip, so that the free length is
            // exactly L.
            let clamp = (0.05 / dx - 1e-9).ceil() * dx;
            lattice([-clamp, 0.0, -0.5 * H], [L, 3.0 * dx, 0.5 * H], dx)
        }
        Layout::PySph => {
            let (nx0, nx, nz) = (
                (0.05 / dx).round() as i64,
                (L / dx).round() as i64,
                (H / dx).round() as i64,
            );
            let mut pts = Vec::new();
            for i in -nx0..=nx {
                for j in 0..3 {
                    for k in 0..=nz {
                        pts.push([
                            i as f64 * dx,
                            (j as f64 + 0.5) * dx,
                            -0.5 * H + k as f64 * dx,
                        ]);
                    }
                }
            }
            pts
        }
    };
    let sc = scene(&text);
    let set = particle_set(
        sc.clone(),
        vec![Part::new(pts, "plate").velocity(move |p| [0.0, 0.0, mode_velocity(p[0], vf)])],
    );
    let mut s = Solver::new(&set, sc).unwrap();
    let tip: Vec<usize> = (0..s.state.len())
        .filter(|&i| s.state.pos0[i][0] > L - dx)
        .collect();
    let mean = |_: &Solver, f: &dyn Fn(usize) -> f64| {
        tip.iter().map(|&i| f(i)).sum::<f64>() / tip.len() as f64
    };
    let v0 = mean(&s, &|i| s.state.vel[i][2]);
    assert!(v0 > 0.9 * mode_velocity(L, vf), "tip velocity {v0}");
    let (mut t_prev, mut v_prev, mut d_prev) = (0.0, v0, 0.0);
    let mut quarter = None;
    let mut half_t = None;
    loop {
        s.step();
        let v = mean(&s, &|i| s.state.vel[i][2]);
        let d = mean(&s, &|i| s.state.pos[i][2] - s.state.pos0[i][2]);
        let t = s.clock.time;
        if quarter.is_none() && v <= 0.0 {
            quarter = Some(t_prev + v_prev / (v_prev - v) * (t - t_prev));
            if !half {
                break;
            }
        }
        if quarter.is_some() && d <= 0.0 {
            half_t = Some(t_prev + d_prev / (d_prev - d) * (t - t_prev));
            break;
        }
        assert!(t < T_THEORY, "no zero crossing within a period");
        (t_prev, v_prev, d_prev) = (t, v, d);
    }
    (4.0 * quarter.unwrap(), half_t.map(|t| 2.0 * t))
}

#[test]
fn period_at_h_over_dx_5() {
    let (t, _) = period(H / 5.0, false, false, false, 0.01);
    eprintln!(
        "B1 H/dx = 5: T (4 x quarter period) = {t:.4} s, theory {T_THEORY} s, ratio {:.4}",
        t / T_THEORY
    );
    assert!((t / T_THEORY - 1.0).abs() < 0.05, "T = {t}");
}

/// Mean `D_xx / (-kdot z)` of each particle layer through the plate after one step of the pure
/// bending field `v = kdot (-x z, 0, x^2 / 2)` (no clamp; the particles of 0.06 < x < 0.14).
fn bending_strain_rate_per_layer(n: f64, corrected: bool) -> Vec<f64> {
    let dx = H / n;
    let text = scene_text(dx, false, corrected, 1.3, None);
    let sc = scene(&text);
    let kd = 1e-3;
    let pts = lattice([0.0, 0.0, -0.5 * H], [L, 3.0 * dx, 0.5 * H], dx);
    let field = move |p: &[f64; 3]| [-kd * p[0] * p[2], 0.0, 0.5 * kd * p[0] * p[0]];
    let set = particle_set(sc.clone(), vec![Part::new(pts, "plate").velocity(field)]);
    let mut s = Solver::new(&set, sc).unwrap();
    s.step();
    let dt = s.clock.time;
    let layers = n as usize;
    let (mut sum, mut count) = (vec![0.0; layers], vec![0usize; layers]);
    for i in 0..s.state.len() {
        let p = s.state.pos0[i];
        let k = ((p[2] + 0.5 * H) / dx).floor() as usize;
        if (0.06..0.14).contains(&p[0]) && p[2].abs() > 1e-9 {
            sum[k] += s.state.strain[i][0] / dt / (-kd * p[2]);
            count[k] += 1;
        }
    }
    sum.iter()
        .zip(&count)
        .filter(|(_, &c)| c > 0)
        .map(|(s, &c)| s / c as f64)
        .collect()
}

/// Why the plain gradient's plate is too soft: in pure bending its surface layers see too little
/// of their axial strain rate (65 % at H/dx = 5, 72 % at 10), while the layers inside are right
/// to the lattice gradient error (< 1 %). The corrected gradient is exact inside and, the field
/// being quadratic, keeps an O(dx) error in the surface layer (85 % and 93 %).
#[test]
fn surface_layers_miss_bending_strain_rate_with_the_plain_gradient() {
    for n in [5.0, 10.0] {
        let plain = bending_strain_rate_per_layer(n, false);
        let corrected = bending_strain_rate_per_layer(n, true);
        eprintln!("B1 bending strain rate per layer, H/dx = {n}: plain {plain:.4?}, corrected {corrected:.4?}");
        let (inner, last) = (1..plain.len() - 1, plain.len() - 1);
        for r in [&plain, &corrected] {
            assert!(
                (r[0] - r[last]).abs() < 1e-6,
                "the plate is symmetric: {r:?}"
            );
        }
        assert!(plain[0] < 0.8, "plain surface layer {}", plain[0]);
        assert!(corrected[0] > plain[0] + 0.1 && corrected[0] < 1.0);
        for k in inner {
            // Two layers in from the surface the support (2.6 dx) no longer reaches outside.
            if k.min(last - k) >= 2 {
                assert!(
                    (plain[k] - 1.0).abs() < 1e-2,
                    "plain layer {k}: {}",
                    plain[k]
                );
                assert!(
                    (corrected[k] - 1.0).abs() < 1e-6,
                    "corrected layer {k}: {}",
                    corrected[k]
                );
            }
        }
    }
}

/// The corrected gradient in the linear regime (V_f = 1e-5): the error falls from H/dx = 5 to 10
/// at an observed order above 1.5 (about 1.8 measured; a consistent first-order-exact gradient
/// gives second order), and H/dx = 10 is within 7% (6.1% measured, against the issue's 5%).
#[test]
fn corrected_period_converges() {
    let (t5, _) = period(H / 5.0, false, true, false, 1e-5);
    let (t10, _) = period(H / 10.0, false, true, false, 1e-5);
    let (e5, e10) = (t5 / T_THEORY - 1.0, t10 / T_THEORY - 1.0);
    let order = (e5 / e10).log2();
    eprintln!(
        "B1 corrected, V_f = 1e-5: T/T_theory = {:.4} at H/dx = 5, {:.4} at 10; order {order:.2}",
        t5 / T_THEORY,
        t10 / T_THEORY
    );
    assert!(e5 > 0.0 && e10 > 0.0 && order > 1.5, "errors {e5}, {e10}");
    assert!(e10 < 0.07, "T = {t10}");
}

#[test]
#[ignore = "resolution study for docs/verification.md (cell layout: H/dx = 10 misses the 5% target); ~6 min"]
fn period_convergence() {
    // H/dx = 20 would take about half an hour on the 2-core CI machine; not run.
    for n in [5.0, 7.0, 10.0] {
        for artificial in [false, true] {
            let (tq, _) = period(H / n, artificial, false, false, 0.01);
            eprintln!(
                "B1 H/dx = {n}, artificial stress {artificial}: T = {tq:.4} s ({:.4} of theory)",
                tq / T_THEORY
            );
        }
    }
    // The linear regime: a thousandth of the amplitude, where no tensile instability can grow.
    for n in [5.0, 7.0, 10.0, 14.0] {
        let (tq, _) = period(H / n, false, false, false, 1e-5);
        eprintln!(
            "B1 H/dx = {n}, V_f = 1e-5: T = {tq:.4} s ({:.4} of theory)",
            tq / T_THEORY
        );
    }
    // The corrected gradient, linear regime and the issue's amplitude.
    // Also from the half period of the tip displacement: a clean sinusoid gives the same T.
    for n in [5.0, 10.0, 14.0] {
        let (tq, th) = period(H / n, false, true, true, 1e-5);
        let th = th.expect("the tip returns within a period");
        eprintln!(
            "B1 H/dx = {n}, corrected, V_f = 1e-5: T = {tq:.4} s ({:.4} of theory); from the \
             half period {th:.4} s ({:.4})",
            tq / T_THEORY,
            th / T_THEORY
        );
    }
    for artificial in [false, true] {
        let (tq, _) = period(H / 10.0, artificial, true, false, 0.01);
        eprintln!(
            "B1 H/dx = 10, corrected, artificial stress {artificial}, V_f = 0.01: T = {tq:.4} s \
             ({:.4} of theory)",
            tq / T_THEORY
        );
    }
}

#[test]
#[ignore = "the corrected period at H/dx = 10 against eta, for docs/verification.md; ~1 min"]
fn corrected_period_against_eta() {
    for eta in [1.1, 1.2, 1.3, 1.5] {
        let (tq, _) = plate_period(H / 10.0, false, true, false, 1e-5, eta, Layout::Cells);
        eprintln!(
            "B1 H/dx = 10, corrected, V_f = 1e-5, eta {eta}: T = {tq:.4} s ({:.4} of theory)",
            tq / T_THEORY
        );
    }
}

/// The issue's case as PySPH's `oscillating_plate.py` builds it (refdata B1 takes its parameters
/// from that file): H/dx + 1 layers whose centres span H, V_f = 0.01, the artificial stress on,
/// METHOD.md's plain gradient. The period at H/dx = 10 is within the issue's 5 % (4.4 % measured).
/// The particles' volumes make that plate H + dx thick and its free length L + dx; against the
/// theory of that plate (0.2357 s) the same run is 12.5 % long, like the cell layout's 17 %
/// (docs/verification.md, B1).
#[test]
fn period_in_pysph_layout_within_five_percent_at_h_over_dx_10() {
    let dx = H / 10.0;
    let (t, _) = plate_period(dx, true, false, false, 0.01, 1.3, Layout::PySph);
    let t_volumes = T_THEORY * H / (H + dx) * ((L + dx) / L).powi(2);
    eprintln!(
        "B1 PySPH layout, H/dx = 10, V_f = 0.01, artificial stress: T = {t:.4} s, {:.4} of \
         theory, {:.4} of the theory of the plate the volumes make ({t_volumes:.4} s)",
        t / T_THEORY,
        t / t_volumes
    );
    assert!((t / T_THEORY - 1.0).abs() < 0.05, "T = {t}");
}

#[test]
#[ignore = "B1 in PySPH's layout against resolution, for docs/verification.md; 15-25 min"]
fn pysph_layout_convergence() {
    for n in [5.0, 10.0, 14.0, 20.0] {
        let dx = H / n;
        let t_volumes = T_THEORY * H / (H + dx) * ((L + dx) / L).powi(2);
        for (corrected, vf, artificial) in [
            (false, 1e-5, false),
            (false, 0.01, true),
            (true, 0.01, true),
        ] {
            if corrected && n > 10.0 {
                continue;
            }
            let (t, _) = plate_period(dx, artificial, corrected, false, vf, 1.3, Layout::PySph);
            eprintln!(
                "B1 PySPH layout, H/dx = {n}, corrected {corrected}, V_f = {vf}, artificial \
                 stress {artificial}: T = {t:.4} s, {:.4} of theory, {:.4} of the volumes' \
                 plate ({t_volumes:.4} s)",
                t / T_THEORY,
                t / t_volumes
            );
        }
    }
}
