//! `mcdem deck-include MATERIAL.toml [--wall]`: the LIGGGHTS `fix property/global` lines of a
//! material file, so that the TOML is the one place its properties are written. Without
//! `--wall` one atom type (the particles); with it two (1 = particles, 2 = walls), the
//! particle–wall pair taking the `[wall]` coefficients. The repository's material includes
//! (inputs/decks/*-material.in) are this command's output; tests/deck_include.rs checks that.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;

use crate::law::table::{
    Need, Param, MATERIAL_PARAMS, MULTICONTACT_PREFACTOR, PAIR_PARAMS, YOUNGS_MODULUS,
};
use crate::law::{Exponent, PairCoefficients};
use crate::material::MaterialSet;
use crate::output::AtomicFile;

/// Arguments of `mcdem deck-include`.
#[derive(Args, Debug)]
pub struct DeckIncludeArgs {
    /// Material file (TOML)
    pub material: PathBuf,
    /// Two atom types: 1 = particles, 2 = walls (plates, punches) with the [wall] properties
    #[arg(long)]
    pub wall: bool,
    /// Write β as `variable NAME index VALUE` and use ${NAME} wherever it equals the particle's
    /// β, so that `-var NAME X` overrides it
    #[arg(long)]
    pub beta_variable: Option<String>,
    /// Also define the true density as `variable NAME equal VALUE` (kg/m³)
    #[arg(long)]
    pub density_variable: Option<String>,
    /// Scale the particles' Young's modulus (and the density variable) by ${NAME}, an `index`
    /// variable defaulting to 1 (a stress-scale parameter for calibration); the modulus goes
    /// through `variable youngs equal E*${NAME}`
    #[arg(long)]
    pub scale_variable: Option<String>,
    /// Output file (default: standard output)
    #[arg(long, short)]
    pub out: Option<PathBuf>,
}

/// A number as a deck value: plain between 10⁻³ and 10⁴, else scientific; both the shortest text
/// that reads back to the same f64.
pub fn deck_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-3..1e4).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn check_name(name: &str, what: &str) -> Result<(), String> {
    let ok = !name.is_empty()
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !name.starts_with(|c: char| c.is_ascii_digit());
    if ok {
        Ok(())
    } else {
        Err(format!(
            "{what} '{name}': a variable name is letters, digits and underscores, not starting with a digit"
        ))
    }
}

/// What [`property_lines`] writes besides the fixes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IncludeOptions<'a> {
    /// Two atom types (particles, walls) instead of one.
    pub wall: bool,
    /// β as this `index` variable.
    pub beta_variable: Option<&'a str>,
    /// The true density as this `equal` variable.
    pub density_variable: Option<&'a str>,
    /// The particles' Young's modulus (and density) times this `index` variable (default 1).
    pub scale_variable: Option<&'a str>,
}

/// The include's text for `set` (without the header naming the command).
pub fn property_lines(set: &MaterialSet, opts: &IncludeOptions) -> String {
    let IncludeOptions {
        wall,
        beta_variable,
        density_variable,
        scale_variable,
    } = *opts;
    let mut s = String::new();
    if let Some(b) = beta_variable {
        let _ = writeln!(
            s,
            "variable {b} index {}",
            deck_number(set.pair.multicontact_prefactor)
        );
    }
    let scaled = |v: f64| match scale_variable {
        Some(f) => format!("{}*${{{f}}}", deck_number(v)),
        None => deck_number(v),
    };
    if let Some(f) = scale_variable {
        let _ = writeln!(s, "variable {f} index 1");
    }
    if let Some(d) = density_variable {
        let _ = writeln!(s, "variable {d} equal {}", scaled(set.density));
    }
    let youngs = match scale_variable {
        Some(_) => {
            let _ = writeln!(
                s,
                "variable youngs equal {}",
                scaled(set.particle.youngs_modulus)
            );
            "${youngs}".to_string()
        }
        None => deck_number(set.particle.youngs_modulus),
    };
    let per_type = |p: String, w: f64| {
        if wall {
            format!("peratomtype {p} {}", deck_number(w))
        } else {
            format!("peratomtype {p}")
        }
    };
    let beta = (MULTICONTACT_PREFACTOR.get)(&set.pair);
    let value = |v: f64, is_beta: bool| match beta_variable {
        Some(b) if is_beta && v == beta => format!("${{{b}}}"),
        _ => deck_number(v),
    };
    let per_pair = |p: &Param<PairCoefficients>| {
        let is_beta = p.name == MULTICONTACT_PREFACTOR.name;
        let (v, w) = ((p.get)(&set.pair), (p.get)(&set.wall_pair));
        if wall {
            format!(
                "peratomtypepair 2 {} {} {} {}",
                value(v, is_beta),
                value(w, is_beta),
                value(w, is_beta),
                value(w, is_beta)
            )
        } else {
            format!("peratomtypepair 1 {}", value(v, is_beta))
        }
    };
    // the materials, then the pair coefficients in the table's order; LoadingStiffness only
    // where the material gives one (the linear exponent)
    let mut fixes: Vec<(&str, String)> = MATERIAL_PARAMS
        .iter()
        .map(|p| {
            let v = if p.name == YOUNGS_MODULUS.name {
                youngs.clone()
            } else {
                deck_number((p.get)(&set.particle))
            };
            (p.name, per_type(v, (p.get)(&set.wall)))
        })
        .collect();
    for p in &PAIR_PARAMS {
        if p.need != Need::LinearExponent || (p.get)(&set.pair) > 0.0 {
            fixes.push((p.name, per_pair(p)));
        }
    }
    for (k, (name, values)) in fixes.iter().enumerate() {
        let _ = writeln!(s, "fix m{} all property/global {name} {values}", k + 1);
    }
    s
}

