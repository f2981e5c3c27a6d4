//! DPPC concrete driven one material point at a time (METHOD.md section 4, issue 4 tests):
//! uniaxial strengths, the cap's hardening law, crushing, the crack band and `scale`.

mod materials_common;
use materials_common::*;
use rcsph_exchange::frame::flag;
use rcsph_exchange::scene::{Model, TensionDamage};
use rcsph_solve::material_point::{Point, Row, Segment};

fn drive(
    spec: &rcsph_exchange::scene::MaterialSpec,
    model: &Model,
    dx: f64,
    segs: &[Segment],
) -> Vec<Row> {
    let mut p = Point::from_spec(spec, model, 1.0, dx);
    let mut rows = vec![p.row()];
    for s in segs {
        p.run_segment(s, &mut rows).unwrap();
    }
    rows
}

#[test]
fn uniaxial_stress_plateaus_at_st_and_minus_sc() {
    // Damage off: the perfectly plastic cone alone holds uniaxial stress at its strengths.
    let spec = k2000();
    let m = switches(true, false, TensionDamage::Off);
    let rows = drive(
        &dppc(spec.clone()),
        &m,
        0.01,
        &[Segment::uniaxial_x(400, -4e-3)],
    );
    let eps_c = K2000_SC / K2000_E;
    let mut plastic = 0;
    for r in &rows {
        // Lateral stresses held at zero by the driver.
        assert!(r.stress[1].abs() < 1e-9 * K2000_SC && r.stress[2].abs() < 1e-9 * K2000_SC);
        if -r.strain[0] > eps_c * 1.01 {
            assert!(
                (r.stress[0] / -K2000_SC - 1.0).abs() < 1e-9,
                "{}",
                r.stress[0]
            );
            plastic += 1;
        } else {
            assert!(r.stress[0] >= -K2000_SC * (1.0 + 1e-9));
        }
    }
    assert!(plastic > 200);
    let rows = drive(&dppc(spec), &m, 0.01, &[Segment::uniaxial_x(400, 1e-3)]);
    let eps_t = K2000_ST / K2000_E;
    let plateau: Vec<_> = rows.iter().filter(|r| r.strain[0] > 1.01 * eps_t).collect();
    assert!(plateau.len() > 200);
    for r in plateau {
        assert!(
            (r.stress[0] / K2000_ST - 1.0).abs() < 1e-9,
            "{}",
            r.stress[0]
        );
    }
}

#[test]
fn cone_hardening_gives_the_uniaxial_compression_tangent() {
    // H is the plastic modulus of uniaxial compression: tangent E H / (E + H).
    let h = 2e9;
    let spec = rcsph_exchange::scene::DppcSpec {
        hardening_modulus: h,
        ..k2000()
    };
    let rows = drive(
        &dppc(spec),
        &switches(false, false, TensionDamage::Off),
        0.01,
        &[Segment::uniaxial_x(300, -3e-3)],
    );
    let tangent = K2000_E * h / (K2000_E + h);
    let eps_c = K2000_SC / K2000_E;
    let mut checked = 0;
    for w in rows.windows(2) {
        if -w[0].strain[0] > 1.01 * eps_c {
            let slope = (w[1].stress[0] - w[0].stress[0]) / (w[1].strain[0] - w[0].strain[0]);
            assert!((slope / tangent - 1.0).abs() < 1e-6, "{slope} vs {tangent}");
            // And the stress is on the hardened line through (-sc, eps^p = 0).
            let eps_p = -w[1].strain[0] - (-w[1].stress[0]) / K2000_E;
            assert!((-w[1].stress[0] - K2000_SC - h * eps_p).abs() < 1e-6 * K2000_SC);
            checked += 1;
        }
    }
    assert!(checked > 100);
}

