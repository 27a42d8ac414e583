//! The calibration case file (TOML): the deck, its fixed variables, the parameters to fit with
//! their bounds, the targets and the search settings. Every key is documented in
//! docs/calibrating.md; all quantities are SI (stresses in Pa, lengths in m).
//!
//! Relative paths (the deck, curve files) are taken from the current directory, as `mcdem run`
//! takes its deck.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::analysis::curve::{Curve, Table};
pub use crate::study::case::Ensemble;
use crate::study::case::RawEnsemble;

/// The mapping from a run's row to the x of a target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mapping {
    /// Engineering strain 1 − H/H0.
    StrainEng,
    /// True (logarithmic) strain ln(H0/H).
    StrainTrue,
    /// Current-height strain (H0 − H)/H (the study decks' `strain`).
    StrainCurrent,
    /// Die strain 1 − D_fill/D_nom for an experiment filled at relative density D_fill.
    StrainDie,
    /// Nominal relative density D_nom.
    DensityNominal,
    /// Relative density corrected for the contact lenses, D_corr.
    DensityCorrected,
}

/// Names accepted for `mapping`, in the order of [`Mapping`].
pub const MAPPINGS: [&str; 6] = [
    "strain_eng",
    "strain_true",
    "strain_current",
    "strain_die",
    "density_nominal",
    "density_corrected",
];

impl Mapping {
    /// The mapping named `s` (one of [`MAPPINGS`]); `None` for any other name.
    pub fn parse(s: &str) -> Option<Mapping> {
        Some(match s {
            "strain_eng" => Mapping::StrainEng,
            "strain_true" => Mapping::StrainTrue,
            "strain_current" => Mapping::StrainCurrent,
            "strain_die" => Mapping::StrainDie,
            "density_nominal" => Mapping::DensityNominal,
            "density_corrected" => Mapping::DensityCorrected,
            _ => return None,
        })
    }

    /// The name of the mapping in the case file (`mapping = "..."`).
    pub fn name(self) -> &'static str {
        MAPPINGS[self as usize]
    }

    /// Axis label of the mapped x.
    pub fn label(self) -> &'static str {
        match self {
            Mapping::StrainEng => "engineering strain 1 − H/H0",
            Mapping::StrainTrue => "true strain ln(H0/H)",
            Mapping::StrainCurrent => "strain (H0 − H)/H",
            Mapping::StrainDie => "die strain 1 − D_fill/D_nom",
            Mapping::DensityNominal => "nominal relative density D_nom",
            Mapping::DensityCorrected => "corrected relative density D_corr",
        }
    }
}

/// The simulated quantity a target gives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Top-plate stress, column `sigma_top_Pa`.
    SigmaTop,
    /// Mean pressure (σxx + σyy + σzz)/3, column `mean_pressure_Pa`.
    PMean,
}

/// Names accepted for a target's `y`, in the order of [`Quantity`].
pub const QUANTITIES: [&str; 2] = ["sigma_top", "p_mean"];

impl Quantity {
    /// The quantity named `s` (one of [`QUANTITIES`]); `None` for any other name.
    pub fn parse(s: &str) -> Option<Quantity> {
        match s {
            "sigma_top" => Some(Quantity::SigmaTop),
            "p_mean" => Some(Quantity::PMean),
            _ => None,
        }
    }

    /// The name of the quantity in the case file (`y = "..."`).
    pub fn name(self) -> &'static str {
        QUANTITIES[self as usize]
    }

    /// The run table's column.
    pub fn column(self) -> &'static str {
        match self {
            Quantity::SigmaTop => "sigma_top_Pa",
            Quantity::PMean => "mean_pressure_Pa",
        }
    }
}

/// How a parameter is searched.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear between the bounds (`scale = "linear"`, the default).
    Linear,
    /// Logarithmic between the bounds (`scale = "log"`; needs `lower > 0`).
    Log,
}

