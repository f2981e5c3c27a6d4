//! The material-point driver: one material point driven along a prescribed strain path, or a
//! mixed path where some stress components are held at zero (uniaxial stress, say), the way
//! engineers calibrate a constitutive model on a single element. `rcsph-solve material-point
//! PATH.toml` calls [`run`]; the tests drive [`Point`] directly.
//!
//! File layout (docs/model.md has the full description):
//!
//! ```toml
//! dx = 0.005                 # particle size (crack band), m; default 0.01
//! scale = 1.0                # instance scale, default 1
//! output = "out.csv"         # default: the TOML's name with .csv, next to it
//! [material]                 # the keys of a scene's [materials.NAME]
//! model = "dppc"
//! # ...
//! [model]                    # optional scene [model] switches (cap, compression_damage, ...)
//! [[segment]]
//! steps = 200
//! strain = [1e-3, 0, 0, 0, 0, 0]   # total increment over the segment, tensor shear components
//! free = ["yy", "zz"]              # components whose stress is held at zero (strain solved)
//! rotation = [0, 0, 0]             # rotation vector over the segment (rad), applied as spin
//! ```

use crate::materials::{self, Material, StrainStep};
use anyhow::{anyhow, bail, Context, Result};
use nalgebra::{DMatrix, DVector, Matrix3};
use rcsph_exchange::scene::{MaterialSpec, Model};
use rcsph_exchange::tensor::{j2, trace, Sym6};
use rcsph_exchange::MaterialInstance;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Component names in the order of [`Sym6`].
pub const COMPONENTS: [&str; 6] = ["xx", "yy", "zz", "xy", "yz", "zx"];

fn d_dx() -> f64 {
    0.01
}
fn d_one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PathFile {
    material: MaterialSpec,
    #[serde(default)]
    model: Model,
    #[serde(default = "d_dx")]
    dx: f64,
    #[serde(default = "d_one")]
    scale: f64,
    #[serde(default)]
    output: Option<PathBuf>,
    #[serde(default)]
    segment: Vec<SegmentFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentFile {
    steps: usize,
    strain: [f64; 6],
    #[serde(default)]
    free: Vec<String>,
    #[serde(default)]
    rotation: [f64; 3],
    #[serde(default)]
    duration: f64,
}

/// One leg of a path: `steps` equal steps that together add `strain` (the prescribed
/// components) and rotate by `rotation`, with the `free` components' stress held at zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub steps: usize,
    pub strain: Sym6,
    pub free: [bool; 6],
    pub rotation: [f64; 3],
    /// The segment's time (s), so each step lasts `duration / steps`: what a rate law
    /// (Cowper-Symonds, docs/model.md 22) reads its rate from. 0: a path without time, on which
    /// a rate law sees no rate (factor 1).
    pub duration: f64,
}

impl Segment {
    /// A fully strain-controlled segment.
    pub fn strain(steps: usize, strain: Sym6) -> Self {
        Self {
            steps,
            strain,
            free: [false; 6],
            rotation: [0.0; 3],
            duration: 0.0,
        }
    }
    /// Uniaxial stress along x: `eps_xx` prescribed, every other stress component zero.
    pub fn uniaxial_x(steps: usize, eps_xx: f64) -> Self {
        Self {
            steps,
            strain: [eps_xx, 0.0, 0.0, 0.0, 0.0, 0.0],
            free: [false, true, true, true, true, true],
            rotation: [0.0; 3],
            duration: 0.0,
        }
    }
}

/// A driver input, read by [`load`].
#[derive(Debug, Clone)]
pub struct Config {
    pub instance: MaterialInstance,
    pub model: Model,
    pub dx: f64,
    pub segments: Vec<Segment>,
    pub output: PathBuf,
}

/// One output row (the state after a step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub step: usize,
    pub strain: Sym6,
    pub stress: Sym6,
    pub i1: f64,
    pub sqrt_j2: f64,
    pub eps_v_p: f64,
    pub plastic_strain: f64,
    pub damage_tension: f64,
    pub damage_compression: f64,
    /// Energy dissipated since the start (J/m^3).
    pub dissipated: f64,
    pub flags: u8,
}

