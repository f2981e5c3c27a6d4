//! The pipeline as a user runs it: `make -C workflows quick` (prep -> solve -> post), checked for
//! physical sanity, and an interrupted run picked up where it stopped.

use rcsph_e2e::*;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn make_quick(out: &Path, extra: &[&str]) -> std::process::ExitStatus {
    let bin = tool("rcsph-solve").parent().unwrap().to_path_buf();
    Command::new("make")
        .arg("-C")
        .arg(root().join("workflows"))
        .arg("quick")
        .arg(format!("OUT={}", out.display()))
        .arg(format!("BIN={}", bin.display()))
        .args(extra)
        // The tools are already built by `cargo test --workspace --release`.
        .arg("-o")
        .arg("tools")
        .status()
        .expect("run make")
}

/// The output folder of one `make quick` (the README's main command, 25 mm, 40 ms), run once
/// for every test of this file that reads it: the end-to-end checks, the dissipation's history
/// and the bars at 20 ms. Tests that ask while it runs wait for it.
fn quick_out() -> &'static Path {
    static OUT: OnceLock<PathBuf> = OnceLock::new();
    OUT.get_or_init(|| {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pipeline-quick");
        let _ = std::fs::remove_dir_all(&out);
        std::fs::create_dir_all(&out).unwrap();
        assert!(make_quick(&out, &[]).success(), "make quick failed");
        out
    })
}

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
    // D1: 0.42 x 2904 J / 38.46 kN = 31.7 mm (docs/validation.md's table).
    assert!((e.kishi_residual * 1e3 - 31.71).abs() < 0.05, "{e:?}");
    assert!(
        e.elastic < e.elastic_plastic && e.rigid_plastic < e.elastic_plastic,
        "{e:?}"
    );
}

#[test]
fn s800_energy_balance_estimates_for_the_assumed_section() {
    // Hand calculation for 100 x 100 mm, 2 D10 at d = 80 mm (the D6 top bars left out, as for
    // K2000's compression steel), fy 300 MPa, f'c 23.78 MPa, E 16.6 GPa, 2400 kg/m^3, L 0.8 m,
    // 50 kg at 3.5 m/s (306.25 J): As fy = 47.12 kN, a = 23.3 mm, M_u = 3.221 kNm,
    // P_us = 16.10 kN, EI = 0.1383 MNm^2, k = 12.97 MN/m, m_b = 19.2 kg;
    // E_t(m_b/3) = 271.5 J, so rigid-plastic 16.86 mm; E_t(m_b/2) = 256.9 J, so elastic 6.29 mm;
    // elastic-plastic 16.86 + 0.62 = 17.48 mm.
    let scene =
        rcsph_exchange::Scene::from_file(&root().join("workflows/s800-3.5.toml"), &[]).unwrap();
    let e = energy_balance(&scene);
    assert!((e.p_us / 1e3 - 16.10).abs() < 0.01, "{e:?}");
    assert!((e.k / 1e6 - 12.97).abs() < 0.01, "{e:?}");
    assert!((e.rigid_plastic * 1e3 - 16.86).abs() < 0.01, "{e:?}");
    assert!((e.elastic * 1e3 - 6.29).abs() < 0.01, "{e:?}");
    assert!((e.elastic_plastic * 1e3 - 17.48).abs() < 0.01, "{e:?}");
    // Kishi's residual (D1, beta = 1): 0.42 E / P_us = 0.42 x 306.25 J / 16.10 kN = 7.99 mm.
    assert!((e.kishi_residual * 1e3 - 7.99).abs() < 0.01, "{e:?}");
}