/// The variables the include defines must differ, and none may be `youngs`, the variable the
/// scaled modulus goes through: a second `variable NAME index` is ignored by LIGGGHTS (the
/// first value stays) and `variable youngs equal E*${youngs}` refers to itself.
fn check_distinct(args: &DeckIncludeArgs) -> Result<(), String> {
    let given: Vec<(&str, &str)> = [
        ("--beta-variable", &args.beta_variable),
        ("--density-variable", &args.density_variable),
        ("--scale-variable", &args.scale_variable),
    ]
    .into_iter()
    .filter_map(|(what, n)| n.as_deref().map(|n| (what, n)))
    .collect();
    for (k, (what, name)) in given.iter().enumerate() {
        if let Some((other, _)) = given[..k].iter().find(|(_, n)| n == name) {
            return Err(format!(
                "{other} and {what} are both '{name}': each variable needs its own name"
            ));
        }
        if args.scale_variable.is_some() && *name == "youngs" {
            return Err(format!(
                "{what} 'youngs': with --scale-variable the include defines 'variable youngs equal E*${{...}}' itself; choose another name"
            ));
        }
    }
    Ok(())
}

/// Run `mcdem deck-include`.
pub fn run(args: &DeckIncludeArgs) -> Result<(), String> {
    for (what, name) in [
        ("--beta-variable", &args.beta_variable),
        ("--density-variable", &args.density_variable),
        ("--scale-variable", &args.scale_variable),
    ] {
        if let Some(n) = name {
            check_name(n, what)?;
        }
    }
    check_distinct(args)?;
    let set =
        MaterialSet::load(&args.material, Exponent::ThreeHalves).map_err(|e| e.to_string())?;
    let source = args.material.display().to_string();
    let mut command = format!("mcdem deck-include {source}");
    if args.wall {
        command.push_str(" --wall");
    }
    if let Some(b) = &args.beta_variable {
        let _ = write!(command, " --beta-variable {b}");
    }
    if let Some(d) = &args.density_variable {
        let _ = write!(command, " --density-variable {d}");
    }
    if let Some(f) = &args.scale_variable {
        let _ = write!(command, " --scale-variable {f}");
    }
    let types = if args.wall {
        "atom types 1 = particles, 2 = walls"
    } else {
        "atom type 1 = particles"
    };
    let text = format!(
        "# {} properties for LIGGGHTS `fix property/global`; {types}.\n# Generated from {source} by\n#   {command}\n# Edit the material file and regenerate, not this file.\n{}",
        set.name,
        property_lines(
            &set,
            &IncludeOptions {
                wall: args.wall,
                beta_variable: args.beta_variable.as_deref(),
                density_variable: args.density_variable.as_deref(),
                scale_variable: args.scale_variable.as_deref(),
            }
        )
    );
    match &args.out {
        None => print!("{text}"),
        Some(path) => {
            let mut f = AtomicFile::create(path).map_err(|e| e.to_string())?;
            f.write_all(text.as_bytes()).map_err(|e| e.to_string())?;
            f.commit()
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deck_numbers_read_back_exactly() {
        for v in [
            1.34e9, 7.62e10, 0.3, 0.346, 120.0, 0.0, 1e-9, 1533.7, 2.58e8, 0.99,
        ] {
            let t = deck_number(v);
            assert_eq!(t.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{t}");
            assert!(t.len() <= 8, "{t}");
        }
        assert_eq!(deck_number(1.34e9), "1.34e9");
        assert_eq!(deck_number(0.3), "0.3");
        assert_eq!(deck_number(120.0), "120");
    }

    #[test]
    fn one_type_and_two_types() {
        let text = "name = \"X\"\nyoungsModulus = 1e9\npoissonsRatio = 0.3\ndensity = 1500\ncoefficientRestitution = 0.5\ncoefficientFriction = 0.4\nmulticontactPrefactor = 1.5\n[wall]\nyoungsModulus = 2e11\npoissonsRatio = 0.29\ncoefficientFriction = 0.2\nmulticontactPrefactor = 0\n";
        let set = MaterialSet::parse(text, "x.toml", Exponent::ThreeHalves).unwrap();
        let one = property_lines(&set, &IncludeOptions::default());
        assert!(one.contains("fix m1 all property/global youngsModulus peratomtype 1e9\n"));
        assert!(one.contains("coefficientFriction peratomtypepair 1 0.4\n"));
        let two = property_lines(
            &set,
            &IncludeOptions {
                wall: true,
                beta_variable: Some("beta"),
                density_variable: Some("density"),
                scale_variable: None,
            },
        );
        assert!(two.starts_with("variable beta index 1.5\nvariable density equal 1500\n"));
        assert!(two.contains("youngsModulus peratomtype 1e9 2e11\n"));
        assert!(two.contains("coefficientFriction peratomtypepair 2 0.4 0.2 0.2 0.2\n"));
        // The wall's own β (0) stays a number; the particle's becomes the variable.
        assert!(two.contains("multicontactPrefactor peratomtypepair 2 ${beta} 0 0 0\n"));
        assert!(two.contains("UnloadingStiffness peratomtypepair 2 1 1 1 1\n"));
        let scaled = property_lines(
            &set,
            &IncludeOptions {
                wall: true,
                density_variable: Some("density"),
                scale_variable: Some("escale"),
                ..IncludeOptions::default()
            },
        );
        assert!(scaled.starts_with(
            "variable escale index 1\nvariable density equal 1500*${escale}\nvariable youngs equal 1e9*${escale}\n"
        ));
        assert!(scaled.contains("youngsModulus peratomtype ${youngs} 2e11\n"));
        assert!(check_name("beta", "x").is_ok());
        assert!(check_name("1b", "x").is_err());
        assert!(check_name("b$", "x").is_err());
    }
}
