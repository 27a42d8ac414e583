//! The scene and its stepper: [`Simulation`] owns the particles, the box, the laws, the walls
//! and the fixes, and advances them in LIGGGHTS' order (module docs of [`super`]).
//!
//! This file holds the types and the building of the scene; `stepping` the set-up and the steps,
//! `queries` what the scene tells, `pass` the force evaluation (kernel instances, threads),
//! `shares` the integration on the team's threads.

use std::fmt;

use nalgebra::Vector3;

use crate::law::{ContactHistory, Evaluation};

use super::consistent::Sweeper;

use super::domain::Domain;
use super::error::EngineError;
use super::fixes::{Fix, FixHandle, Gravity, MoveLinear, MoveRotate, ReflectFace, WallReflect};
use super::laws::LawTable;
use super::mesh::TriMesh;
use super::neighbor::{NeighborList, NeighborSettings};
use super::particles::{ParticleSpec, Particles};
use super::seams::SeamRule;
use super::stress::StressTrace;
use super::team::Team;
use super::walls::{CylinderWall, MeshHandle, MeshState, PlaneHandle, PlaneState, PlaneWall};

mod cohesion;
mod pass;
mod queries;
mod shares;
mod sort;
mod stepping;

pub use sort::SortSettings;

use pass::select_pass;

/// Which parts of the force kernel a scene needs; chosen once per run (at [`Simulation::setup`])
/// and compiled as a separate kernel instance for each combination.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct KernelConfig {
    /// Stress-trace work: read T_i, accumulate S_i and the gain (some β > 0, or stress tracking on).
    pub multicontact: bool,
    /// Per-contact history storage (hysteretic normal law or `tangential history`).
    pub history: bool,
    /// Torques (any tangential force or rolling friction).
    pub torques: bool,
    /// Gravity (fused into the force clear).
    pub gravity: bool,
    /// How the pair loop evaluates its contacts ([`crate::law::lanes::LANES`] at a time when every pair law allows it).
    pub lanes: Lanes,
}

/// How the pair loop evaluates particle–particle contacts: one at a time with the scalar law,
/// or eight at a time with [`crate::law::lanes`] (same results bit for bit), in portable code or
/// compiled for AVX2 (chosen at run time when the processor has it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Lanes {
    /// One contact at a time.
    #[default]
    Off,
    /// Eight at a time, portable code (SSE2 on x86-64: four registers per lane group).
    Portable,
    /// Eight at a time in AVX2 registers (two per lane group).
    Avx2,
}

/// Which [`Lanes`] a run may use: the fastest the scene and the processor allow (`Auto`), or
/// one forced (`Off`, `Portable`; `Avx2` falls back to `Portable` without AVX2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LaneChoice {
    /// AVX2 lanes when the processor has AVX2, else portable lanes (when the laws allow lanes).
    #[default]
    Auto,
    /// Always one contact at a time.
    Off,
    /// Portable lanes even with AVX2.
    Portable,
    /// AVX2 lanes (portable ones without AVX2).
    Avx2,
}

impl fmt::Display for Lanes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Lanes::Off => "one contact at a time",
            Lanes::Portable => "8 contacts at a time",
            Lanes::Avx2 => "8 contacts at a time (AVX2)",
        })
    }
}

/// Whether the processor running this has AVX2.
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

impl fmt::Display for KernelConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let on = |b: bool| if b { "on" } else { "off" };
        write!(
            f,
            "kernel: multicontact {}, contact history {}, torques {}, gravity {}, pairs {}",
            on(self.multicontact),
            on(self.history),
            on(self.torques),
            on(self.gravity),
            self.lanes
        )
    }
}

