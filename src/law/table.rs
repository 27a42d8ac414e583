//! The one table of the law's parameters: for each, the LIGGGHTS name that the deck's
//! `fix property/global`, the material files, `mcdem deck-include` and the error messages use,
//! its SI unit, allowed range, default and meaning, and the field of [`Material`] or
//! [`PairCoefficients`] it sets; and of the settings of a model chain ([`SETTINGS`]: the
//! law's [`Options`], the multi-contact evaluation, the wall's geometry), each with its values
//! and their meaning, its default and the models it applies to. Readers (the deck, the
//! material files, the CLI, `mcdem deck-include`, the C ABI and through it the LIGGGHTS
//! plugin) look names up here; they keep no list of their own.

use std::fmt;

use super::params::{
    AreaMode, CdtForce, CombineMode, Exponent, K2Mode, Material, Options, PairCoefficients,
    ParamError, PressureMode, ResetMode, Rolling, Tangential, VolumeMode, WallMode,
};
use super::sweep::{EvalMode, Evaluation};

/// When a deck must give a pair coefficient (the deck reader maps it to the pair style's
/// models; the material files follow [`Param::default`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Need {
    /// Always.
    Always,
    /// With a tangential model, or the mcdem normal model.
    Friction,
    /// With a rolling model.
    Rolling,
    /// With the mcdem normal model.
    Mcdem,
    /// Never: the default stands where it is not given (the mcdem normal model reads it).
    Optional,
    /// With the linear overlap exponent (and then only).
    LinearExponent,
}

/// One parameter: name, unit, range, default, meaning, and where it lives.
#[derive(Clone, Copy)]
pub struct Param<T> {
    /// The LIGGGHTS global-property name (`youngsModulus`, …).
    pub name: &'static str,
    /// The symbol of docs/model.md (`E`, `k2/k1`, …).
    pub symbol: &'static str,
    /// SI unit ("1" for a ratio).
    pub unit: &'static str,
    /// The allowed range, in words, as error messages say it.
    pub allowed: &'static str,
    /// Whether a value lies in the range (finite values only reach it).
    pub ok: fn(f64) -> bool,
    /// The value a material file or a deck may leave out; None: required.
    pub default: Option<f64>,
    /// When a deck must give it.
    pub need: Need,
    /// What it is.
    pub description: &'static str,
    /// The field's value.
    pub get: fn(&T) -> f64,
    /// Set the field.
    pub set: fn(&mut T, f64),
}

impl<T> Param<T> {
    /// Check `value` (finite and in the range); the error names the parameter and the range.
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        if value.is_finite() && (self.ok)(value) {
            Ok(())
        } else {
            Err(ParamError {
                name: self.name,
                value,
                allowed: self.allowed.into(),
            })
        }
    }

    /// Its row of the reference (docs/parameters.md, [`reference`]).
    fn reference_row(&self) -> String {
        let need = match self.need {
            Need::Always => "always",
            Need::Friction => "with a tangential model or model mcdem",
            Need::Rolling => "with a rolling model",
            Need::Mcdem => "with model mcdem",
            Need::Optional => "never (model mcdem reads it)",
            Need::LinearExponent => "with overlap_exponent 1",
        };
        let default = self
            .default
            .map_or("required".to_string(), |v| v.to_string());
        format!(
            "| `{}` | {} | {} | {} | {default} | {need} | {} |\n",
            self.name,
            self.symbol,
            self.unit,
            self.allowed.replace('|', "\\|"),
            self.description
        )
    }
}

/// A table row: name, symbol, unit, allowed range (in words, and as a test), default, when a
/// deck needs it, the struct field, description.
macro_rules! row {
    ($name:literal, $symbol:literal, $unit:literal, $allowed:literal, $ok:expr, $default:expr,
     $need:ident, $field:ident, $description:literal) => {
        Param {
            name: $name,
            symbol: $symbol,
            unit: $unit,
            allowed: $allowed,
            ok: $ok,
            default: $default,
            need: Need::$need,
            description: $description,
            get: |x| x.$field,
            set: |x, v| x.$field = v,
        }
    };
}

