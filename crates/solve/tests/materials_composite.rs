//! Composite rebar cells (materials/composite.rs): steel of volume fraction f bonded to concrete
//! (1 - f). In the iso-strain reading (`model.axial_bars = false`) below yield and cracking the
//! stress is the rule of mixtures exactly; beyond, it is the sum of the two parts driven alone,
//! and stress work is stored plus dissipated energy. In the default axial reading the steel part
//! carries stress along its bar only (materials/axial_bar.rs): the last tests show what that
//! changes where the cell is stretched across the bar, as cracked concrete stretches it.

mod materials_common;
use materials_common::*;
use nalgebra::Matrix3;
use rcsph_exchange::scene::{MaterialSpec, Model};
use rcsph_exchange::tensor::{ddot, Sym6};
use rcsph_exchange::MaterialInstance;
use rcsph_solve::materials::composite::Composite;
use rcsph_solve::materials::{self, lame, Material, StrainStep};

/// D6 link leg of two particles at dx = 25 mm: f = A / (2 dx^2).
const F: f64 = 0.25 * std::f64::consts::PI * 0.006 * 0.006 / (2.0 * 0.025 * 0.025);

fn instance(scale: f64) -> MaterialInstance {
    MaterialInstance {
        name: "steel".into(),
        spec: MaterialSpec::VonMises(steel()),
        scale,
        matrix: Some("concrete".into()),
        bar_axis: Some([1.0, 0.0, 0.0]),
    }
}

fn composite(model: &Model) -> Box<dyn Material> {
    materials::build(&instance(F), Some(&dppc(k2000())), model)
}

/// The parts as plain instances: steel scaled by f, concrete by 1 - f.
fn parts(model: &Model) -> [Box<dyn Material>; 2] {
    let plain = |spec: MaterialSpec, scale: f64| MaterialInstance {
        name: "p".into(),
        spec,
        scale,
        matrix: None,
        bar_axis: None,
    };
    [
        materials::build(&plain(MaterialSpec::VonMises(steel()), F), None, model),
        materials::build(&plain(dppc(k2000()), 1.0 - F), None, model),
    ]
}

fn step(deps: Sym6, strain: Sym6) -> StrainStep {
    StrainStep {
        deps,
        spin: Matrix3::zeros(),
        strain,
        dx: 0.025,
        dt: 1e-6,
    }
}

/// The iso-strain reading: the steel part is 3-D von Mises under the cell's whole strain.
fn iso_strain() -> Model {
    Model {
        axial_bars: false,
        ..Model::default()
    }
}

