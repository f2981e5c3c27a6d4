//! Material parameters of the paper's validation cases (../shared/refdata, Tables 2 and 3) and
//! small helpers shared by the materials_* integration tests.
#![allow(dead_code)]

use rcsph_exchange::scene::{DppcSpec, MaterialSpec, Model, TensionDamage, VonMisesSpec};

pub const K2000_SC: f64 = 31.68e6;
pub const K2000_ST: f64 = 3.16e6;
pub const K2000_E: f64 = 20.5e9;
pub const S800_ST: f64 = 2.37e6;
pub const S800_E: f64 = 16.6e9;

pub fn k2000() -> DppcSpec {
    DppcSpec {
        density: 2350.0,
        youngs_modulus: K2000_E,
        poisson_ratio: 0.17,
        compressive_strength: K2000_SC,
        tensile_strength: K2000_ST,
        fracture_energy: 50.0,
        hardening_modulus: 0.0,
        cap_factor: 2.5,
        cap_initial: 1.25,
        aggregate_size: 0.02,
    }
}

pub fn s800() -> DppcSpec {
    DppcSpec {
        density: 2400.0,
        youngs_modulus: S800_E,
        poisson_ratio: 0.22,
        compressive_strength: 23.78e6,
        tensile_strength: S800_ST,
        fracture_energy: 50.0,
        hardening_modulus: 0.0,
        cap_factor: 2.5,
        cap_initial: 1.25,
        aggregate_size: 0.02,
    }
}

/// K2000 steel (Table 2) with the default hardening E/100.
pub fn steel() -> VonMisesSpec {
    VonMisesSpec {
        density: 7850.0,
        youngs_modulus: 202e9,
        poisson_ratio: 0.3,
        yield_stress: 366e6,
        hardening_modulus: None,
        cowper_symonds_c: None,
        cowper_symonds_p: None,
    }
}

pub fn dppc(spec: DppcSpec) -> MaterialSpec {
    MaterialSpec::Dppc(spec)
}

pub fn switches(cap: bool, compression_damage: bool, tension_damage: TensionDamage) -> Model {
    Model {
        cap,
        compression_damage,
        tension_damage,
        ..Model::default()
    }
}

/// `-h'/(1 + a exp(ev))` of Eq. 9a with `a = cap_factor/cap_initial - 1`, written out here
/// independently of the model's code.
pub fn eq_9a(spec: &DppcSpec, ev: f64) -> f64 {
    let a = spec.cap_factor / spec.cap_initial - 1.0;
    -spec.cap_factor * spec.compressive_strength / (1.0 + a * ev.exp())
}
