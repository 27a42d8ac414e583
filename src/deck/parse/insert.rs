//! The filling fixes: `particletemplate/sphere`, `particledistribution/discrete` and
//! `insert/pack`, with LIGGGHTS 3.8's keywords, defaults and refusals.

use super::*;

/// A random seed: LIGGGHTS reads it with atoi and wants a positive number.
fn seed(a: &mut Args, what: &str) -> Result<u64, String> {
    let s = a.u64(what)?;
    if s == 0 {
        return Err(format!(
            "{what} must be a positive integer (LIGGGHTS: a prime > 10000)"
        ));
    }
    Ok(s)
}

/// `particletemplate/sphere SEED [atom_type T] [density constant RHO] [radius constant R]
/// [volume_limit V] [relative no]`.
pub(super) fn particle_template(a: &mut Args) -> Result<FixStyle, String> {
    let seed = seed(a, "the template seed")?;
    let (mut atom_type, mut density, mut radius, mut volume_limit) = (1, None, None, 1e-12);
    while let Some(w) = a.peek() {
        a.i += 1;
        match w {
            "atom_type" => atom_type = a.count("atom_type")?,
            "density" | "radius" => {
                match a.word(&format!("the {w} random style"))? {
                    "constant" => {}
                    s => {
                        return Err(format!(
                            "{w} style '{s}' is not supported (LIGGGHTS 3.8 has only 'constant': invalid {w} random style)"
                        ))
                    }
                }
                let v = a.positive(&format!(
                    "the {w} ({})",
                    if w == "radius" { "m" } else { "kg/m^3" }
                ))?;
                if w == "radius" {
                    radius = Some(v);
                } else {
                    density = Some(v);
                }
            }
            "volume_limit" => volume_limit = a.positive("volume_limit (m^3)")?,
            "relative" => {
                if a.yes_no("relative (yes or no)")? {
                    return Err("relative yes is not supported (radii relative to a reference radius are for other commands LIGGGHTS has and mcdem has not)".into());
                }
            }
            _ => {
                return Err(unknown(
                    "particletemplate/sphere keyword",
                    w,
                    &["atom_type", "density", "radius", "volume_limit", "relative"],
                ))
            }
        }
    }
    let density = density.ok_or("have to define 'density' (LIGGGHTS)")?;
    let radius = radius.ok_or("have to define 'radius' (LIGGGHTS)")?;
    let t = ParticleTemplate {
        seed,
        atom_type,
        density,
        radius,
        volume_limit,
    };
    if t.volume() < volume_limit {
        return Err(format!(
            "the particle volume {:e} m^3 is below volume_limit {volume_limit:e} m^3 (LIGGGHTS: Volume expectancy too small)",
            t.volume()
        ));
    }
    Ok(FixStyle::ParticleTemplate(t))
}

/// `particledistribution/discrete[/massbased|/numberbased] SEED N ID1 W1 ...`.
pub(super) fn particle_distribution(a: &mut Args, mass_based: bool) -> Result<FixStyle, String> {
    let seed = seed(a, "the distribution seed")?;
    let n = a.count("the number of templates")?;
    if n == 0 {
        return Err("illegal number of templates (at least 1)".into());
    }
    // Not `with_capacity(n)`: N is the deck's word, any size; the pairs must follow it.
    let mut templates: Vec<(String, f64)> = Vec::new();
    for k in 1..=n {
        let id = a.id(&format!("template ID {k} of {n}"))?;
        let w = a.non_negative(&format!("the weight of template {id}"))?;
        if templates.iter().any(|(t, _)| *t == id) {
            return Err(format!("cannot use the same template twice ({id})"));
        }
        templates.push((id, w));
    }
    if !a.done() {
        return Err(format!(
            "# of templates ({n}) does not match # of arguments"
        ));
    }
    if templates.iter().map(|t| t.1).sum::<f64>() <= 0.0 {
        return Err("the weights sum to 0".into());
    }
    Ok(FixStyle::ParticleDistribution(ParticleDistribution {
        seed,
        mass_based,
        templates,
    }))
}

