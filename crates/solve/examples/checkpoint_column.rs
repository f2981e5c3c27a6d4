//! The concrete of one particle column of a checkpoint, with the material history a frame does
//! not carry: cone plastic strain, crack damage, crack openings and crack axes of the fixed crack,
//! found by the names the material gives its history slots (`Material::history_names`), so any
//! switches or tension-damage reading do; a slot the material does not have is an empty field.
//!
//! Why: a frame shows a particle's stress and total strain; whether a tensile strain went into
//! a crack opening (which closes at zero stress) or into the cone's plastic strain (which comes
//! back as compression when the strain falls) is only in the history (docs/tradeoffs.md, "12.5 mm
//! with the fixed crack").
//!
//! `cargo run --release -p rcsph-solve --example checkpoint_column -- CKPT X [ZMAX]` prints a CSV
//! row for each concrete particle whose initial x is within half a lattice spacing (the smallest
//! gap between initial x) of X and whose initial z is at most ZMAX (default: all), then a `#`
//! line summing those whose first crack axis lies within 30 degrees of x: how many, how many
//! are in compression along x, and the sum of that compression (MPa).

use rcsph_solve::io::checkpoint;
use rcsph_solve::materials;
use std::process::ExitCode;

/// The history slots printed, by name, after the stress and strain.
const SLOTS: [&str; 13] = [
    "kappa",
    "damage_tension_1",
    "damage_tension_2",
    "damage_tension_3",
    "opening_1",
    "opening_2",
    "opening_3",
    "crack_axis1_x",
    "crack_axis1_y",
    "crack_axis1_z",
    "crack_axis2_x",
    "crack_axis2_y",
    "crack_axis2_z",
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: checkpoint_column CKPT X [ZMAX]";
    let (Some(path), Some(x)) = (
        args.first(),
        args.get(1).and_then(|s| s.parse::<f64>().ok()),
    ) else {
        eprintln!("{usage}");
        return ExitCode::from(2);
    };
    let zmax = match args.get(2).map(|s| s.parse::<f64>()) {
        None => f64::INFINITY,
        Some(Ok(z)) => z,
        Some(Err(_)) => {
            eprintln!("{usage}: ZMAX must be a number (m)");
            return ExitCode::from(2);
        }
    };
    let ckpt = match checkpoint::read(std::path::Path::new(path)) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let s = &ckpt.state;
    // Where each material keeps the printed slots; only the plain concrete (its own `kappa`,
    // not a composite cell's `matrix.kappa`) is printed.
    let slots: Vec<Option<[Option<usize>; 13]>> = ckpt
        .materials
        .iter()
        .map(|m| {
            let names =
                materials::build_in(m, &ckpt.scene.materials, &ckpt.scene.model).history_names();
            let at = |n: &str| names.iter().position(|k| k == n);
            at("kappa").map(|_| SLOTS.map(at))
        })
        .collect();
    let mut xs: Vec<f64> = s.pos0.iter().map(|p| p[0]).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let dx = xs
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    println!(
        "# {path}: t = {} s, step {}",
        ckpt.clock.time, ckpt.clock.step
    );
    println!(
        "x0,y0,z0,sxx_mpa,szz_mpa,szx_mpa,strain_xx,kappa,d1,d2,d3,open1,open2,open3,\
         axis1_x,axis1_y,axis1_z,axis2_x,axis2_y,axis2_z,flags"
    );
    let mut rows = 0;
    let (mut along_x, mut compressed, mut compression) = (0, 0, 0.0);
    for i in 0..s.pos.len() {
        let h = &s.history[s.hist_off[i]..s.hist_off[i + 1]];
        let p0 = s.pos0[i];
        let Some(at) = slots[s.mat[i] as usize] else {
            continue;
        };
        if (p0[0] - x).abs() > 0.5 * dx || p0[2] > zmax {
            continue;
        }
        let get = |k: usize| at[k].map(|j| h[j]);
        let st = &s.stress[i];
        let mut row = format!(
            "{},{},{},{},{},{},{}",
            p0[0],
            p0[1],
            p0[2],
            st[0] / 1e6,
            st[2] / 1e6,
            st[5] / 1e6,
            s.strain[i][0]
        );
        for k in 0..SLOTS.len() {
            row += &get(k).map_or(",".to_string(), |v| format!(",{v}"));
        }
        println!("{row},{}", s.flags[i]);
        rows += 1;
        let a = [7, 8, 9].map(|k| get(k).unwrap_or(0.0));
        let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if norm > 0.5 && a[0].abs() / norm > 30f64.to_radians().cos() {
            along_x += 1;
            if st[0] < 0.0 {
                compressed += 1;
                compression += st[0] / 1e6;
            }
        }
    }
    println!(
        "# cracked along x (axis 1 within 30 deg of x): {along_x}, in compression along x: \
         {compressed}, their sxx summed: {compression:.1} MPa"
    );
    if rows == 0 {
        eprintln!(
            "no concrete particle (a material with a `kappa` history slot) within {} m of \
             x = {x} and below z = {zmax}",
            0.5 * dx
        );
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}
