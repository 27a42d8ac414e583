//! The typed commands of the supported LIGGGHTS subset. Every value is validated and in SI
//! units; what LIGGGHTS accepts but mcdem ignores is kept only where the executor reports it.
//!
//! This file holds [`Statement`], [`Command`] and the set-up commands' types; `fixes` the
//! `fix` styles' types, `output` those of computes, thermo, dumps, `run`, `print` and `if`
//! (all re-exported here).

use std::path::PathBuf;
use std::sync::Arc;

use super::data::DataFile;
pub use super::expr::Comparison;
use super::vars::VariableDef;

mod fixes;
mod insert;
mod output;

pub use fixes::*;
pub use insert::*;
pub use output::*;

/// A command with the place it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Statement {
    /// Script file name as given.
    pub file: Arc<str>,
    /// 1-based line of the command's first physical line.
    pub line: usize,
    /// The line after variable substitution.
    pub text: String,
    /// The parsed command.
    pub command: Command,
}

/// `atom_modify sort N binsize`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtomSort {
    /// LIGGGHTS' sorting interval in steps; 0 turns sorting off.
    pub every: u64,
    /// Bin edge, m; 0 for half the neighbour cutoff.
    pub binsize: f64,
}

/// One script command.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// `units si` (the only unit system supported).
    Units,
    /// `atom_style sphere|granular` (the same thing in LIGGGHTS).
    AtomStyle(AtomStyle),
    /// `atom_modify map array|hash [sort N binsize] [id yes]`: only `sort` has an effect (the
    /// last one given): N = 0 keeps the particles in creation order, otherwise they are put in
    /// spatial order once, at the first run, in bins of `binsize` (0: half the neighbour
    /// cutoff). `None` when the command has no `sort`.
    AtomModify {
        /// The last `sort N binsize` of the command.
        sort: Option<AtomSort>,
    },
    /// `boundary x y z`, each `p`, `f`, `s`, `m` or a lo/hi pair such as `fm`.
    Boundary([[BoundaryKind; 2]; 3]),
    /// `newton on|off [on|off]` (pair setting; mcdem computes each pair once regardless).
    Newton(bool),
    /// `communicate single|multi [vel yes|no] [cutoff d]`: accepted, single-process engine;
    /// the `vel` setting when given (LIGGGHTS' granular pair styles refuse to run without
    /// ghost velocities, which are off by default).
    Communicate(Option<bool>),
    /// `processors Px Py Pz`: accepted, single-process engine.
    Processors,
    /// `soft_particles yes|no`: lift LIGGGHTS' lower Young's modulus limit (5e6 Pa).
    SoftParticles(bool),
    /// `hard_particles yes|no`: lift LIGGGHTS' upper Young's modulus limit (1e9 Pa).
    HardParticles(bool),
    /// `region ID block ...`
    Region(Region),
    /// `create_box N regionID`
    CreateBox {
        /// N, the number of atom types (≥ 1).
        atom_types: usize,
        /// The ID of the block region that becomes the box.
        region: String,
    },
    /// `read_data FILE` (the file already read and checked).
    ReadData {
        /// The data file, as named in the deck.
        path: PathBuf,
        /// Its content, read and checked.
        data: Box<DataFile>,
    },
    /// `write_data FILE [pair ii|ij]`: the atoms now, as LIGGGHTS' `write_data` writes them for
    /// `atom_style granular` (a `*` in FILE becomes the current step; `pair` is accepted
    /// without effect: granular pair styles write no coefficients).
    WriteData {
        /// The file name as written in the deck.
        file: String,
    },
    /// `write_restart FILE`: mcdem's own restart file (a text file, not LIGGGHTS' binary
    /// format; docs/deck-restart.md): the data file of `write_data` plus the step, the time
    /// step, the boundary, the groups and the state of the `insert/stream` fixes.
    WriteRestart {
        /// The file name as written in the deck (`*` becomes the current step).
        file: String,
    },
    /// `read_restart FILE`: a file of mcdem's `write_restart`, in place of `create_box`
    /// (LIGGGHTS' binary restart files are refused).
    ReadRestart {
        /// The file name as written in the deck.
        file: String,
    },
    /// `reset_timestep N`: the step counter becomes N (the `insert/stream` schedules follow,
    /// as in LIGGGHTS).
    ResetTimestep(u64),
    /// `create_atoms TYPE single x y z [units box|lattice]` (default box, as in LIGGGHTS 3.8).
    CreateAtoms {
        /// Atom type of the new atom, in 1..=the box's atom types.
        atom_type: usize,
        /// Position, m (or lattice spacings with `lattice_units`).
        position: [f64; 3],
        /// The position is in lattice units (scaled by the lattice spacing).
        lattice_units: bool,
    },
    /// `create_atoms TYPE box` or `create_atoms TYPE region ID`: one atom on every point of the
    /// current lattice inside the box (and the region).
    CreateAtomsLattice {
        /// Atom type of the new atoms, in 1..=the box's atom types.
        atom_type: usize,
        /// `region ID`: only the lattice points inside this region; `None` for `box`.
        region: Option<String>,
    },
    /// `lattice none|sc|bcc|fcc SCALE`: the lattice constant SCALE in m (`units si`).
    Lattice {
        /// The unit cell (`none`, `sc`, `bcc`, `fcc`).
        style: LatticeStyle,
        /// SCALE: the lattice constant, m (> 0).
        scale: f64,
    },
    /// `set atom|type|group|region ID keyword value ...`
    Set(Set),
    /// `group ID style args`
    Group(Group),
    /// `neighbor SKIN bin|nsq`: skin distance, m.
    Neighbor {
        /// SKIN, m (≥ 0).
        skin: f64,
    },
    /// `neigh_modify ...`
    NeighModify(NeighModify),
    /// `pair_style gran model ...` or `pair_style mcdem ...`
    PairStyle(GranularModel),
    /// `pair_coeff * *`
    PairCoeff,
    /// `timestep DT`, s.
    Timestep(f64),
    /// `fix ID group style ...`
    Fix(Fix),
    /// `unfix ID`
    Unfix(String),
    /// `compute ID group style ...`
    Compute(Compute),
    /// `compute_modify ID ...`: accepted without effect (erotate/sphere has no options that
    /// change its value).
    ComputeModify {
        /// The compute's ID.
        id: String,
        /// `extra/dof N` (`extra N`): degrees of freedom taken off the temperature's count.
        extra_dof: Option<f64>,
    },
    /// `thermo_style custom ...` (or `one` = `custom step atoms ke cpu`).
    ThermoStyle(Vec<ThermoColumn>),
    /// `thermo N`: print thermo output every N steps (0: only at the start and end of runs).
    Thermo(u64),
    /// `thermo_modify ...`
    ThermoModify(ThermoModify),
    /// `dump ID group style N file ...`
    Dump(Dump),
    /// `undump ID`
    Undump(String),
    /// `run N ...`
    Run(Run),
    /// `print "text" ...` (text already substituted).
    Print(Print),
    /// `echo none|screen|log|both`: where each command is echoed before it runs.
    Echo(Echo),
    /// `log FILE [append]` or `log none`: the log file that copies the screen output.
    Log {
        /// None for `log none`.
        file: Option<PathBuf>,
        /// `append`: keep what the file holds.
        append: bool,
    },
    // ---- control commands, executed by the interpreter itself ----
    /// `variable NAME style args`
    Variable {
        /// NAME (letters, digits, `_`).
        name: String,
        /// The style and its arguments.
        def: VariableDef,
    },
    /// `label ID`
    Label(String),
    /// `jump FILE [label]` (FILE may be SELF).
    Jump {
        /// FILE, or `SELF` for the current script.
        file: String,
        /// The label to continue after; `None`: the file's start.
        label: Option<String>,
    },
    /// `next V1 V2 ...`
    Next(Vec<String>),
    /// `include FILE`
    Include(PathBuf),
    /// `if "cond" then "cmd" ... [elif "cond" "cmd" ...] [else "cmd" ...]`
    If(If),
}

