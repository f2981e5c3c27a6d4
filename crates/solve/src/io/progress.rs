//! Progress of a run: an indicatif bar on a terminal, otherwise a plain line to stderr every few
//! seconds (logs of batch jobs stay readable).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

pub struct Progress {
    bar: Option<ProgressBar>,
    end_time: f64,
    started: Instant,
    start_step: u64,
    start_time: f64,
    last_line: Instant,
    quiet: bool,
}

/// The bar counts simulated time in microseconds.
const TICKS_PER_S: f64 = 1e6;

impl Progress {
    pub fn new(start_time: f64, end_time: f64, start_step: u64, quiet: bool) -> Progress {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = ProgressBar::new((end_time * TICKS_PER_S) as u64);
            b.set_style(
                ProgressStyle::with_template("{bar:40} {msg} [{elapsed_precise}, {eta} left]")
                    .expect("valid template"),
            );
            b.set_position((start_time * TICKS_PER_S) as u64);
            b
        });
        let now = Instant::now();
        Progress {
            bar,
            end_time,
            started: now,
            start_step,
            start_time,
            last_line: now,
            quiet,
        }
    }

    pub fn update(&mut self, time: f64, step: u64) {
        if self.quiet {
            return;
        }
        let elapsed = self.started.elapsed().as_secs_f64().max(1e-9);
        let rate = (step - self.start_step) as f64 / elapsed;
        if let Some(b) = &self.bar {
            b.set_position((time * TICKS_PER_S) as u64);
            b.set_message(format!(
                "t = {:.4e} / {:.4e} s, {rate:.1} steps/s",
                time, self.end_time
            ));
        } else if self.last_line.elapsed() >= Duration::from_secs(5) {
            self.last_line = Instant::now();
            let sim_rate = (time - self.start_time) / elapsed;
            let left = if sim_rate > 0.0 {
                (self.end_time - time) / sim_rate
            } else {
                f64::INFINITY
            };
            eprintln!("rcsph-solve: t = {time:.4e} / {:.4e} s, step {step}, {rate:.1} steps/s, about {left:.0} s left", self.end_time);
        }
    }

    pub fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}
