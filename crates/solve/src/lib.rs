//! rcsph-solve: explicit updated-Lagrangian SPH for reinforced-concrete beams under impact.
//!
//! The modules mirror the physics (METHOD.md sections 1-3, 6-8): [`kernel`] (cubic B-spline),
//! [`neighbours`] (cell list), [`state`] (particle arrays), [`equations`] (one function per pair
//! term), [`passes`] (the two neighbour loops that apply them), [`materials`] (constitutive models
//! behind one trait), [`contact`] (impactor and supports), [`boundaries`] (clamps, symmetry
//! ghosts), [`integrator`] (leapfrog and time step), [`energy`] (the balance), [`erosion`],
//! [`io`] (what a run writes) and [`run`] (the driver).

// Loops over the three components index several arrays at once; ranges read clearest there.
#![allow(clippy::needless_range_loop)]

pub mod boundaries;
pub mod contact;
pub mod energy;
pub mod equations;
pub mod erosion;
pub mod integrator;
pub mod io;
pub mod kernel;
pub mod material_point;
pub mod materials;
pub mod neighbours;
pub mod passes;
pub mod run;
pub mod signals;
pub mod state;
