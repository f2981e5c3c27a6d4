//! State frames for `rcsph-post`, in the particle order of the input particle set.

use crate::materials::Material;
use crate::state::{flag, State};
use rcsph_exchange::Frame;

/// The frame of `state` at `time`; material fields come from each material's `report`.
pub fn frame(
    state: &State,
    materials: &[Box<dyn Material>],
    names: &[String],
    time: f64,
    step: u64,
) -> Frame {
    let n = state.len();
    let mut dt = vec![0.0; n];
    let mut dc = vec![0.0; n];
    let mut ep = vec![0.0; n];
    let mut flags = vec![0u8; n];
    for i in 0..n {
        let m = &materials[state.mat[i] as usize];
        let r = m.report(&state.history[state.hist_off[i]..state.hist_off[i + 1]]);
        dt[i] = r.damage_tension;
        dc[i] = r.damage_compression;
        ep[i] = r.plastic_strain;
        flags[i] = r.flags | (state.flags[i] & flag::ERODED);
    }
    let disp: Vec<[f64; 3]> = state
        .pos
        .iter()
        .zip(&state.pos0)
        .map(|(p, q)| [p[0] - q[0], p[1] - q[1], p[2] - q[2]])
        .collect();
    Frame {
        time,
        step,
        position: state.to_original(&state.pos),
        velocity: state.to_original(&state.vel),
        displacement: state.to_original(&disp),
        stress: state.to_original(&state.stress),
        strain: state.to_original(&state.strain),
        damage_tension: state.to_original(&dt),
        damage_compression: state.to_original(&dc),
        plastic_strain: state.to_original(&ep),
        density: state.to_original(&state.rho),
        flags: state.to_original(&flags),
        material: state.to_original(&state.mat),
        tag: state.to_original(&state.tag.iter().map(|&t| t as u8).collect::<Vec<_>>()),
        material_names: names.to_vec(),
    }
}
