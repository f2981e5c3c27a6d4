//! Running to the end time: the output schedule (history, frames, checkpoints), progress,
//! signals, the instability stop, and the summary; thread pools for the entry points.

use super::*;

impl Solver {
    fn write_frame(&mut self, run: &Path) -> Result<(), RunError> {
        let f = frames::frame(
            &self.state,
            &self.materials,
            &self.d.names,
            self.clock.time,
            self.clock.step,
        );
        codec::write_file(
            FileKind::Frame,
            &rundir::frame_path(run, self.clock.frame_index),
            &f,
        )
        .map_err(out_err)?;
        self.clock.frame_index += 1;
        Ok(())
    }

    /// Advances to `numerics.end_time`, writing into `run`. `fresh` writes the initial frame,
    /// history row and checkpoint first.
    pub fn run(
        &mut self,
        run: &Path,
        fresh: bool,
        quiet: bool,
        threads: usize,
    ) -> Result<Summary, RunError> {
        for dir in [
            run.to_path_buf(),
            run.join(rundir::FRAMES),
            run.join(rundir::CHECKPOINTS),
        ] {
            std::fs::create_dir_all(&dir)
                .map_err(|e| RunError::Output(format!("{}: cannot create: {e}", dir.display())))?;
        }
        let hist_path = run.join(rundir::HISTORY);
        let (mut history, note) = if fresh {
            History::create(&hist_path).map(|h| (h, None))
        } else {
            History::resume(&hist_path, self.clock.step)
        }
        .map_err(|e| RunError::Output(format!("{}: {e}", hist_path.display())))?;
        if let Some(note) = note {
            eprintln!("rcsph-solve: {note}");
        }
        let mut last_ckpt: Option<PathBuf> = None;
        if fresh {
            history.write(&self.row()).map_err(out_err)?;
            self.write_frame(run)?;
            // Every checkpoint has its history on disk, so a restart after SIGKILL keeps it.
            history.flush().map_err(out_err)?;
            last_ckpt = Some(checkpoint::write(run, &self.checkpoint()).map_err(out_err)?);
        }
        signals::install();
        let end = self.scene.numerics.end_time;
        let o = self.scene.output.clone();
        let mut progress = Progress::new(self.clock.time, end, self.clock.step, quiet);
        let started = Instant::now();
        let start_step = self.clock.step;
        self.pairs = 0;
        let start_selections = self.pair_selections();
        while self.clock.time < end {
            if let Some(sig) = signals::received() {
                history.flush().map_err(out_err)?;
                let p = checkpoint::write(run, &self.checkpoint()).map_err(out_err)?;
                progress.finish();
                return Err(RunError::Interrupted(format!(
                    "{} at step {}, t = {:e} s: wrote {}; continue with --restart {}",
                    signals::name(sig),
                    self.clock.step,
                    self.clock.time,
                    p.display(),
                    p.display()
                )));
            }
            self.step();
            if let Some(what) = self.instability() {
                history.flush().map_err(out_err)?;
                progress.finish();
                let ck = last_ckpt
                    .as_ref()
                    .map_or("none written in this session".to_string(), |p| {
                        p.display().to_string()
                    });
                return Err(RunError::Unstable(format!(
                    "unstable at step {}, t = {:e} s: {what}; the last good checkpoint is {ck}",
                    self.clock.step, self.clock.time
                )));
            }
            let t = self.clock.time;
            if due(&mut self.clock.next_history, o.history_every, t) {
                history.write(&self.row()).map_err(out_err)?;
            }
            if due(&mut self.clock.next_frame, o.frame_every, t) {
                self.write_frame(run)?;
            }
            if due(&mut self.clock.next_checkpoint, o.checkpoint_every, t) {
                history.flush().map_err(out_err)?;
                last_ckpt = Some(checkpoint::write(run, &self.checkpoint()).map_err(out_err)?);
            }
            progress.update(t, self.clock.step);
        }
        history.flush().map_err(out_err)?;
        checkpoint::write(run, &self.checkpoint()).map_err(out_err)?;
        progress.finish();
        let wall = started.elapsed().as_secs_f64();
        let steps = self.clock.step - start_step;
        let n = self.state.len();
        let zres = self.momentum_residual_z();
        let s = Summary {
            particles: n,
            steps: self.clock.step,
            steps_this_run: steps,
            end_time_s: self.clock.time,
            wall_s: wall,
            threads,
            particle_steps_per_s: (n as f64 * steps as f64) / wall.max(1e-12),
            // Both neighbour passes visit every ordered pair.
            pair_interactions_per_s: 2.0 * self.pairs as f64 / wall.max(1e-12),
            mean_neighbours: self.pairs as f64 / (n as f64 * steps.max(1) as f64),
            pass_code: self
                .code
                .ran(
                    self.scene.numerics.kernel_correction,
                    !self.d.group.is_empty(),
                )
                .to_string(),
            pair_selections: self.pair_selections() - start_selections,
            peak_midspan_disp_m: self.peaks.midspan,
            peak_midspan_time_s: self.peaks.midspan_time,
            peak_impact_force_n: self.peaks.force,
            peak_impact_force_time_s: self.peaks.force_time,
            final_energy_error: self.energy.error(),
            stress_work_j: self.energy.stress_work,
            material_dissipation_j: self.energy.material_dissipation,
            artificial_stress_work_j: self.energy.artificial_stress_work,
            momentum_residual_z_n_s: zres.map(|(r, _)| r),
            warnings: [
                summary::second_law_warnings(
                    self.energy.stress_work,
                    self.energy.material_dissipation,
                    self.energy.input(),
                ),
                summary::artificial_stress_warnings(
                    self.energy.artificial_stress_work,
                    self.energy.input(),
                ),
                summary::momentum_warnings(zres),
            ]
            .concat(),
        };
        for w in &s.warnings {
            eprintln!("rcsph-solve: warning: {w}");
        }
        s.write(&run.join(rundir::SUMMARY)).map_err(out_err)?;
        Ok(s)
    }
}

