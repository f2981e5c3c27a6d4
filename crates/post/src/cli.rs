//! The command line: `rcsph-post RUNDIR [--levels ..] [--frames ..]` and
//! `rcsph-post compare RUN... -o FIG.png`, `rcsph-post pareto TABLE.csv -o FIG.png` and
//! `rcsph-post sections RUN --at X1,X2 -o FILE.csv`. Parses, runs, prints what was written, and turns
//! errors into a message on stderr and the exit status of [`PostError::exit_code`].

use crate::compare::compare;
use crate::cracks::Levels;
use crate::error::PostError;
use crate::pareto::pareto;
use crate::pipeline::{post_run, FrameSelection, PostOptions};
use crate::sections::{run_sections, to_csv, Stations};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "rcsph-post",
    version,
    about = "Post-process an rcsph-solve run: VTU frames and series.pvd, crack maps, history plots.",
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
pub struct Cli {
    /// Run directory written by rcsph-solve (history.csv, frames/).
    #[arg(required = true)]
    pub rundir: Option<PathBuf>,
    /// Crack levels as strains (not microstrain), increasing; the paper uses 0.005,0.010 for
    /// K2000 and 0.004,0.008,0.011 for S800.
    #[arg(long, value_parser = Levels::parse, default_value = "0.004,0.008,0.011")]
    pub levels: Levels,
    /// Frames to convert to VTU: all, last, or a comma list of times in seconds (nearest frame).
    #[arg(long, value_parser = FrameSelection::parse, default_value = "all")]
    pub frames: FrameSelection,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Overlay the mid-span deflection histories of several runs; writes FIG.png and FIG.csv.
    Compare {
        /// Run directories (only their history.csv is read).
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        /// Output figure (.png); the CSV of peak values goes next to it with the same stem.
        #[arg(short = 'o', long = "output", required = true)]
        output: PathBuf,
    },
    /// Wall time against |error| of a study's runs, log-log, with the Pareto front; writes
    /// FIG.png and FIG.front.csv (the front).
    Pareto {
        /// CSV with the columns case, wall_s, error (relative, signed), e.g. a study's pareto.csv.
        table: PathBuf,
        /// Output figure (.png); the front's CSV goes next to it with the same stem.
        #[arg(short = 'o', long = "output", required = true)]
        output: PathBuf,
    },
    /// Axial force and bending moment across cross-sections x = const of the beam, split into
    /// main bars and concrete, for each selected frame; writes FILE.csv.
    Sections {
        /// Run directory written by rcsph-solve.
        run: PathBuf,
        /// Initial x of the sections (m), a comma list; each is the nearest particle column.
        #[arg(long, value_parser = Stations::parse, required = true)]
        at: Stations,
        /// Frames: all, last, or a comma list of times in seconds (nearest frame).
        #[arg(long, value_parser = FrameSelection::parse, default_value = "all")]
        frames: FrameSelection,
        /// Output CSV.
        #[arg(short = 'o', long = "output", required = true)]
        output: PathBuf,
    },
    /// Spacings of consecutive main-bar particles, in lattice spacings, per bar line and
    /// frame: a gap (a bar that comes apart) and pairing (the tensile instability); writes
    /// FILE.csv.
    Bars {
        /// Run directory written by rcsph-solve.
        run: PathBuf,
        /// Frames: all, last, or a comma list of times in seconds (nearest frame).
        #[arg(long, value_parser = FrameSelection::parse, default_value = "all")]
        frames: FrameSelection,
        /// Output CSV.
        #[arg(short = 'o', long = "output", required = true)]
        output: PathBuf,
    },
}

/// Runs the command line `args` (including the program name); returns the exit status.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return e.exit_code();
        }
    };
    match execute(cli) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("rcsph-post: error: {e}");
            e.exit_code()
        }
    }
}

fn execute(cli: Cli) -> Result<(), PostError> {
    match (cli.command, cli.rundir) {
        (Some(Command::Compare { runs, output }), _) => {
            let csv = compare(&runs, &output)?;
            println!("wrote {}", output.display());
            println!("wrote {}", csv.display());
        }
        (Some(Command::Pareto { table, output }), _) => {
            let csv = pareto(&table, &output)?;
            println!("wrote {}", output.display());
            println!("wrote {}", csv.display());
        }
        (
            Some(Command::Sections {
                run,
                at,
                frames,
                output,
            }),
            _,
        ) => {
            let run = crate::rundir::RunDir::open(&run)?;
            let rows = run_sections(&run, &frames, &at.0)?;
            rcsph_exchange::codec::write_atomic(&output, to_csv(&rows).as_bytes())
                .map_err(|e| PostError::output(&output, e))?;
            println!("wrote {} ({} sections)", output.display(), rows.len());
        }
        (
            Some(Command::Bars {
                run,
                frames,
                output,
            }),
            _,
        ) => {
            let run = crate::rundir::RunDir::open(&run)?;
            let rows = crate::bars::run_bars(&run, &frames)?;
            rcsph_exchange::codec::write_atomic(&output, crate::bars::to_csv(&rows).as_bytes())
                .map_err(|e| PostError::output(&output, e))?;
            let worst = rows.iter().fold((0.0, 0.0), |(g, p): (f64, f64), r| {
                (g.max(r.max_spacing), p.max(r.pairing))
            });
            if rows.is_empty() {
                println!(
                    "wrote {} (no main-bar particles in the frames: the header only)",
                    output.display()
                );
            } else {
                println!(
                    "wrote {} ({} bar lines; largest spacing {:.3} dx, largest pairing {:.3} dx)",
                    output.display(),
                    rows.len(),
                    worst.0,
                    worst.1
                );
            }
        }
        (None, Some(rundir)) => {
            let report = post_run(
                &rundir,
                &PostOptions {
                    levels: cli.levels,
                    frames: cli.frames,
                },
            )?;
            println!("converted {} frame(s) to VTU", report.vtu_frames.len());
            for s in &report.crack_maps {
                let counts: Vec<String> = s
                    .counts
                    .iter()
                    .enumerate()
                    .map(|(k, c)| format!("level {k}: {c}"))
                    .collect();
                println!(
                    "crack map, frame {} (t = {} s): {}",
                    s.frame_index,
                    s.time,
                    counts.join(", ")
                );
            }
            for f in &report.files {
                println!("wrote {}", f.display());
            }
        }
        (None, None) => return Err(PostError::Input("give a run directory (see --help)".into())),
    }
    Ok(())
}
