//! Packing generation (issue 5): random insertion at low density, then radius growth with
//! relaxation in the engine, using the elastic law without the multi-contact term (docs/model.md §10,
//! "Packing generation"), until the target solid fraction is reached; contact history is not
//! carried into the output (a data file has none), so compaction starts from a clean state.

use nalgebra::Vector3;
use rand::SeedableRng;

use crate::engine::{
    rayleigh_timestep, sphere_mass, Domain, EngineError, LawTable, NeighborSettings, ParticleSpec,
    PlaneWall, Simulation, GROUP_ALL,
};
use crate::law::{Material, Options, PairCoefficients, PairKind, PairLaw, Rolling, Tangential};
use crate::material::MaterialSet;

use super::insert::insert_spheres;
use super::psd::Truncated;
use super::write::PackedParticle;

/// What to pack.
#[derive(Clone, Debug)]
pub struct PackSpec {
    /// The particles' material (elasticity for the growth law, density for the masses).
    pub material: MaterialSet,
    /// The size distribution the diameters are drawn from, m.
    pub psd: Truncated,
    /// Box edge in x and y and the plate distance in z (a cube), m.
    pub edge: f64,
    /// Target solid fraction ΣV_p / V_box.
    pub solid_fraction: f64,
    /// Seed of the ChaCha8 stream that draws sizes and insertion positions (same seed, same
    /// packing).
    pub seed: u64,
    /// Particle count; `None`: the count the PSD implies for the box and fraction.
    pub count: Option<usize>,
    /// Solid fraction of the random insertion the growth starts from.
    pub start_fraction: f64,
    /// Growth stages from the start to the target fraction.
    pub stages: usize,
    /// Time steps of relaxation per stage.
    pub steps_per_stage: usize,
}

/// What a packing run reports.
#[derive(Clone, Debug, PartialEq)]
pub struct PackSummary {
    /// Number of particles packed.
    pub count: usize,
    /// Solid fraction ΣV_p / V_box reached (spheres as drawn, overlaps not subtracted).
    pub solid_fraction: f64,
    /// 2 × (particle–particle contacts) / N.
    pub mean_coordination: f64,
    /// Largest overlap / radius of the smaller sphere, over particle and plate contacts.
    pub largest_overlap_ratio: f64,
    /// Kinetic energy left at the end, J.
    pub kinetic_energy: f64,
    /// Time steps run in total (growth stages and the final quench).
    pub steps: usize,
    /// Time step of the growth, s (a fraction of the Rayleigh time step of the smallest sphere).
    pub timestep: f64,
    /// Smallest particle diameter drawn, m.
    pub smallest_diameter: f64,
    /// Largest particle diameter drawn, m.
    pub largest_diameter: f64,
}

/// A finished packing.
#[derive(Clone, Debug)]
pub struct Packing {
    /// The particles, positions wrapped into the periodic box.
    pub particles: Vec<PackedParticle>,
    /// Lower corner of the box, m (the origin).
    pub lo: Vector3<f64>,
    /// Upper corner of the box, m (edge, edge, edge); the plates lie at z = 0 and z = edge.
    pub hi: Vector3<f64>,
    /// What the run reports (count, fraction, contacts, energy).
    pub summary: PackSummary,
}

/// Restitution used during growth (strong damping to relax quickly).
const GROWTH_RESTITUTION: f64 = 0.1;
/// Fraction of the Rayleigh time step used during growth.
const GROWTH_TIMESTEP_FRACTION: f64 = 0.2;
/// Quenched relaxation after the last stage: cycles that each start at rest.
const FINAL_QUENCH_CYCLES: usize = 10;
/// Steps per quench cycle.
const FINAL_QUENCH_STEPS: usize = 200;

/// The growth law: the material's elasticity, elastic (k2 = k1), no adhesion, no multi-contact
/// term, frictionless (the 59 % target lies below frictionless random close packing, so no
/// friction is needed to hold it, and none leaves residual tangential stress).
fn growth_law(i: &Material, j: &Material, kind: PairKind) -> Result<PairLaw, String> {
    let coefficients = PairCoefficients::hertz(GROWTH_RESTITUTION, 0.0);
    let options = Options {
        tangential: Tangential::Off,
        rolling: Rolling::Off,
        ..Options::default()
    };
    PairLaw::new(i, j, &coefficients, &options, kind).map_err(|e| e.to_string())
}

fn engine_error(e: EngineError) -> String {
    format!("packing: {e}")
}

/// The most particles a packing may have (the growth would run for days beyond; the memory
/// of far larger counts is more than a machine has).
pub const MAX_PARTICLES: usize = 1_000_000;

