//! Material parameters, law options and their validation.
//!
//! Names follow LIGGGHTS' global properties (`youngsModulus`, `coefficientRestitution`, …) so that
//! a material file, a LIGGGHTS deck and an error message all use the same words.

use std::borrow::Cow;
use std::fmt;

/// Overlap exponent n of the hysteretic law (docs/model.md §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Exponent {
    /// n = 3/2: the paper's law, stiffnesses in N·m^-3/2.
    ThreeHalves,
    /// n = 1: LIGGGHTS `luding`, stiffnesses in N/m (`LoadingStiffness` required).
    Linear,
}

/// Dependence of the unloading coefficient k2* on the maximum overlap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum K2Mode {
    /// k2* grows from k1 to k2 with δ_max/δ*_max (docs/model.md Eq. 10).
    Growing,
    /// k2* ≡ k2 (docs/model.md Eq. 17, LIGGGHTS `edinburgh fixKc on`).
    Constant,
}

/// How δ_max is lowered on the adhesive branch (docs/model.md Eq. 16).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum ResetMode {
    /// δ_max = ((k2*+kc)/(k2*−k1))^(1/n)·δ with the pre-reset k2*.
    Liggghts,
    /// δ_max solved so that the un/reloading branch passes through the current point.
    SelfConsistent,
    /// (k2*+kc)/(k2*−k1)·δ without the exponent: reproduces LIGGGHTS `edinburgh` (a bug for n ≠ 1).
    LiggghtsLinearBug,
}

/// Pair pressure P of the multi-contact term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum PressureMode {
    /// P = (T_i + T_j)/3 (docs/model.md Eq. 20).
    Trace,
    /// P = tr σ̄ − e_n·σ̄·e_n with σ̄ = (σ_i+σ_j)/2 (docs/model.md Eq. 24).
    Lateral,
}

/// Contact area A of the multi-contact term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum AreaMode {
    /// A = π R* δ: π a² with the Hertz contact radius a² = R* δ (docs/model.md Eq. 19).
    Hertz,
    /// A = π a² with a the radius of the circle where the two undeformed spheres intersect
    /// (about 2 R* δ at small overlaps: twice the Hertz area).
    Lens,
}

/// How the two particles' traces combine into the pair pressure P.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum CombineMode {
    /// The paper's literal P = (T_i + T_j)/3: the sum of the two mean pressures.
    Sum,
    /// The average of the two mean pressures, P = (T_i + T_j)/6 (half of `Sum`).
    Average,
}

/// The particle volume V_i of the stress T_i = S_i/V_i (docs/model.md Eqs. 21–22, §5 "Stress
/// volume").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum VolumeMode {
    /// V_i = 4/3 π R_i³.
    Sphere,
    /// The sphere minus half of each of its caps cut off by its contact planes.
    Lens,
    /// The sphere over a local solid fraction estimated from the contacts' branch lengths.
    Local,
}

/// Multi-contact term on particle–wall contacts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum WallMode {
    /// No multi-contact term on wall contacts (they still count in T_i).
    Off,
    /// The wall acts as a mirror particle in the same stress state: P = 2T_i/3.
    Mirror,
}

/// Normal force used by CDT rolling friction (docs/model.md §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum CdtForce {
    /// max(0, F_hys + F0 + F_mc).
    ElasticActual,
    /// k1·δ^n, the virgin-loading force (LIGGGHTS `luding`).
    LiggghtsVirgin,
}

/// Tangential model (docs/model.md §7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Tangential {
    /// LIGGGHTS `tangential history`.
    History,
    /// LIGGGHTS `tangential no_history` (viscous with a Coulomb limit).
    NoHistory,
    /// No tangential force.
    Off,
}

/// Rolling model (docs/model.md §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Rolling {
    /// No rolling resistance.
    Off,
    /// Constant directional torque (LIGGGHTS `rolling_friction cdt`).
    Cdt,
    /// Elastic–plastic spring rolling torque with k_r = k_t·R*² and the CDT torque as its limit
    /// (LIGGGHTS `rolling_friction epsd2`; needs `tangential history`).
    Epsd2,
}

