//! One kick-drift-kick step, the instability check after it, and the history row it reports.

use super::*;

impl Solver {
    /// One kick-drift-kick step.
    pub fn step(&mut self) {
        let dt = {
            let st = &self.state;
            integrator::time_step(
                self.scene.numerics.cfl,
                &st.h,
                &st.vel,
                &st.mat,
                &self.d.sound,
                self.d.dt_contact,
            )
        };
        let half = 0.5 * dt;
        let clamps = &self.scene.clamps;
        let g = self.scene.numerics.gravity;
        let st = &mut self.state;
        self.energy.clamp_work +=
            integrator::kick(&mut st.vel, &st.acc, &st.mass, &st.clamp, clamps, half);
        // Gravity does its work at the half-step velocity, the one that moves the particles; its
        // ordered sum runs beside the drift, which needs the same velocities.
        let (pos, vel, mass, xsph) = (&mut st.pos, &st.vel, &st.mass, &st.xsph);
        let (mut gw, ()) = rayon::join(
            || integrator::gravity_power(g, mass, vel),
            || integrator::drift(pos, vel, xsph, dt),
        );
        if let Some(imp) = self.impactor.as_mut() {
            imp.w += half * imp.a;
            gw += imp.mass * g[2] * imp.w;
            imp.z += dt * imp.w;
        }
        self.energy.gravity_work += dt * gw;
        // The z balance counts whole half kicks from here (this invocation's first is before it).
        let gravity_half = half * self.d.total_mass * g[2];
        match self.zbal.start {
            None => self.zbal.start = Some(self.momentum_z()),
            Some(_) => {
                self.zbal.supports += half * self.last.support_force;
                self.zbal.gravity += gravity_half;
            }
        }

        self.compute_forces(dt);
        let st = &mut self.state;
        let clamps = &self.scene.clamps;
        self.energy.clamp_work +=
            integrator::kick(&mut st.vel, &st.acc, &st.mass, &st.clamp, clamps, half);
        // The force sums and the particles' kinetic energy are ordered sums, each one serial
        // chain; they run side by side.
        let st = &self.state;
        let (totals, kinetic) = rayon::join(
            || self.force_totals(),
            || energy::kinetic(&st.mass, &st.vel),
        );
        self.take_totals(totals);
        self.energy.stress_work += self.last.stress_work;
        self.energy.material_dissipation += self.last.dissipation;
        self.energy.viscous += dt * self.last.viscous_power;
        self.energy.artificial_stress_work += dt * self.last.artificial_power;
        if let Some(imp) = self.impactor.as_mut() {
            imp.w += half * imp.a;
        }
        self.zbal.supports += half * self.last.support_force;
        self.zbal.gravity += gravity_half;
        self.energy.kinetic = kinetic + self.impactor_kinetic();
        self.energy.contact = self.last.contact_energy;
        self.clock.time += dt;
        self.clock.step += 1;
        self.clock.dt = dt;
        let m = self.midspan_disp();
        if m > self.peaks.midspan {
            self.peaks.midspan = m;
            self.peaks.midspan_time = self.clock.time;
        }
        if self.last.impact_force > self.peaks.force {
            self.peaks.force = self.last.impact_force;
            self.peaks.force_time = self.clock.time;
        }
    }

    /// The first non-finite value, as (particle in input order, quantity, value), or an energy
    /// balance beyond the limit.
    pub fn instability(&self) -> Option<String> {
        let st = &self.state;
        let bad = |name: &str, i: usize, v: f64| {
            Some(format!(
                "particle {} has a non-finite {name} ({v})",
                st.orig[i]
            ))
        };
        for i in 0..st.len() {
            for (name, vals) in [
                ("position", &st.pos[i][..]),
                ("velocity", &st.vel[i][..]),
                ("stress", &st.stress[i][..]),
            ] {
                if let Some(v) = vals.iter().find(|v| !v.is_finite()) {
                    return bad(name, i, *v);
                }
            }
            if !st.rho[i].is_finite() || st.rho[i] <= 0.0 {
                return Some(format!(
                    "particle {} has a non-physical density ({})",
                    st.orig[i], st.rho[i]
                ));
            }
        }
        if let Some(imp) = &self.impactor {
            if !(imp.z.is_finite() && imp.w.is_finite()) {
                return Some(format!(
                    "the impactor has a non-finite position or velocity ({}, {})",
                    imp.z, imp.w
                ));
            }
        }
        let err = self.energy.error();
        let max = self.scene.numerics.max_energy_error;
        if !err.is_finite() || err > max {
            let fastest = (0..st.len())
                .max_by(|&a, &b| {
                    let s = |i: usize| st.vel[i].iter().map(|v| v * v).sum::<f64>();
                    s(a).total_cmp(&s(b))
                })
                .unwrap_or(0);
            let speed = st.vel[fastest].iter().map(|v| v * v).sum::<f64>().sqrt();
            return Some(format!(
                "energy_error {err:.4} exceeds numerics.max_energy_error = {max} (fastest particle {} at {speed:.4e} m/s)",
                st.orig[fastest]
            ));
        }
        None
    }

    /// The history row of the current state.
    pub fn row(&self) -> Row {
        let st = &self.state;
        let mut momentum = [0.0; 3];
        let (mut cracked, mut crushed, mut eroded) = (0, 0, 0);
        for i in 0..st.len() {
            for k in 0..3 {
                momentum[k] += st.mass[i] * st.vel[i][k];
            }
            let r = self.materials[st.mat[i] as usize]
                .report(&st.history[st.hist_off[i]..st.hist_off[i + 1]]);
            cracked += (r.flags & flag::CRACKED != 0) as usize;
            crushed += (r.flags & flag::CRUSHED != 0) as usize;
            eroded += (st.flags[i] & flag::ERODED != 0) as usize;
        }
        let e = &self.energy;
        let (ip, iv, im) = self
            .impactor
            .as_ref()
            .map_or((0.0, 0.0, 0.0), |i| (i.z, i.w, i.mass * i.w));
        Row {
            step: self.clock.step,
            time: self.clock.time,
            dt: self.clock.dt,
            midspan_disp: self.midspan_disp(),
            support_line_disp: self.support_line_disp(),
            impactor_pos: ip,
            impactor_vel: iv,
            impact_force: self.last.impact_force,
            support_force: self.last.support_force,
            kinetic: e.kinetic,
            internal: e.internal(),
            dissipated: e.dissipated(),
            contact: e.contact,
            energy_error: e.error(),
            input: e.input(),
            viscous: e.viscous,
            material_dissipation: e.material_dissipation,
            momentum,
            impactor_momentum_z: im,
            cracked,
            crushed,
            eroded,
            artificial_stress: e.artificial_stress_work,
        }
    }
}