/// The per-atom-type elastic properties, in deck order. ν in [0, 0.5] as LIGGGHTS 3.8 ("0 <=
/// poissonsRatio <= 0.5 required"): ν = 0.5 (an incompressible solid) leaves every Hertz/Hooke
/// constant finite, E* = E/(1 − ν²) and G* = E/(2(2 − ν)(1 + ν)) included; nothing in the law
/// divides by 1 − 2ν.
#[rustfmt::skip]
pub const MATERIAL_PARAMS: [Param<Material>; 2] = [
    row!("youngsModulus", "E", "Pa", "> 0 Pa", |v| v > 0.0, None, Always, youngs_modulus, "Young's modulus"),
    row!("poissonsRatio", "ν", "1", "[0, 0.5]", |v| (0.0..=0.5).contains(&v), None, Always, poissons_ratio, "Poisson's ratio"),
];

/// The per-type-pair coefficients, in deck order (the order `mcdem deck-include` writes).
/// `LoadingStiffness`'s range is the 3/2 exponent's; [`check_pair`] holds the linear one's.
#[rustfmt::skip]
pub const PAIR_PARAMS: [Param<PairCoefficients>; 9] = [
    row!("coefficientRestitution", "e", "1", "(0.05, 1]", |v| v > 0.05 && v <= 1.0, None, Always,
         coefficient_restitution, "coefficient of restitution (sets the normal damping)"),
    row!("coefficientFriction", "μ", "1", ">= 0", |v| v >= 0.0, None, Friction,
         coefficient_friction, "sliding friction coefficient (Coulomb limit of the tangential force)"),
    row!("coefficientRollingFriction", "μ_r", "1", ">= 0", |v| v >= 0.0, Some(0.0), Rolling,
         coefficient_rolling_friction, "rolling friction coefficient (limit of the rolling torque)"),
    row!("UnloadingStiffness", "k2/k1", "1", ">= 1 (k2/k1)", |v| v >= 1.0, Some(1.0), Mcdem,
         unloading_stiffness, "unloading over loading stiffness (1: purely elastic)"),
    row!("coefficientAdhesionStiffness", "kc/k1", "1", ">= 0 (kc/k1)", |v| v >= 0.0, Some(0.0), Mcdem,
         adhesion_stiffness, "adhesion over loading stiffness"),
    row!("coefficientPlasticityDepth", "φ_f", "1", "(0, 1)", |v| v > 0.0 && v < 1.0, Some(0.5), Mcdem,
         plasticity_depth, "plasticity depth: the fraction of the largest overlap where k2 saturates"),
    row!("multicontactPrefactor", "β", "1", ">= 0", |v| v >= 0.0, Some(0.0), Mcdem,
         multicontact_prefactor, "prefactor of the multi-contact term β·ν·A·P (0: the pairwise law)"),
    row!("pullOffForce", "F0", "N", "finite (N)", |_| true, Some(0.0), Optional,
         pull_off_force, "pull-off force offset (attraction if < 0)"),
    row!("LoadingStiffness", "k1", "N/m", "0 (k1 = 4/3 E* sqrt(R*) is derived for the exponent 3/2)",
         |v| v == 0.0, Some(0.0), LinearExponent,
         loading_stiffness, "loading stiffness k1, given for the linear exponent only"),
];

/// The entry named `name`, if the table has one.
pub fn pair_param(name: &str) -> Option<&'static Param<PairCoefficients>> {
    PAIR_PARAMS.iter().find(|p| p.name == name)
}

/// The entry named `name`, if the table has one.
pub fn material_param(name: &str) -> Option<&'static Param<Material>> {
    MATERIAL_PARAMS.iter().find(|p| p.name == name)
}

/// Check every pair coefficient in table order, `LoadingStiffness` against the exponent's
/// range; the error names the first bad one.
pub fn check_pair(c: &PairCoefficients, exponent: Exponent) -> Result<(), ParamError> {
    for p in &PAIR_PARAMS {
        let v = (p.get)(c);
        if p.need == Need::LinearExponent && exponent == Exponent::Linear {
            Param {
                allowed: "> 0 N/m (required by the linear exponent)",
                ok: |v| v > 0.0,
                ..*p
            }
            .check(v)?;
        } else {
            p.check(v)?;
        }
    }
    Ok(())
}

/// Check both material parameters in table order; the error names the first bad one.
pub fn check_material(m: &Material) -> Result<(), ParamError> {
    MATERIAL_PARAMS.iter().try_for_each(|p| p.check((p.get)(m)))
}

/// `youngsModulus` (`mcdem deck-include` may write it as a scaled variable).
pub const YOUNGS_MODULUS: &Param<Material> = &MATERIAL_PARAMS[0];

