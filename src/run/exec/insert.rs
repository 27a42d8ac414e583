//! Filling: `fix particletemplate/sphere`, `fix particledistribution/discrete` and
//! `fix insert/pack`, with LIGGGHTS 3.8's statistics (not its random numbers; docs/deck-insert.md).
//!
//! At each insertion step `insert/pack` counts what its region holds (centres inside, or whole
//! spheres with `all_in yes`), computes how many particles are missing for its target
//! (volume fraction and mass targets are rounded stochastically, as LIGGGHTS does), splits them
//! over the templates by their number fractions (exactly: floors plus the remainders drawn in
//! proportion), and places them largest first at random points of the region, at least one
//! radius from the box faces, each on one of at most `maxattempt`·n tries without overlapping
//! any particle (`overlapcheck yes`).

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::deck::command::*;
use crate::deck::DeckError;
use crate::engine::ParticleSpec;
use crate::pack::insert::SphereGrid;

use super::state::*;
use super::{err, Executor};

/// The most particles one insertion draws (their list alone would otherwise exhaust the memory
/// for counts such as `particles_in_region 1e14`).
pub const MAX_INSERT: u64 = 10_000_000;

/// The deck state of a filling fix.
pub(crate) enum Fill {
    Template { spec: ParticleTemplate, mask: u32 },
    Distribution(Box<DistributionState>),
    Pack(Box<PackState>),
    Stream(Box<super::stream::StreamState>),
}

/// A discrete distribution with its templates resolved, largest particle volume first.
pub(crate) struct DistributionState {
    /// (template fix ID, template, the template fix's group bits).
    templates: Vec<(String, ParticleTemplate, u32)>,
    /// Number fraction of each template (sums to 1).
    number: Vec<f64>,
    /// Expected particle volume (m³) and mass (kg) of one draw.
    vol_expect: f64,
    mass_expect: f64,
    mask: u32,
    rng: ChaCha8Rng,
}

/// `insert/pack` between insertions.
pub(crate) struct PackState {
    spec: InsertPack,
    region: Region,
    mask: u32,
    /// The first insertion step.
    first: u64,
    /// The region's volume (m³; analytic when it lies in the box, else Monte Carlo).
    region_volume: f64,
    rng: ChaCha8Rng,
    /// Particles and mass inserted so far (LIGGGHTS' `f_ID[1]`, `f_ID[2]`).
    pub(crate) inserted: u64,
    pub(crate) mass: f64,
}

impl PackState {
    /// `reset_timestep`: the insertion schedule moves by `delta` steps (LIGGGHTS'
    /// FixInsert::reset_timestep).
    pub(super) fn shift_steps(&mut self, delta: i64) {
        let every = self.spec.insert_every.unwrap_or(1);
        self.first = super::stream::phase(self.first as i64 + delta, every);
    }
}

