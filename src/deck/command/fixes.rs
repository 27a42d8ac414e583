//! The types of `fix` and its styles.

use std::path::PathBuf;

use super::*;
use crate::engine::AdaptiveTimestep;

/// `fix ID group style ...`
#[derive(Clone, Debug, PartialEq)]
pub struct Fix {
    /// The fix's ID.
    pub id: String,
    /// The group the fix acts on.
    pub group: String,
    /// The style and its arguments.
    pub style: FixStyle,
}

/// The supported fix styles.
#[derive(Clone, Debug, PartialEq)]
pub enum FixStyle {
    /// `property/global NAME style ...`
    PropertyGlobal(PropertyGlobal),
    /// `gravity G vector x y z`: acceleration magnitude (m/s²) and direction (not normalised).
    Gravity {
        /// G, the acceleration, m/s².
        magnitude: f64,
        /// The direction (x, y, z), not normalised.
        direction: [f64; 3],
    },
    /// `nve/sphere`
    NveSphere,
    /// `move linear vx vy vz`, `None` for NULL (that component is integrated from the forces).
    /// `lattice_units` (`units lattice`; default box): the velocity is in lattice spacings per
    /// second.
    MoveLinear {
        /// Velocity (vx, vy, vz), m/s (or lattice spacings per second); `None` for `NULL`.
        velocity: [Option<f64>; 3],
        /// `units lattice`: the velocity is in lattice spacings per second.
        lattice_units: bool,
    },
    /// `move rotate Px Py Pz Rx Ry Rz period`: rigid rotation about the axis R through P (m, or
    /// lattice spacings with `lattice_units`), period in s; position, velocity and angular
    /// velocity are prescribed.
    MoveRotate {
        /// Point P on the axis, m (or lattice spacings).
        point: [f64; 3],
        /// Direction R of the axis (not normalised).
        axis: [f64; 3],
        /// Period of one revolution, s.
        period: f64,
        /// `units lattice`: P is in lattice spacings.
        lattice_units: bool,
    },
    /// `wall/gran ...`
    WallGran(WallGran),
    /// `mesh/surface ...` or `mesh/surface/stress ...`
    MeshSurface(MeshSurface),
    /// `move/mesh mesh ID linear ...`
    MoveMesh {
        /// The ID of the `mesh/surface` fix moved.
        mesh: String,
        /// How it moves.
        motion: MeshMotion,
    },
    /// `ave/time ...`
    AveTime(AveTime),
    /// `print N "text" ...`
    Print(FixPrint),
    /// `wall/reflect face arg ... [units box|lattice]` (LAMMPS): reflecting faces at the box
    /// edge, a constant or an equal-style variable evaluated every step; constants and
    /// variables are in lattice spacings with `lattice_units` (default box). Output (mcdem
    /// and the launcher): `f_ID[k]`, the force on face k along +axis averaged over `average` steps.
    WallReflect {
        /// The faces, in deck order.
        faces: Vec<ReflectFaceSpec>,
        /// `units lattice`: constant and variable positions are in lattice spacings.
        lattice_units: bool,
        /// `average N`: the output `f_ID[k]` is face k's load averaged over the last N steps.
        average: usize,
        /// `inelastic yes` (mcdem and the launcher): a centre beyond a face is mirrored back and
        /// its outward velocity removed, not reversed as in LAMMPS (default no).
        inelastic: bool,
    },
    /// `dt/adapt/mcdem fraction F [every N] [margin M] [growth X] [rayleigh R] [min T] [max T]`
    /// (mcdem only): the time step follows the stable estimate of the current contacts.
    DtAdapt(DtAdapt),
    /// `halt N v_name OP value [error hard|continue] [message yes|no]` (LAMMPS): stop the run
    /// when the condition holds.
    Halt(Halt),
    /// `momentum N [linear xflag yflag zflag] [angular] [rescale]` (LAMMPS): every N steps the
    /// group's linear momentum (in the flagged directions) and/or its angular momentum about
    /// its centre of mass is removed from the particles' velocities.
    Momentum(Momentum),
    /// `check/timestep/gran N fraction_rayleigh fraction_hertz [warn yes|no]`: every N steps,
    /// the time step as fractions of the Rayleigh time and of the Hertz collision time
    /// (outputs `f_ID[1]`, `f_ID[2]`, and `f_ID[3]` the fastest displacement per step over the
    /// skin), with LIGGGHTS' warnings when a fraction exceeds its limit.
    CheckTimestep {
        /// N: check every N steps (≥ 1).
        every: u64,
        /// The Rayleigh fraction above which a warning is printed.
        rayleigh_limit: f64,
        /// The Hertz fraction above which a warning is printed.
        hertz_limit: f64,
        /// `warn no` silences the warnings (the outputs are still computed).
        warn: bool,
    },
    /// `property/atom NAME scalar|vector yes|no yes|no yes|no defaults...`: per-atom values.
    /// `mcdemStressTrace` is the MC-DEM stress trace of the LIGGGHTS plugin: column 1 is T_i of
    /// the previous step (Pa), column 2 the accumulator S_i (N·m); `mcdemGain` (scalar) the
    /// multi-contact gain g_i of the last force evaluation.
    PropertyAtom {
        /// NAME, the property's name (`mcdemStressTrace` for the MC-DEM stress trace).
        name: String,
        /// The initial value of each column for every atom.
        defaults: Vec<f64>,
    },
    /// `heat/gran initial_temperature T0`: heat conduction through the particle contacts
    /// (LIGGGHTS' `heat/gran/conduction`), the temperatures starting at T0 (K).
    HeatGran {
        /// T0, K.
        initial_temperature: f64,
    },
    /// `adapt N atom diameter v_NAME [reset no] [scale no]`: every N steps each atom of the
    /// group gets the diameter the atom-style variable NAME gives for it (density kept, so
    /// the mass follows the volume).
    Adapt {
        /// N, steps between changes (≥ 1).
        every: u64,
        /// The atom-style variable's name (without `v_`).
        variable: String,
    },
    // ---- filling (command/insert.rs) ----
    /// `particletemplate/sphere ...`
    ParticleTemplate(ParticleTemplate),
    /// `particledistribution/discrete ...`
    ParticleDistribution(ParticleDistribution),
    /// `insert/pack ...`
    InsertPack(InsertPack),
    /// `insert/stream ...`
    InsertStream(InsertStream),
}