/// `seed S distributiontemplate D`, which insert/pack and insert/stream begin with.
fn seed_and_distribution(a: &mut Args) -> Result<(u64, String), String> {
    if a.word("'seed'")? != "seed" {
        return Err("expected 'seed S distributiontemplate D' first".into());
    }
    let seed = seed(a, "the insertion seed")?;
    if a.word("'distributiontemplate'")? != "distributiontemplate" {
        return Err("expected 'distributiontemplate D' after the seed".into());
    }
    Ok((seed, a.id("the distribution fix ID")?))
}

/// The keywords of [`general_keyword`].
const GENERAL_KEYWORDS: [&str; 8] = [
    "verbose",
    "maxattempt",
    "start",
    "overlapcheck",
    "random_distribute",
    "compress_tags",
    "vel",
    "omega",
];

/// The seed and distribution of insert/pack and insert/stream, read, with the defaults of the
/// other keywords they share.
fn insert_common(a: &mut Args) -> Result<InsertCommon, String> {
    let (seed, distribution) = seed_and_distribution(a)?;
    Ok(InsertCommon {
        seed,
        distribution,
        maxattempt: 50,
        start: None,
        overlapcheck: true,
        velocity: InsertVelocity::Constant([0.0; 3]),
        omega: [0.0; 3],
        verbose: true,
    })
}

/// The keywords insert/pack and insert/stream read alike (`w` already read) into `c`; the ones
/// neither supports are refused, any other is unknown to the `style` (the message lists these
/// and its `keywords`).
fn general_keyword(
    a: &mut Args,
    style: &str,
    w: &str,
    keywords: &[&str],
    c: &mut InsertCommon,
) -> Result<(), String> {
    match w {
        "verbose" => c.verbose = a.yes_no("verbose (yes or no)")?,
        "maxattempt" => {
            c.maxattempt = a.u64("maxattempt")?;
            if c.maxattempt == 0 {
                return Err("maxattempt must be a positive integer".into());
            }
        }
        "start" => c.start = Some(a.u64("start (a time step)")?),
        "overlapcheck" => c.overlapcheck = a.yes_no("overlapcheck (yes or no)")?,
        // one process: exact and uncorrelated give the same statistics (LIGGGHTS docs)
        "random_distribute" => {
            a.keyword("random_distribute", &["exact", "uncorrelated"])?;
        }
        "compress_tags" => {
            if a.yes_no("compress_tags (yes or no)")? {
                return Err("compress_tags yes is not supported (mcdem never reuses IDs)".into());
            }
        }
        "vel" => c.velocity = insert_velocity(a)?,
        "omega" => {
            a.keyword("the omega style", &["constant"])?;
            c.omega = a.vec3("the angular velocity (rad/s)")?;
        }
        "orientation" | "set_property" | "duration" | "extrude_length" => {
            return Err(format!("{style} keyword '{w}' is not supported"))
        }
        _ => {
            let all = [&GENERAL_KEYWORDS[..], keywords].concat();
            return Err(unknown(&format!("{style} keyword"), w, &all));
        }
    }
    Ok(())
}

