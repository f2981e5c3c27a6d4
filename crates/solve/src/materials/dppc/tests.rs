//! Unit tests of the DPPC return map, history and damage on single steps.

use super::*;
use nalgebra::Matrix3;
use rcsph_exchange::tensor::{ddot, principal_frame, principal_values, to_matrix};

const SC: f64 = 31.68e6;
const ST: f64 = 3.16e6;

/// K2000 concrete (paper Table 2).
pub fn k2000() -> DppcParams {
    DppcParams {
        density: 2350.0,
        youngs_modulus: 20.5e9,
        poisson_ratio: 0.17,
        compressive_strength: SC,
        tensile_strength: ST,
        fracture_energy: 50.0,
        hardening_modulus: 0.0,
        cap_factor: 2.5,
        cap_initial: 1.25,
        interlock_strength: 5.628e6,
        aggregate_size: 0.02,
    }
}

fn all_on() -> Switches {
    Switches {
        cap: true,
        compression_damage: true,
        crushing: CrushingStrain::SqrtEpsCru,
        tension: Some(Reading::Scalar),
        track_opening: false,
    }
}

/// Every switch on, with the given tension-damage reading.
fn with_reading(reading: Reading) -> Switches {
    Switches {
        tension: Some(reading),
        ..all_on()
    }
}

fn step(deps: Sym6, strain: Sym6) -> StrainStep {
    StrainStep {
        deps,
        spin: Matrix3::zeros(),
        strain,
        dx: 0.01,
        dt: 1e-6,
    }
}

/// Deterministic pseudo-random numbers in [-1, 1) (no test depends on a seed being lucky: the
/// loops assert on every sample).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

#[test]
fn every_return_lands_on_its_surface() {
    let mut rng = Lcg(7);
    let mut seen = std::collections::BTreeMap::new();
    for h in [0.0, 5e9] {
        let m = Dppc::new(
            &DppcParams {
                hardening_modulus: h,
                ..k2000()
            },
            &all_on(),
        );
        let cone = m.cone();
        let cap = m.cap().unwrap();
        for i in 0..20000 {
            let kappa = if i % 2 == 0 { 0.0 } else { 1e-3 };
            let ev = [0.0, -0.05, 0.02][i % 3];
            let p = 15e6 * rng.next() - 5e6;
            let size = 30e6 * rng.next().powi(2);
            let dev = [
                rng.next(),
                rng.next(),
                rng.next(),
                rng.next(),
                rng.next(),
                rng.next(),
            ]
            .map(|v| size * v);
            let d = deviator(&dev);
            let trial = [d[0] + p, d[1] + p, d[2] + p, d[3], d[4], d[5]];
            let c = m.correct(&trial, kappa, ev);
            let i1 = trace(&c.sigma_bar);
            let sj = j2(&c.sigma_bar).sqrt();
            let f_dp = cone.f(i1, sj, c.kappa);
            let f_pc = cap.f(i1, c.eps_v_p);
            let tol = 1e-9 * SC;
            *seen.entry(format!("{:?}", c.surface)).or_insert(0) += 1;
            match c.surface {
                Surface::Elastic => assert!(f_dp <= tol && f_pc <= tol),
                Surface::Cone => assert!(f_dp.abs() < tol && f_pc <= tol && sj > 0.0),
                Surface::Apex => {
                    assert!(sj < 1e-9 && f_dp.abs() < tol);
                    assert!((i1 - cone.apex_i1(c.kappa)).abs() < tol);
                }
                Surface::Cap => {
                    assert!(f_pc.abs() < tol && f_dp <= tol, "{f_pc} {f_dp}");
                    // The cap changes I1 only: the deviator is the trial's, to rounding.
                    let (a, b) = (deviator(&c.sigma_bar), deviator(&trial));
                    for k in 0..6 {
                        assert!((a[k] - b[k]).abs() < 1e-12 * SC);
                    }
                    assert_eq!(c.kappa, kappa);
                    assert!(c.eps_v_p < ev);
                }
                Surface::Corner => {
                    assert!(f_pc.abs() < tol && f_dp.abs() < tol, "{f_pc} {f_dp}");
                    assert!(c.kappa > kappa && sj > 0.0);
                }
            }
            // Plastic flow never softens the hardening variable.
            assert!(c.kappa >= kappa);
        }
    }
    // The sample reaches every branch.
    for s in ["Elastic", "Cone", "Apex", "Cap", "Corner"] {
        assert!(seen.get(s).copied().unwrap_or(0) > 50, "{s}: {seen:?}");
    }
}