/// One fitted deck variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// The deck variable set to the parameter's value (letters, digits, `_`), distinct from `vars`.
    pub name: String,
    /// Lower bound (`lower`), in the variable's own unit; `lower < upper`, both finite.
    pub lower: f64,
    /// Upper bound (`upper`), in the variable's own unit.
    pub upper: f64,
    /// First guess (`start`), within the bounds; `None`: the search picks its own.
    pub start: Option<f64>,
    /// Linear or logarithmic search between the bounds (`scale`).
    pub scale: Scale,
}

impl Parameter {
    /// The value at unit coordinate t ∈ [0, 1] (linear or logarithmic between the bounds).
    pub fn value(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, 1.0);
        match self.scale {
            Scale::Linear => self.lower + t * (self.upper - self.lower),
            Scale::Log => self.lower * (self.upper / self.lower).powf(t),
        }
    }

    /// The unit coordinate of `x`.
    pub fn unit(&self, x: f64) -> f64 {
        match self.scale {
            Scale::Linear => (x - self.lower) / (self.upper - self.lower),
            Scale::Log => (x / self.lower).ln() / (self.upper / self.lower).ln(),
        }
    }

    /// The unit-coordinate width that corresponds to a relative change `rel` of the value at t
    /// (for a linear parameter near 0, at least `rel` × 1 % of the range).
    pub fn unit_tolerance(&self, t: f64, rel: f64) -> f64 {
        match self.scale {
            Scale::Linear => {
                let x = self.value(t).abs().max(0.01 * (self.upper - self.lower));
                rel * x / (self.upper - self.lower)
            }
            Scale::Log => rel / (self.upper / self.lower).ln(),
        }
    }
}

/// Which part of a target curve is fitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branch {
    /// Up to the largest x; runs: from the first row to the smallest plate distance.
    Loading,
    /// From the largest x to the end (x decreasing); runs: from the smallest plate distance to
    /// the end of the unloading.
    Unloading,
    /// Every row of the file (x must be monotonic); runs: the loading branch.
    All,
}

/// What a target is.
#[derive(Clone, Debug, PartialEq)]
pub enum TargetKind {
    /// One value at one x.
    Point {
        /// The x of the point, in the unit of the target's `mapping` (a strain or a relative
        /// density, dimensionless).
        x: f64,
        /// The target value, Pa (≠ 0).
        value: f64,
    },
    /// A curve read from a file, y already multiplied by `y_factor` (SI units).
    Curve {
        /// The curve file (`file`), as given (relative to the current directory).
        file: PathBuf,
        /// The curve's (x, y) rows after `branch`, `x_min`/`x_max`, `y_factor` and `noise`; y in
        /// Pa.
        curve: Curve,
    },
}

/// One target.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// Label in the outputs (`name`, default `targetN`), distinct among the targets.
    pub name: String,
    /// A point or a curve (`kind = "point"|"curve"`).
    pub kind: TargetKind,
    /// How a run's row maps to the target's x (`mapping`).
    pub mapping: Mapping,
    /// The simulated quantity compared with the target's y (`y`).
    pub y: Quantity,
    /// Weight w of the target in the objective J (`weight`, default 1), > 0.
    pub weight: f64,
    /// D_fill of the experiment (mapping `strain_die` only).
    pub fill_density: Option<f64>,
    /// The branch of the file and of the runs compared (`branch`, curves; points: loading).
    pub branch: Branch,
}

/// The search settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    /// Relative parameter tolerance (`search.tolerance`, default 1e-3), in (0, 0.5].
    pub tolerance: f64,
    /// Stop when every curve target has R² at least this (`search.r2_target`, default 0.999), in
    /// (0, 1]; 1: never.
    pub r2_target: f64,
    /// Stop when every point target has |e| at most this (`search.point_tolerance`, default 1e-3),
    /// in (0, 1].
    pub point_tolerance: f64,
    /// Budget of evaluations, sensitivity runs not included (`search.max_evaluations`, default 40),
    /// in 2..=10000.
    pub max_evaluations: usize,
    /// Evaluations run at the same time (`search.jobs`, default 2; `--jobs` overrides), in 1..=256.
    pub jobs: usize,
    /// Run each parameter at its two bounds after the search (`search.sensitivity`, default true).
    pub sensitivity: bool,
    /// The search method (`search.method`, default auto).
    pub method: Method,
}

