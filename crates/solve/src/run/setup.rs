//! Building a solver: from a particle set at time 0, or from a checkpoint, and what follows
//! from the scene (sound speeds, contact stiffness, mid-span particles, mirror planes).

use super::*;

impl Solver {
    /// A fresh run of `set` (with `scene`, the embedded scene after overrides), at time 0.
    pub fn new(set: &ParticleSet, scene: Scene) -> Result<Solver, RunError> {
        set.check()
            .map_err(|e| RunError::Input(format!("particle set: {e}")))?;
        if set.is_empty() {
            return Err(RunError::Input(
                "particle set: it holds no particles".into(),
            ));
        }
        let materials: Vec<_> = set
            .materials
            .iter()
            .map(|m| materials::build_in(m, &scene.materials, &scene.model))
            .collect();
        let h0 = scene.numerics.eta * scene.numerics.dx;
        let order = cell_order(&set.position, kernel::SUPPORT * h0);
        let state = State::from_particles(set, &order, h0, &materials);
        let impactor = match &scene.impactor {
            None => None,
            Some(s) => {
                let at = match (&s.position, &scene.beam) {
                    (Some(p), _) => *p,
                    (None, Some(b)) => [0.0, 0.0, b.depth],
                    (None, None) => {
                        return Err(RunError::Input(
                            "scene: `impactor.position` is required when there is no [beam]".into(),
                        ))
                    }
                };
                Some(Impactor::from_scene(s, &scene.symmetry_planes, at))
            }
        };
        let mut solver = Self::assemble(scene, set.materials.clone(), materials, state, impactor)?;
        solver.compute_forces(0.0);
        solver.take_totals(solver.force_totals());
        solver.energy.kinetic = solver.kinetic();
        solver.energy.initial_kinetic = solver.energy.kinetic;
        solver.energy.contact = solver.last.contact_energy;
        solver.energy.initial_contact = solver.energy.contact;
        let o = &solver.scene.output;
        solver.clock.next_history = o.history_every;
        solver.clock.next_frame = o.frame_every;
        solver.clock.next_checkpoint = o.checkpoint_every;
        solver.peaks.force = solver.last.impact_force;
        Ok(solver)
    }

    /// Continues from a checkpoint; `scene` is the checkpoint's scene after overrides.
    /// An output interval changed by `--set output.*_every=...` takes effect at once: its next
    /// output is one new interval after the checkpoint's time, not the old schedule's next.
    pub fn from_checkpoint(ck: Checkpoint, scene: Scene) -> Result<Solver, RunError> {
        let mut clock = ck.clock;
        let (old, new) = (&ck.scene.output, &scene.output);
        for (next, was, now) in [
            (
                &mut clock.next_history,
                old.history_every,
                new.history_every,
            ),
            (&mut clock.next_frame, old.frame_every, new.frame_every),
            (
                &mut clock.next_checkpoint,
                old.checkpoint_every,
                new.checkpoint_every,
            ),
        ] {
            if was != now {
                *next = clock.time + now;
            }
        }
        let materials: Vec<_> = ck
            .materials
            .iter()
            .map(|m| materials::build_in(m, &scene.materials, &scene.model))
            .collect();
        let mut s = Self::assemble(scene, ck.materials, materials, ck.state, ck.impactor)?;
        s.clock = clock;
        s.energy = ck.energy;
        s.peaks = ck.peaks;
        Ok(s)
    }