/// Where the force evaluations' time went, summed over the evaluations so far (wall-clock
/// timers, a few per evaluation): for finding the serial share of a threaded run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassProfile {
    /// Whole force evaluations (pairs, walls, stress trace, and the clear of the forces).
    pub passes: std::time::Duration,
    /// The pair loop, on every thread of the team (the calling thread's wait for the others
    /// included; the reduction not); with a team, the mesh contacts too (they run in the
    /// same round).
    pub pairs: std::time::Duration,
    /// The calling thread waiting for the other threads after its own share (in the pair loop,
    /// and in the reduction).
    pub waited: std::time::Duration,
    /// Adding the other threads' sums to the main arrays (zero on one thread).
    pub reduction: std::time::Duration,
    /// Plane walls, and mesh walls without a team (on the calling thread).
    pub walls: std::time::Duration,
}

/// One touching particle pair, for diagnostics and output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairContact {
    /// Id of the lower-index particle i.
    pub id_i: u64,
    /// Id of the partner j.
    pub id_j: u64,
    /// Overlap δ, m.
    pub overlap: f64,
    /// Unit normal from j to i.
    pub normal: Vector3<f64>,
    /// Stored history (δ_max, ξ) after the last evaluation.
    pub history: ContactHistory,
}

type PassFn = fn(&mut Simulation, bool) -> Result<(), EngineError>;

/// Fewer particles than this and a second thread does not pay on a two-core machine
/// (bench/README.md "Threads": 0.87–0.94× below 800 spheres, 1.38× at 1463); `mcdem run
/// --threads auto` takes one thread below it.
pub const THREADS_MIN_PARTICLES: usize = 1000;

/// One thread's private accumulators.
#[derive(Clone, Debug, Default)]
struct ThreadBuffer {
    force: Vec<Vector3<f64>>,
    torque: Vec<Vector3<f64>>,
    stress: Vec<f64>,
    gain: Vec<f64>,
    /// The extra sums of the law variants (`EXTRA` per particle; empty with the defaults).
    extra: Vec<f64>,
    /// Per mesh, the force per triangle of the thread's mesh contacts.
    faces: Vec<Vec<Vector3<f64>>>,
}

/// A DEM scene and its stepper.
///
/// Build it with [`Simulation::new`], add particles, walls, meshes and fixes, call
/// [`Simulation::setup`] (LIGGGHTS does a set-up at every `run`), then [`Simulation::step`].
/// [`Simulation::run`] does both.
pub struct Simulation {
    /// The particles. Velocities and ω may be changed freely between steps; after changing
    /// positions, radii, masses, types or groups call [`Simulation::setup`] (the neighbour and
    /// wall lists and the cached per-contact constants are rebuilt there). Insert particles with
    /// [`Simulation::add_particle`].
    pub particles: Particles,
    domain: Domain,
    laws: LawTable,
    dt: f64,
    step: u64,
    /// Simulated time at step `time_step` (LAMMPS `atime`): the time is
    /// `time + (step − time_step)·dt`, rebased whenever dt or the step counter changes, so with a
    /// constant dt it is one product, as LAMMPS/LIGGGHTS print it, not a sum of rounded steps.
    time: f64,
    /// The step of `time` (LAMMPS `atimestep`).
    time_step: u64,
    neighbor: NeighborList,
    planes: Vec<PlaneState>,
    meshes: Vec<MeshState>,
    fixes: Vec<Option<Fix>>,
    gravity: Option<Gravity>,
    stress: StressTrace,
    track_stress: bool,
    track_virial: bool,
    virial: [f64; 6],
    contacts: u64,
    threads: usize,
    lane_choice: LaneChoice,
    seam_rule: SeamRule,
    team: Option<Team>,
    buffers: Vec<ThreadBuffer>,
    /// The particle shares of the team's members: the last force evaluation's row split
    /// (`pass::part_bounds`), so that a thread integrates the particles whose rows it evaluates.
    shares: Vec<usize>,
    config: KernelConfig,
    pass: PassFn,
    prepared: bool,
    prepared_len: usize,
    /// Between [`Simulation::begin_step`] and [`Simulation::finish_step`].
    mid_step: bool,
    /// The laws' evaluation of the multi-contact term in time (set by [`Simulation::setup`]).
    evaluation: Evaluation,
    sweeper: Sweeper,
    /// `atom_modify sort` ([`Simulation::set_sort`]).
    sort: SortSettings,
    /// The first step on which the next re-sort is due.
    next_sort: u64,
    /// Re-sorts so far.
    sorts: u64,
    /// The composed order of the re-sorts since the caller last took it.
    reorder: Option<Vec<usize>>,
    /// Timers of the force evaluations ([`Simulation::pass_profile`]).
    profile: PassProfile,
    /// `cohesion sjkr`: the energy density of each type pair, J/m³ (simulation/cohesion.rs).
    cohesion: Option<Vec<f64>>,
    /// The groups of the `nve/sphere` fixes whose second half the force evaluation may do in
    /// its last team round (set by `finish_step` for its evaluation, else empty).
    fused_nve: Vec<u32>,
    /// Whether the last force evaluation did that second half.
    fused_done: bool,
    /// The neighbour check done by the first half of `nve/sphere` on the team this step.
    moved: Option<shares::Moved>,
}

