//! Property tests: random strain (and spin) increments up to 1e-2 per component never give a
//! non-finite stress or a stress outside the yield surfaces, for every reading of the concrete
//! and for the steel.

mod materials_common;
use materials_common::*;
use nalgebra::Matrix3;
use proptest::prelude::*;
use rcsph_exchange::scene::{Model, TensionDamage};
use rcsph_exchange::tensor::{j2, trace, Sym6};
use rcsph_solve::materials::dppc::{Dppc, DppcParams, Switches};
use rcsph_solve::materials::von_mises::{VonMises, VonMisesParams};
use rcsph_solve::materials::{Material, StrainStep};

fn params() -> DppcParams {
    let s = k2000();
    DppcParams {
        density: s.density,
        youngs_modulus: s.youngs_modulus,
        poisson_ratio: s.poisson_ratio,
        compressive_strength: s.compressive_strength,
        tensile_strength: s.tensile_strength,
        fracture_energy: s.fracture_energy,
        hardening_modulus: 1e9,
        cap_factor: s.cap_factor,
        cap_initial: s.cap_initial,
        interlock_strength: (s.compressive_strength / 1e6).sqrt() * 1e6,
        aggregate_size: s.aggregate_size,
    }
}

fn increments() -> impl Strategy<Value = Vec<([f64; 6], [f64; 3])>> {
    prop::collection::vec(
        (
            prop::array::uniform6(-1e-2..1e-2f64),
            prop::array::uniform3(-1e-2..1e-2f64),
        ),
        1..25,
    )
}

fn spin(t: [f64; 3]) -> Matrix3<f64> {
    rcsph_solve::material_point::spin_of(t)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn concrete_stays_finite_and_inside_its_surfaces(incs in increments(), which in 0usize..4) {
        let model = [
            Model { tension_damage: TensionDamage::Scalar, ..Model::default() },
            Model { tension_damage: TensionDamage::Orthotropic, ..Model::default() },
            switches(false, false, TensionDamage::Off),
            switches(true, false, TensionDamage::Off),
        ][which].clone();
        let m = Dppc::new(&params(), &Switches::from_model(&model));
        let mut h = vec![0.0; m.history_len()];
        m.init_history(&mut h);
        let (mut stress, mut strain): (Sym6, Sym6) = ([0.0; 6], [0.0; 6]);
        let sc = k2000().compressive_strength;
        for (deps, w) in incs {
            let w = spin(w);
            strain = rcsph_solve::materials::rotate(&strain, &w);
            for k in 0..6 { strain[k] += deps[k]; }
            let d = m.update(&mut stress, &mut h, &StrainStep { deps, spin: w, strain, dx: 0.01, dt: 1e-6 });
            prop_assert!(d.is_finite());
            if which != 1 {
                // Non-negative in steps of any size, except in the orthotropic reading, which
                // derives from no potential (docs/model.md).
                prop_assert!(d >= -1e-9 * sc * 1e-2, "negative dissipation {d}");
            }
            prop_assert!(stress.iter().chain(&h).all(|v| v.is_finite()), "{stress:?} {h:?}");
            let (f_dp, f_pc) = m.surfaces(&m.effective_stress(&h), &h);
            prop_assert!(f_dp <= 1e-9 * sc, "effective stress outside the cone by {f_dp}");
            prop_assert!(f_pc.unwrap_or(0.0) <= 1e-9 * sc, "effective stress outside the cap by {f_pc:?}");
            if which != 1 {
                // Scalar damage shrinks the stress towards the origin, inside both surfaces.
                let (f_dp, f_pc) = m.surfaces(&stress, &h);
                prop_assert!(f_dp <= 1e-9 * sc && f_pc.unwrap_or(0.0) <= 1e-9 * sc);
            }
            let rep = m.report(&h);
            prop_assert!((0.0..=1.0).contains(&rep.damage_tension) && (0.0..=1.0).contains(&rep.damage_compression));
        }
    }

    #[test]
    fn steel_stays_finite_and_inside_its_surface(incs in increments()) {
        let s = steel();
        let m = VonMises::new(&VonMisesParams {
            density: s.density, youngs_modulus: s.youngs_modulus, poisson_ratio: s.poisson_ratio,
            yield_stress: s.yield_stress, hardening_modulus: s.youngs_modulus / 100.0, rate: None,
        });
        let mut h = [0.0];
        let mut stress = [0.0; 6];
        for (deps, w) in incs {
            let d = m.update(&mut stress, &mut h, &StrainStep { deps, spin: spin(w), strain: [0.0; 6], dx: 0.01, dt: 1e-6 });
            prop_assert!(d.is_finite() && stress.iter().all(|v| v.is_finite()));
            prop_assert!(m.yield_function(&stress, &h) <= 1e-9 * s.yield_stress);
            prop_assert!(trace(&stress).is_finite() && j2(&stress) >= 0.0);
        }
    }
}
