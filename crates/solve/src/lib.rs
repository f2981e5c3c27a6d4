//! rcsph-solve: explicit updated-Lagrangian SPH for reinforced-concrete beams under impact.
//!
//! The folders mirror the physics: `materials` (constitutive models behind one trait).

pub mod material_point;
pub mod materials;