/// True when `time` has reached `next`; then moves `next` past `time` by whole intervals.
/// An interval of 0 is due every step.
fn due(next: &mut f64, every: f64, time: f64) -> bool {
    if every <= 0.0 {
        return true;
    }
    if time < *next {
        return false;
    }
    while *next <= time {
        *next += every;
    }
    true
}

/// Reads a particle set, naming the file in errors.
pub fn read_particles(path: &Path) -> Result<ParticleSet, RunError> {
    codec::read_file(FileKind::ParticleSet, path).map_err(|e| RunError::Input(e.to_string()))
}

fn pool(threads: Option<usize>) -> Result<(rayon::ThreadPool, usize), RunError> {
    let n = threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if n == 0 {
        return Err(RunError::Input("--threads 0: expected at least 1".into()));
    }
    let p = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| RunError::Output(e.to_string()))?;
    Ok((p, n))
}

/// A fresh run of `set` into `run`.
pub fn run_particles(set: &ParticleSet, run: &Path, opts: &Options) -> Result<Summary, RunError> {
    let scene = apply_overrides(&set.scene, &opts.overrides, opts.end_time)?;
    let (pool, n) = pool(opts.threads)?;
    pool.install(|| {
        let mut s = Solver::new(set, scene)?;
        if opts.scalar {
            s.set_pass_code(passes::Code::Scalar);
        }
        s.run(run, true, opts.quiet, n)
    })
}

/// Continues the checkpoint at `ckpt` into `run`.
pub fn run_restart(ckpt: &Path, run: &Path, opts: &Options) -> Result<Summary, RunError> {
    let ck = checkpoint::read(ckpt).map_err(|e| RunError::Input(e.to_string()))?;
    let scene = apply_overrides(&ck.scene, &opts.overrides, opts.end_time)?;
    let (pool, n) = pool(opts.threads)?;
    pool.install(|| {
        let mut s = Solver::from_checkpoint(ck, scene)?;
        if opts.scalar {
            s.set_pass_code(passes::Code::Scalar);
        }
        s.run(run, false, opts.quiet, n)
    })
}
