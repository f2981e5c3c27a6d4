//! `rcsph-post`: turns a run directory written by `rcsph-solve` into what engineers look at.
//!
//! - [`rundir`] opens and checks a run directory, [`history`] reads `history.csv` by column name;
//! - [`vtk`] converts frames to VTU files and the `series.pvd` collection (ParaView, pyvista);
//! - [`cracks`] classifies particles by largest principal strain against crack levels (counts,
//!   CSV, VTU) and [`crackmap`] draws the side view;
//! - [`plots`] draws the history plots, [`compare`] overlays several runs, [`pareto`] draws a
//!   study's wall time against error with its Pareto front;
//! - [`sections`] sums the stresses across cross-sections into axial force and moment;
//! - [`bars`] measures the spacings of the main bars' particles (gaps, pairing);
//! - [`pipeline`] runs it all for one run directory, [`cli`] is the command line;
//! - [`font`] bundles the font the pictures use, [`error`] the two kinds of failure.

pub mod bars;
pub mod cli;
pub mod compare;
pub mod crackmap;
pub mod cracks;
pub mod error;
pub mod font;
pub mod history;
pub mod pareto;
pub mod pipeline;
pub mod plots;
pub mod rundir;
pub mod sections;
pub mod vtk;

pub use error::PostError;
