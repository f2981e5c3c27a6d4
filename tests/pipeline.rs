//! The pipeline as a user runs it: prep -> solve -> post on the bundled scenes.

use rcsph_e2e::*;

#[test]
fn k2000_energy_balance_estimates_for_the_assumed_section() {
    // Hand calculation for 150 x 250 mm, 2 D13 at d = 210 mm, fy 366 MPa, f'c 31.68 MPa:
    // As fy = 97.15 kN, a = 24.0 mm, M_u = 19.23 kNm, P_us = 38.5 kN, EI = 4.004 MNm^2,
    // k = 24.02 MN/m, m_b = 176.25 kg.
    let scene =
        rcsph_exchange::Scene::from_file(&root().join("workflows/k2000-4.4.toml"), &[]).unwrap();
    let e = energy_balance(&scene);
    assert!((e.p_us / 1e3 - 38.46).abs() < 0.1, "{e:?}");
    assert!((e.k / 1e6 - 24.02).abs() < 0.05, "{e:?}");
    assert!(
        e.elastic < e.elastic_plastic && e.rigid_plastic < e.elastic_plastic,
        "{e:?}"
    );
    println!("{e:?}");
}
