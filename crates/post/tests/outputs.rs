//! The built binary on a hand-built run directory: every output exists, crack counts equal the
//! hand count, pictures have their stated size and are not blank, runs are deterministic.

mod common;
use common::*;
use rcsph_post::crackmap::{level_color, CRACK_MAP_SIZE};
use rcsph_post::plots::PLOT_SIZE;
use std::path::Path;

fn run_ok(args: &[&str]) -> std::process::Output {
    let o = post(args);
    assert!(
        o.status.success(),
        "rcsph-post {args:?} failed: {}",
        stderr(&o)
    );
    o
}

/// The crack CSV's `particles_at_level` column.
fn csv_counts(path: &Path) -> Vec<usize> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|&h| h == "particles_at_level")
        .unwrap();
    lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect()
}

fn hand_counts(beam: Beam, t: f64) -> Vec<usize> {
    let mut c = vec![0; LEVELS.len() + 1];
    for p in (0..beam.len()).filter(|&p| beam.tag(p) == 0) {
        c[beam.hand_level(p, t)] += 1;
    }
    c
}

#[test]
fn full_run_outputs_and_hand_counted_crack_maps() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("k2000");
    let beam = Beam::MEDIUM;
    write_run(&run, beam);
    let out = run_ok(&[run.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("converted 5 frame(s)"), "{stdout}");

    for i in 0..5 {
        assert!(run.join(format!("vtk/frame_{i:04}.vtu")).is_file());
    }
    let pvd = std::fs::read_to_string(run.join("vtk/series.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet ").count(), 5);
    assert_eq!(
        std::fs::read_to_string(run.join("vtk/materials.csv")).unwrap(),
        "material,name\n0,concrete\n1,steel\n"
    );

    // Peak deflection at 4.2 ms: nearest frame is frame 2 (4 ms); last is frame 4.
    let peak = hand_counts(beam, FRAME_TIMES[2]);
    let last = hand_counts(beam, FRAME_TIMES[4]);
    assert_eq!(csv_counts(&run.join("cracks/crack_peak.csv")), peak);
    assert_eq!(csv_counts(&run.join("cracks/crack_last.csv")), last);
    // The field is built so that the peak frame stops at level 1 and the last frame reaches 3.
    assert!(peak[1] > 0 && peak[2] == 0 && peak[3] == 0, "{peak:?}");
    assert!(last.iter().all(|&c| c > 0), "{last:?}");
    let csv = std::fs::read_to_string(run.join("cracks/crack_peak.csv")).unwrap();
    assert!(
        csv.lines().nth(1).unwrap().starts_with("2,0.004,0,"),
        "{csv}"
    );

    // Pictures: stated size, not blank; the crack colours present exactly where the levels are.
    for (name, size) in [
        ("cracks/crack_peak.png", CRACK_MAP_SIZE),
        ("cracks/crack_last.png", CRACK_MAP_SIZE),
        ("plots/deflection.png", PLOT_SIZE),
        ("plots/forces.png", PLOT_SIZE),
        ("plots/energy.png", PLOT_SIZE),
    ] {
        let (w, h, data, ch) = read_png(&run.join(name));
        assert_eq!((w, h), size, "{name}");
        let var = pixel_variance(&data, ch);
        assert!(var > 100.0, "{name} looks blank: grey-level variance {var}");
    }
    // Axis titles are drawn: dark text pixels under the x axis (where "time (ms)" goes) and
    // left of the y axis, which only the bundled font can have put there.
    let (w, _, data, ch) = read_png(&run.join("plots/deflection.png"));
    let dark_in = |x0: usize, x1: usize, y0: usize, y1: usize| {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let p = (y * w as usize + x) * ch;
                data[p..p + 3].iter().map(|&v| v as u32).sum::<u32>() < 3 * 100
            })
            .count()
    };
    assert!(dark_in(500, 700, 755, 790) > 50, "no x-axis title");
    assert!(dark_in(10, 40, 200, 600) > 50, "no y-axis title");
    assert_eq!(
        dark_in(500, 700, 792, 800),
        0,
        "the bottom margin stays blank"
    );

    let (_, _, peak_px, ch) = read_png(&run.join("cracks/crack_peak.png"));
    let (_, _, last_px, _) = read_png(&run.join("cracks/crack_last.png"));
    let rgb = |k: usize| {
        let c = level_color(k, LEVELS.len());
        [c.0, c.1, c.2]
    };
    // Swatches in the legend use every level's colour, so compare against a swatch's area.
    let swatch = 18 * 16;
    for k in 0..=3 {
        assert!(
            count_color(&last_px, ch, rgb(k)) > swatch,
            "level {k} missing from the last crack map"
        );
    }
    assert!(count_color(&peak_px, ch, rgb(1)) > swatch);
    assert!(
        count_color(&peak_px, ch, rgb(3)) < 2 * swatch,
        "no level-3 particles at the peak frame"
    );

    // Summary numbers from the history: peak 30 mm at 4.2 ms, residual 12 mm, 250 kN.
    let summary = std::fs::read_to_string(run.join("plots/summary.csv")).unwrap();
    let row: Vec<&str> = summary.lines().nth(1).unwrap().split(',').collect();
    let v = |i: usize| row[i].parse::<f64>().unwrap();
    // Titles and the summary name a run by its folder and the folder's parent.
    let parent = dir.path().canonicalize().unwrap();
    assert_eq!(
        row[0],
        format!("{}/k2000", parent.file_name().unwrap().to_str().unwrap())
    );
    assert!(
        (v(1) - 30.0).abs() < 1e-9 && (v(2) - 4.2).abs() < 1e-9,
        "{summary}"
    );
    assert!(
        (v(3) - 12.0).abs() < 1e-9 && (v(4) - 250.0).abs() < 1e-9,
        "{summary}"
    );
}