impl Command {
    /// Whether the interpreter executes this command itself (it never reaches the executor).
    pub fn is_control(&self) -> bool {
        matches!(
            self,
            Command::Variable { .. }
                | Command::Label(_)
                | Command::Jump { .. }
                | Command::Next(_)
                | Command::Include(_)
                | Command::If(_)
        )
    }
}

/// `atom_style`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtomStyle {
    /// `atom_style sphere`.
    Sphere,
    /// `atom_style granular` (LIGGGHTS' other name for sphere).
    Granular,
}

/// One side of one dimension in `boundary`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundaryKind {
    /// `p`: periodic.
    Periodic,
    /// `f`: fixed.
    Fixed,
    /// `s`: shrink-wrapped (mcdem treats it as fixed).
    Shrink,
    /// `m`: shrink-wrapped with a minimum (mcdem treats it as fixed).
    ShrinkMin,
}

/// `region ID block xlo xhi ylo yhi zlo zhi [units box|lattice] [side in|out]` or
/// `region ID cylinder x|y|z c1 c2 radius lo hi [...]`. A bound may be `INF` (−∞ as a lower
/// bound, +∞ as an upper one) or `EDGE` (the box face when the region is defined); both need the
/// box to exist, as in LIGGGHTS. A cylinder keeps its axial bounds in `lo`/`hi` along its axis
/// and its bounding square (centre ± radius) in the other two dimensions, so `lo`/`hi` are the
/// bounding box of either style.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// The region's ID.
    pub id: String,
    /// Lower corner (m, or lattice spacings with `lattice_units`).
    pub lo: [f64; 3],
    /// Upper corner.
    pub hi: [f64; 3],
    /// `EDGE` bounds, `[axis][0 lower, 1 upper]`: resolved to the box face by the executor.
    pub edge: [[bool; 2]; 3],
    /// `side out`: the region is everything outside the block.
    pub outside: bool,
    /// `units lattice`: the bounds are in lattice spacings (LIGGGHTS 3.8's default is box units,
    /// unlike LAMMPS').
    pub lattice_units: bool,
    /// `cylinder`: the axis, centre and radius; `None` for a block.
    pub cylinder: Option<RegionCylinder>,
    /// `mesh/tet`: the tetrahedra (lo/hi hold their bounding box); `None` otherwise.
    pub tets: Option<std::sync::Arc<crate::deck::tetmesh::TetRegion>>,
}

