//! An elastic beam on two roller supports struck at mid-span: the full model, the half model
//! (plane x = 0) and the quarter model (planes x = 0 and y = 0) give the same mid-span history
//! within 1% of its peak (issue 3 verification), with the plain kernel gradient and with the
//! corrected one, whose matrices the mirror ghosts reflect (docs/model.md section 15).

mod common;
use common::*;
use rcsph_solve::run::Solver;

fn beam_scene(planes: &str, corrected: bool) -> String {
    format!(
        r#"
[model]
average_velocity = false
[numerics]
kernel_correction = {corrected}
dx = 0.01
end_time = 1.2e-3
[materials.concrete]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
[beam]
length = 0.6
span = 0.5
width = 0.06
depth = 0.06
material = "concrete"
[impactor]
mass = 5.0
velocity = 2.0
shape = "cylinder"
radius = 0.03
size = [0.06, 0.2]
[[supports]]
position = [0.25, 0.0, 0.0]
radius = 0.01
[[supports]]
position = [-0.25, 0.0, 0.0]
radius = 0.01
{planes}
"#
    )
}

fn history(
    planes: &str,
    corrected: bool,
    keep: impl Fn(&[f64; 3]) -> bool,
) -> (Vec<(f64, f64)>, usize) {
    let sc = scene(&beam_scene(planes, corrected));
    let pts: Vec<[f64; 3]> = lattice([-0.3, -0.03, 0.0], [0.3, 0.03, 0.06], 0.01)
        .into_iter()
        .filter(|p| keep(p))
        .collect();
    let set = particle_set(sc.clone(), vec![Part::new(pts, "concrete")]);
    let n = set.len();
    let mut s = Solver::new(&set, sc).unwrap();
    let mut h = vec![(0.0, 0.0)];
    while s.clock.time < 1.2e-3 {
        s.step();
        h.push((s.clock.time, s.midspan_disp()));
    }
    (h, n)
}

#[test]
fn full_half_and_quarter_agree() {
    agree(false);
}

#[test]
fn full_half_and_quarter_agree_with_the_corrected_gradient() {
    agree(true);
}

fn agree(corrected: bool) {
    let x0 = "[[symmetry_planes]]\naxis = \"x\"\n";
    let y0 = "[[symmetry_planes]]\naxis = \"y\"\n";
    let (full, nf) = history("", corrected, |_| true);
    let (half, nh) = history(x0, corrected, |p| p[0] >= 0.0);
    let (quarter, nq) = history(&format!("{x0}{y0}"), corrected, |p| {
        p[0] >= 0.0 && p[1] >= 0.0
    });
    assert_eq!((nf, nh * 2, nq * 4), (nf, nf, nf));
    let peak = full.iter().map(|p| p.1).fold(0.0, f64::max);
    assert!(peak > 1e-5, "the beam deflects ({peak} m)");
    let mut worst: [f64; 2] = [0.0; 2];
    for &(t, d) in &full[1..full.len() - 1] {
        if t > half.last().unwrap().0 || t > quarter.last().unwrap().0 {
            break;
        }
        worst[0] = worst[0].max((at(&half, t) - d).abs());
        worst[1] = worst[1].max((at(&quarter, t) - d).abs());
    }
    eprintln!(
        "corrected {corrected}: peak {peak:e} m; max |half - full| = {:e}, |quarter - full| = {:e}",
        worst[0], worst[1]
    );
    assert!(
        worst[0] < 0.01 * peak && worst[1] < 0.01 * peak,
        "{worst:?} vs peak {peak}"
    );
}

/// `relative_disp_m` of `history.csv` is the mid-span deflection less that of the soffit over
/// the supports: a beam rising off its rollers as a rigid body (no gravity, no impactor, every
/// particle at 0.5 m/s upward) moves both by `v t`, and their difference stays at round-off,
/// where `midspan_disp_m` alone reads the rise as deflection.
#[test]
fn the_deflection_relative_to_the_supports_leaves_out_a_rigid_rise() {
    let toml = beam_scene("", false);
    let start = toml.find("[impactor]").unwrap();
    let end = toml.find("[[supports]]").unwrap();
    let toml = format!("{}{}", &toml[..start], &toml[end..])
        .replace("[numerics]\n", "[numerics]\ngravity = [0.0, 0.0, 0.0]\n");
    let sc = scene(&toml);
    assert!(sc.impactor.is_none());
    let v = 0.5;
    let pts = lattice([-0.3, -0.03, 0.0], [0.3, 0.03, 0.06], 0.01);
    let set = particle_set(
        sc.clone(),
        vec![Part::new(pts, "concrete").velocity(move |_| [0.0, 0.0, v])],
    );
    let mut s = Solver::new(&set, sc).unwrap();
    for _ in 0..200 {
        s.step();
    }
    let rise = v * s.clock.time;
    let (mid, sup) = (s.midspan_disp(), s.support_line_disp());
    let row = s.row();
    eprintln!(
        "t = {:e} s: mid-span {mid:e} m, support line {sup:e} m",
        s.clock.time
    );
    assert!(rise > 1e-4, "the beam has risen {rise} m");
    assert!(
        (mid + rise).abs() < 1e-12 && (sup + rise).abs() < 1e-12,
        "{mid} {sup} {rise}"
    );
    assert_eq!((row.midspan_disp, row.support_line_disp), (mid, sup));
    assert!((mid - sup).abs() < 1e-14, "relative {:e}", mid - sup);
}