/// Issue 6: the quick workflow end to end, checked for physics rather than exact numbers.
#[test]
fn quick_workflow_runs_end_to_end_and_balances() {
    let out = quick_out();
    let run = out.join("quick/run");
    for f in [
        "history.csv",
        "summary.json",
        "vtk/series.pvd",
        "plots/deflection.png",
        "cracks/crack_peak.png",
        "cracks/crack_peak.csv",
    ] {
        assert!(run.join(f).exists(), "missing {f}");
    }
    // The second law over the run (docs/validation.md, "The material creates energy"): the
    // stresses did positive work, the materials dissipated, and the summary warns of neither
    // going negative. The orthotropic reading, the default before the crack reading, fails here
    // (stress work -426 J by 40 ms).
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    let warnings: Vec<&str> = summary["warnings"]
        .as_array()
        .expect("warnings list")
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    let num = |k: &str| {
        summary[k]
            .as_f64()
            .unwrap_or_else(|| panic!("{k} in {summary}"))
    };
    let (work, diss) = (num("stress_work_j"), num("material_dissipation_j"));
    assert!(diss > 0.0 && work > 0.0, "{summary}");
    // The artificial stress's work (docs/model.md 9.13), with which the bars' springs' is booked
    // (24): the summary's is the history's last, and the run warns of it exactly when it is
    // beyond 5 % of the input (the 25 mm beam: 5.9 % with the artificial stress, the scenes'
    // until 2026-12-24 evening; -1.5 J of 2.9 kJ with the springs). W - D - internal_j = A is the ledger's definition of internal_j, not physics: it
    // pins the two files to each other and keeps variants_table.sh's formula for older runs
    // (which have no A column) right.
    let last = |k: &str| *column(&run, k).last().unwrap();
    // The last history row is the last step (history_every divides the end time).
    assert_eq!(last("step"), num("steps"));
    let a = num("artificial_stress_work_j");
    assert_eq!(a, last("artificial_stress_j"));
    let residual = work - diss - last("internal_j") - a;
    assert!(
        residual.abs() <= 1e-9 * work,
        "W - D - internal - A = {residual} J"
    );
    let beyond = a.abs() > 0.05 * last("input_j");
    println!(
        "artificial stress work {a:.1} J of {:.1} J input; warnings {warnings:?}",
        last("input_j")
    );
    let (artificial, other): (Vec<&str>, Vec<&str>) = warnings
        .iter()
        .partition(|w| w.contains("artificial stress"));
    assert!(other.is_empty(), "second-law warnings: {other:?}");
    assert_eq!(artificial.len(), beyond as usize, "{warnings:?}");
    let scene =
        rcsph_exchange::Scene::from_file(&root().join("workflows/k2000-4.4.toml"), &[]).unwrap();
    let est = energy_balance(&scene);
    let disp = column(&run, "midspan_disp_m");
    let peak = disp.iter().cloned().fold(f64::MIN, f64::max);
    println!(
        "peak {peak:.4} m; D3 elastic {:.4} m, rigid-plastic {:.4} m",
        est.elastic, est.rigid_plastic
    );
    // The elastic estimate is a lower bound for a beam that cracks and yields.
    assert!(
        peak > est.elastic,
        "peak {peak} below the elastic estimate {}",
        est.elastic
    );
    // The beam stops and comes back: the peak is inside the run, and by the end the deflection
    // has recovered at least half of the elastic part P_us/k that D3 step 5 expects to come
    // back (1.6 mm for the assumed section). A beam that collapses (the scalar reading, docs/model.md
    // 9.10) keeps falling and fails here.
    let last = *disp.last().unwrap();
    let recovery = est.p_us / est.k;
    println!(
        "end {last:.4} m, recovered {:.4} m (D3 elastic recovery {recovery:.4} m)",
        peak - last
    );
    assert!(
        peak - last > 0.5 * recovery,
        "no recovery after the peak: peak {peak}, end {last}, P_us/k {recovery}"
    );
    // Issue 6's criterion (D3): the peak lies between the elastic and the rigid-plastic
    // estimates (13.7 and 63.1 mm for the assumed section). The defaults peak at 38.3 mm (the
    // springs and the rate-dependent steel, since 2026-12-24 evening; 54.7 mm with the artificial
    // stress and a rate-independent steel, the axial bars and the volume form); the axial bars with METHOD.md's density form at
    // 66.9 mm and the orthotropic reading at 68.1 mm, both above it (docs/model.md 9.14, 20).
    assert!(
        peak < est.rigid_plastic,
        "peak {peak} above the rigid-plastic estimate {}",
        est.rigid_plastic
    );

    // The deflection relative to the support line (history.csv's relative_disp_m) is mid-span's
    // less the soffit's over the supports, to the bit. Up to the peak the beam bears on its
    // rollers, so the soffit over them moves only by the contact's give and local strain
    // (at most 1.87 mm on this 25 mm lattice, 3.5 % of the peak, with the old defaults, 1.22 mm
    // at 10 mm: docs/validation.md; 2.40 mm, 6.3 % of the peak, with the stronger rate-dependent
    // bars since 2026-12-24 evening), not by the tens of millimetres of bending: a set in the
    // wrong place (at mid-span, or the beam's end, which the rotation lifts by about 10 mm, a
    // quarter of the peak) fails the 10 % bound.
    let (sup, rel) = (
        column(&run, "support_line_disp_m"),
        column(&run, "relative_disp_m"),
    );
    for k in 0..disp.len() {
        assert_eq!(rel[k], disp[k] - sup[k], "row {k}");
    }
    let ipeak = (0..disp.len()).fold(0, |b, k| if disp[k] > disp[b] { k } else { b });
    let moved = sup[..=ipeak].iter().fold(0.0f64, |a, s| a.max(s.abs()));
    println!(
        "to the peak the support line moved at most {moved:.4} m; at the peak relative {:.4} m",
        rel[ipeak]
    );
    assert!(
        moved < 0.10 * peak,
        "support line moved {moved} m, peak {peak} m"
    );

    let max_err = column(&run, "energy_error")
        .iter()
        .fold(0.0f64, |a, b| a.max(b.abs()));
    println!("max energy error {max_err:.3e}");
    assert!(max_err < 0.05, "energy error {max_err}");

    // Impulse balance in z (`impulse_balance`: trapezoid sums of the sampled forces, hence
    // the tolerances).
    let set: rcsph_exchange::ParticleSet = rcsph_exchange::codec::read_file(
        rcsph_exchange::FileKind::ParticleSet,
        &out.join("quick/particles.bin"),
    )
    .unwrap();
    let b = impulse_balance(&run, &set);
    let (dp_imp, imp_residual, sys_residual) =
        (b.impactor_dp, b.impactor_residual, b.system_residual);
    println!("impactor dp {dp_imp:.2} N s (residual {imp_residual:.3e}); system residual {sys_residual:.3e} N s");
    assert!(
        imp_residual.abs() < 0.01 * dp_imp.abs(),
        "impactor impulse off by {imp_residual}"
    );
    assert!(
        sys_residual.abs() < 0.05 * dp_imp.abs(),
        "system impulse off by {sys_residual}"
    );
    // The solver's own balance, kept in half kicks, closes to round-off.
    let zres = num("momentum_residual_z_n_s");
    println!("summary momentum_residual_z_n_s {zres:.3e}");
    assert!(
        zres.abs() < 1e-9 * dp_imp.abs(),
        "z momentum residual {zres} N s"
    );
    assert!(
        !warnings.iter().any(|w| w.contains("momentum")),
        "{warnings:?}"
    );

    // Cracks at the soffit near mid-span in the last frame.
    let last = std::fs::read_dir(run.join("frames")).unwrap().count() - 1;
    let frame: rcsph_exchange::Frame = rcsph_exchange::codec::read_file(
        rcsph_exchange::FileKind::Frame,
        &rcsph_exchange::frame::rundir::frame_path(&run, last),
    )
    .unwrap();
    let dx = set.scene.numerics.dx;
    let soffit_cracked = (0..frame.len())
        .filter(|&i| frame.tag[i] == 0)
        .filter(|&i| {
            let x0 = [0, 1, 2].map(|k| frame.position[i][k] - frame.displacement[i][k]);
            x0[0].abs() < 0.25 && x0[2] < dx
        })
        .filter(|&i| rcsph_exchange::tensor::max_principal(&frame.strain[i]) > 0.005)
        .count();
    println!("cracked soffit particles near mid-span: {soffit_cracked}");
    assert!(soffit_cracked > 0, "no crack at the soffit near mid-span");
}