/// The search method (`auto` picks from the parameters and targets).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Pick from the problem: `root` for one parameter and one point, `brent` for one parameter
    /// otherwise, `gauss-newton` or `nelder-mead` for several.
    Auto,
    /// Brent–Dekker root finding on the signed residual of one point target (`root`).
    Root,
    /// Brent's minimisation of J for one parameter (`brent`).
    Brent,
    /// Nelder–Mead simplex on the unit cube (`nelder-mead`), for fewer target values than
    /// parameters.
    NelderMead,
    /// Gauss–Newton with Broyden updates and Levenberg–Marquardt damping (`gauss-newton`).
    GaussNewton,
}

/// Names accepted for `search.method`, in the order of [`Method`].
pub const METHODS: [&str; 5] = ["auto", "root", "brent", "nelder-mead", "gauss-newton"];

/// A parsed and checked case file.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The case file itself (for messages).
    pub file: PathBuf,
    /// The deck (`deck`), relative to the current directory.
    pub deck: PathBuf,
    /// `--threads` of each run (`threads`, default 1), in 1..=1024.
    pub threads: usize,
    /// Fixed deck variables, in file order of their names (sorted).
    pub vars: Vec<(String, String)>,
    /// The deck variable that names the output prefix of a run (`out` in the study decks); each
    /// evaluation sets it to its own file prefix. Empty: not passed.
    pub out_var: String,
    /// The parameters to fit (`[[parameter]]`), at least one.
    pub parameters: Vec<Parameter>,
    /// The targets (`[[target]]`), at least one.
    pub targets: Vec<Target>,
    /// The search settings (`[search]`).
    pub search: Search,
    /// Each evaluation as the mean of K member runs that differ in one deck variable
    /// (`[ensemble]`, e.g. `mscale = 1 + k·10⁻¹²`), if given.
    pub ensemble: Option<Ensemble>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    deck: String,
    #[serde(default)]
    threads: Option<i64>,
    #[serde(default)]
    vars: BTreeMap<String, toml::Value>,
    #[serde(default)]
    out_var: Option<String>,
    #[serde(default)]
    fill_density: Option<f64>,
    #[serde(default)]
    parameter: Vec<RawParameter>,
    #[serde(default)]
    target: Vec<RawTarget>,
    #[serde(default)]
    search: Option<RawSearch>,
    #[serde(default)]
    ensemble: Option<RawEnsemble>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParameter {
    name: String,
    lower: f64,
    upper: f64,
    #[serde(default)]
    start: Option<f64>,
    #[serde(default)]
    scale: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTarget {
    kind: String,
    #[serde(default)]
    name: Option<String>,
    mapping: String,
    y: String,
    #[serde(default)]
    weight: Option<f64>,
    #[serde(default)]
    fill_density: Option<f64>,
    // point
    #[serde(default)]
    x: Option<f64>,
    #[serde(default)]
    value: Option<f64>,
    // curve
    #[serde(default)]
    file: Option<String>,
    #[serde(default)]
    x_column: Option<String>,
    #[serde(default)]
    y_column: Option<String>,
    #[serde(default)]
    branch: Option<String>,
    #[serde(default)]
    y_factor: Option<f64>,
    #[serde(default)]
    x_min: Option<f64>,
    #[serde(default)]
    x_max: Option<f64>,
    #[serde(default)]
    noise: Option<f64>,
    #[serde(default)]
    noise_seed: Option<u64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSearch {
    #[serde(default)]
    tolerance: Option<f64>,
    #[serde(default)]
    r2_target: Option<f64>,
    #[serde(default)]
    point_tolerance: Option<f64>,
    #[serde(default)]
    max_evaluations: Option<i64>,
    #[serde(default)]
    jobs: Option<i64>,
    #[serde(default)]
    sensitivity: Option<bool>,
    #[serde(default)]
    method: Option<String>,
}

/// A TOML parse error as one line: `FILE:LINE: message`.
fn toml_error(file: &str, text: &str, e: &toml::de::Error) -> String {
    let message = e.message().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let line = 1 + text[..span.start.min(text.len())].matches('\n').count();
            format!("{file}:{line}: {message}")
        }
        None => format!("{file}: {message}"),
    }
}

