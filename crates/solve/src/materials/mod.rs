//! Constitutive models behind one small trait, [`Material`].
//!
//! The particle dynamics (equations, integrator) know nothing of plasticity or damage: per
//! particle they hand a material the strain and spin increments of one step and get the new
//! Cauchy stress back. Whatever history a model needs (effective stress, plastic strains, damage)
//! lives in a per-particle slice of `history_len()` numbers that the model alone reads and writes;
//! a model that needs none (elastic) stores none.
//!
//! A rebar cell that is partly steel and partly concrete is one [`composite::Composite`] of two
//! built models (see [`build`]); its steel is an [`axial_bar::AxialBar`] under
//! `model.axial_bars`.

pub mod axial_bar;
pub mod composite;
pub mod dppc;
pub mod elastic;
pub mod rate;
pub mod von_mises;

use nalgebra::Matrix3;
use rcsph_exchange::tensor::Sym6;
use rcsph_exchange::{
    scene::{BarStrain, Model},
    MaterialInstance,
};

/// Names of the six components of a [`Sym6`], in its order.
pub const SYM6_NAMES: [&str; 6] = ["xx", "yy", "zz", "xy", "yz", "zx"];

/// The deformation of one material point over one step.
#[derive(Debug, Clone, Copy)]
pub struct StrainStep {
    /// Strain increment `D dt` (symmetric part of the velocity gradient times dt).
    pub deps: Sym6,
    /// Spin increment `W dt` (skew part of the velocity gradient times dt), for the Jaumann rate.
    pub spin: Matrix3<f64>,
    /// Total strain after this step, integrated by the solver (tensile damage reads it).
    pub strain: Sym6,
    /// Particle size, for the crack-band regularisation.
    pub dx: f64,
    /// The step's time increment (s): rate-dependent models divide by it.
    pub dt: f64,
}

/// Per-particle state a material reports for output, read from its history.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointReport {
    pub damage_tension: f64,
    pub damage_compression: f64,
    pub plastic_strain: f64,
    /// [`rcsph_exchange::frame::flag`] bits (cracked, crushed).
    pub flags: u8,
}

/// A constitutive model. Implementations are immutable parameter sets, shared across threads.
pub trait Material: Send + Sync + std::fmt::Debug {
    /// Reference density (kg/m^3).
    fn density(&self) -> f64;
    /// P-wave modulus `K + 4G/3` (Pa): sets the sound speed, the time step and contact stiffness.
    fn p_wave_modulus(&self) -> f64;
    /// Number of history values per particle.
    fn history_len(&self) -> usize {
        0
    }
    /// A name for each history slot, `history_len()` of them, unique, in slot order: what a
    /// tool that reads a checkpoint's history (`examples/checkpoint_column.rs`) looks up
    /// instead of hard-coding slots that depend on the switches.
    fn history_names(&self) -> Vec<String> {
        (0..self.history_len()).map(|k| format!("h{k}")).collect()
    }
    /// Initial history of a virgin particle.
    fn init_history(&self, _history: &mut [f64]) {}
    /// Advances `stress` (Cauchy, in: start of step, out: end of step) by one step, including the
    /// Jaumann rotation `(W sigma - sigma W) dt`. Returns the energy dissipated in this step
    /// per unit volume (J/m^3): plastic work and damage.
    fn update(&self, stress: &mut Sym6, history: &mut [f64], step: &StrainStep) -> f64;
    /// What the history says for output.
    fn report(&self, _history: &[f64]) -> PointReport {
        PointReport::default()
    }
    /// Volumetric plastic strain `tr(eps^p)` where the model tracks it (the capped concrete),
    /// else 0. Output only (the material-point CSV).
    fn volumetric_plastic_strain(&self, _history: &[f64]) -> f64 {
        0.0
    }
    /// Recoverable (elastic) energy per unit volume of a particle in this state, J/m^3: what an
    /// energy balance counts as internal energy next to the dissipated energy that `update`
    /// returns. Every model of this module overrides it (NaN by default, so that a model that
    /// forgot shows up in the balance instead of silently counting 0).
    fn stored_energy(&self, _stress: &Sym6, _history: &[f64]) -> f64 {
        f64::NAN
    }
    /// The initial axis of a particle that is a bar on its own (an [`axial_bar::AxialBar`]
    /// that no composite holds): under `model.bar_strain = "line"` its strain comes from its
    /// own bar (docs/model.md 23). None for everything else.
    fn bar_axis(&self) -> Option<[f64; 3]> {
        None
    }
}

