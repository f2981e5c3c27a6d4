//! A bad run directory, or a bad option, gives a message naming the file and the problem, and
//! exit status 2; never a panic.

mod common;
use common::*;
use rcsph_exchange::frame::rundir;
use rcsph_exchange::{codec, FileKind};
use std::path::Path;

/// Runs post on `args`, expects exit status 2 and a stderr naming all of `needles`.
fn expect_bad(args: &[&str], needles: &[&str]) {
    let o = post(args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "rcsph-post {args:?}: expected exit 2, got {:?}; stderr: {err}",
        o.status
    );
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "stderr of {args:?} lacks `{n}`:\n{err}");
    }
}

fn fresh(dir: &Path, name: &str) -> std::path::PathBuf {
    let run = dir.join(name);
    write_run(&run, Beam::SMALL);
    run
}

#[test]
fn bad_run_directories_exit_2_with_a_named_file() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let s = |p: &Path| p.to_str().unwrap().to_string();

    expect_bad(&[&s(&d.join("nope"))], &["nope", "does not exist"]);

    let run = fresh(d, "no_history");
    std::fs::remove_file(run.join(rundir::HISTORY)).unwrap();
    expect_bad(&[&s(&run)], &["no_history/history.csv", "cannot read"]);

    let run = fresh(d, "bad_history");
    let text = history_text(1.0).replace("midspan_disp_m", "midspan");
    std::fs::write(run.join(rundir::HISTORY), text).unwrap();
    expect_bad(
        &[&s(&run)],
        &["bad_history/history.csv", "`midspan_disp_m`"],
    );

    let run = fresh(d, "no_frames");
    std::fs::remove_dir_all(run.join(rundir::FRAMES)).unwrap();
    expect_bad(&[&s(&run)], &["no_frames/frames", "cannot list"]);

    let run = fresh(d, "empty_frames");
    for i in 0..5 {
        std::fs::remove_file(rundir::frame_path(&run, i)).unwrap();
    }
    expect_bad(&[&s(&run)], &["empty_frames/frames", "no frame files"]);

    let run = fresh(d, "gap");
    std::fs::remove_file(rundir::frame_path(&run, 1)).unwrap();
    expect_bad(&[&s(&run)], &["gap/frames/frame_000001.bin", "missing"]);

    // A restarted directory's frames may start later, but not skip one either.
    let run = fresh(d, "late_gap");
    for i in [0, 1, 3] {
        std::fs::remove_file(rundir::frame_path(&run, i)).unwrap();
    }
    expect_bad(
        &[&s(&run)],
        &["late_gap/frames/frame_000003.bin", "missing", "from 2"],
    );

    let run = fresh(d, "truncated");
    let f = rundir::frame_path(&run, 3);
    let bytes = std::fs::read(&f).unwrap();
    std::fs::write(&f, &bytes[..bytes.len() / 2]).unwrap();
    expect_bad(
        &[&s(&run)],
        &["truncated/frames/frame_000003.bin", "truncated"],
    );

    let run = fresh(d, "version");
    let f = rundir::frame_path(&run, 0);
    let mut bytes = std::fs::read(&f).unwrap();
    bytes[8..12].copy_from_slice(&99u32.to_le_bytes());
    std::fs::write(&f, bytes).unwrap();
    expect_bad(
        &[&s(&run)],
        &["version/frames/frame_000000.bin", "format version 99"],
    );

    let run = fresh(d, "corrupt");
    let f = rundir::frame_path(&run, 2);
    let mut bytes = std::fs::read(&f).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0xff;
    std::fs::write(&f, bytes).unwrap();
    expect_bad(
        &[&s(&run)],
        &["corrupt/frames/frame_000002.bin", "checksum"],
    );

    let run = fresh(d, "kind");
    codec::write_file(
        FileKind::Checkpoint,
        &rundir::frame_path(&run, 4),
        &Beam::SMALL.frame(4),
    )
    .unwrap();
    expect_bad(
        &[&s(&run)],
        &["kind/frames/frame_000004.bin", "expected a state frame"],
    );

    let run = fresh(d, "lengths");
    let mut fr = Beam::SMALL.frame(1);
    fr.velocity.pop();
    codec::write_file(FileKind::Frame, &rundir::frame_path(&run, 1), &fr).unwrap();
    expect_bad(
        &[&s(&run)],
        &["lengths/frames/frame_000001.bin", "array `velocity`"],
    );

    let run = fresh(d, "material");
    let mut fr = Beam::SMALL.frame(2);
    fr.material[5] = 7;
    codec::write_file(FileKind::Frame, &rundir::frame_path(&run, 2), &fr).unwrap();
    expect_bad(
        &[&s(&run)],
        &[
            "material/frames/frame_000002.bin",
            "particle 5 has material index 7",
        ],
    );

    let run = fresh(d, "tag");
    let mut fr = Beam::SMALL.frame(2);
    fr.tag[3] = 9;
    codec::write_file(FileKind::Frame, &rundir::frame_path(&run, 2), &fr).unwrap();
    expect_bad(
        &[&s(&run)],
        &["tag/frames/frame_000002.bin", "particle 3 has tag 9"],
    );

    let run = fresh(d, "order");
    let mut fr = Beam::SMALL.frame(3);
    fr.time = 0.001;
    codec::write_file(FileKind::Frame, &rundir::frame_path(&run, 3), &fr).unwrap();
    expect_bad(
        &[&s(&run)],
        &["order/frames/frame_000003.bin", "time order"],
    );

    let run = fresh(d, "empty");
    let mut fr = Beam::SMALL.frame(0);
    fr.check_lengths().unwrap();
    for v in [&mut fr.position, &mut fr.velocity, &mut fr.displacement] {
        v.clear();
    }
    fr.stress.clear();
    fr.strain.clear();
    fr.damage_tension.clear();
    fr.damage_compression.clear();
    fr.plastic_strain.clear();
    fr.density.clear();
    fr.flags.clear();
    fr.material.clear();
    fr.tag.clear();
    codec::write_file(FileKind::Frame, &rundir::frame_path(&run, 0), &fr).unwrap();
    expect_bad(
        &[&s(&run)],
        &["empty/frames/frame_000000.bin", "no particles"],
    );

    // The same checks apply with a frame selection (the index pass reads every frame).
    let run = fresh(d, "truncated_last");
    let f = rundir::frame_path(&run, 1);
    std::fs::write(&f, b"RCSPH\0").unwrap();
    expect_bad(
        &[&s(&run), "--frames", "last"],
        &["truncated_last/frames/frame_000001.bin", "truncated"],
    );
}