/// The spin increment `W dt` of a small rotation vector `theta`: `W v = theta x v`.
pub fn spin_of(theta: [f64; 3]) -> Matrix3<f64> {
    let [x, y, z] = theta;
    Matrix3::new(0.0, -z, y, z, 0.0, -x, -y, x, 0.0)
}

/// One material point: its material, stress, history and total strain.
#[derive(Debug)]
pub struct Point {
    pub material: Box<dyn Material>,
    pub stress: Sym6,
    pub history: Vec<f64>,
    /// Total strain, co-rotated with the spin like the stress.
    pub strain: Sym6,
    pub dx: f64,
    pub dissipated: f64,
    pub step: usize,
    /// The time a step lasts (s), set by each segment; 0 on a path without time.
    pub dt: f64,
    /// Scale of stress for the mixed-control tolerance (Pa).
    stress_scale: f64,
    /// Free-component increments of the last mixed step: the next step's first guess.
    guess: Sym6,
}

impl Point {
    pub fn new(material: Box<dyn Material>, dx: f64, stress_scale: f64) -> Self {
        let mut history = vec![0.0; material.history_len()];
        material.init_history(&mut history);
        Self {
            material,
            stress: [0.0; 6],
            history,
            strain: [0.0; 6],
            dx,
            dissipated: 0.0,
            step: 0,
            dt: 0.0,
            stress_scale,
            guess: [0.0; 6],
        }
    }

    /// Builds the material of a spec and `[model]` switches.
    pub fn from_spec(spec: &MaterialSpec, model: &Model, scale: f64, dx: f64) -> Self {
        let instance = MaterialInstance {
            name: "material".into(),
            spec: spec.clone(),
            scale,
            matrix: None,
            bar_axis: None,
        };
        Self::new(
            materials::build(&instance, None, model),
            dx,
            stress_scale(spec) * scale,
        )
    }

    /// Stress, history and strain after one step from the current state, without committing.
    fn trial(&self, deps: &Sym6, spin: &Matrix3<f64>) -> (Sym6, Vec<f64>, Sym6, f64) {
        let mut strain = materials::rotate(&self.strain, spin);
        for k in 0..6 {
            strain[k] += deps[k];
        }
        let mut stress = self.stress;
        let mut history = self.history.clone();
        let step = StrainStep {
            deps: *deps,
            spin: *spin,
            strain,
            dx: self.dx,
            // 0 on a path without time: a rate law then sees no rate (factor 1).
            dt: self.dt,
        };
        let d = self.material.update(&mut stress, &mut history, &step);
        (stress, history, strain, d)
    }

    /// A strain-controlled step. Returns the energy it dissipated.
    pub fn strain_step(&mut self, deps: &Sym6, spin: &Matrix3<f64>) -> f64 {
        let (stress, history, strain, d) = self.trial(deps, spin);
        self.commit(stress, history, strain, d);
        d
    }

    fn commit(&mut self, stress: Sym6, history: Vec<f64>, strain: Sym6, d: f64) {
        self.stress = stress;
        self.history = history;
        self.strain = strain;
        self.dissipated += d;
        self.step += 1;
    }