impl FixStyle {
    /// The LIGGGHTS style name, as written in decks.
    pub fn name(&self) -> &'static str {
        match self {
            FixStyle::PropertyGlobal(_) => "property/global",
            FixStyle::Gravity { .. } => "gravity",
            FixStyle::NveSphere => "nve/sphere",
            FixStyle::MoveLinear { .. } | FixStyle::MoveRotate { .. } => "move",
            FixStyle::WallGran(_) => "wall/gran",
            FixStyle::MeshSurface(m) if m.stress => "mesh/surface/stress",
            FixStyle::MeshSurface(_) => "mesh/surface",
            FixStyle::MoveMesh { .. } => "move/mesh",
            FixStyle::AveTime(_) => "ave/time",
            FixStyle::Print(_) => "print",
            FixStyle::PropertyAtom { .. } => "property/atom",
            FixStyle::WallReflect { .. } => "wall/reflect",
            FixStyle::DtAdapt(_) => "dt/adapt/mcdem",
            FixStyle::Halt(_) => "halt",
            FixStyle::Momentum(_) => "momentum",
            FixStyle::ParticleTemplate(_) => "particletemplate/sphere",
            FixStyle::ParticleDistribution(d) if d.mass_based => "particledistribution/discrete",
            FixStyle::ParticleDistribution(_) => "particledistribution/discrete/numberbased",
            FixStyle::InsertPack(_) => "insert/pack",
            FixStyle::InsertStream(_) => "insert/stream",
            FixStyle::CheckTimestep { .. } => "check/timestep/gran",
            FixStyle::HeatGran { .. } => "heat/gran",
            FixStyle::Adapt { .. } => "adapt",
        }
    }
}

