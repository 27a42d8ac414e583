//! The types of the filling fixes: `particletemplate/sphere`, `particledistribution/discrete`
//! and `insert/pack` (LIGGGHTS 3.8 semantics, docs/deck-insert.md).

/// `fix ID group particletemplate/sphere SEED [atom_type T] density constant RHO radius constant R
/// [volume_limit V] [relative no]`. LIGGGHTS 3.8 knows only the `constant` style for radius and
/// density ("invalid radius random style" otherwise), and so does mcdem.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleTemplate {
    /// SEED (LIGGGHTS wants a prime > 10000; a constant template draws no random numbers).
    pub seed: u64,
    /// `atom_type T` (default 1).
    pub atom_type: usize,
    /// `density constant RHO`, kg/m³ (> 0, obligatory).
    pub density: f64,
    /// `radius constant R`, m (> 0, obligatory).
    pub radius: f64,
    /// `volume_limit V` (default 1e-12 m³): a smaller particle volume is refused.
    pub volume_limit: f64,
}

impl ParticleTemplate {
    /// The particle volume 4/3·π·R³, m³.
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
    /// The particle mass ρ·V, kg.
    pub fn mass(&self) -> f64 {
        self.density * self.volume()
    }
}

/// `fix ID group particledistribution/discrete[/massbased|/numberbased] SEED N ID1 W1 ... IDN WN`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleDistribution {
    /// SEED of the draws of the per-template counts.
    pub seed: u64,
    /// Weights are mass fractions (`discrete`, `discrete/massbased`), else number fractions.
    pub mass_based: bool,
    /// The template fix IDs with their weights (≥ 0, normalised by the executor).
    pub templates: Vec<(String, f64)>,
}

/// How many particles `insert/pack` wants in its region.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PackTarget {
    /// `volumefraction_region VF`, 0 < VF < 1.
    VolumeFraction(f64),
    /// `particles_in_region N`, N ≥ 1.
    Particles(u64),
    /// `mass_in_region M`, kg > 0.
    Mass(f64),
}

/// The velocity given to inserted particles (`vel constant|uniform|gaussian`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InsertVelocity {
    /// `vel constant vx vy vz`.
    Constant([f64; 3]),
    /// `vel uniform vx vy vz dvx dvy dvz`: mean ± a uniform fluctuation of amplitude dv.
    Uniform([f64; 3], [f64; 3]),
    /// `vel gaussian vx vy vz sx sy sz`: mean plus a normal fluctuation of deviation s.
    Gaussian([f64; 3], [f64; 3]),
}

/// What `insert/pack` and `insert/stream` read alike: the seed, the distribution and the
/// general keywords.
#[derive(Clone, Debug, PartialEq)]
pub struct InsertCommon {
    /// `seed S`.
    pub seed: u64,
    /// `distributiontemplate D`: the `particledistribution/discrete` fix.
    pub distribution: String,
    /// `maxattempt MA` (default 50): at most MA·n positions are tried for n particles.
    pub maxattempt: u64,
    /// `start TS`: the first insertion step (default: the step after the fix is defined).
    pub start: Option<u64>,
    /// `overlapcheck yes|no` (default yes).
    pub overlapcheck: bool,
    /// `vel ...` (default constant 0 0 0).
    pub velocity: InsertVelocity,
    /// `omega constant wx wy wz` (default 0 0 0), rad/s.
    pub omega: [f64; 3],
    /// `verbose yes|no` (default yes): a line per insertion.
    pub verbose: bool,
}

/// `fix ID group insert/pack seed S distributiontemplate D insert_every once|N region R
/// volumefraction_region VF|particles_in_region N|mass_in_region M [keywords]`.
#[derive(Clone, Debug, PartialEq)]
pub struct InsertPack {
    /// The keywords insert/pack and insert/stream share.
    pub common: InsertCommon,
    /// `insert_every N`; `None` for `once`.
    pub insert_every: Option<u64>,
    /// `all_in yes|no` (default no): the whole sphere inside the region, not only its centre.
    pub all_in: bool,
    /// `region R`: the insertion region (static).
    pub region: String,
    /// The one target of the three.
    pub target: PackTarget,
    /// `ntry_mc N` (default 100000, ≥ 1000): Monte-Carlo points for the region volume.
    pub ntry_mc: u64,
}

/// How many particles `insert/stream` inserts in all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StreamTotal {
    /// `nparticles N`.
    Particles(u64),
    /// `mass M`, kg: ⌊M / m̄⌋ particles, m̄ the distribution's expected mass.
    Mass(f64),
    /// `nparticles INF` or `mass INF`: no limit.
    Unlimited,
}

/// The insertion rate of `insert/stream`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StreamRate {
    /// `particlerate R`, particles per second.
    Particles(f64),
    /// `massrate R`, kg/s.
    Mass(f64),
}

/// `fix ID group insert/stream seed S distributiontemplate D nparticles N|mass M
/// particlerate R|massrate R insertion_face MESH extrude_length L|insert_every N [keywords]`.
#[derive(Clone, Debug, PartialEq)]
pub struct InsertStream {
    /// The keywords insert/pack and insert/stream share (the component of `vel` along the
    /// face normal must not be 0).
    pub common: InsertCommon,
    /// `nparticles` or `mass`.
    pub total: StreamTotal,
    /// `particlerate` or `massrate`.
    pub rate: StreamRate,
    /// `insert_every N` (exclusive with `extrude_length`).
    pub insert_every: Option<u64>,
    /// `extrude_length L`, m (exclusive with `insert_every`).
    pub extrude_length: Option<f64>,
    /// `insertion_face MESH`: a planar `fix mesh/surface`.
    pub face: String,
}