/// Jaumann co-rotation of a symmetric tensor: `t + W t - t W` for the spin increment `W dt`.
pub fn rotate(t: &Sym6, spin: &Matrix3<f64>) -> Sym6 {
    use rcsph_exchange::tensor::{from_matrix, to_matrix};
    let m = to_matrix(t);
    let r = spin * m - m * spin;
    let mut out = *t;
    let d = from_matrix(&r);
    for k in 0..6 {
        out[k] += d[k];
    }
    out
}

/// Lame constants `(lambda, mu)` from E and nu.
pub fn lame(e: f64, nu: f64) -> (f64, f64) {
    (
        e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
        e / (2.0 * (1.0 + nu)),
    )
}

/// Isotropic elastic stress increment `lambda tr(de) I + 2 mu de`.
pub fn hooke(lambda: f64, mu: f64, de: &Sym6) -> Sym6 {
    let tr = de[0] + de[1] + de[2];
    [
        lambda * tr + 2.0 * mu * de[0],
        lambda * tr + 2.0 * mu * de[1],
        lambda * tr + 2.0 * mu * de[2],
        2.0 * mu * de[3],
        2.0 * mu * de[4],
        2.0 * mu * de[5],
    ]
}

/// Elastic strain `C^-1 : sigma` of a stress under isotropic elasticity.
pub fn compliance(lambda: f64, mu: f64, sigma: &Sym6) -> Sym6 {
    let tr = sigma[0] + sigma[1] + sigma[2];
    let vol = lambda / (3.0 * lambda + 2.0 * mu) * tr;
    let c = 0.5 / mu;
    [
        c * (sigma[0] - vol),
        c * (sigma[1] - vol),
        c * (sigma[2] - vol),
        c * sigma[3],
        c * sigma[4],
        c * sigma[5],
    ]
}

/// Energy dissipated by one inelastic step, per unit volume, in the backward-Euler reading of
/// the dissipation rate `sigma : deps^p - psi_bar dphi`: the plastic work `stress : deps_p` at
/// the end of the step, plus the elastic energy that damage growth released,
/// `(undamaged_stress - stress) : eps_e / 2`, where `undamaged_stress` is the end-of-step stress
/// under the damage of the start of the step and `eps_e` the end-of-step elastic strain. Both
/// terms are non-negative for associated flow on a convex surface and for growing damage, in
/// steps of any size. For small steps, stress work = change of stored energy + this.
pub fn dissipation(stress: &Sym6, deps_p: &Sym6, undamaged_stress: &Sym6, eps_e: &Sym6) -> f64 {
    use rcsph_exchange::tensor::ddot;
    let released = [0, 1, 2, 3, 4, 5].map(|k| undamaged_stress[k] - stress[k]);
    ddot(stress, deps_p) + 0.5 * ddot(&released, eps_e)
}

/// A material parameter outside its valid range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("key `{key}` = {value}: {expected}")]
pub struct ParameterError {
    pub key: &'static str,
    pub value: f64,
    pub expected: &'static str,
}