/// Build a packing as specified (deterministic for a given seed).
pub fn build_packing(spec: &PackSpec) -> Result<Packing, String> {
    if !(spec.solid_fraction > 0.0 && spec.solid_fraction < 0.74) {
        return Err(format!(
            "target solid fraction {} is out of range: allowed (0, 0.74)",
            spec.solid_fraction
        ));
    }
    if !(spec.start_fraction > 0.0 && spec.start_fraction <= spec.solid_fraction) {
        return Err(format!(
            "start fraction {} must lie in (0, target {}]",
            spec.start_fraction, spec.solid_fraction
        ));
    }
    let edge = spec.edge;
    let volume = edge * edge * edge;
    let count = spec
        .count
        .unwrap_or_else(|| spec.psd.count(volume, spec.solid_fraction).round() as usize);
    if count == 0 {
        return Err("the size distribution gives no particle in this box".into());
    }
    if count > MAX_PARTICLES {
        return Err(format!(
            "{count} particles (from --count, or what the size distribution gives in this box) is out of range: allowed 1..={MAX_PARTICLES}"
        ));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(spec.seed);
    let diameters = spec.psd.sample_diameters(count, &mut rng);
    // Scale so that the solid volume is exactly the target.
    let solid: f64 = diameters
        .iter()
        .map(|d| std::f64::consts::PI / 6.0 * d * d * d)
        .sum();
    let final_scale = (spec.solid_fraction * volume / solid).cbrt();
    let final_radii: Vec<f64> = diameters.iter().map(|d| 0.5 * d * final_scale).collect();
    let start = (spec.start_fraction / spec.solid_fraction).cbrt();
    let radii0: Vec<f64> = final_radii.iter().map(|r| r * start).collect();
    let mut positions = insert_spheres(&radii0, edge, edge, &mut rng)?;

    let m = &spec.material;
    let mut laws = LawTable::new(2);
    laws.set_material(1, m.particle).map_err(engine_error)?;
    laws.set_material(2, m.wall).map_err(engine_error)?;
    laws.set_pair(
        1,
        1,
        growth_law(&m.particle, &m.particle, PairKind::Particle)?,
    )
    .map_err(engine_error)?;
    laws.set_wall(1, 2, growth_law(&m.particle, &m.wall, PairKind::Wall)?)
        .map_err(engine_error)?;
    let r_min = final_radii.iter().cloned().fold(f64::INFINITY, f64::min);
    let r_max = final_radii.iter().cloned().fold(0.0, f64::max);
    let dt = GROWTH_TIMESTEP_FRACTION * rayleigh_timestep(r_min, m.density, &m.particle);
    let domain = Domain::new(
        Vector3::zeros(),
        Vector3::new(edge, edge, edge),
        [true, true, false],
    )
    .map_err(engine_error)?;

    let stage_scale = |k: usize| {
        let f = spec.start_fraction
            + (spec.solid_fraction - spec.start_fraction) * k as f64 / spec.stages as f64;
        (f / spec.solid_fraction).cbrt()
    };
    let mut steps = 0;
    let mut last: Option<Simulation> = None;
    // Growth stages, then quench cycles at the final size; every stage starts at rest.
    for k in 1..=spec.stages + FINAL_QUENCH_CYCLES {
        let scale = stage_scale(k.min(spec.stages));
        let mut sim = Simulation::new(
            domain.clone(),
            laws.clone(),
            dt,
            NeighborSettings { skin: 0.2 * r_min },
        )
        .map_err(engine_error)?;
        for (i, (&r, p)) in final_radii.iter().zip(&positions).enumerate() {
            let radius = r * scale;
            let spec =
                ParticleSpec::new(i as u64 + 1, 1, radius, sphere_mass(radius, m.density), *p);
            sim.add_particle(&spec).map_err(engine_error)?;
        }
        for z in [0.0, edge] {
            sim.add_plane(PlaneWall {
                axis: 2,
                position: z,
                wall_type: 2,
                group: GROUP_ALL,
            })
            .map_err(engine_error)?;
        }
        sim.add_nve_sphere(GROUP_ALL);
        let n = if k > spec.stages {
            FINAL_QUENCH_STEPS
        } else {
            spec.steps_per_stage
        };
        sim.run(n as u64).map_err(engine_error)?;
        steps += n;
        positions = sim.particles.position.clone();
        last = Some(sim);
    }
    let sim = last.expect("at least one stage");
    let p = &sim.particles;
    let contacts = sim.pair_contacts();
    let mut largest = 0.0f64;
    for c in &contacts {
        let (i, j) = (p.index_of(c.id_i).unwrap(), p.index_of(c.id_j).unwrap());
        largest = largest.max(c.overlap / p.radius[i].min(p.radius[j]));
    }
    for i in 0..p.len() {
        let (z, r) = (p.position[i].z, p.radius[i]);
        largest = largest.max((r - z).max(r - (edge - z)) / r);
    }
    let particles: Vec<PackedParticle> = (0..p.len())
        .map(|i| PackedParticle {
            id: p.id[i],
            atom_type: 1,
            radius: p.radius[i],
            density: m.density,
            position: wrap(p.position[i], edge),
        })
        .collect();
    let solid: f64 = p
        .radius
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
        .sum();
    Ok(Packing {
        summary: PackSummary {
            count: p.len(),
            solid_fraction: solid / volume,
            mean_coordination: 2.0 * contacts.len() as f64 / p.len() as f64,
            largest_overlap_ratio: largest.max(0.0),
            kinetic_energy: p.kinetic_energy(),
            steps,
            timestep: dt,
            smallest_diameter: 2.0 * r_min,
            largest_diameter: 2.0 * r_max,
        },
        particles,
        lo: Vector3::zeros(),
        hi: Vector3::new(edge, edge, edge),
    })
}

/// Map x and y into [0, edge) (periodic directions).
fn wrap(mut p: Vector3<f64>, edge: f64) -> Vector3<f64> {
    for k in 0..2 {
        p[k] -= edge * (p[k] / edge).floor();
        if p[k] >= edge {
            p[k] -= edge;
        }
    }
    p
}
