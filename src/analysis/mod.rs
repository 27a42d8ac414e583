//! Curves and their comparison: reading the CSVs of mcdem and the files LIGGGHTS writes, and the
//! metrics of the cross-engine harness (R² as the paper's Eq. 15, RMSE, largest differences).

pub mod compaction;
pub mod compare;
pub mod curve;
pub mod screen;
pub mod validate;
