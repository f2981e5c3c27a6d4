//! The command line: bad input exits 2 with a message, restart, thread count and `--scalar`
//! (the scalar neighbour passes instead of the AVX2 ones) give bit-identical results, the
//! instability guard exits 3 and leaves a checkpoint that restarts, and SIGTERM or SIGHUP writes
//! a checkpoint and exits cleanly (SIGHUP ignored under `nohup`).

mod common;
use common::*;
use rcsph_exchange::codec::{self, FileKind};
use rcsph_exchange::frame::rundir;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENE: &str = r#"
[model]
average_velocity = true
[numerics]
dx = 0.01
end_time = 1e-4
[output]
history_every = 0.0
frame_every = 2e-5
checkpoint_every = 3e-5
[materials.block]
model = "elastic"
density = 2350.0
youngs_modulus = 20.5e9
poisson_ratio = 0.17
[materials.steel]
model = "elastic"
density = 7850.0
youngs_modulus = 202e9
poisson_ratio = 0.3
[impactor]
mass = 10.0
velocity = 5.0
shape = "sphere"
radius = 0.03
position = [0.0, 0.0, 0.0497]
[[supports]]
position = [0.0, 0.0, 0.0]
shape = "flat"
uplift = "prevented"
"#;

/// A block struck by a sphere, resting on a flat floor that holds it down.
fn write_set(dir: &Path) -> PathBuf {
    let sc = scene(SCENE);
    let pts = lattice([-0.04, -0.04, 0.0], [0.04, 0.04, 0.05], 0.01);
    // A "rebar" row through the block so the average velocity is exercised too.
    let (bars, concrete): (Vec<_>, Vec<_>) = pts
        .into_iter()
        .partition(|p| (p[2] - 0.015).abs() < 1e-9 && (p[1] - 0.005).abs() < 1e-9);
    let set = particle_set(
        sc,
        vec![
            Part::new(concrete, "block"),
            Part::new(bars, "steel").tag(rcsph_exchange::Tag::MainBar),
        ],
    );
    let p = dir.join("particles.bin");
    codec::write_file(FileKind::ParticleSet, &p, &set).unwrap();
    p
}

/// Two halves of a block moving into each other, with no contact (contact bounds the time step
/// near `cfl = 0.385`, so only a contact-free scene shows the CFL instability).
fn write_free_set(dir: &Path) -> PathBuf {
    let text = SCENE.split("[impactor]").next().unwrap();
    let sc = scene(text);
    let pts = lattice([-0.04, -0.04, 0.0], [0.04, 0.04, 0.05], 0.01);
    let set = particle_set(
        sc,
        vec![Part::new(pts, "block").velocity(|p| [-5f64.copysign(p[0]), 0.0, 0.0])],
    );
    let p = dir.join("free.bin");
    codec::write_file(FileKind::ParticleSet, &p, &set).unwrap();
    p
}

