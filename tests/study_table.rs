//! `workflows/study/table.sh`, the study's table and Richardson step, on synthetic runs whose
//! answer is known: a first-order sequence must give p = 1 and its limit; a diverging and a
//! non-monotone sequence must be refused rather than extrapolated, and every run's error against
//! the limit goes into the table and `pareto.csv`. A study split over two output folders, the
//! older one's rows carried in its `rows.txt`, gives the table of one folder holding every run.
//! Uneven refinement ratios (25 / 16.7 / 10 mm) give their order and limit too, and an earlier
//! row without a wall time ("-") is printed as such and kept out of `pareto.csv`. Asked to,
//! the script takes the finest run as the reference where there is no limit. A quarter model is
//! its dx's resolution point where no half model has that dx, and only then.

use std::fs;
use std::path::Path;
use std::process::Command;

/// A finished study case with the given peak (m), as `rcsph-solve` would leave it.
fn case(out: &Path, dx: &str, peak: f64) {
    case_named(out, &format!("dx{dx}_eta1.3_cfl0.3"), peak);
}

/// The same for the case `name` (a quarter model, another model).
fn case_named(out: &Path, name: &str, peak: f64) {
    let run = out.join(name).join("run");
    fs::create_dir_all(&run).unwrap();
    fs::write(
        run.join("summary.json"),
        format!(
            r#"{{"particles": 10, "steps": 20, "wall_s": 3.0, "particle_steps_per_s": 66.0, "peak_midspan_disp_m": {peak}, "peak_midspan_time_s": 0.04}}"#
        ),
    )
    .unwrap();
    fs::write(
        run.join("history.csv"),
        format!("step,time_s,midspan_disp_m,energy_error\n0,0.0,0.0,0.0\n20,0.05,{peak},-1e-4\n"),
    )
    .unwrap();
}

/// The table's Markdown, and `pareto.csv` where the script wrote one.
fn table_and_pareto(peaks: [f64; 3]) -> (String, Option<String>) {
    let dir = tempfile::tempdir().unwrap();
    for (dx, p) in ["0.01", "0.02", "0.04"].iter().zip(peaks) {
        case(dir.path(), dx, p);
    }
    let t = run_table(dir.path(), &[]);
    let pareto = fs::read_to_string(dir.path().join("pareto.csv")).ok();
    (t, pareto)
}

/// `table.sh OUT [EARLIER_ROWS...]`'s Markdown.
fn run_table(out: &Path, earlier: &[&Path]) -> String {
    run_table_with(out, earlier, "")
}

/// The same with `REFERENCE` set (empty: unset).
fn run_table_with(out: &Path, earlier: &[&Path], reference: &str) -> String {
    let script = rcsph_e2e::root().join("workflows/study/table.sh");
    let mut cmd = Command::new("bash");
    cmd.arg(script).arg(out).args(earlier);
    if !reference.is_empty() {
        cmd.env("REFERENCE", reference);
    }
    let res = cmd.output().unwrap();
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    String::from_utf8(res.stdout).unwrap()
}

fn table(peaks: [f64; 3]) -> String {
    table_and_pareto(peaks).0
}

#[test]
fn first_order_sequence_extrapolates_to_its_limit() {
    // peak = 0.1 + 0.2 dx: order 1, limit 100 mm, errors 2, 4, 8 %.
    let t = table([0.102, 0.104, 0.108]);
    assert!(
        t.contains("observed order p = 1.00, extrapolated peak 100.00 mm"),
        "{t}"
    );
    assert!(t.contains("| 0.04 | 108.00 | +8.0 % |"), "{t}");
    assert!(
        t.contains("| dx0.01_eta1.3_cfl0.3 | 10 | 20 | 3.0 |"),
        "{t}"
    );
    // Every row gets its error against the limit, in the table and in pareto.csv.
    assert!(t.contains("| 1.0e-04 | +4.0 % |"), "{t}");
    let (_, pareto) = table_and_pareto([0.102, 0.104, 0.108]);
    assert_eq!(
        pareto.as_deref(),
        Some(
            "case,wall_s,peak_m,error\ndx0.01_eta1.3_cfl0.3,3.0,0.102,0.02\n\
             dx0.02_eta1.3_cfl0.3,3.0,0.104,0.04\ndx0.04_eta1.3_cfl0.3,3.0,0.108,0.08\n"
        )
    );
}