#[test]
fn hydrostatic_compression_follows_eq_9a_point_by_point() {
    for cap_initial in [1.25, 1.8] {
        let spec = rcsph_exchange::scene::DppcSpec {
            cap_initial,
            ..k2000()
        };
        let e = -0.1 / 3.0;
        let rows = drive(
            &dppc(spec.clone()),
            &switches(true, false, TensionDamage::Off),
            0.01,
            &[Segment::strain(500, [e, e, e, 0.0, 0.0, 0.0])],
        );
        let mut on_cap = 0;
        for r in &rows {
            assert!(r.sqrt_j2 < 1e-9 * K2000_SC);
            if r.eps_v_p < 0.0 {
                let want = eq_9a(&spec, r.eps_v_p);
                assert!((r.i1 - want).abs() < 1e-9 * K2000_SC, "{} vs {want}", r.i1);
                on_cap += 1;
            } else {
                // Still elastic: the cap sits at -cap_initial sc.
                assert!(r.i1 >= -cap_initial * K2000_SC * (1.0 + 1e-12));
            }
        }
        assert!(on_cap > 400);
        // The cap hardens outwards as compaction grows.
        let last = rows.last().unwrap();
        assert!(last.eps_v_p < -0.08 && last.i1 < -cap_initial * K2000_SC);
    }
}

#[test]
fn compressive_damage_reaches_one_at_sqrt_eps_cru_and_stress_stays_zero() {
    let spec = k2000();
    let eps_cru = K2000_E / K2000_SC / 10000.0;
    let e = -0.45 / 3.0;
    let segs = [
        Segment::strain(3000, [e, e, e, 0.0, 0.0, 0.0]),
        // Unload, pull and shear after crushing.
        Segment::strain(50, [0.3, 0.3, 0.3, 0.0, 0.0, 0.0]),
        Segment::strain(50, [0.0, 0.0, 0.0, 0.01, 0.02, 0.0]),
    ];
    let rows = drive(&dppc(spec.clone()), &Model::default(), 0.01, &segs);
    let mut crushed_at = None;
    for r in &rows {
        if r.flags & flag::CRUSHED == 0 {
            assert!(crushed_at.is_none(), "crushing is for ever");
            assert!(r.eps_v_p.abs() < eps_cru.sqrt());
            let d = r.eps_v_p * r.eps_v_p / eps_cru;
            assert!(
                (r.damage_compression - d).abs() < 1e-12,
                "{} vs {d}",
                r.damage_compression
            );
            if r.eps_v_p < 0.0 {
                // sigma = phi_c^2 sigma_bar with sigma_bar on the cap.
                assert!((r.i1 - (1.0 - d) * eq_9a(&spec, r.eps_v_p)).abs() < 1e-9 * K2000_SC);
            }
        } else {
            let at = *crushed_at.get_or_insert(r.step);
            if r.step == at {
                // The step that crushes is the first whose compaction passes sqrt(eps_cru).
                assert!(r.eps_v_p <= -eps_cru.sqrt());
                assert!(r.eps_v_p > -eps_cru.sqrt() - 3.0 * 0.45 / 3000.0);
            }
            assert_eq!(r.damage_compression, 1.0);
            assert_eq!(r.stress, [0.0; 6]);
        }
    }
    assert!(crushed_at.unwrap() < 3000, "crushes during the compression");
}

/// `model.crushing_strain = "eps_cru"` (docs/model.md 25): the same hydrostatic compression
/// crushes at a compaction of `eps_cru` (0.0647 for K2000) instead of `sqrt(eps_cru)` (0.254),
/// with `D = (eps_v^p / eps_cru)^2` on the way, and METHOD.md's law gives `D = eps_cru` (0.065)
/// at that compaction.
#[test]
fn the_eps_cru_reading_crushes_at_the_crushing_strain_limit() {
    use rcsph_exchange::scene::CrushingStrain;
    let spec = k2000();
    let eps_cru = K2000_E / K2000_SC / 10000.0;
    let e = -0.45 / 3.0;
    let segs = [Segment::strain(3000, [e, e, e, 0.0, 0.0, 0.0])];
    let model = Model {
        crushing_strain: CrushingStrain::EpsCru,
        ..Model::default()
    };
    let step = 0.45 / 3000.0;
    let rows = drive(&dppc(spec.clone()), &model, 0.01, &segs);
    let mut crushed_at = None;
    for r in &rows {
        if r.flags & flag::CRUSHED == 0 {
            assert!(crushed_at.is_none(), "crushing is for ever");
            let d = (r.eps_v_p / eps_cru).powi(2);
            assert!((r.damage_compression - d).abs() < 1e-12);
        } else if crushed_at.is_none() {
            crushed_at = Some(r.step);
            assert!(r.eps_v_p <= -eps_cru && r.eps_v_p > -eps_cru - 3.0 * step);
            assert_eq!(r.stress, [0.0; 6]);
        }
    }
    let at = crushed_at.expect("crushes during the compression");
    // METHOD.md's law on the same path crushes later, at sqrt(eps_cru).
    let method = drive(&dppc(spec), &Model::default(), 0.01, &segs);
    let m_at = method
        .iter()
        .find(|r| r.flags & flag::CRUSHED != 0)
        .unwrap();
    assert!(m_at.eps_v_p <= -eps_cru.sqrt(), "{}", m_at.eps_v_p);
    assert!(m_at.step > 3 * at, "{} against {at}", m_at.step);
    let at_limit = method.iter().find(|r| r.eps_v_p <= -eps_cru).unwrap();
    assert!(
        (at_limit.damage_compression - eps_cru).abs() < 0.01,
        "{}",
        at_limit.damage_compression
    );
}