/// `multicontactPrefactor` β (`mcdem deck-include --beta-variable`, `mcdem contact --beta`).
pub const MULTICONTACT_PREFACTOR: &Param<PairCoefficients> = &PAIR_PARAMS[6];

/// `characteristicVelocity` v_c of `model hooke` (a scalar global property, m/s).
pub const CHARACTERISTIC_VELOCITY: Param<f64> = Param {
    name: "characteristicVelocity",
    symbol: "v_c",
    unit: "m/s",
    allowed: "> 0 m/s (model hooke)",
    ok: |v| v > 0.0,
    default: None,
    need: Need::Always,
    description: "characteristic impact velocity of model hooke (sets its spring constant)",
    get: |x| *x,
    set: |x, v| *x = v,
};

// ------------------------------------------------------------------------------------------
// The settings: the law's options and the model chain's other keywords.
// ------------------------------------------------------------------------------------------

/// One named value of a setting.
#[derive(Clone, Copy, Debug)]
pub struct Choice {
    /// The deck's word (`growing`, `3/2`, …).
    pub name: &'static str,
    /// The value's code: the `repr(u8)` discriminant of the option's enum (the C enum's
    /// value), 0/1 for a switch. Aliases share a code; the first name of a code is the one
    /// the law writes.
    pub code: u8,
    /// What it means.
    pub meaning: &'static str,
}

/// What a setting's value may be.
#[derive(Clone, Copy, Debug)]
pub enum Values {
    /// One of a fixed list of names.
    Choice(&'static [Choice]),
    /// A switch: `on`/`yes` (code 1) or `off`/`no` (code 0).
    OnOff,
    /// A number; `integer`: a whole number in 1..=`Evaluation::MAX_SWEEPS_LIMIT`.
    Number {
        /// The allowed range in words (as the error messages say it).
        allowed: &'static str,
        /// Whole numbers only (checked when the value is read).
        integer: bool,
    },
}

/// Where a setting's value goes.
#[derive(Clone, Copy)]
pub enum Target {
    /// A field of [`Options`]; the rows of these come first, in the field order of `Options`
    /// (and of the C struct `mcdem_options`, which has the same fields in the same order).
    Option {
        /// The field's code.
        get: fn(&Options) -> u8,
        /// Set the field from a code of the row's values.
        set: fn(&mut Options, u8),
    },
    /// The time evaluation of the multi-contact term ([`Evaluation`]): the code or the number.
    Evaluation(fn(&mut Evaluation, f64)),
    /// The wall's geometry (not the law; the deck reader and the plugin implement it).
    Geometry,
}

/// How a deck gives a setting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Given {
    /// `KEYWORD VALUE` after the model keywords of `pair_style gran` / `fix wall/gran`.
    Setting,
    /// By the model chain's own keyword (`tangential history`, `rolling_friction cdt`).
    Model,
}

/// The normal models a setting belongs to (a bit mask of `MODEL_*`).
pub type Models = u8;
/// `model mcdem`.
pub const MODEL_MCDEM: Models = 1;
/// `model hertz`.
pub const MODEL_HERTZ: Models = 2;
/// `model hooke`.
pub const MODEL_HOOKE: Models = 4;
const ALL_MODELS: Models = MODEL_MCDEM | MODEL_HERTZ | MODEL_HOOKE;

/// One setting: name, values with their meaning, default, where it applies, meaning.
#[derive(Clone, Copy)]
pub struct Setting {
    /// The deck's keyword (`k2_mode`, `limitForce`, …).
    pub name: &'static str,
    /// The name in the law's option line ([`Options::describe`]) and the field of [`Options`]
    /// / `mcdem_options` (`k2_mode`, `limit_force`, …).
    pub field: &'static str,
    /// The values it takes.
    pub values: Values,
    /// The default value, as the deck writes it.
    pub default: &'static str,
    /// The normal models that accept it.
    pub models: Models,
    /// How a deck gives it.
    pub given: Given,
    /// Whether the LIGGGHTS plugin implements it (else it refuses any value but the default).
    pub plugin: bool,
    /// Where the value goes.
    pub target: Target,
    /// What it is.
    pub description: &'static str,
}

/// A setting's value the setting does not take, or a name no setting has.
#[derive(Clone, Debug, PartialEq)]
pub struct SettingError {
    /// The keyword.
    pub name: String,
    /// The value given.
    pub value: String,
    /// What it may be, in words.
    pub allowed: String,
}