#[test]
fn cone_return_is_associated_in_stress_space() {
    // Closest-point property of an associated return: sigma_trial - sigma is C : (alpha I +
    // s/(2 sqrt J2)) dlambda, i.e. its deviator is parallel to s and its trace is 9 K alpha
    // dlambda for the dlambda that shrank sqrt(J2) by mu dlambda.
    let m = Dppc::new(&k2000(), &Switches::cone_only());
    let trial = [-10e6, 25e6, 5e6, 12e6, -3e6, 4e6];
    let c = m.correct(&trial, 0.0, 0.0);
    assert_eq!(c.surface, Surface::Cone);
    let dl = (j2(&trial).sqrt() - j2(&c.sigma_bar).sqrt()) / m.mu;
    let d_i1 = trace(&trial) - trace(&c.sigma_bar);
    assert!((d_i1 - 9.0 * m.bulk * m.cone.alpha * dl).abs() < 1e-9 * SC);
    let (st, sn) = (deviator(&trial), deviator(&c.sigma_bar));
    let ratio = j2(&c.sigma_bar).sqrt() / j2(&trial).sqrt();
    for k in 0..6 {
        assert!((sn[k] - ratio * st[k]).abs() < 1e-9 * SC);
    }
}

#[test]
fn unloading_from_a_plastic_state_is_elastic() {
    for sw in [Switches::cone_only(), all_on()] {
        let m = Dppc::new(&k2000(), &sw);
        let mut h = vec![0.0; m.history_len()];
        m.init_history(&mut h);
        let mut s = [0.0; 6];
        let mut strain = [0.0; 6];
        // Confined shear that yields on the cone.
        let load = [-2e-5, -2e-5, -2e-5, 2e-4, 0.0, 0.0];
        for _ in 0..10 {
            for k in 0..6 {
                strain[k] += load[k];
            }
            m.update(&mut s, &mut h, &step(load, strain));
        }
        assert!(h[KAPPA] > 0.0, "the loading must be plastic");
        let before = h.clone();
        let s0 = s;
        let back = load.map(|v| -0.3 * v);
        for k in 0..6 {
            strain[k] += back[k];
        }
        let d = m.update(&mut s, &mut h, &step(back, strain));
        // The effective stress takes the elastic increment; the Cauchy stress is it under the
        // unchanged damage.
        let inc = hooke(m.lambda, m.mu, &back);
        for k in 0..6 {
            assert!(
                (h[k] - before[k] - inc[k]).abs() < 1e-6,
                "{k}: {} vs {}",
                h[k] - before[k],
                inc[k]
            );
        }
        let phi = if sw.tension.is_some() {
            s0[3] / before[3]
        } else {
            1.0
        };
        assert!(phi > 0.0 && phi <= 1.0);
        for k in 0..6 {
            assert!((s[k] - phi * h[k]).abs() < 1e-6 * SC);
        }
        assert_eq!(d, 0.0);
        assert_eq!(
            &h[6..],
            &before[6..],
            "no history but the stress may change on unloading"
        );
    }
}

#[test]
fn switched_off_parts_are_not_stored() {
    let n = |sw: Switches| Dppc::new(&k2000(), &sw).history_len();
    assert_eq!(n(Switches::cone_only()), 7);
    assert_eq!(
        n(Switches {
            cap: true,
            ..Switches::cone_only()
        }),
        8
    );
    // Compressive damage starts with cap yielding: without the cap it is not stored.
    assert_eq!(
        n(Switches {
            compression_damage: true,
            ..Switches::cone_only()
        }),
        7
    );
    assert_eq!(
        n(Switches {
            cap: true,
            compression_damage: true,
            crushing: CrushingStrain::SqrtEpsCru,
            tension: None,
            track_opening: false,
        }),
        10
    );
    assert_eq!(
        n(Switches {
            tension: Some(Reading::Scalar),
            ..Switches::cone_only()
        }),
        11
    );
    assert_eq!(n(all_on()), 13);
    // Tracked crack openings: three more, for the crack reading only.
    let tracked = |reading| Switches {
        track_opening: true,
        ..with_reading(reading)
    };
    assert_eq!(n(tracked(Reading::Crack)), 16);
    assert_eq!(n(tracked(Reading::Scalar)), 13);
    // The fixed crack keeps its two first axes and, always, its openings: nine more.
    assert_eq!(n(with_reading(Reading::FixedCrack)), 22);
    assert_eq!(n(tracked(Reading::FixedCrack)), 22);
    // Without the cap, hydrostatic compression stays elastic at any pressure.
    let m = Dppc::new(&k2000(), &Switches::cone_only());
    let c = m.correct(&[-1e9, -1e9, -1e9, 0.0, 0.0, 0.0], 0.0, 0.0);
    assert_eq!(c.surface, Surface::Elastic);
}

