//! `mcdem pack`: an initial packing for a box periodic in x and y between two plates.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use crate::law::Exponent;
use crate::material::MaterialSet;
use crate::output::AtomicFile;
use crate::pack::psd::{lower_cutoff_for_count, Distribution, Truncated};
use crate::pack::write::{write_data_file, write_plate_stl};
use crate::pack::{build_packing, PackSpec};

/// Arguments of `mcdem pack`.
#[derive(Args, Debug)]
pub struct PackArgs {
    /// Material file (TOML) with a [psd] table (x10, x50, x90 of Q3, m)
    #[arg(long)]
    pub material: PathBuf,
    /// Box edge (x, y) and plate distance (z), m
    #[arg(long)]
    pub edge: f64,
    /// Target solid fraction
    #[arg(long, default_value_t = 0.59)]
    pub fraction: f64,
    /// Random seed (same seed, same packing)
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// PSD law fitted to x10/x50/x90: two-piece log-normal, or RRSB through x10/x90
    #[arg(long, default_value = "lognormal", value_parser = ["lognormal", "rrsb"])]
    pub psd: String,
    /// Lower truncation diameter, m (default: none)
    #[arg(long)]
    pub lower: Option<f64>,
    /// Upper truncation diameter, m (default: none)
    #[arg(long)]
    pub upper: Option<f64>,
    /// Particle count (default: what the PSD implies for the box and fraction)
    #[arg(long, conflicts_with = "match_count")]
    pub count: Option<usize>,
    /// Choose the lower truncation diameter so that the PSD implies this many particles
    /// (docs/model.md §13.1: how the paper's 698 / 1193 particles can arise)
    #[arg(long, conflicts_with = "lower")]
    pub match_count: Option<f64>,
    /// Solid fraction of the random insertion the growth starts from
    #[arg(long, default_value_t = 0.25)]
    pub start_fraction: f64,
    /// Growth stages
    #[arg(long, default_value_t = 40)]
    pub stages: usize,
    /// Relaxation steps per growth stage
    #[arg(long, default_value_t = 300)]
    pub steps_per_stage: usize,
    /// Atom types declared in the data file: type 1 are the particles, the others are left for
    /// walls (LIGGGHTS' `fix mesh/surface ... type T` needs T to be a declared atom type; the
    /// plates of the compaction decks are type 2)
    #[arg(long, default_value_t = 2)]
    pub atom_types: u32,
    /// Extend the data file's box this far (m) below the bottom plate and above the top plate
    /// (the plates stay at z = 0 and z = edge), so that a fine squeezed through a plate stays
    /// in the box, where a deck can catch it with walls at the box faces
    #[arg(long, default_value_t = 0.0)]
    pub z_margin: f64,
    /// Output folder
    #[arg(long)]
    pub out_dir: PathBuf,
    /// Base name of the files: NAME.data, NAME-bottom.stl, NAME-top.stl, NAME.summary.txt
    #[arg(long)]
    pub name: String,
}

/// Run `mcdem pack`.
pub fn run(args: &PackArgs) -> Result<(), String> {
    let material =
        MaterialSet::load(&args.material, Exponent::ThreeHalves).map_err(|e| e.to_string())?;
    let psd = material.psd.ok_or_else(|| {
        format!(
            "{}: no [psd] table (x10, x50, x90 in m)",
            args.material.display()
        )
    })?;
    if !(args.edge.is_finite() && args.edge > 0.0) {
        return Err(format!(
            "--edge = {} must be a positive length in m",
            args.edge
        ));
    }
    if !(args.z_margin.is_finite() && args.z_margin >= 0.0) {
        return Err(format!(
            "--z-margin = {} must be a length >= 0 in m",
            args.z_margin
        ));
    }
    if args.name.is_empty() || args.name.contains(['/', '\\']) {
        return Err(format!(
            "--name '{}': a base name of files, not empty and without folders (the folder is --out-dir)",
            args.name
        ));
    }
    let distribution = match args.psd.as_str() {
        "rrsb" => Distribution::rrsb(psd.x10, psd.x90)?,
        _ => Distribution::two_piece_lognormal(psd.x10, psd.x50, psd.x90)?,
    };
    let lower = match args.match_count {
        Some(n) => Some(lower_cutoff_for_count(
            distribution,
            args.upper,
            args.edge.powi(3),
            args.fraction,
            n,
        )?),
        None => args.lower,
    };
    let truncated = Truncated::new(distribution, lower, args.upper)?;
    let spec = PackSpec {
        material: material.clone(),
        psd: truncated,
        edge: args.edge,
        solid_fraction: args.fraction,
        seed: args.seed,
        count: args.count,
        start_fraction: args.start_fraction,
        stages: args.stages.max(1),
        steps_per_stage: args.steps_per_stage,
    };
    let expected = truncated.count(args.edge.powi(3), args.fraction);
    println!(
        "mcdem pack: {} in a {:.4e} m box at solid fraction {}, PSD {} truncated to [{:.3e}, {:.3e}] m ({:.1} particles expected), seed {}",
        material.name, args.edge, args.fraction, args.psd, truncated.lower, truncated.upper, expected, args.seed
    );
    let packing = build_packing(&spec)?;
    crate::output::create_folder(&args.out_dir)
        .map_err(|e| format!("cannot create {}: {e}", args.out_dir.display()))?;
    let file = |suffix: &str| args.out_dir.join(format!("{}{suffix}", args.name));
    let margin = nalgebra::Vector3::new(0.0, 0.0, args.z_margin);
    let title = format!(
        "{} packing, edge {:e} m, solid fraction {:.4}, seed {}",
        material.name, args.edge, packing.summary.solid_fraction, args.seed
    );
    write_data_file(
        &file(".data"),
        &title,
        packing.lo - margin,
        packing.hi + margin,
        args.atom_types.max(1),
        &packing.particles,
    )?;
    let (x, y) = ((packing.lo.x, packing.hi.x), (packing.lo.y, packing.hi.y));
    write_plate_stl(&file("-bottom.stl"), "bottom", x, y, packing.lo.z, true)?;
    write_plate_stl(&file("-top.stl"), "top", x, y, packing.hi.z, false)?;
    let s = &packing.summary;
    let summary = format!(
        "material = {}\nseed = {}\npsd = {}\nlower_truncation_m = {:e}\nupper_truncation_m = {:e}\nedge_m = {:e}\nz_margin_m = {:e}\nparticles = {}\nexpected_particles = {:.1}\nsolid_fraction = {:.6}\nmean_coordination = {:.4}\nlargest_overlap_ratio = {:.4e}\nkinetic_energy_J = {:.4e}\nsmallest_diameter_m = {:.4e}\nlargest_diameter_m = {:.4e}\ngrowth_steps = {}\ngrowth_timestep_s = {:.4e}\n",
        material.name, args.seed, args.psd, truncated.lower, truncated.upper, args.edge, args.z_margin, s.count,
        expected, s.solid_fraction, s.mean_coordination, s.largest_overlap_ratio, s.kinetic_energy,
        s.smallest_diameter, s.largest_diameter, s.steps, s.timestep
    );
    let path = file(".summary.txt");
    let mut f = AtomicFile::create(&path).map_err(|e| e.to_string())?;
    f.write_all(summary.as_bytes()).map_err(|e| e.to_string())?;
    f.commit().map_err(|e| e.to_string())?;
    print!("{summary}");
    Ok(())
}