impl fmt::Display for SettingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} '{}': the value must be {}",
            self.name, self.value, self.allowed
        )
    }
}

impl std::error::Error for SettingError {}

/// What a setting's value reads as.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// The code of a choice or a switch.
    Code(u8),
    /// A number.
    Number(f64),
}

const ON_OFF: &[Choice] = &[
    Choice {
        name: "on",
        code: 1,
        meaning: "on",
    },
    Choice {
        name: "off",
        code: 0,
        meaning: "off",
    },
    Choice {
        name: "yes",
        code: 1,
        meaning: "on",
    },
    Choice {
        name: "no",
        code: 0,
        meaning: "off",
    },
];

impl Setting {
    /// The names it takes (aliases included), or None for a number.
    pub fn choices(&self) -> Option<&'static [Choice]> {
        match self.values {
            Values::Choice(c) => Some(c),
            Values::OnOff => Some(ON_OFF),
            Values::Number { .. } => None,
        }
    }

    /// The allowed values in words: `growing|constant`, `on or off`, a range.
    pub fn allowed(&self) -> String {
        match self.values {
            Values::Choice(c) => {
                let names: Vec<&str> = c.iter().map(|c| c.name).collect();
                format!("one of {}", names.join("|"))
            }
            Values::OnOff => "on or off".into(),
            Values::Number { allowed, .. } => allowed.into(),
        }
    }

    /// The value `value` as this setting reads it; the error names the setting and what it
    /// takes.
    pub fn parse(&self, value: &str) -> Result<Value, SettingError> {
        let bad = |allowed: String| SettingError {
            name: self.name.into(),
            value: value.into(),
            allowed,
        };
        match self.values {
            Values::Number { allowed, integer } => {
                let v: f64 = value.parse().map_err(|_| bad("a number".into()))?;
                let whole =
                    v >= 1.0 && v <= Evaluation::MAX_SWEEPS_LIMIT as f64 && v.fract() == 0.0;
                if integer && !whole {
                    return Err(bad(allowed.into()));
                }
                Ok(Value::Number(v))
            }
            _ => self
                .choices()
                .unwrap_or_default()
                .iter()
                .find(|c| c.name == value)
                .map(|c| Value::Code(c.code))
                .ok_or_else(|| bad(self.allowed())),
        }
    }

    /// The name the law writes for `code` (the first choice with it).
    pub fn name_of(&self, code: u8) -> &'static str {
        self.choices()
            .unwrap_or_default()
            .iter()
            .find(|c| c.code == code)
            .map_or("?", |c| c.name)
    }

    /// Set this option in `options` from the deck's `value` (the settings of the evaluation
    /// and the geometry are only checked here).
    pub fn apply(&self, options: &mut Options, value: &str) -> Result<(), SettingError> {
        let v = self.parse(value)?;
        if let (Target::Option { set, .. }, Value::Code(c)) = (self.target, v) {
            set(options, c);
        }
        Ok(())
    }

    /// Set this evaluation setting in `evaluation` from the deck's `value` (the others are
    /// only checked here).
    pub fn apply_evaluation(
        &self,
        evaluation: &mut Evaluation,
        value: &str,
    ) -> Result<(), SettingError> {
        let v = self.parse(value)?;
        if let Target::Evaluation(set) = self.target {
            set(
                evaluation,
                match v {
                    Value::Code(c) => c as f64,
                    Value::Number(x) => x,
                },
            );
        }
        Ok(())
    }

    /// The code of this option in `options` (None for the other settings).
    pub fn code(&self, options: &Options) -> Option<u8> {
        match self.target {
            Target::Option { get, .. } => Some(get(options)),
            _ => None,
        }
    }
}

/// An option row: the field of [`Options`] and its choices, `(name, Variant, meaning)`, the
/// first of a variant the one the law writes.
macro_rules! option {
    (@row $name:literal, $field:ident, $given:ident, $models:expr, $default:literal, $values:expr,
     $set:expr, $description:literal) => {
        Setting {
            name: $name,
            field: stringify!($field),
            values: $values,
            default: $default,
            models: $models,
            given: Given::$given,
            plugin: true,
            target: Target::Option {
                get: |o| o.$field as u8,
                set: $set,
            },
            description: $description,
        }
    };
    ($name:literal, $field:ident, $given:ident, $models:expr, $default:literal,
     [$(($choice:literal, $variant:expr, $meaning:literal)),+ $(,)?], $description:literal) => {
        option!(@row $name, $field, $given, $models, $default,
                Values::Choice(&[$(Choice { name: $choice, code: $variant as u8, meaning: $meaning }),+]),
                |o, c| { $(if c == $variant as u8 { o.$field = $variant; })+ }, $description)
    };
    ($name:literal, $field:ident, $models:expr, $default:literal, on_off, $description:literal) => {
        option!(@row $name, $field, Setting, $models, $default, Values::OnOff,
                |o, c| o.$field = c == 1, $description)
    };
}