#[test]
fn crushed_particle_carries_no_stress_for_ever() {
    let m = Dppc::new(&k2000(), &all_on());
    let mut h = vec![0.0; m.history_len()];
    let mut s = [0.0; 6];
    let mut strain = [0.0; 6];
    let de = [-5e-3; 3];
    let mut crushed_at = None;
    for i in 0..200 {
        let deps = [de[0], de[1], de[2], 0.0, 0.0, 0.0];
        for k in 0..3 {
            strain[k] += deps[k];
        }
        m.update(&mut s, &mut h, &step(deps, strain));
        let rep = m.report(&h);
        if rep.flags & flag::CRUSHED != 0 {
            crushed_at.get_or_insert(i);
            assert_eq!(s, [0.0; 6]);
            assert_eq!(rep.damage_compression, 1.0);
        }
    }
    assert!(crushed_at.is_some());
    // Any later deformation, including unloading and tension, leaves it stress-free.
    for deps in [
        [1e-2, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 3e-3, 1e-3, 0.0],
        [-1e-2; 6],
    ] {
        assert_eq!(m.update(&mut s, &mut h, &step(deps, strain)), 0.0);
        assert_eq!(s, [0.0; 6]);
    }
}

#[test]
fn damaged_stress_is_the_scaled_effective_stress() {
    // Scalar reading: sigma = phi_t phi_c^2 sigma_bar, checked on a state with both damages.
    let m = Dppc::new(&k2000(), &all_on());
    let mut h = vec![0.0; m.history_len()];
    let sb = [1e6, -2e6, 0.5e6, 0.3e6, 0.0, 0.1e6];
    h[..6].copy_from_slice(&sb);
    let (kc, kt) = (m.layout.damage_c.unwrap(), m.layout.damage_t.unwrap());
    h[kc] = 0.25;
    h[kt] = 0.5;
    h[kt + 1] = 0.2;
    let sigma = m.cauchy(&sb, &h, &[0.0; 6]);
    for k in 0..6 {
        assert!((sigma[k] - 0.75 * 0.5 * 0.8 * sb[k]).abs() < 1e-9);
    }
    let rep = m.report(&h);
    assert!((rep.damage_tension - (1.0 - 0.5 * 0.8)).abs() < 1e-15);
    // Orthotropic: only the tensile principal values shrink.
    let m = Dppc::new(
        &k2000(),
        &Switches {
            tension: Some(Reading::Orthotropic),
            ..all_on()
        },
    );
    let (kc, kt) = (m.layout.damage_c.unwrap(), m.layout.damage_t.unwrap());
    let mut h = vec![0.0; m.history_len()];
    h[kc] = 0.0;
    h[kt] = 0.5;
    // Strain coaxial with sigma_bar: only the largest (tensile) principal value shrinks.
    let sigma = m.cauchy(&sb, &h, &sb.map(|v| v / 20e9));
    let (pb, ps) = (principal_values(&sb), principal_values(&sigma));
    assert!(
        (ps[2] - 0.5 * pb[2]).abs() < 1e-6 && (ps[0] - pb[0]).abs() < 1e-6,
        "{pb:?} {ps:?}"
    );
}

#[test]
fn stress_work_is_stored_plus_dissipated_energy() {
    // Energy balance of a path that yields on the cone, cracks, softens and crushes nothing:
    // the stress work (trapezoidal) equals the stored energy sigma : C^-1 : sigma_bar / 2 plus
    // the dissipated energy, to first order in the step.
    for sw in [Switches::cone_only(), all_on()] {
        let m = Dppc::new(&k2000(), &sw);
        let mut h = vec![0.0; m.history_len()];
        let mut s = [0.0; 6];
        let mut strain = [0.0; 6];
        let (mut work, mut dissipated) = (0.0, 0.0);
        let legs: [(Sym6, usize); 3] = [
            ([1e-3, -2e-4, -2e-4, 5e-4, 0.0, 0.0], 4000),
            ([-1.5e-3, 0.0, 0.0, -5e-4, 3e-4, 0.0], 4000),
            ([4e-3, 1e-3, 0.0, 0.0, 0.0, 1e-3], 4000),
        ];
        for (total, n) in legs {
            let deps = total.map(|v| v / n as f64);
            for _ in 0..n {
                for k in 0..6 {
                    strain[k] += deps[k];
                }
                let s0 = s;
                dissipated += m.update(&mut s, &mut h, &step(deps, strain));
                let mid = [0, 1, 2, 3, 4, 5].map(|k| 0.5 * (s0[k] + s[k]));
                work += ddot(&mid, &deps);
            }
        }
        let stored = m.stored_energy(&s, &h);
        assert!(
            dissipated > 0.5 * work,
            "the path is mostly inelastic: {dissipated} of {work}"
        );
        assert!(
            (work - stored - dissipated).abs() < 2e-3 * work,
            "{sw:?}: work {work}, stored {stored}, dissipated {dissipated}"
        );
        if sw.tension.is_some() {
            assert!(m.report(&h).damage_tension > 0.5);
        }
    }
}

