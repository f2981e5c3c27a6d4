//! What a run writes into its run directory (layout in `rcsph_exchange::frame::rundir`):
//! history rows, state frames, checkpoints, the summary, and progress on the terminal.

pub mod checkpoint;
pub mod frames;
pub mod history;
pub mod progress;
pub mod summary;