/// Issue 6: SIGKILL the solver mid-run, run the workflow again, get the uninterrupted history.
/// The uninterrupted run is the quick run itself (40 ms, a checkpoint every 10 ms): a run to
/// 10 ms with a checkpoint every millisecond, killed and resumed, must give its first 10 ms row
/// for row, so neither the end time nor the checkpoints change a bit of the history.
#[test]
fn killed_run_resumes_to_the_same_history() {
    let settings = [
        "QUICK_END=0.01",
        "QUICK_EXTRA=output.checkpoint_every=0.001",
    ];

    let cut = tempfile::tempdir().unwrap();
    let bin = tool("rcsph-solve").parent().unwrap().to_path_buf();
    let mut child = Command::new("make")
        .arg("-C")
        .arg(root().join("workflows"))
        .arg("quick")
        .arg(format!("OUT={}", cut.path().display()))
        .arg(format!("BIN={}", bin.display()))
        .args(settings)
        .args(["-o", "tools"])
        .spawn()
        .unwrap();
    let ckdir = cut.path().join("quick/run/checkpoints");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
    // Wait for a checkpoint beyond the first, then kill the solver hard.
    while std::fs::read_dir(&ckdir).map(|d| d.count()).unwrap_or(0) < 3 {
        assert!(
            std::time::Instant::now() < deadline,
            "no checkpoints appeared"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let _ = Command::new("pkill")
        .args([
            "-KILL",
            "-f",
            &format!("rcsph-solve {}", cut.path().display()),
        ])
        .status();
    let _ = child.wait();
    assert!(
        !cut.path().join("quick/run/summary.json").exists(),
        "the solver finished before it was killed"
    );

    assert!(
        make_quick(cut.path(), &settings).success(),
        "resuming make failed"
    );
    let a = std::fs::read_to_string(quick_out().join("quick/run/history.csv")).unwrap();
    let b = std::fs::read_to_string(cut.path().join("quick/run/history.csv")).unwrap();
    let rows = b.lines().count();
    assert!(rows > 100, "{rows} rows");
    let first: Vec<&str> = a.lines().take(rows).collect();
    let resumed: Vec<&str> = b.lines().collect();
    assert!(
        first == resumed,
        "resumed history differs from the uninterrupted one (first difference at row {:?})",
        first.iter().zip(&resumed).position(|(x, y)| x != y)
    );
}

/// `rcsph-post bars RUN --frames TIME` as a user runs it: the largest spacing of consecutive
/// main-bar particles (a bar that comes apart) and the largest difference of two consecutive
/// spacings of one bar (pairing: particles drawn together in pairs by the tensile instability
/// read short, long, short, long), both in lattice spacings, over the bars at the frame nearest
/// TIME.
fn bar_reading(run: &Path, time: f64) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("bars.csv");
    let (r, c, t) = (
        run.to_str().unwrap(),
        csv.to_str().unwrap(),
        time.to_string(),
    );
    run_ok("rcsph-post", &["bars", r, "--frames", &t, "-o", c]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|&h| h == name).unwrap();
    let (gap, pair) = (col("max_spacing_dx"), col("pairing_dx"));
    let mut out = (0.0f64, 0.0f64);
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        // The frame is written at the first step past its time: a step (microseconds) late.
        assert!(
            (v[col("time_s")] - time).abs() < 1e-5,
            "frame at {} for {time}",
            v[0]
        );
        out = (out.0.max(v[gap]), out.1.max(v[pair]));
    }
    assert!(out.0 > 0.0, "no main-bar lines in {text}");
    out
}