/// Deviation 9.9 (docs/model.md): tensile damage grows only in a step where the tensile strength
/// is reached. A cracked particle whose total strain across some direction exceeds `st/E` (an
/// earlier opening, or cone dilatancy) while its effective stress there is well below `st`
/// keeps its damage; METHOD.md's rule as first implemented ("cracked once, then damage follows
/// the strain") would have raised it at once.
#[test]
fn tensile_damage_grows_only_at_the_tensile_strength() {
    let m = Dppc::new(&k2000(), &all_on());
    let mut h = vec![0.0; m.history_len()];
    m.init_history(&mut h);
    let flags = m.layout.flags.unwrap();
    let dt = m.layout.damage_t.unwrap();
    h[flags] = flag::CRACKED as f64;
    // Effective stress 1 MPa across y (a third of st), total strain 1e-3 across y (6.5 st/E).
    h[SIGMA_BAR + 1] = 1e6;
    let strain = [0.0, 1e-3, 0.0, 0.0, 0.0, 0.0];
    let mut s = [0.0; 6];
    m.update(&mut s, &mut h, &step([0.0; 6], strain));
    assert_eq!(&h[dt..dt + 3], &[0.0; 3], "below st: no damage growth");
    assert!((s[1] - 1e6).abs() < 1e-6, "{s:?}");
    // Pulled to the strength (a uniaxial trial beyond st returns to the cone in tension):
    // damage appears, from the total strain.
    let e = 20.5e9;
    let deps = [0.0, 3e6 / e, 0.0, 0.0, 0.0, 0.0];
    m.update(&mut s, &mut h, &step(deps, strain));
    let t = m.tension.unwrap();
    let want = t.loss(1e-3, 0.01);
    assert!(
        want > 0.2 && (h[dt] - want).abs() < 1e-12,
        "{:?} vs {want}",
        &h[dt..dt + 3]
    );
}

/// The second law at a material point: a crack opened in uniaxial strain (the lateral strains
/// held at zero, as neighbours hold a particle in a beam) may store at most the work done on it.
/// The scalar and crack readings do (no step dissipates negatively beyond round-off, next to nothing is stored
/// once cracked). The orthotropic and unilateral readings do not: the cone's associated flow
/// dilates the particle in every direction while the crack opens, the lateral confinement turns
/// that dilatancy into compressive effective stresses, and those readings keep compressive
/// stresses undamaged, so the particle ends up storing about 2.8 times the work done on it. In a
/// beam that energy comes back out as motion (docs/validation.md, "The material creates
/// energy"). This test pins that defect so that a fix shows up here.
#[test]
fn confined_crack_stores_no_more_than_its_work_in_the_scalar_and_crack_readings() {
    for reading in [
        Reading::Scalar,
        Reading::Crack,
        Reading::FixedCrack,
        Reading::Orthotropic,
        Reading::Unilateral,
    ] {
        let m = Dppc::new(&k2000(), &with_reading(reading));
        let mut h = vec![0.0; m.history_len()];
        let (mut s, mut strain) = ([0.0; 6], [0.0; 6]);
        let (mut work, mut negative) = (0.0, 0.0f64);
        let n = 4000;
        let deps = [6e-3 / n as f64, 0.0, 0.0, 0.0, 0.0, 0.0];
        for _ in 0..n {
            strain[0] += deps[0];
            let s0 = s;
            let d = m.update(&mut s, &mut h, &step(deps, strain));
            negative = negative.min(d);
            work += 0.5 * (s0[0] + s[0]) * deps[0];
        }
        let stored = m.stored_energy(&s, &h);
        println!(
            "{reading:?}: stored {stored:.0} of {work:.0} J/m^3, lateral {:.3e}",
            s[1]
        );
        assert!(
            m.report(&h).damage_tension >= 1.0,
            "{reading:?}: fully cracked"
        );
        match reading {
            Reading::Scalar | Reading::Crack | Reading::FixedCrack => assert!(
                stored <= 0.02 * work && negative >= -1e-9 * work && s[1].abs() < 0.2 * ST,
                "{reading:?}: stored {stored} of {work}, lateral {}, most negative step {negative}",
                s[1]
            ),
            _ => assert!(
                stored > 2.0 * work && negative < 0.0 && s[1] < -0.5 * SC,
                "{reading:?}: the known defect is gone (stored {stored} J/m^3 of the work {work}, \
                 lateral stress {}): update this test and docs/validation.md",
                s[1]
            ),
        }
    }
}

