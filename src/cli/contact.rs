//! `mcdem contact`: drive one contact quasi-statically (zero relative velocity, so no damping)
//! through a piecewise-linear overlap path and write the force–overlap loop.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use nalgebra::Vector3;

use crate::law::table::{Setting, K2_MODE, OVERLAP_EXPONENT, RESET};
use crate::law::{
    normal::plastic_overlap, Branch, ContactHistory, ContactInput, Options, PairKind, PairLaw,
};
use crate::material::MaterialSet;
use crate::output::AtomicFile;
use crate::plot::{self, Figure, Series};

/// Arguments of `mcdem contact`.
#[derive(Args, Debug)]
pub struct ContactArgs {
    /// Material file (TOML), e.g. inputs/materials/mcc-a.toml
    #[arg(long)]
    pub material: PathBuf,
    /// Radius of particle i, m
    #[arg(long)]
    pub radius: f64,
    /// Radius of particle j, m (default: equal to --radius); not with --wall
    #[arg(long, conflicts_with = "wall")]
    pub radius2: Option<f64>,
    /// Particle–wall contact against the material file's [wall] instead of two particles
    #[arg(long)]
    pub wall: bool,
    /// Overlap path: comma-separated overlaps in m, visited in order, e.g. 0,5e-6,4.2e-6,6e-6
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub path: Vec<f64>,
    /// Overlap increment per step, m (> 0)
    #[arg(long, default_value_t = 1e-9)]
    pub increment: f64,
    /// Output CSV file
    #[arg(long)]
    pub out: PathBuf,
    /// Trace of the stress of particle i for the multi-contact term, Pa (compression positive)
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub trace_i: f64,
    /// Trace of the stress of particle j, Pa (ignored for walls)
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub trace_j: f64,
    /// Override the material's multicontactPrefactor β (≥ 0)
    #[arg(long)]
    pub beta: Option<f64>,
    /// Overlap exponent (the deck's overlap_exponent): 3/2 (paper) or 1 (LIGGGHTS luding;
    /// needs LoadingStiffness)
    #[arg(long, default_value = OVERLAP_EXPONENT.default, value_parser = names(OVERLAP_EXPONENT))]
    pub exponent: String,
    /// Unloading stiffness mode (the deck's k2_mode)
    #[arg(long, default_value = K2_MODE.default, value_parser = names(K2_MODE))]
    pub k2_mode: String,
    /// Adhesive-branch reset of δ_max (the deck's reset)
    #[arg(long, default_value = RESET.default, value_parser = names(RESET))]
    pub reset: String,
    /// Also draw the loop (force against overlap) to this .png or .svg file
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// The names a setting of the law's table takes, for clap.
fn names(row: &Setting) -> clap::builder::PossibleValuesParser {
    let choices = row.choices().unwrap_or_default();
    clap::builder::PossibleValuesParser::new(
        choices
            .iter()
            .map(|c| clap::builder::PossibleValue::new(c.name).help(c.meaning)),
    )
}

/// Largest number of steps one run may take (guards against a tiny --increment).
const MAX_STEPS: usize = 50_000_000;

fn branch_name(b: Branch) -> &'static str {
    match b {
        Branch::None => "none",
        Branch::Elastic => "elastic",
        Branch::Loading => "loading",
        Branch::Unloading => "unloading",
        Branch::Adhesive => "adhesive",
        Branch::Saturated => "saturated",
    }
}

/// The overlaps visited: from each path point to the next in steps of at most `increment`,
/// landing exactly on every point.
pub fn overlap_steps(path: &[f64], increment: f64) -> Vec<f64> {
    let mut out = vec![path[0]];
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        // Whole number of increments when the leg is a multiple of it (up to round-off).
        let q = (b - a).abs() / increment;
        let n = if (q - q.round()).abs() <= 1e-9 * q.max(1.0) {
            q.round()
        } else {
            q.ceil()
        };
        let n = n.max(1.0) as usize;
        for k in 1..=n {
            out.push(if k == n {
                b
            } else {
                a + (b - a) * k as f64 / n as f64
            });
        }
    }
    out
}

