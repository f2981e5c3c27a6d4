//! B3: a bar driven at one end with velocity v0, laterally confined by four symmetry planes
//! (1-D strain), so the front runs at the P-wave speed c_P and the stress behind it is
//! `rho c_P v0` (issue 3 verification: arrival within 3%, plateau within 5%).

mod common;
use common::*;
use rcsph_solve::run::Solver;

fn scene_text(dx: f64, n_cross: usize, end: f64) -> String {
    let w = dx * n_cross as f64;
    let planes = channel_planes(w);
    format!(
        r#"
[model]
average_velocity = false
[numerics]
dx = {dx}
end_time = {end}
gravity = [0.0, 0.0, 0.0]
[materials.bar]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
[[clamps]]
min = [-1.0, -1.0, -1.0]
max = [{clamp_max}, 1.0, 1.0]
velocity = [1.0, 0.0, 0.0]
{planes}"#,
        clamp_max = 3.0 * dx
    )
}

/// Half-velocity crossing times at two stations give the front speed (independent of where the
/// smeared driven face effectively starts the wave). Returns (front speed / c_P, arrival at
/// mid-length / ((L/2 - face)/c_P), plateau stress / (rho c_P v0)).
fn run(dx: f64, length: f64) -> (f64, f64, f64) {
    let n_cross = 4;
    let w = dx * n_cross as f64;
    let c = {
        let (e, nu, rho): (f64, f64, f64) = (20.5e9, 0.17, 2350.0);
        (e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) / rho).sqrt()
    };
    let face = 3.0 * dx;
    let stations = [0.25 * length, 0.5 * length];
    let end = (length - face) / c * 0.95;
    let sc = scene(&scene_text(dx, n_cross, end));
    let set = particle_set(
        sc.clone(),
        vec![Part::new(
            lattice([0.0, 0.0, 0.0], [length, w, w], dx),
            "bar",
        )],
    );
    let mut s = Solver::new(&set, sc).unwrap();
    // Each probe: the particles of the two slices either side of the station.
    let probes: Vec<Vec<usize>> = stations
        .iter()
        .map(|&x| {
            (0..s.state.len())
                .filter(|&i| (s.state.pos0[i][0] - x).abs() < 0.5 * dx + 1e-12)
                .collect()
        })
        .collect();
    let mut prev = (0.0, [0.0; 2]);
    let mut arrival = [None; 2];
    let mut plateau = None;
    while s.clock.time < end {
        s.step();
        for k in 0..2 {
            let v =
                probes[k].iter().map(|&i| s.state.vel[i][0]).sum::<f64>() / probes[k].len() as f64;
            if arrival[k].is_none() && v >= 0.5 {
                // Linear interpolation of the half-velocity crossing.
                arrival[k] =
                    Some(prev.0 + (0.5 - prev.1[k]) / (v - prev.1[k]) * (s.clock.time - prev.0));
            }
            prev.1[k] = v;
        }
        prev.0 = s.clock.time;
        // The plateau: mean sigma_xx over a stretch well behind the front, once the front has
        // passed 3/4 of the bar.
        if plateau.is_none() && s.clock.time >= 0.75 * length / c {
            let (lo, hi) = (face + 0.15 * length, face + 0.45 * length);
            let idx: Vec<usize> = (0..s.state.len())
                .filter(|&i| s.state.pos0[i][0] > lo && s.state.pos0[i][0] < hi)
                .collect();
            plateau =
                Some(idx.iter().map(|&i| s.state.stress[i][0]).sum::<f64>() / idx.len() as f64);
        }
    }
    // The clamp prescribes the end's velocity: no momentum balance to keep.
    assert!(s.momentum_residual_z().is_none());
    let (t1, t2) = (
        arrival[0].expect("front at L/4"),
        arrival[1].expect("front at L/2"),
    );
    let speed = (stations[1] - stations[0]) / (t2 - t1);
    let plateau = plateau.expect("plateau measured");
    (
        speed / c,
        t2 / ((stations[1] - face) / c),
        -plateau / (2350.0 * c * 1.0),
    )
}

#[test]
fn front_speed_and_plateau_stress() {
    let (speed, arrival, plateau) = run(0.005, 0.5);
    eprintln!("B3 dx 5 mm: front speed / c_P = {speed:.4}, arrival at L/2 over (L/2 - face)/c_P = {arrival:.4}, plateau / (rho c_P v0) = {plateau:.4}");
    assert!((speed - 1.0).abs() < 0.03, "front speed ratio {speed}");
    assert!((plateau - 1.0).abs() < 0.05, "plateau ratio {plateau}");
}

#[test]
#[ignore = "finer resolution for docs/verification.md"]
fn front_speed_and_plateau_stress_fine() {
    for dx in [0.005, 0.0025] {
        let (speed, arrival, plateau) = run(dx, 0.5);
        eprintln!("B3 dx {dx}: front speed ratio {speed:.4}, arrival ratio {arrival:.4}, plateau ratio {plateau:.4}");
        assert!((speed - 1.0).abs() < 0.03 && (plateau - 1.0).abs() < 0.05);
    }
}

#[test]
fn slab_thinner_than_the_support_is_refused() {
    // Two parallel mirror planes 2 dx apart: single reflections cannot fill a 2.6 dx support.
    let dx = 0.005;
    let sc = scene(&scene_text(dx, 2, 1e-4));
    let set = particle_set(
        sc.clone(),
        vec![Part::new(
            lattice([0.0; 3], [0.1, 2.0 * dx, 2.0 * dx], dx),
            "bar",
        )],
    );
    match Solver::new(&set, sc) {
        Err(e) => {
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains("symmetry_planes"), "{e}");
        }
        Ok(_) => panic!("a 2 dx slab between mirror planes was accepted"),
    }
}
