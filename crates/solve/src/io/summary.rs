//! `summary.json`: what a run did and how fast, written at its end.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub particles: usize,
    pub steps: u64,
    pub end_time_s: f64,
    pub wall_s: f64,
    pub threads: usize,
    pub particle_steps_per_s: f64,
    /// Ordered neighbour pairs (inside the support) per second, counted once in each of the
    /// two neighbour passes.
    pub pair_interactions_per_s: f64,
    /// Mean neighbours per particle over the run.
    pub mean_neighbours: f64,
    pub peak_midspan_disp_m: f64,
    pub peak_midspan_time_s: f64,
    pub peak_impact_force_n: f64,
    pub peak_impact_force_time_s: f64,
    pub final_energy_error: f64,
}

impl Summary {
    pub fn write(&self, path: &std::path::Path) -> std::io::Result<()> {
        let text = serde_json::to_string_pretty(self).expect("summary serializes");
        rcsph_exchange::codec::write_atomic(path, text.as_bytes())
    }
}