#[test]
fn frame_selection_writes_only_the_chosen_frames() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    write_run(&run, Beam::SMALL);
    let r = run.to_str().unwrap();
    run_ok(&[r, "--frames", "last"]);
    let pvd = std::fs::read_to_string(run.join("vtk/series.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet ").count(), 1);
    assert!(
        pvd.contains("timestep=\"0.008\"") && pvd.contains("frame_0004.vtu"),
        "{pvd}"
    );
    assert!(!run.join("vtk/frame_0000.vtu").exists());

    run_ok(&[r, "--frames", "0.0041,0,0.0039"]);
    let pvd = std::fs::read_to_string(run.join("vtk/series.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet ").count(), 2, "{pvd}");
    assert!(
        pvd.contains("frame_0000.vtu") && pvd.contains("frame_0002.vtu"),
        "{pvd}"
    );
    assert!(!run.join("vtk/frame_0001.vtu").exists());

    // Other levels change the classes: with one level at 0.005 there are two classes.
    run_ok(&[r, "--levels", "0.005", "--frames", "last"]);
    assert_eq!(csv_counts(&run.join("cracks/crack_last.csv")).len(), 2);
}

#[test]
fn outputs_do_not_depend_on_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let mut runs = Vec::new();
    for threads in ["1", "2", "5"] {
        // Same folder name: it appears in the plot titles.
        let run = dir.path().join(format!("t{threads}")).join("case/run");
        write_run(&run, Beam::SMALL);
        let o = std::process::Command::new(bin())
            .arg(&run)
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        runs.push(run);
    }
    let files = [
        "vtk/frame_0000.vtu",
        "vtk/frame_0003.vtu",
        "vtk/series.pvd",
        "cracks/crack_last.vtu",
        "cracks/crack_peak.csv",
        "cracks/crack_last.png",
        "plots/energy.png",
    ];
    for f in files {
        let a = std::fs::read(runs[0].join(f)).unwrap();
        for r in &runs[1..] {
            assert!(
                a == std::fs::read(r.join(f)).unwrap(),
                "{f} differs between thread counts"
            );
        }
    }
}

