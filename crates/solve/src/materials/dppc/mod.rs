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
//! | next 3 | `tension_damage` not `off` | `d_1, d_2, d_3`, strength lost by rank of principal strain |
//! | next 3 | `crack` reading, `crack_closure = "opening"` | crack opening strains by the same rank |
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
pub mod damage;

use super::{compliance, dissipation, hooke, lame, rotate, Material, PointReport, StrainStep};
use cap::Cap;
use cone::Cone;
use damage::{Compression, Reading, Tension};
use nalgebra::Matrix3;
use rcsph_exchange::frame::flag;
use rcsph_exchange::scene::{CrackClosure, Model, TensionDamage};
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
}

/// The `[model]` switches this material reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Switches {
    pub cap: bool,
    pub compression_damage: bool,
    pub tension: Option<Reading>,
    /// The crack reading keeps each crack's opening, and a crack carries compression only once
    /// that is taken back (`model.crack_closure = "opening"`).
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
        };
        Self {
            cap: m.cap,
            compression_damage: m.compression_damage,
            tension,
            track_opening: tension == Some(Reading::Crack)
                && m.crack_closure == CrackClosure::Opening,
        }
    }
    /// The plain Drucker-Prager cone.
    pub fn cone_only() -> Self {
        Self {
            cap: false,
            compression_damage: false,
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
        let compression =
            (sw.cap && sw.compression_damage).then(|| Compression::new(p.youngs_modulus, sc));
        let tension = sw.tension.map(|r| Tension {
            track_opening: sw.track_opening && r == Reading::Crack,
            ..Tension::new(p.youngs_modulus, p.tensile_strength, p.fracture_energy, r)
        });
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
        let opening = slot(tension.is_some_and(|t| t.track_opening), 3);
        let flags = slot(compression.is_some() || tension.is_some(), 1);
        let layout = Layout {
            len: next,
            eps_v_p,
            damage_c,
            damage_t,
            opening,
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
    /// dissipates. Updates `c` and says whether the stress changed.
    fn cut_in_turn(
        &self,
        t: &Tension,
        d: &[f64; 3],
        frame: &Matrix3<f64>,
        c: &mut Corrected,
        mut opening: Option<&mut [f64]>,
    ) -> bool {
        let mut cut = |s: &Sym6| t.cut(d, s, frame, self.lambda, self.mu, opening.as_deref_mut());
        let mut sb = cut(&c.sigma_bar);
        for _ in 0..CRACK_PASSES {
            let cc = self.correct(&sb, c.kappa, c.eps_v_p);
            if cc.surface == Surface::Elastic {
                break;
            }
            c.kappa = cc.kappa;
            c.eps_v_p = cc.eps_v_p;
            sb = cut(&cc.sigma_bar);
        }
        let changed = sb != c.sigma_bar;
        c.sigma_bar = sb;
        changed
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
        // The crack reading's cuts all use the strain's principal frame: one eigen-solve per
        // step, and none for a particle that has not cracked.
        let crack_frame = match (self.tension, self.layout.damage_t) {
            (Some(t), Some(k))
                if t.reading == Reading::Crack && h[k..k + 3].iter().any(|&x| x > 0.0) =>
            {
                Some(rcsph_exchange::tensor::principal_frame(&step.strain).1)
            }
            _ => None,
        };
        if let (Some(t), Some(k)) = (self.tension, self.layout.damage_t) {
            // The tensile strength is reached in this step: a cone (or apex) return on the
            // tensile side, or the largest principal effective stress at st. Cracks open, and
            // damage grows, only then (deviation 9.9): a cracked particle that is compressed
            // later (cone dilatancy makes its lateral strains grow) keeps its damage as it is.
            let i1 = trace(&c.sigma_bar);
            // Largest principal stress <= I1/3 + (2/sqrt3) sqrt(J2): skip the eigen-solve
            // where even that bound is below st.
            let bound = i1 / 3.0 + 2.0 / 3f64.sqrt() * j2(&c.sigma_bar).sqrt();
            let cone_tension = matches!(c.surface, Surface::Cone | Surface::Apex) && i1 > 0.0;
            // The crack reading keeps the cut stress, below st once cracked: its cracks open
            // further where the cut is about to act.
            let active = cone_tension
                || (bound >= t.st * (1.0 - 1e-9)
                    && max_principal(&c.sigma_bar) >= t.st * (1.0 - 1e-9))
                || crack_frame.is_some_and(|v| t.cut_acts(&h[k..k + 3], &c.sigma_bar, &v));
            if active {
                flags |= flag::CRACKED;
                if t.grow(&mut h[k..k + 3], &c.sigma_bar, step) {
                    damaged = true;
                }
            }
        }
        // The crack reading cuts the stress itself (docs/model.md 9.11).
        if let (Some(t), Some(k)) = (self.tension, self.layout.damage_t) {
            let d = [h[k], h[k + 1], h[k + 2]];
            if t.reading == Reading::Crack && d.iter().any(|&x| x > 0.0) {
                // A particle that cracks in this very step has no frame yet.
                let frame = crack_frame
                    .unwrap_or_else(|| rcsph_exchange::tensor::principal_frame(&step.strain).1);
                let opening = self.layout.opening.map(|o| &mut h[o..o + 3]);
                if self.cut_in_turn(&t, &d, &frame, &mut c, opening) {
                    plastic = true;
                }
                h[SIGMA_BAR..SIGMA_BAR + 6].copy_from_slice(&c.sigma_bar);
                h[KAPPA] = c.kappa;
                if let Some(k) = self.layout.eps_v_p {
                    h[k] = c.eps_v_p;
                }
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
        dissipation(
            stress,
            &deps_p,
            &undamaged,
            &compliance(lambda, mu, &c.sigma_bar),
        )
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
