//! The DPPC concrete of the paper (METHOD.md section 4): a Drucker-Prager cone ([`cone`]) with a
//! plane cap ([`cap`]) integrated on the effective stress `sigma_bar` by an elastic predictor
//! and a return map, then damage ([`damage`]): `sigma = phi_t phi_c^2 sigma_bar`.
//!
//! # History layout (per particle, in this order; a part that is switched off is absent)
//!
//! | slot | present when | content |
//! |---|---|---|
//! | 0..6 | always | effective stress `sigma_bar` `[xx, yy, zz, xy, yz, zx]`, co-rotated each step |
//! | 6 | always | `kappa`, cone plastic strain (axial plastic strain of uniaxial compression) |
//! | next | `cap` | `eps_v^p`, volumetric plastic strain `tr(eps^p)` (cone dilatancy + cap compaction) |
//! | next | `cap` and `compression_damage` | `D`, compressive damage |
//! | next 3 | `tension_damage` not `off` | `d_1, d_2, d_3`, strength lost by rank of principal strain (by crack axis for `fixed_crack`) |
//! | next 3 | `crack` with `crack_closure = "opening"`, or `fixed_crack` | crack opening strains, by the same rank or axis |
//! | next 6 | `fixed_crack` | the first two crack axes (unit vectors; zero until cracked), co-rotated |
//! | last | any damage | flags: 1 cracked, 2 crushed, 8 cap has yielded (damage onset) |
//!
//! The state is the history: `update` recomputes the Cauchy stress from `sigma_bar` and the
//! damage and ignores the incoming Cauchy stress (beyond overwriting it). A solver that
//! zeroes a particle's stress (erosion) must stop calling `update` for it.
//!
//! Compressive damage needs the cap (it starts at the onset of cap yielding), so
//! `compression_damage` without `cap` stores and computes nothing.

pub mod cap;
pub mod cone;
pub mod crack;
pub mod damage;

use super::{compliance, dissipation, hooke, lame, rotate, Material, PointReport, StrainStep};
use cap::Cap;
use cone::Cone;
use damage::{Compression, Reading, Tension};
use rcsph_exchange::frame::flag;
use rcsph_exchange::scene::{CrackClosure, CrushingStrain, Model, TensionDamage};
use rcsph_exchange::tensor::{deviator, j2, max_principal, trace, Sym6};

/// Internal flag: the cap has yielded once, so compressive damage accumulates.
const CAP_YIELDED: u8 = 8;
const SIGMA_BAR: usize = 0;
const KAPPA: usize = 6;

/// Parameters after `scale` (see [`super::build`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DppcParams {
    pub density: f64,
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    pub compressive_strength: f64,
    pub tensile_strength: f64,
    pub fracture_energy: f64,
    pub hardening_modulus: f64,
    pub cap_factor: f64,
    pub cap_initial: f64,
    /// `sqrt(sc)` with sc in MPa, as a stress (Pa): the scale of the fixed crack's interlock law.
    pub interlock_strength: f64,
    /// Largest aggregate size (m).
    pub aggregate_size: f64,
}

/// The `[model]` switches this material reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Switches {
    pub cap: bool,
    pub compression_damage: bool,
    /// Where the compressive damage reaches 1 (`model.crushing_strain`, docs/model.md 25).
    pub crushing: CrushingStrain,
    pub tension: Option<Reading>,
    /// The crack readings keep each crack's opening, and a crack carries compression only once
    /// that is taken back (`model.crack_closure = "opening"`; the fixed crack always does, the
    /// readings that do not cut never).
    pub track_opening: bool,
}