pub(super) fn seeded(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// C's `%e`: 6 decimals and a signed two-digit exponent.
pub(super) fn printf_e(x: f64) -> String {
    let s = format!("{x:.6e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let (sign, digits) = e.strip_prefix('-').map_or(("+", e), |d| ("-", d));
            format!("{m}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

/// A standard normal number (Box–Muller).
pub(super) fn normal(rng: &mut impl Rng) -> f64 {
    let u: f64 = 1.0 - rng.gen::<f64>();
    let v: f64 = rng.gen();
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

impl State {
    pub(super) fn fill(&self, id: &str) -> Option<&Fill> {
        self.fixes.iter().find_map(|f| match &f.kind {
            FixKind::Fill(x) if f.id == id => Some(&**x),
            _ => None,
        })
    }

    /// The bounding box of `r` clipped to the simulation box.
    fn clipped_bounds(&self, r: &Region) -> Result<([f64; 3], [f64; 3]), String> {
        let b = self
            .box_spec
            .ok_or("insert/pack needs the simulation box (create_box first)")?;
        let lo: [f64; 3] = std::array::from_fn(|k| {
            if r.outside {
                b.lo[k]
            } else {
                r.lo[k].max(b.lo[k])
            }
        });
        let hi: [f64; 3] = std::array::from_fn(|k| {
            if r.outside {
                b.hi[k]
            } else {
                r.hi[k].min(b.hi[k])
            }
        });
        if (0..3).any(|k| hi[k] <= lo[k]) {
            return Err(format!(
                "region '{}' does not meet the simulation box",
                r.id
            ));
        }
        Ok((lo, hi))
    }

    /// The state of a new filling fix.
    pub(super) fn fill_kind(&self, f: &Fix, mask: u32) -> Result<Fill, String> {
        Ok(match &f.style {
            FixStyle::ParticleTemplate(t) => {
                if let Some(b) = self.box_spec {
                    if t.atom_type > b.ntypes {
                        return Err(format!(
                            "atom_type {} is outside 1..{} (create_box)",
                            t.atom_type, b.ntypes
                        ));
                    }
                }
                Fill::Template {
                    spec: t.clone(),
                    mask,
                }
            }
            FixStyle::ParticleDistribution(d) => {
                let mut templates = Vec::new();
                for (id, _) in &d.templates {
                    match self.fill(id) {
                        Some(Fill::Template { spec, mask }) => {
                            templates.push((id.clone(), spec.clone(), *mask))
                        }
                        _ => {
                            return Err(format!(
                                "invalid ID for fix particletemplate provided: no fix particletemplate/sphere '{id}'"
                            ))
                        }
                    }
                }
                let sum: f64 = d.templates.iter().map(|t| t.1).sum();
                // mass fractions to number fractions: w_i / m_i, normalised
                let mut number: Vec<f64> = d
                    .templates
                    .iter()
                    .zip(&templates)
                    .map(|((_, w), (_, t, _))| w / sum / if d.mass_based { t.mass() } else { 1.0 })
                    .collect();
                let total: f64 = number.iter().sum();
                number.iter_mut().for_each(|w| *w /= total);
                let mut order: Vec<usize> = (0..templates.len()).collect();
                // largest first (stable: equal volumes keep the deck's order)
                order.sort_by(|&a, &b| templates[b].1.volume().total_cmp(&templates[a].1.volume()));
                let templates: Vec<_> = order.iter().map(|&k| templates[k].clone()).collect();
                let number: Vec<f64> = order.iter().map(|&k| number[k]).collect();
                let vol_expect = templates
                    .iter()
                    .zip(&number)
                    .map(|(t, w)| w * t.1.volume())
                    .sum();
                let mass_expect = templates
                    .iter()
                    .zip(&number)
                    .map(|(t, w)| w * t.1.mass())
                    .sum();
                Fill::Distribution(Box::new(DistributionState {
                    templates,
                    number,
                    vol_expect,
                    mass_expect,
                    mask,
                    rng: seeded(d.seed),
                }))
            }
            FixStyle::InsertPack(p) => {
                match self.fill(&p.common.distribution) {
                    Some(Fill::Distribution(_)) => {}
                    _ => {
                        return Err(format!(
                            "no fix particledistribution/discrete '{}' (distributiontemplate)",
                            p.common.distribution
                        ))
                    }
                }
                let region = self
                    .regions
                    .get(&p.region)
                    .cloned()
                    .ok_or_else(|| format!("region ID '{}' does not exist", p.region))?;
                let b = self
                    .box_spec
                    .ok_or("insert/pack needs the simulation box (create_box first)")?;
                let outside = (0..3).any(|k| region.lo[k] < b.lo[k] || region.hi[k] > b.hi[k]);
                if outside && !region.outside {
                    let fixed = (0..3).any(|k| {
                        (region.lo[k] < b.lo[k] && self.boundary[k][0] == BoundaryKind::Fixed)
                            || (region.hi[k] > b.hi[k]
                                && self.boundary[k][1] == BoundaryKind::Fixed)
                    });
                    if fixed {
                        return Err(format!("insertion region '{}' extends outside the simulation box and a fixed boundary is used (LIGGGHTS refuses it; use non-fixed boundaries)", region.id));
                    }
                }
                let mut rng = seeded(p.common.seed);
                let region_volume = if !outside && !region.outside {
                    region.shape_volume()
                } else {
                    let (lo, hi) = self.clipped_bounds(&region)?;
                    let hits = (0..p.ntry_mc)
                        .filter(|_| {
                            let x: [f64; 3] =
                                std::array::from_fn(|k| lo[k] + rng.gen::<f64>() * (hi[k] - lo[k]));
                            region.contains(&x)
                        })
                        .count();
                    hits as f64 / p.ntry_mc as f64 * (0..3).map(|k| hi[k] - lo[k]).product::<f64>()
                };
                if region_volume.is_nan() || region_volume <= 0.0 {
                    return Err(format!(
                        "region '{}': the volume calculation with Monte Carlo failed (no point of {} inside; raise ntry_mc)",
                        region.id, p.ntry_mc
                    ));
                }
                let step = self.step();
                Fill::Pack(Box::new(PackState {
                    spec: p.clone(),
                    region,
                    mask,
                    first: p.common.start.unwrap_or(step + 1).max(step + 1),
                    region_volume,
                    rng,
                    inserted: 0,
                    mass: 0.0,
                }))
            }
            FixStyle::InsertStream(p) => self.stream_kind(p, mask)?,
            _ => unreachable!("not a filling fix"),
        })
    }
}

/// One particle to place.
pub(super) struct Draw {
    pub(super) radius: f64,
    pub(super) density: f64,
    pub(super) atom_type: usize,
    pub(super) mask: u32,
}

impl DistributionState {
    /// The distribution's expected particle mass, kg.
    pub(super) fn mass_expect(&self) -> f64 {
        self.mass_expect
    }

    /// The largest particle radius of the distribution, m.
    pub(super) fn max_radius(&self) -> f64 {
        self.templates
            .iter()
            .map(|t| t.1.radius)
            .fold(0.0, f64::max)
    }

    /// `wanted` particles split over the templates by number fraction (floors, then the rest
    /// drawn in proportion to the remainders), largest first; `mask`: the inserting fix's
    /// group bits.
    pub(super) fn draws(&mut self, wanted: u64, mask: u32) -> Result<Vec<Draw>, String> {
        if wanted > MAX_INSERT {
            return Err(format!(
                "{wanted} particles to insert at once is out of range: allowed at most {MAX_INSERT} (ask for fewer: the particle count, mass or volume fraction of the insertion)"
            ));
        }
        // Split over the templates: floors, then the rest drawn in proportion to the remainders.
        let exact: Vec<f64> = self.number.iter().map(|w| w * wanted as f64).collect();
        let mut counts: Vec<u64> = exact.iter().map(|x| x.floor() as u64).collect();
        let rest: Vec<f64> = exact
            .iter()
            .zip(&counts)
            .map(|(x, c)| x - *c as f64)
            .collect();
        let gap = wanted - counts.iter().sum::<u64>();
        let rest_sum: f64 = rest.iter().sum();
        for _ in 0..gap {
            let mut r = self.rng.gen::<f64>() * rest_sum;
            let mut j = 0;
            while j + 1 < rest.len() && r >= rest[j] {
                r -= rest[j];
                j += 1;
            }
            counts[j] += 1;
        }
        let mut draws = Vec::with_capacity(wanted as usize);
        for ((_, t, tmask), &c) in self.templates.iter().zip(&counts) {
            for _ in 0..c {
                draws.push(Draw {
                    radius: t.radius,
                    density: t.density,
                    atom_type: t.atom_type,
                    mask: tmask | self.mask | mask,
                });
            }
        }
        Ok(draws)
    }
}

impl Executor<'_> {
    /// Before step `current + 1`: the insertions of every `insert/pack` due at that step.
    pub(super) fn fill_before_step(&mut self, s: &Statement) -> Result<(), DeckError> {
        let next = self.st.step() + 1;
        for k in 0..self.st.fixes.len() {
            let FixKind::Fill(f) = &self.st.fixes[k].kind else {
                continue;
            };
            let (style, lines) = match &**f {
                Fill::Stream(_) => ("insert/stream", self.st.stream_before_step(k, next)),
                Fill::Pack(p)
                    if next == p.first
                        || p.spec
                            .insert_every
                            .is_some_and(|e| next > p.first && (next - p.first) % e == 0) =>
                {
                    ("insert/pack", self.st.insert_pack(k, next))
                }
                _ => continue,
            };
            let lines = lines.map_err(|m| {
                let f = &self.st.fixes[k];
                err(s, format!("fix {style} {} ({}): {m}", f.id, f.origin))
            })?;
            for l in lines {
                self.say(&l);
            }
        }
        Ok(())
    }
}

impl State {
    /// One insertion of the `insert/pack` fix `k` at step `step`; returns the lines to print.
    fn insert_pack(&mut self, k: usize, step: u64) -> Result<Vec<String>, String> {
        let id = self.fixes[k].id.clone();
        let FixKind::Fill(f) = &mut self.fixes[k].kind else {
            unreachable!()
        };
        let Fill::Pack(pack) = &mut **f else {
            unreachable!()
        };
        // Take the pack state out so the distribution and particles can be borrowed.
        let mut pack = std::mem::replace(
            pack,
            Box::new(PackState {
                spec: pack.spec.clone(),
                region: pack.region.clone(),
                mask: 0,
                first: 0,
                region_volume: 0.0,
                rng: seeded(0),
                inserted: 0,
                mass: 0.0,
            }),
        );
        let result = self.insert_pack_with(&mut pack, &id, step);
        if let FixKind::Fill(f) = &mut self.fixes[k].kind {
            **f = Fill::Pack(pack);
        }
        result
    }

    fn insert_pack_with(
        &mut self,
        pack: &mut PackState,
        id: &str,
        step: u64,
    ) -> Result<Vec<String>, String> {
        let spec = pack.spec.clone();
        let region = pack.region.clone();
        let in_region = |x: &Vector3<f64>, r: f64| {
            if spec.all_in {
                region.contains_sphere(&[x.x, x.y, x.z], r)
            } else {
                region.contains(&[x.x, x.y, x.z])
            }
        };
        // What the region holds now (all particles, not only the fix group).
        let (mut n_in, mut vol_in, mut mass_in) = (0u64, 0.0, 0.0);
        {
            let p = self.parts();
            for i in 0..p.len() {
                if in_region(&p.position[i], p.radius[i]) {
                    n_in += 1;
                    vol_in += 4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3);
                    mass_in += p.mass[i];
                }
            }
        }
        let dist_k = self
            .fixes
            .iter()
            .position(|f| {
                f.id == spec.common.distribution
                    && matches!(&f.kind, FixKind::Fill(x) if matches!(&**x, Fill::Distribution(_)))
            })
            .ok_or_else(|| {
                format!(
                    "the distribution '{}' was removed",
                    spec.common.distribution
                )
            })?;
        let FixKind::Fill(dk) = &mut self.fixes[dist_k].kind else {
            unreachable!()
        };
        let Fill::Distribution(dist) = &mut **dk else {
            unreachable!()
        };
        let u: f64 = pack.rng.gen();
        let wanted = match spec.target {
            PackTarget::VolumeFraction(vf) => {
                ((vf * pack.region_volume - vol_in) / dist.vol_expect + u).floor()
            }
            PackTarget::Particles(n) => n as f64 - n_in as f64,
            PackTarget::Mass(m) => ((m - mass_in) / dist.mass_expect + u).floor(),
        }
        .max(0.0) as u64;
        let draws = dist.draws(wanted, pack.mask)?;
        let r_new = draws.iter().map(|d| d.radius).fold(0.0, f64::max);
        // Place them, largest first (the distribution's order).
        let b = self.box_spec.expect("checked at the fix");
        let periodic = [0, 1, 2].map(|k| self.boundary[k][0] == BoundaryKind::Periodic);
        let (lo, hi) = self.clipped_bounds(&region)?;
        let r_old = {
            let p = self.parts();
            p.radius.iter().cloned().fold(0.0, f64::max)
        };
        let mut grid = SphereGrid::new(b.lo.into(), b.hi.into(), r_new.max(r_old), periodic);
        if spec.common.overlapcheck {
            let p = self.parts();
            let reach = r_new + r_old;
            for i in 0..p.len() {
                let x = p.position[i];
                let near =
                    (0..3).all(|k| periodic[k] || (x[k] > lo[k] - reach && x[k] < hi[k] + reach));
                if near {
                    grid.insert(x, p.radius[i]);
                }
            }
        }
        let max_tries = wanted.saturating_mul(spec.common.maxattempt);
        let mut tries = 0u64;
        let mut placed: Vec<(Vector3<f64>, &Draw)> = Vec::with_capacity(draws.len());
        let rng = &mut pack.rng;
        'particles: for d in &draws {
            let r = d.radius;
            while tries < max_tries {
                // a random point of the region (rejection from its clipped bounding box)
                let mut x = Vector3::zeros();
                let mut found = false;
                for _ in 0..1_000_000 {
                    for k in 0..3 {
                        x[k] = lo[k] + rng.gen::<f64>() * (hi[k] - lo[k]);
                    }
                    if in_region(&x, r) {
                        found = true;
                        break;
                    }
                }
                if !found {
                    return Err(format!(
                        "no point of region '{}' in a million tries holds a sphere of radius {r:e} m (all_in {})",
                        region.id,
                        if spec.all_in { "yes" } else { "no" }
                    ));
                }
                tries += 1;
                // LIGGGHTS keeps inserted spheres one radius from the (sub)domain's faces
                if (0..3).any(|k| x[k] - b.lo[k] < r || b.hi[k] - x[k] < r) {
                    continue;
                }
                if spec.common.overlapcheck && grid.overlaps(&x, r) {
                    continue;
                }
                if spec.common.overlapcheck {
                    grid.insert(x, r);
                }
                placed.push((x, d));
                continue 'particles;
            }
            break;
        }
        let first_id = self.parts().id.iter().cloned().max().unwrap_or(0) + 1;
        let mut mass = 0.0;
        let n_placed = placed.len();
        for (next_id, (x, d)) in (first_id..).zip(placed) {
            let m = crate::engine::sphere_mass(d.radius, d.density);
            let jitter = |rng: &mut ChaCha8Rng| -> [f64; 3] {
                match spec.common.velocity {
                    InsertVelocity::Constant(v) => v,
                    InsertVelocity::Uniform(v, a) => {
                        std::array::from_fn(|k| v[k] + a[k] * (2.0 * rng.gen::<f64>() - 1.0))
                    }
                    InsertVelocity::Gaussian(v, sd) => {
                        std::array::from_fn(|k| v[k] + sd[k] * normal(rng))
                    }
                }
            };
            let v = jitter(&mut pack.rng);
            self.add_particle(
                &ParticleSpec {
                    id: next_id,
                    atom_type: d.atom_type as u32,
                    group: d.mask,
                    radius: d.radius,
                    mass: m,
                    position: x,
                    velocity: Vector3::from(v),
                    omega: Vector3::from(spec.common.omega),
                },
                d.density,
            )?;
            mass += m;
        }
        pack.inserted += n_placed as u64;
        pack.mass += mass;
        let mut lines = Vec::new();
        if (n_placed as u64) < wanted {
            lines.push(format!(
                "WARNING: Particle insertion: Less insertions than requested ({n_placed} of {wanted}; fix insert/pack {id}, maxattempt {})",
                spec.common.maxattempt
            ));
        }
        if spec.common.verbose {
            lines.push(format!(
                "INFO: Particle insertion {id}: inserted {n_placed} particle templates (mass {}) at step {step}\n - a total of {} particle templates (mass {}) inserted so far.",
                printf_e(mass), pack.inserted, printf_e(pack.mass)
            ));
        }
        Ok(lines)
    }
}
