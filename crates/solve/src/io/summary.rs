//! `summary.json`: what a run did and how fast, written at its end.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub particles: usize,
    /// The last step's number, counted from t = 0 (a restarted run goes on counting).
    pub steps: u64,
    /// Steps this invocation took: `steps` less the restart checkpoint's step; the wall time
    /// and the rates below are this invocation's.
    #[serde(default)]
    pub steps_this_run: u64,
    pub end_time_s: f64,
    pub wall_s: f64,
    pub threads: usize,
    pub particle_steps_per_s: f64,
    /// Ordered neighbour pairs (inside the support) per second, counted once in each of the
    /// two neighbour passes.
    pub pair_interactions_per_s: f64,
    /// Mean neighbours per particle over the run.
    pub mean_neighbours: f64,
    /// The neighbour passes' code that ran (`passes::Code::ran`, bit-identical results):
    /// `scalar`, `avx2` or `avx512vl`, or `avx2 rates, scalar forces` (`avx512vl rates, ...`)
    /// with the bars' line strain.
    #[serde(default)]
    pub pass_code: String,
    /// How many times this invocation selected the passes' pairs from the Verlet lists
    /// (`passes::Pairs`: when the lists were rebuilt, or a particle moved half the pairs' margin).
    #[serde(default)]
    pub pair_selections: u64,
    pub peak_midspan_disp_m: f64,
    pub peak_midspan_time_s: f64,
    pub peak_impact_force_n: f64,
    pub peak_impact_force_time_s: f64,
    pub final_energy_error: f64,
    /// Work done on the particles by their stresses over the run, `sum V sigma : D dt`, J
    /// (`internal + material dissipation + artificial-stress work` of the balance). The balance
    /// closes whatever the materials do, so this and the next are where a material that makes
    /// energy shows: the second law wants both `>= 0`.
    pub stress_work_j: f64,
    /// Plastic and damage dissipation returned by the materials, J.
    pub material_dissipation_j: f64,
    /// Work done on the particles by the artificial stress's forces over the run, J (the last
    /// `artificial_stress_j` of the history); 0 with the artificial stress off.
    #[serde(default)]
    pub artificial_stress_work_j: f64,
    /// This invocation's vertical momentum balance: the z momentum of the particles and the
    /// impactor less its value after the first half kick, the support impulse and the weight's
    /// impulse since (N s). Round-off when every force has its reaction; absent with clamps and
    /// with a symmetry plane or plane strain across z.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub momentum_residual_z_n_s: Option<f64>,
    /// What the run found suspicious but did not stop for (also printed on stderr).
    pub warnings: Vec<String>,
}

/// Warnings of a finished run: a negative material dissipation or stress work means the
/// material models returned energy that nothing put in (docs/validation.md, "The material
/// creates energy"). Allowed slack: 1e-3 of the input energy.
pub fn second_law_warnings(stress_work: f64, dissipation: f64, input: f64) -> Vec<String> {
    let slack = 1e-3 * input.abs();
    let mut w = Vec::new();
    if dissipation < -slack {
        w.push(format!(
            "the materials' dissipation is negative ({dissipation:.4e} J against an input of \
             {input:.4e} J): a material model returned energy it did not receive \
             (docs/validation.md, \"The material creates energy\")"
        ));
    }
    if stress_work < -slack {
        w.push(format!(
            "the stresses did negative work over the run ({stress_work:.4e} J against an input \
             of {input:.4e} J): the materials gave back more than they were given"
        ));
    }
    w
}

/// The share of the input energy beyond which the artificial stress's work is worth a warning.
/// It is a numerical device against the tensile instability (METHOD.md section 2): work of a
/// few percent of the input is energy of the size that moves a peak by a few percent, and the
/// energy balance cannot show it (it books the work as stored energy). 5 %: the 25 mm K2000
/// variants put 6-7 % in, the 12.5 mm half model 21 % (docs/validation.md, "The model variants
/// at coarse resolution"); how much of it moves the peak has not been separated.
pub const ARTIFICIAL_STRESS_WORK_SHARE: f64 = 0.05;

