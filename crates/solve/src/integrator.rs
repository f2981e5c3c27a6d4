//! Kick-drift-kick leapfrog and the time step (METHOD.md section 3).
//!
//! One step: `v += dt/2 a` (kick), `x += dt (v + xsph)` (drift; xsph only for rebar), new forces
//! at the new positions with the half-step velocity, `v += dt/2 a` (kick). Clamped particles keep
//! their prescribed velocity; the work the clamp does to hold it is returned for the energy
//! balance.

use crate::boundaries::clamp_velocity;
use rayon::prelude::*;
use rcsph_exchange::scene::Clamp;

/// `dt = cfl min_a h_a / (c_a + |v_a|)`, also at most `dt_contact`. `c` is per material.
pub fn time_step(
    cfl: f64,
    h: &[f64],
    vel: &[[f64; 3]],
    mat: &[u16],
    c: &[f64],
    dt_contact: f64,
) -> f64 {
    let mut dt = dt_contact;
    for i in 0..h.len() {
        let v = vel[i];
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        dt = dt.min(cfl * h[i] / (c[mat[i] as usize] + speed));
    }
    dt
}

/// Half kick `v += dt/2 a`; clamped particles are reset to their clamp velocity. Returns the
/// clamps' work, `-sum m (dt/2) a . v_clamp` (the clamp cancels the acceleration it would cause).
pub fn kick(
    vel: &mut [[f64; 3]],
    acc: &[[f64; 3]],
    mass: &[f64],
    clamp: &[u16],
    clamps: &[Clamp],
    half_dt: f64,
) -> f64 {
    vel.par_iter_mut()
        .zip(acc.par_iter())
        .with_min_len(1024)
        .for_each(|(v, a)| {
            for k in 0..3 {
                v[k] += half_dt * a[k];
            }
        });
    let mut work = 0.0;
    if !clamps.is_empty() {
        for i in 0..vel.len() {
            if let Some(vc) = clamp_velocity(clamps, clamp[i]) {
                let a = acc[i];
                work -= mass[i] * half_dt * (a[0] * vc[0] + a[1] * vc[1] + a[2] * vc[2]);
                vel[i] = vc;
            }
        }
    }
    work
}

/// Drift `x += dt (v + xsph)`, with `xsph` zero for particles that do not use it.
pub fn drift(pos: &mut [[f64; 3]], vel: &[[f64; 3]], xsph: &[[f64; 3]], dt: f64) {
    pos.par_iter_mut()
        .zip(vel.par_iter().zip(xsph.par_iter()))
        .with_min_len(1024)
        .for_each(|(x, (v, s))| {
            for k in 0..3 {
                x[k] += dt * (v[k] + s[k]);
            }
        });
}