/// A property of METHOD.md's reading, pinned so that a change to it is deliberate: the squared
/// law `D = (eps_v^p)^2 / eps_cru` does not see the sign of `eps_v^p`, so a particle that has
/// touched the cap once and then opens (the apex flow of a crack is dilatant) is counted as
/// crushed with a positive plastic volume. Every crushed particle of the 16.7 mm K2000 beam
/// with the orthotropic reading was of this kind (docs/validation.md, "Why the finer beam runs
/// away", item 6). The crack reading (the default, docs/model.md 9.12) cuts the opening's
/// tension before the cone flows at its apex, so the same path never crushes.
#[test]
fn dilatancy_after_cap_onset_counts_as_crushing_except_in_the_crack_reading() {
    let eps_cru = K2000_E / K2000_SC / 10000.0;
    let segs = [
        // Hydrostatic compression to eps_v = -2e-3, past the cap at I1 = -1.25 sc (-1.28e-3).
        Segment::strain(200, [-2e-3 / 3.0, -2e-3 / 3.0, -2e-3 / 3.0, 0.0, 0.0, 0.0]),
        // Then hydrostatic opening to eps_v = +0.9.
        Segment::strain(3000, [0.3, 0.3, 0.3, 0.0, 0.0, 0.0]),
    ];
    for tension_damage in [TensionDamage::Orthotropic, TensionDamage::Crack] {
        let rows = drive(
            &dppc(k2000()),
            &switches(true, true, tension_damage),
            0.01,
            &segs,
        );
        let onset = rows
            .iter()
            .find(|r| r.eps_v_p < 0.0)
            .expect("the cap yields");
        assert!(onset.step <= 200 && onset.flags & flag::CRUSHED == 0);
        let crushed = rows.iter().find(|r| r.flags & flag::CRUSHED != 0);
        if tension_damage == TensionDamage::Crack {
            assert!(
                crushed.is_none(),
                "crack reading crushed by opening: {crushed:?}"
            );
            continue;
        }
        let crushed = crushed.expect("crushed by opening");
        assert!(
            crushed.step > 200,
            "crushed while opening, step {}",
            crushed.step
        );
        assert!(
            crushed.eps_v_p >= eps_cru.sqrt() && crushed.strain[0] > 0.0,
            "eps_v_p {} at crushing",
            crushed.eps_v_p
        );
    }
}

/// Uniaxial tension of the S800 mortar at particle size `dx`: returns the rows.
fn tension(dx: f64, model: &Model, scale: f64) -> Vec<Row> {
    let spec = s800();
    let eps_crc = 2.0 * spec.fracture_energy / (spec.tensile_strength * dx);
    let mut p = Point::from_spec(&dppc(spec), model, scale, dx);
    let mut rows = vec![p.row()];
    p.run_segment(&Segment::uniaxial_x(3000, 1.2 * eps_crc), &mut rows)
        .unwrap();
    rows
}

