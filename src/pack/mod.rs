//! Packing generation: particle size distributions (`psd`); insertion and growth to a target
//! solid fraction build on the engine.

pub mod psd;