#[test]
fn uniaxial_strain_below_yield_and_cracking_is_the_rule_of_mixtures() {
    let model = iso_strain();
    let m = composite(&model);
    let [steel_part, concrete_part] = parts(&model);
    // Density, P-wave modulus and history length are the mixtures / the sum.
    let (rho_s, rho_c) = (7850.0, 2350.0);
    let want_rho = F * rho_s + (1.0 - F) * rho_c;
    assert!((m.density() - want_rho).abs() < 1e-12 * want_rho);
    let (ls, ms) = lame(202e9, 0.3);
    let (lc, mc) = lame(K2000_E, 0.17);
    let want_m = F * (ls + 2.0 * ms) + (1.0 - F) * (lc + 2.0 * mc);
    assert!((m.p_wave_modulus() - want_m).abs() < 1e-12 * want_m);
    assert_eq!(
        m.history_len(),
        6 + steel_part.history_len() + 6 + concrete_part.history_len()
    );
    // The default concrete (fixed crack) keeps 22 numbers.
    assert_eq!(m.history_len(), 6 + 1 + 6 + 22);

    // Uniaxial compressive strain, 10 steps to -1e-4: steel at 27 MPa (fy 366), concrete at
    // -2.7 MPa axially with compressive lateral stress (no cracking, far from the cone).
    let mut h = vec![f64::NAN; m.history_len()];
    m.init_history(&mut h);
    let mut stress = [0.0; 6];
    let mut strain = [0.0; 6];
    let de = [-1e-5, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut dissipated = 0.0;
    for _ in 0..10 {
        strain[0] += de[0];
        dissipated += m.update(&mut stress, &mut h, &step(de, strain));
    }
    assert_eq!(dissipated, 0.0);
    let eps = strain[0];
    let axial = (F * (ls + 2.0 * ms) + (1.0 - F) * (lc + 2.0 * mc)) * eps;
    let lateral = (F * ls + (1.0 - F) * lc) * eps;
    for (k, want) in [axial, lateral, lateral, 0.0, 0.0, 0.0].iter().enumerate() {
        assert!(
            (stress[k] - want).abs() <= 1e-12 * axial.abs(),
            "component {k}: {} vs {want}",
            stress[k]
        );
    }
    // Each part holds its own share, f sigma_steel and (1 - f) sigma_concrete, in the history
    // (the same model from Composite::new, to read the parts).
    let c = Composite::new(steel_part, concrete_part);
    let mut hc = vec![f64::NAN; c.history_len()];
    c.init_history(&mut hc);
    let mut sc = [0.0; 6];
    let mut strain = [0.0; 6];
    for _ in 0..10 {
        strain[0] += de[0];
        c.update(&mut sc, &mut hc, &step(de, strain));
    }
    assert_eq!(sc, stress, "build() makes the same composite");
    assert_eq!(hc, h);
    let share = [F * (ls + 2.0 * ms) * eps, (1.0 - F) * (lc + 2.0 * mc) * eps];
    for (k, want) in share.iter().enumerate() {
        let got = c.part_stress(k, &hc)[0];
        assert!(
            (got - want).abs() <= 1e-12 * want.abs(),
            "part {k}: {got} vs {want}"
        );
    }
    let r = m.report(&h);
    assert_eq!((r.flags, r.plastic_strain), (0, 0.0));
    // Stored energy of uniaxial strain: M eps^2 / 2 of the mixture.
    let want_e = 0.5 * want_m * eps * eps;
    assert!((m.stored_energy(&stress, &h) - want_e).abs() < 1e-9 * want_e);
}

/// Tension past steel yield and concrete cracking, then back: at every step the composite's
/// stress is the sum of the two parts driven alone with the same steps (bit for bit), its
/// dissipation is theirs, the report takes cracking from the concrete and plastic strain from
/// the steel, and stress work = stored + dissipated energy.
#[test]
fn beyond_yield_and_cracking_the_stress_is_the_sum_of_the_parts_and_energy_balances() {
    // The scalar reading (METHOD.md's), fixed here so that the thresholds below do not move
    // with the default reading: it releases the lateral (Poisson) stresses too.
    let model = Model {
        tension_damage: rcsph_exchange::scene::TensionDamage::Scalar,
        ..iso_strain()
    };
    let m = composite(&model);
    let alone = parts(&model);
    let mut h = vec![0.0; m.history_len()];
    m.init_history(&mut h);
    let mut hp: Vec<Vec<f64>> = alone.iter().map(|p| vec![0.0; p.history_len()]).collect();
    for (p, hk) in alone.iter().zip(hp.iter_mut()) {
        p.init_history(hk);
    }
    let (mut stress, mut sp) = ([0.0; 6], [[0.0; 6]; 2]);
    let mut strain = [0.0; 6];
    let (mut work, mut dissipated) = (0.0, 0.0);
    // Uniaxial strain along x: +3e-3 in 3000 steps (steel yields near 1.3e-3, concrete cracks
    // near 1.3e-4), then -1e-3 in 1000 steps.
    for (total, n) in [(3e-3, 3000), (-1e-3, 1000)] {
        let de = [total / n as f64, 0.0, 0.0, 0.0, 0.0, 0.0];
        for _ in 0..n {
            strain[0] += de[0];
            let st = step(de, strain);
            let s0 = stress;
            let q = m.update(&mut stress, &mut h, &st);
            let mut q_alone = 0.0;
            for k in 0..2 {
                q_alone += alone[k].update(&mut sp[k], &mut hp[k], &st);
            }
            let sum: Sym6 = std::array::from_fn(|k| sp[0][k] + sp[1][k]);
            assert_eq!(stress, sum, "at strain {}", strain[0]);
            assert_eq!(q, q_alone);
            dissipated += q;
            let mid: Sym6 = std::array::from_fn(|k| 0.5 * (s0[k] + stress[k]));
            work += ddot(&mid, &de);
        }
    }
    let r = m.report(&h);
    let (rs, rc) = (alone[0].report(&hp[0]), alone[1].report(&hp[1]));
    assert!(
        rs.plastic_strain > 1e-4,
        "steel yielded: {}",
        rs.plastic_strain
    );
    assert_ne!(
        rc.flags & rcsph_exchange::frame::flag::CRACKED,
        0,
        "concrete cracked"
    );
    assert_eq!(r.plastic_strain, rs.plastic_strain);
    assert_eq!(r.flags, rc.flags);
    assert_eq!(r.damage_tension, rc.damage_tension);
    let stored = m.stored_energy(&stress, &h);
    let stored_alone =
        alone[0].stored_energy(&sp[0], &hp[0]) + alone[1].stored_energy(&sp[1], &hp[1]);
    assert_eq!(stored, stored_alone);
    assert!(dissipated > 0.2 * work, "{dissipated} of {work}");
    assert!(
        (work - stored - dissipated).abs() < 2e-3 * work,
        "work {work} stored {stored} dissipated {dissipated}"
    );
}

/// The axial reading below yield: along the bar the mixture's stiffness `f E + (1 - f) M_c`,
/// across it the concrete's alone (the steel part holds `s d (x) d`, nothing laterally).
#[test]
fn axial_bar_cell_stiffens_along_the_bar_only() {
    let m = composite(&Model::default());
    let (lc, mc) = lame(K2000_E, 0.17);
    let want_m = F * 202e9 + (1.0 - F) * (lc + 2.0 * mc);
    assert!((m.p_wave_modulus() - want_m).abs() < 1e-12 * want_m);
    assert_eq!(m.history_len(), 6 + 5 + 6 + 22);
    for (axis, k_along, k_across) in [(0, 0, 1), (1, 1, 0)] {
        let mut h = vec![f64::NAN; m.history_len()];
        m.init_history(&mut h);
        let (mut stress, mut strain) = ([0.0; 6], [0.0; 6]);
        let mut de = [0.0; 6];
        de[axis] = -1e-5;
        for _ in 0..10 {
            strain[axis] += de[axis];
            assert_eq!(m.update(&mut stress, &mut h, &step(de, strain)), 0.0);
        }
        let eps = -1e-4;
        // The bar runs along x: strain along x meets the steel, strain along y does not.
        let steel = if axis == 0 { F * 202e9 * eps } else { 0.0 };
        let along = steel + (1.0 - F) * (lc + 2.0 * mc) * eps;
        let across = (1.0 - F) * lc * eps;
        assert!((stress[k_along] - along).abs() < 1e-12 * along.abs());
        assert!((stress[k_across] - across).abs() < 1e-12 * along.abs());
    }
}

/// The consequence of the axial reading (docs/model.md 9.14). Stretch a bar cell along the bar
/// and across it at once (equal biaxial strain 3e-3, what a cracked bar cell at mid-span sees):
/// the iso-strain steel part sits near the hydrostatic axis of its von Mises surface and carries
/// about three times its yield force along the bar; the axial steel part carries exactly the
/// bilinear uniaxial stress `f (fy + E H / (E + H) (eps - fy / E))` and nothing across. Both
/// balance their energy.
#[test]
fn stretched_across_the_bar_the_axial_steel_keeps_its_yield_force_and_iso_strain_does_not() {
    let (e, fy, h_mod) = (202e9, 366e6, 202e9 / 100.0);
    let mut steel_xx = Vec::new();
    for model in [Model::default(), iso_strain()] {
        let m = materials::build(&instance(F), Some(&dppc(k2000())), &model);
        let mut h = vec![f64::NAN; m.history_len()];
        m.init_history(&mut h);
        let (mut stress, mut strain) = ([0.0; 6], [0.0; 6]);
        let (mut work, mut dissipated) = (0.0, 0.0);
        let n = 3000;
        let de = [3e-3 / n as f64, 3e-3 / n as f64, 0.0, 0.0, 0.0, 0.0];
        for _ in 0..n {
            strain[0] += de[0];
            strain[1] += de[1];
            let s0 = stress;
            dissipated += m.update(&mut stress, &mut h, &step(de, strain));
            let mid: Sym6 = std::array::from_fn(|k| 0.5 * (s0[k] + stress[k]));
            work += ddot(&mid, &de);
        }
        let stored = m.stored_energy(&stress, &h);
        assert!(
            (work - stored - dissipated).abs() < 2e-3 * work,
            "work {work} stored {stored} dissipated {dissipated}"
        );
        // The steel part's own stress is the first 6 numbers of the composite's history.
        steel_xx.push((h[0], h[1]));
    }
    let bilinear = F * (fy + e * h_mod / (e + h_mod) * (3e-3 - fy / e));
    let (axial, iso) = (steel_xx[0], steel_xx[1]);
    assert!(
        (axial.0 / bilinear - 1.0).abs() < 1e-12,
        "{axial:?} {bilinear}"
    );
    assert_eq!(axial.1, 0.0);
    // Measured: 3.1 times (1133 MPa of steel at fy = 366 MPa).
    assert!(
        iso.0 > 2.5 * bilinear,
        "iso-strain steel part {iso:?}, bilinear {bilinear}"
    );
}

/// check_instance: a composite needs 0 < scale < 1 and a valid matrix spec.
#[test]
fn check_instance_accepts_the_composite_and_names_bad_keys() {
    assert_eq!(
        materials::check_instance(&instance(F), Some(&dppc(k2000()))),
        Ok(())
    );
    assert_eq!(
        materials::check_instance(&instance(1.33), Some(&dppc(k2000())))
            .unwrap_err()
            .key,
        "scale"
    );
    let mut bad = k2000();
    bad.tensile_strength = 40e6;
    assert_eq!(
        materials::check_instance(&instance(F), Some(&dppc(bad)))
            .unwrap_err()
            .key,
        "tensile_strength"
    );
    // Without a matrix, f >= 1 is today's scaled steel.
    let plain = MaterialInstance {
        matrix: None,
        ..instance(1.33)
    };
    assert_eq!(materials::check_instance(&plain, None), Ok(()));
}