/// An evaluation row (`mc_eval` and the sweep parameters; `mcdem run` only).
macro_rules! evaluation {
    ($name:literal, $values:expr, $default:literal, $set:expr, $description:literal) => {
        Setting {
            name: $name,
            field: $name,
            values: $values,
            default: $default,
            models: MODEL_MCDEM,
            given: Given::Setting,
            plugin: false,
            target: Target::Evaluation($set),
            description: $description,
        }
    };
}

/// Number of rows of [`SETTINGS`] that are fields of [`Options`] (the first ones).
pub const OPTION_COUNT: usize = 15;

/// Every setting of a model chain: first the fields of [`Options`] in their order, then the
/// evaluation of the multi-contact term, then the wall's geometry.
#[rustfmt::skip]
pub const SETTINGS: [Setting; OPTION_COUNT + 6] = [
    option!("overlap_exponent", exponent, Setting, MODEL_MCDEM, "3/2", [
        ("3/2", Exponent::ThreeHalves, "n = 3/2: the paper's law, stiffnesses in N·m^-3/2"),
        ("1.5", Exponent::ThreeHalves, "the same as 3/2"),
        ("1", Exponent::Linear, "n = 1: LIGGGHTS luding, stiffnesses in N/m (LoadingStiffness required)"),
    ], "overlap exponent n of the hysteretic law (docs/model.md §4)"),
    option!("k2_mode", k2_mode, Setting, MODEL_MCDEM, "growing", [
        ("growing", K2Mode::Growing, "k2* grows from k1 to k2 with δ_max/δ*_max (Eq. 10)"),
        ("constant", K2Mode::Constant, "k2* = k2 (Eq. 17, LIGGGHTS edinburgh fixKc on)"),
    ], "dependence of the unloading coefficient k2* on the largest overlap"),
    option!("reset", reset, Setting, MODEL_MCDEM, "liggghts", [
        ("liggghts", ResetMode::Liggghts, "δ_max = ((k2*+kc)/(k2*−k1))^(1/n)·δ with the pre-reset k2*"),
        ("self_consistent", ResetMode::SelfConsistent, "δ_max whose un/reloading branch passes through the current point"),
        ("liggghts_linear_bug", ResetMode::LiggghtsLinearBug, "(k2*+kc)/(k2*−k1)·δ without the exponent: LIGGGHTS edinburgh (a bug for n ≠ 1)"),
    ], "how δ_max is lowered on the adhesive branch (Eq. 16)"),
    option!("pressure", pressure, Setting, MODEL_MCDEM, "trace", [
        ("trace", PressureMode::Trace, "P = (T_i + T_j)/3 (Eq. 20)"),
        ("lateral", PressureMode::Lateral, "P = tr σ̄ − e_n·σ̄·e_n, σ̄ = (σ_i + σ_j)/2 (Eq. 24)"),
    ], "pair pressure P of the multi-contact term"),
    option!("mc_wall", mc_wall, Setting, MODEL_MCDEM, "off", [
        ("off", WallMode::Off, "no multi-contact term on wall contacts (they still count in T_i)"),
        ("mirror", WallMode::Mirror, "the wall acts as a mirror particle in the same stress state: P = 2T_i/3"),
    ], "multi-contact term on particle–wall contacts"),
    option!("cdt_force", cdt_force, Setting, MODEL_MCDEM, "elastic_actual", [
        ("elastic_actual", CdtForce::ElasticActual, "max(0, F_hys + F0 + F_mc)"),
        ("liggghts_virgin", CdtForce::LiggghtsVirgin, "k1·δ^n, the virgin-loading force (LIGGGHTS luding)"),
    ], "normal force of CDT rolling friction (docs/model.md §8)"),
    option!("tangential", tangential, Model, ALL_MODELS, "history", [
        ("history", Tangential::History, "LIGGGHTS tangential history: spring with a Coulomb limit"),
        ("no_history", Tangential::NoHistory, "LIGGGHTS tangential no_history: viscous with a Coulomb limit"),
        ("off", Tangential::Off, "no tangential force"),
    ], "tangential model (docs/model.md §7)"),
    option!("rolling_friction", rolling, Model, ALL_MODELS, "off", [
        ("off", Rolling::Off, "no rolling resistance"),
        ("cdt", Rolling::Cdt, "constant directional torque (LIGGGHTS rolling_friction cdt)"),
        ("epsd2", Rolling::Epsd2, "elastic–plastic spring torque k_r = k_t·R*², the CDT torque its limit (needs tangential history)"),
    ], "rolling model (docs/model.md §8)"),
    option!("tangential_damping", tangential_damping, ALL_MODELS, "on", on_off,
            "tangential viscous damping (LIGGGHTS tangential_damping)"),
    option!("limitForce", limit_force, ALL_MODELS, "off", on_off,
            "clamp the total normal force at >= 0 (LIGGGHTS limitForce)"),
    option!("torsionTorque", torsion_torque, ALL_MODELS, "off", on_off,
            "keep the torsional part of the rolling torque, CDT or EPSD2 (LIGGGHTS torsionTorque)"),
    option!("clamp_pressure", clamp_pressure, MODEL_MCDEM, "off", on_off,
            "clamp the pair pressure P at >= 0 (off: the formula is linear)"),
    option!("mc_area", mc_area, Setting, MODEL_MCDEM, "hertz", [
        ("hertz", AreaMode::Hertz, "A = π R* δ, the Hertz contact area (Eq. 19)"),
        ("lens", AreaMode::Lens, "A = π a², a the radius of the undeformed spheres' intersection circle"),
    ], "contact area A of the multi-contact term"),
    option!("mc_combine", mc_combine, Setting, MODEL_MCDEM, "sum", [
        ("sum", CombineMode::Sum, "P = (T_i + T_j)/3, the paper's sum of the two mean pressures"),
        ("average", CombineMode::Average, "P = (T_i + T_j)/6, their average"),
    ], "how the two traces combine into the pair pressure"),
    option!("mc_volume", mc_volume, Setting, MODEL_MCDEM, "sphere", [
        ("sphere", VolumeMode::Sphere, "V_i = 4/3 π R_i³"),
        ("lens", VolumeMode::Lens, "the sphere minus half of each cap cut off by its contact planes"),
        ("local", VolumeMode::Local, "the sphere over a local solid fraction from the contacts' branch lengths"),
    ], "particle volume V_i of the stress T_i = S_i/V_i (docs/model.md §5)"),
    evaluation!("mc_eval", Values::Choice(&[
        Choice { name: "lagged", code: EvalMode::Lagged as u8, meaning: "the previous step's traces (Eq. 23)" },
        Choice { name: "consistent", code: EvalMode::Consistent as u8, meaning: "the step's own traces, by Jacobi sweeps (docs/model.md §11.3)" },
    ]), "lagged", |e, c| e.mode = if c == 1.0 { EvalMode::Consistent } else { EvalMode::Lagged },
        "time evaluation of the multi-contact term"),
    evaluation!("mc_tol", Values::Number { allowed: "[1e-15, 1e-3]", integer: false }, "1e-10",
        |e, v| e.tolerance = v, "relative tolerance of the consistent sweeps"),
    evaluation!("mc_sweeps", Values::Number { allowed: "an integer in 1..=1000", integer: true }, "20",
        |e, v| e.max_sweeps = v as u32, "most sweeps of one force evaluation, k_max"),
    evaluation!("mc_relax", Values::Number { allowed: "(0, 2)", integer: false }, "1",
        |e, v| e.relaxation = v, "relaxation factor ω_r of the sweeps"),
    evaluation!("mc_floor", Values::Number { allowed: ">= 0 Pa", integer: false }, "1",
        |e, v| e.trace_floor = v, "trace scale T_floor below which the sweep tolerance is absolute, Pa"),
    Setting {
        name: "one_sided",
        field: "one_sided",
        values: Values::OnOff,
        default: "off",
        models: MODEL_MCDEM,
        given: Given::Setting,
        plugin: true,
        target: Target::Geometry,
        description: "mirror a flat mesh wall's contacts to its front side (docs/compaction.md \"One-sided plates\"); mesh walls only",
    },
];