#[test]
fn second_order_sequence_gives_order_two() {
    // peak = 0.1 - 10 dx^2.
    let t = table([0.099, 0.096, 0.084]);
    assert!(
        t.contains("observed order p = 2.00, extrapolated peak 100.00 mm"),
        "{t}"
    );
}

/// `REFERENCE=finest`: without a limit, the differences from the finest run's peak go into
/// the table and `pareto.csv`, and the table says they are not errors against a converged answer
/// (the K2000 study since its fourth point, docs/tradeoffs.md).
#[test]
fn without_a_limit_the_finest_run_can_be_the_reference() {
    let dir = tempfile::tempdir().unwrap();
    for (dx, p) in [("0.01", 0.150), ("0.02", 0.120), ("0.04", 0.100)] {
        case(dir.path(), dx, p);
    }
    let t = run_table_with(dir.path(), &[], "finest");
    assert!(t.contains("(they diverge)"), "{t}");
    assert!(
        t.contains("differences from the finest resolution run (dx = 0.01 m, peak 150.00 mm)"),
        "{t}"
    );
    assert!(t.contains("| 1.0e-04 | -33.3 % |"), "{t}");
    assert_eq!(
        fs::read_to_string(dir.path().join("pareto.csv")).unwrap(),
        "case,wall_s,peak_m,error\ndx0.01_eta1.3_cfl0.3,3.0,0.15,0\n\
         dx0.02_eta1.3_cfl0.3,3.0,0.12,-0.2\ndx0.04_eta1.3_cfl0.3,3.0,0.1,-0.333333\n"
    );
    // Unset, the same runs give no pareto.csv.
    run_table(dir.path(), &[]);
    assert!(!dir.path().join("pareto.csv").exists());
}

#[test]
fn diverging_and_non_monotone_sequences_are_refused() {
    let t = table([0.150, 0.120, 0.100]);
    assert!(
        t.contains("(they diverge): no Richardson extrapolation"),
        "{t}"
    );
    let (t, pareto) = table_and_pareto([0.110, 0.120, 0.100]);
    assert!(t.contains("not monotone in dx"), "{t}");
    assert_eq!(pareto, None, "no reference, no pareto.csv");
}

#[test]
fn earlier_rows_complete_a_study_split_over_two_folders() {
    let peaks = [("0.01", 0.102), ("0.02", 0.104), ("0.04", 0.108)];
    let whole = tempfile::tempdir().unwrap();
    for (dx, p) in peaks {
        case(whole.path(), dx, p);
    }
    let expected = run_table(whole.path(), &[]);
    // The two coarse runs were made first, elsewhere; only their rows.txt is left.
    let first = tempfile::tempdir().unwrap();
    for (dx, p) in &peaks[1..] {
        case(first.path(), dx, *p);
    }
    run_table(first.path(), &[]);
    let rows = first.path().join("rows.txt");
    let later = tempfile::tempdir().unwrap();
    case(later.path(), peaks[0].0, peaks[0].1);
    assert_eq!(run_table(later.path(), &[rows.as_path()]), expected);
    assert_eq!(
        fs::read_to_string(later.path().join("rows.txt")).unwrap(),
        fs::read_to_string(whole.path().join("rows.txt")).unwrap()
    );
    // A run in the folder wins over an earlier row of the same name.
    let stale = later.path().join("stale.txt");
    fs::write(
        &stale,
        "dx0.01_eta1.3_cfl0.3 10 20 3.0 66.0 0.5 0.04 0.5 1e-4 -\n",
    )
    .unwrap();
    assert_eq!(
        run_table(later.path(), &[rows.as_path(), stale.as_path()]),
        expected
    );
    // Without them the study has two resolutions and no extrapolation.
    assert!(run_table(first.path(), &[]).contains("fewer than three resolution runs"));
}

