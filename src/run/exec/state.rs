//! What the commands build: the deck's fixes, dumps and thermo settings, and [`State`], the scene
//! before the first `run` and the engine after (also the `EvalContext` of formulas).

use std::collections::{HashMap, HashSet, VecDeque};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use nalgebra::Vector3;

use crate::deck::command::*;
use crate::deck::{EvalContext, Interpreter};
use crate::engine::{
    FixHandle, MeshHandle, Particles, PlaneHandle, PlaneWall, Simulation, TriMesh,
};

use crate::run::laws::Properties;
use crate::run::output::LiveFile;
use crate::run::RunOptions;

use super::stability;

/// Where a fix, dump or compute was defined, for run-time messages.
#[derive(Clone, Debug)]
pub(crate) struct Origin {
    pub(super) file: Arc<str>,
    pub(super) line: usize,
}

impl Origin {
    pub(super) fn of(s: &Statement) -> Origin {
        Origin {
            file: s.file.clone(),
            line: s.line,
        }
    }
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.file, self.line)
    }
}

/// The simulation box before the engine exists.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxSpec {
    pub(crate) lo: Vector3<f64>,
    pub(crate) hi: Vector3<f64>,
    pub(crate) ntypes: usize,
}

/// A mesh of `fix mesh/surface[/stress]`.
pub(crate) struct MeshEntry {
    pub(crate) surface: MeshSurface,
    /// The mesh after its transforms, as read.
    pub(crate) mesh: TriMesh,
    /// Engine handle once a `fix wall/gran` uses it.
    pub(crate) handle: Option<MeshHandle>,
    /// The wall fix that uses it.
    pub(crate) wall: Option<String>,
}

/// `fix ave/time` state (LAMMPS FixAveTime, mode scalar).
pub(crate) struct AveTimeState {
    pub(crate) spec: AveTime,
    pub(super) file: Option<LiveFile>,
    pub(super) nvalid: u64,
    pub(super) irepeat: u64,
    pub(super) accum: Vec<f64>,
    pub(super) window: VecDeque<Vec<f64>>,
    pub(super) running: Vec<f64>,
    pub(super) norm: u64,
    /// The last average, the fix's output `f_ID[k]`.
    pub(crate) output: Option<Vec<f64>>,
}

/// `fix print` state.
pub(crate) struct PrintState {
    pub(super) spec: FixPrint,
    pub(super) file: Option<LiveFile>,
}

/// What a deck fix is, and its engine handle once the engine exists.
pub(crate) enum FixKind {
    Property(String),
    Gravity {
        acceleration: Vector3<f64>,
        mask: u32,
    },
    Nve {
        mask: u32,
        handle: Option<FixHandle>,
    },
    MoveLinear {
        mask: u32,
        velocity: [Option<f64>; 3],
        handle: Option<FixHandle>,
    },
    MoveRotate {
        mask: u32,
        point: Vector3<f64>,
        axis: Vector3<f64>,
        period: f64,
        handle: Option<FixHandle>,
    },
    /// A primitive wall: a plane, or a cylinder (`cylinder`; `wall` then holds its type and
    /// group).
    Plane {
        wall: PlaneWall,
        cylinder: Option<crate::engine::CylinderWall>,
        model: GranularModel,
        handle: Option<PlaneHandle>,
    },
    MeshWall {
        meshes: Vec<String>,
        model: GranularModel,
        mask: u32,
        attached: bool,
    },
    Mesh(MeshEntry),
    /// `move/mesh`: linear at `velocity`, or turning (`rotate`: origin, axis, period).
    MoveMesh {
        mesh: String,
        velocity: Vector3<f64>,
        rotate: Option<(Vector3<f64>, Vector3<f64>, f64)>,
        handle: Option<FixHandle>,
    },
    AveTime(AveTimeState),
    Print(PrintState),
    PropertyAtom {
        name: String,
        defaults: Vec<f64>,
    },
    /// `dt/adapt/mcdem` (exec/adapt.rs): the settings and what the runs did with them.
    DtAdapt(super::adapt::AdaptState),
    /// `halt` (exec/adapt.rs).
    Halt(Halt),
    /// `check/timestep/gran` (exec/fixes.rs): the last fractions (Rayleigh, Hertz, skin), its
    /// outputs `f_ID[1..3]`.
    CheckTimestep {
        spec: FixStyle,
        mask: u32,
        values: [f64; 3],
    },
    /// `wall/reflect` (exec/reflect.rs): faces, the variable of each variable face, the length
    /// unit the variables are in (m).
    WallReflect {
        mask: u32,
        faces: Vec<crate::engine::ReflectFace>,
        variables: Vec<Option<String>>,
        unit: f64,
        average: usize,
        /// `inelastic yes`: centres are put on the face, outward velocity removed.
        inelastic: bool,
        handle: Option<FixHandle>,
    },
    /// `particletemplate/sphere`, `particledistribution/discrete`, `insert/pack`
    /// (exec/insert.rs).
    Fill(Box<super::insert::Fill>),
    /// `adapt N atom diameter v_NAME` (exec/heat.rs' neighbour, exec/adapt_atom.rs).
    AdaptAtom {
        mask: u32,
        every: u64,
        variable: String,
    },
    /// `heat/gran` (exec/heat.rs).
    Heat(Box<super::heat::HeatState>),
    /// `momentum` (exec/momentum.rs).
    Momentum {
        spec: Momentum,
        mask: u32,
    },
}