/// The round part of a `region ... cylinder dim c1 c2 radius lo hi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegionCylinder {
    /// 0, 1, 2 for an axis along x, y, z.
    pub axis: usize,
    /// c1, c2: the axis' coordinates in the other two dimensions in increasing order (y z for
    /// `x`, x z for `y`, x y for `z`), m (or lattice spacings).
    pub center: [f64; 2],
    /// The radius, m (or lattice spacings), > 0.
    pub radius: f64,
}

impl RegionCylinder {
    /// The two dimensions across the axis, in increasing order.
    pub fn across(&self) -> [usize; 2] {
        match self.axis {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }
}

impl Region {
    /// Whether `x` (m) is inside the block or cylinder, bounds included, before `side out`.
    pub fn contains_shape(&self, x: &[f64; 3]) -> bool {
        self.distance_inside(x) >= 0.0
    }

    /// Whether `x` is in the region (`side out` applied).
    pub fn contains(&self, x: &[f64; 3]) -> bool {
        self.contains_shape(x) != self.outside
    }

    /// How far `x` is inside the shape (≥ 0 inside): the smallest distance to a face of the
    /// block, or to the cylinder's mantle or end caps; negative outside (a lower bound on the
    /// distance). A sphere of radius r is wholly inside the shape when this is ≥ r.
    pub fn distance_inside(&self, x: &[f64; 3]) -> f64 {
        if let Some(t) = &self.tets {
            // inside or not: no distance (all_in insertion into a mesh/tet is refused)
            return if t.contains(x) {
                0.0
            } else {
                f64::NEG_INFINITY
            };
        }
        let axial = |k: usize| (x[k] - self.lo[k]).min(self.hi[k] - x[k]);
        match &self.cylinder {
            None => (0..3).map(axial).fold(f64::INFINITY, f64::min),
            Some(c) => {
                let [a, b] = c.across();
                let rho = ((x[a] - c.center[0]).powi(2) + (x[b] - c.center[1]).powi(2)).sqrt();
                (c.radius - rho).min(axial(c.axis))
            }
        }
    }

    /// How far `x` is outside the shape (≥ 0 outside, negative inside): a sphere of radius r is
    /// wholly outside when this is ≥ r (for `side out` regions with `all_in yes`).
    pub fn distance_outside(&self, x: &[f64; 3]) -> f64 {
        if let Some(t) = &self.tets {
            return if t.contains(x) {
                f64::NEG_INFINITY
            } else {
                0.0
            };
        }
        let gap = |k: usize| (self.lo[k] - x[k]).max(x[k] - self.hi[k]);
        match &self.cylinder {
            None => {
                let g: Vec<f64> = (0..3).map(gap).collect();
                if g.iter().all(|&v| v <= 0.0) {
                    g.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                } else {
                    g.iter().map(|v| v.max(0.0).powi(2)).sum::<f64>().sqrt()
                }
            }
            Some(c) => {
                let [a, b] = c.across();
                let rho = ((x[a] - c.center[0]).powi(2) + (x[b] - c.center[1]).powi(2)).sqrt();
                let (radial, axial) = (rho - c.radius, gap(c.axis));
                if radial <= 0.0 && axial <= 0.0 {
                    radial.max(axial)
                } else {
                    (radial.max(0.0).powi(2) + axial.max(0.0).powi(2)).sqrt()
                }
            }
        }
    }