    fn assemble(
        scene: Scene,
        instances: Vec<MaterialInstance>,
        materials: Vec<Box<dyn Material>>,
        mut state: State,
        impactor: Option<Impactor>,
    ) -> Result<Solver, RunError> {
        if let Some(axis) = scene.model.plane_strain {
            // Nothing moves along the axis (docs/model.md 18): also after a restart that turns
            // plane strain on; the forces along it are zeroed at every evaluation.
            for v in &mut state.vel {
                v[axis.index()] = 0.0;
            }
        }
        let dx = scene.numerics.dx;
        let sound: Vec<f64> = materials
            .iter()
            .map(|m| (m.p_wave_modulus() / m.density()).sqrt())
            .collect();
        let k_contact: Vec<f64> = materials
            .iter()
            .map(|m| scene.numerics.contact_kappa * m.p_wave_modulus() * dx)
            .collect();
        let held: Vec<u8> = state
            .pos0
            .iter()
            .map(|p| contact::held_mask(&scene.supports, p, dx))
            .collect();
        let body: Vec<u16> = match scene.model.body_interaction {
            BodyInteraction::Kernel => Vec::new(),
            BodyInteraction::Contact => state.pos0.iter().map(|p| scene.body_of(p)).collect(),
        };
        // The soffit particles within dx of mid-span (METHOD.md section 8) and of each support's x.
        let beam = scene.beam.is_some();
        let midspan = soffit_discs(&state.pos0, beam, &[0.0], dx);
        let supports_x: Vec<f64> = scene.supports.iter().map(|s| s.position[0]).collect();
        let support_line = soffit_discs(&state.pos0, beam, &supports_x, dx);
        let (midspan_z0, support_line_z0) = (
            mean_z(&state.pos0, &midspan),
            mean_z(&state.pos0, &support_line),
        );
        let has_contact = impactor.is_some() || !scene.supports.is_empty() || !body.is_empty();
        let dt_contact = if has_contact {
            (0..state.len())
                .map(|i| 0.5 * (state.mass[i] / k_contact[state.mat[i] as usize]).sqrt())
                .fold(f64::INFINITY, f64::min)
        } else {
            f64::INFINITY
        };
        let h0 = scene.numerics.eta * dx;
        let planes = &scene.symmetry_planes;
        for (a, p) in planes.iter().enumerate() {
            for q in &planes[a + 1..] {
                let gap = (p.at - q.at).abs();
                if p.axis == q.axis && gap < kernel::SUPPORT * h0 {
                    return Err(RunError::Input(format!(
                        "symmetry_planes: the planes at {} and {} on the same axis are {gap} apart, less than \
                         the kernel support 2h = {}; a slab between mirror planes must be at least that thick",
                        p.at,
                        q.at,
                        kernel::SUPPORT * h0
                    )));
                }
            }
        }
        let mirrors = Mirrors::new(planes).map_err(RunError::Input)?;
        // The bars of their own (docs/model.md 23): the materials say which.
        let bar_axis: Vec<Option<[f64; 3]>> = materials.iter().map(|m| m.bar_axis()).collect();
        let lines =
            scene.model.bar_strain == BarStrain::Line && bar_axis.iter().any(Option::is_some);
        let (group, axis) = if lines {
            (0..state.len())
                .map(|i| match bar_axis[state.mat[i] as usize] {
                    Some(a) => (1 + state.tag[i] as u8, a),
                    None => (0, [0.0; 3]),
                })
                .unzip()
        } else {
            (Vec::new(), Vec::new())
        };
        let (hg_group, hg_axis) = if scene.model.bar_hourglass > 0.0 {
            (0..state.len())
                .map(|i| match instances[state.mat[i] as usize].bar_axis {
                    // One group per instance, not per tag: a link's vertical and horizontal
                    // legs share the tag, and a pair across a corner would be along one
                    // particle's axis and not the other's, a force without its reaction.
                    Some(a) if state.tag[i].is_rebar() => (1 + state.mat[i] as u32, a),
                    _ => (0, [0.0; 3]),
                })
                .unzip()
        } else {
            (Vec::new(), Vec::new())
        };
        let names = instances.iter().map(|m| m.label()).collect();
        let d = Derived {
            dx,
            sound,
            k_contact,
            held,
            body,
            midspan,
            midspan_z0,
            support_line,
            support_line_z0,
            dt_contact,
            w_dx: kernel::w(dx, h0),
            any_rebar: state.tag.iter().any(|t| t.is_rebar()),
            group,
            axis,
            hg_group,
            hg_axis,
            names,
            skin: 0.3 * dx,
            total_mass: state.mass.iter().sum::<f64>() + impactor.as_ref().map_or(0.0, |i| i.mass),
        };
        Ok(Solver {
            scene,
            instances,
            materials,
            state,
            impactor,
            clock: Clock::default(),
            energy: Energy::default(),
            peaks: Peaks::default(),
            d,
            mirrors,
            nb: Neighbours::default(),
            ws: Workspace::default(),
            last: Totals::default(),
            zbal: ZBalance::default(),
            pairs: 0,
            pass_seconds: 0.0,
            code: passes::Code::fastest(),
        })
    }

    /// Which code evaluates the neighbour passes (the fastest this CPU runs unless set; the
    /// results are the same bit for bit, `tests/lanes.rs`).
    pub fn set_pass_code(&mut self, code: passes::Code) {
        self.code = code;
    }

    /// The share of the Verlet skin that the passes' pairs reach beyond their support
    /// (`passes::Pairs`; the results are the same bit for bit, `tests/pairs.rs`).
    pub fn set_pair_margin(&mut self, share_of_skin: f64) {
        self.ws.pairs.set_margin_of_skin(share_of_skin);
    }

    /// How many times the passes' pairs were selected from the Verlet lists.
    pub fn pair_selections(&self) -> u64 {
        self.ws.pairs.selections()
    }