#[test]
fn compare_overlays_runs_and_tabulates_peaks() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("coarse"), dir.path().join("fine"));
    for (run, scale) in [(&a, 1.0), (&b, 0.5)] {
        std::fs::create_dir_all(run).unwrap();
        std::fs::write(run.join("history.csv"), history_text(scale)).unwrap();
    }
    // The solver's every-step peak force: above the fine run's rows' peak (a spike between two
    // rows) it is the one tabulated, below the coarse run's it changes nothing.
    std::fs::write(a.join("summary.json"), r#"{"peak_impact_force_n": 100e3}"#).unwrap();
    std::fs::write(b.join("summary.json"), r#"{"peak_impact_force_n": 400e3}"#).unwrap();
    let fig = dir.path().join("figs/cmp.png");
    run_ok(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "-o",
        fig.to_str().unwrap(),
    ]);
    let (w, h, data, ch) = read_png(&fig);
    assert_eq!((w, h), PLOT_SIZE);
    assert!(pixel_variance(&data, ch) > 100.0);
    let csv = std::fs::read_to_string(dir.path().join("figs/cmp.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3, "{csv}");
    assert_eq!(rows[0][3], "residual_deflection_mm_mean_of_last_10pct");
    // These histories have no relative_disp_m column: its residual is left empty.
    assert_eq!(
        rows[0][5],
        "residual_relative_to_supports_mm_mean_of_last_10pct"
    );
    assert!(rows[1..].iter().all(|r| r[5].is_empty()), "{csv}");
    for (row, (name, s)) in rows[1..].iter().zip([("coarse", 1.0), ("fine", 0.5)]) {
        let v = |i: usize| row[i].parse::<f64>().unwrap();
        assert_eq!(row[0], name);
        assert!((v(1) - 30.0 * s).abs() < 1e-9, "{csv}");
        assert!((v(2) - 4.2).abs() < 1e-9, "{csv}");
        assert!((v(3) - 12.0 * s).abs() < 1e-9, "{csv}");
        let force = if name == "fine" { 400.0 } else { 250.0 * s };
        assert!((v(4) - force).abs() < 1e-9, "{csv}");
    }
    // A summary that is not JSON is refused, naming it.
    std::fs::write(b.join("summary.json"), "{peak").unwrap();
    let o = post(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "-o",
        fig.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("summary.json"), "{}", stderr(&o));
}

/// `rcsph-post sections`: the CSV's forces are the hand sums of the frame's sigma_xx over the
/// chosen columns (each particle standing for dx^2), and a station off the beam exits 2 naming it.
#[test]
fn sections_sum_the_columns_stresses() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let beam = Beam::SMALL;
    write_run(&run, beam);
    let csv = dir.path().join("sections.csv");
    let (r, c) = (run.to_str().unwrap(), csv.to_str().unwrap());
    run_ok(&[
        "sections",
        r,
        "--at",
        "0.0,0.052",
        "--frames",
        "last",
        "-o",
        c,
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|&h| h == name).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 2);
    let frame = beam.frame(FRAME_TIMES.len() - 1);
    let a = beam.dx * beam.dx;
    for (row, x) in rows.iter().zip([0.005, 0.055]) {
        let members: Vec<usize> = (0..beam.len())
            .filter(|&p| (beam.initial(p)[0] - x).abs() < 1e-9)
            .collect();
        let n: f64 = members.iter().map(|&p| frame.stress[p][0] * a).sum();
        let bars: f64 = members
            .iter()
            .filter(|&&p| beam.tag(p) == rcsph_exchange::Tag::MainBar as u8)
            .map(|&p| frame.stress[p][0] * a)
            .sum();
        assert!((row[col("x_m")] - x).abs() < 1e-12, "{row:?}");
        assert_eq!(row[col("particles")] as usize, beam.ny * beam.nz);
        assert!(
            (row[col("axial_n")] - n).abs() < 1e-9 * n.abs(),
            "{row:?} vs {n}"
        );
        assert!((row[col("bar_force_n")] - bars).abs() < 1e-9 * bars.abs());
        let pull: f64 = members
            .iter()
            .filter(|&&p| beam.tag(p) == rcsph_exchange::Tag::MainBar as u8)
            .map(|&p| (frame.stress[p][0] * a).max(0.0))
            .sum();
        assert!((row[col("bar_tension_n")] - pull).abs() <= 1e-9 * pull.abs());
        assert_eq!(row[col("time_s")], FRAME_TIMES[4]);
    }
    let o = post(&["sections", r, "--at", "3.0", "-o", c]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("x = 3"), "{}", stderr(&o));
}

/// `rcsph-solve --restart CKPT -o NEW` carries the frame numbering on, so NEW's frames may start
/// at frame 2: post takes them under their own numbers, and each output equals the one the
/// uninterrupted directory gives for the same frame.
#[test]
fn a_directory_whose_frames_start_later_is_posted_under_its_frame_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, restarted) = (dir.path().join("whole"), dir.path().join("restarted"));
    let beam = Beam::MEDIUM;
    write_run(&whole, beam);
    write_run(&restarted, beam);
    for i in 0..2 {
        std::fs::remove_file(rcsph_exchange::frame::rundir::frame_path(&restarted, i)).unwrap();
    }
    run_ok(&[whole.to_str().unwrap()]);
    let out = run_ok(&[restarted.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("converted 3 frame(s)"), "{stdout}");
    for i in 0..2 {
        assert!(!restarted.join(format!("vtk/frame_{i:04}.vtu")).exists());
    }
    for i in 2..5 {
        let name = format!("vtk/frame_{i:04}.vtu");
        assert_eq!(
            std::fs::read(restarted.join(&name)).unwrap(),
            std::fs::read(whole.join(&name)).unwrap(),
            "{name}"
        );
    }
    let pvd = std::fs::read_to_string(restarted.join("vtk/series.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet ").count(), 3);
    assert!(
        pvd.contains("frame_0002.vtu") && !pvd.contains("frame_0001.vtu"),
        "{pvd}"
    );
    assert_eq!(
        std::fs::read(restarted.join("cracks/crack_last.csv")).unwrap(),
        std::fs::read(whole.join("cracks/crack_last.csv")).unwrap()
    );
}