    /// Whether a sphere of radius `r` centred at `x` lies wholly in the region (LIGGGHTS
    /// `all_in yes`).
    pub fn contains_sphere(&self, x: &[f64; 3], r: f64) -> bool {
        if self.outside {
            self.distance_outside(x) >= r
        } else {
            self.distance_inside(x) >= r
        }
    }

    /// The shape's volume (m³) when it is finite, before `side out`.
    pub fn shape_volume(&self) -> f64 {
        if let Some(t) = &self.tets {
            return t.volume();
        }
        match &self.cylinder {
            None => (0..3).map(|k| self.hi[k] - self.lo[k]).product(),
            Some(c) => {
                std::f64::consts::PI * c.radius * c.radius * (self.hi[c.axis] - self.lo[c.axis])
            }
        }
    }
}

/// Where commands are echoed (`echo` command, `-echo` option); LIGGGHTS' default is `log`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Echo {
    /// Not echoed.
    None,
    /// On the screen.
    Screen,
    /// In the log file (when there is one).
    #[default]
    Log,
    /// Both.
    Both,
}

impl Echo {
    /// The style named `word` (`none`, `screen`, `log`, `both`).
    pub fn from_word(word: &str) -> Option<Echo> {
        Some(match word {
            "none" => Echo::None,
            "screen" => Echo::Screen,
            "log" => Echo::Log,
            "both" => Echo::Both,
            _ => return None,
        })
    }
    /// Whether commands go to the screen.
    pub fn screen(self) -> bool {
        matches!(self, Echo::Screen | Echo::Both)
    }
    /// Whether commands go to the log file.
    pub fn log(self) -> bool {
        matches!(self, Echo::Log | Echo::Both)
    }
}

/// One bound of a `region block` as written: a value or `EDGE`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RegionBound {
    /// A coordinate (±∞ for `INF`).
    Value(f64),
    /// `EDGE`: the box face.
    Edge,
}

/// The unit cell of a `lattice` command (cubic cells, default orientation and origin).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LatticeStyle {
    /// No lattice points; the scale only sets the spacing of lattice units.
    None,
    /// `sc`: simple cubic, one atom per cell.
    Sc,
    /// `bcc`: body-centred cubic, two atoms per cell.
    Bcc,
    /// `fcc`: face-centred cubic, four atoms per cell.
    Fcc,
}

impl LatticeStyle {
    /// The basis atoms of the cubic unit cell, in units of the lattice constant.
    pub fn basis(self) -> &'static [[f64; 3]] {
        match self {
            LatticeStyle::None => &[],
            LatticeStyle::Sc => &[[0.0, 0.0, 0.0]],
            LatticeStyle::Bcc => &[[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]],
            LatticeStyle::Fcc => &[
                [0.0, 0.0, 0.0],
                [0.5, 0.5, 0.0],
                [0.5, 0.0, 0.5],
                [0.0, 0.5, 0.5],
            ],
        }
    }
}

/// `set` target.
#[derive(Clone, Debug, PartialEq)]
pub enum SetTarget {
    /// `atom RANGE`: atom IDs.
    Atoms(IdRange),
    /// `type RANGE`: atom types.
    Types(IdRange),
    /// `group ID`: the atoms of a group.
    Group(String),
    /// `region ID`: the atoms inside a region.
    Region(String),
}

/// An ID range `*`, `n`, `n*`, `*n` or `m*n` (inclusive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IdRange {
    /// First ID or type of the range (0 for an open lower end).
    pub first: u64,
    /// `u64::MAX` for an open upper end.
    pub last: u64,
}

impl IdRange {
    /// Whether `id` is inside the range.
    pub fn contains(&self, id: u64) -> bool {
        id >= self.first && id <= self.last
    }
}

/// One `keyword value` of `set`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SetValue {
    /// `type T`: the atom type, in 1..=the box's atom types.
    Type(usize),
    /// Diameter, m (> 0).
    Diameter(f64),
    /// Density, kg/m³ (> 0).
    Density(f64),
    /// Mass, kg (> 0).
    Mass(f64),
    /// Position component (0 = x), m.
    Position(usize, f64),
    /// Velocity component, m/s.
    Velocity(usize, f64),
    /// Angular velocity component, rad/s.
    Omega(usize, f64),
    /// `property/atom Temp|heatSource VALUE`: a property of `fix heat/gran` (K, W).
    Heat(HeatField, f64),
}

/// `set STYLE ID keyword value ...`
#[derive(Clone, Debug, PartialEq)]
pub struct Set {
    /// Which atoms are set.
    pub target: SetTarget,
    /// Applied in order.
    pub values: Vec<SetValue>,
}