impl Simulation {
    /// An empty scene in `domain` with contact laws `laws` and time step `dt` (s).
    pub fn new(
        domain: Domain,
        laws: LawTable,
        dt: f64,
        neighbor: NeighborSettings,
    ) -> Result<Simulation, EngineError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(EngineError::Config(format!(
                "the time step must be positive (got {dt} s)"
            )));
        }
        if !(neighbor.skin >= 0.0 && neighbor.skin.is_finite()) {
            return Err(EngineError::Config(format!(
                "the neighbour skin must be ≥ 0 (got {} m)",
                neighbor.skin
            )));
        }
        Ok(Simulation {
            particles: Particles::default(),
            domain,
            laws,
            dt,
            step: 0,
            time: 0.0,
            time_step: 0,
            neighbor: NeighborList::new(neighbor.skin),
            planes: Vec::new(),
            meshes: Vec::new(),
            fixes: Vec::new(),
            gravity: None,
            stress: StressTrace::default(),
            track_stress: false,
            track_virial: false,
            virial: [0.0; 6],
            contacts: 0,
            threads: 1,
            lane_choice: LaneChoice::Auto,
            seam_rule: SeamRule::Once,
            team: None,
            buffers: Vec::new(),
            shares: Vec::new(),
            config: KernelConfig::default(),
            pass: select_pass(KernelConfig::default()),
            prepared: false,
            prepared_len: 0,
            mid_step: false,
            evaluation: Evaluation::DEFAULT,
            sweeper: Sweeper::default(),
            sort: SortSettings::default(),
            next_sort: u64::MAX,
            sorts: 0,
            reorder: None,
            profile: PassProfile::default(),
            cohesion: None,
            fused_nve: Vec::new(),
            fused_done: false,
            moved: None,
        })
    }

    // ---------------------------------------------------------------- building the scene

    /// Insert a particle; returns its index.
    pub fn add_particle(&mut self, spec: &ParticleSpec) -> Result<usize, EngineError> {
        self.prepared = false;
        self.particles.push(spec)
    }

    /// Add a primitive plane wall.
    pub fn add_plane(&mut self, wall: PlaneWall) -> Result<PlaneHandle, EngineError> {
        if wall.axis > 2 || !wall.position.is_finite() {
            return Err(EngineError::Config(format!(
                "plane wall: axis must be 0, 1 or 2 and the position finite (got {}, {})",
                wall.axis, wall.position
            )));
        }
        self.prepared = false;
        self.planes.push(PlaneState::new(wall));
        Ok(PlaneHandle(self.planes.len() - 1))
    }

    /// Add a primitive cylinder wall; its handle is a [`PlaneHandle`] (force and contact
    /// queries as for planes).
    pub fn add_cylinder(&mut self, wall: CylinderWall) -> Result<PlaneHandle, EngineError> {
        if wall.axis > 2
            || !(wall.radius > 0.0 && wall.radius.is_finite())
            || !wall.center.iter().all(|c| c.is_finite())
        {
            return Err(EngineError::Config(format!(
                "cylinder wall: axis must be 0, 1 or 2, the radius positive and the centre finite (got {}, {}, {:?})",
                wall.axis, wall.radius, wall.center
            )));
        }
        self.prepared = false;
        self.planes.push(PlaneState::new_cylinder(wall));
        Ok(PlaneHandle(self.planes.len() - 1))
    }

    /// Add a mesh wall of wall type `wall_type` seen by the particles of `group`.
    pub fn add_mesh(
        &mut self,
        mesh: &TriMesh,
        wall_type: u32,
        group: u32,
    ) -> Result<MeshHandle, EngineError> {
        let mut state = MeshState::new(mesh, wall_type, group)?;
        if let Some(seams) = &mut state.seams {
            seams.set_rule(self.seam_rule);
        }
        self.prepared = false;
        self.meshes.push(state);
        Ok(MeshHandle(self.meshes.len() - 1))
    }

    /// Make mesh wall `h` one-sided (`one_sided on`): its triangles must all face one direction
    /// (a flat plate; the front is the side the corners run counter-clockwise from). A contact
    /// whose centre lies behind the plane is then mirrored to the front, overlap 2R − δ, so the
    /// force keeps pushing the sphere back (up to δ = 2R, the law's wall range) instead of
    /// pulling it through (docs/compaction.md "One-sided plates").
    pub fn set_mesh_one_sided(&mut self, h: MeshHandle, on: bool) -> Result<(), EngineError> {
        let mesh = self
            .meshes
            .get_mut(h.0)
            .ok_or_else(|| EngineError::Config(format!("no mesh wall {}", h.0)))?;
        if on && mesh.front_normal().is_none() {
            return Err(EngineError::Mesh(
                "one_sided on needs a flat mesh whose triangles all face one direction (a plate); this mesh's triangles face several".into(),
            ));
        }
        mesh.one_sided = on;
        Ok(())
    }

    /// Give a mesh a surface velocity (`fix mesh/surface surface_vel`): its contacts see the
    /// wall moving at `velocity` while the triangles stay in place (a conveyor belt).
    pub fn set_mesh_surface_velocity(
        &mut self,
        h: MeshHandle,
        velocity: Vector3<f64>,
    ) -> Result<(), EngineError> {
        let m = self
            .meshes
            .get_mut(h.0)
            .ok_or_else(|| EngineError::Config(format!("no mesh {}", h.0)))?;
        m.surface_velocity = velocity;
        self.prepared = false;
        Ok(())
    }

    fn push_fix(&mut self, fix: Fix) -> FixHandle {
        self.prepared = false;
        self.fixes.push(Some(fix));
        FixHandle(self.fixes.len() - 1)
    }

    /// `fix nve/sphere` on the particles of `group`.
    pub fn add_nve_sphere(&mut self, group: u32) -> FixHandle {
        self.push_fix(Fix::NveSphere { group })
    }

    /// `fix move linear` on `group`; `None` components are integrated (LIGGGHTS `NULL`).
    /// Positions are taken now, at the current step.
    pub fn add_move_linear(&mut self, group: u32, velocity: [Option<f64>; 3]) -> FixHandle {
        let m = MoveLinear {
            group,
            velocity,
            origin_step: self.step,
            original: self.particles.position.clone(),
        };
        self.push_fix(Fix::MoveLinear(m))
    }

    /// `fix move rotate` on `group`: rotation about the axis through `point` along `axis`
    /// (any length > 0) with period `period` (s); positions are taken now.
    pub fn add_move_rotate(
        &mut self,
        group: u32,
        point: Vector3<f64>,
        axis: Vector3<f64>,
        period: f64,
    ) -> Result<FixHandle, EngineError> {
        let len = (axis.x * axis.x + axis.y * axis.y + axis.z * axis.z).sqrt();
        if !(len > 0.0 && len.is_finite() && period.is_finite() && period != 0.0) {
            return Err(EngineError::Config(format!(
                "move rotate: the axis must be non-zero and the period finite and non-zero (got axis {} {} {}, period {period} s)",
                axis.x, axis.y, axis.z
            )));
        }
        let m = MoveRotate {
            group,
            point,
            axis: Vector3::new(axis.x / len, axis.y / len, axis.z / len),
            omega: 2.0 * std::f64::consts::PI / period,
            origin_step: self.step,
            original: self.particles.position.clone(),
        };
        Ok(self.push_fix(Fix::MoveRotate(m)))
    }

    /// `fix move/mesh … linear vx vy vz`: translate the mesh by v·dt every step.
    pub fn add_move_mesh_linear(
        &mut self,
        mesh: MeshHandle,
        velocity: Vector3<f64>,
    ) -> Result<FixHandle, EngineError> {
        if mesh.0 >= self.meshes.len() {
            return Err(EngineError::Config(format!("no mesh {}", mesh.0)));
        }
        Ok(self.push_fix(Fix::MoveMesh { mesh, velocity }))
    }

    /// `fix move/mesh … rotate origin P axis A period T`: turn the mesh about the axis through
    /// P along A at 2π/T rad/s (right-hand rule). Refused for a zero axis or T ≤ 0, and in a
    /// periodic box (the wall velocity ω × (x − P) is taken at the unshifted contact point).
    pub fn add_move_mesh_rotate(
        &mut self,
        mesh: MeshHandle,
        origin: Vector3<f64>,
        axis: Vector3<f64>,
        period: f64,
    ) -> Result<FixHandle, EngineError> {
        if mesh.0 >= self.meshes.len() {
            return Err(EngineError::Config(format!("no mesh {}", mesh.0)));
        }
        let len = axis.norm();
        if !(len > 0.0 && len.is_finite() && period > 0.0 && period.is_finite()) {
            return Err(EngineError::Config(format!(
                "move/mesh rotate: the axis must be non-zero and the period > 0 (axis {axis:?}, period {period})"
            )));
        }
        if self.domain.periodic.iter().any(|&p| p) {
            return Err(EngineError::Config(
                "move/mesh rotate in a periodic box is not supported".into(),
            ));
        }
        let omega = axis / len * (2.0 * std::f64::consts::PI / period);
        Ok(self.push_fix(Fix::MoveMeshRotate {
            mesh,
            origin,
            omega,
        }))
    }

    /// `fix wall/reflect` on `group` with `faces` (at most one per face name). Refused on a
    /// periodic axis (LAMMPS: "Cannot use fix wall/reflect in periodic dimension").
    pub fn add_wall_reflect(
        &mut self,
        group: u32,
        faces: Vec<ReflectFace>,
    ) -> Result<FixHandle, EngineError> {
        if faces.is_empty() {
            return Err(EngineError::Config("wall/reflect: no face".into()));
        }
        for (k, f) in faces.iter().enumerate() {
            if f.axis > 2 || !f.position.is_finite() {
                return Err(EngineError::Config(format!(
                    "wall/reflect: the axis must be 0, 1 or 2 and the position finite (got {}, {})",
                    f.axis, f.position
                )));
            }
            if self.domain.periodic[f.axis] {
                return Err(EngineError::Config(format!(
                    "wall/reflect: axis {} is periodic (a reflecting face needs a fixed boundary)",
                    ["x", "y", "z"][f.axis]
                )));
            }
            if faces[..k].iter().any(|g| g.axis == f.axis && g.hi == f.hi) {
                return Err(EngineError::Config(format!(
                    "wall/reflect: face {}{} given twice",
                    ["x", "y", "z"][f.axis],
                    if f.hi { "hi" } else { "lo" }
                )));
            }
        }
        Ok(self.push_fix(Fix::WallReflect(WallReflect::new(group, faces))))
    }

    /// Make the faces of a `wall/reflect` fix inelastic (`inelastic yes`): a centre beyond a
    /// face is mirrored back and its outward velocity removed ([`WallReflect::inelastic`]).
    pub fn set_reflect_inelastic(
        &mut self,
        handle: FixHandle,
        inelastic: bool,
    ) -> Result<(), EngineError> {
        match self.fixes.get_mut(handle.0) {
            Some(Some(Fix::WallReflect(w))) => {
                w.inelastic = inelastic;
                Ok(())
            }
            _ => Err(EngineError::Config(format!(
                "fix {} is not a wall/reflect",
                handle.0
            ))),
        }
    }

    /// The number of steps over which a `wall/reflect` fix averages its faces' loads
    /// ([`WallReflect::mean_force`]; ≥ 1).
    pub fn set_reflect_window(
        &mut self,
        handle: FixHandle,
        steps: usize,
    ) -> Result<(), EngineError> {
        if steps == 0 {
            return Err(EngineError::Config(
                "wall/reflect: the averaging window must be at least 1 step".into(),
            ));
        }
        match self.fixes.get_mut(handle.0) {
            Some(Some(Fix::WallReflect(w))) => {
                w.set_window(steps);
                Ok(())
            }
            _ => Err(EngineError::Config(format!(
                "fix {} is not a wall/reflect",
                handle.0
            ))),
        }
    }

    /// The fixes in creation order (removed ones skipped).
    pub fn fixes(&self) -> impl Iterator<Item = &Fix> {
        self.fixes.iter().flatten()
    }

    /// Move face `face` (index in the order given) of a `wall/reflect` fix to `position` (m);
    /// between [`Simulation::begin_step`] and [`Simulation::finish_step`] it applies to the
    /// current step.
    pub fn set_reflect_position(
        &mut self,
        handle: FixHandle,
        face: usize,
        position: f64,
    ) -> Result<(), EngineError> {
        if !position.is_finite() {
            return Err(EngineError::Config(format!(
                "wall/reflect: the face position is not finite ({position})"
            )));
        }
        match self.fixes.get_mut(handle.0) {
            Some(Some(Fix::WallReflect(w))) if face < w.faces.len() => {
                w.faces[face].position = position;
                Ok(())
            }
            _ => Err(EngineError::Config(format!(
                "fix {} is not a wall/reflect with a face {face}",
                handle.0
            ))),
        }
    }

    /// Remove a fix (LIGGGHTS `unfix`).
    pub fn remove_fix(&mut self, handle: FixHandle) -> Result<(), EngineError> {
        match self.fixes.get_mut(handle.0) {
            Some(slot @ Some(_)) => {
                *slot = None;
                self.prepared = false;
                Ok(())
            }
            _ => Err(EngineError::Config(format!(
                "fix {} does not exist",
                handle.0
            ))),
        }
    }

    /// The fix behind a handle.
    pub fn fix(&self, handle: FixHandle) -> Option<&Fix> {
        self.fixes.get(handle.0).and_then(|f| f.as_ref())
    }

    /// Set or clear gravity.
    pub fn set_gravity(&mut self, gravity: Option<Gravity>) {
        self.prepared = false;
        self.gravity = gravity;
    }

    /// The checks a new time step passes before either setter takes it: positive and finite,
    /// and unchanged while a `move linear` or `move rotate` fix exists (their prescribed
    /// positions count elapsed steps); `refusal` is the message of the second.
    fn check_new_timestep(&self, dt: f64, refusal: &str) -> Result<(), EngineError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(EngineError::Config(format!(
                "the time step must be positive (got {dt} s)"
            )));
        }
        if dt != self.dt
            && self
                .fixes
                .iter()
                .flatten()
                .any(|f| matches!(f, Fix::MoveLinear(_) | Fix::MoveRotate(_)))
        {
            return Err(EngineError::Config(refusal.into()));
        }
        Ok(())
    }

    /// The particles' radii or masses were changed from outside (`fix adapt`, `set`): the next
    /// step starts with a new set-up (neighbour lists rebuilt for the new sizes).
    pub fn particles_changed(&mut self) {
        self.prepared = false;
    }

    /// Change the time step. Refused while a `move linear` or `move rotate` fix exists (as
    /// LAMMPS does: their prescribed positions count elapsed steps).
    pub fn set_timestep(&mut self, dt: f64) -> Result<(), EngineError> {
        self.check_new_timestep(
            dt,
            "resetting the time step is not allowed with a 'move linear' or 'move rotate' fix",
        )?;
        self.rebase_time();
        self.dt = dt;
        self.prepared = false;
        Ok(())
    }

    /// Fold the time elapsed since the last rebase into `time` (LAMMPS `update_time`), before
    /// dt or the step counter changes.
    fn rebase_time(&mut self) {
        self.time = self.time();
        self.time_step = self.step;
    }

    /// Change the time step between two steps without a new set-up (LAMMPS `fix dt/reset`
    /// semantics): the next step uses `dt` for both half kicks, the drift and the wall motion,
    /// so velocity Verlet stays consistent (docs/model.md §12 "Adaptive time step"). Refused in
    /// the middle of a step, for a non-positive `dt` and with a `move linear` or `move rotate`
    /// fix (as [`Simulation::set_timestep`]).
    pub fn adapt_timestep(&mut self, dt: f64) -> Result<(), EngineError> {
        if self.mid_step {
            return Err(EngineError::Config(
                "adapt_timestep: a step is under way (finish_step first)".into(),
            ));
        }
        self.check_new_timestep(
            dt,
            "an adaptive time step is not allowed with a 'move linear' or 'move rotate' fix (their prescribed positions count elapsed steps)",
        )?;
        if dt != self.dt {
            self.rebase_time();
        }
        self.dt = dt;
        Ok(())
    }

    /// Set the step counter (LIGGGHTS `reset_timestep`).
    pub fn set_current_step(&mut self, step: u64) {
        self.rebase_time();
        self.step = step;
        self.time_step = step;
        self.prepared = false;
    }

    /// Set the step counter and the simulated time at it (`read_restart`, and LIGGGHTS'
    /// `reset_timestep`, which moves the time with the step).
    pub fn set_clock(&mut self, step: u64, time: f64) {
        self.step = step;
        self.time_step = step;
        self.time = time;
        self.prepared = false;
    }

    /// Number of threads for the pair loop (1: no threading). Results with different thread
    /// counts agree to round-off; with one count they are reproducible bit for bit.
    pub fn set_threads(&mut self, threads: usize) -> Result<(), EngineError> {
        let threads = threads.max(1);
        self.team = if threads > 1 {
            Some(
                Team::new(threads)
                    .map_err(|e| EngineError::Config(format!("worker threads: {e}")))?,
            )
        } else {
            None
        };
        self.threads = threads;
        Ok(())
    }

    /// Whether the pair loop may evaluate eight contacts at a time ([`Lanes`]; results are the
    /// same bit for bit, only the speed differs). Default [`LaneChoice::Auto`].
    pub fn set_lanes(&mut self, choice: LaneChoice) {
        self.lane_choice = choice;
        self.prepared = false;
    }

    /// Which contacts count where flat regions of a mesh meet, for the meshes there are and
    /// those added later. Default [`SeamRule::Once`]; [`SeamRule::Liggghts`] counts as
    /// LIGGGHTS' active edges and corners do.
    pub fn set_seam_rule(&mut self, rule: SeamRule) {
        self.seam_rule = rule;
        for seams in self.meshes.iter_mut().filter_map(|m| m.seams.as_mut()) {
            seams.set_rule(rule);
        }
    }

    /// Accumulate the stress trace S_i even when no law has a multi-contact term (for output).
    pub fn set_track_stress(&mut self, on: bool) {
        self.track_stress = on;
        self.prepared = false;
    }

    /// Accumulate the contact virial Σ d ⊗ F in every evaluation (for box stresses).
    pub fn set_track_virial(&mut self, on: bool) {
        self.track_virial = on;
    }

    /// Forget all contact histories (δ_max, ξ), e.g. after packing growth (docs/model.md §10).
    pub fn clear_contact_history(&mut self) {
        self.neighbor.pairs.history.fill(ContactHistory::default());
        for p in &mut self.planes {
            p.history.fill(ContactHistory::default());
        }
        for m in &mut self.meshes {
            m.history.fill(ContactHistory::default());
        }
    }

    /// Forget the particle stress traces (T = 0 at the next evaluation).
    pub fn clear_stress_trace(&mut self) {
        self.stress.clear();
    }
}
