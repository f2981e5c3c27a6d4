//! Value and geometry checks of a typed scene: sizes positive and finite, names that resolve,
//! rebar inside the section, supports on the beam, impactor clear of the beam, a lattice that
//! resolves the cover and the link spacing, and a particle count that fits in memory.
//!
//! Each check returns the first [`SceneError`] with the key path (spelled as serde_path_to_error
//! spells it: `beam.bars[0].z`), the value and the valid range. Checks that need the lattice
//! itself (bars sharing particles, particles on a symmetry plane) live in `rcsph-prep`.

use super::{
    load::SceneError, BarStrain, Beam, Body, CrackClosure, MaterialSpec, Scene, Shape, Side,
    StressForm, SupportShape, TensionDamage,
};

/// More particles than this is almost surely a typo in `numerics.dx` (and would exhaust memory).
pub const MAX_PARTICLES: f64 = 5.0e7;

struct Checker<'a> {
    label: &'a str,
    scene: &'a Scene,
}

type R = Result<(), SceneError>;

/// A derived number with six significant digits: 0.0685, not 0.06849999999999999.
fn num(v: f64) -> String {
    format!("{v:.5e}")
        .parse::<f64>()
        .map_or_else(|_| v.to_string(), |r| r.to_string())
}

/// Rewrites long floats in a message (derived limits such as 0.06849999999999999) with six
/// significant digits, so a message reads as a person would write it.
fn tidy(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < c.len() {
        if c[i].is_ascii_digit() && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_')) {
            let start = i;
            while i < c.len() && (c[i].is_ascii_digit() || c[i] == '.') {
                i += 1;
            }
            if i + 1 < c.len() && c[i] == 'e' && (c[i + 1].is_ascii_digit() || c[i + 1] == '-') {
                i += 2;
                while i < c.len() && c[i].is_ascii_digit() {
                    i += 1;
                }
            }
            let tok: String = c[start..i].iter().collect();
            let digits = tok
                .chars()
                .take_while(|&ch| ch != 'e')
                .filter(|ch| ch.is_ascii_digit())
                .count();
            match tok.parse::<f64>() {
                Ok(v) if digits > 9 && tok.contains('.') => out.push_str(&num(v)),
                _ => out.push_str(&tok),
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

fn fmt3(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| x.to_string()).collect();
    format!("[{}]", parts.join(", "))
}

impl Checker<'_> {
    fn err(&self, key: &str, value: impl ToString, expected: impl Into<String>) -> SceneError {
        SceneError::new(self.label, key, value.to_string(), tidy(&expected.into()))
    }
    fn positive(&self, key: &str, v: f64) -> R {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.err(key, v, "expected a finite number > 0"))
        }
    }
    fn non_negative(&self, key: &str, v: f64) -> R {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.err(key, v, "expected a finite number >= 0"))
        }
    }
    fn finite(&self, key: &str, v: &[f64]) -> R {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.err(key, fmt3(v), "expected finite numbers (no nan or inf)"))
        }
    }
    fn within(&self, key: &str, v: f64, lo: f64, hi: f64, what: &str) -> R {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(())
        } else {
            Err(self.err(key, v, format!("expected {what}")))
        }
    }
    fn material(&self, key: &str, name: &str) -> R {
        if self.scene.materials.contains_key(name) {
            Ok(())
        } else {
            let valid: Vec<String> = self
                .scene
                .materials
                .keys()
                .map(|k| format!("\"{k}\""))
                .collect();
            Err(self.err(
                key,
                format!("\"{name}\""),
                format!(
                    "unknown material; defined in [materials]: {}",
                    valid.join(", ")
                ),
            ))
        }
    }
    /// A material that must be a von Mises steel or elastic (rebar).
    fn steel(&self, key: &str, name: &str) -> R {
        self.material(key, name)?;
        match self.scene.materials[name] {
            MaterialSpec::Dppc(_) => Err(self.err(
                key,
                format!("\"{name}\""),
                "rebar needs a `von_mises` or `elastic` material, not `dppc`",
            )),
            _ => Ok(()),
        }
    }

    fn numerics(&self) -> R {
        let n = &self.scene.numerics;
        self.positive("numerics.dx", n.dx)?;
        self.positive("numerics.eta", n.eta)?;
        self.within(
            "numerics.cfl",
            n.cfl,
            f64::MIN_POSITIVE,
            4.0,
            // Above about 0.5 explicit SPH goes unstable; values up to 4 are accepted so that a
            // user can see the solver's instability guard stop such a run (tests/cli.rs).
            "a Courant number in (0, 4] (0.1-0.5 is stable; 0.3 is the default)",
        )?;
        self.positive("numerics.end_time", n.end_time)?;
        self.non_negative("numerics.viscosity_alpha", n.viscosity_alpha)?;
        self.non_negative("numerics.viscosity_beta", n.viscosity_beta)?;
        self.finite("numerics.gravity", &n.gravity)?;
        self.positive("numerics.max_energy_error", n.max_energy_error)?;
        self.positive("numerics.contact_kappa", n.contact_kappa)
    }

    fn output(&self) -> R {
        let o = &self.scene.output;
        self.non_negative("output.history_every", o.history_every)?;
        self.positive("output.frame_every", o.frame_every)?;
        self.positive("output.checkpoint_every", o.checkpoint_every)
    }

    fn model(&self) -> R {
        let m = &self.scene.model;
        self.within("model.psi", m.psi, 0.0, 1.0, "a number in [0, 1]")?;
        self.positive("model.erosion_limit", m.erosion_limit)?;
        self.positive("model.erosion_time", m.erosion_time)?;
        self.within(
            "model.erosion_h_factor",
            m.erosion_h_factor,
            f64::MIN_POSITIVE,
            1.0,
            "a factor in (0, 1]",
        )?;
        self.non_negative(
            "model.artificial_stress_epsilon",
            m.artificial_stress_epsilon,
        )?;
        self.positive("model.artificial_stress_n", m.artificial_stress_n)?;
        self.within(
            "model.steel_cell_fraction",
            m.steel_cell_fraction,
            f64::MIN_POSITIVE,
            1.0,
            "a steel fraction in (0, 1]",
        )?;
        if m.crack_closure == CrackClosure::Opening
            && !matches!(
                m.tension_damage,
                TensionDamage::Crack | TensionDamage::FixedCrack
            )
        {
            return Err(self.err(
                "model.crack_closure",
                "\"opening\"",
                "\"opening\" tracks the cracks of model.tension_damage = \"crack\" or \
                 \"fixed_crack\"; with another reading use \"immediate\" (the default)",
            ));
        }
        if m.bar_strain == BarStrain::Line {
            let n = &self.scene.numerics;
            if n.stress_form != StressForm::Volume || n.kernel_correction {
                return Err(self.err(
                    "model.bar_strain",
                    "\"line\"",
                    "\"line\" is conjugate to the volume form of the stress term with the plain \
                     kernel gradient: it needs numerics.stress_form = \"volume\" (the default) \
                     and numerics.kernel_correction = false (the default)",
                ));
            }
        }
        self.within(
            "model.bar_hourglass",
            m.bar_hourglass,
            0.0,
            10.0,
            "a number from 0 (off, the default) to 10",
        )?;
        if let Some(axis) = m.plane_strain {
            let planes = self.scene.symmetry_planes.iter().filter(|p| p.axis == axis);
            let sides: Vec<_> = planes.map(|p| p.keep).collect();
            if !(sides.contains(&Side::Positive) && sides.contains(&Side::Negative)) {
                return Err(self.err(
                    "model.plane_strain",
                    format!("\"{}\"", ["x", "y", "z"][axis.index()]),
                    "plane strain needs a slab: two [[symmetry_planes]] on that axis, one keeping \
                     the positive and one the negative side",
                ));
            }
        }
        Ok(())
    }

    fn materials(&self) -> R {
        if self.scene.materials.is_empty() {
            return Err(self.err(
                "materials",
                "{}",
                "define at least one material, e.g. [materials.steel]",
            ));
        }
        for (name, m) in &self.scene.materials {
            let k = |f: &str| format!("materials.{name}.{f}");
            self.positive(&k("density"), m.density())?;
            self.positive(&k("youngs_modulus"), m.youngs_modulus())?;
            let nu = m.poisson_ratio();
            if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
                return Err(self.err(
                    &k("poisson_ratio"),
                    nu,
                    "expected a Poisson ratio in (-1, 0.5)",
                ));
            }
            match m {
                MaterialSpec::Elastic(_) => {}
                MaterialSpec::Dppc(d) => {
                    self.positive(&k("compressive_strength"), d.compressive_strength)?;
                    self.positive(&k("tensile_strength"), d.tensile_strength)?;
                    if d.tensile_strength >= d.compressive_strength {
                        return Err(self.err(
                            &k("tensile_strength"),
                            d.tensile_strength,
                            format!(
                                "expected less than compressive_strength = {}",
                                d.compressive_strength
                            ),
                        ));
                    }
                    self.positive(&k("fracture_energy"), d.fracture_energy)?;
                    self.non_negative(&k("hardening_modulus"), d.hardening_modulus)?;
                    self.positive(&k("cap_factor"), d.cap_factor)?;
                    self.positive(&k("cap_initial"), d.cap_initial)?;
                    self.positive(&k("aggregate_size"), d.aggregate_size)?;
                    if d.cap_initial > d.cap_factor {
                        return Err(self.err(
                            &k("cap_initial"),
                            d.cap_initial,
                            format!(
                                "expected at most cap_factor = {} (the cap only moves outwards)",
                                d.cap_factor
                            ),
                        ));
                    }
                }
                MaterialSpec::VonMises(v) => {
                    self.positive(&k("yield_stress"), v.yield_stress)?;
                    if let Some(h) = v.hardening_modulus {
                        self.non_negative(&k("hardening_modulus"), h)?;
                    }
                    match (v.cowper_symonds_c, v.cowper_symonds_p) {
                        (Some(c), Some(p)) => {
                            self.positive(&k("cowper_symonds_c"), c)?;
                            self.positive(&k("cowper_symonds_p"), p)?;
                        }
                        (None, None) => {}
                        (Some(c), None) => {
                            return Err(self.err(
                                &k("cowper_symonds_c"),
                                c,
                                "expected cowper_symonds_p too (both or neither)",
                            ))
                        }
                        (None, Some(p)) => {
                            return Err(self.err(
                                &k("cowper_symonds_p"),
                                p,
                                "expected cowper_symonds_c too (both or neither)",
                            ))
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn beam(&self, b: &Beam) -> R {
        let dx = self.scene.numerics.dx;
        self.positive("beam.length", b.length)?;
        self.positive("beam.span", b.span)?;
        self.positive("beam.width", b.width)?;
        self.positive("beam.depth", b.depth)?;
        if b.span > b.length {
            return Err(self.err(
                "beam.span",
                b.span,
                format!("expected at most the beam length {}", b.length),
            ));
        }
        self.material("beam.material", &b.material)?;
        let (hw, d) = (0.5 * b.width, b.depth);
        for (i, bar) in b.bars.iter().enumerate() {
            let k = |f: &str| format!("beam.bars[{i}].{f}");
            self.positive(&k("diameter"), bar.diameter)?;
            self.finite(&k("y"), &[bar.y])?;
            self.finite(&k("z"), &[bar.z])?;
            self.steel(&k("material"), &bar.material)?;
            let r = 0.5 * bar.diameter;
            if bar.y.abs() + r > hw {
                return Err(self.err(
                    &k("y"),
                    bar.y,
                    format!(
                        "the bar is outside the section: expected |y| <= {} (width/2 - diameter/2)",
                        hw - r
                    ),
                ));
            }
            if bar.z - r < 0.0 || bar.z + r > d {
                return Err(self.err(
                    &k("z"),
                    bar.z,
                    format!(
                        "the bar is outside the section: expected {r} <= z <= {}",
                        d - r
                    ),
                ));
            }
            let cover = (hw - bar.y.abs() - r).min(bar.z - r).min(d - bar.z - r);
            if dx > cover {
                return Err(self.err(
                    "numerics.dx",
                    dx,
                    format!("larger than the clear cover {cover} of beam.bars[{i}]: expected dx <= {cover} so that concrete surrounds the bar"),
                ));
            }
            for (j, other) in b.bars[..i].iter().enumerate() {
                let dist = ((bar.y - other.y).powi(2) + (bar.z - other.z).powi(2)).sqrt();
                let clear = dist - r - 0.5 * other.diameter;
                if clear < 0.0 {
                    return Err(self.err(
                        &k("y"),
                        bar.y,
                        format!("beam.bars[{i}] overlaps beam.bars[{j}] (axes {dist} apart)"),
                    ));
                }
                if dx > clear {
                    return Err(self.err(
                        "numerics.dx",
                        dx,
                        format!("larger than the clear spacing {clear} between beam.bars[{j}] and beam.bars[{i}]: expected dx <= {clear}"),
                    ));
                }
            }
        }
        if let Some(s) = &b.stirrups {
            self.positive("beam.stirrups.diameter", s.diameter)?;
            self.positive("beam.stirrups.spacing", s.spacing)?;
            self.positive("beam.stirrups.cover", s.cover)?;
            self.steel("beam.stirrups.material", &s.material)?;
            let inner = 2.0 * (s.cover + s.diameter);
            if inner >= b.width || inner >= b.depth {
                return Err(self.err(
                    "beam.stirrups.cover",
                    s.cover,
                    format!("the links do not fit: 2 (cover + diameter) = {inner} must be less than the width {} and the depth {}", b.width, b.depth),
                ));
            }
            if let Some(e) = s.extent {
                let max = 0.5 * b.length - 0.5 * s.diameter;
                self.positive("beam.stirrups.extent", e)?;
                if e > max {
                    return Err(self.err(
                        "beam.stirrups.extent",
                        e,
                        format!("expected at most length/2 - diameter/2 = {max}"),
                    ));
                }
            }
            if dx > s.cover {
                return Err(self.err(
                    "numerics.dx",
                    dx,
                    format!(
                        "larger than the stirrup cover beam.stirrups.cover = {}: expected dx <= {}",
                        s.cover, s.cover
                    ),
                ));
            }
            if dx > 0.5 * s.spacing {
                return Err(self.err(
                    "numerics.dx",
                    dx,
                    format!("too coarse for the link spacing beam.stirrups.spacing = {}: expected dx <= spacing/2 = {} (concrete between links)", s.spacing, 0.5 * s.spacing),
                ));
            }
            // A main bar must not cut through a link: its distance to the link centreline
            // rectangle is at least the sum of the radii.
            let (yl, zb) = (hw - s.cover - 0.5 * s.diameter, s.cover + 0.5 * s.diameter);
            let zt = d - zb;
            for (i, bar) in b.bars.iter().enumerate() {
                let inside = bar.y.abs() < yl && bar.z > zb && bar.z < zt;
                let gap = if inside {
                    (yl - bar.y.abs()).min(bar.z - zb).min(zt - bar.z)
                } else {
                    let dy = (bar.y.abs() - yl).max(0.0);
                    let dz = (zb - bar.z).max(bar.z - zt).max(0.0);
                    (dy * dy + dz * dz).sqrt()
                };
                let need = 0.5 * (bar.diameter + s.diameter);
                if gap < need - 1e-12 {
                    return Err(self.err(
                        &format!("beam.bars[{i}].z"),
                        bar.z,
                        format!("the bar cuts through the stirrups (axis {gap} from the link centreline, needs {need}); move it or reduce beam.stirrups.cover"),
                    ));
                }
            }
        }
        Ok(())
    }

    fn body(&self, i: usize, b: &Body) -> R {
        let k = |f: &str| format!("bodies[{i}].{f}");
        self.material(&k("material"), &b.material)?;
        match &b.shape {
            Shape::Box { min, max } => {
                self.finite(&k("shape.min"), min)?;
                self.finite(&k("shape.max"), max)?;
                if (0..3).any(|a| max[a] <= min[a]) {
                    return Err(self.err(
                        &k("shape.max"),
                        fmt3(max),
                        format!(
                            "expected every component greater than shape.min = {}",
                            fmt3(min)
                        ),
                    ));
                }
            }
            Shape::Sphere { centre, radius } => {
                self.finite(&k("shape.centre"), centre)?;
                self.positive(&k("shape.radius"), *radius)?;
            }
            Shape::Cylinder {
                centre,
                radius,
                length,
                ..
            } => {
                self.finite(&k("shape.centre"), centre)?;
                self.positive(&k("shape.radius"), *radius)?;
                self.positive(&k("shape.length"), *length)?;
            }
            Shape::Ring {
                centre,
                inner_radius,
                outer_radius,
                thickness,
                ..
            } => {
                self.finite(&k("shape.centre"), centre)?;
                self.non_negative(&k("shape.inner_radius"), *inner_radius)?;
                self.positive(&k("shape.outer_radius"), *outer_radius)?;
                self.positive(&k("shape.thickness"), *thickness)?;
                if inner_radius >= outer_radius {
                    return Err(self.err(
                        &k("shape.inner_radius"),
                        inner_radius,
                        format!("expected less than shape.outer_radius = {outer_radius}"),
                    ));
                }
            }
        }
        if let Some(v) = &b.velocity {
            self.finite(&k("velocity"), v)?;
            if b.velocity_expr.is_some() {
                return Err(self.err(
                    &k("velocity_expr"),
                    "{...}",
                    "give `velocity` or `velocity_expr`, not both",
                ));
            }
        }
        Ok(())
    }

    fn rigid(&self) -> R {
        let s = self.scene;
        let beam = s.beam.as_ref();
        for (i, sup) in s.supports.iter().enumerate() {
            let key = format!("supports[{i}].position");
            self.finite(&key, &sup.position)?;
            self.positive(&format!("supports[{i}].radius"), sup.radius)?;
            if let Some(b) = beam {
                let p = sup.position;
                if sup.shape == SupportShape::Cylinder && p[0].abs() > 0.5 * b.length {
                    return Err(self.err(
                        &key,
                        fmt3(&p),
                        format!(
                            "the support is outside the beam: expected |x| <= length/2 = {}",
                            0.5 * b.length
                        ),
                    ));
                }
                if p[2] > 1e-9 * s.numerics.dx {
                    return Err(self.err(&key, fmt3(&p), "the support's top is above the soffit (z = 0) and would cut into the beam: expected z <= 0"));
                }
            }
        }
        if let Some(imp) = &s.impactor {
            self.positive("impactor.mass", imp.mass)?;
            self.non_negative("impactor.velocity", imp.velocity)?;
            self.positive("impactor.radius", imp.radius)?;
            self.positive("impactor.size[0]", imp.size[0])?;
            self.positive("impactor.size[1]", imp.size[1])?;
            match (&imp.position, beam) {
                (None, None) => {
                    return Err(self.err("impactor.position", "(missing)", "required when the scene has no [beam] (with a beam it defaults to the top face at mid-span)"));
                }
                (Some(p), _) => self.finite("impactor.position", p)?,
                _ => {}
            }
            if let (Some(p), Some(b)) = (&imp.position, beam) {
                use super::ImpactorShape::*;
                let (hx, hy) = match imp.shape {
                    Flat => (0.5 * imp.size[0], 0.5 * imp.size[1]),
                    Cylinder => (imp.radius, 0.5 * imp.size[1]),
                    Sphere => (imp.radius, imp.radius),
                };
                let over_plan =
                    (p[0].abs() - hx) < 0.5 * b.length && (p[1].abs() - hy) < 0.5 * b.width;
                if over_plan && p[2] < b.depth - 1e-9 * s.numerics.dx {
                    return Err(self.err(
                        "impactor.position",
                        fmt3(p),
                        format!("the impactor overlaps the beam: its lowest point must be at z >= depth = {}", b.depth),
                    ));
                }
            }
        }
        if s.clamps.len() >= u16::MAX as usize {
            return Err(self.err(
                "clamps",
                s.clamps.len(),
                format!("at most {} clamps", u16::MAX - 1),
            ));
        }
        for (i, c) in s.clamps.iter().enumerate() {
            self.finite(&format!("clamps[{i}].min"), &c.min)?;
            self.finite(&format!("clamps[{i}].max"), &c.max)?;
            self.finite(&format!("clamps[{i}].velocity"), &c.velocity)?;
            if (0..3).any(|a| c.max[a] <= c.min[a]) {
                return Err(self.err(
                    &format!("clamps[{i}].max"),
                    fmt3(&c.max),
                    format!(
                        "expected every component greater than min = {}",
                        fmt3(&c.min)
                    ),
                ));
            }
        }
        for (i, p) in s.symmetry_planes.iter().enumerate() {
            self.finite(&format!("symmetry_planes[{i}].at"), &[p.at])?;
        }
        Ok(())
    }

    /// Rough particle count from the bounding boxes, checked before anything is allocated.
    fn size(&self) -> R {
        let dx = self.scene.numerics.dx;
        let cells = |l: f64| (l / dx).round().max(1.0);
        let mut n = 0.0;
        if let Some(b) = &self.scene.beam {
            n += cells(b.length) * cells(b.width) * cells(b.depth);
        }
        for b in &self.scene.bodies {
            let (lo, hi) = b.shape.bounds();
            n += (0..3).map(|a| cells(hi[a] - lo[a])).product::<f64>();
        }
        if n > MAX_PARTICLES {
            return Err(self.err("numerics.dx", dx, format!("would make about {n:.3e} particles; the limit is {MAX_PARTICLES:.0e}: use a larger dx or a symmetry model")));
        }
        Ok(())
    }
}

/// A scene that prep turns into particles needs something to fill. (The solver and the tests
/// also handle scenes whose particles were built another way, so this is prep's check.)
pub fn require_geometry(scene: &Scene, label: &str) -> Result<(), SceneError> {
    if scene.beam.is_none() && scene.bodies.is_empty() {
        return Err(SceneError::new(
            label,
            "beam",
            "(missing)",
            "a scene needs a [beam] or at least one [[bodies]]",
        ));
    }
    Ok(())
}

/// Checks a parsed scene; `label` names the file in errors.
pub fn validate(scene: &Scene, label: &str) -> Result<(), SceneError> {
    let c = Checker { label, scene };
    c.numerics()?;
    c.output()?;
    c.model()?;
    c.materials()?;
    if let Some(b) = &scene.beam {
        c.beam(b)?;
    }
    for (i, b) in scene.bodies.iter().enumerate() {
        c.body(i, b)?;
    }
    c.rigid()?;
    c.size()
}

#[cfg(test)]
mod tests {
    use super::tidy;

    #[test]
    fn long_floats_in_messages_are_shortened() {
        assert_eq!(
            tidy("expected |y| <= 0.06849999999999999 (w/2)"),
            "expected |y| <= 0.0685 (w/2)"
        );
        assert_eq!(tidy("axis 0.0020000000000000018 from"), "axis 0.002 from");
        assert_eq!(
            tidy("beam.bars[2] at 0.035 and 2.5e-3, x1 1e10"),
            "beam.bars[2] at 0.035 and 2.5e-3, x1 1e10"
        );
    }
}