impl Switches {
    pub fn from_model(m: &Model) -> Self {
        let tension = match m.tension_damage {
            TensionDamage::Off => None,
            TensionDamage::Scalar => Some(Reading::Scalar),
            TensionDamage::Orthotropic => Some(Reading::Orthotropic),
            TensionDamage::Unilateral => Some(Reading::Unilateral),
            TensionDamage::Crack => Some(Reading::Crack),
            TensionDamage::FixedCrack => Some(Reading::FixedCrack),
        };
        Self {
            cap: m.cap,
            compression_damage: m.compression_damage,
            crushing: m.crushing_strain,
            tension,
            track_opening: tension.is_some_and(Reading::cuts)
                && m.crack_closure == CrackClosure::Opening,
        }
    }
    /// The plain Drucker-Prager cone.
    pub fn cone_only() -> Self {
        Self {
            cap: false,
            compression_damage: false,
            crushing: CrushingStrain::SqrtEpsCru,
            tension: None,
            track_opening: false,
        }
    }
}

/// Which surface a return went to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Surface {
    Elastic,
    Cone,
    Apex,
    Cap,
    Corner,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Layout {
    len: usize,
    eps_v_p: Option<usize>,
    damage_c: Option<usize>,
    damage_t: Option<usize>,
    opening: Option<usize>,
    crack_axes: Option<usize>,
    flags: Option<usize>,
}

/// Passes of cone-and-cap return and crack cut in turn for the crack reading.
const CRACK_PASSES: usize = 3;

#[derive(Debug, Clone)]
pub struct Dppc {
    density: f64,
    lambda: f64,
    mu: f64,
    bulk: f64,
    cone: Cone,
    cap: Option<Cap>,
    compression: Option<Compression>,
    tension: Option<Tension>,
    /// The fixed crack's laws (present with `fixed_crack`).
    crack: Option<crack::Law>,
    layout: Layout,
    /// Acceptance tolerance of a trial against a surface (Pa).
    tol: f64,
}

/// The result of the plastic corrector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corrected {
    pub sigma_bar: Sym6,
    pub kappa: f64,
    pub eps_v_p: f64,
    pub surface: Surface,
}

impl Dppc {
    pub fn new(p: &DppcParams, sw: &Switches) -> Self {
        let (lambda, mu) = lame(p.youngs_modulus, p.poisson_ratio);
        let sc = p.compressive_strength;
        let cap = sw.cap.then(|| Cap::new(sc, p.cap_factor, p.cap_initial));
        let compression = (sw.cap && sw.compression_damage)
            .then(|| Compression::new(p.youngs_modulus, sc, sw.crushing));
        let tension = sw
            .tension
            .map(|r| Tension::new(p.youngs_modulus, p.tensile_strength, p.fracture_energy, r));
        let cuts = tension.is_some_and(|t| t.reading.cuts());
        let fixed = tension.is_some_and(|t| t.reading == Reading::FixedCrack);
        let mut next = KAPPA + 1;
        let mut slot = |present: bool, n: usize| {
            present.then(|| {
                next += n;
                next - n
            })
        };
        let eps_v_p = slot(cap.is_some(), 1);
        let damage_c = slot(compression.is_some(), 1);
        let damage_t = slot(tension.is_some(), 3);
        // A fixed crack always keeps its openings: without them a crack whose strain falls is in
        // compression at once, and the turn of docs/model.md 9.16 loads it as it loads `crack`.
        let opening = slot(fixed || (cuts && sw.track_opening), 3);
        let crack_axes = slot(fixed, crack::FRAME_LEN);
        let flags = slot(compression.is_some() || tension.is_some(), 1);
        let layout = Layout {
            len: next,
            eps_v_p,
            damage_c,
            damage_t,
            opening,
            crack_axes,
            flags,
        };
        Self {
            density: p.density,
            lambda,
            mu,
            bulk: lambda + 2.0 * mu / 3.0,
            cone: Cone::new(sc, p.tensile_strength, p.hardening_modulus),
            cap,
            compression,
            tension,
            crack: tension.filter(|_| fixed).map(|t| crack::Law {
                tension: t,
                interlock: crack::Interlock {
                    scale: p.interlock_strength,
                    aggregate_size: p.aggregate_size,
                },
                lambda,
                mu,
            }),
            layout,
            tol: 1e-12 * sc,
        }
    }

