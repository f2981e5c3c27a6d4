//! Helpers for the end-to-end tests: find the built tools, run them as a user would, read
//! what they wrote.
//!
//! The tools are the workspace's release binaries; `make test` (`cargo test --workspace
//! --release`) builds them before any test runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Path of a built tool next to the running test executable (`target/<profile>/NAME`).
pub fn tool(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>");
    let p = dir.join(name);
    assert!(
        p.exists(),
        "{} not built: run the tests with `make test` (cargo test --workspace --release)",
        p.display()
    );
    p
}

/// Runs a tool and returns its output; panics with stderr when `expect_ok` and it fails.
pub fn run(name: &str, args: &[&str]) -> Output {
    Command::new(tool(name))
        .args(args)
        .current_dir(root())
        .output()
        .expect("spawn tool")
}

pub fn run_ok(name: &str, args: &[&str]) -> Output {
    let out = run(name, args);
    assert!(
        out.status.success(),
        "{name} {args:?} failed with {:?}\nstderr:\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// history.csv as (header, rows of numbers).
pub fn read_history(run_dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(run_dir.join("history.csv")).expect("history.csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// One column of history.csv by name.
pub fn column(run_dir: &Path, name: &str) -> Vec<f64> {
    let (header, rows) = read_history(run_dir);
    let k = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[k]).collect()
}

/// The z-impulse balance of a run, from its history and its particle set (N s).
#[derive(Debug, Clone, Copy)]
pub struct ImpulseBalance {
    /// The impactor's momentum change.
    pub impactor_dp: f64,
    /// That change less the contact impulse and the impactor's weight's.
    pub impactor_residual: f64,
    /// The whole system's (beam + impactor) change less the support impulse and the total
    /// weight's.
    pub system_residual: f64,
}

/// The impactor's momentum change is the contact impulse plus its weight's; the whole
/// system's is the support impulse plus the total weight's. The forces are sampled every
/// `output.history_every` and integrated by the trapezoid rule, which misses the sharpest
/// contact spikes, so the residuals are small, not zero. `set` is the run's particle set.
pub fn impulse_balance(run: &Path, set: &rcsph_exchange::ParticleSet) -> ImpulseBalance {
    let t = column(run, "time_s");
    let p_imp = column(run, "impactor_momentum_z");
    let v_imp = column(run, "impactor_vel_mps");
    let p_beam = column(run, "momentum_z");
    let integral = |f: &[f64]| -> f64 {
        (1..t.len())
            .map(|k| 0.5 * (f[k] + f[k - 1]) * (t[k] - t[k - 1]))
            .sum()
    };
    let m_imp = p_imp[0] / v_imp[0]; // the impactor's share in this symmetry model
    let n = t.len() - 1;
    let g = 9.81;
    let dp_imp = p_imp[n] - p_imp[0];
    let dp_sys = dp_imp + p_beam[n] - p_beam[0];
    let weight_impulse = |m: f64| m * g * t[n];
    ImpulseBalance {
        impactor_dp: dp_imp,
        impactor_residual: dp_imp
            - (integral(&column(run, "impact_force_n")) - weight_impulse(m_imp)),
        system_residual: dp_sys
            - (integral(&column(run, "support_force_n"))
                - weight_impulse(set.total_mass() + m_imp)),
    }
}

/// The energy-balance SDOF estimates of ../shared/refdata D3 for a simply supported RC beam
/// struck at mid-span, from the scene's section, bars and materials.
#[derive(Debug, Clone, Copy)]
pub struct EnergyBalance {
    /// Static flexural capacity P_us = 4 M_u / L (N).
    pub p_us: f64,
    /// Elastic stiffness 48 E I / L^3 of the gross section (N/m).
    pub k: f64,
    /// Rigid-plastic peak deflection E_t / P_us with m_e = m_b/3 (m).
    pub rigid_plastic: f64,
    /// Elastic peak deflection sqrt(2 E_t / k) with m_e = m_b/2 (m).
    pub elastic: f64,
    /// Elastic-perfectly-plastic peak E_t/P_us + delta_y/2 (m).
    pub elastic_plastic: f64,
    /// Kishi's residual deflection 0.42 E / P_us (refdata D1, beta = 1), E the impact energy
    /// (m).
    pub kishi_residual: f64,
}

pub fn energy_balance(scene: &rcsph_exchange::Scene) -> EnergyBalance {
    use rcsph_exchange::scene::MaterialSpec;
    let beam = scene.beam.as_ref().expect("a beam scene");
    let imp = scene.impactor.as_ref().expect("an impactor");
    let concrete = &scene.materials[&beam.material];
    let fc = match concrete {
        MaterialSpec::Dppc(c) => c.compressive_strength,
        _ => panic!("concrete must be dppc"),
    };
    // Tension steel: the bars below mid-depth.
    let (mut a_s_fy, mut a_s_fy_d) = (0.0, 0.0);
    for bar in beam.bars.iter().filter(|b| b.z < beam.depth / 2.0) {
        let a = std::f64::consts::PI * bar.diameter.powi(2) / 4.0;
        let fy = scene.materials[&bar.material].yield_strength().unwrap();
        a_s_fy += a * fy;
        a_s_fy_d += a * fy * (beam.depth - bar.z);
    }
    let d = a_s_fy_d / a_s_fy;
    let a_block = a_s_fy / (0.85 * fc * beam.width);
    let m_u = a_s_fy * (d - a_block / 2.0);
    let l = beam.span;
    let p_us = 4.0 * m_u / l;
    let ei = concrete.youngs_modulus() * beam.width * beam.depth.powi(3) / 12.0;
    let k = 48.0 * ei / l.powi(3);
    let m_b = concrete.density() * beam.width * beam.depth * l;
    let e_in = 0.5 * imp.mass * imp.velocity.powi(2);
    let e_t = |m_e: f64| e_in * imp.mass / (imp.mass + m_e);
    let rigid_plastic = e_t(m_b / 3.0) / p_us;
    let elastic = (2.0 * e_t(m_b / 2.0) / k).sqrt();
    let elastic_plastic = rigid_plastic + p_us / k / 2.0;
    EnergyBalance {
        p_us,
        k,
        rigid_plastic,
        elastic,
        elastic_plastic,
        kishi_residual: 0.42 * e_in / p_us,
    }
}