/// The setting named `name` (the deck's keyword), if there is one.
pub fn setting(name: &str) -> Option<&'static Setting> {
    SETTINGS.iter().find(|s| s.name == name)
}

/// The deck keywords a normal model accepts after its model keywords, in table order.
pub fn settings_of(model: Models) -> impl Iterator<Item = &'static Setting> {
    SETTINGS
        .iter()
        .filter(move |s| s.given == Given::Setting && s.models & model != 0)
}

/// `overlap_exponent` (model hooke is linear).
pub const OVERLAP_EXPONENT: &Setting = &SETTINGS[0];
/// `k2_mode` (`mcdem contact --k2-mode`).
pub const K2_MODE: &Setting = &SETTINGS[1];
/// `reset` (`mcdem contact --reset`).
pub const RESET: &Setting = &SETTINGS[2];
/// `tangential` (the model chain's tangential model).
pub const TANGENTIAL: &Setting = &SETTINGS[6];
/// `rolling_friction` (the model chain's rolling model).
pub const ROLLING: &Setting = &SETTINGS[7];
/// `mc_volume` (its names in messages).
pub const MC_VOLUME: &Setting = &SETTINGS[OPTION_COUNT - 1];
/// `mc_eval`.
pub const MC_EVAL: &Setting = &SETTINGS[OPTION_COUNT];
/// `mc_tol`.
pub const MC_TOL: &Setting = &SETTINGS[OPTION_COUNT + 1];
/// `mc_sweeps`.
pub const MC_SWEEPS: &Setting = &SETTINGS[OPTION_COUNT + 2];
/// `mc_relax`.
pub const MC_RELAX: &Setting = &SETTINGS[OPTION_COUNT + 3];
/// `mc_floor`.
pub const MC_FLOOR: &Setting = &SETTINGS[OPTION_COUNT + 4];
/// `one_sided` (the wall's geometry).
pub const ONE_SIDED: &Setting = &SETTINGS[OPTION_COUNT + 5];

