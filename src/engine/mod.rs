//! `mcdem run`'s DEM stepper: a programmatic engine that knows nothing of decks.
//!
//! Build a [`Simulation`] from a [`Domain`], a [`LawTable`] and a time step, add particles
//! ([`ParticleSpec`]), walls ([`PlaneWall`], [`TriMesh`]) and fixes (`nve/sphere`,
//! `move linear`, `move rotate`, `move/mesh linear`, `wall/reflect` ([`WallReflect`]),
//! [`Gravity`]), then [`Simulation::setup`] and [`Simulation::step`] (or [`Simulation::run`]),
//! and query forces, wall forces, stress traces, gains and time-step estimates.
//!
//! # Step order (LIGGGHTS `Verlet`, so that both engines give the same force series)
//!
//! [`Simulation::setup`] (LIGGGHTS does one at every `run`): wrap positions into the periodic
//! box, rebuild the neighbour and wall lists, evaluate all forces *without advancing any
//! history*. Then each [`Simulation::step`]:
//! 1. step += 1; initial integration by every fix in creation order: `nve/sphere`
//!    (v += ½dt·f/m, x += dt·v, ω += ½dt·τ/(0.4·m·R²)), `move linear` (prescribed components
//!    x = x₀ + V·(step − step₀)·dt, v = V; the others like `nve`), `move rotate` (x, v and ω
//!    of a rigid rotation about an axis), `move/mesh linear` (nodes += v·dt);
//! 2. post-integration: `wall/reflect` in creation order (centres beyond a face mirrored back,
//!    that velocity component flipped; [`Simulation::begin_step`] / [`Simulation::finish_step`]
//!    let a caller move the faces in between, as LAMMPS evaluates a variable face there);
//! 3. NaN and fixed-boundary checks; neighbour check (rebuild if any particle or mesh moved
//!    more than skin/2 since the last build);
//! 4. forces: clear (gravity m·g fused in), particle pairs, then plane walls, then meshes
//!    (LIGGGHTS computes walls in `post_force`, after the pair);
//! 5. final integration (`nve/sphere` half-kick of v and ω; `move linear` free components).
//!
//! # Conventions
//!
//! * Pairs (i, j) have i < j in index (insertion) order; e_n = (x_i − x_j)/r with the minimum
//!   image, δ = R_i + R_j − r; the law's force is the force on i, j gets its negative.
//! * Walls: e_n from the wall to the particle centre, δ = R − distance; the wall's velocity
//!   enters the relative velocity; the force on a wall is minus the sum of its contact forces.
//! * A contact exists while δ > 0; its history (δ_max, ξ) is reset when it separates (as the
//!   LIGGGHTS plugin does with `contact_distance_factor` > 1) and survives neighbour rebuilds.
//! * Meshes: one contact per sphere and flat region ([`mesh`] module docs), a seam between
//!   regions counted once (`seams`).
//! * Stress trace: lagged, T = 0 in the first evaluation ([`stress`] module docs); or, with
//!   `mc_eval consistent` laws, solved within each force evaluation ([`consistent`]).
//! * SI units throughout; atom and wall types are 1-based as in LIGGGHTS; groups are bitmasks
//!   with [`GROUP_ALL`] = 1.
//!
//! # Speed without changing results
//!
//! The kernel instance is chosen once per run for what the scene uses ([`KernelConfig`]), and
//! when every particle law is the paper's law with the default options the pair loop evaluates
//! eight contacts at a time ([`Lanes`]; `crate::law::lanes`), adding their forces in the scalar
//! loop's order: results are the same bit for bit ([`Simulation::set_lanes`] to choose).
//! Threads ([`Simulation::set_threads`]) change the order of the sums, hence agree to round-off.

// `!(x > 0.0)` is meant: it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![warn(missing_docs)]

pub mod consistent;
pub mod domain;
pub mod error;
pub mod fixes;
mod kernel;
pub mod laws;
pub mod mesh;
mod mesh_contact;
pub mod neighbor;
pub mod order;
pub mod particles;
mod seams;
pub mod simulation;
pub mod stress;
mod team;
pub mod timestep;
pub mod walls;

pub use consistent::SweepStats;
pub use domain::{Domain, Periodicity};
pub use error::{EngineError, Partner};
pub use fixes::{
    Fix, FixHandle, Gravity, MoveLinear, MoveRotate, ReflectFace, WallReflect, SPHERE_INERTIA,
};
pub use laws::LawTable;
pub use mesh::TriMesh;
pub use neighbor::NeighborSettings;
pub use particles::{sphere_mass, ParticleSpec, Particles, GROUP_ALL};
pub use seams::SeamRule;
pub use simulation::{
    KernelConfig, LaneChoice, Lanes, PairContact, PassProfile, Simulation, SortSettings,
    THREADS_MIN_PARTICLES,
};
pub use stress::{GainStats, StressExtras, GAIN_LIMIT};
pub use timestep::{rayleigh_timestep, AdaptiveTimestep, ContactStability, TimestepReport};
pub use walls::{CylinderWall, MeshHandle, PlaneHandle, PlaneWall};