/// A multiplicative noise factor 1 + σ·g with g standard normal (Box–Muller on a seeded
/// ChaCha8 stream): the same seed gives the same factors on every machine.
pub fn noise_factors(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let u1: f64 = 1.0 - rng.gen::<f64>(); // (0, 1]
            let u2: f64 = rng.gen::<f64>();
            let g = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
            1.0 + sigma * g
        })
        .collect()
}

impl Case {
    /// Read and check a case file.
    pub fn load(path: &Path) -> Result<Case, String> {
        Case::parse(&crate::study::case::read_case_file(path)?, path)
    }

    /// Parse and check the text of a case file named `path`.
    pub fn parse(text: &str, path: &Path) -> Result<Case, String> {
        let file = path.display().to_string();
        let raw: RawCase = toml::from_str(text).map_err(|e| toml_error(&file, text, &e))?;
        let err = |key: &str, msg: String| format!("{file}: {key}: {msg}");

        let threads = match raw.threads {
            None => 1,
            Some(n) if (1..=1024).contains(&n) => n as usize,
            Some(n) => return Err(err("threads", format!("{n} is not in 1..=1024"))),
        };
        let mut vars = Vec::new();
        for (name, value) in &raw.vars {
            let v = match value {
                toml::Value::String(s) => s.clone(),
                toml::Value::Integer(i) => i.to_string(),
                toml::Value::Float(x) => crate::run::output::num(*x),
                _ => {
                    return Err(err(
                        &format!("vars.{name}"),
                        "must be a string or a number".into(),
                    ))
                }
            };
            vars.push((name.clone(), v));
        }
        let out_var = raw.out_var.unwrap_or_else(|| "out".into());
        if !out_var.is_empty() && raw.vars.contains_key(&out_var) {
            return Err(err(
                &format!("vars.{out_var}"),
                "is the output variable (out_var), which each evaluation sets itself".into(),
            ));
        }
        if let Some(d) = raw.fill_density {
            if !(d > 0.0 && d < 1.0) {
                return Err(err("fill_density", format!("{d} is not in (0, 1)")));
            }
        }

        if raw.parameter.is_empty() {
            return Err(err(
                "[[parameter]]",
                "at least one parameter to fit is needed (name, lower, upper)".into(),
            ));
        }
        let mut parameters: Vec<Parameter> = Vec::new();
        for (k, p) in raw.parameter.iter().enumerate() {
            let key = format!("[[parameter]] {} ({})", k + 1, p.name);
            if p.name.is_empty()
                || !p
                    .name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_')
            {
                return Err(err(
                    &key,
                    "name must be a deck variable name (letters, digits, _)".into(),
                ));
            }
            if parameters.iter().any(|q| q.name == p.name) || raw.vars.contains_key(&p.name) {
                return Err(err(
                    &key,
                    "name is given twice (parameters and vars must be distinct)".into(),
                ));
            }
            if p.name == out_var {
                return Err(err(
                    &key,
                    format!("name is the output variable '{out_var}'"),
                ));
            }
            let scale = match p.scale.as_deref() {
                None | Some("linear") => Scale::Linear,
                Some("log") => Scale::Log,
                Some(s) => {
                    return Err(err(
                        &format!("{key}: scale"),
                        format!("'{s}' is not one of linear, log"),
                    ))
                }
            };
            if !(p.lower.is_finite() && p.upper.is_finite() && p.lower < p.upper) {
                return Err(err(
                    &key,
                    format!(
                        "lower {} must be below upper {} (both finite)",
                        p.lower, p.upper
                    ),
                ));
            }
            if scale == Scale::Log && p.lower <= 0.0 {
                return Err(err(
                    &key,
                    format!("scale = \"log\" needs lower > 0 (got {})", p.lower),
                ));
            }
            if let Some(s) = p.start {
                if !(p.lower..=p.upper).contains(&s) {
                    return Err(err(
                        &format!("{key}: start"),
                        format!("{s} is not in [{}, {}]", p.lower, p.upper),
                    ));
                }
            }
            parameters.push(Parameter {
                name: p.name.clone(),
                lower: p.lower,
                upper: p.upper,
                start: p.start,
                scale,
            });
        }

        if raw.target.is_empty() {
            return Err(err(
                "[[target]]",
                "at least one target is needed (kind = \"point\" or \"curve\")".into(),
            ));
        }
        let mut targets = Vec::new();
        for (k, t) in raw.target.iter().enumerate() {
            targets.push(parse_target(&file, k, t, raw.fill_density)?);
        }
        let mut names: Vec<&str> = targets.iter().map(|t| t.name.as_str()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(err(
                "[[target]] name",
                format!("'{}' is used twice; names must be distinct", w[0]),
            ));
        }

        let s = raw.search.unwrap_or(RawSearch {
            tolerance: None,
            r2_target: None,
            point_tolerance: None,
            max_evaluations: None,
            jobs: None,
            sensitivity: None,
            method: None,
        });
        let positive = |key: &str, v: Option<f64>, default: f64, max: f64| match v {
            None => Ok(default),
            Some(x) if x > 0.0 && x <= max => Ok(x),
            Some(x) => Err(err(
                &format!("search.{key}"),
                format!("{x} is not in (0, {max}]"),
            )),
        };
        let tolerance = positive("tolerance", s.tolerance, 1e-3, 0.5)?;
        let point_tolerance = positive("point_tolerance", s.point_tolerance, 1e-3, 1.0)?;
        let r2_target = positive("r2_target", s.r2_target, 0.999, 1.0)?;
        let max_evaluations = match s.max_evaluations {
            None => 40,
            Some(n) if (2..=10000).contains(&n) => n as usize,
            Some(n) => {
                return Err(err(
                    "search.max_evaluations",
                    format!("{n} is not in 2..=10000"),
                ))
            }
        };
        let jobs = match s.jobs {
            None => 2,
            Some(n) if (1..=256).contains(&n) => n as usize,
            Some(n) => return Err(err("search.jobs", format!("{n} is not in 1..=256"))),
        };
        let method = match s.method.as_deref() {
            None | Some("auto") => Method::Auto,
            Some("root") => Method::Root,
            Some("brent") => Method::Brent,
            Some("nelder-mead") => Method::NelderMead,
            Some("gauss-newton") => Method::GaussNewton,
            Some(m) => {
                return Err(err(
                    "search.method",
                    format!("'{m}' is not one of {}", METHODS.join(", ")),
                ))
            }
        };
        let one_point = targets.len() == 1 && matches!(targets[0].kind, TargetKind::Point { .. });
        match method {
            Method::Root if !(parameters.len() == 1 && one_point) => {
                return Err(err(
                    "search.method",
                    "'root' needs one parameter and a single point target".into(),
                ))
            }
            Method::Brent if parameters.len() != 1 => {
                return Err(err(
                    "search.method",
                    format!("'brent' needs one parameter ({} given)", parameters.len()),
                ))
            }
            _ => {}
        }
        let ensemble = match &raw.ensemble {
            None => None,
            Some(e) => {
                let clash =
                    raw.vars.contains_key(&e.var) || parameters.iter().any(|p| p.name == e.var);
                Some(
                    Ensemble::parse(
                        &e.var,
                        &e.values,
                        &out_var,
                        clash.then_some("[vars] or a [[parameter]]"),
                    )
                    .map_err(|m| format!("{file}: [ensemble]: {m}"))?,
                )
            }
        };
        Ok(Case {
            ensemble,
            file: path.to_path_buf(),
            deck: PathBuf::from(raw.deck),
            threads,
            vars,
            out_var,
            parameters,
            targets,
            search: Search {
                tolerance,
                r2_target,
                point_tolerance,
                max_evaluations,
                jobs,
                sensitivity: s.sensitivity.unwrap_or(true),
                method,
            },
        })
    }