    /// Makes the next step search neighbours afresh (benchmarks time the search this way).
    pub fn invalidate_neighbours(&mut self) {
        self.nb.invalidate();
    }

    /// Ordered neighbour pairs (inside the support) of the last force evaluation.
    /// Wall seconds spent from pass 1 to the end of pass 2 (the material update between them
    /// included), summed over the steps of this session.
    pub fn pass_seconds(&self) -> f64 {
        self.pass_seconds
    }

    pub fn neighbour_pairs(&self) -> u64 {
        self.ws.count.iter().map(|&c| c as u64).sum()
    }

    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            scene: self.scene.clone(),
            materials: self.instances.clone(),
            state: self.state.clone(),
            impactor: self.impactor.clone(),
            clock: self.clock.clone(),
            energy: self.energy.clone(),
            peaks: self.peaks.clone(),
        }
    }

    /// z momentum of the particles and the rigid impactor.
    pub(super) fn momentum_z(&self) -> f64 {
        let st = &self.state;
        let imp = self.impactor.as_ref().map_or(0.0, |i| i.mass * i.w);
        st.mass
            .iter()
            .zip(&st.vel)
            .map(|(m, v)| m * v[2])
            .sum::<f64>()
            + imp
    }

    /// What `momentum - start - supports - gravity` of this invocation's z balance is (N s),
    /// with the scale it is compared with: `None` before the first step, with clamps, with a
    /// symmetry plane across z (its ghosts push in z with no reaction) and in plane strain
    /// across z (the z forces are zeroed there, the supports' among them).
    pub fn momentum_residual_z(&self) -> Option<(f64, f64)> {
        let b = &self.zbal;
        let start = b.start?;
        let z_plane = self
            .scene
            .symmetry_planes
            .iter()
            .any(|p| p.axis.index() == 2);
        let across_z = self
            .scene
            .model
            .plane_strain
            .is_some_and(|a| a.index() == 2);
        if !self.scene.clamps.is_empty() || z_plane || across_z {
            return None;
        }
        let now = self.momentum_z();
        // The momenta and impulses of the balance, and the particles' momentum in any
        // direction (a body moving sideways has round-off in z too, of its momentum's size).
        let st = &self.state;
        let moving: f64 = (st.mass.iter().zip(&st.vel))
            .map(|(m, v)| m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .sum();
        let scale = start.abs() + now.abs() + b.supports.abs() + b.gravity.abs() + moving;
        Some((now - start - b.supports - b.gravity, scale))
    }

    /// Kinetic energy of the particles and the rigid impactor.
    pub(super) fn kinetic(&self) -> f64 {
        energy::kinetic(&self.state.mass, &self.state.vel) + self.impactor_kinetic()
    }

    /// The rigid impactor's kinetic energy (0 without one).
    pub(super) fn impactor_kinetic(&self) -> f64 {
        self.impactor
            .as_ref()
            .map_or(0.0, |i| 0.5 * i.mass * i.w * i.w)
    }

    /// Mid-span deflection, positive downward.
    pub fn midspan_disp(&self) -> f64 {
        drop_of(&self.state.pos, &self.d.midspan, self.d.midspan_z0)
    }

    /// Deflection of the soffit over the supports, positive downward: the contact's give while
    /// the beam bears on them, the beam's rise when it lifts off (0 without supports).
    pub fn support_line_disp(&self) -> f64 {
        drop_of(
            &self.state.pos,
            &self.d.support_line,
            self.d.support_line_z0,
        )
    }
}

/// Particles whose initial position lies within `dx` of the soffit (z = 0) at any of the `xs`;
/// none without a beam.
fn soffit_discs(pos0: &[[f64; 3]], beam: bool, xs: &[f64], dx: f64) -> Vec<usize> {
    if !beam {
        return Vec::new();
    }
    (0..pos0.len())
        .filter(|&i| {
            let p = pos0[i];
            // sqrt of the sum, not hypot: the mid-span set stays the one of every earlier run.
            xs.iter()
                .any(|x| ((p[0] - x).powi(2) + p[2].powi(2)).sqrt() <= dx)
        })
        .collect()
}

/// How far the mean height of `idx` has fallen below `z0`; 0 for an empty set.
fn drop_of(pos: &[[f64; 3]], idx: &[usize], z0: f64) -> f64 {
    if idx.is_empty() {
        return 0.0;
    }
    -(mean_z(pos, idx) - z0)
}

fn mean_z(pos: &[[f64; 3]], idx: &[usize]) -> f64 {
    if idx.is_empty() {
        return 0.0;
    }
    idx.iter().map(|&i| pos[i][2]).sum::<f64>() / idx.len() as f64
}
