//! `rcsph-solve PARTICLES.bin -o RUNDIR [--set key=value]... [--end-time T] [--threads N]
//! [--restart CHECKPOINT] [--scalar]`, and `rcsph-solve material-point PATH.toml`.
//!
//! Exit status: 0 done, 1 cannot write output, 2 bad input, 3 unstable run, 130 interrupted
//! (a checkpoint was written).

use clap::{Parser, Subcommand};
use rcsph_solve::run::{self, Options, RunError};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "rcsph-solve",
    version,
    about = "Explicit SPH solver for RC beams under impact",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Particle set written by rcsph-prep (not needed with --restart).
    #[arg(required_unless_present_any = ["restart"])]
    particles: Option<PathBuf>,
    /// Run directory (default with --restart: the checkpoint's run directory).
    #[arg(short = 'o', long = "output", required_unless_present_any = ["restart"])]
    output: Option<PathBuf>,
    /// Override a scene key, e.g. --set numerics.cfl=0.2 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Simulated end time (s); overrides numerics.end_time.
    #[arg(long)]
    end_time: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Continue from this checkpoint.
    #[arg(long)]
    restart: Option<PathBuf>,
    /// No progress output.
    #[arg(long, short)]
    quiet: bool,
    /// Evaluate the neighbour passes with the scalar code even where the CPU has AVX2: the
    /// results are the same bit for bit, so this is for timing the two.
    #[arg(long)]
    scalar: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Drive one material point through a strain path described by a TOML file.
    MaterialPoint { path: PathBuf },
    /// Print the scene a particle set or a checkpoint was made from (TOML, every default
    /// filled in): the settings that made a run.
    Scene { file: PathBuf },
}

fn main() {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::MaterialPoint { path }) => {
            if let Err(e) = rcsph_solve::material_point::run(&path) {
                eprintln!("rcsph-solve: {e:#}");
                std::process::exit(2);
            }
            return;
        }
        Some(Command::Scene { file }) => {
            match rcsph_exchange::codec::read_scene_text(&file) {
                Ok((_, text)) => print!("{text}"),
                Err(e) => {
                    eprintln!("rcsph-solve: {e}");
                    std::process::exit(2);
                }
            }
            return;
        }
        None => {}
    }
    let opts = Options {
        threads: cli.threads,
        end_time: cli.end_time,
        overrides: cli.set,
        quiet: cli.quiet,
        scalar: cli.scalar,
    };
    let result = match &cli.restart {
        Some(ckpt) => {
            // RUN/checkpoints/ckpt_X.bin -> RUN
            let run_dir = cli.output.clone().unwrap_or_else(|| {
                ckpt.parent()
                    .and_then(|p| p.parent())
                    .map(PathBuf::from)
                    .unwrap_or_else(|| PathBuf::from("."))
            });
            run::run_restart(ckpt, &run_dir, &opts)
        }
        None => {
            let particles = cli
                .particles
                .as_ref()
                .expect("clap requires PARTICLES without --restart");
            let out = cli
                .output
                .as_ref()
                .expect("clap requires -o without --restart");
            run::read_particles(particles).and_then(|set| run::run_particles(&set, out, &opts))
        }
    };
    match result {
        Ok(s) => {
            if !cli.quiet {
                eprintln!(
                    "rcsph-solve: {} steps in {:.2} s ({:.3e} particle-steps/s), to step {} at t = {:e} s, energy error {:.2e}",
                    s.steps_this_run,
                    s.wall_s,
                    s.particle_steps_per_s,
                    s.steps,
                    s.end_time_s,
                    s.final_energy_error
                );
            }
        }
        Err(e) => {
            eprintln!("rcsph-solve: {e}");
            std::process::exit(match e {
                RunError::Interrupted(_) => 130,
                ref other => other.exit_code(),
            });
        }
    }
}