    pub fn cone(&self) -> &Cone {
        &self.cone
    }
    pub fn cap(&self) -> Option<&Cap> {
        self.cap.as_ref()
    }
    pub fn tension(&self) -> Option<&Tension> {
        self.tension.as_ref()
    }
    pub fn compression(&self) -> Option<&Compression> {
        self.compression.as_ref()
    }

    /// The effective stress kept in the history.
    pub fn effective_stress(&self, h: &[f64]) -> Sym6 {
        let b = &h[SIGMA_BAR..SIGMA_BAR + 6];
        [b[0], b[1], b[2], b[3], b[4], b[5]]
    }

    /// Cone and (when present) cap functions of an effective stress for the particle's
    /// hardening state; `<= 0` inside.
    pub fn surfaces(&self, sigma_bar: &Sym6, h: &[f64]) -> (f64, Option<f64>) {
        let i1 = trace(sigma_bar);
        let f_dp = self.cone.f(i1, j2(sigma_bar).sqrt(), h[KAPPA]);
        let f_pc = self
            .cap
            .map(|c| c.f(i1, self.layout.eps_v_p.map_or(0.0, |k| h[k])));
        (f_dp, f_pc)
    }

    fn flags(&self, h: &[f64]) -> u8 {
        self.layout.flags.map_or(0, |k| h[k] as u8)
    }

    /// The crack reading's return: the cut, then the cone and cap again, up to `CRACK_PASSES`
    /// times in turn; each pass is a plastic flow on the stress the particle carries, so each
    /// dissipates. `cut` gives the cut stress and the cut's plastic work, each of its flows read
    /// at its own end stress. Updates `c`; where the stress changed, returns the passes' plastic
    /// work on the effective stress, each return read at its own end stress
    /// (`s_out : C^-1 (s_in - s_out)`, not negative for the cone, apex, cap or corner), so that a
    /// cut and a later cone return in one step are not both read at the step's end stress.
    fn cut_in_turn(
        &self,
        c: &mut Corrected,
        mut cut: impl FnMut(&Sym6) -> (Sym6, f64),
    ) -> Option<f64> {
        let (mut sb, mut work) = cut(&c.sigma_bar);
        for _ in 0..CRACK_PASSES {
            let cc = self.correct(&sb, c.kappa, c.eps_v_p);
            if cc.surface == Surface::Elastic {
                break;
            }
            c.kappa = cc.kappa;
            c.eps_v_p = cc.eps_v_p;
            work += self.pass_work(&sb, &cc.sigma_bar);
            let (next, w) = cut(&cc.sigma_bar);
            sb = next;
            work += w;
        }
        let changed = sb != c.sigma_bar;
        c.sigma_bar = sb;
        changed.then_some(work)
    }

    /// The plastic work of one return from `from` to `to`, read at `to`.
    fn pass_work(&self, from: &Sym6, to: &Sym6) -> f64 {
        let back = [0, 1, 2, 3, 4, 5].map(|k| from[k] - to[k]);
        rcsph_exchange::tensor::ddot(to, &compliance(self.lambda, self.mu, &back))
    }

