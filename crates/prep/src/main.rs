//! `rcsph-prep SCENE.toml -o PARTICLES.bin [--set key=value]... [--vtk PARTICLES.vtu]`
//!
//! Exit status 0 on success, 2 on any bad input (scene error, unreadable scene, unwritable
//! output), with one message on stderr naming the file, key, value and what is valid.

use clap::Parser;
use rcsph_exchange::codec::{self, FileKind};
use rcsph_exchange::vtu::{Compression, PointCloud};
use rcsph_exchange::Scene;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "rcsph-prep",
    version,
    about = "Turns a scene file (TOML, see docs/scene.md) into a particle set for rcsph-solve."
)]
struct Cli {
    /// The scene file.
    scene: PathBuf,
    /// Where to write the particle set (bincode with header).
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
    /// Override a scene key by its dotted name, e.g. --set numerics.dx=0.02 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Also write the particles as a VTU point cloud for ParaView.
    #[arg(long = "vtk", value_name = "PARTICLES.vtu")]
    vtk: Option<PathBuf>,
}

fn run(cli: &Cli) -> Result<String, String> {
    let scene = Scene::from_file(&cli.scene, &cli.set).map_err(|mut e| {
        // An override error happened on the command line, for this scene file.
        if e.file == "--set" {
            e.file = format!("{} (--set)", cli.scene.display());
        }
        e.to_string()
    })?;
    let label = cli.scene.display().to_string();
    let prepared = rcsph_prep::prepare(&scene, &label).map_err(|e| e.to_string())?;
    let set = &prepared.set;
    codec::write_file(FileKind::ParticleSet, &cli.output, set).map_err(|e| e.to_string())?;
    if let Some(vtk) = &cli.vtk {
        let mut pc = PointCloud::new(&set.position);
        pc.ints("material", set.material.iter().map(|&m| m as i32).collect())
            .ints("tag", set.tag.iter().map(|&t| t as u8 as i32).collect())
            .scalars("volume", set.volume.clone())
            .scalars("mass", set.mass.clone())
            .vectors("velocity", &set.velocity);
        pc.write(vtk, Compression::Zlib(6))?;
    }
    let mut text = format!(
        "rcsph-prep: {} -> {}",
        cli.scene.display(),
        cli.output.display()
    );
    if let Some(v) = &cli.vtk {
        text.push_str(&format!(" and {}", v.display()));
    }
    text.push('\n');
    text.push_str(&rcsph_prep::summary::render(&prepared));
    Ok(text)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(summary) => {
            print!("{summary}");
            ExitCode::SUCCESS
        }
        Err(msg) => {
            // One message, one line (the TOML parser's own messages span two).
            eprintln!("rcsph-prep: error: {}", msg.trim().replace('\n', "; "));
            ExitCode::from(2)
        }
    }
}