/// The same law along a random strain walk (200 000 small steps biased to open in x, lateral and
/// shear strains wandering, the direction reversed every 20 000 steps, so cracks open, close
/// and are sheared under compression): the scalar and crack readings never return a negative
/// dissipation beyond round-off (1e-9 of the work), and stress work = stored + dissipated to 1 %. The orthotropic reading's
/// compressive-side returns of cracked particles do (pinned, docs/validation.md).
#[test]
fn no_step_of_a_random_walk_dissipates_negatively_in_the_scalar_and_crack_readings() {
    for (reading, track_opening) in [
        (Reading::Scalar, false),
        (Reading::Crack, false),
        (Reading::Crack, true),
        (Reading::FixedCrack, false),
        (Reading::FixedCrack, true),
        (Reading::Orthotropic, false),
    ] {
        let sw = Switches {
            track_opening,
            ..with_reading(reading)
        };
        let m = Dppc::new(&k2000(), &sw);
        let mut h = vec![0.0; m.history_len()];
        let (mut s, mut strain) = ([0.0; 6], [0.0; 6]);
        let mut rng = Lcg(3);
        let (mut work, mut dissipated, mut negative) = (0.0, 0.0, 0.0);
        for i in 0..200_000 {
            let mut deps = [
                2e-6 + 4e-6 * rng.next(),
                4e-6 * rng.next(),
                4e-6 * rng.next(),
                3e-6 * rng.next(),
                3e-6 * rng.next(),
                3e-6 * rng.next(),
            ];
            if (i / 20_000) % 2 == 1 {
                deps = deps.map(|v| -v);
            }
            for k in 0..6 {
                strain[k] += deps[k];
            }
            let s0 = s;
            let d = m.update(&mut s, &mut h, &step(deps, strain));
            dissipated += d;
            if d < 0.0 {
                negative += d;
            }
            let mid = [0, 1, 2, 3, 4, 5].map(|k| 0.5 * (s0[k] + s[k]));
            work += ddot(&mid, &deps);
        }
        let stored = m.stored_energy(&s, &h);
        if reading == Reading::Orthotropic {
            assert!(
                negative < -1e5,
                "{reading:?}: the known defect is gone: {negative}"
            );
        } else {
            // Each flow is read at its own end stress (docs/model.md 9.17), tracked openings
            // included (-4e-8 of the work when the whole step was read at its end stress).
            let tol = 1e-9;
            assert!(
                negative > -tol * work,
                "{reading:?} (track_opening {track_opening}): {negative} of {work}"
            );
            assert!(
                (work - stored - dissipated).abs() < 1e-2 * work,
                "{reading:?}: work {work}, stored {stored}, dissipated {dissipated}"
            );
        }
    }
}

/// `model.crack_closure = "opening"` (docs/model.md 9.15): a crack opened in uniaxial strain
/// (lateral strains held at zero) and then unloaded carries no compression while it is still
/// open, where the crack reading without it is in stiff compression as soon as the strain
/// decreases; once the strain has come back past the opening both carry compression as intact
/// concrete. Along the way no step dissipates negatively and stress work = stored + dissipated.
#[test]
fn an_open_crack_carries_no_compression_until_its_opening_is_taken_back() {
    let m_of = |track_opening| {
        let sw = Switches {
            track_opening,
            ..with_reading(Reading::Crack)
        };
        Dppc::new(&k2000(), &sw)
    };
    // (stress at the half-way point of the unloading, at the end, work, stored + dissipated,
    // most negative step)
    let run = |m: &Dppc| {
        let mut h = vec![0.0; m.history_len()];
        let (mut s, mut strain) = ([0.0; 6], [0.0; 6]);
        let (mut work, mut dissipated, mut negative) = (0.0, 0.0, 0.0f64);
        let mut half = [0.0; 6];
        let n = 3000;
        // Open to 6e-3 (eps_crc = 3.2e-3 at dx = 10 mm: fully cracked), back to 3e-3, then on to
        // -1e-3.
        for i in 0..3 * n {
            let de = if i < n { 6e-3 } else { -3.5e-3 } / n as f64;
            let deps = [de, 0.0, 0.0, 0.0, 0.0, 0.0];
            strain[0] += de;
            let s0 = s;
            let d = m.update(&mut s, &mut h, &step(deps, strain));
            dissipated += d;
            negative = negative.min(d);
            work += 0.5 * (s0[0] + s[0]) * de;
            if i == n + n * 6 / 7 {
                half = s;
            }
        }
        (
            half,
            s,
            work,
            m.stored_energy(&s, &h) + dissipated,
            negative,
        )
    };
    let (open_half, open_end, w, sd, neg) = run(&m_of(true));
    let (imm_half, imm_end, wi, sdi, negi) = run(&m_of(false));
    // Half-way back (strain 3e-3) the tracked crack is still open: no normal stress.
    assert!(
        open_half[0].abs() < 1e-6 * ST,
        "open crack at 3e-3: {open_half:?}"
    );
    // Without tracking the same point is in compression of tens of MPa.
    assert!(
        imm_half[0] < -10e6,
        "immediate closure at 3e-3: {imm_half:?}"
    );
    // At -1e-3 the crack has closed: compression as intact concrete, E-like.
    assert!(open_end[0] < -10e6, "closed crack at -1e-3: {open_end:?}");
    for (name, work, sd, neg) in [("opening", w, sd, neg), ("immediate", wi, sdi, negi)] {
        assert!(neg > -1e-9 * work.abs(), "{name}: step dissipating {neg}");
        assert!(
            (work - sd).abs() < 1e-2 * work.abs(),
            "{name}: work {work}, stored + dissipated {sd}"
        );
    }
    assert!(imm_end[0] < -10e6, "closed crack at -1e-3: {imm_end:?}");
}