    /// Plastic corrector of a trial effective stress (the return map of cone, apex, cap and
    /// corner), for the hardening state `kappa`, `eps_v_p` at the start of the step.
    pub fn correct(&self, trial: &Sym6, kappa: f64, eps_v_p: f64) -> Corrected {
        let i1 = trace(trial);
        let s = deviator(trial);
        let sj = (0.5 * rcsph_exchange::tensor::ddot(&s, &s)).sqrt();
        let build = |i1n: f64, sjn: f64| -> Sym6 {
            let r = if sj > 0.0 { sjn / sj } else { 0.0 };
            let p = i1n / 3.0;
            [
                r * s[0] + p,
                r * s[1] + p,
                r * s[2] + p,
                r * s[3],
                r * s[4],
                r * s[5],
            ]
        };
        let cone_ok = self.cone.f(i1, sj, kappa) <= self.tol;
        let cap_ok = !matches!(self.cap, Some(c) if c.f(i1, eps_v_p) > self.tol);
        if cone_ok && cap_ok {
            return Corrected {
                sigma_bar: *trial,
                kappa,
                eps_v_p,
                surface: Surface::Elastic,
            };
        }
        let a = self.cone.alpha;
        let via_cone = || {
            let r = self.cone.ret(self.bulk, self.mu, i1, sj, kappa);
            let c = Corrected {
                sigma_bar: build(r.i1, r.sqrt_j2),
                kappa: kappa + self.cone.kappa_rate() * r.dlambda,
                eps_v_p: eps_v_p + 3.0 * a * r.dlambda,
                surface: if r.apex { Surface::Apex } else { Surface::Cone },
            };
            (c, r.i1)
        };
        let Some(cap) = self.cap else {
            return via_cone().0;
        };
        if !cap_ok {
            let r = cap.ret(self.bulk, i1, sj, eps_v_p);
            if self.cone.f(r.i1, sj, kappa) <= self.tol {
                return Corrected {
                    sigma_bar: build(r.i1, sj),
                    kappa,
                    eps_v_p: r.eps_v_p,
                    surface: Surface::Cap,
                };
            }
        }
        if !cone_ok {
            let (c, i1n) = via_cone();
            if cap.f(i1n, c.eps_v_p) <= self.tol {
                return c;
            }
        }
        let r = cap.corner(&self.cone, self.bulk, self.mu, i1, sj, kappa, eps_v_p);
        Corrected {
            sigma_bar: build(r.i1, r.sqrt_j2),
            kappa: kappa + self.cone.kappa_rate() * r.dlambda_cone,
            eps_v_p: r.eps_v_p,
            surface: Surface::Corner,
        }
    }

    /// Whether the corrected stress has reached the tensile strength in this step: `(a cone or
    /// apex return on the tensile side, that or the largest principal effective stress at st)`.
    /// Cracks open, and damage grows, only then (deviation 9.9): a cracked particle that is
    /// compressed later (cone dilatancy makes its lateral strains grow) keeps its damage.
    fn tensile_strength_reached(&self, t: &Tension, c: &Corrected) -> (bool, bool) {
        let i1 = trace(&c.sigma_bar);
        let cone_tension = Self::cone_tension(c);
        // Largest principal stress <= I1/3 + (2/sqrt3) sqrt(J2): skip the eigen-solve where
        // even that bound is below st.
        let bound = i1 / 3.0 + 2.0 / 3f64.sqrt() * j2(&c.sigma_bar).sqrt();
        let reached = cone_tension
            || (bound >= t.st * (1.0 - 1e-9) && max_principal(&c.sigma_bar) >= t.st * (1.0 - 1e-9));
        (cone_tension, reached)
    }

    /// A cone (or apex) return on the tensile side.
    fn cone_tension(c: &Corrected) -> bool {
        matches!(c.surface, Surface::Cone | Surface::Apex) && trace(&c.sigma_bar) > 0.0
    }

    /// Writes the corrected state back to the history.
    fn keep(&self, c: &Corrected, h: &mut [f64]) {
        h[SIGMA_BAR..SIGMA_BAR + 6].copy_from_slice(&c.sigma_bar);
        h[KAPPA] = c.kappa;
        if let Some(k) = self.layout.eps_v_p {
            h[k] = c.eps_v_p;
        }
    }