#[test]
fn bad_options_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let run = fresh(tmp.path(), "run");
    let r = run.to_str().unwrap();
    expect_bad(&[r, "--levels", "4000,8000"], &["microstrain"]);
    expect_bad(&[r, "--levels", "0.008,0.004"], &["increase"]);
    expect_bad(&[r, "--frames", "soon"], &["`soon`"]);
    expect_bad(&[r, "--frames", "0.5"], &["outside the run"]);
    expect_bad(&[], &["RUNDIR"]);
    let fig = tmp.path().join("f.jpg");
    expect_bad(
        &["compare", r, "-o", fig.to_str().unwrap()],
        &["f.jpg", ".png"],
    );
    expect_bad(
        &[
            "compare",
            tmp.path().join("missing").to_str().unwrap(),
            "-o",
            "x.png",
        ],
        &["missing", "does not exist"],
    );
    let table = tmp.path().join("study.csv");
    std::fs::write(&table, "case,wall_s,error\ndx0.025,-4,0.1\n").unwrap();
    let t = table.to_str().unwrap();
    expect_bad(
        &["pareto", t, "-o", "p.png"],
        &["study.csv", "line 2", "wall_s", "positive"],
    );
    expect_bad(&["pareto", "nope.csv", "-o", "p.png"], &["nope.csv"]);
}
