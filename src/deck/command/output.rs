//! The types of computes, thermo output, dumps, `run`, `print` and `if`.

use super::*;

/// `compute ID group style`
#[derive(Clone, Debug, PartialEq)]
pub struct Compute {
    /// The compute's ID.
    pub id: String,
    /// The group the compute sums over.
    pub group: String,
    /// The compute's style.
    pub style: ComputeStyle,
}

/// Supported compute styles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ComputeStyle {
    /// `erotate/sphere`: rotational kinetic energy of the group, J.
    ErotateSphere,
    /// `property/atom ATTR`: one per-atom attribute (a dump column name), read per atom by
    /// atom-style variables; 0 for atoms outside the group, as in LAMMPS.
    PropertyAtom(DumpColumn),
}

/// One `thermo_style custom` column.
#[derive(Clone, Debug, PartialEq)]
pub enum ThermoColumn {
    /// A keyword from [`crate::deck::expr::THERMO_KEYWORDS`].
    Keyword(String),
    /// A global value (`c_ID`, `f_ID[k]`, `v_name`).
    Ref(OutputRef),
}

/// `thermo_modify` settings; `None` leaves the current value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ThermoModify {
    /// `lost ignore|warn|error`
    pub lost: Option<String>,
    /// `norm yes|no`: divide extensive quantities by the atom count.
    pub norm: Option<bool>,
    /// `flush yes|no`: LIGGGHTS flushes the output after each thermo line; accepted without effect.
    pub flush: Option<bool>,
    /// `format int|float|N "fmt"`: C formats for integer columns, float columns or column N.
    pub formats: Vec<(ThermoFormatTarget, String)>,
}

/// What a `thermo_modify format` applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThermoFormatTarget {
    /// `format int`: the integer columns.
    Int,
    /// `format float`: the floating-point columns.
    Float,
    /// 1-based column.
    Column(usize),
}

/// `dump ID group style N file ...`
#[derive(Clone, Debug, PartialEq)]
pub struct Dump {
    /// The dump's ID.
    pub id: String,
    /// The group of the particles written.
    pub group: String,
    /// N: write every N steps (≥ 1).
    pub every: u64,
    /// The file name; a `*` is replaced by the step (else the file is rewritten each time).
    pub file: String,
    /// The style and its columns.
    pub style: DumpStyle,
}

/// Dump styles.
#[derive(Clone, Debug, PartialEq)]
pub enum DumpStyle {
    /// `custom/vtk cols...`: legacy ASCII VTK POLYDATA, one vertex per particle. The fields
    /// are written as LIGGGHTS writes them: in LIGGGHTS' fixed order (not the deck's), each
    /// once, and a complete x/y/z triple (`ix iy iz`, `vx vy vz`, …) as one 3-vector named
    /// without the `x` (`i`, `v`, `f`, `omega`, `tq`); with a `*_boundingBox.vtk` file of the
    /// box next to each snapshot.
    CustomVtk(Vec<DumpColumn>),
    /// `custom cols...`: LAMMPS' text dump (`ITEM: TIMESTEP` …), the columns in deck order.
    /// Without a `*` in the file name all snapshots go to one file.
    Custom(Vec<DumpColumn>),
    /// `mesh/vtk [output face] fields... [meshIDs]`: legacy ASCII VTK POLYDATA of the meshes
    /// (all when none named).
    MeshVtk {
        /// The per-face fields (`stress`, `id`, `vel`, `area`), in deck order.
        fields: Vec<MeshField>,
        /// The meshes' IDs; empty: all meshes.
        meshes: Vec<String>,
    },
    /// `mesh/stl [meshIDs]`: ASCII STL of the meshes (all when none named).
    MeshStl {
        /// The meshes' IDs; empty: all meshes.
        meshes: Vec<String>,
    },
}

/// Per-particle columns of `dump custom/vtk` (x y z are the points and always written).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DumpColumn {
    /// `id`: atom ID.
    Id,
    /// `type`: atom type.
    Type,
    /// `mass`, kg.
    Mass,
    /// `density`, kg/m³.
    Density,
    /// Position component (written as the points; kept so the column order is preserved).
    X(usize),
    /// `ix`, `iy`, `iz`: image flags, the periods crossed in a periodic dimension.
    Image(usize),
    /// `vx`, `vy`, `vz` (component 0, 1, 2), m/s.
    V(usize),
    /// `fx`, `fy`, `fz`, N.
    F(usize),
    /// `omegax`, `omegay`, `omegaz`, rad/s.
    Omega(usize),
    /// `tqx`, `tqy`, `tqz`, N·m.
    Torque(usize),
    /// `radius`, m.
    Radius,
    /// `diameter`, m.
    Diameter,
    /// `f_Temp[0]`, `f_heatFlux[0]`, `f_heatSource[0]`: the per-atom properties of `fix
    /// heat/gran` (K, W, W).
    Heat(HeatField),
}