/// One face of `fix wall/reflect`: `xlo` … `zhi` and where it is.
#[derive(Clone, Debug, PartialEq)]
pub struct ReflectFaceSpec {
    /// 0, 1, 2 for x, y, z.
    pub axis: usize,
    /// A high face (`xhi`, `yhi`, `zhi`).
    pub hi: bool,
    /// Where the face is.
    pub position: ReflectPosition,
}

/// Where a `fix wall/reflect` face is.
#[derive(Clone, Debug, PartialEq)]
pub enum ReflectPosition {
    /// `EDGE`: the box face at the time of the fix.
    Edge,
    /// A number.
    Constant(f64),
    /// `v_name`: an equal-style variable, evaluated every step after the position update.
    Variable(String),
}

/// `fix ID all property/global NAME style [N] values...`
#[derive(Clone, Debug, PartialEq)]
pub struct PropertyGlobal {
    /// The property name (`youngsModulus`, `coefficientRestitution`, …).
    pub name: String,
    /// The value(s) and their shape.
    pub value: PropertyValue,
}

/// The shape of a global property.
#[derive(Clone, Debug, PartialEq)]
pub enum PropertyValue {
    /// `scalar v`: one value.
    Scalar(f64),
    /// `vector v1 v2 ...`: a list of values.
    Vector(Vec<f64>),
    /// `peratomtype` (or `atomtype`): one value per atom type.
    PerAtomType(Vec<f64>),
    /// `peratomtypepair N` (or `atomtypepair`): N×N values, row-major.
    PerAtomTypePair {
        /// N, the number of atom types.
        n: usize,
        /// The N×N values, row-major.
        values: Vec<f64>,
    },
    /// `matrix NCOLS`: row-major.
    Matrix {
        /// NCOLS, the number of columns.
        columns: usize,
        /// The values, row-major.
        values: Vec<f64>,
    },
}

/// The geometry of a `fix wall/gran`.
#[derive(Clone, Debug, PartialEq)]
pub enum WallGeometry {
    /// `primitive type N xplane|yplane|zplane POS`
    Plane {
        /// `type N`: the wall's atom type (selects its pair coefficients).
        atom_type: usize,
        /// 0, 1, 2 for `xplane`, `yplane`, `zplane`.
        axis: usize,
        /// The plane's coordinate on that axis, m.
        position: f64,
    },
    /// `primitive type N xcylinder|ycylinder|zcylinder RADIUS C1 C2`: C1, C2 are the axis'
    /// coordinates in dimensions (axis+1)%3 and (axis+2)%3 (LIGGGHTS' order: y z, z x, x y).
    Cylinder {
        /// `type N`: the wall's atom type.
        atom_type: usize,
        /// 0, 1, 2 for `xcylinder`, `ycylinder`, `zcylinder`.
        axis: usize,
        /// RADIUS, m (> 0).
        radius: f64,
        /// C1, C2, m.
        center: [f64; 2],
    },
    /// `mesh n_meshes K meshes ID1 ... IDK`
    Meshes(Vec<String>),
}

/// `fix ID group wall/gran MODEL-CHAIN primitive|mesh ... [settings]`
#[derive(Clone, Debug, PartialEq)]
pub struct WallGran {
    /// The wall's contact model chain.
    pub model: GranularModel,
    /// A plane or meshes.
    pub geometry: WallGeometry,
}