/// Checks the parameters of a material spec that [`build`] relies on (positive moduli and
/// strengths, `0 <= nu < 0.5`, `st < sc`, `cap_initial < cap_factor`). The key is relative to the
/// material's table.
pub fn check(spec: &rcsph_exchange::scene::MaterialSpec) -> Result<(), ParameterError> {
    use rcsph_exchange::scene::MaterialSpec;
    let positive = |key: &'static str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(ParameterError {
                key,
                value: v,
                expected: "expected a finite number > 0",
            })
        }
    };
    let non_negative = |key: &'static str, v: f64| {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(ParameterError {
                key,
                value: v,
                expected: "expected a finite number >= 0",
            })
        }
    };
    positive("density", spec.density())?;
    positive("youngs_modulus", spec.youngs_modulus())?;
    let nu = spec.poisson_ratio();
    if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
        return Err(ParameterError {
            key: "poisson_ratio",
            value: nu,
            expected: "expected 0 <= nu < 0.5",
        });
    }
    match spec {
        MaterialSpec::Elastic(_) => {}
        MaterialSpec::VonMises(m) => {
            positive("yield_stress", m.yield_stress)?;
            if let Some(h) = m.hardening_modulus {
                non_negative("hardening_modulus", h)?;
            }
        }
        MaterialSpec::Dppc(m) => {
            positive("compressive_strength", m.compressive_strength)?;
            positive("tensile_strength", m.tensile_strength)?;
            if m.tensile_strength >= m.compressive_strength {
                return Err(ParameterError {
                    key: "tensile_strength",
                    value: m.tensile_strength,
                    expected: "expected less than compressive_strength (the cone needs alpha > 0)",
                });
            }
            positive("fracture_energy", m.fracture_energy)?;
            non_negative("hardening_modulus", m.hardening_modulus)?;
            positive("cap_initial", m.cap_initial)?;
            positive("aggregate_size", m.aggregate_size)?;
            positive("cap_factor", m.cap_factor)?;
            if m.cap_initial >= m.cap_factor {
                return Err(ParameterError {
                    key: "cap_initial",
                    value: m.cap_initial,
                    expected: "expected less than cap_factor (the cap must harden outwards)",
                });
            }
        }
    }
    Ok(())
}

/// Checks a material instance as [`build`] reads it: its spec and, for a composite, the
/// matrix spec pass [`check`] (the key is then relative to the matrix material's table), the
/// scale is a finite number > 0, and below 1 where there is a matrix (the fraction `1 - scale`
/// of the cell is the matrix's).
pub fn check_instance(
    instance: &MaterialInstance,
    matrix: Option<&rcsph_exchange::scene::MaterialSpec>,
) -> Result<(), ParameterError> {
    check(&instance.spec)?;
    let s = instance.scale;
    if !(s.is_finite() && s > 0.0) {
        return Err(ParameterError {
            key: "scale",
            value: s,
            expected: "expected a finite number > 0",
        });
    }
    if let Some(m) = matrix {
        if s >= 1.0 {
            return Err(ParameterError {
                key: "scale",
                value: s,
                expected: "expected less than 1 in a composite (the matrix fills 1 - scale)",
            });
        }
        check(m)?;
    }
    Ok(())
}

/// Builds the model for one material instance under the scene's `[model]` switches: the spec
/// scaled by `instance.scale`, or, where the instance has a matrix (`matrix` is the spec of the
/// scene material that `instance.matrix` names), a [`composite::Composite`] of the spec scaled
/// by `scale` and the matrix scaled by `1 - scale`. With `model.axial_bars` on, the composite's
/// steel part of a von Mises bar with a `bar_axis` is an [`axial_bar::AxialBar`] along it; with
/// `model.bar_strain = "line"` so is a steel-alone bar cell (docs/model.md 23).
///
/// `scale` multiplies every quantity with the units of stress (E, strengths, hardening moduli),
/// the density and the fracture energy, and leaves nu alone. Every stress-strain curve is then
/// the unscaled one with its stress axis stretched by `scale`: the strains at the tensile peak
/// `st/E`, at the end of softening `2 G_f/(st dx)` and of crushing `(E/sc)/10000` are unchanged,
/// and so are the wave speeds of a plain instance (a composite's is the mixture's). The specs
/// are assumed to pass [`check_instance`].
pub fn build(
    instance: &MaterialInstance,
    matrix: Option<&rcsph_exchange::scene::MaterialSpec>,
    switches: &Model,
) -> Box<dyn Material> {
    use rcsph_exchange::scene::MaterialSpec;
    let s = instance.scale;
    // The instance as a bar along its axis, where `wanted` and it is von Mises steel with one.
    let as_bar = |wanted: bool| -> Box<dyn Material> {
        match (&instance.spec, instance.bar_axis) {
            (MaterialSpec::VonMises(v), Some(axis)) if wanted => {
                Box::new(axial_bar::AxialBar::new(&von_mises_params(v, s), axis))
            }
            _ => build_spec(&instance.spec, s, switches),
        }
    };
    match matrix {
        // A steel-alone bar cell (docs/model.md 23).
        None => as_bar(switches.bar_strain == BarStrain::Line),
        Some(m) => {
            let bar = as_bar(switches.axial_bars);
            Box::new(composite::Composite::new(
                bar,
                build_spec(m, 1.0 - s, switches),
            ))
        }
    }
}