/// The crack reading's known defect (docs/model.md 9.16; pinned, like the orthotropic
/// reading's negative dissipation): its openings are plastic strains left where they were made
/// while the cuts act in the current principal frame of the strain. A crack opened by a strain
/// of 1 % along x (1e-4 across it, below cracking), then the same principal strains turned by 15
/// degrees about y (every principal strain stays at 1e-4 or more, tensile throughout): the
/// turned-away opening is strain the concrete no longer has, so the turn loads the cracked
/// concrete elastically, to a principal compression beyond the compressive strength, with a
/// shear in the strain frame that no cut sees. So do the immediate closure (the default),
/// which also puts a compression across the crack itself, and the ranked opening of
/// `crack_closure = "opening"`, which closes that one (its opening is kept by rank) but not
/// the rest. Work = stored + dissipated and no step negative in both: the energy is stored,
/// not made.
/// What the turning path of the next two tests leaves at a material point.
struct Turned {
    /// Least principal strain over the turn.
    least_strain: f64,
    stress: Sym6,
    /// Least principal stress at the end.
    least: f64,
    /// Largest shear and normal stress across the largest principal strain, in the strain frame.
    shear: f64,
    across: f64,
    work: f64,
    stored: f64,
    dissipated: f64,
    negative: f64,
    history: Vec<f64>,
}

/// A crack opened by a strain of 1 % along x (1e-4 across it, below cracking), then the same
/// principal strains turned by 15 degrees about y (every principal strain stays at 1e-4 or
/// more), in 500 + 500 steps, no spin.
fn turning_path(m: &Dppc) -> Turned {
    let (a, b, theta) = (1e-2, 1e-4, 15f64.to_radians());
    let (sn, cs) = theta.sin_cos();
    let opened = [a, b, b, 0.0, 0.0, 0.0];
    let turned = [
        a * cs * cs + b * sn * sn,
        b,
        a * sn * sn + b * cs * cs,
        0.0,
        0.0,
        (a - b) * sn * cs,
    ];
    let mut h = vec![0.0; m.history_len()];
    let (mut s, mut strain) = ([0.0; 6], [0.0f64; 6]);
    let (mut work, mut dissipated, mut negative) = (0.0, 0.0, 0.0f64);
    let mut least_strain = f64::INFINITY;
    let n = 500;
    for i in 0..2 * n {
        let (from, to) = if i < n {
            ([0.0; 6], opened)
        } else {
            (opened, turned)
        };
        let deps = [0, 1, 2, 3, 4, 5].map(|k| (to[k] - from[k]) / n as f64);
        for k in 0..6 {
            strain[k] += deps[k];
        }
        let s0 = s;
        let d = m.update(&mut s, &mut h, &step(deps, strain));
        dissipated += d;
        negative = negative.min(d);
        let mid = [0, 1, 2, 3, 4, 5].map(|k| 0.5 * (s0[k] + s[k]));
        work += ddot(&mid, &deps);
        if i >= n {
            least_strain = least_strain.min(principal_values(&strain)[0]);
        }
    }
    let (_, v) = principal_frame(&strain);
    let sf = v.transpose() * to_matrix(&s) * v;
    let t = Turned {
        least_strain,
        stress: s,
        least: principal_values(&s)[0],
        shear: sf[(0, 1)].abs().max(sf[(0, 2)].abs()).max(sf[(1, 2)].abs()),
        across: sf[(2, 2)],
        work,
        stored: m.stored_energy(&s, &h),
        dissipated,
        negative,
        history: h,
    };
    println!(
        "least principal strain {:e}, stress {:?}: least principal {:e}, shear in the strain \
         frame {:e}, normal across the crack {:e}; work {:e}, stored {:e}, dissipated {:e}, \
         most negative step {:e}",
        t.least_strain,
        t.stress,
        t.least,
        t.shear,
        t.across,
        t.work,
        t.stored,
        t.dissipated,
        t.negative
    );
    assert!(
        t.least_strain >= b * (1.0 - 1e-9),
        "the path stays tensile: {:e}",
        t.least_strain
    );
    t
}