/// A `fix` of the deck.
pub(crate) struct FixEntry {
    pub(crate) id: String,
    pub(crate) style: &'static str,
    pub(crate) origin: Origin,
    pub(crate) kind: FixKind,
}

/// A `dump` of the deck.
pub(crate) struct DumpEntry {
    pub(crate) dump: Dump,
    pub(crate) mask: u32,
    pub(crate) last: Option<u64>,
}

/// Thermo output settings.
pub(super) struct ThermoSettings {
    pub(super) columns: Vec<ThermoColumn>,
    pub(super) every: u64,
    pub(super) norm: bool,
    pub(super) formats: Vec<(ThermoFormatTarget, String)>,
}

impl Default for ThermoSettings {
    fn default() -> Self {
        ThermoSettings {
            columns: ["step", "atoms", "ke", "cpu"]
                .iter()
                .map(|k| ThermoColumn::Keyword(k.to_string()))
                .collect(),
            every: 0,
            norm: false,
            formats: Vec::new(),
        }
    }
}

/// The current `run`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RunInfo {
    pub(crate) start: u64,
    pub(crate) stop: u64,
    /// `start`/`stop` keywords (for ramp()).
    pub(crate) bounds: (u64, u64),
    /// When the run's steps started (None during its set-up): the clock of the thermo keywords
    /// `cpu`, `tpcpu`, `spcpu` and `cpuremain`, 0 at the set-up's thermo line as in LIGGGHTS.
    pub(crate) clock: Option<Instant>,
}

/// Everything the commands build; also the [`EvalContext`] of formulas.
pub(crate) struct State {
    pub(crate) opts: RunOptions,
    /// Degrees of freedom taken off the `temp` keyword's count (`compute_modify thermo_temp
    /// extra/dof`; LIGGGHTS' default is the dimension, 3).
    pub(crate) temp_extra_dof: f64,
    pub(crate) boundary: [[BoundaryKind; 2]; 3],
    pub(super) soft: bool,
    pub(super) hard: bool,
    pub(crate) regions: HashMap<String, Region>,
    /// The last `lattice` command (style, lattice constant in m).
    pub(crate) lattice: Option<(LatticeStyle, f64)>,
    pub(crate) box_spec: Option<BoxSpec>,
    pub(crate) groups: HashMap<String, u32>,
    /// Particles before the engine exists (moved into it at the first run).
    pub(crate) particles: Particles,
    /// Density of every particle by index, kg/m³.
    pub(crate) density: Vec<f64>,
    /// `atom_modify sort`: whether (and in which bins) the particles are put in spatial order
    /// at the first run.
    pub(super) sort: AtomSort,
    pub(super) skin: f64,
    pub(super) dt: f64,
    pub(super) props: Properties,
    pub(super) pair: Option<GranularModel>,
    pub(super) pair_coeff: bool,
    /// `newton` (pair setting) and `communicate ... vel` as the deck left them, LIGGGHTS'
    /// defaults on and off: mcdem needs neither, but LIGGGHTS refuses to run a granular pair
    /// style without ghost velocities, or one with contact history under `newton on`
    /// (`Executor::liggghts_refusals`).
    pub(super) newton_pair: bool,
    pub(super) ghost_velocity: bool,
    pub(crate) fixes: Vec<FixEntry>,
    pub(crate) computes: Vec<Compute>,
    pub(super) thermo: ThermoSettings,
    pub(super) dumps: Vec<DumpEntry>,
    pub(crate) sim: Option<Simulation>,
    pub(crate) run: Option<RunInfo>,
    /// First step of the first run (`elaplong` counts from it).
    pub(crate) first_step: Option<u64>,
    /// The kernel combination last printed (printed again when a run changes it).
    pub(super) kernel_said: Option<crate::engine::KernelConfig>,
    pub(super) notes: HashSet<String>,
    pub(super) outputs: Vec<PathBuf>,
    pub(super) runs: usize,
    pub(super) steps: u64,
    pub(super) particle_steps: f64,
    pub(super) run_time: Duration,
    pub(super) builds_before: u64,
    /// Where the time step was set (`timestep`), for the time-step check's message.
    pub(super) dt_origin: Option<Origin>,
    /// The time-step stability watched during runs.
    pub(super) stability: stability::StabilityWatch,
    /// The runs so far, grouped by the deck's labels (exec/stages.rs).
    pub(super) stages: Vec<crate::run::StageTime>,
    /// The step counter and simulated time (s) before the engine exists (`read_restart`,
    /// `reset_timestep`); the engine starts from them.
    pub(crate) clock0: (u64, f64),
    /// The `insert/stream` states of a restart file, taken by the fix of the same ID.
    pub(super) restart_streams: Vec<crate::deck::restart::StreamSave>,
}