/// The law's options; `Options::default()` is the decisions table of docs/model.md.
/// (`repr(C)` with one byte per field, so that [`Options::same_as`] compares them as bytes.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub struct Options {
    /// Overlap exponent n (setting `overlap_exponent 1.5|3/2|1`; default 3/2).
    pub exponent: Exponent,
    /// k2* growing with δ_max or constant (setting `k2_mode growing|constant`; default growing).
    pub k2_mode: K2Mode,
    /// δ_max reset on the adhesive branch (setting
    /// `reset liggghts|self_consistent|liggghts_linear_bug`; default liggghts).
    pub reset: ResetMode,
    /// Pair pressure of the multi-contact term (setting `pressure trace|lateral`; default trace).
    pub pressure: PressureMode,
    /// Multi-contact term on wall contacts (setting `mc_wall off|mirror`; default off).
    pub mc_wall: WallMode,
    /// Normal force of CDT rolling friction (setting `cdt_force elastic_actual|liggghts_virgin`;
    /// default elastic_actual).
    pub cdt_force: CdtForce,
    /// Tangential model (pair style keyword `tangential history|no_history|off`; default history).
    pub tangential: Tangential,
    /// Rolling model (pair style keyword `rolling_friction off|cdt|epsd2`; default off).
    pub rolling: Rolling,
    /// Tangential viscous damping (LIGGGHTS `tangential_damping`, default on).
    pub tangential_damping: bool,
    /// Clamp the total normal force at ≥ 0 (LIGGGHTS `limitForce`; default off).
    pub limit_force: bool,
    /// Keep the torsional component of the rolling torque, CDT or EPSD2 (LIGGGHTS
    /// `torsionTorque`; default off).
    pub torsion_torque: bool,
    /// Clamp the pair pressure P at ≥ 0 (default off: the formula is linear).
    pub clamp_pressure: bool,
    /// Contact area of the multi-contact term (default: Hertz).
    pub mc_area: AreaMode,
    /// Sum or average of the two traces in the pair pressure (default: the paper's sum).
    pub mc_combine: CombineMode,
    /// The particle volume of the stress (default: the sphere).
    pub mc_volume: VolumeMode,
}

impl Default for Options {
    fn default() -> Self {
        Options::DEFAULT
    }
}

impl Options {
    /// The decisions table of docs/model.md (tangential history, no rolling resistance).
    pub const DEFAULT: Options = Options {
        exponent: Exponent::ThreeHalves,
        k2_mode: K2Mode::Growing,
        reset: ResetMode::Liggghts,
        pressure: PressureMode::Trace,
        mc_wall: WallMode::Off,
        cdt_force: CdtForce::ElasticActual,
        tangential: Tangential::History,
        rolling: Rolling::Off,
        tangential_damping: true,
        limit_force: false,
        torsion_torque: false,
        clamp_pressure: false,
        mc_area: AreaMode::Hertz,
        mc_combine: CombineMode::Sum,
        mc_volume: VolumeMode::Sphere,
    };

    /// The options as their fifteen bytes (one per field, in declaration order).
    #[inline(always)]
    fn as_bytes(&self) -> &[u8; 15] {
        const _: () = assert!(std::mem::size_of::<Options>() == 15);
        // SAFETY: repr(C) struct of fifteen one-byte fields (repr(u8) enums and bools): size 15,
        // alignment 1, no padding, every byte initialised.
        unsafe { &*(self as *const Options as *const [u8; 15]) }
    }

    /// `self == other`, as one comparison of fifteen bytes (cheap enough for every contact).
    #[inline(always)]
    pub fn same_as(&self, other: &Options) -> bool {
        self.as_bytes() == other.as_bytes()
    }

