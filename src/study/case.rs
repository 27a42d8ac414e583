//! The case file of `mcdem study speed-error` (docs/speed-error.md): a deck, its fixed
//! variables, and the settings of the levers to time and compare against a reference.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

/// One setting of the levers: deck variables on top of the case's fixed ones.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// The setting's name (`[[setting]] name`, or `dt=...,nload=...` for a `[grid]` combination); a
    /// file name, no `/`.
    pub name: String,
    /// `(name, value)`, sorted by name.
    pub vars: Vec<(String, String)>,
    /// With `[ensemble]`: run only the first this many members for this setting (`members`,
    /// 1 to K; `None`: all K). An expensive setting (a fine reference) can so have fewer members
    /// than the cheap ones; a single member's standard error is the pooled spread of the
    /// settings with more ([`crate::study::ensemble::pool`]).
    pub members: Option<usize>,
}

/// A parsed and checked case.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The case file itself (for messages).
    pub file: PathBuf,
    /// Report label of the material (`mcc-a`).
    pub material: String,
    /// Report label of the case (`calibration`, `high`).
    pub case: String,
    /// The deck (`deck`), relative to the current directory.
    pub deck: PathBuf,
    /// `--threads` of every run.
    pub threads: usize,
    /// Fixed deck variables, sorted by name.
    pub vars: Vec<(String, String)>,
    /// The deck variable naming a run's output prefix (empty: not passed).
    pub out_var: String,
    /// Columns of the compaction CSV compared: x (strain) and y (stress).
    pub x_column: String,
    /// The stress column (`y_column`, default `sigma_top_Pa`), Pa.
    pub y_column: String,
    /// The largest relative error is taken over x ≥ this (the start of a compaction is noise).
    pub error_from: f64,
    /// Runs per setting; the wall time is the best of them.
    pub repeat: usize,
    /// The converged curve every setting is compared with.
    pub reference: String,
    /// The reference's own convergence check (halved Δt and plate speed), if given.
    pub check: Option<String>,
    /// The reference perturbed at round-off level (e.g. Δt × (1 + 10⁻⁶)), if given: how far two
    /// runs that differ only in round-off drift apart, the floor under any error of the table.
    pub floor: Option<String>,
    /// The setup whose wall time is the unit of `time_ratio` (the paper-like setup).
    pub baseline: String,
    /// Explicit settings and the grid's, in file order (explicit first).
    pub settings: Vec<Setting>,
    /// Run every setting as an ensemble of members that differ in one deck variable
    /// (`[ensemble]`), if given.
    pub ensemble: Option<Ensemble>,
}

/// An ensemble per setting (`[ensemble]`): member k runs the setting with deck variable `var`
/// set to `values[k]` (a tiny perturbation such as `escale = 1 + k·10⁻¹²`, or a packing's name).
#[derive(Clone, Debug, PartialEq)]
pub struct Ensemble {
    /// The deck variable that tells the members apart.
    pub var: String,
    /// Its value in each member (K = the count, 2 to 50, all different).
    pub values: Vec<String>,
}

/// `[ensemble]` as written: `var = "NAME"`, `values = [...]` (strings or numbers).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEnsemble {
    /// The deck variable that tells the members apart.
    pub var: String,
    /// Its value in each member.
    pub values: Vec<toml::Value>,
}

