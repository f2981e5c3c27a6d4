//! Hand-built run directories for the integration tests: a small lattice "beam" whose strain
//! field is known in closed form, written with the exchange types exactly as the solver would.

#![allow(dead_code)]

use rcsph_exchange::frame::{flag, rundir};
use rcsph_exchange::tensor::{self, Sym6};
use rcsph_exchange::{codec, FileKind, Frame, Tag};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub const LEVELS: [f64; 3] = [0.004, 0.008, 0.011];
pub const FRAME_TIMES: [f64; 5] = [0.0, 0.002, 0.004, 0.006, 0.008];
/// Time of the history's peak deflection: nearest frame is frame 2.
pub const PEAK_ROW: usize = 42;

/// Lattice of `nx * ny * nz` particles of spacing `dx`, x >= 0 from mid-span (a half model).
#[derive(Clone, Copy)]
pub struct Beam {
    pub nx: usize,
    pub ny: usize,
    pub nz: usize,
    pub dx: f64,
}

impl Beam {
    pub const SMALL: Beam = Beam {
        nx: 12,
        ny: 3,
        nz: 5,
        dx: 0.01,
    };
    pub const MEDIUM: Beam = Beam {
        nx: 60,
        ny: 3,
        nz: 12,
        dx: 0.01,
    };

    pub fn len(&self) -> usize {
        self.nx * self.ny * self.nz
    }
    fn ijk(&self, p: usize) -> (usize, usize, usize) {
        (
            p % self.nx,
            (p / self.nx) % self.ny,
            p / (self.nx * self.ny),
        )
    }
    pub fn initial(&self, p: usize) -> [f64; 3] {
        let (i, j, k) = self.ijk(p);
        let c = |n: usize| (n as f64 + 0.5) * self.dx;
        [c(i), c(j) - 0.5 * self.ny as f64 * self.dx, c(k)]
    }
    /// The middle row along y, one layer above the soffit, is a steel bar.
    pub fn tag(&self, p: usize) -> u8 {
        let (_, j, k) = self.ijk(p);
        if j == self.ny / 2 && k == 1 {
            Tag::MainBar as u8
        } else {
            Tag::Concrete as u8
        }
    }
    /// Bending strain along x: `A(t) (1 - x/L) (D/2 - z)/(D/2)`, A growing linearly to 0.015.
    pub fn axial_strain(&self, p: usize, t: f64) -> f64 {
        let [x, _, z] = self.initial(p);
        let (l, d) = (self.nx as f64 * self.dx, self.nz as f64 * self.dx);
        let a = 0.015 * t / FRAME_TIMES[4];
        a * (1.0 - x / l) * (0.5 * d - z) / (0.5 * d)
    }
    /// Uniaxial strain `diag(e, -e/5, -e/5)`, rotated about y for every other particle so that
    /// the largest principal value is not simply a component.
    pub fn strain(&self, p: usize, t: f64) -> Sym6 {
        let e = if self.tag(p) == Tag::MainBar as u8 {
            0.02
        } else {
            self.axial_strain(p, t)
        };
        let d = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(e, -0.2 * e, -0.2 * e));
        if p % 2 == 1 {
            let r = nalgebra::Rotation3::from_euler_angles(0.0, 0.6, 0.0).into_inner();
            tensor::from_matrix(&(r * d * r.transpose()))
        } else {
            tensor::from_matrix(&d)
        }
    }
    /// The largest principal strain in closed form.
    pub fn principal(&self, p: usize, t: f64) -> f64 {
        let e = if self.tag(p) == Tag::MainBar as u8 {
            0.02
        } else {
            self.axial_strain(p, t)
        };
        e.max(-0.2 * e)
    }
    /// Crack level counted by hand from the closed form (concrete only), 0..=3.
    pub fn hand_level(&self, p: usize, t: f64) -> usize {
        let e = self.principal(p, t);
        for l in LEVELS {
            assert!(
                (e - l).abs() > 1e-9,
                "test beam puts a strain on a level: pick another field"
            );
        }
        LEVELS.iter().filter(|&&l| e > l).count()
    }

    pub fn frame(&self, index: usize) -> Frame {
        let t = FRAME_TIMES[index];
        let n = self.len();
        let l = self.nx as f64 * self.dx;
        let w = 0.03 * t / FRAME_TIMES[4];
        let displacement: Vec<[f64; 3]> = (0..n)
            .map(|p| {
                let x = self.initial(p)[0];
                [0.0, 0.0, -w * (1.0 - (x / l).powi(2))]
            })
            .collect();
        let position = (0..n)
            .map(|p| {
                let q = self.initial(p);
                [q[0], q[1], q[2] + displacement[p][2]]
            })
            .collect();
        let f = |p: usize| p as f64;
        Frame {
            time: t,
            step: 1000 * index as u64,
            position,
            velocity: (0..n).map(|p| [f(p).sin(), f(p).cos(), -t]).collect(),
            displacement,
            stress: (0..n)
                .map(|p| [1e3, 2e3, 3e3, 0.1e3, 0.2e3, 0.3e3].map(|s| s * f(p) * (1.0 + t)))
                .collect(),
            strain: (0..n).map(|p| self.strain(p, t)).collect(),
            damage_tension: (0..n)
                .map(|p| (self.axial_strain(p, t) / 0.01).clamp(0.0, 1.0))
                .collect(),
            damage_compression: (0..n).map(|p| (p % 7) as f64 / 7.0).collect(),
            plastic_strain: (0..n).map(|p| 1e-6 * f(p) * t).collect(),
            density: (0..n).map(|p| 2350.0 - f(p) * t).collect(),
            flags: (0..n)
                .map(|p| (p % 8) as u8 & (flag::CRACKED | flag::CRUSHED | flag::ERODED))
                .collect(),
            material: (0..n)
                .map(|p| u16::from(self.tag(p) == Tag::MainBar as u8))
                .collect(),
            tag: (0..n).map(|p| self.tag(p)).collect(),
            material_names: vec!["concrete".into(), "steel".into()],
        }
    }
}