    /// `self == other` for every option the normal part of a contact reads (all but `tangential`
    /// and `rolling`).
    #[inline(always)]
    pub fn same_normal_part(&self, other: &Options) -> bool {
        let (a, b) = (self.as_bytes(), other.as_bytes());
        a[..6] == b[..6] && a[8..] == b[8..]
    }

    /// [`Options::DEFAULT`] with CDT rolling friction.
    pub const DEFAULT_CDT: Options = Options {
        rolling: Rolling::Cdt,
        ..Options::DEFAULT
    };

    /// [`Options::DEFAULT`] with EPSD2 rolling friction.
    pub const DEFAULT_EPSD2: Options = Options {
        rolling: Rolling::Epsd2,
        ..Options::DEFAULT
    };
}

impl Options {
    /// One line naming every option (`field=value`, the law's table
    /// [`super::table::SETTINGS`]), printed by every run so that a curve can be traced to its
    /// law.
    pub fn describe(&self) -> String {
        super::table::describe_options(self)
    }
}

impl VolumeMode {
    /// The deck's name of the mode (`mc_volume NAME`).
    pub fn name(self) -> &'static str {
        super::table::MC_VOLUME.name_of(self as u8)
    }
}

/// Per-atom-type elastic properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// `youngsModulus`, Pa, > 0.
    pub youngs_modulus: f64,
    /// `poissonsRatio`, in [0, 0.5] (as LIGGGHTS).
    pub poissons_ratio: f64,
}

/// Per-type-pair coefficients of the contact law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairCoefficients {
    /// `coefficientRestitution` e, in (0.05, 1].
    pub coefficient_restitution: f64,
    /// `coefficientFriction` μ (sliding), ≥ 0.
    pub coefficient_friction: f64,
    /// `coefficientRollingFriction` μ_r, ≥ 0.
    pub coefficient_rolling_friction: f64,
    /// `UnloadingStiffness` k2/k1, ≥ 1 (1: purely elastic).
    pub unloading_stiffness: f64,
    /// `coefficientAdhesionStiffness` kc/k1, ≥ 0.
    pub adhesion_stiffness: f64,
    /// `coefficientPlasticityDepth` φ_f, in (0, 1).
    pub plasticity_depth: f64,
    /// `pullOffForce` F0, N (attraction if < 0).
    pub pull_off_force: f64,
    /// `multicontactPrefactor` β, ≥ 0.
    pub multicontact_prefactor: f64,
    /// `LoadingStiffness` k1, N/m: required (> 0) for the linear exponent, must be 0 otherwise.
    pub loading_stiffness: f64,
}

impl PairCoefficients {
    /// Elastic Hertz–Mindlin pair (k2 = k1, no adhesion, β = 0) with the given restitution and friction.
    pub fn hertz(coefficient_restitution: f64, coefficient_friction: f64) -> Self {
        PairCoefficients {
            coefficient_restitution,
            coefficient_friction,
            coefficient_rolling_friction: 0.0,
            unloading_stiffness: 1.0,
            adhesion_stiffness: 0.0,
            plasticity_depth: 0.5,
            pull_off_force: 0.0,
            multicontact_prefactor: 0.0,
            loading_stiffness: 0.0,
        }
    }
}

/// A parameter outside its allowed range, NaN or infinite.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The LIGGGHTS / material-file name of the parameter.
    pub name: &'static str,
    /// The offending value.
    pub value: f64,
    /// The allowed range, in words.
    pub allowed: Cow<'static, str>,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter {} = {} is out of range: allowed {}",
            self.name, self.value, self.allowed
        )
    }
}

impl std::error::Error for ParamError {}

impl Material {
    /// Check every field against the law's table ([`super::table::MATERIAL_PARAMS`]); the
    /// error names the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        super::table::check_material(self)
    }
}

impl PairCoefficients {
    /// Check every field against the law's table ([`super::table::PAIR_PARAMS`]) for the
    /// given exponent; the error names the first bad one.
    pub fn validate(&self, exponent: Exponent) -> Result<(), ParamError> {
        super::table::check_pair(self, exponent)
    }
}