#[test]
fn uneven_refinement_ratios_recover_order_and_limit() {
    // The fixed-crack study's resolutions, 25 / 16.7 / 10 mm (ratios 1.5 and 1.67), with
    // peak = 0.07 - 0.5 dx^1.5: the bisection must find p = 1.5 and 70 mm, not assume one ratio.
    let dir = tempfile::tempdir().unwrap();
    for dx in ["0.01", "0.0166666666666667", "0.025"] {
        let h: f64 = dx.parse().unwrap();
        case(dir.path(), dx, 0.07 - 0.5 * h.powf(1.5));
    }
    let t = run_table(dir.path(), &[]);
    assert!(
        t.contains("observed order p = 1.50, extrapolated peak 70.00 mm"),
        "{t}"
    );
    // 0.07 - 0.5 * 0.025^1.5 = 68.02 mm, 2.8 % below the limit.
    assert!(t.contains("| 0.025 | 68.02 | -2.8 % |"), "{t}");
}

#[test]
fn an_untimed_earlier_row_has_no_wall_time_and_no_pareto_point() {
    // A run made in pieces (restarted on other days) has no one wall time: its row says "-",
    // the table prints "-" (not 0.0 s) and pareto.csv leaves it out rather than at 0 s.
    let dir = tempfile::tempdir().unwrap();
    case(dir.path(), "0.02", 0.104);
    case(dir.path(), "0.04", 0.108);
    let rows = dir.path().join("earlier.txt");
    fs::write(
        &rows,
        "dx0.01_eta1.3_cfl0.3 10 20 - - 0.102 0.04 0.102 1e-4 -\n",
    )
    .unwrap();
    let t = run_table(dir.path(), &[rows.as_path()]);
    assert!(
        t.contains("| dx0.01_eta1.3_cfl0.3 | 10 | 20 | - | - | 102.00 |"),
        "{t}"
    );
    assert!(t.contains("| 0.01 | 102.00 | +2.0 % | - |"), "{t}");
    assert!(t.contains("extrapolated peak 100.00 mm"), "{t}");
    assert_eq!(
        fs::read_to_string(dir.path().join("pareto.csv")).unwrap(),
        "case,wall_s,peak_m,error\ndx0.02_eta1.3_cfl0.3,3.0,0.104,0.04\n\
         dx0.04_eta1.3_cfl0.3,3.0,0.108,0.08\n"
    );
}

/// The sweep's finest point is the 6.25 mm quarter model (the half model would cost twice as
/// much): a quarter run is its dx's resolution point where no half run has that dx, and a half
/// run wins where both have one (the quarter run at 0.02 has a wrong peak here, and must not
/// move the limit).
#[test]
fn a_quarter_model_is_a_resolution_point_only_where_no_half_model_has_its_dx() {
    // peak = 0.1 + 0.2 dx at 0.01 (quarter), 0.02 and 0.04 (half): order 1, limit 100 mm.
    let dir = tempfile::tempdir().unwrap();
    case_named(dir.path(), "dx0.01_eta1.3_cfl0.3_quarter", 0.102);
    case(dir.path(), "0.02", 0.104);
    case(dir.path(), "0.04", 0.108);
    case_named(dir.path(), "dx0.02_eta1.3_cfl0.3_quarter", 0.150);
    let t = run_table(dir.path(), &[]);
    assert!(
        t.contains("Richardson from dx = 0.01, 0.02, 0.04 m: observed order p = 1.00, extrapolated peak 100.00 mm"),
        "{t}"
    );
    assert!(t.contains("| 0.04 | 108.00 | +8.0 % |"), "{t}");
    // The quarter at 0.02 is still a row of the same model, with its error against the limit.
    assert!(
        t.contains("| dx0.02_eta1.3_cfl0.3_quarter | 10 | 20 | 3.0 |"),
        "{t}"
    );
    assert!(t.contains("| +50.0 % |"), "{t}");
    // And the finest reference is the quarter run where asked for and there is no limit.
    let dir = tempfile::tempdir().unwrap();
    case_named(dir.path(), "dx0.01_eta1.3_cfl0.3_quarter", 0.150);
    case(dir.path(), "0.02", 0.120);
    case(dir.path(), "0.04", 0.100);
    let t = run_table_with(dir.path(), &[], "finest");
    assert!(t.contains("(dx = 0.01 m, peak 150.00 mm)"), "{t}");
}