/// The von Mises parameters of `m` scaled by `s` (hardening defaults to `E / 100`).
fn von_mises_params(m: &rcsph_exchange::scene::VonMisesSpec, s: f64) -> von_mises::VonMisesParams {
    von_mises::VonMisesParams {
        density: m.density * s,
        youngs_modulus: m.youngs_modulus * s,
        poisson_ratio: m.poisson_ratio,
        yield_stress: m.yield_stress * s,
        hardening_modulus: m.hardening_modulus.unwrap_or(m.youngs_modulus / 100.0) * s,
        // A factor on the flow stress: the steel fraction does not scale it.
        rate: match (m.cowper_symonds_c, m.cowper_symonds_p) {
            (Some(c), Some(p)) => Some(rate::CowperSymonds { c, p }),
            _ => None,
        },
    }
}

/// [`build`] with the matrix looked up by name among the scene's materials (the scene embedded
/// in the particle set or checkpoint, which `ParticleSet::check` has checked holds it).
pub fn build_in(
    instance: &MaterialInstance,
    scene_materials: &std::collections::BTreeMap<String, rcsph_exchange::scene::MaterialSpec>,
    switches: &Model,
) -> Box<dyn Material> {
    let matrix = instance.matrix.as_ref().map(|k| {
        scene_materials.get(k).unwrap_or_else(|| {
            panic!(
                "matrix `{k}` of `{}` is not a scene material",
                instance.label()
            )
        })
    });
    build(instance, matrix, switches)
}