#[test]
fn uniaxial_tension_softens_linearly_and_dissipates_g_f_per_crack_area() {
    let st = S800_ST;
    let eps_0 = st / S800_E;
    for dx in [0.005, 0.01] {
        for reading in [
            TensionDamage::Scalar,
            TensionDamage::Orthotropic,
            TensionDamage::Crack,
        ] {
            let rows = tension(dx, &switches(true, true, reading), 1.0);
            let eps_crc = 2.0 * 50.0 / (st * dx);
            let peak = rows.iter().map(|r| r.stress[0]).fold(f64::MIN, f64::max);
            assert!(
                peak <= st * (1.0 + 1e-9) && peak > st * (1.0 - 2e-3),
                "peak {peak}"
            );
            for r in &rows {
                let e = r.strain[0];
                let want = if e <= eps_0 {
                    S800_E * e
                } else if e < eps_crc {
                    st * (eps_crc - e) / (eps_crc - eps_0)
                } else {
                    0.0
                };
                assert!(
                    (r.stress[0] - want).abs() < 1e-6 * st,
                    "dx {dx} {reading:?} eps {e}: {} vs {want}",
                    r.stress[0]
                );
                if e > eps_0 * 1.01 {
                    assert!(r.flags & flag::CRACKED != 0);
                }
            }
            let g = rows.last().unwrap().dissipated * dx;
            assert!(
                (g / 50.0 - 1.0).abs() < 0.02,
                "dx {dx} {reading:?}: dissipated x dx = {g} J/m^2"
            );
            println!("dx {dx} {reading:?}: dissipated x dx = {g:.4} J/m^2 (G_f 50)");
        }
    }
}

#[test]
fn biaxial_tension_cracks_and_softens() {
    // The cone caps equal biaxial tension below st; the onset "cone yields with I1 > 0"
    // (docs/model.md) still cracks it, and both directions soften to zero (the orthotropic and
    // the crack readings).
    let spec = k2000();
    let dx = 0.01;
    let eps_crc = 2.0 * 50.0 / (K2000_ST * dx);
    let seg = Segment {
        steps: 2000,
        strain: [1.2 * eps_crc, 1.2 * eps_crc, 0.0, 0.0, 0.0, 0.0],
        free: [false, false, true, true, true, true],
        rotation: [0.0; 3],
        duration: 0.0,
    };
    for reading in [TensionDamage::Orthotropic, TensionDamage::Crack] {
        let model = switches(true, true, reading);
        let rows = drive(&dppc(spec.clone()), &model, dx, &[seg]);
        let a = (K2000_SC - K2000_ST) / (3f64.sqrt() * (K2000_SC + K2000_ST));
        let cap = K2000_ST * (a + 1.0 / 3f64.sqrt()) / (2.0 * a + 1.0 / 3f64.sqrt());
        let peak = rows.iter().map(|r| r.stress[0]).fold(f64::MIN, f64::max);
        assert!(
            peak <= cap * (1.0 + 1e-9) && peak > 0.99 * cap,
            "{peak} vs {cap}"
        );
        let last = rows.last().unwrap();
        assert!(last.flags & flag::CRACKED != 0);
        if reading == TensionDamage::Crack {
            // No tension is left; the last cut along x leaves its Poisson share as a little
            // compression across the y crack, which a crack carries (-8.6 kPa, 0.3 % of st).
            assert!(
                last.stress[0] < 1e-9 * K2000_ST
                    && last.stress[1] < 1e-9 * K2000_ST
                    && last.stress[0].min(last.stress[1]) > -0.01 * K2000_ST,
                "{:?}",
                last.stress
            );
        } else {
            assert!(
                last.stress[0].abs() < 1e-9 * K2000_ST && last.stress[1].abs() < 1e-9 * K2000_ST
            );
        }
    }
}

#[test]
fn scale_stretches_the_stress_axis_only() {
    let model = Model::default();
    let (a, b) = (tension(0.005, &model, 1.0), tension(0.005, &model, 1.7));
    assert_eq!(a.len(), b.len());
    for (ra, rb) in a.iter().zip(&b) {
        // Same strains (the strain at the peak and the crack-band strain do not move)...
        assert!((ra.strain[0] - rb.strain[0]).abs() < 1e-15);
        // ...stresses and energies times the scale.
        assert!((rb.stress[0] - 1.7 * ra.stress[0]).abs() < 1e-6 * S800_ST);
        assert!((rb.dissipated - 1.7 * ra.dissipated).abs() < 1e-6 * ra.dissipated.max(1.0));
    }
}