    /// A mixed step: the `free` components of `deps` are unknowns chosen (Newton with a
    /// finite-difference Jacobian and backtracking) so that those stress components are zero
    /// after the step; the others are prescribed. Returns the energy dissipated.
    pub fn mixed_step(
        &mut self,
        deps: &Sym6,
        free: &[bool; 6],
        spin: &Matrix3<f64>,
    ) -> Result<f64> {
        let idx: Vec<usize> = (0..6).filter(|&k| free[k]).collect();
        if idx.is_empty() {
            return Ok(self.strain_step(deps, spin));
        }
        let n = idx.len();
        let tol = 1e-10 * self.stress_scale;
        let mut x: Sym6 = *deps;
        for &k in &idx {
            x[k] = self.guess[k];
        }
        let residual = |x: &Sym6| -> (DVector<f64>, (Sym6, Vec<f64>, Sym6, f64)) {
            let t = self.trial(x, spin);
            (DVector::from_iterator(n, idx.iter().map(|&k| t.0[k])), t)
        };
        let (mut r, mut state) = residual(&x);
        let scale_eps = deps.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-6);
        for _ in 0..60 {
            if r.amax() <= tol {
                break;
            }
            let h = 1e-7 * scale_eps;
            let mut jac = DMatrix::zeros(n, n);
            for (j, &k) in idx.iter().enumerate() {
                let mut xp = x;
                xp[k] += h;
                let (rp, _) = residual(&xp);
                jac.set_column(j, &((rp - &r) / h));
            }
            let dx = match jac.clone().lu().solve(&(-&r)) {
                Some(d) if d.iter().all(|v| v.is_finite()) => d,
                _ => jac
                    .svd(true, true)
                    .solve(&(-&r), 1e-14)
                    .map_err(|e| anyhow!("singular Jacobian: {e}"))?,
            };
            // Backtracking: accept the first fraction of the Newton step that reduces |r|.
            let mut t = 1.0;
            loop {
                let mut xn = x;
                for (j, &k) in idx.iter().enumerate() {
                    xn[k] += t * dx[j];
                }
                let (rn, sn) = residual(&xn);
                if rn.amax() < r.amax() || t < 1e-4 {
                    x = xn;
                    r = rn;
                    state = sn;
                    break;
                }
                t *= 0.5;
            }
        }
        if r.amax() > tol {
            bail!(
                "step {}: the stress of the free components did not reach zero (largest residual {:.3e} Pa, tolerance {:.3e} Pa)",
                self.step + 1,
                r.amax(),
                tol
            );
        }
        for &k in &idx {
            self.guess[k] = x[k];
        }
        let (stress, history, strain, d) = state;
        self.commit(stress, history, strain, d);
        Ok(d)
    }

    /// Runs a segment, pushing one row per step.
    pub fn run_segment(&mut self, seg: &Segment, rows: &mut Vec<Row>) -> Result<()> {
        let n = seg.steps as f64;
        let deps = seg.strain.map(|v| v / n);
        let spin = spin_of(seg.rotation.map(|v| v / n));
        self.dt = seg.duration / n;
        for _ in 0..seg.steps {
            self.mixed_step(&deps, &seg.free, &spin)?;
            rows.push(self.row());
        }
        Ok(())
    }

    pub fn row(&self) -> Row {
        let rep = self.material.report(&self.history);
        Row {
            step: self.step,
            strain: self.strain,
            stress: self.stress,
            i1: trace(&self.stress),
            sqrt_j2: j2(&self.stress).sqrt(),
            eps_v_p: self.material.volumetric_plastic_strain(&self.history),
            plastic_strain: rep.plastic_strain,
            damage_tension: rep.damage_tension,
            damage_compression: rep.damage_compression,
            dissipated: self.dissipated,
            flags: rep.flags,
        }
    }
}

/// A stress that sets the mixed-control tolerance: the material's strength.
fn stress_scale(spec: &MaterialSpec) -> f64 {
    match spec {
        MaterialSpec::Elastic(m) => 1e-3 * m.youngs_modulus,
        MaterialSpec::Dppc(m) => m.compressive_strength,
        MaterialSpec::VonMises(m) => m.yield_stress,
    }
}

/// Drives a fresh point of `config` along its path; the first row is the virgin state.
pub fn simulate(config: &Config) -> Result<Vec<Row>> {
    let mut point = Point::from_spec(
        &config.instance.spec,
        &config.model,
        config.instance.scale,
        config.dx,
    );
    let mut rows = vec![point.row()];
    for (i, seg) in config.segments.iter().enumerate() {
        point
            .run_segment(seg, &mut rows)
            .with_context(|| format!("segment[{i}]"))?;
    }
    Ok(rows)
}