/// `insert/pack seed S distributiontemplate D [general keywords] [pack keywords]`.
pub(super) fn insert_pack(a: &mut Args) -> Result<FixStyle, String> {
    let mut p = InsertPack {
        common: insert_common(a)?,
        insert_every: None,
        all_in: false,
        region: String::new(),
        target: PackTarget::Particles(0),
        ntry_mc: 100_000,
    };
    let mut every = false;
    let mut targets = 0;
    const KEYWORDS: &[&str] = &[
        "insert_every",
        "all_in",
        "region",
        "volumefraction_region",
        "particles_in_region",
        "mass_in_region",
        "check_dist_from_subdomain_border",
        "ntry_mc",
    ];
    while let Some(w) = a.peek() {
        a.i += 1;
        match w {
            "insert_every" => {
                every = true;
                p.insert_every = match a.peek() {
                    Some("once") => {
                        a.i += 1;
                        None
                    }
                    _ => {
                        let n = a.u64("insert_every (once or a number of steps)")?;
                        if n == 0 {
                            return Err(
                                "insert_every must be 'once' or a positive number of steps".into(),
                            );
                        }
                        Some(n)
                    }
                }
            }
            "all_in" => p.all_in = a.yes_no("all_in (yes or no)")?,
            "check_dist_from_subdomain_border" => {
                a.yes_no("check_dist_from_subdomain_border (yes or no)")?;
            }
            "region" => p.region = a.id("the region ID")?,
            "volumefraction_region" => {
                let v = a.f64("volumefraction_region")?;
                if !(v > 0.0 && v < 1.0) {
                    return Err(format!("volumefraction_region {v}: must be in (0, 1)"));
                }
                p.target = PackTarget::VolumeFraction(v);
                targets += 1;
            }
            "particles_in_region" => {
                let n = a.u64("particles_in_region")?;
                if n == 0 {
                    return Err("'ntotal_region' > 0 required (particles_in_region)".into());
                }
                p.target = PackTarget::Particles(n);
                targets += 1;
            }
            "mass_in_region" => {
                p.target = PackTarget::Mass(a.positive("mass_in_region (kg)")?);
                targets += 1;
            }
            "ntry_mc" => {
                p.ntry_mc = a.u64("ntry_mc")?;
                if p.ntry_mc < 1000 {
                    return Err("ntry_mc must be > 1000".into());
                }
            }
            _ => general_keyword(a, "insert/pack", w, KEYWORDS, &mut p.common)?,
        }
    }
    if p.region.is_empty() {
        return Err("must define an insertion region ('region ID')".into());
    }
    if !every {
        return Err("must define 'insert_every' (once or a number of steps)".into());
    }
    if targets != 1 {
        return Err("must define exactly one keyword out of 'volumefraction_region', 'particles_in_region', and 'mass_in_region'".into());
    }
    Ok(FixStyle::InsertPack(p))
}

/// `vel constant|uniform|gaussian ...` (the keyword already read).
fn insert_velocity(a: &mut Args) -> Result<InsertVelocity, String> {
    let style = a.keyword("the vel style", &["constant", "uniform", "gaussian"])?;
    let mean = a.vec3("the mean velocity (m/s)")?;
    Ok(match style {
        "constant" => InsertVelocity::Constant(mean),
        s => {
            let spread = a.vec3("the velocity fluctuation (m/s)")?;
            if spread.iter().any(|v| *v < 0.0) {
                return Err(format!("vel {s}: the fluctuation must be >= 0"));
            }
            if s == "uniform" {
                InsertVelocity::Uniform(mean, spread)
            } else {
                InsertVelocity::Gaussian(mean, spread)
            }
        }
    })
}

pub(super) fn insert_stream(a: &mut Args) -> Result<FixStyle, String> {
    let mut p = InsertStream {
        common: insert_common(a)?,
        total: StreamTotal::Unlimited,
        rate: StreamRate::Particles(0.0),
        insert_every: None,
        extrude_length: None,
        face: String::new(),
    };
    let (mut totals, mut rates) = (0, 0);
    const KEYWORDS: &[&str] = &[
        "nparticles",
        "mass",
        "particlerate",
        "massrate",
        "insert_every",
        "all_in",
        "insertion_face",
        "extrude_length",
        "parallel",
    ];
    while let Some(w) = a.peek() {
        a.i += 1;
        match w {
            "nparticles" | "mass" => {
                totals += 1;
                p.total = if a.peek() == Some("INF") {
                    a.i += 1;
                    StreamTotal::Unlimited
                } else if w == "nparticles" {
                    StreamTotal::Particles(a.u64("nparticles (a count or INF)")?)
                } else {
                    StreamTotal::Mass(a.positive("mass (kg or INF)")?)
                };
            }
            "particlerate" => {
                rates += 1;
                p.rate = StreamRate::Particles(a.positive("particlerate (1/s)")?);
            }
            "massrate" => {
                rates += 1;
                p.rate = StreamRate::Mass(a.positive("massrate (kg/s)")?);
            }
            "insert_every" => {
                let n = a.u64("insert_every (steps)")?;
                if n == 0 {
                    return Err("'insert_every' must be > 0".into());
                }
                p.insert_every = Some(n);
            }
            "all_in" => {
                if a.yes_no("all_in (yes or no)")? {
                    return Err("all_in yes is not supported for insert/stream (LIGGGHTS needs a fix mesh/surface/planar face for it)".into());
                }
            }
            "parallel" => {
                a.yes_no("parallel (yes or no)")?;
            }
            "insertion_face" => p.face = a.id("the insertion face (a fix mesh/surface ID)")?,
            "extrude_length" => p.extrude_length = Some(a.positive("extrude_length (m)")?),
            _ => general_keyword(a, "insert/stream", w, KEYWORDS, &mut p.common)?,
        }
    }
    if p.face.is_empty() {
        return Err("must define an insertion face (insertion_face MESH)".into());
    }
    match (p.insert_every, p.extrude_length) {
        (None, None) => return Err("must define either 'insert_every' or 'extrude_length'".into()),
        (Some(_), Some(_)) => {
            return Err("must not provide both 'insert_every' and 'extrude_length'".into())
        }
        _ => {}
    }
    if totals != 1 {
        return Err("must define either 'nparticles' or 'mass' (one of them)".into());
    }
    if rates != 1 {
        return Err("must define either 'massrate' or 'particlerate' (one of them)".into());
    }
    Ok(FixStyle::InsertStream(p))
}

