//! Crack classification (METHOD.md section 4, paper section 5): a concrete particle is cracked at
//! level L when its largest principal strain exceeds L. This module owns the levels, the
//! classification, the per-level counts and their CSV, and the crack-map VTU; the side-view
//! picture is drawn by [`crate::crackmap`].

use crate::error::{PostError, Result};
use rcsph_exchange::tensor::{self, Sym6};
use rcsph_exchange::vtu::{Compression, PointCloud};
use rcsph_exchange::{Frame, Tag};
use std::fmt::Write as _;
use std::path::Path;

/// Crack levels as strains, strictly increasing and positive.
#[derive(Debug, Clone, PartialEq)]
pub struct Levels(Vec<f64>);

/// The paper's S800 levels (4000, 8000, 11000 microstrain); K2000 uses 0.005,0.010.
pub const DEFAULT_LEVELS: [f64; 3] = [0.004, 0.008, 0.011];

impl Levels {
    /// Checks `v`: at least one level, each finite, in (0, 1), strictly increasing.
    pub fn new(v: Vec<f64>) -> std::result::Result<Levels, String> {
        if v.is_empty() {
            return Err("give at least one crack level".into());
        }
        for (k, &l) in v.iter().enumerate() {
            if !(l.is_finite() && l > 0.0) {
                return Err(format!("crack level {l} must be a positive strain"));
            }
            if l >= 1.0 {
                return Err(format!(
                    "crack level {l} is a strain above 1; levels are strains, not microstrain (4000 microstrain is 0.004)"
                ));
            }
            if k > 0 && l <= v[k - 1] {
                return Err(format!(
                    "crack levels must increase: {l} follows {}",
                    v[k - 1]
                ));
            }
        }
        Ok(Levels(v))
    }