/// `group` styles.
#[derive(Clone, Debug, PartialEq)]
pub enum GroupStyle {
    /// `id ...`: atom IDs.
    Ids(IdSelection),
    /// `type ...`: atom types.
    Types(IdSelection),
    /// `region REGID`: the atoms inside the region now.
    Region(String),
    /// `delete`
    Delete,
    /// `union G1 G2 ...`
    Union(Vec<String>),
    /// `subtract G1 G2 ...`: G1 minus the others.
    Subtract(Vec<String>),
    /// `intersect G1 G2 ...`
    Intersect(Vec<String>),
}

/// A selection of IDs or types in `group`.
#[derive(Clone, Debug, PartialEq)]
pub enum IdSelection {
    /// Values and `A:B[:C]` sequences.
    List(Vec<IdSequence>),
    /// `<`, `<=`, `>`, `>=`, `==`, `!=` followed by a value.
    Compare(Comparison, u64),
    /// `<> A B` (inclusive).
    Between(u64, u64),
}

impl IdSelection {
    /// Whether `v` is selected.
    pub fn contains(&self, v: u64) -> bool {
        match self {
            IdSelection::List(seqs) => seqs.iter().any(|s| s.contains(v)),
            IdSelection::Compare(op, x) => op.holds(v, *x),
            IdSelection::Between(a, b) => v >= *a && v <= *b,
        }
    }
}

/// `A`, `A:B` or `A:B:C`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IdSequence {
    /// First value A.
    pub first: u64,
    /// Last value B (A when only A is given).
    pub last: u64,
    /// Step C (1 when not given), ≥ 1.
    pub step: u64,
}

impl IdSequence {
    /// Whether `v` is one of first, first+step, … ≤ last.
    pub fn contains(&self, v: u64) -> bool {
        v >= self.first && v <= self.last && (v - self.first) % self.step == 0
    }
}

/// `group ID style args`
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// The group's ID.
    pub id: String,
    /// How the group's atoms are chosen.
    pub style: GroupStyle,
}

/// `neigh_modify` settings that matter; `None` leaves the current value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NeighModify {
    /// `delay N`: no rebuild within N steps of the last one (mcdem: always 0, noted otherwise).
    pub delay: Option<u64>,
    /// `every M`: consider a rebuild every M steps (mcdem: always 1, noted otherwise).
    pub every: Option<u64>,
    /// `check yes|no`: rebuild only when a particle moved more than half the skin (mcdem: always
    /// yes, noted otherwise).
    pub check: Option<bool>,
    /// LIGGGHTS `contact_distance_factor`: contacts are tracked (and their history kept) up to
    /// this factor times the contact distance.
    pub contact_distance_factor: Option<f64>,
}

/// The normal contact model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalModel {
    /// `hertz`: LIGGGHTS Hertz (elastic, with damping from the restitution).
    Hertz,
    /// `hooke`: LIGGGHTS Hooke (linear spring from `characteristicVelocity`, kt = kn;
    /// [`crate::law::hooke`]).
    Hooke,
    /// `mcdem`: the MC-DEM law.
    Mcdem,
}

/// The tangential model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentialModel {
    /// `off` (LIGGGHTS' default when `tangential` is omitted).
    Off,
    /// `no_history`: viscous tangential force with a Coulomb limit, no stored displacement.
    NoHistory,
    /// `history`: tangential spring on the stored displacement ξ with a Coulomb limit.
    History,
}

/// The rolling-friction model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingModel {
    /// `off` (the default when `rolling_friction` is omitted).
    Off,
    /// `cdt`: constant directional torque.
    Cdt,
    /// `epsd2`: elastic–plastic spring torque, k_r = k_t·R*², capped at the CDT torque (needs
    /// `tangential history`).
    Epsd2,
}

/// The model chain of `pair_style gran` and `fix wall/gran`:
/// `model N [tangential T] [cohesion off|sjkr] [rolling_friction R] [surface default]` followed by
/// model settings `key value ...`.
#[derive(Clone, Debug, PartialEq)]
pub struct GranularModel {
    /// `model hertz|hooke|mcdem`.
    pub normal: NormalModel,
    /// `tangential off|no_history|history`.
    pub tangential: TangentialModel,
    /// `rolling_friction off|cdt|epsd2`.
    pub rolling: RollingModel,
    /// `cohesion sjkr` (true) or `off`: LIGGGHTS' simplified JKR cohesion (pair styles only).
    pub cohesion_sjkr: bool,
    /// Model settings in deck order (`limitForce on`, `k2_mode constant`, …), for the engine to
    /// validate against the chosen model.
    pub settings: Vec<(String, String)>,
}