/// The crack reading's known defect (docs/model.md 9.16; pinned, like the orthotropic
/// reading's negative dissipation): its openings are plastic strains left where they were made
/// while the cuts act in the current principal frame of the strain. On the turning path (a crack
/// opened along x, then the principal strains turned by 15 degrees, tensile throughout) the
/// turned-away opening is strain the concrete no longer has, so the turn loads the cracked
/// concrete elastically, to a principal compression beyond the compressive strength, with a
/// shear in the strain frame that no cut sees. So do the immediate closure (the default),
/// which also puts a compression across the crack itself, and the ranked opening of
/// `crack_closure = "opening"`, which closes that one (its opening is kept by rank) but not
/// the rest. Work = stored + dissipated and no step negative in both: the energy is stored,
/// not made. The fixed crack (next test) is the remedy.
#[test]
fn a_turning_strain_frame_loads_cracked_concrete_that_every_principal_strain_stretches() {
    for track_opening in [false, true] {
        let sw = Switches {
            track_opening,
            ..with_reading(Reading::Crack)
        };
        let t = turning_path(&Dppc::new(&k2000(), &sw));
        // Measured -35.3 / -32.9 MPa and 21.3 / 18.6 MPa (immediate / opening); across the
        // crack -7.7 MPa and 0.
        assert!(
            t.least < -SC,
            "{track_opening}: least principal stress {:e}",
            t.least
        );
        assert!(
            t.shear > 2.0 * ST,
            "{track_opening}: shear in the strain frame {:e}",
            t.shear
        );
        if track_opening {
            assert!(
                t.across.abs() < 1e-6 * ST,
                "opening: across the crack {:e}",
                t.across
            );
        } else {
            assert!(
                t.across < -ST,
                "immediate: normal stress across the crack {:e}",
                t.across
            );
        }
        assert!(
            (t.work - t.stored - t.dissipated).abs() < 1e-2 * t.work,
            "{track_opening}: work {}, stored {}, dissipated {}",
            t.work,
            t.stored,
            t.dissipated
        );
        assert!(
            t.negative > -1e-9 * t.work,
            "{track_opening}: step dissipating {}",
            t.negative
        );
    }
}

/// The fixed crack (docs/model.md 9.17) on the same turning path: its first crack keeps its
/// axis (x) and is fully open (d = 1 at 1 %); when the strain across it falls (1 % to 0.93 %) it
/// closes at zero stress (its opening is kept), and open (0.1 mm wide) it slides at its
/// interlock strength, 2.7 MPa; the turn's strain along the crack plane (7.7e-4 along the
/// turned z, beyond st/E) opens a second, orthogonal crack on axis z, cut to its softened
/// strength. Measured: least principal stress -2.95 MPa, every component below st (the shear
/// 2.75 MPa), against -35.3 MPa and 21.3 MPa of shear for the crack reading. Work = stored +
/// dissipated (1.923e4 against 1.925e4 J/m^3), no step negative. Setting `track_opening`
/// changes nothing: a fixed crack always keeps its opening.
#[test]
fn a_fixed_crack_keeps_its_axes_when_the_strain_frame_turns() {
    for track_opening in [true, false] {
        let sw = Switches {
            track_opening,
            ..with_reading(Reading::FixedCrack)
        };
        let m = Dppc::new(&k2000(), &sw);
        let t = turning_path(&m);
        let ax = m.layout.crack_axes.unwrap();
        let frame = crack::load(&t.history[ax..ax + crack::FRAME_LEN]).unwrap();
        assert!(
            (frame[(0, 0)].abs() - 1.0).abs() < 1e-12,
            "first crack across x: {frame}"
        );
        let k = m.layout.damage_t.unwrap();
        let d = &t.history[k..k + 3];
        assert!(d[0] == 1.0, "first crack fully open: {d:?}");
        let dz = if frame[(2, 1)].abs() > 0.5 {
            d[1]
        } else {
            d[2]
        };
        assert!(dz > 0.0 && dz < 1.0, "second crack along z: {d:?}");
        assert!(t.least > -ST, "least principal stress {:e}", t.least);
        assert!(t.stress.iter().all(|v| v.abs() < ST), "{:?}", t.stress);
        assert!(
            (t.work - t.stored - t.dissipated).abs() < 1e-2 * t.work,
            "work {}, stored {}, dissipated {}",
            t.work,
            t.stored,
            t.dissipated
        );
        assert!(
            t.negative > -1e-9 * t.work,
            "step dissipating {}",
            t.negative
        );
    }
}