    /// Tension damage by rank of principal strain (every reading but `fixed_crack`): grows the
    /// damage `h[k..k + 3]` where the strength is reached and, for the crack reading, cuts the
    /// stress in the strain's principal frame (docs/model.md 9.11). Returns whether the damage
    /// grew and, where the cut changed the stress, its passes' plastic work.
    fn ranked_tension_step(
        &self,
        t: &Tension,
        k: usize,
        h: &mut [f64],
        c: &mut Corrected,
        step: &StrainStep,
        flags: &mut u8,
    ) -> (bool, Option<f64>) {
        // The crack reading's cuts all use the strain's principal frame: one eigen-solve per
        // step, and none for a particle that has not cracked.
        let crack_frame = (t.reading == Reading::Crack && h[k..k + 3].iter().any(|&x| x > 0.0))
            .then(|| rcsph_exchange::tensor::principal_frame(&step.strain).1);
        let (_, reached) = self.tensile_strength_reached(t, c);
        // The crack reading keeps the cut stress, below st once cracked: its cracks open
        // further where the cut is about to act.
        let active =
            reached || crack_frame.is_some_and(|v| t.cut_acts(&h[k..k + 3], &c.sigma_bar, &v));
        let mut grew = false;
        if active {
            *flags |= flag::CRACKED;
            grew = t.grow(&mut h[k..k + 3], &c.sigma_bar, step);
        }
        let d = [h[k], h[k + 1], h[k + 2]];
        if t.reading != Reading::Crack || d.iter().all(|&x| x <= 0.0) {
            return (grew, None);
        }
        // A particle that cracks in this very step has no frame yet.
        let frame =
            crack_frame.unwrap_or_else(|| rcsph_exchange::tensor::principal_frame(&step.strain).1);
        let mut opening = self.layout.opening.map(|o| &mut h[o..o + 3]);
        let (lambda, mu) = (self.lambda, self.mu);
        let cut = self.cut_in_turn(c, |s| {
            t.cut(&d, s, &frame, lambda, mu, opening.as_deref_mut())
        });
        self.keep(c, h);
        (grew, cut)
    }

    /// The fixed crack (docs/model.md 9.17, [`crack`]): turns the particle's crack axes with the
    /// spin, or sets them where it first reaches its tensile strength; grows the damage of each
    /// axis `h[k..k + 3]` and cuts and slides the stress on the cracked ones. Returns what
    /// [`Self::ranked_tension_step`] returns.
    fn fixed_crack_step(
        &self,
        law: &crack::Law,
        k: usize,
        h: &mut [f64],
        c: &mut Corrected,
        step: &StrainStep,
        flags: &mut u8,
    ) -> (bool, Option<f64>) {
        let ax = self.layout.crack_axes.expect("fixed_crack has crack axes");
        let cone_tension = Self::cone_tension(c);
        // Once cracked, the axes' own normal stresses decide (`crack::grow`): no eigen-solve.
        let frame = match crack::load(&h[ax..ax + crack::FRAME_LEN]) {
            Some(f) => crack::turn(&f, &step.spin),
            None if self.tensile_strength_reached(&law.tension, c).1 => crack::onset(&c.sigma_bar),
            None => return (false, None),
        };
        *flags |= flag::CRACKED;
        crack::store(&frame, &mut h[ax..ax + crack::FRAME_LEN]);
        let grew = law.grow(&mut h[k..k + 3], &c.sigma_bar, &frame, step, cone_tension);
        let d = [h[k], h[k + 1], h[k + 2]];
        if d.iter().all(|&x| x <= 0.0) {
            return (grew, None);
        }
        let mut opening = self.layout.opening.map(|o| &mut h[o..o + 3]);
        let cut = self.cut_in_turn(c, |s| {
            law.cut(&d, s, &frame, step.dx, opening.as_deref_mut())
        });
        self.keep(c, h);
        (grew, cut)
    }