    /// Parses `0.004,0.008,0.011`.
    pub fn parse(s: &str) -> std::result::Result<Levels, String> {
        let v = s
            .split(',')
            .map(|p| {
                p.trim()
                    .parse::<f64>()
                    .map_err(|_| format!("crack level `{}` is not a number", p.trim()))
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        Levels::new(v)
    }

    pub fn values(&self) -> &[f64] {
        &self.0
    }

    /// Number of levels (the highest crack level a particle can have).
    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// 0 when `strain` exceeds no level, else the 1-based index of the highest level it exceeds.
    /// "Exceeds" is strict; a non-finite strain exceeds nothing.
    pub fn level_of(&self, strain: f64) -> u8 {
        self.0.iter().take_while(|&&l| strain > l).count() as u8
    }
}

impl Default for Levels {
    fn default() -> Self {
        Levels(DEFAULT_LEVELS.to_vec())
    }
}

/// The largest principal value of a symmetric strain tensor, from nalgebra's symmetric
/// eigen-solver (accurate for the repeated eigenvalues of uniaxial states). A tensor with a
/// non-finite component gives NaN rather than reaching the iterative solver.
pub fn largest_principal_strain(strain: &Sym6) -> f64 {
    if strain.iter().all(|c| c.is_finite()) {
        tensor::max_principal(strain)
    } else {
        f64::NAN
    }
}

/// [`largest_principal_strain`] of every particle of a frame.
pub fn largest_principal_strains(frame: &Frame) -> Vec<f64> {
    frame.strain.iter().map(largest_principal_strain).collect()
}

/// Crack levels of one frame: only concrete particles are classified.
#[derive(Debug, Clone)]
pub struct CrackState {
    pub frame_index: usize,
    pub time: f64,
    /// Indices (into the frame) of the concrete particles, in frame order.
    pub particles: Vec<usize>,
    /// Largest principal strain and crack level of each of `particles`.
    pub strain: Vec<f64>,
    pub level: Vec<u8>,
    /// `counts[k]`: particles at exactly level k, for k in 0..=levels.len().
    pub counts: Vec<usize>,
}

impl CrackState {
    pub fn classify(frame: &Frame, frame_index: usize, levels: &Levels) -> CrackState {
        let particles: Vec<usize> = (0..frame.len())
            .filter(|&i| frame.tag[i] == Tag::Concrete as u8)
            .collect();
        let strain: Vec<f64> = particles
            .iter()
            .map(|&i| largest_principal_strain(&frame.strain[i]))
            .collect();
        let level: Vec<u8> = strain.iter().map(|&e| levels.level_of(e)).collect();
        let mut counts = vec![0; levels.len() + 1];
        for &l in &level {
            counts[l as usize] += 1;
        }
        CrackState {
            frame_index,
            time: frame.time,
            particles,
            strain,
            level,
            counts,
        }
    }

    /// Particles whose strain exceeds level `k` (1-based), i.e. at level k or above.
    pub fn exceeding(&self, k: usize) -> usize {
        self.counts[k..].iter().sum()
    }

    /// The counts as CSV: one row per level, 0 being "below the first level".
    pub fn csv(&self, levels: &Levels) -> String {
        let mut s = String::from("frame,time_s,level,threshold_microstrain,particles_at_level,particles_exceeding_threshold\n");
        for k in 0..=levels.len() {
            let (threshold, exceeding) = if k == 0 {
                // Level 0 has no threshold; "exceeding" it is every classified particle.
                (String::new(), self.particles.len())
            } else {
                (
                    format!("{}", levels.values()[k - 1] * 1e6),
                    self.exceeding(k),
                )
            };
            let _ = writeln!(
                s,
                "{},{},{k},{threshold},{},{exceeding}",
                self.frame_index, self.time, self.counts[k]
            );
        }
        s
    }

    pub fn write_csv(&self, path: &Path, levels: &Levels) -> Result<()> {
        rcsph_exchange::codec::write_atomic(path, self.csv(levels).as_bytes())
            .map_err(|e| PostError::output(path, e))
    }

    /// The classified particles as a VTU: current position, crack level, largest principal
    /// strain and displacement.
    pub fn write_vtu(&self, frame: &Frame, path: &Path) -> Result<()> {
        let pos: Vec<[f64; 3]> = self.particles.iter().map(|&i| frame.position[i]).collect();
        let disp: Vec<[f64; 3]> = self
            .particles
            .iter()
            .map(|&i| frame.displacement[i])
            .collect();
        let mut pc = PointCloud::new(&pos);
        pc.ints(
            "crack_level",
            self.level.iter().map(|&l| l as i32).collect(),
        )
        .scalars("max_principal_strain", self.strain.clone())
        .vectors("displacement", &disp);
        pc.write(path, Compression::Zlib(6))
            .map_err(PostError::Output)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::{Matrix3, Rotation3, Vector3};

    #[test]
    fn principal_strain_of_repeated_eigenvalues() {
        // diag(1,1,2), as given and rotated: the uniaxial case with a repeated eigenvalue.
        assert!((largest_principal_strain(&[1.0, 1.0, 2.0, 0.0, 0.0, 0.0]) - 2.0).abs() < 1e-12);
        for (a, b, c) in [(0.3, -0.7, 1.1), (1.0, 0.0, 0.0), (0.01, 2.0, -3.0)] {
            let r = Rotation3::from_euler_angles(a, b, c).into_inner();
            let m = r * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 2.0)) * r.transpose();
            let got = largest_principal_strain(&tensor::from_matrix(&m));
            assert!((got - 2.0).abs() < 1e-12, "{got}");
            // The repeated one on top: diag(2,2,1) gives 2 as well.
            let m = r * Matrix3::from_diagonal(&Vector3::new(2.0, 2.0, 1.0)) * r.transpose();
            assert!((largest_principal_strain(&tensor::from_matrix(&m)) - 2.0).abs() < 1e-12);
        }
        // Pure shear gamma/2 = 0.005 has principal strains +-0.005.
        assert!(
            (largest_principal_strain(&[0.0, 0.0, 0.0, 0.005, 0.0, 0.0]) - 0.005).abs() < 1e-15
        );
        assert!(largest_principal_strain(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]).is_nan());
    }