/// A fixed crack turns with the material: a crack opened across x to half its strength
/// (uniaxial strain, lateral strains held), then the particle turned rigidly by 90 degrees about
/// z (spin steps, no strain increment; the strain co-rotated as the material-point driver does),
/// carries the rotated stress, its first axis now along y; pulled further along y it holds its
/// normal stress at the softened strength of that crack and the damage grows on it, not on a
/// new crack. An axis that did not turn would leave y intact, to be loaded to st.
#[test]
fn a_fixed_crack_turns_with_the_material() {
    let m = Dppc::new(&k2000(), &with_reading(Reading::FixedCrack));
    let t = Tension::new(20.5e9, ST, 50.0, Reading::FixedCrack);
    let mut h = vec![0.0; m.history_len()];
    let (mut s, mut strain) = ([0.0; 6], [0.0f64; 6]);
    let open_to = 0.5 * (t.eps_0 + t.eps_crc(0.01));
    let n = 400;
    for _ in 0..n {
        let deps = [open_to / n as f64, 0.0, 0.0, 0.0, 0.0, 0.0];
        strain[0] += deps[0];
        m.update(&mut s, &mut h, &step(deps, strain));
    }
    let k = m.layout.damage_t.unwrap();
    let d0 = h[k];
    assert!((d0 - 0.5).abs() < 0.01, "half-open crack across x: {d0}");
    let before = s;
    let w = std::f64::consts::FRAC_PI_2 / 1000.0;
    let spin = Matrix3::new(0.0, -w, 0.0, w, 0.0, 0.0, 0.0, 0.0, 0.0);
    for _ in 0..1000 {
        strain = crate::materials::rotate(&strain, &spin);
        let st = StrainStep {
            spin,
            ..step([0.0; 6], strain)
        };
        m.update(&mut s, &mut h, &st);
    }
    let ax = m.layout.crack_axes.unwrap();
    let frame = crack::load(&h[ax..ax + crack::FRAME_LEN]).unwrap();
    assert!(
        (frame[(1, 0)].abs() - 1.0).abs() < 1e-9,
        "axis 0 along y: {frame}"
    );
    assert!(
        (s[1] - before[0]).abs() < 0.01 * before[0].abs() && (s[0] - before[1]).abs() < 0.01 * ST,
        "rotated stress {s:?} from {before:?}"
    );
    for _ in 0..n {
        let deps = [0.0, 0.2 * open_to / n as f64, 0.0, 0.0, 0.0, 0.0];
        strain[1] += deps[1];
        m.update(&mut s, &mut h, &step(deps, strain));
        assert!(s[1] <= (1.0 - h[k]) * ST * 1.01 + 1e-6, "{s:?}, d {}", h[k]);
    }
    assert!(
        h[k] > d0 && h[k + 1] == 0.0 && h[k + 2] == 0.0,
        "{:?}",
        &h[k..k + 3]
    );
}

/// The history names match the layout for every combination of switches: one name a slot,
/// none empty or repeated, and `kappa` and `flags` where the model reads them. With every
/// switch on and the fixed crack, the 22 slots of the module doc's table in its order.
#[test]
fn history_names_follow_the_layout_for_every_switch() {
    let readings = [
        None,
        Some(Reading::Scalar),
        Some(Reading::Orthotropic),
        Some(Reading::Unilateral),
        Some(Reading::Crack),
        Some(Reading::FixedCrack),
    ];
    for cap in [false, true] {
        for compression_damage in [false, true] {
            for tension in readings {
                for track_opening in [false, true] {
                    let sw = Switches {
                        cap,
                        compression_damage,
                        crushing: CrushingStrain::SqrtEpsCru,
                        tension,
                        track_opening,
                    };
                    let m = Dppc::new(&k2000(), &sw);
                    let names = m.history_names();
                    assert_eq!(names.len(), m.history_len(), "{sw:?}");
                    let mut sorted = names.clone();
                    sorted.sort();
                    sorted.dedup();
                    assert_eq!(sorted.len(), names.len(), "{sw:?}: {names:?}");
                    assert!(names.iter().all(|n| !n.is_empty()), "{sw:?}: {names:?}");
                    assert_eq!(names[KAPPA], "kappa");
                    if let Some(f) = m.layout.flags {
                        assert_eq!(names[f], "flags", "{sw:?}");
                    }
                }
            }
        }
    }
    let names = Dppc::new(&k2000(), &with_reading(Reading::FixedCrack)).history_names();
    let want = "sigma_bar_xx sigma_bar_yy sigma_bar_zz sigma_bar_xy sigma_bar_yz sigma_bar_zx \
                kappa eps_v_p damage_compression damage_tension_1 damage_tension_2 \
                damage_tension_3 opening_1 opening_2 opening_3 crack_axis1_x crack_axis1_y \
                crack_axis1_z crack_axis2_x crack_axis2_y crack_axis2_z flags";
    assert_eq!(names.join(" "), want);
}