/// A transformation of a mesh when it is read, applied in deck order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MeshTransform {
    /// `scale s`: every coordinate times s (> 0).
    Scale(f64),
    /// Translation, m.
    Move([f64; 3]),
    /// Rotation about an axis through the origin, degrees.
    Rotate {
        /// Direction of the rotation axis (not normalised).
        axis: [f64; 3],
        /// Rotation angle, degrees.
        angle_deg: f64,
    },
}

/// `fix ID group mesh/surface[/stress] file F type N ...`
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSurface {
    /// STL (ASCII) or legacy VTK file.
    pub file: PathBuf,
    /// `type N`: the mesh's atom type (selects the pair coefficients of its contacts).
    pub atom_type: usize,
    /// `scale`, `move`, `rotate`, applied in deck order.
    pub transforms: Vec<MeshTransform>,
    /// `curvature c`: max angle (degrees) between faces of one surface.
    pub curvature: Option<f64>,
    /// `curvature_tolerant yes|no`
    pub curvature_tolerant: bool,
    /// `precision p`: node merge distance, m.
    pub precision: Option<f64>,
    /// `mesh/surface/stress`: the mesh accumulates the force on it (`f_ID[1..3]`), torque about
    /// the reference point (`f_ID[4..6]`) and per-face stresses.
    pub stress: bool,
    /// `reference_point rx ry rz` (mesh/surface/stress), m.
    pub reference_point: [f64; 3],
    /// `surface_vel vx vy vz`, m/s: the surface moves along itself at this velocity (a
    /// conveyor belt) while the mesh stays in place; its contacts see it as the wall velocity.
    pub surface_velocity: Option<[f64; 3]>,
}

/// `fix move/mesh` motions.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshMotion {
    /// `linear vx vy vz`, m/s.
    Linear([f64; 3]),
    /// `linear/variable v_vx v_vy v_vz`: equal-style variable names, evaluated every step.
    LinearVariable([String; 3]),
    /// `rotate origin Px Py Pz axis ax ay az period T`: turning about the axis through P
    /// along a (right-hand rule) once every T seconds.
    Rotate {
        /// P, m.
        origin: [f64; 3],
        /// a (non-zero; its length does not matter).
        axis: [f64; 3],
        /// T, s (> 0).
        period: f64,
    },
}

/// A global value named in `fix ave/time` or `thermo_style`.
#[derive(Clone, Debug, PartialEq)]
pub enum OutputRef {
    /// `c_ID` / `c_ID[k]`
    Compute(String, Option<usize>),
    /// `f_ID` / `f_ID[k]`
    Fix(String, Option<usize>),
    /// `v_name`
    Variable(String),
}

impl OutputRef {
    /// As written in the deck (`f_plate[3]`).
    pub fn text(&self) -> String {
        match self {
            OutputRef::Compute(id, None) => format!("c_{id}"),
            OutputRef::Compute(id, Some(k)) => format!("c_{id}[{k}]"),
            OutputRef::Fix(id, None) => format!("f_{id}"),
            OutputRef::Fix(id, Some(k)) => format!("f_{id}[{k}]"),
            OutputRef::Variable(v) => format!("v_{v}"),
        }
    }
}

/// `ave` keyword of `fix ave/time`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Averaging {
    /// `one`: each output is the average of its Nrepeat samples (the default).
    One,
    /// `running`: the average of every sample since the fix was defined.
    Running,
    /// `window M`: the average over the last M outputs.
    Window(usize),
}

/// `fix ID group ave/time Nevery Nrepeat Nfreq values ... [keywords]` (mode scalar).
#[derive(Clone, Debug, PartialEq)]
pub struct AveTime {
    /// Nevery: sample every this many steps (≥ 1).
    pub nevery: u64,
    /// Nrepeat: samples per output (≥ 1).
    pub nrepeat: u64,
    /// Nfreq: output every this many steps; a multiple of Nevery, greater than (Nrepeat −
    /// 1)·Nevery.
    pub nfreq: u64,
    /// The averaged values (`c_ID`, `f_ID[k]`, `v_name`), in deck order.
    pub values: Vec<OutputRef>,
    /// `file F`: the output file; `None`: no file.
    pub file: Option<PathBuf>,
    /// `ave one|running|window M` (default one).
    pub averaging: Averaging,
    /// `start N`: no sample before this step.
    pub start: u64,
    /// `title1`, `title2`: header lines replacing the defaults.
    pub title1: Option<String>,
    /// The second header line (`title2`), replacing the default.
    pub title2: Option<String>,
}