fn solve(args: &[&str]) -> Output {
    Command::new(solver_bin())
        .args(args)
        .arg("--quiet")
        .output()
        .expect("runs")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn last_checkpoint(run: &Path) -> PathBuf {
    let mut v: Vec<PathBuf> = std::fs::read_dir(run.join(rundir::CHECKPOINTS))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v.pop().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let set = write_set(dir.path());
    let out = dir.path().join("run");
    let o = solve(&[s(&dir.path().join("missing.bin")), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.bin"), "{}", stderr(&o));
    // Truncated.
    let bytes = std::fs::read(&set).unwrap();
    let cut = dir.path().join("cut.bin");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let o = solve(&[s(&cut), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("truncated"), "{}", stderr(&o));
    // Foreign file.
    let foreign = dir.path().join("foreign.bin");
    std::fs::write(&foreign, b"definitely not a particle set, just text").unwrap();
    let o = solve(&[s(&foreign), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not an rcsph file"), "{}", stderr(&o));
    // Keys fixed at prep, and bad values.
    let o = solve(&[s(&set), "-o", s(&out), "--set", "numerics.dx=0.02"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("fixed when rcsph-prep"),
        "{}",
        stderr(&o)
    );
    let o = solve(&[s(&set), "-o", s(&out), "--set", "materials.block.density=1"]);
    assert_eq!(o.status.code(), Some(2));
    let o = solve(&[s(&set), "-o", s(&out), "--set", "numerics.cfl=-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("numerics.cfl"), "{}", stderr(&o));
    let o = solve(&[s(&set), "-o", s(&out), "--set", "numerics.nope=1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nope"), "{}", stderr(&o));
}

#[test]
fn restart_and_thread_count_are_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let set = write_set(dir.path());
    let (a, b, c) = (
        dir.path().join("a"),
        dir.path().join("b"),
        dir.path().join("c"),
    );
    let t = "1e-4";
    let o = solve(&[s(&set), "-o", s(&a), "--end-time", t, "--threads", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Half way, then restart from the checkpoint the half run ended with.
    let o = solve(&[s(&set), "-o", s(&b), "--end-time", "5e-5", "--threads", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mid = last_checkpoint(&b);
    let o = solve(&[
        "--restart",
        s(&mid),
        "-o",
        s(&b),
        "--end-time",
        t,
        "--threads",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = solve(&[s(&set), "-o", s(&c), "--end-time", t, "--threads", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The scalar passes (the AVX2 ones run by default where the CPU has them).
    let d = dir.path().join("d");
    let o = solve(&[
        s(&set),
        "-o",
        s(&d),
        "--end-time",
        t,
        "--threads",
        "2",
        "--scalar",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));

    let hist = |r: &Path| std::fs::read_to_string(r.join(rundir::HISTORY)).unwrap();
    let ha = hist(&a);
    assert!(ha.lines().count() > 20, "a history row every step");
    assert_eq!(ha, hist(&b), "restarted history differs");
    assert_eq!(ha, hist(&c), "2-thread history differs");
    assert_eq!(ha, hist(&d), "scalar-pass history differs");
    let fa = std::fs::read(last_checkpoint(&a)).unwrap();
    assert_eq!(
        fa,
        std::fs::read(last_checkpoint(&d)).unwrap(),
        "scalar-pass final state differs"
    );
    assert_eq!(
        fa,
        std::fs::read(last_checkpoint(&b)).unwrap(),
        "restarted final state differs"
    );
    assert_eq!(
        fa,
        std::fs::read(last_checkpoint(&c)).unwrap(),
        "2-thread final state differs"
    );
    // The last frame as well, and the frame is in the input particle order.
    let frames = |r: &Path| {
        let mut v: Vec<PathBuf> = std::fs::read_dir(r.join(rundir::FRAMES))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        v.sort();
        v
    };
    let (fa, fb) = (frames(&a), frames(&b));
    assert_eq!(fa.len(), fb.len());
    assert_eq!(
        std::fs::read(fa.last().unwrap()).unwrap(),
        std::fs::read(fb.last().unwrap()).unwrap()
    );
    let f0: rcsph_exchange::Frame = codec::read_file(FileKind::Frame, &fa[0]).unwrap();
    let p: rcsph_exchange::ParticleSet = codec::read_file(FileKind::ParticleSet, &set).unwrap();
    assert_eq!(
        f0.position, p.position,
        "frame 0 is the initial state in input order"
    );
    let rho0: Vec<f64> = (0..p.len()).map(|i| p.mass[i] / p.volume[i]).collect();
    assert_eq!(f0.density, rho0, "frame 0 holds each particle's m/V");
    let fl: rcsph_exchange::Frame = codec::read_file(FileKind::Frame, fa.last().unwrap()).unwrap();
    assert!(
        fl.density.iter().zip(&rho0).any(|(a, b)| a != b),
        "the last frame's density is the solver's, not the initial one"
    );
    let json = |r: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(r.join(rundir::SUMMARY)).unwrap()).unwrap()
    };
    let (sa, sb) = (json(&a), json(&b));
    assert_eq!(sa["particles"].as_u64(), Some(p.len() as u64));
    assert!(sa["peak_impact_force_n"].as_f64().unwrap() > 0.0);
    // The restarted run counts its steps from t = 0 but its rates over its own steps only.
    let all = sa["steps"].as_u64().unwrap();
    assert_eq!(sa["steps_this_run"].as_u64(), Some(all));
    assert_eq!(sb["steps"].as_u64(), Some(all));
    // The checkpoint is named by its step (ckpt_<step>.bin).
    let stem = mid.file_stem().unwrap().to_str().unwrap();
    let own = all - stem.trim_start_matches("ckpt_").parse::<u64>().unwrap();
    assert!(own > 0 && own < all, "{own} of {all}");
    assert_eq!(sb["steps_this_run"].as_u64(), Some(own));
    // Which passes ran: the scalar ones when asked or with the corrected gradient (which the
    // lanes do not have), else the fastest this CPU has.
    assert_eq!(json(&d)["pass_code"].as_str(), Some("scalar"));
    let fastest = rcsph_solve::passes::Code::fastest().ran(false, false);
    assert_eq!(sa["pass_code"].as_str(), Some(fastest));
    let e = dir.path().join("e");
    let o = solve(&[
        s(&set),
        "-o",
        s(&e),
        "--end-time",
        "2e-5",
        "--set",
        "numerics.kernel_correction=true",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&e)["pass_code"].as_str(), Some("scalar"));
    let rate = p.len() as f64 * own as f64 / sb["wall_s"].as_f64().unwrap();
    let reported = sb["particle_steps_per_s"].as_f64().unwrap();
    assert!(
        (reported - rate).abs() <= 1e-9 * rate,
        "{reported} vs {rate}"
    );
}

#[test]
fn instability_guard_exits_3_and_its_checkpoint_restarts() {
    let dir = tempfile::tempdir().unwrap();
    let set = write_free_set(dir.path());
    let run = dir.path().join("run");
    let o = solve(&[
        s(&set),
        "-o",
        s(&run),
        "--set",
        "numerics.cfl=2.0",
        "--end-time",
        "1e-2",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("unstable at step") && err.contains("particle") && err.contains("t = "),
        "{err}"
    );
    eprintln!("{err}");
    let ck = last_checkpoint(&run);
    assert!(
        err.contains(ck.file_name().unwrap().to_str().unwrap()),
        "the message names the checkpoint: {err}"
    );
    let o = solve(&[
        "--restart",
        s(&ck),
        "--set",
        "numerics.cfl=0.3",
        "--end-time",
        "5e-5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Starts a long run, SIGHUP ignored where `nohup` and at its default otherwise (whatever the
/// test's own disposition: a suite started under `nohup` passes SIG_IGN on), and waits until it
/// is stepping.
fn stepping_run(run: &Path, set: &Path, nohup: bool) -> std::process::Child {
    use std::os::unix::process::CommandExt;
    let mut cmd = Command::new(solver_bin());
    cmd.args([s(set), "-o", s(run), "--end-time", "10", "--quiet"])
        .stderr(std::process::Stdio::piped());
    let disposition = if nohup { libc::SIG_IGN } else { libc::SIG_DFL };
    // SAFETY: between fork and exec only `signal`, which is async-signal-safe.
    unsafe {
        cmd.pre_exec(move || {
            libc::signal(libc::SIGHUP, disposition);
            Ok(())
        });
    }
    let child = cmd.spawn().unwrap();
    // Wait until the run is stepping (its first checkpoint exists).
    let start = std::time::Instant::now();
    while !run
        .join(rundir::CHECKPOINTS)
        .join("ckpt_000000000.bin")
        .exists()
    {
        assert!(start.elapsed().as_secs() < 60, "the run did not start");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    child
}

/// `sig` stops a stepping run with exit 130, a message naming the signal and `--restart`, and a
/// checkpoint past step 0 that restarts.
fn signal_writes_a_checkpoint_that_restarts(sig: i32, name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let set = write_set(dir.path());
    let run = dir.path().join("run");
    let child = stepping_run(&run, &set, false);
    unsafe { libc::kill(child.id() as i32, sig) };
    let o = stopped(child, name);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains(name) && err.contains("--restart"), "{err}");
    let ck = last_checkpoint(&run);
    let step: u64 = ck.file_stem().unwrap().to_str().unwrap()[5..]
        .parse()
        .unwrap();
    assert!(step > 0);
    let o = solve(&["--restart", s(&ck), "--end-time", "1e-5"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn sigterm_writes_a_checkpoint_that_restarts() {
    signal_writes_a_checkpoint_that_restarts(libc::SIGTERM, "SIGTERM");
}

/// A closed terminal sends SIGHUP, whose default action would kill the run without a checkpoint.
#[test]
fn sighup_writes_a_checkpoint_that_restarts() {
    signal_writes_a_checkpoint_that_restarts(libc::SIGHUP, "SIGHUP");
}

/// Under `nohup` SIGHUP stays ignored: the run is still stepping a second after it, and stops
/// on SIGTERM as usual.
#[test]
fn sighup_under_nohup_is_ignored() {
    let dir = tempfile::tempdir().unwrap();
    let set = write_set(dir.path());
    let run = dir.path().join("run");
    let mut child = stepping_run(&run, &set, true);
    unsafe { libc::kill(child.id() as i32, libc::SIGHUP) };
    std::thread::sleep(std::time::Duration::from_secs(1));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run stopped on an ignored SIGHUP"
    );
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let o = stopped(child, "SIGTERM");
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
}

/// The output of a run asked to stop by `sig`, which must end within a minute (else it is
/// killed and the test fails rather than hangs).
fn stopped(mut child: std::process::Child, sig: &str) -> Output {
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed().as_secs() > 60 {
            let _ = child.kill();
            panic!("the run did not stop within 60 s of {sig}");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// `--set output.frame_every=...` on a restart applies from the restart on: the next frame is one
/// new interval after the checkpoint's time (before, the old schedule's next frame was kept).
#[test]
fn restart_with_a_new_frame_interval_uses_it_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let set = write_set(dir.path());
    let b = dir.path().join("b");
    let o = solve(&[s(&set), "-o", s(&b), "--end-time", "5e-5", "--threads", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mid = last_checkpoint(&b);
    let ck = rcsph_solve::io::checkpoint::read(&mid).unwrap();
    let t0 = ck.clock.time;
    let d = dir.path().join("d");
    let o = solve(&[
        "--restart",
        s(&mid),
        "-o",
        s(&d),
        "--end-time",
        "1e-4",
        "--set",
        "output.frame_every=5e-6",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut times: Vec<f64> = std::fs::read_dir(d.join(rundir::FRAMES))
        .unwrap()
        .map(|e| {
            let f: rcsph_exchange::Frame =
                codec::read_file(FileKind::Frame, &e.unwrap().path()).unwrap();
            f.time
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let want = ((1e-4 - t0) / 5e-6).floor() as usize;
    assert!(
        times.len() + 1 >= want && times.len() <= want + 1,
        "{} frames from t = {t0:e} to 1e-4 every 5e-6, expected about {want}: {times:?}",
        times.len()
    );
    assert!(
        times[0] < t0 + 5e-6 + 1e-6,
        "first frame at {} after a restart at {t0}",
        times[0]
    );
}