/// The option line of the law: `field=value` for every field of `options`, in table order.
pub fn describe_options(options: &Options) -> String {
    SETTINGS[..OPTION_COUNT]
        .iter()
        .map(|s| format!("{}={}", s.field, s.name_of(s.code(options).unwrap_or(0))))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The parameter and settings reference (docs/parameters.md), written from the table.
pub fn reference() -> String {
    let mut out = String::from(
        "# Parameters and settings\n\n\
         Generated from the law's table (`src/law/table.rs`) by `law::table::reference`; \
         `tests/house.rs` checks that this file is current (regenerate with \
         `MCDEM_BLESS=1 cargo test --test house`). The deck reader, the material files, \
         `mcdem contact`, `mcdem deck-include` and, through the C ABI (`mcdem_parameter_describe`, \
         `mcdem_setting_describe`, `mcdem_option_set`), the LIGGGHTS plugin read these rows.\n\n\
         ## Parameters\n\n\
         Per atom type (`fix ID all property/global NAME peratomtype v1 v2 ...`) or per type pair \
         (`... peratomtypepair N v11 v12 ...`); the same names in a material file.\n\n\
         | name | symbol | unit | allowed | default | a deck needs it | description |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for p in &MATERIAL_PARAMS {
        out += &p.reference_row();
    }
    for p in &PAIR_PARAMS {
        out += &p.reference_row();
    }
    let v = &CHARACTERISTIC_VELOCITY;
    out += &format!(
        "\nModel hooke also reads the scalar `{}` ({}, {}, {}): {}.\n",
        v.name, v.symbol, v.unit, v.allowed, v.description
    );
    out += "\n## Settings\n\n\
            After the model keywords of `pair_style gran` or `fix wall/gran` (`KEYWORD VALUE`), \
            except `tangential` and `rolling_friction`, which are the model chain's own keywords. \
            The option line every run prints (`exponent=3/2 k2_mode=growing ...`) names the \
            options by their field.\n\n\
            | keyword | field | models | default | LIGGGHTS plugin | description |\n\
            |---|---|---|---|---|---|\n";
    for s in &SETTINGS {
        let models: Vec<&str> = [
            (MODEL_MCDEM, "mcdem"),
            (MODEL_HERTZ, "hertz"),
            (MODEL_HOOKE, "hooke"),
        ]
        .iter()
        .filter(|(bit, _)| s.models & bit != 0)
        .map(|(_, name)| *name)
        .collect();
        out += &format!(
            "| `{}` | `{}` | {} | `{}` | {} | {} |\n",
            s.name,
            s.field,
            models.join(", "),
            s.default,
            if s.plugin { "yes" } else { "default only" },
            s.description
        );
    }
    out += "\n### Values\n\n";
    for s in &SETTINGS {
        out += &format!("- `{}`: ", s.name);
        match s.values {
            Values::Choice(choices) => {
                out += "\n";
                for c in choices {
                    out += &format!("  - `{}`: {}\n", c.name, c.meaning);
                }
            }
            Values::OnOff => out += "`on` or `off` (`yes`, `no`)\n",
            Values::Number { allowed, .. } => out += &format!("a number, {allowed}\n"),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ranges_at_their_bounds() {
        let pair = |name: &str, v: f64, exponent| {
            let mut c = PairCoefficients::hertz(0.5, 0.5);
            c.loading_stiffness = if exponent == Exponent::Linear {
                1e3
            } else {
                0.0
            };
            let p = PAIR_PARAMS.iter().find(|p| p.name == name).unwrap();
            (p.set)(&mut c, v);
            check_pair(&c, exponent).is_ok()
        };
        let e = Exponent::ThreeHalves;
        assert!(!pair("coefficientRestitution", 0.05, e) && pair("coefficientRestitution", 1.0, e));
        assert!(!pair("UnloadingStiffness", 0.99, e) && pair("UnloadingStiffness", 1.0, e));
        assert!(!pair("coefficientPlasticityDepth", 1.0, e));
        assert!(!pair("multicontactPrefactor", -0.1, e) && !pair("pullOffForce", f64::NAN, e));
        assert!(
            !pair("LoadingStiffness", 1e3, e) && !pair("LoadingStiffness", 0.0, Exponent::Linear)
        );
        let nu = |v| {
            check_material(&Material {
                youngs_modulus: 1e9,
                poissons_ratio: v,
            })
            .is_ok()
        };
        assert!(nu(0.0) && nu(0.5) && !nu(0.51) && !nu(-0.01));
    }

    #[test]
    fn the_defaults_are_the_elastic_pair() {
        let hertz = PairCoefficients::hertz(0.5, 0.5);
        for p in &PAIR_PARAMS {
            if let Some(d) = p.default {
                assert_eq!((p.get)(&hertz), d, "{}", p.name);
            }
        }
    }

    #[test]
    fn the_option_line_of_the_defaults() {
        assert_eq!(
            Options::DEFAULT.describe(),
            "exponent=3/2 k2_mode=growing reset=liggghts pressure=trace mc_wall=off \
             cdt_force=elastic_actual tangential=history rolling=off tangential_damping=on \
             limit_force=off torsion_torque=off clamp_pressure=off mc_area=hertz mc_combine=sum \
             mc_volume=sphere"
        );
    }

    /// Every option row sets its own field: each value's code read back, the other fields
    /// untouched; the defaults are `Options::DEFAULT`'s; every default reads.
    #[test]
    fn every_setting_round_trips() {
        for (k, row) in SETTINGS.iter().enumerate() {
            assert!(row.parse(row.default).is_ok(), "{}", row.name);
            let Target::Option { get, .. } = row.target else {
                assert!(k >= OPTION_COUNT, "{}", row.name);
                continue;
            };
            assert!(k < OPTION_COUNT, "{}", row.name);
            assert_eq!(row.name_of(get(&Options::DEFAULT)), row.default);
            for c in row.choices().unwrap() {
                let mut o = Options::DEFAULT;
                row.apply(&mut o, c.name).unwrap();
                assert_eq!(get(&o), c.code, "{} {}", row.name, c.name);
                for other in &SETTINGS[..OPTION_COUNT] {
                    if other.name != row.name {
                        assert_eq!(other.code(&o), other.code(&Options::DEFAULT));
                    }
                }
            }
            let e = row.apply(&mut Options::default(), "sometimes").unwrap_err();
            assert!(e
                .to_string()
                .starts_with(&format!("{} 'sometimes': the value must be ", row.name)));
        }
        let e = MC_SWEEPS.parse("2.5").unwrap_err().to_string();
        assert_eq!(
            e,
            "mc_sweeps '2.5': the value must be an integer in 1..=1000"
        );
        assert_eq!(MC_TOL.parse("x").unwrap_err().allowed, "a number");
    }
}