/// Reads and checks a driver TOML. Errors name the file, the key and the value.
pub fn load(path: &Path) -> Result<Config> {
    let file = path.display();
    let text = std::fs::read_to_string(path).with_context(|| format!("{file}: cannot read"))?;
    let raw: PathFile = toml::from_str(&text).map_err(|e| anyhow!("{file}: {e}"))?;
    materials::check(&raw.material).map_err(|e| {
        anyhow!(
            "{file}: key `material.{}` = {}: {}",
            e.key,
            e.value,
            e.expected
        )
    })?;
    let positive = |key: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(anyhow!(
                "{file}: key `{key}` = {v}: expected a finite number > 0"
            ))
        }
    };
    positive("dx", raw.dx)?;
    positive("scale", raw.scale)?;
    if raw.segment.is_empty() {
        bail!("{file}: no [[segment]]: expected at least one segment with `steps` and `strain`");
    }
    let mut segments = Vec::with_capacity(raw.segment.len());
    for (i, s) in raw.segment.iter().enumerate() {
        if s.steps == 0 {
            bail!("{file}: key `segment[{i}].steps` = 0: expected an integer >= 1");
        }
        if !(s.duration.is_finite() && s.duration >= 0.0) {
            bail!(
                "{file}: key `segment[{i}].duration` = {}: expected a finite time >= 0 in seconds (0: no time)",
                s.duration
            );
        }
        for (k, v) in s.strain.iter().chain(&s.rotation).enumerate() {
            if !v.is_finite() {
                let key = if k < 6 { "strain" } else { "rotation" };
                bail!("{file}: key `segment[{i}].{key}` holds {v}: expected finite numbers");
            }
        }
        let mut free = [false; 6];
        for name in &s.free {
            let Some(k) = COMPONENTS.iter().position(|c| c == name) else {
                bail!("{file}: key `segment[{i}].free` holds \"{name}\": expected components among {COMPONENTS:?}");
            };
            free[k] = true;
        }
        segments.push(Segment {
            steps: s.steps,
            strain: s.strain,
            free,
            rotation: s.rotation,
            duration: s.duration,
        });
    }
    let output = match raw.output {
        Some(p) if p.is_absolute() => p,
        Some(p) => path.parent().unwrap_or(Path::new(".")).join(p),
        None => path.with_extension("csv"),
    };
    let instance = MaterialInstance {
        name: "material".into(),
        spec: raw.material,
        scale: raw.scale,
        matrix: None,
        bar_axis: None,
    };
    Ok(Config {
        instance,
        model: raw.model,
        dx: raw.dx,
        segments,
        output,
    })
}

/// CSV header of [`write_csv`].
pub const HEADER: &str = "step,eps_xx,eps_yy,eps_zz,eps_xy,eps_yz,eps_zx,sig_xx,sig_yy,sig_zz,sig_xy,sig_yz,sig_zx,I1,sqrt_J2,eps_v_p,plastic_strain,damage_tension,damage_compression,dissipated";

pub fn write_csv(path: &Path, rows: &[Row]) -> Result<()> {
    use std::fmt::Write as _;
    let mut out = String::with_capacity(rows.len() * 320);
    out.push_str(HEADER);
    out.push('\n');
    for r in rows {
        write!(out, "{}", r.step).unwrap();
        for v in r.strain.iter().chain(&r.stress).chain(&[
            r.i1,
            r.sqrt_j2,
            r.eps_v_p,
            r.plastic_strain,
            r.damage_tension,
            r.damage_compression,
            r.dissipated,
        ]) {
            write!(out, ",{v:e}").unwrap();
        }
        out.push('\n');
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create", dir.display()))?;
    }
    std::fs::write(path, out).with_context(|| format!("{}: cannot write", path.display()))
}

/// `rcsph-solve material-point PATH.toml`: reads the path, drives the point, writes the CSV.
pub fn run(path: &std::path::Path) -> anyhow::Result<()> {
    let config = load(path)?;
    let rows = simulate(&config).with_context(|| format!("{}", path.display()))?;
    write_csv(&config.output, &rows)?;
    let last = rows.last().expect("the virgin row is always there");
    println!(
        "material-point: {} steps, final I1 {:.4e} Pa, sqrt(J2) {:.4e} Pa, dissipated {:.4e} J/m^3 -> {}",
        last.step,
        last.i1,
        last.sqrt_j2,
        last.dissipated,
        config.output.display()
    );
    Ok(())
}