/// `rcsph-prep workflows/k2000-4.4.toml --set S...` then `rcsph-solve --threads 2` into
/// `dir/run`, which it returns.
fn k2000_run(dir: &Path, sets: &[&str]) -> std::path::PathBuf {
    let p = dir.join("p.bin");
    let scene = root().join("workflows/k2000-4.4.toml");
    let mut args = vec![
        scene.to_str().unwrap().to_string(),
        "-o".into(),
        p.to_str().unwrap().into(),
    ];
    for s in sets {
        args.push("--set".into());
        args.push(s.to_string());
    }
    run_ok(
        "rcsph-prep",
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    let run = dir.join("run");
    run_ok(
        "rcsph-solve",
        &[
            p.to_str().unwrap(),
            "-o",
            run.to_str().unwrap(),
            "--threads",
            "2",
            "--quiet",
        ],
    );
    run
}

/// Issue 4: the average velocity (psi = 0.3) keeps the rebar together in a coarse beam, and the
/// scene's hourglass springs on the bars' own pairs (docs/model.md 24), or the artificial stress
/// in their place (9.13, the scenes' choice until 2026-12-24 evening), keep the bottom bars'
/// particles from pairing up in tension. At 25 mm, 20 ms (the frame of `rcsph-post bars`), with
/// the scene's fixed crack and rate-dependent steel; measured 2026-12-24: the scene (the quick
/// run) largest gap 1.025 dx, pairing 0.0025 dx; the artificial stress in the springs' place
/// 1.064 / 0.085 dx; neither 1.356 / 0.620 dx (a quarter model each: the half model's bars by
/// symmetry at half the cost; the scene as a quarter model 1.025 / 0.0027). The largest gap
/// stays under 1.5 dx in all three: with neither, that is the average velocity's doing (the
/// 1.5 dx bound of issue 4). Without the rate law and with the crack reading, neither had
/// pairing 0.409 dx (2026-12-22).
#[test]
fn average_velocity_and_the_bars_springs_keep_the_bars_whole() {
    let reading = |flags: &[&str]| {
        let dir = tempfile::tempdir().unwrap();
        let mut sets = vec![
            "numerics.dx=0.025",
            "numerics.end_time=0.02",
            "model.symmetry=quarter",
        ];
        sets.extend_from_slice(flags);
        bar_reading(&k2000_run(dir.path(), &sets), 0.02)
    };
    // The scene as it is: the quick run (the same model at 25 mm) at 20 ms.
    let scene = bar_reading(&quick_out().join("quick/run"), 0.02);
    let artificial = reading(&["model.artificial_stress=true", "model.bar_hourglass=0"]);
    let neither = reading(&["model.artificial_stress=false", "model.bar_hourglass=0"]);
    println!(
        "largest main-bar gap / pairing at 20 ms: scene {:.3} / {:.4} dx, artificial stress \
         {:.3} / {:.4} dx, neither {:.3} / {:.4} dx",
        scene.0, scene.1, artificial.0, artificial.1, neither.0, neither.1
    );
    for (name, r) in [
        ("scene", scene),
        ("artificial stress", artificial),
        ("neither", neither),
    ] {
        assert!(r.0 < 1.5, "bar particles separate ({name}): {:.3} dx", r.0);
    }
    assert!(
        scene.1 < 0.15 && artificial.1 < 0.15 && neither.1 > 0.25,
        "pairing {:.4} dx with the springs, {:.4} dx with the artificial stress, {:.4} dx with \
         neither",
        scene.1,
        artificial.1,
        neither.1
    );
}

/// The second law on the beam: with the fixed crack (docs/model.md 9.17), the scene's
/// default (9.18; the crack reading of 9.11 before it passed this too), the K2000 quick model's stresses do positive work and the materials' dissipation
/// never falls, through the impact, the hinge and the rebound (25 mm, 40 ms: the quick run).
/// With the orthotropic reading (the default before docs/model.md 9.12) the dissipation falls
/// from 10 ms on (docs/validation.md, "The material creates energy").
#[test]
fn fixed_crack_keeps_the_beams_dissipation_rising() {
    let run = quick_out().join("quick/run");
    let scene =
        rcsph_exchange::Scene::from_file(&root().join("workflows/k2000-4.4.toml"), &[]).unwrap();
    assert_eq!(
        scene.model.tension_damage,
        rcsph_exchange::scene::TensionDamage::FixedCrack
    );
    let diss = column(&run, "material_dissipation_j");
    let internal = column(&run, "internal_j");
    let input = column(&run, "input_j");
    let last = diss.len() - 1;
    let tol = 1e-6 * input[last];
    let fall = diss.windows(2).map(|w| w[0] - w[1]).fold(0.0f64, f64::max);
    assert!(fall <= tol, "the dissipation fell by {fall} J in a step");
    let work = internal[last] + diss[last];
    assert!(
        work > 0.5 * input[last] && diss[last] > 0.3 * input[last],
        "stress work {work} J, dissipation {} J of {} J",
        diss[last],
        input[last]
    );
}