    #[test]
    fn level_of_is_strict_and_picks_the_highest() {
        let l = Levels::new(vec![0.004, 0.008, 0.011]).unwrap();
        assert_eq!(l.level_of(-1.0), 0);
        assert_eq!(l.level_of(0.004), 0, "equal is not exceeding");
        assert_eq!(l.level_of(0.0040001), 1);
        assert_eq!(l.level_of(0.008), 1);
        assert_eq!(l.level_of(0.0095), 2);
        assert_eq!(l.level_of(0.5), 3);
        assert_eq!(l.level_of(f64::NAN), 0);
    }

    #[test]
    fn bad_levels_are_refused() {
        assert!(Levels::parse("0.004,0.008").is_ok());
        assert!(Levels::parse("0.008,0.004")
            .unwrap_err()
            .contains("increase"));
        assert!(Levels::parse("4000,8000")
            .unwrap_err()
            .contains("microstrain"));
        assert!(Levels::parse("0.004,x").unwrap_err().contains("`x`"));
        assert!(Levels::parse("-0.1").unwrap_err().contains("positive"));
    }

    /// A frame of `strains.len()` particles on a line along x; `tags` default to concrete.
    pub(crate) fn frame_with(strains: &[Sym6], tags: &[u8]) -> Frame {
        let n = strains.len();
        Frame {
            time: 0.0125,
            step: 42,
            position: (0..n).map(|i| [0.01 * i as f64, 0.0, 0.005]).collect(),
            velocity: vec![[0.0; 3]; n],
            displacement: vec![[0.0; 3]; n],
            stress: vec![[0.0; 6]; n],
            strain: strains.to_vec(),
            damage_tension: vec![0.0; n],
            damage_compression: vec![0.0; n],
            plastic_strain: vec![0.0; n],
            density: vec![2350.0; n],
            flags: vec![0; n],
            material: vec![0; n],
            tag: tags.to_vec(),
            material_names: vec!["concrete".into()],
        }
    }

    #[test]
    fn hand_counted_state() {
        let l = Levels::default(); // 0.004, 0.008, 0.011
        let r = Rotation3::from_euler_angles(0.2, 0.5, -0.4).into_inner();
        let rotated_uniaxial = |e: f64| {
            tensor::from_matrix(
                &(r * Matrix3::from_diagonal(&Vector3::new(e, -0.2 * e, -0.2 * e)) * r.transpose()),
            )
        };
        let strains = [
            [0.001, 0.0, 0.0, 0.0, 0.0, 0.0],     // level 0
            [-0.02, -0.02, -0.02, 0.0, 0.0, 0.0], // crushed-like compression: level 0
            [0.0, 0.0, 0.0, 0.005, 0.0, 0.0],     // pure shear, principal 0.005: level 1
            rotated_uniaxial(0.006),              // level 1 (no component alone says so)
            rotated_uniaxial(0.009),              // level 2
            [0.0, 0.0, 0.0, 0.0, 0.0096, 0.0],    // principal 0.0096: level 2
            [0.0, 0.012, 0.0, 0.0, 0.0, 0.0],     // level 3
            rotated_uniaxial(0.05),               // level 3
            [0.05, 0.0, 0.0, 0.0, 0.0, 0.0],      // steel bar: not classified
            [0.02, 0.0, 0.0, 0.0, 0.0, 0.0],      // impactor body: not classified
        ];
        let tags = [0, 0, 0, 0, 0, 0, 0, 0, Tag::MainBar as u8, Tag::Body as u8];
        let f = frame_with(&strains, &tags);
        let s = CrackState::classify(&f, 7, &l);
        assert_eq!(s.particles, (0..8).collect::<Vec<_>>());
        assert_eq!(s.level, [0, 0, 1, 1, 2, 2, 3, 3]);
        assert_eq!(s.counts, [2, 2, 2, 2]);
        assert_eq!((s.exceeding(1), s.exceeding(2), s.exceeding(3)), (6, 4, 2));
        let csv = s.csv(&l);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 5);
        assert_eq!(lines[1], "7,0.0125,0,,2,8");
        assert_eq!(lines[2], "7,0.0125,1,4000,2,6");
        assert_eq!(lines[4], "7,0.0125,3,11000,2,2");
    }
}
