//! Objectivity: a rigid rotation of a stressed particle rotates its stress and creates none.
//! The Jaumann update `sigma + (W sigma - sigma W) dt` is first order, so the error against
//! `R sigma R^T` must halve as the same rotation is split into twice the steps.

mod materials_common;
use materials_common::*;
use nalgebra::{Rotation3, Vector3};
use rcsph_exchange::scene::{MaterialSpec, Model};
use rcsph_exchange::tensor::{from_matrix, to_matrix, Sym6};
use rcsph_solve::material_point::{Point, Segment};

/// Pre-strains a point elastically, then spins it by `theta` (rotation vector) in `n` steps.
/// Returns the relative error against the exactly rotated stress and the dissipated energy.
fn rotation_error(spec: &MaterialSpec, pre: Sym6, theta: [f64; 3], n: usize) -> (f64, f64) {
    let mut p = Point::from_spec(spec, &Model::default(), 1.0, 0.01);
    let mut rows = Vec::new();
    p.run_segment(&Segment::strain(1, pre), &mut rows).unwrap();
    let s0 = p.stress;
    let d0 = p.dissipated;
    let seg = Segment {
        steps: n,
        strain: [0.0; 6],
        free: [false; 6],
        rotation: theta,
        duration: 0.0,
    };
    p.run_segment(&seg, &mut rows).unwrap();
    let r = Rotation3::from_scaled_axis(Vector3::from(theta)).into_inner();
    let want = from_matrix(&(r * to_matrix(&s0) * r.transpose()));
    let err = (to_matrix(&p.stress) - to_matrix(&want)).norm() / to_matrix(&s0).norm();
    (err, p.dissipated - d0)
}

#[test]
fn rigid_rotation_rotates_the_stress_with_first_order_convergence() {
    let theta = [0.3, -0.4, 0.6];
    let cases = [
        // Concrete in a compressive, elastic state (inside cone and cap, no crack).
        (dppc(k2000()), [-4e-4, -1e-4, -2e-4, 1e-4, -0.5e-4, 0.8e-4]),
        (
            MaterialSpec::VonMises(steel()),
            [1e-3, -4e-4, 2e-4, 3e-4, -2e-4, 1e-4],
        ),
    ];
    for (spec, pre) in cases {
        let errs: Vec<f64> = [100, 200, 400, 800]
            .iter()
            .map(|&n| {
                let (e, d) = rotation_error(&spec, pre, theta, n);
                assert_eq!(d, 0.0, "a rigid rotation dissipates nothing");
                e
            })
            .collect();
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (order - 1.0).abs() < 0.1,
                "{} errors {errs:?}",
                spec.model_name()
            );
        }
        assert!(errs[3] < 2e-3, "{errs:?}");
    }
}

#[test]
fn spinning_an_unstressed_particle_creates_no_stress() {
    for spec in [dppc(k2000()), MaterialSpec::VonMises(steel())] {
        let mut p = Point::from_spec(&spec, &Model::default(), 1.0, 0.01);
        let mut rows = Vec::new();
        p.run_segment(
            &Segment {
                steps: 50,
                strain: [0.0; 6],
                free: [false; 6],
                rotation: [1.0, 2.0, -0.5],
                duration: 0.0,
            },
            &mut rows,
        )
        .unwrap();
        assert_eq!(p.stress, [0.0; 6]);
        assert_eq!(p.dissipated, 0.0);
    }
}