/// A warning when the artificial stress did more than `ARTIFICIAL_STRESS_WORK_SHARE` of the
/// input energy in work, of either sign, on the particles.
pub fn artificial_stress_warnings(work: f64, input: f64) -> Vec<String> {
    if work.abs() <= ARTIFICIAL_STRESS_WORK_SHARE * input.abs() {
        return Vec::new();
    }
    vec![format!(
        "the artificial stress (with the bars' hourglass springs where model.bar_hourglass is \
         on) did {work:.4e} J of work on the particles, {:.1} % of the input energy \
         ({input:.4e} J; warned beyond {:.0} %): that energy came from (or went to) a \
         numerical term, not the load or the materials, and energy_error does not show it \
         (history.csv's artificial_stress_j; docs/model.md 9.13 and 24)",
        100.0 * work / input,
        100.0 * ARTIFICIAL_STRESS_WORK_SHARE
    )]
}

/// The share of the balance's scale (the momenta and impulses' magnitudes) beyond which the z
/// momentum residual is more than round-off. A force without its reaction is of the order of
/// the forces: the bars' hourglass springs grouped by tag left 0.58 N s by 4 ms in a small beam
/// with links (its impactor's momentum changed by 33 N s) and 634 N s by 40 ms in the 16.7 mm
/// K2000 (docs/model.md 24); round-off over 1e5 steps is below 1e-12 of the scale.
pub const MOMENTUM_RESIDUAL_SHARE: f64 = 1e-9;

/// A warning when the z momentum balance does not close to round-off.
pub fn momentum_warnings(residual: Option<(f64, f64)>) -> Vec<String> {
    match residual {
        Some((r, scale)) if r.abs() > MOMENTUM_RESIDUAL_SHARE * scale => vec![format!(
            "the vertical momentum of the particles and the impactor changed by {r:.4e} N s more \
             than the support and gravity impulses (of a balance of {scale:.4e} N s; warned \
             beyond {MOMENTUM_RESIDUAL_SHARE:e} of it): some force acts without its reaction, \
             and energy_error may not show it (summary.json's momentum_residual_z_n_s)"
        )],
        _ => Vec::new(),
    }
}

impl Summary {
    pub fn write(&self, path: &std::path::Path) -> std::io::Result<()> {
        let text = serde_json::to_string_pretty(self).expect("summary serializes");
        rcsph_exchange::codec::write_atomic(path, text.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warns_of_a_momentum_residual_beyond_round_off() {
        assert!(momentum_warnings(None).is_empty());
        assert!(momentum_warnings(Some((4.8e-13, 153.5))).is_empty());
        let w = momentum_warnings(Some((-0.577, 153.5)));
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("-5.7700e-1 N s"), "{w:?}");
        assert_eq!(momentum_warnings(Some((2e-7, 153.5))).len(), 1);
    }

    #[test]
    fn warns_of_artificial_stress_work_beyond_five_percent_of_either_sign() {
        assert!(artificial_stress_warnings(0.0, 1452.0).is_empty());
        assert!(artificial_stress_warnings(72.6, 1452.0).is_empty());
        assert!(artificial_stress_warnings(-72.6, 1452.0).is_empty());
        let w = artificial_stress_warnings(329.0, 1568.0);
        assert_eq!(w.len(), 1);
        assert!(
            w[0].contains("3.2900e2 J") && w[0].contains("21.0 %"),
            "{w:?}"
        );
        assert_eq!(artificial_stress_warnings(-80.0, 1452.0).len(), 1);
        // No input energy (a free vibration from a prescribed field has some; a scene with none
        // has no work either): any work at all is beyond the share.
        assert_eq!(artificial_stress_warnings(1e-9, 0.0).len(), 1);
    }

    #[test]
    fn warns_only_beyond_the_slack() {
        assert!(second_law_warnings(1000.0, 300.0, 1452.0).is_empty());
        assert!(second_law_warnings(1000.0, -1.0, 1452.0).is_empty());
        let w = second_law_warnings(-426.0, -1015.0, 1452.0);
        assert_eq!(w.len(), 2);
        assert!(
            w[0].contains("-1.0150e3 J") && w[1].contains("-4.2600e2 J"),
            "{w:?}"
        );
    }
}
