//! von Mises steel on one material point (METHOD.md section 5): yield at fy, hardening slope,
//! elastic unloading, and a rotated multiaxial path that stays on the J2 surface.

mod materials_common;
use materials_common::*;
use rcsph_exchange::scene::{MaterialSpec, Model};
use rcsph_solve::material_point::{Point, Segment};

const E: f64 = 202e9;
const FY: f64 = 366e6;

#[test]
fn uniaxial_stress_yields_at_fy_hardens_with_e_h_over_e_plus_h_and_unloads_elastically() {
    let h = E / 100.0;
    let tangent = E * h / (E + h);
    let mut p = Point::from_spec(
        &MaterialSpec::VonMises(steel()),
        &Model::default(),
        1.0,
        0.01,
    );
    let mut rows = vec![p.row()];
    p.run_segment(&Segment::uniaxial_x(400, 2e-2), &mut rows)
        .unwrap();
    let loaded = rows.len();
    p.run_segment(&Segment::uniaxial_x(100, -5e-3), &mut rows)
        .unwrap();
    let eps_y = FY / E;
    let mut hardening_rows = 0;
    for r in &rows[..loaded] {
        assert!(r.stress[1].abs() < 1e-9 * FY && r.stress[2].abs() < 1e-9 * FY);
        let e = r.strain[0];
        // Elastic up to fy, then the bilinear line through (fy/E, fy) with the tangent.
        let want = if e <= eps_y {
            E * e
        } else {
            FY + tangent * (e - eps_y)
        };
        assert!(
            (r.stress[0] - want).abs() < 1e-9 * FY,
            "eps {e}: {} vs {want}",
            r.stress[0]
        );
        if e > eps_y {
            hardening_rows += 1;
            // H is the plastic modulus: sigma = fy + H eps_p, eps_p the axial plastic strain.
            assert!((r.stress[0] - FY - h * r.plastic_strain).abs() < 1e-9 * FY);
        }
    }
    assert!(hardening_rows > 350);
    // Unloading: slope E and no plastic flow until the stress has dropped by twice the flow
    // stress (reverse yield, which this 5e-3 reversal passes).
    let top = rows[loaded - 1];
    let reverse_yield = 2.0 * (FY + h * top.plastic_strain);
    for r in &rows[loaded..] {
        let ds = top.stress[0] - r.stress[0];
        if ds < reverse_yield * (1.0 - 1e-6) {
            assert!(
                ((r.stress[0] - top.stress[0]) - E * (r.strain[0] - top.strain[0])).abs()
                    < 1e-6 * FY
            );
            assert_eq!(r.plastic_strain, top.plastic_strain);
        }
    }
}

#[test]
fn rotated_multiaxial_path_returns_to_the_j2_surface() {
    let h = E / 100.0;
    let mut p = Point::from_spec(
        &MaterialSpec::VonMises(steel()),
        &Model::default(),
        1.0,
        0.01,
    );
    let mut rows = vec![p.row()];
    let segs = [
        Segment {
            steps: 300,
            strain: [4e-3, -1e-3, 2e-3, 3e-3, -2e-3, 1e-3],
            free: [false; 6],
            rotation: [0.3, -0.5, 0.8],
            duration: 0.0,
        },
        Segment {
            steps: 300,
            strain: [-6e-3, 3e-3, 0.0, -1e-3, 4e-3, 2e-3],
            free: [false; 6],
            rotation: [-0.7, 0.2, 0.4],
            duration: 0.0,
        },
    ];
    for s in &segs {
        p.run_segment(s, &mut rows).unwrap();
    }
    let mut on_surface = 0;
    for w in rows.windows(2) {
        let q = (3.0f64).sqrt() * w[1].sqrt_j2;
        let flow = FY + h * w[1].plastic_strain;
        assert!(q <= flow * (1.0 + 1e-12));
        if w[1].plastic_strain > w[0].plastic_strain {
            assert!((q - flow).abs() < 1e-9 * FY, "{q} vs {flow}");
            on_surface += 1;
            assert!(w[1].dissipated > w[0].dissipated);
        }
    }
    assert!(on_surface > 400, "{on_surface}");
}