pub const HEADER: &str = "step,time_s,dt_s,midspan_disp_m,impactor_pos_m,impactor_vel_mps,impact_force_n,support_force_n,kinetic_j,internal_j,dissipated_j,contact_j,energy_error,cracked_count";

/// History rows: deflection rises linearly to 30 mm at row 42 (t = 4.2 ms), falls at 0.5 mm
/// per row and stays at 12 mm; impact force peaks at 250 kN on row 10. Scaled by `scale`.
pub fn history_text(scale: f64) -> String {
    let mut s = format!("{HEADER}\n");
    for k in 0..=100usize {
        let t = k as f64 * 1e-4;
        let d = if k <= PEAK_ROW {
            0.03 * k as f64 / PEAK_ROW as f64
        } else {
            (0.03 - 0.0005 * (k - PEAK_ROW) as f64).max(0.012)
        } * scale;
        let force = if k == 10 { 250e3 } else { 2e3 * k as f64 } * scale;
        let support = 1e3 * (k as f64 * 0.1).sin() * scale;
        let kinetic = 2904.0 * (1.0 - k as f64 / 100.0);
        let internal = 500.0 * (k as f64 * 0.2).sin().abs();
        let dissipated = 20.0 * k as f64;
        let contact = 50.0 * (-(k as f64) / 20.0).exp();
        s += &format!("{k},{t},1e-7,{d},0.25,-4.4,{force},{support},{kinetic},{internal},{dissipated},{contact},0.001,{k}\n");
    }
    s
}

/// Writes a complete run directory: history and all five frames.
pub fn write_run(dir: &Path, beam: Beam) {
    std::fs::create_dir_all(dir.join(rundir::FRAMES)).unwrap();
    std::fs::write(dir.join(rundir::HISTORY), history_text(1.0)).unwrap();
    for i in 0..FRAME_TIMES.len() {
        codec::write_file(FileKind::Frame, &rundir::frame_path(dir, i), &beam.frame(i)).unwrap();
    }
}

pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_rcsph-post"))
}

pub fn post(args: &[&str]) -> Output {
    Command::new(bin()).args(args).output().unwrap()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Decodes a PNG: (width, height, RGB(A) bytes, channels).
pub fn read_png(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let decoder = png::Decoder::new(
        std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    );
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    let channels = info.color_type.samples();
    (info.width, info.height, buf, channels)
}

/// Variance of the grey level over all pixels (0 for a blank image).
pub fn pixel_variance(data: &[u8], channels: usize) -> f64 {
    let grey: Vec<f64> = data
        .chunks(channels)
        .map(|c| c[..3].iter().map(|&v| v as f64).sum::<f64>() / 3.0)
        .collect();
    let mean = grey.iter().sum::<f64>() / grey.len() as f64;
    grey.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / grey.len() as f64
}

/// Number of pixels of exactly this colour.
pub fn count_color(data: &[u8], channels: usize, rgb: [u8; 3]) -> usize {
    data.chunks(channels).filter(|c| c[..3] == rgb).count()
}
