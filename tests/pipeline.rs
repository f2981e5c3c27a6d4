//! The pipeline as a user runs it: `make -C workflows quick` (prep -> solve -> post), checked for
//! physical sanity, and an interrupted run picked up where it stopped.

use rcsph_e2e::*;
use std::path::Path;
use std::process::Command;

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
}

/// Issue 6: the quick workflow end to end, checked for physics rather than exact numbers.
#[test]
fn quick_workflow_is_physically_sane() {
    let out = tempfile::tempdir().unwrap();
    assert!(make_quick(out.path(), &[]).success(), "make quick failed");
    let run = out.path().join("quick/run");
    for f in [
        "history.csv",
        "summary.json",
        "vtk/series.pvd",
        "plots/deflection.png",
        "cracks/crack_peak.png",
    ] {
        assert!(run.join(f).exists(), "missing {f}");
    }
    let scene =
        rcsph_exchange::Scene::from_file(&root().join("workflows/k2000-4.4.toml"), &[]).unwrap();
    let est = energy_balance(&scene);
    let disp = column(&run, "midspan_disp_m");
    let peak = disp.iter().cloned().fold(f64::MIN, f64::max);
    println!(
        "peak {peak:.4} m; elastic {:.4}, rigid-plastic {:.4}",
        est.elastic, est.rigid_plastic
    );
    assert!(
        peak > est.elastic && peak < est.rigid_plastic,
        "peak {peak} outside [{}, {}]",
        est.elastic,
        est.rigid_plastic
    );
    // Comes back: the last value is below the peak.
    assert!(*disp.last().unwrap() < peak, "no rebound in the quick run");

    let err = column(&run, "energy_error");
    let max_err = err.iter().cloned().fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(max_err < 0.05, "energy error {max_err}");

    // Impulse balance in z: the impactor's momentum loss goes into the beam and the supports.
    let t = column(&run, "time_s");
    let p_imp = column(&run, "impactor_momentum_z");
    let p_beam = column(&run, "momentum_z");
    let f_sup = column(&run, "support_force_n");
    let mass: f64 = {
        let set: rcsph_exchange::ParticleSet = rcsph_exchange::codec::read_file(
            rcsph_exchange::FileKind::ParticleSet,
            &out.path().join("quick/particles.bin"),
        )
        .unwrap();
        set.total_mass()
    };
    let n = t.len() - 1;
    let support_impulse: f64 = (1..=n)
        .map(|k| 0.5 * (f_sup[k] + f_sup[k - 1]) * (t[k] - t[k - 1]))
        .sum();
    let gravity_impulse = -9.81 * mass * t[n];
    let loss = p_imp[n] - p_imp[0];
    let residual = loss + (p_beam[n] - p_beam[0]) - support_impulse - gravity_impulse;
    println!("impactor momentum change {loss:.3} N s, residual {residual:.3e}");
    assert!(
        residual.abs() < 0.02 * loss.abs(),
        "impulse balance off by {residual} of {loss}"
    );

    // Cracks at the soffit near mid-span in the frame of peak deflection.
    let cracks = std::fs::read_to_string(run.join("cracks/crack_peak.csv")).unwrap();
    println!("{cracks}");
    let last = std::fs::read_dir(run.join("frames")).unwrap().count() - 1;
    let frame: rcsph_exchange::Frame = rcsph_exchange::codec::read_file(
        rcsph_exchange::FileKind::Frame,
        &rcsph_exchange::frame::rundir::frame_path(&run, last),
    )
    .unwrap();
    let dx = 0.025;
    let soffit_cracked = (0..frame.len())
        .filter(|&i| frame.tag[i] == 0)
        .filter(|&i| {
            let p = frame.position[i];
            p[0].abs() < 0.25 && p[2] - frame.displacement[i][2] < dx
        })
        .filter(|&i| rcsph_exchange::tensor::max_principal(&frame.strain[i]) > 0.005)
        .count();
    assert!(soffit_cracked > 0, "no crack at the soffit near mid-span");
}

/// Issue 6: SIGKILL the solver mid-run, run the workflow again, get the uninterrupted history.
#[test]
fn killed_run_resumes_to_the_same_history() {
    let settings = [
        "QUICK_END=0.01",
        "QUICK_EXTRA=output.checkpoint_every=0.001",
    ];
    let whole = tempfile::tempdir().unwrap();
    assert!(make_quick(whole.path(), &settings).success());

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
    let a = std::fs::read(whole.path().join("quick/run/history.csv")).unwrap();
    let b = std::fs::read(cut.path().join("quick/run/history.csv")).unwrap();
    assert!(a == b, "resumed history differs from the uninterrupted one");
}