/// `fix ID group print N "text" [file F | append F] [screen yes|no] [title T]`
#[derive(Clone, Debug, PartialEq)]
pub struct FixPrint {
    /// N: print every N steps (≥ 1).
    pub every: u64,
    /// The text with its `$` references, substituted at each print.
    pub text: String,
    /// `file`, `append`, `screen`.
    pub to: PrintTarget,
    /// None: `# Fix print output for fix ID`; Some("none"): no title line.
    pub title: Option<String>,
}

/// `fix ID group dt/adapt/mcdem ...` (an mcdem fix; docs/model.md §12 "Adaptive time step"):
/// every `every` steps Δt is re-estimated as min(F·(1 − margin)·2/ω_max, R·Δt_R, max), at least
/// min, and moves there (up by at most `growth` per step, down at once).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtAdapt {
    /// Steps between estimates (≥ 1); 0: only at the start of each run (a fixed fraction of
    /// the stable estimate then).
    pub every: u64,
    /// `fraction F` (0 < F < 1), `margin` (0 ≤ margin < 1), `growth` (0 < growth ≤ 1),
    /// `rayleigh R` (0 < R ≤ 1), `min`, `max`: the rule the engine applies, the defaults those
    /// of [`AdaptiveTimestep::new`].
    pub rule: AdaptiveTimestep,
}

/// The comparison of `fix halt`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HaltOperator {
    /// `<`, `<=`, `>`, `>=`, `==`, `!=`.
    Compare(Comparison),
    /// `|^`: exactly one of the two is non-zero.
    Xor,
}

impl HaltOperator {
    /// Whether `a OP b` holds.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            HaltOperator::Compare(c) => c.holds(a, b),
            HaltOperator::Xor => (a != 0.0) != (b != 0.0),
        }
    }

    /// The operator as written in decks.
    pub fn symbol(self) -> &'static str {
        match self {
            HaltOperator::Compare(c) => c.symbol(),
            HaltOperator::Xor => "|^",
        }
    }
}

/// `fix ID group momentum N [linear xflag yflag zflag] [angular] [rescale]` (LAMMPS semantics).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Momentum {
    /// N: act every N steps (≥ 1), at the end of the steps that are multiples of N.
    pub every: u64,
    /// `linear`: the directions whose centre-of-mass velocity is removed (`None`: no `linear`).
    pub linear: Option<[bool; 3]>,
    /// `angular`: remove the rigid-body rotation ω × (x − x_cm), ω = I⁻¹ L.
    pub angular: bool,
    /// `rescale`: scale the velocities afterwards so that the group's translational kinetic
    /// energy is what it was before.
    pub rescale: bool,
}

/// `fix ID group halt N v_name OP value [error hard|continue] [message yes|no]` (LAMMPS
/// semantics; `bondmax`, `tlimit`, `diskfree` and `error soft` are not supported).
#[derive(Clone, Debug, PartialEq)]
pub struct Halt {
    /// Check every N steps (≥ 1).
    pub every: u64,
    /// The equal-style variable compared.
    pub variable: String,
    /// The comparison.
    pub operator: HaltOperator,
    /// The value compared with.
    pub value: f64,
    /// `error hard` (default): the deck stops with an error; `error continue`: the run ends and
    /// the deck goes on.
    pub hard: bool,
    /// `message yes` (default): say why the run stopped.
    pub message: bool,
}