    /// Damaged Cauchy stress of the history's effective stress.
    fn cauchy(&self, sigma_bar: &Sym6, h: &[f64], strain: &Sym6) -> Sym6 {
        let d_t = self.layout.damage_t.map(|k| [h[k], h[k + 1], h[k + 2]]);
        self.damaged(sigma_bar, self.layout.damage_c.map(|k| h[k]), d_t, strain)
    }

    /// `phi_t phi_c^2 sigma_bar` for the given damages.
    fn damaged(
        &self,
        sigma_bar: &Sym6,
        d_c: Option<f64>,
        d_t: Option<[f64; 3]>,
        strain: &Sym6,
    ) -> Sym6 {
        let mut sigma = match (self.tension, d_t) {
            (Some(t), Some(d)) => t.apply(&d, sigma_bar, strain),
            _ => *sigma_bar,
        };
        if let Some(d) = d_c {
            sigma = sigma.map(|v| (1.0 - d) * v);
        }
        sigma
    }
}

impl Material for Dppc {
    fn density(&self) -> f64 {
        self.density
    }
    fn p_wave_modulus(&self) -> f64 {
        self.lambda + 2.0 * self.mu
    }
    /// `sigma : C^-1 : sigma_bar / 2`: the elastic energy of the effective stress under the
    /// damage (what unloading at fixed damage would give back); 0 once crushed.
    fn stored_energy(&self, stress: &Sym6, h: &[f64]) -> f64 {
        let eps_e = compliance(self.lambda, self.mu, &self.effective_stress(h));
        0.5 * rcsph_exchange::tensor::ddot(stress, &eps_e)
    }
    fn history_len(&self) -> usize {
        self.layout.len
    }
    /// The slots of the module doc's table: `sigma_bar_xx` .. `sigma_bar_zx`, `kappa`,
    /// `eps_v_p`, `damage_compression`, `damage_tension_1..3`, `opening_1..3`,
    /// `crack_axis1_x` .. `crack_axis2_z`, `flags`, those present.
    fn history_names(&self) -> Vec<String> {
        let l = &self.layout;
        let mut names = vec![String::new(); l.len];
        for (k, c) in super::SYM6_NAMES.iter().enumerate() {
            names[SIGMA_BAR + k] = format!("sigma_bar_{c}");
        }
        names[KAPPA] = "kappa".into();
        let mut put = |slot: Option<usize>, list: &[&str]| {
            if let Some(a) = slot {
                for (k, n) in list.iter().enumerate() {
                    names[a + k] = n.to_string();
                }
            }
        };
        put(l.eps_v_p, &["eps_v_p"]);
        put(l.damage_c, &["damage_compression"]);
        put(
            l.damage_t,
            &["damage_tension_1", "damage_tension_2", "damage_tension_3"],
        );
        put(l.opening, &["opening_1", "opening_2", "opening_3"]);
        put(
            l.crack_axes,
            &[
                "crack_axis1_x",
                "crack_axis1_y",
                "crack_axis1_z",
                "crack_axis2_x",
                "crack_axis2_y",
                "crack_axis2_z",
            ],
        );
        put(l.flags, &["flags"]);
        names
    }
    fn init_history(&self, h: &mut [f64]) {
        h[..self.layout.len].fill(0.0);
    }
    fn update(&self, stress: &mut Sym6, h: &mut [f64], step: &StrainStep) -> f64 {
        let mut flags = self.flags(h);
        if flags & flag::CRUSHED != 0 {
            *stress = [0.0; 6];
            return 0.0;
        }
        let start_bar = rotate(&self.effective_stress(h), &step.spin);
        let inc = hooke(self.lambda, self.mu, &step.deps);
        let mut trial = start_bar;
        for k in 0..6 {
            trial[k] += inc[k];
        }
        let eps_v_p = self.layout.eps_v_p.map_or(0.0, |k| h[k]);
        let mut c = self.correct(&trial, h[KAPPA], eps_v_p);
        h[SIGMA_BAR..SIGMA_BAR + 6].copy_from_slice(&c.sigma_bar);
        h[KAPPA] = c.kappa;
        if let Some(k) = self.layout.eps_v_p {
            h[k] = c.eps_v_p;
        }
        let mut plastic = c.surface != Surface::Elastic;
        let mut damaged = false;
        // Damage of the start of the step, for the energy that its growth releases.
        let d_c0 = self.layout.damage_c.map(|k| h[k]);
        let d_t0 = self.layout.damage_t.map(|k| [h[k], h[k + 1], h[k + 2]]);

        if let (Some(comp), Some(k)) = (self.compression, self.layout.damage_c) {
            if matches!(c.surface, Surface::Cap | Surface::Corner) {
                flags |= CAP_YIELDED;
            }
            if flags & CAP_YIELDED != 0 {
                let d = comp.damage(c.eps_v_p);
                if d > h[k] {
                    h[k] = d;
                    damaged = true;
                }
                if h[k] >= 1.0 {
                    flags |= flag::CRUSHED;
                }
            }
        }
        // The plastic work of a step whose stress a crack reading cut, pass by pass.
        let mut cut_work = None;
        if let (Some(t), Some(k)) = (self.tension, self.layout.damage_t) {
            let returned = c.sigma_bar;
            let (grew, cut) = if let Some(law) = &self.crack {
                self.fixed_crack_step(law, k, h, &mut c, step, &mut flags)
            } else {
                self.ranked_tension_step(&t, k, h, &mut c, step, &mut flags)
            };
            damaged |= grew;
            if let Some(w) = cut {
                plastic = true;
                // Only where a cut acted: the first return's work, read at its own end.
                cut_work = Some(self.pass_work(&trial, &returned) + w);
            }
        }
        if let Some(k) = self.layout.flags {
            h[k] = flags as f64;
        }
        *stress = if flags & flag::CRUSHED != 0 {
            [0.0; 6]
        } else {
            self.cauchy(&c.sigma_bar, h, &step.strain)
        };
        if !plastic && !damaged {
            return 0.0;
        }
        let (lambda, mu) = (self.lambda, self.mu);
        // deps^p = C^-1 (trial - sigma_bar).
        let back = [0, 1, 2, 3, 4, 5].map(|k| trial[k] - c.sigma_bar[k]);
        let deps_p = if plastic {
            compliance(lambda, mu, &back)
        } else {
            [0.0; 6]
        };
        let undamaged = if damaged {
            self.damaged(&c.sigma_bar, d_c0, d_t0, &step.strain)
        } else {
            *stress
        };
        let eps_e = compliance(lambda, mu, &c.sigma_bar);
        match cut_work {
            // The crack readings keep the cut stress as it is, so the Cauchy stress is
            // `(1 - D) sigma_bar` and its plastic work that of the passes, scaled alike.
            Some(w) => {
                let phi_c = self.layout.damage_c.map_or(1.0, |k| (1.0 - h[k]).max(0.0));
                let released = [0, 1, 2, 3, 4, 5].map(|k| undamaged[k] - stress[k]);
                phi_c * w + 0.5 * rcsph_exchange::tensor::ddot(&released, &eps_e)
            }
            None => dissipation(stress, &deps_p, &undamaged, &eps_e),
        }
    }
    fn report(&self, h: &[f64]) -> PointReport {
        PointReport {
            damage_tension: self
                .layout
                .damage_t
                .map_or(0.0, |k| Tension::reported(&h[k..k + 3])),
            damage_compression: self.layout.damage_c.map_or(0.0, |k| h[k]),
            plastic_strain: h[KAPPA],
            flags: self.flags(h) & (flag::CRACKED | flag::CRUSHED),
        }
    }
    fn volumetric_plastic_strain(&self, h: &[f64]) -> f64 {
        self.layout.eps_v_p.map_or(0.0, |k| h[k])
    }
}

#[cfg(test)]
mod tests;