/// A per-atom property of `fix heat/gran` (LIGGGHTS' `fix property/atom` names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HeatField {
    /// `Temp`: the temperature, K.
    Temp,
    /// `heatFlux`: the heat flowing in through contacts in the last step, W.
    HeatFlux,
    /// `heatSource`: a heat source set by the deck (`set ... property/atom heatSource Q`), W.
    HeatSource,
}

impl HeatField {
    /// The property's LIGGGHTS name.
    pub fn name(self) -> &'static str {
        match self {
            HeatField::Temp => "Temp",
            HeatField::HeatFlux => "heatFlux",
            HeatField::HeatSource => "heatSource",
        }
    }

    /// The property named `w`, if it is one.
    pub fn from_name(w: &str) -> Option<HeatField> {
        Some(match w {
            "Temp" => HeatField::Temp,
            "heatFlux" => HeatField::HeatFlux,
            "heatSource" => HeatField::HeatSource,
            _ => return None,
        })
    }
}

impl DumpColumn {
    /// The LIGGGHTS column name.
    pub fn name(self) -> &'static str {
        const XYZ: [&str; 3] = ["x", "y", "z"];
        const I: [&str; 3] = ["ix", "iy", "iz"];
        const V: [&str; 3] = ["vx", "vy", "vz"];
        const F: [&str; 3] = ["fx", "fy", "fz"];
        const W: [&str; 3] = ["omegax", "omegay", "omegaz"];
        const T: [&str; 3] = ["tqx", "tqy", "tqz"];
        match self {
            DumpColumn::Id => "id",
            DumpColumn::Type => "type",
            DumpColumn::Mass => "mass",
            DumpColumn::Density => "density",
            DumpColumn::X(k) => XYZ[k],
            DumpColumn::Image(k) => I[k],
            DumpColumn::V(k) => V[k],
            DumpColumn::F(k) => F[k],
            DumpColumn::Omega(k) => W[k],
            DumpColumn::Torque(k) => T[k],
            DumpColumn::Radius => "radius",
            DumpColumn::Diameter => "diameter",
            DumpColumn::Heat(HeatField::Temp) => "f_Temp[0]",
            DumpColumn::Heat(HeatField::HeatFlux) => "f_heatFlux[0]",
            DumpColumn::Heat(HeatField::HeatSource) => "f_heatSource[0]",
        }
    }

    /// Every column name `dump custom` and `custom/vtk` accept.
    pub const NAMES: &'static [&'static str] = &[
        "id",
        "type",
        "mass",
        "density",
        "x",
        "y",
        "z",
        "ix",
        "iy",
        "iz",
        "vx",
        "vy",
        "vz",
        "fx",
        "fy",
        "fz",
        "omegax",
        "omegay",
        "omegaz",
        "tqx",
        "tqy",
        "tqz",
        "radius",
        "diameter",
        "f_Temp[0]",
        "f_heatFlux[0]",
        "f_heatSource[0]",
    ];

    /// The column named `w`, if it is one.
    pub fn from_name(w: &str) -> Option<DumpColumn> {
        let k = |s: &str| (s.as_bytes()[s.len() - 1] - b'x') as usize;
        Some(match w {
            "id" => DumpColumn::Id,
            "type" => DumpColumn::Type,
            "mass" => DumpColumn::Mass,
            "density" => DumpColumn::Density,
            "x" | "y" | "z" => DumpColumn::X(k(w)),
            "ix" | "iy" | "iz" => DumpColumn::Image(k(w)),
            "vx" | "vy" | "vz" => DumpColumn::V(k(w)),
            "fx" | "fy" | "fz" => DumpColumn::F(k(w)),
            "omegax" | "omegay" | "omegaz" => DumpColumn::Omega(k(w)),
            "tqx" | "tqy" | "tqz" => DumpColumn::Torque(k(w)),
            "radius" => DumpColumn::Radius,
            "diameter" => DumpColumn::Diameter,
            "f_Temp[0]" => DumpColumn::Heat(HeatField::Temp),
            "f_heatFlux[0]" => DumpColumn::Heat(HeatField::HeatFlux),
            "f_heatSource[0]" => DumpColumn::Heat(HeatField::HeatSource),
            _ => return None,
        })
    }

    /// The place of the column in LIGGGHTS' `dump custom/vtk` output, which writes its fields
    /// in a fixed order whatever the deck's order: id, type, mass, x y z, image flags, v, f,
    /// radius, diameter, omega, torque, density (the order of LIGGGHTS' field list).
    pub fn vtk_rank(self) -> usize {
        match self {
            DumpColumn::X(k) => k,
            DumpColumn::Id => 3,
            DumpColumn::Type => 4,
            DumpColumn::Mass => 5,
            DumpColumn::Image(k) => 6 + k,
            DumpColumn::V(k) => 9 + k,
            DumpColumn::F(k) => 12 + k,
            DumpColumn::Radius => 15,
            DumpColumn::Diameter => 16,
            DumpColumn::Omega(k) => 17 + k,
            DumpColumn::Torque(k) => 20 + k,
            DumpColumn::Density => 23,
            DumpColumn::Heat(f) => 24 + f as usize,
        }
    }

    /// For the x component of a vector column (`ix`, `vx`, `fx`, `omegax`, `tqx`): the name
    /// LIGGGHTS gives the 3-vector in VTK files (the name up to its `x`).
    pub fn vector_name(self) -> Option<&'static str> {
        Some(match self {
            DumpColumn::Image(0) => "i",
            DumpColumn::V(0) => "v",
            DumpColumn::F(0) => "f",
            DumpColumn::Omega(0) => "omega",
            DumpColumn::Torque(0) => "tq",
            _ => return None,
        })
    }

    /// The same quantity's component `k` (for the vector columns; other columns unchanged).
    pub fn component(self, k: usize) -> DumpColumn {
        match self {
            DumpColumn::X(_) => DumpColumn::X(k),
            DumpColumn::Image(_) => DumpColumn::Image(k),
            DumpColumn::V(_) => DumpColumn::V(k),
            DumpColumn::F(_) => DumpColumn::F(k),
            DumpColumn::Omega(_) => DumpColumn::Omega(k),
            DumpColumn::Torque(_) => DumpColumn::Torque(k),
            c => c,
        }
    }

    /// Whether the column holds integers (`%d` in text dumps, `int` in VTK).
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            DumpColumn::Id | DumpColumn::Type | DumpColumn::Image(_)
        )
    }
}

