//! One force evaluation at the current positions: mirror ghosts and neighbour lists, pass 1
//! (rates), the material update with erosion, pass 2 (forces), contact and gravity; and the sums
//! of its per-particle powers and forces.
//!
//! The loops over the particles run in parallel, the copies of the particle arrays that the
//! ghosts are appended to included (serial, they were about 2 % of a 2-thread step and held back
//! the scaling); the ghosts' own entries are `Mirrors`' serial loops over the ghosts. The sums
//! stay serial chains in particle order, the same bits for any thread count, and run side by
//! side instead.

use super::*;

/// The share of its material's density below which a particle counts as torn off, so that the
/// explicit continuity update never takes it through zero (docs/model.md 19); just above the 0.15
/// that an interior lattice particle keeps when every neighbour has left it.
const TORN_OFF: f64 = 0.2;

impl Solver {
    /// Ghosts, neighbours, both passes, the material update (over `dt`; none when 0) and contact,
    /// at the current positions with the current velocities. Leaves the accelerations in
    /// `state.acc` and what `force_totals` sums in the workspace.
    pub(super) fn compute_forces(&mut self, dt: f64) {
        let n = self.state.len();
        let st = &mut self.state;
        let ws = &mut self.ws;
        let model = &self.scene.model;
        // Real particles followed by their mirror ghosts. The ghost set and the neighbour lists
        // are rebuilt together when the Verlet skin is used up (or a source left its plane's kept
        // side); otherwise the ghosts follow their sources.
        let skin = self.d.skin;
        fill(&mut ws.pos, &st.pos);
        let mut rebuild = self.nb.stale(&st.pos, &st.h);
        if !rebuild {
            ws.pos.resize(n + self.mirrors.source.len(), [0.0; 3]);
            rebuild = !self.mirrors.refresh_positions(&mut ws.pos, n);
        }
        if rebuild {
            ws.pos.truncate(n);
            let h_max = st.h.iter().fold(0.0f64, |a, &b| a.max(b));
            self.mirrors
                .build(&mut ws.pos, kernel::SUPPORT * h_max + skin);
        }
        let n_ext = ws.pos.len();
        fill(&mut ws.vel, &st.vel);
        self.mirrors.extend_vec(&mut ws.vel);
        for (dst, src) in [
            (&mut ws.rho, &st.rho),
            (&mut ws.h, &st.h),
            (&mut ws.mass, &st.mass),
        ] {
            fill(dst, src);
            self.mirrors.extend_scalar(dst);
        }
        let (sound, mat) = (&self.d.sound, &st.mat);
        fill_with(&mut ws.c, n, |i| sound[mat[i] as usize]);
        self.mirrors.extend_scalar(&mut ws.c);
        let (mass, rho) = (&ws.mass, &ws.rho);
        fill_with(&mut ws.vol, n_ext, |i| mass[i] / rho[i]);
        if rebuild {
            self.nb.build(&ws.pos, &ws.h, n, skin);
        }
        let lines = !self.d.group.is_empty();
        if lines && rebuild {
            // The ghosts of a bar are that bar's (the ghost set changes only here).
            fill(&mut ws.group, &self.d.group);
            self.mirrors.extend_scalar(&mut ws.group);
        }
        let hourglass = !self.d.hg_group.is_empty();
        let hg_axis = &self.d.hg_axis;
        let springs = |group, pos0, stretch| passes::Hourglass {
            gamma: model.bar_hourglass,
            group,
            axis: hg_axis,
            pos0,
            stretch,
        };
        if hourglass {
            // An eroded bar particle leaves its bar's springs as it left its stress (from the
            // step after the one it eroded in, as its smoothing length); both particles of a
            // pair see the same groups, so the springs stay antisymmetric. The ghosts of a bar
            // are that bar's.
            let (groups, flags) = (&self.d.hg_group, &st.flags);
            fill_with(&mut ws.hg_group, n, |i| {
                if flags[i] & flag::ERODED != 0 {
                    0
                } else {
                    groups[i]
                }
            });
            self.mirrors.extend_scalar(&mut ws.hg_group);
        }
        if hourglass && rebuild {
            // The ghosts at their sources' mirrored initial positions.
            fill(&mut ws.pos0, &st.pos0);
            self.mirrors.extend_points(&mut ws.pos0);
        }
        let bodies = !self.d.body.is_empty();
        if bodies && rebuild {
            // Bodies meet by contact: their pairs leave the SPH lists for the contact lists. The
            // ghost set changes only here, so the bodies and stiffnesses of reals and ghosts too.
            fill(&mut ws.body, &self.d.body);
            self.mirrors.extend_scalar(&mut ws.body);
            ws.k_ext.clear();
            ws.k_ext
                .extend(st.mat.iter().map(|&m| self.d.k_contact[m as usize]));
            self.mirrors.extend_scalar(&mut ws.k_ext);
            self.nb.split_bodies(&ws.body);
        }

        // Pass 1: rates.
        let passes_started = Instant::now();
        ws.drho.resize(n, 0.0);
        ws.lgrad.resize(n, [0.0; 9]);
        ws.sfac.resize(n_ext, [0.0; 6]);
        // With "bars" and no bar every R is zero, and so is the pass's every term.
        let artificial = model.artificial_stress
            && (model.artificial_stress_on == ArtificialStressOn::All || self.d.any_rebar);
        let corrected = self.scene.numerics.kernel_correction;
        let volume = self.scene.numerics.stress_form == StressForm::Volume;
        if artificial {
            ws.rs.resize(n_ext, [0.0; 6]);
        }
        {
            let e = Ext {
                pos: &ws.pos,
                vel: &ws.vel,
                rho: &ws.rho,
                h: &ws.h,
                mass: &ws.mass,
                vol: &ws.vol,
                c: &ws.c,
                sfac: &[],
                irho: &[],
                rs: &[],
                pr2: &[],
                group: if lines { &ws.group } else { &[] },
                line_c: &[],
            };
            ws.count.resize(n, 0);
            ws.corr.resize(n, [0.0; 9]);
            let out = Rates {
                drho: &mut ws.drho,
                lgrad: &mut ws.lgrad,
                xsph: &mut st.xsph,
                count: &mut ws.count,
                corr: &mut ws.corr,
            };
            passes::rates(
                &self.nb,
                &e,
                out,
                model.average_velocity.then_some((model.psi, &st.tag[..])),
                corrected,
                volume,
                &mut ws.pairs,
                self.code,
            );
            if lines {
                ws.line_l.resize(n, [0.0; 9]);
                ws.line_c.resize(n_ext, 0.0);
                passes::line_rates(
                    &ws.pairs,
                    &e,
                    &self.d.axis,
                    &mut ws.line_l,
                    &mut ws.line_c[..n],
                );
                self.mirrors.refresh_scalar(&mut ws.line_c, n);
            }
            if hourglass {
                ws.stretch.resize(n_ext, 1.0);
                let hg = springs(&ws.hg_group, &ws.pos0, &[]);
                passes::bar_stretch(&ws.pairs, &e, &hg, &mut ws.stretch[..n]);
                self.mirrors.refresh_scalar(&mut ws.stretch, n);
            }
        }

        // An integer sum: the same in any order.
        self.pairs += ws.count.par_iter().map(|&c| c as u64).sum::<u64>();

        // Material update, erosion and the per-particle factors of pass 2.
        ws.work.resize(n, 0.0);
        ws.diss.resize(n, 0.0);
        {
            let hist = HistorySlices::new(&mut st.history, &st.hist_off);
            let (mats, mat, mass, dx) = (&self.materials, &st.mat, &st.mass, self.d.dx);
            let (drho, lgrad) = (&ws.drho, &ws.lgrad);
            // A bar of its own strains along its own bar; its spin is the neighbourhood's.
            let line_l: &[[f64; 9]] = if lines { &ws.line_l } else { &[] };
            let group: &[u8] = &self.d.group;
            let rs_out: &mut [Sym6] = if artificial { &mut ws.rs[..n] } else { &mut [] };
            let eps_as = model.artificial_stress_epsilon;
            (
                st.rho.par_iter_mut(),
                st.stress.par_iter_mut(),
                st.strain.par_iter_mut(),
                st.flags.par_iter_mut(),
                st.h.par_iter_mut(),
            )
                .into_par_iter()
                .zip(
                    (
                        ws.work.par_iter_mut(),
                        ws.diss.par_iter_mut(),
                        ws.sfac[..n].par_iter_mut(),
                    )
                        .into_par_iter(),
                )
                .enumerate()
                .with_min_len(256)
                .for_each(
                    |(i, ((rho, stress, strain, flags, h), (work, diss, sfac)))| {
                        *work = 0.0;
                        *diss = 0.0;
                        if dt > 0.0 {
                            // An eroded particle keeps the density it had when it eroded: it
                            // carries no stress, and integrated explicitly the continuity
                            // equation of a flying piece of debris can pass through zero
                            // (docs/model.md section 16).
                            if *flags & flag::ERODED == 0 {
                                let next = *rho + dt * drho[i];
                                if next < TORN_OFF * mats[mat[i] as usize].density() {
                                    // Torn off (docs/model.md 19): debris, treated as eroded
                                    // from now on, before the explicit update takes its
                                    // density through zero.
                                    erosion::erode(flags, stress, h, model);
                                } else {
                                    *rho = next;
                                }
                            }
                            let (mut deps, spin) = velocity_gradient::split(&lgrad[i], dt);
                            if lines && group[i] != 0 {
                                deps = velocity_gradient::split(&line_l[i], dt).0;
                            }
                            for k in 0..6 {
                                strain[k] += deps[k];
                            }
                            if *flags & flag::ERODED == 0 {
                                let old = *stress;
                                // SAFETY: particle i's history is touched by this iteration only.
                                let hi = unsafe { hist.get(i) };
                                let step = StrainStep {
                                    deps,
                                    spin,
                                    strain: *strain,
                                    dx,
                                    dt,
                                };
                                let q = mats[mat[i] as usize].update(stress, hi, &step);
                                let vol = mass[i] / *rho;
                                let mid = [0, 1, 2, 3, 4, 5].map(|k| 0.5 * (old[k] + stress[k]));
                                *work = vol * ddot(&mid, &deps);
                                *diss = vol * q;
                                if model.erosion && erosion::erodes(model, &deps, strain, dt) {
                                    erosion::erode(flags, stress, h, model);
                                }
                            }
                        }
                        *sfac = if volume {
                            stress.map(|s| s / *rho)
                        } else {
                            momentum::stress_over_rho2(stress, *rho)
                        };
                    },
                );
            if artificial {
                let bars_only = model.artificial_stress_on == ArtificialStressOn::Bars;
                rs_out
                    .par_iter_mut()
                    .enumerate()
                    .with_min_len(256)
                    .for_each(|(i, r)| {
                        *r = if bars_only && !st.tag[i].is_rebar() {
                            [0.0; 6]
                        } else {
                            crate::equations::artificial_stress::particle_term(
                                &st.stress[i],
                                st.rho[i],
                                eps_as,
                            )
                        };
                    });
            }
        }
        // The density and stress factors of the ghosts follow their sources.
        par_copy(&mut ws.rho[..n], &st.rho);
        self.mirrors.refresh_scalar(&mut ws.rho, n);
        self.mirrors.refresh_sym(&mut ws.sfac, n);
        if volume {
            let rho = &ws.rho;
            fill_with(&mut ws.irho, n_ext, |i| 1.0 / rho[i]);
        } else {
            ws.irho.clear();
        }
        if artificial {
            self.mirrors.refresh_sym(&mut ws.rs, n);
        }
        if corrected {
            ws.pr2.resize(n_ext, [0.0; 9]);
            let (sfac, corr) = (&ws.sfac, &ws.corr);
            ws.pr2[..n]
                .par_iter_mut()
                .enumerate()
                .with_min_len(256)
                .for_each(|(i, p)| *p = kernel_correction::stress_factor(&sfac[i], &corr[i]));
            self.mirrors.refresh_mat(&mut ws.pr2, n);
        }

        // Pass 2: forces.
        ws.visc.resize(n, [0.0; 2]);
        {
            let e = Ext {
                pos: &ws.pos,
                vel: &ws.vel,
                rho: &ws.rho,
                h: &ws.h,
                mass: &ws.mass,
                vol: &[],
                c: &ws.c,
                sfac: &ws.sfac,
                irho: &ws.irho,
                rs: &ws.rs,
                pr2: if corrected { &ws.pr2 } else { &[] },
                group: if lines { &ws.group } else { &[] },
                line_c: if lines { &ws.line_c } else { &[] },
            };
            let fm = ForceModel {
                alpha: self.scene.numerics.viscosity_alpha,
                beta: self.scene.numerics.viscosity_beta,
                artificial_stress: artificial.then_some((self.d.w_dx, model.artificial_stress_n)),
            };
            passes::accelerations(&ws.pairs, &e, fm, &mut st.acc, &mut ws.visc, self.code);
            if hourglass {
                let hg = springs(&ws.hg_group, &ws.pos0, &ws.stretch);
                passes::bar_hourglass(&ws.pairs, &e, &hg, &mut st.acc, &mut ws.visc);
            }
        }

        self.pass_seconds += passes_started.elapsed().as_secs_f64();

        // Contact and gravity.
        ws.contact.resize(n, ParticleContact::default());
        let g = self.scene.numerics.gravity;
        let half = 0.5 * self.d.dx;
        let (imp, sups, k, held) = (
            self.impactor.as_ref(),
            &self.scene.supports[..],
            &self.d.k_contact,
            &self.d.held,
        );
        let has_contact = imp.is_some() || !sups.is_empty();
        let (nb, pos_ext, k_ext, dx) = (&self.nb, &ws.pos, &ws.k_ext, self.d.dx);
        (st.acc.par_iter_mut(), ws.contact.par_iter_mut())
            .into_par_iter()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (a, c))| {
                if has_contact {
                    *c = contact::particle(
                        &st.pos[i],
                        &st.pos0[i],
                        half,
                        k[st.mat[i] as usize],
                        imp,
                        sups,
                        held[i],
                    );
                    let inv_m = 1.0 / st.mass[i];
                    for q in 0..3 {
                        a[q] += (c.from_impactor[q] + c.from_supports[q]) * inv_m;
                    }
                }
                if bodies {
                    let (f, e) = contact::bodies::particle(
                        &pos_ext[i],
                        k_ext[i],
                        nb.across(i),
                        pos_ext,
                        k_ext,
                        dx,
                    );
                    if !has_contact {
                        *c = ParticleContact::default();
                    }
                    c.energy += e;
                    c.from_bodies = f;
                    let inv_m = 1.0 / st.mass[i];
                    for q in 0..3 {
                        a[q] += f[q] * inv_m;
                    }
                }
                for q in 0..3 {
                    a[q] += g[q];
                }
            });
        if let Some(axis) = self.scene.model.plane_strain {
            // Plane strain: nothing moves along the axis (docs/model.md 18).
            let k = axis.index();
            (st.acc.par_iter_mut(), st.xsph.par_iter_mut())
                .into_par_iter()
                .with_min_len(4096)
                .for_each(|(a, x)| {
                    a[k] = 0.0;
                    x[k] = 0.0;
                });
        }
    }

    /// The sums of the last force evaluation: each a serial chain in particle order, the
    /// contact's beside the powers'.
    pub(super) fn force_totals(&self) -> Totals {
        let (n, ws) = (self.state.len(), &self.ws);
        let bodies = !self.d.body.is_empty();
        // Without contact every particle's contact is zero, and so are its sums.
        let has_contact = self.impactor.is_some() || !self.scene.supports.is_empty() || bodies;
        // Without a rigid impactor, the impact force is what the other bodies press on the
        // beam (body 0) with, when they meet it by contact.
        let body_impact = bodies && self.impactor.is_none();
        let contact = || {
            let mut t = Totals::default();
            if has_contact {
                for (i, c) in ws.contact[..n].iter().enumerate() {
                    t.impact_force -= c.from_impactor[2];
                    if body_impact && self.d.body[i] == 0 {
                        t.impact_force -= c.from_bodies[2];
                    }
                    t.support_force += c.from_supports[2];
                    t.contact_energy += c.energy;
                }
            }
            t
        };
        let powers = || {
            let mut t = Totals::default();
            for i in 0..n {
                t.viscous_power += ws.visc[i][0];
                t.artificial_power += ws.visc[i][1];
                t.stress_work += ws.work[i];
                t.dissipation += ws.diss[i];
            }
            t
        };
        let (c, p) = rayon::join(contact, powers);
        Totals {
            impact_force: c.impact_force,
            support_force: c.support_force,
            contact_energy: c.contact_energy,
            ..p
        }
    }

    /// Takes the sums of a force evaluation: the impactor's acceleration follows from its force.
    pub(super) fn take_totals(&mut self, t: Totals) {
        if let Some(imp) = self.impactor.as_mut() {
            imp.a = t.impact_force / imp.mass + self.scene.numerics.gravity[2];
        }
        self.last = t;
    }
}

/// Particles per task of the copies: large enough that a task's overhead is nothing beside its
/// copy.
const CHUNK: usize = 8192;

/// `dst = src`, in parallel, keeping `dst`'s allocation (its ghosts are appended after it).
fn fill<T: Copy + Default + Send + Sync>(dst: &mut Vec<T>, src: &[T]) {
    dst.truncate(src.len());
    dst.resize(src.len(), T::default());
    par_copy(dst, src);
}

/// `dst.copy_from_slice(src)`, in parallel chunks.
fn par_copy<T: Copy + Send + Sync>(dst: &mut [T], src: &[T]) {
    dst.par_chunks_mut(CHUNK)
        .zip(src.par_chunks(CHUNK))
        .for_each(|(d, s)| d.copy_from_slice(s));
}

/// `dst[i] = f(i)` for `i < len`, in parallel, keeping `dst`'s allocation.
fn fill_with<T: Copy + Default + Send>(
    dst: &mut Vec<T>,
    len: usize,
    f: impl Fn(usize) -> T + Sync,
) {
    dst.truncate(len);
    dst.resize(len, T::default());
    dst.par_iter_mut()
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(i, d)| *d = f(i));
}