impl State {
    /// Metres per length unit of a command: the lattice constant for `units lattice` (1 before
    /// any `lattice` command, LIGGGHTS' default `lattice none 1.0`), 1 for box units.
    pub(crate) fn length_unit(&self, lattice_units: bool) -> f64 {
        match self.lattice {
            Some((_, a)) if lattice_units => a,
            _ => 1.0,
        }
    }

    /// The particles, wherever they live now.
    pub(crate) fn parts(&self) -> &Particles {
        match &self.sim {
            Some(s) => &s.particles,
            None => &self.particles,
        }
    }

    /// The `heat/gran` fix's state, if there is one.
    pub(crate) fn heat(&self) -> Option<&super::heat::HeatState> {
        self.fixes.iter().find_map(|f| match &f.kind {
            FixKind::Heat(h) => Some(&**h),
            _ => None,
        })
    }

    /// The same, to change.
    pub(crate) fn heat_mut(&mut self) -> Option<&mut super::heat::HeatState> {
        self.fixes.iter_mut().find_map(|f| match &mut f.kind {
            FixKind::Heat(h) => Some(&mut **h),
            _ => None,
        })
    }

    /// The `heat/gran` step after the engine's step (exec/heat.rs).
    pub(super) fn heat_step(&mut self) {
        let Some(sim) = self.sim.as_ref() else { return };
        for f in &mut self.fixes {
            if let FixKind::Heat(h) = &mut f.kind {
                h.step(sim);
            }
        }
    }

    pub(super) fn parts_mut(&mut self) -> &mut Particles {
        match &mut self.sim {
            Some(s) => &mut s.particles,
            None => &mut self.particles,
        }
    }

    /// The `timestep` setting, s.
    pub(crate) fn dt_setting(&self) -> f64 {
        self.dt
    }

    /// The current step (before the engine exists: 0, or the step `read_restart` or
    /// `reset_timestep` set).
    pub(crate) fn step(&self) -> u64 {
        self.sim
            .as_ref()
            .map_or(self.clock0.0, |s| s.current_step())
    }

    pub(super) fn next_id(&self) -> u64 {
        self.parts().id.iter().copied().max().unwrap_or(0) + 1
    }

    pub(crate) fn group_mask(&self, name: &str) -> Result<u32, String> {
        self.groups
            .get(name)
            .copied()
            .ok_or_else(|| format!("no group '{name}' (define it with the group command)"))
    }

    pub(crate) fn mesh(&self, id: &str) -> Option<&MeshEntry> {
        self.fixes.iter().find_map(|f| match &f.kind {
            FixKind::Mesh(m) if f.id == id => Some(m),
            _ => None,
        })
    }

    pub(super) fn mesh_mut(&mut self, id: &str) -> Option<&mut MeshEntry> {
        self.fixes.iter_mut().find_map(|f| match &mut f.kind {
            FixKind::Mesh(m) if f.id == id => Some(m),
            _ => None,
        })
    }

    pub(super) fn check_output_ref(&self, r: &OutputRef) -> Result<(), String> {
        match r {
            OutputRef::Compute(id, _) => {
                if !self.computes.iter().any(|c| &c.id == id) {
                    return Err(format!("no compute with ID '{id}' (define it before use)"));
                }
            }
            OutputRef::Fix(id, _) => {
                if !self.fixes.iter().any(|f| &f.id == id) {
                    return Err(format!("no fix with ID '{id}' (define it before use)"));
                }
            }
            OutputRef::Variable(_) => {}
        }
        Ok(())
    }

    /// The value of `c_`, `f_`, `v_` references in outputs.
    pub(super) fn output_value(&self, interp: &Interpreter, r: &OutputRef) -> Result<f64, String> {
        match r {
            OutputRef::Variable(v) => interp
                .variables()
                .evaluate(v, self)
                .map_err(|e| e.to_string()),
            OutputRef::Fix(id, k) => self.fix(id, *k),
            OutputRef::Compute(id, k) => self.compute(id, *k),
        }
    }

    /// Close a fix's output file (kept as written, also when the deck failed).
    pub(super) fn close_fix_files(&mut self, kind: FixKind) -> Result<(), String> {
        let file = match kind {
            FixKind::AveTime(a) => a.file,
            FixKind::Print(p) => p.file,
            _ => None,
        };
        if let Some(f) = file {
            let path = f
                .close()
                .map_err(|e| format!("cannot finish the output file: {e}"))?;
            if !self.outputs.contains(&path) {
                self.outputs.push(path);
            }
        }
        Ok(())
    }
}