#[cfg(test)]
mod tests {
    use super::super::tests::{fix, refused};
    use super::super::*;

    #[test]
    fn filling_fixes() {
        // LIGGGHTS' packing example
        match fix("fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.005") {
        FixStyle::ParticleTemplate(t) => {
            assert_eq!((t.seed, t.atom_type, t.density, t.radius), (15485863, 1, 2500.0, 0.005));
        }
        f => panic!("{f:?}"),
    }
        refused(&[
            ("fix p all particletemplate/sphere 1 density constant 2500 radius gaussian number 1 0.1", "radius style 'gaussian' is not supported"),
            ("fix p all particletemplate/sphere 1 density constant 2500", "'radius'"),
            ("fix p all particletemplate/sphere 1 radius constant 1e-6 density constant 1", "volume_limit"),
        ]);
        match fix("fix pdd1 all particledistribution/discrete 32452843 2 pts1 0.3 pts2 0.7") {
            FixStyle::ParticleDistribution(d) => {
                assert!(d.mass_based);
                assert_eq!(
                    d.templates,
                    vec![("pts1".into(), 0.3), ("pts2".into(), 0.7)]
                );
            }
            f => panic!("{f:?}"),
        }
        match fix("fix pdd1 all particledistribution/discrete/numberbased 3 1 pts1 1") {
            FixStyle::ParticleDistribution(d) => assert!(!d.mass_based),
            f => panic!("{f:?}"),
        }
        refused(&[
            (
                "fix pdd1 all particledistribution/discrete 3 2 pts1 0.3",
                "template ID 2 of 2",
            ),
            (
                "fix pdd1 all particledistribution/discrete 3 2 a 0.3 a 0.7",
                "twice",
            ),
            // A huge N is missing its pairs (before: an abort, allocating room for them).
            (
                "fix pdd1 all particledistribution/discrete 3 99999999999999999 pts1 1",
                "template ID 2 of 99999999999999999",
            ),
        ]);
        match fix("fix ins nve_group insert/pack seed 32452843 distributiontemplate pdd1 maxattempt 100 insert_every 3000 overlapcheck yes all_in yes vel constant 0.0 0.0 -0.2 region bc particles_in_region 250 ntry_mc 10000") {
        FixStyle::InsertPack(p) => {
            assert_eq!((p.common.seed, p.common.maxattempt, p.insert_every, p.ntry_mc), (32452843, 100, Some(3000), 10000));
            assert!(p.common.overlapcheck && p.all_in);
            assert_eq!(p.common.velocity, InsertVelocity::Constant([0.0, 0.0, -0.2]));
            assert_eq!((p.region.as_str(), p.target), ("bc", PackTarget::Particles(250)));
        }
        f => panic!("{f:?}"),
    }
        let base =
            "fix ins all insert/pack seed 5 distributiontemplate pdd1 insert_every once region r";
        refused(&[
            (base, "exactly one keyword out of"),
            (&format!("{base} volumefraction_region 0.3 mass_in_region 1"), "exactly one"),
            (&format!("{base} volumefraction_region 1.3"), "(0, 1)"),
            (&format!("{base} particles_in_region 3 ntry_mc 10"), "ntry_mc must be > 1000"),
            ("fix ins all insert/pack seed 5 distributiontemplate pdd1 region r particles_in_region 3", "insert_every"),
            (&format!("{base} particles_in_region 3 foo 1"), "unknown insert/pack keyword 'foo'"),
        ]);
    }
}