impl Ensemble {
    /// Check an `[ensemble]` (shared by the study and `mcdem calibrate`): 2 to 50 distinct
    /// values, a variable other than the output prefix `out_var`; `set_in` names where the case
    /// already sets `var` (then the members would not differ), if it does.
    pub fn parse(
        var: &str,
        values: &[toml::Value],
        out_var: &str,
        set_in: Option<&str>,
    ) -> Result<Ensemble, String> {
        let values = values
            .iter()
            .map(|v| value_text("ensemble.values", v))
            .collect::<Result<Vec<_>, _>>()?;
        if !(2..=50).contains(&values.len()) {
            return Err(format!(
                "ensemble.values has {} member(s): allowed 2 to 50",
                values.len()
            ));
        }
        for (k, v) in values.iter().enumerate() {
            if values[..k].contains(v) {
                return Err(format!(
                    "ensemble.values: '{v}' is given twice (every member must differ)"
                ));
            }
        }
        if var.is_empty() || var == out_var {
            return Err(format!(
                "ensemble.var = '{var}': a deck variable other than the output prefix"
            ));
        }
        if let Some(place) = set_in {
            return Err(format!(
                "ensemble.var = '{var}' is also set in {place}: the members would not differ"
            ));
        }
        Ok(Ensemble {
            var: var.to_string(),
            values,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    material: String,
    case: String,
    deck: String,
    #[serde(default)]
    threads: Option<i64>,
    #[serde(default)]
    vars: BTreeMap<String, toml::Value>,
    #[serde(default)]
    out_var: Option<String>,
    #[serde(default)]
    x_column: Option<String>,
    #[serde(default)]
    y_column: Option<String>,
    #[serde(default)]
    error_from: Option<f64>,
    #[serde(default)]
    repeat: Option<i64>,
    reference: String,
    #[serde(default)]
    check: Option<String>,
    #[serde(default)]
    floor: Option<String>,
    baseline: String,
    #[serde(default)]
    setting: Vec<RawSetting>,
    #[serde(default)]
    grid: BTreeMap<String, Vec<toml::Value>>,
    #[serde(default)]
    ensemble: Option<RawEnsemble>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSetting {
    name: String,
    #[serde(default)]
    vars: BTreeMap<String, toml::Value>,
    #[serde(default)]
    members: Option<i64>,
}

/// A TOML value as a deck variable's text (strings as written, numbers in their shortest form:
/// 0.6, 1e-9).
fn value_text(key: &str, v: &toml::Value) -> Result<String, String> {
    Ok(match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => crate::run::output::num(*f),
        toml::Value::Boolean(b) => (*b as i32).to_string(),
        _ => return Err(format!("{key}: a deck variable is a string or a number")),
    })
}

fn texts(map: &BTreeMap<String, toml::Value>, what: &str) -> Result<Vec<(String, String)>, String> {
    map.iter()
        .map(|(k, v)| Ok((k.clone(), value_text(&format!("{what}.{k}"), v)?)))
        .collect()
}

fn out_var_name(v: &Option<String>) -> &str {
    v.as_deref().unwrap_or("out")
}

/// The text of the case file at `path` (a study's or a calibration's).
pub fn read_case_file(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read case file {}: {e}", path.display()))
}

/// The case's `deck` must be a file that can be read, checked before any run starts (a study or
/// a calibration would otherwise start every run, and each would fail alike).
pub fn check_deck(case_file: &Path, deck: &Path) -> Result<(), String> {
    let why = match std::fs::metadata(deck) {
        Ok(m) if m.is_file() => match std::fs::File::open(deck) {
            Ok(_) => return Ok(()),
            Err(e) => e.to_string(),
        },
        Ok(_) => "a folder, not a deck file".to_string(),
        Err(e) => e.to_string(),
    };
    Err(format!(
        "{}: deck = '{}': {why}",
        case_file.display(),
        deck.display()
    ))
}

impl Case {
    /// Read the case file at `path`.
    pub fn load(path: &Path) -> Result<Case, String> {
        Case::parse(&read_case_file(path)?, path)
    }

    /// Parse case text (`path` names it in messages).
    pub fn parse(text: &str, path: &Path) -> Result<Case, String> {
        let at = |m: String| format!("{}: {m}", path.display());
        let raw: RawCase = toml::from_str(text).map_err(|e| at(e.to_string()))?;
        let threads = raw.threads.unwrap_or(1);
        if !(1..=256).contains(&threads) {
            return Err(at(format!("threads = {threads}: allowed 1 to 256")));
        }
        let repeat = raw.repeat.unwrap_or(1);
        if !(1..=20).contains(&repeat) {
            return Err(at(format!("repeat = {repeat}: allowed 1 to 20")));
        }
        let error_from = raw.error_from.unwrap_or(0.1);
        if !error_from.is_finite() {
            return Err(at("error_from must be a finite number".into()));
        }
        let mut settings = Vec::new();
        for s in &raw.setting {
            let members = match s.members {
                None => None,
                Some(m) => {
                    let k = raw.ensemble.as_ref().map_or(0, |e| e.values.len() as i64);
                    if k == 0 {
                        return Err(at(format!(
                            "setting '{}': members = {m} needs an [ensemble] table",
                            s.name
                        )));
                    }
                    if !(1..=k).contains(&m) {
                        return Err(at(format!(
                            "setting '{}': members = {m}: allowed 1 to {k} (the ensemble's values)",
                            s.name
                        )));
                    }
                    Some(m as usize)
                }
            };
            settings.push(Setting {
                name: s.name.clone(),
                vars: texts(&s.vars, &format!("setting '{}' vars", s.name)).map_err(at)?,
                members,
            });
        }
        // The grid: every combination, named k=v,k=v.
        let mut combos: Vec<Vec<(String, String)>> = vec![Vec::new()];
        for (k, values) in &raw.grid {
            if values.is_empty() {
                return Err(at(format!("grid.{k} is empty")));
            }
            let mut next = Vec::new();
            for c in &combos {
                for v in values {
                    let mut c = c.clone();
                    c.push((k.clone(), value_text(&format!("grid.{k}"), v).map_err(at)?));
                    next.push(c);
                }
            }
            combos = next;
        }
        if !raw.grid.is_empty() {
            for vars in combos {
                let name = vars
                    .iter()
                    .map(|(k, v)| format!("{k}={v}"))
                    .collect::<Vec<_>>()
                    .join(",");
                settings.push(Setting {
                    name,
                    vars,
                    members: None,
                });
            }
        }
        for (k, s) in settings.iter().enumerate() {
            if s.name.is_empty() || s.name.contains(['/', '\\']) || s.name.starts_with('.') {
                return Err(at(format!(
                    "setting name '{}': a file name is made of it (no '/', not empty, not starting with '.')",
                    s.name
                )));
            }
            if settings[..k].iter().any(|o| o.name == s.name) {
                return Err(at(format!("setting '{}' is given twice", s.name)));
            }
        }
        let find = |name: &str, what: &str| {
            if settings.iter().any(|s| s.name == name) {
                Ok(())
            } else {
                Err(at(format!(
                    "{what} = '{name}' names no setting (settings: {})",
                    settings
                        .iter()
                        .map(|s| s.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )))
            }
        };
        find(&raw.reference, "reference")?;
        find(&raw.baseline, "baseline")?;
        if let Some(c) = &raw.check {
            find(c, "check")?;
        }
        if let Some(c) = &raw.floor {
            find(c, "floor")?;
        }
        let ensemble = match &raw.ensemble {
            None => None,
            Some(e) => {
                let clash = raw.vars.contains_key(&e.var)
                    || settings
                        .iter()
                        .any(|s| s.vars.iter().any(|(k, _)| k == &e.var));
                Some(
                    Ensemble::parse(
                        &e.var,
                        &e.values,
                        out_var_name(&raw.out_var),
                        clash.then_some("[vars] or a setting"),
                    )
                    .map_err(at)?,
                )
            }
        };
        let base = path.parent().unwrap_or(Path::new(""));
        let deck = PathBuf::from(&raw.deck);
        let deck = if deck.is_file() || deck.is_absolute() {
            deck
        } else {
            base.join(&deck)
        };
        Ok(Case {
            file: path.to_path_buf(),
            material: raw.material,
            case: raw.case,
            deck,
            threads: threads as usize,
            vars: texts(&raw.vars, "vars").map_err(at)?,
            out_var: out_var_name(&raw.out_var).to_string(),
            x_column: raw.x_column.unwrap_or_else(|| "strain".into()),
            y_column: raw.y_column.unwrap_or_else(|| "sigma_top_Pa".into()),
            error_from,
            repeat: repeat as usize,
            reference: raw.reference,
            check: raw.check,
            floor: raw.floor,
            baseline: raw.baseline,
            settings,
            ensemble,
        })
    }

    /// The setting called `name` (checked to exist at parse time).
    pub fn setting(&self, name: &str) -> &Setting {
        self.settings
            .iter()
            .find(|s| s.name == name)
            .expect("checked when the case was read")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASE: &str = r#"
material = "mcc-a"
case = "calibration"
deck = "inputs/decks/compaction.in"
reference = "ref"
baseline = "paper"
check = "half"
[vars]
material = "mcc-a"
strain = 0.57
[[setting]]
name = "ref"
vars = { dt = "0.5e-9", nload = 300000 }
[[setting]]
name = "half"
vars = { dt = "0.25e-9", nload = 600000 }
[[setting]]
name = "paper"
vars = { dt = "1e-9", nload = 150000 }
[grid]
dt = ["2e-9", "4e-9"]
nload = [75000, 37500]
"#;

    #[test]
    fn settings_from_the_list_and_the_grid() {
        let c = Case::parse(CASE, Path::new("c.toml")).unwrap();
        assert_eq!(c.settings.len(), 3 + 4);
        assert_eq!(
            c.settings[0].vars,
            [
                ("dt".into(), "0.5e-9".into()),
                ("nload".into(), "300000".into())
            ]
        );
        assert_eq!(c.settings[3].name, "dt=2e-9,nload=75000");
        assert_eq!(c.settings[6].name, "dt=4e-9,nload=37500");
        assert_eq!(
            c.vars,
            [
                ("material".into(), "mcc-a".into()),
                ("strain".into(), "0.57".into())
            ]
        );
        assert_eq!((c.error_from, c.repeat, c.threads), (0.1, 1, 1));
        assert_eq!(c.setting("half").vars[1].1, "600000");
    }

    #[test]
    fn errors_name_the_file_and_what_is_allowed() {
        let e = |t: &str| Case::parse(t, Path::new("c.toml")).unwrap_err();
        assert!(
            e(&CASE.replace("reference = \"ref\"", "reference = \"nope\""))
                .contains("c.toml: reference = 'nope' names no setting")
        );
        assert!(e(&CASE.replace("name = \"half\"", "name = \"ref\"")).contains("given twice"));
        assert!(e(&format!("repeat = 0\n{CASE}")).contains("repeat = 0: allowed 1 to 20"));
        assert!(e(&CASE.replace("name = \"paper\"", "name = \"a/b\"")).contains("no '/'"));
        assert!(e(&format!("speed = 1\n{CASE}")).contains("unknown field `speed`"));
        let ens = |v: &str| format!("{CASE}[ensemble]\n{v}\n");
        assert!(e(&ens("var = \"escale\"\nvalues = [\"1\"]")).contains("allowed 2 to 50"));
        assert!(e(&ens("var = \"escale\"\nvalues = [\"1\", \"1\"]")).contains("given twice"));
        assert!(e(&ens("var = \"dt\"\nvalues = [\"1\", \"2\"]")).contains("would not differ"));
        assert!(e(&ens("var = \"out\"\nvalues = [\"a\", \"b\"]")).contains("output prefix"));
    }

    #[test]
    fn a_deck_that_cannot_be_read_is_named_with_the_case() {
        let dir = std::env::temp_dir();
        let e = check_deck(Path::new("c.toml"), &dir).unwrap_err();
        assert!(
            e.starts_with("c.toml: deck = '") && e.ends_with("a folder, not a deck file"),
            "{e}"
        );
        let e = check_deck(Path::new("c.toml"), &dir.join("mcdem-no-such-deck.in")).unwrap_err();
        assert!(e.contains("mcdem-no-such-deck.in': No such file"), "{e}");
    }

    #[test]
    fn an_ensemble_of_members() {
        let t = format!("{CASE}[ensemble]\nvar = \"escale\"\nvalues = [\"1\", 1.000000000001]\n");
        let c = Case::parse(&t, Path::new("c.toml")).unwrap();
        let e = c.ensemble.unwrap();
        assert_eq!(e.var, "escale");
        assert_eq!(e.values, ["1", "1.000000000001"]);
        assert_eq!(c.settings[0].members, None);
        let t = t.replace(
            "vars = { dt = \"0.5e-9\", nload = 300000 }",
            "vars = { dt = \"0.5e-9\", nload = 300000 }\nmembers = 2",
        );
        let c = Case::parse(&t, Path::new("c.toml")).unwrap();
        assert_eq!(c.settings[0].members, Some(2));
        let e = |t: &str| Case::parse(t, Path::new("c.toml")).unwrap_err();
        assert!(e(&t.replace("members = 2", "members = 3")).contains("allowed 1 to 2"));
        let no_ensemble = CASE.replace(
            "vars = { dt = \"0.5e-9\", nload = 300000 }",
            "vars = { dt = \"0.5e-9\", nload = 300000 }\nmembers = 2",
        );
        assert!(e(&no_ensemble).contains("needs an [ensemble] table"));
    }
}
