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
///
/// A minimum is the same in any order (every candidate is positive, and `f64::min` passes over a
/// NaN wherever it comes), so the reduction runs in parallel and gives the same bits for any
/// thread count.
pub fn time_step(
    cfl: f64,
    h: &[f64],
    vel: &[[f64; 3]],
    mat: &[u16],
    c: &[f64],
    dt_contact: f64,
) -> f64 {
    h.par_iter()
        .zip(vel.par_iter().zip(mat.par_iter()))
        .with_min_len(4096)
        .map(|(h, (v, &m))| {
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            cfl * h / (c[m as usize] + speed)
        })
        .reduce(|| dt_contact, f64::min)
}

/// The power of gravity on the particles, `sum m g . v`, summed in particle order (one serial
/// chain, so the same bits for any thread count; the caller runs it beside the drift). Zero
/// without gravity, at no cost.
pub fn gravity_power(g: [f64; 3], mass: &[f64], vel: &[[f64; 3]]) -> f64 {
    if g == [0.0; 3] {
        return 0.0;
    }
    let mut p = 0.0;
    for (m, v) in mass.iter().zip(vel) {
        p += m * (g[0] * v[0] + g[1] * v[1] + g[2] * v[2]);
    }
    p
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The parallel minimum is the serial one bit for bit, in pools of 1 and 2 threads, with a
    /// particle whose velocity is not a number among them (the serial `min` passes over it).
    #[test]
    fn time_step_is_the_serial_minimum_for_any_thread_count() {
        let n = 50_000;
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let h: Vec<f64> = (0..n).map(|_| 0.01 + 0.02 * next()).collect();
        let mut vel: Vec<[f64; 3]> = (0..n)
            .map(|_| [next() - 0.5, 40.0 * next(), -next()])
            .collect();
        vel[n / 3] = [f64::NAN, 0.0, 0.0];
        let mat: Vec<u16> = (0..n).map(|i| (i % 2) as u16).collect();
        let c = [3500.0, 5200.0];
        let (cfl, dt_contact): (f64, f64) = (0.3, 1.0);
        let mut serial = dt_contact;
        for i in 0..n {
            let v = vel[i];
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            serial = serial.min(cfl * h[i] / (c[mat[i] as usize] + speed));
        }
        assert!(serial < 1e-5);
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let dt = pool.install(|| time_step(cfl, &h, &vel, &mat, &c, dt_contact));
            assert_eq!(dt.to_bits(), serial.to_bits(), "{threads} threads");
        }
        // The contact's limit wins where it is the smaller.
        assert_eq!(time_step(cfl, &h, &vel, &mat, &c, 1e-9), 1e-9);
    }

    #[test]
    fn gravity_power_is_zero_without_gravity_and_m_g_v_with_it() {
        let mass = [2.0, 3.0];
        let vel = [[1.0, 2.0, -4.0], [0.5, 0.0, 2.0]];
        assert_eq!(gravity_power([0.0; 3], &mass, &vel), 0.0);
        let g = [0.0, 0.0, -9.81];
        assert_eq!(
            gravity_power(g, &mass, &vel),
            2.0 * 9.81 * 4.0 - 3.0 * 9.81 * 2.0
        );
    }
}