/// Per-face fields of `dump mesh/vtk`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshField {
    /// `stress`: normal and shear stress averages per face, Pa (the force the particles exert
    /// on the face along its normal and across it, over its area).
    Stress,
    /// `stresscomponents`: the force on each face over its area, a 3-vector, Pa.
    StressComponents,
    /// `id`: the mesh's index.
    Id,
    /// `vel`: face velocity, m/s.
    Vel,
    /// `area`: face area, m².
    Area,
}

/// `run N [upto] [start N1] [stop N2] [pre yes|no] [post yes|no] [every M "cmd" ...]`
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// N: the number of steps (with `upto`, the last step).
    pub steps: u64,
    /// `upto`: `steps` is the last step, not a count.
    pub upto: bool,
    /// `start` / `stop`: the step range seen by `ramp()` and friends.
    pub start: Option<u64>,
    /// `stop N2`: the last step of that range (≥ the run's last step).
    pub stop: Option<u64>,
    /// `pre yes|no` (default yes): `no` is accepted, but the engine still does its set-up.
    pub pre: bool,
    /// `post yes|no` (default yes): print the loop-time summary at the end.
    pub post: bool,
    /// `every M c1 c2 ...`: run in M-step segments and execute the commands between them
    /// (`NULL` = none).
    pub every: Option<(u64, Vec<String>)>,
}

/// `print "text" [file F | append F] [screen yes|no] [newline yes|no]`
#[derive(Clone, Debug, PartialEq)]
pub struct Print {
    /// The text (already substituted).
    pub text: String,
    /// `file`, `append`, `screen`.
    pub to: PrintTarget,
    /// `newline yes|no` (default yes): end the text with a newline.
    pub newline: bool,
}

/// Where `print` and `fix print` write.
#[derive(Clone, Debug, PartialEq)]
pub struct PrintTarget {
    /// `file F` or `append F`: also write the text to F; `None`: the screen only.
    pub file: Option<PathBuf>,
    /// `append`: add to F rather than overwrite it.
    pub append: bool,
    /// `screen yes|no` (default yes): print on the screen.
    pub screen: bool,
}

impl Default for PrintTarget {
    /// The screen only.
    fn default() -> PrintTarget {
        PrintTarget {
            file: None,
            append: false,
            screen: true,
        }
    }
}

/// `if` with its branches.
#[derive(Clone, Debug, PartialEq)]
pub struct If {
    /// (condition, commands) for `if` and each `elif`, in order.
    pub branches: Vec<(String, Vec<String>)>,
    /// Commands of `else`.
    pub otherwise: Vec<String>,
}