/// The model of one spec with every stress-like quantity and the density multiplied by `s`.
fn build_spec(
    spec: &rcsph_exchange::scene::MaterialSpec,
    s: f64,
    switches: &Model,
) -> Box<dyn Material> {
    use rcsph_exchange::scene::MaterialSpec;
    match spec {
        MaterialSpec::Elastic(m) => Box::new(elastic::Elastic::new(
            m.density * s,
            m.youngs_modulus * s,
            m.poisson_ratio,
        )),
        MaterialSpec::VonMises(m) => Box::new(von_mises::VonMises::new(&von_mises_params(m, s))),
        MaterialSpec::Dppc(m) => Box::new(dppc::Dppc::new(
            &dppc::DppcParams {
                density: m.density * s,
                youngs_modulus: m.youngs_modulus * s,
                poisson_ratio: m.poisson_ratio,
                compressive_strength: m.compressive_strength * s,
                tensile_strength: m.tensile_strength * s,
                fracture_energy: m.fracture_energy * s,
                hardening_modulus: m.hardening_modulus * s,
                cap_factor: m.cap_factor,
                cap_initial: m.cap_initial,
                // sqrt(sc) in MPa, the scale of the interlock law (a stress, so scaled by s).
                interlock_strength: (m.compressive_strength / 1e6).sqrt() * 1e6 * s,
                aggregate_size: m.aggregate_size,
            },
            &dppc::Switches::from_model(switches),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rcsph_exchange::scene::{DppcSpec, MaterialSpec};

    fn concrete() -> DppcSpec {
        DppcSpec {
            density: 2350.0,
            youngs_modulus: 20.5e9,
            poisson_ratio: 0.17,
            compressive_strength: 31.68e6,
            tensile_strength: 3.16e6,
            fracture_energy: 50.0,
            hardening_modulus: 0.0,
            cap_factor: 2.5,
            cap_initial: 1.25,
            aggregate_size: 0.02,
        }
    }

    /// A composite cell names its parts' slots behind `steel.` and `matrix.`, each block after
    /// its stored stress, one name a slot; the axial bar and von Mises steel name theirs.
    #[test]
    fn composite_history_names_cover_both_parts() {
        let model = Model::default();
        let steel = rcsph_exchange::scene::VonMisesSpec {
            density: 7850.0,
            youngs_modulus: 200e9,
            poisson_ratio: 0.3,
            yield_stress: 366e6,
            hardening_modulus: None,
            cowper_symonds_c: None,
            cowper_symonds_p: None,
        };
        let axial = axial_bar::AxialBar::new(&von_mises_params(&steel, 0.3), [1.0, 0.0, 0.0]);
        let matrix = build_spec(&MaterialSpec::Dppc(concrete()), 0.7, &model);
        let (n_bar, n_matrix) = (axial.history_len(), matrix.history_len());
        let c = composite::Composite::new(Box::new(axial), matrix);
        let names = c.history_names();
        assert_eq!(names.len(), c.history_len());
        assert_eq!(names.len(), 6 + n_bar + 6 + n_matrix);
        assert_eq!(names[0], "steel.stress_xx");
        assert_eq!(names[6], "steel.axial_stress");
        assert_eq!(names[6 + n_bar], "matrix.stress_xx");
        assert_eq!(names[6 + n_bar + 6], "matrix.sigma_bar_xx");
        assert_eq!(names.last().unwrap(), "matrix.flags");
        let vm = build_spec(&MaterialSpec::VonMises(steel), 1.0, &model);
        assert_eq!(vm.history_names(), ["plastic_strain"]);
    }

    #[test]
    fn check_names_the_offending_key() {
        assert_eq!(check(&MaterialSpec::Dppc(concrete())), Ok(()));
        let key = |spec: DppcSpec| check(&MaterialSpec::Dppc(spec)).unwrap_err().key;
        assert_eq!(
            key(DppcSpec {
                cap_initial: 2.5,
                ..concrete()
            }),
            "cap_initial"
        );
        assert_eq!(
            key(DppcSpec {
                poisson_ratio: 0.5,
                ..concrete()
            }),
            "poisson_ratio"
        );
        assert_eq!(
            key(DppcSpec {
                tensile_strength: 40e6,
                ..concrete()
            }),
            "tensile_strength"
        );
        assert_eq!(
            key(DppcSpec {
                fracture_energy: f64::NAN,
                ..concrete()
            }),
            "fracture_energy"
        );
        assert_eq!(
            key(DppcSpec {
                hardening_modulus: -1.0,
                ..concrete()
            }),
            "hardening_modulus"
        );
    }

    #[test]
    fn build_honours_the_switches() {
        let inst = MaterialInstance {
            name: "c".into(),
            spec: MaterialSpec::Dppc(concrete()),
            scale: 1.0,
            matrix: None,
            bar_axis: None,
        };
        let all = build(&inst, None, &Model::default());
        let off = Model {
            cap: false,
            compression_damage: false,
            tension_damage: rcsph_exchange::scene::TensionDamage::Off,
            ..Model::default()
        };
        // The default fixed crack: 13 numbers of the crack reading, 3 openings, 6 axis numbers.
        assert_eq!(all.history_len(), 22);
        assert_eq!(build(&inst, None, &off).history_len(), 7);
        // Scale multiplies stiffness and density (P-wave speed unchanged).
        let scaled = build(
            &MaterialInstance {
                scale: 2.0,
                ..inst.clone()
            },
            None,
            &off,
        );
        assert!((scaled.p_wave_modulus() / all.p_wave_modulus() - 2.0).abs() < 1e-12);
        assert!((scaled.density() / all.density() - 2.0).abs() < 1e-12);
    }
}