    /// The method the search uses: `auto` resolved.
    pub fn method(&self) -> Method {
        match self.search.method {
            Method::Auto => {
                let one_point = self.targets.len() == 1
                    && matches!(self.targets[0].kind, TargetKind::Point { .. });
                let residuals: usize = self
                    .targets
                    .iter()
                    .map(|t| match &t.kind {
                        TargetKind::Point { .. } => 1,
                        TargetKind::Curve { curve, .. } => curve.x.len(),
                    })
                    .sum();
                if self.parameters.len() > 1 {
                    // Least squares needs at least as many residuals as parameters.
                    if residuals >= self.parameters.len() {
                        Method::GaussNewton
                    } else {
                        Method::NelderMead
                    }
                } else if one_point {
                    Method::Root
                } else {
                    Method::Brent
                }
            }
            m => m,
        }
    }
}

fn parse_target(
    file: &str,
    k: usize,
    t: &RawTarget,
    case_fill: Option<f64>,
) -> Result<Target, String> {
    let label = t.name.clone().unwrap_or_else(|| format!("target{}", k + 1));
    let key = format!("[[target]] {} ({label})", k + 1);
    let err = |sub: &str, msg: String| {
        if sub.is_empty() {
            format!("{file}: {key}: {msg}")
        } else {
            format!("{file}: {key}: {sub}: {msg}")
        }
    };
    if label.trim().is_empty() || label.chars().any(char::is_control) {
        return Err(err(
            "name",
            "must be non-empty text without control characters".into(),
        ));
    }
    let mapping = Mapping::parse(&t.mapping).ok_or_else(|| {
        err(
            "mapping",
            format!("'{}' is not one of {}", t.mapping, MAPPINGS.join(", ")),
        )
    })?;
    let y = Quantity::parse(&t.y).ok_or_else(|| {
        err(
            "y",
            format!("'{}' is not one of {}", t.y, QUANTITIES.join(", ")),
        )
    })?;
    let weight = match t.weight {
        None => 1.0,
        Some(w) if w > 0.0 && w.is_finite() => w,
        Some(w) => return Err(err("weight", format!("{w} must be > 0"))),
    };
    let fill_density = t.fill_density.or(case_fill);
    if let Some(d) = t.fill_density {
        if !(d > 0.0 && d < 1.0) {
            return Err(err("fill_density", format!("{d} is not in (0, 1)")));
        }
    }
    if mapping == Mapping::StrainDie && fill_density.is_none() {
        return Err(err(
            "mapping",
            "strain_die needs fill_density (the experiment's fill relative density, in the target or at the top of the case)".into(),
        ));
    }
    let point_keys = [t.x.is_some(), t.value.is_some()];
    let curve_keys = [
        t.file.is_some(),
        t.x_column.is_some(),
        t.y_column.is_some(),
        t.branch.is_some(),
        t.y_factor.is_some(),
        t.x_min.is_some(),
        t.x_max.is_some(),
        t.noise.is_some(),
        t.noise_seed.is_some(),
    ];
    let mut branch = Branch::Loading;
    let kind = match t.kind.as_str() {
        "point" => {
            if curve_keys.iter().any(|&b| b) {
                return Err(err(
                    "",
                    "a point target takes x and value (file, x_column, y_column, branch, y_factor, x_min, x_max, noise belong to curves)".into(),
                ));
            }
            let (Some(x), Some(value)) = (t.x, t.value) else {
                return Err(err("", "a point target needs x and value".into()));
            };
            if !(x.is_finite() && value.is_finite() && value != 0.0) {
                return Err(err(
                    "value",
                    format!("x = {x}, value = {value}: both finite, value ≠ 0 (relative error)"),
                ));
            }
            TargetKind::Point { x, value }
        }
        "curve" => {
            if point_keys.iter().any(|&b| b) {
                return Err(err(
                    "",
                    "a curve target takes file, x_column, y_column (x and value belong to points)"
                        .into(),
                ));
            }
            let (Some(f), Some(xc), Some(yc)) = (&t.file, &t.x_column, &t.y_column) else {
                return Err(err(
                    "",
                    "a curve target needs file, x_column and y_column".into(),
                ));
            };
            branch = match t.branch.as_deref() {
                None | Some("loading") => Branch::Loading,
                Some("unloading") => Branch::Unloading,
                Some("all") => Branch::All,
                Some(b) => {
                    return Err(err(
                        "branch",
                        format!("'{b}' is not one of loading, unloading, all"),
                    ));
                }
            };
            let factor = t.y_factor.unwrap_or(1.0);
            if !(factor.is_finite() && factor != 0.0) {
                return Err(err("y_factor", format!("{factor} must be finite and ≠ 0")));
            }
            let path = PathBuf::from(f);
            let table = Table::load(&path).map_err(|e| err("file", e))?;
            let origin = path.display().to_string();
            let full = table
                .curve(xc, yc, &origin)
                .map_err(|e| err("x_column/y_column", e))?;
            let mut curve = match branch {
                Branch::Loading => full.split_at_peak().0,
                Branch::Unloading => full.split_at_peak().1,
                Branch::All => full,
            };
            for (key, v) in [("x_min", t.x_min), ("x_max", t.x_max)] {
                if let Some(v) = v.filter(|v| v.is_nan()) {
                    return Err(err(key, format!("{v} is not a number")));
                }
            }
            let (lo, hi) = (
                t.x_min.unwrap_or(f64::NEG_INFINITY),
                t.x_max.unwrap_or(f64::INFINITY),
            );
            if lo >= hi {
                return Err(err(
                    "x_min/x_max",
                    format!("x_min {lo} must be below x_max {hi}"),
                ));
            }
            let keep: Vec<usize> = (0..curve.x.len())
                .filter(|&i| curve.x[i] >= lo && curve.x[i] <= hi)
                .collect();
            curve = Curve {
                x: keep.iter().map(|&i| curve.x[i]).collect(),
                y: keep.iter().map(|&i| curve.y[i] * factor).collect(),
            };
            if curve.x.len() < 3 {
                return Err(err(
                    "file",
                    format!(
                        "{origin}: {} points in the fitted range [{lo}, {hi}] of x; at least 3 are needed",
                        curve.x.len()
                    ),
                ));
            }
            if let Some(sigma) = t.noise {
                if !(0.0..0.5).contains(&sigma) {
                    return Err(err("noise", format!("{sigma} is not in [0, 0.5)")));
                }
                let f = noise_factors(curve.y.len(), sigma, t.noise_seed.unwrap_or(1));
                for (y, f) in curve.y.iter_mut().zip(f) {
                    *y *= f;
                }
            } else if t.noise_seed.is_some() {
                return Err(err("noise_seed", "given without noise".into()));
            }
            TargetKind::Curve { file: path, curve }
        }
        other => return Err(err("kind", format!("'{other}' is not one of point, curve"))),
    };
    Ok(Target {
        name: label,
        kind,
        mapping,
        y,
        weight,
        fill_density,
        branch,
    })
}

#[cfg(test)]
#[path = "case_tests.rs"]
mod tests;
