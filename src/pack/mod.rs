//! Packing generation: particle size distributions ([`psd`]), random insertion ([`insert`]),
//! growth with relaxation in the engine ([`grow`]) and the output files ([`write`](mod@write)).

pub mod grow;
pub mod insert;
pub mod psd;
pub mod write;

pub use grow::{build_packing, PackSpec, PackSummary, Packing};
