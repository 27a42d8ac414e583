//! The MC-DEM contact law: pure, allocation-free functions (docs/model.md).
//!
//! * [`params`]: materials, pair coefficients, options and their validation;
//! * [`table`]: the one table of the parameters: name, unit, range, default, meaning;
//! * [`pair`]: pair constants E*, G*, ν_eq, β_e and per-contact R*, m*, k1, k2, kc, δ*_max;
//! * [`normal`]: the hysteretic adhesive elastic–plastic law;
//! * [`hooke`]: LIGGGHTS' linear `model hooke` (k from the characteristic velocity);
//! * [`multicontact`]: the β·ν·A·P term;
//! * [`damping`], [`tangential`], [`rolling`]: the LIGGGHTS-compatible dissipative parts;
//! * [`stress`]: the per-contact contribution to the particle stress trace;
//! * [`gain`]: the particle's multi-contact feedback gain and the verdict on it;
//! * [`timestep`]: a contact's stiffness for the time step and the verdict on the ratio C;
//! * [`sweep`]: the lagged or consistent (in-step, Jacobi sweeps) evaluation of the traces;
//! * [`contact`]: one full contact evaluation in the order of docs/model.md §10;
//! * [`lanes`]: the same evaluation for eight contacts at once (vector instructions).

pub mod cohesion;
pub mod contact;
pub mod damping;
pub mod gain;
pub mod hooke;
pub mod lanes;
pub mod multicontact;
pub mod normal;
pub mod pair;
pub mod params;
pub mod rolling;
pub mod stability;
pub mod stress;
pub mod sweep;
pub mod table;
pub mod tangential;
pub mod timestep;

pub use contact::{
    ContactHistory, ContactInput, ContactOutput, LawError, NormalInput, NormalOutput, HISTORY_LEN,
};
pub use normal::Branch;
pub use pair::{ContactConstants, PairKind, PairLaw, RadiusConstants};
pub use params::{
    AreaMode, CdtForce, CombineMode, Exponent, K2Mode, Material, Options, PairCoefficients,
    ParamError, PressureMode, ResetMode, Rolling, Tangential, VolumeMode, WallMode,
};
pub use sweep::{EvalMode, Evaluation, TraceLink};