/// Run `mcdem contact`; returns a message for the user on error.
pub fn run(args: &ContactArgs) -> Result<(), String> {
    if args.path.len() < 2 {
        return Err("--path needs at least two overlaps (m), e.g. --path 0,5e-6,0".into());
    }
    if let Some(bad) = args.path.iter().find(|v| !v.is_finite()) {
        return Err(format!("--path contains a non-finite overlap {bad}"));
    }
    if !(args.increment.is_finite() && args.increment > 0.0) {
        return Err(format!(
            "--increment = {} must be a positive length in m",
            args.increment
        ));
    }
    let radius_j = args.radius2.unwrap_or(args.radius);
    for (name, r) in [("--radius", args.radius), ("--radius2", radius_j)] {
        if !(r.is_finite() && r > 0.0) {
            return Err(format!("{name} = {r} must be a positive radius in m"));
        }
    }
    for (name, t) in [("--trace-i", args.trace_i), ("--trace-j", args.trace_j)] {
        if !t.is_finite() {
            return Err(format!("{name} = {t} must be a finite stress trace in Pa"));
        }
    }
    if let Some(beta) = args.beta {
        // the law's table row of β, named as the flag
        crate::law::table::MULTICONTACT_PREFACTOR
            .check(beta)
            .map_err(|e| format!("--beta = {beta} is out of range: allowed {}", e.allowed))?;
    }
    let travel: f64 = args.path.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let steps = (travel / args.increment).ceil();
    if steps > MAX_STEPS as f64 {
        return Err(format!(
            "the path needs {steps:e} steps of --increment {:e} m (at most {MAX_STEPS}): use a larger --increment",
            args.increment
        ));
    }
    let steps = steps as usize;
    let mut options = Options::default();
    for (row, value) in [
        (OVERLAP_EXPONENT, &args.exponent),
        (K2_MODE, &args.k2_mode),
        (RESET, &args.reset),
    ] {
        row.apply(&mut options, value).map_err(|e| e.to_string())?;
    }
    let set = MaterialSet::load(&args.material, options.exponent).map_err(|e| e.to_string())?;
    let (other, mut coefficients, kind) = if args.wall {
        (set.wall, set.wall_pair, PairKind::Wall)
    } else {
        (set.particle, set.pair, PairKind::Particle)
    };
    if let Some(beta) = args.beta {
        coefficients.multicontact_prefactor = beta;
    }
    let law = PairLaw::new(&set.particle, &other, &coefficients, &options, kind)
        .map_err(|e| format!("{}: {e}", args.material.display()))?;
    let volume = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let (mass_i, mass_j) = (
        set.density * volume(args.radius),
        set.density * volume(radius_j),
    );
    let constants = law.contact_constants(args.radius, radius_j, mass_i, mass_j);

    println!(
        "mcdem contact: {} {} (R_i = {:.6e} m{}), beta = {}, options: {}",
        set.name,
        if args.wall {
            "particle-wall"
        } else {
            "particle-particle"
        },
        args.radius,
        if args.wall {
            String::new()
        } else {
            format!(", R_j = {radius_j:.6e} m")
        },
        coefficients.multicontact_prefactor,
        options.describe()
    );
    println!(
        "  R* = {:.6e} m, k1 = {:.6e} N/m^n, k2 = {:.6e} N/m^n, kc = {:.6e} N/m^n, delta*_max = {:.6e} m",
        constants.effective_radius,
        constants.loading_stiffness,
        constants.unloading_stiffness_max,
        constants.adhesion_stiffness,
        constants.saturation_overlap
    );

    let mut file = AtomicFile::create(&args.out).map_err(|e| e.to_string())?;
    let io = |e: std::io::Error| format!("writing {}: {e}", args.out.display());
    writeln!(
        file,
        "step,delta,fn,f_hysteretic,f_multicontact,branch,delta_max,plastic_overlap,k2_star,k2_over_k1"
    )
    .map_err(io)?;
    let mut history = ContactHistory::default();
    let mut points = Vec::with_capacity(steps + 1);
    let (mut f_max, mut f_min) = (0.0f64, 0.0f64);
    for (step, delta) in overlap_steps(&args.path, args.increment)
        .into_iter()
        .enumerate()
    {
        let input = ContactInput {
            normal: Vector3::z(),
            overlap: delta,
            radius_i: args.radius,
            radius_j,
            mass_i,
            mass_j,
            trace_i: args.trace_i,
            trace_j: args.trace_j,
            dt: 0.0,
            update_history: true,
            ..Default::default()
        };
        let out = law
            .evaluate_with_constants(&constants, &input, &mut history)
            .map_err(|e| format!("step {step}, overlap {delta:e} m: {e}"))?;
        writeln!(
            file,
            "{step},{delta:.12e},{:.12e},{:.12e},{:.12e},{},{:.12e},{:.12e},{:.12e},{:.12e}",
            out.normal_force,
            out.hysteretic_force,
            out.multicontact_force,
            branch_name(out.branch),
            history.max_overlap,
            plastic_overlap(options.exponent, &constants, history.max_overlap),
            out.unloading_coefficient,
            out.unloading_coefficient / constants.loading_stiffness,
        )
        .map_err(io)?;
        f_max = f_max.max(out.normal_force);
        f_min = f_min.min(out.normal_force);
        points.push((delta, out.normal_force));
    }
    let row_count = points.len();
    if let Some(plot_path) = &args.plot {
        let fig = Figure {
            title: format!(
                "{}: normal force vs overlap (beta = {})",
                set.name, coefficients.multicontact_prefactor
            ),
            x_label: "overlap δ (µm)".into(),
            y_label: "normal force F_n (N)".into(),
            series: vec![Series {
                label: set.name.clone(),
                points: points.iter().map(|&(d, f)| (d * 1e6, f)).collect(),
            }],
        };
        plot::save(&fig, plot_path)?;
    }
    file.commit().map_err(io)?;
    println!(
        "  {} rows written to {}; peak force {:.6e} N, most attractive force {:.6e} N",
        row_count,
        args.out.display(),
        f_max,
        f_min
    );
    Ok(())
}
