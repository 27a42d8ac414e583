//! Set-up commands: units, atom style, box and boundaries, regions, lattice, atoms, `set`,
//! groups, neighbour settings, `echo`, `log`.

use super::*;

pub(super) fn units(a: &mut Args) -> Result<Command, String> {
    match a.word("the unit system")? {
        "si" => Ok(Command::Units),
        w => Err(format!(
            "unit system '{w}' is not supported: mcdem works in SI only (units si)"
        )),
    }
}

pub(super) fn atom_style(a: &mut Args) -> Result<Command, String> {
    match a.keyword("atom style", &["sphere", "granular"])? {
        "sphere" => Ok(Command::AtomStyle(AtomStyle::Sphere)),
        _ => Ok(Command::AtomStyle(AtomStyle::Granular)),
    }
}

pub(super) fn atom_modify(a: &mut Args) -> Result<Command, String> {
    if a.done() {
        return Err("missing keyword (map, sort, id)".into());
    }
    let mut sort = None;
    while !a.done() {
        match a.keyword("atom_modify keyword", &["map", "sort", "id"])? {
            "map" => {
                a.keyword("map style", &["array", "hash"])?;
            }
            "sort" => {
                sort = Some(AtomSort {
                    every: a.u64("the sort interval")?,
                    binsize: a.non_negative("the sort bin size")?,
                });
            }
            _ => {
                a.yes_no("id")?;
            }
        }
    }
    Ok(Command::AtomModify { sort })
}

pub(super) fn boundary(a: &mut Args) -> Result<Command, String> {
    let mut b = [[BoundaryKind::Periodic; 2]; 3];
    for (d, dim) in ["x", "y", "z"].iter().enumerate() {
        let w = a.word(&format!("the {dim} boundary"))?;
        let kind = |c: char| match c {
            'p' => Ok(BoundaryKind::Periodic),
            'f' => Ok(BoundaryKind::Fixed),
            's' => Ok(BoundaryKind::Shrink),
            'm' => Ok(BoundaryKind::ShrinkMin),
            _ => Err(format!(
                "{dim} boundary '{w}': each side is p, f, s or m (e.g. 'p' or 'fm')"
            )),
        };
        let chars: Vec<char> = w.chars().collect();
        b[d] = match chars.as_slice() {
            [c] => [kind(*c)?, kind(*c)?],
            [lo, hi] => [kind(*lo)?, kind(*hi)?],
            _ => return Err(format!("{dim} boundary '{w}': expected one or two letters")),
        };
        let periodic = b[d].map(|k| k == BoundaryKind::Periodic);
        if periodic[0] != periodic[1] {
            return Err(format!(
                "{dim} boundary '{w}': a periodic side needs a periodic opposite side"
            ));
        }
    }
    Ok(Command::Boundary(b))
}

pub(super) fn newton(a: &mut Args) -> Result<Command, String> {
    let pair = a.yes_no("on or off")?;
    if !a.done() {
        a.yes_no("the bond setting (on or off)")?;
    }
    Ok(Command::Newton(pair))
}

pub(super) fn communicate(a: &mut Args) -> Result<Command, String> {
    a.keyword("communication style", &["single", "multi"])?;
    let mut velocity = None;
    while !a.done() {
        match a.keyword("communicate keyword", &["vel", "cutoff", "group"])? {
            "vel" => {
                velocity = Some(a.yes_no("vel")?);
            }
            "cutoff" => {
                a.non_negative("the ghost cutoff")?;
            }
            _ => {
                a.word("the group ID")?;
            }
        }
    }
    Ok(Command::Communicate(velocity))
}

pub(super) fn processors(a: &mut Args) -> Result<Command, String> {
    for dim in ["Px", "Py", "Pz"] {
        let w = a.word(dim)?;
        if w != "*" && w.parse::<u32>().map_or(true, |v| v == 0) {
            return Err(format!(
                "{dim}: expected * or a positive integer, got '{w}'"
            ));
        }
    }
    if let Some(w) = a.peek() {
        return Err(format!(
            "processors keyword '{w}' is not supported (mcdem runs in one process; only 'processors Px Py Pz' is accepted)"
        ));
    }
    Ok(Command::Processors)
}

/// One region bound as LIGGGHTS reads it (region_block): a number, `INF` (−∞ as a lower bound,
/// +∞ as an upper one) or `EDGE` (the box face, resolved when the region is defined). LIGGGHTS
/// refuses `-INF`/`+INF` ("Expected floating point parameter"), and so does mcdem.
pub(super) fn bound(a: &mut Args, what: &str, upper: bool) -> Result<RegionBound, String> {
    match a.peek() {
        Some("INF") => {
            a.i += 1;
            Ok(RegionBound::Value(if upper {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            }))
        }
        Some("EDGE") => {
            a.i += 1;
            Ok(RegionBound::Edge)
        }
        Some(w @ ("-INF" | "+INF" | "-EDGE" | "+EDGE")) => Err(format!(
            "{what}: '{w}' is not a bound (allowed: a number, INF or EDGE; INF is -infinity as a lower bound and +infinity as an upper one)"
        )),
        _ => Ok(RegionBound::Value(a.f64(what)?)),
    }
}

/// `echo none|screen|log|both`.
pub(super) fn echo_command(a: &mut Args) -> Result<Command, String> {
    let w = a.word("the echo style")?;
    Echo::from_word(w)
        .map(Command::Echo)
        .ok_or_else(|| unknown("echo style", w, &["none", "screen", "log", "both"]))
}

/// `log FILE [append]` or `log none`.
pub(super) fn log_command(a: &mut Args) -> Result<Command, String> {
    let w = a.word("the log file name (or none)")?;
    let file = (w != "none").then(|| PathBuf::from(w));
    let append = match a.peek() {
        Some("append") if file.is_some() => {
            a.i += 1;
            true
        }
        _ => false,
    };
    Ok(Command::Log { file, append })
}

pub(super) fn region(a: &mut Args) -> Result<Command, String> {
    let id = a.id("the region ID")?;
    let style = a.word("the region style")?;
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    let mut edge = [[false; 2]; 3];
    let mut bounds = |a: &mut Args, d: usize, n: &str| -> Result<(), String> {
        let l = bound(a, &format!("{n}lo"), false)?;
        let h = bound(a, &format!("{n}hi"), true)?;
        for (k, (b, v)) in [(l, &mut lo[d]), (h, &mut hi[d])].into_iter().enumerate() {
            match b {
                RegionBound::Value(x) => *v = x,
                RegionBound::Edge => edge[d][k] = true,
            }
        }
        if !edge[d][0] && !edge[d][1] && hi[d] <= lo[d] {
            return Err(format!(
                "{n}hi ({}) must be greater than {n}lo ({})",
                hi[d], lo[d]
            ));
        }
        Ok(())
    };
    let mut tets = None;
    let cylinder = match style {
        "block" => {
            for (d, n) in ["x", "y", "z"].iter().enumerate() {
                bounds(a, d, n)?;
            }
            None
        }
        "cylinder" => {
            // LAMMPS region_cylinder: dim c1 c2 radius lo hi.
            let axis = match a.keyword("the cylinder axis", &["x", "y", "z"])? {
                "x" => 0,
                "y" => 1,
                _ => 2,
            };
            let center = [
                a.f64("c1 (the axis' first coordinate)")?,
                a.f64("c2 (the axis' second coordinate)")?,
            ];
            let radius = a.positive("the cylinder radius")?;
            bounds(a, axis, "")?;
            let c = RegionCylinder {
                axis,
                center,
                radius,
            };
            for (k, d) in c.across().into_iter().enumerate() {
                lo[d] = center[k] - radius;
                hi[d] = center[k] + radius;
            }
            Some(c)
        }
        "mesh/tet" => {
            if a.word("'file'")? != "file" {
                return Err("mesh/tet: expected 'file NAME' first".into());
            }
            let file = a.word("the VTK file")?.to_string();
            let (mut scale, mut shift) = (1.0, [0.0; 3]);
            while let Some(w) = a.peek() {
                match w {
                    "scale" => {
                        a.i += 1;
                        scale = a.positive("scale")?;
                    }
                    "move" => {
                        a.i += 1;
                        shift = a.vec3("move (m)")?;
                    }
                    "rotate" => {
                        a.i += 1;
                        if a.vec3("rotate (3 angles)")? != [0.0; 3] {
                            return Err("mesh/tet: only 'rotate 0 0 0' is supported (rotate the mesh file instead)".into());
                        }
                    }
                    _ => break,
                }
            }
            let t =
                crate::deck::tetmesh::TetRegion::read(std::path::Path::new(&file), scale, shift)?;
            (lo, hi) = t.bounds();
            tets = Some(std::sync::Arc::new(t));
            None
        }
        _ => return Err(unknown("region style", style, REGION_STYLES)),
    };
    let mut outside = false;
    let mut lattice_units = false;
    while !a.done() {
        match a.keyword("region keyword", &["units", "side"])? {
            "units" => lattice_units = units_keyword(a)?,
            _ => outside = a.keyword("side", &["in", "out"])? == "out",
        }
    }
    Ok(Command::Region(Region {
        id,
        lo,
        hi,
        edge,
        outside,
        lattice_units,
        cylinder,
        tets,
    }))
}

/// The value of a `units box|lattice` keyword: true for lattice units.
pub(super) fn units_keyword(a: &mut Args) -> Result<bool, String> {
    Ok(a.keyword("units", &["box", "lattice"])? == "lattice")
}

/// `lattice none|sc|bcc|fcc SCALE`.
pub(super) fn lattice(a: &mut Args) -> Result<Command, String> {
    let style = match a.keyword("lattice style", &["none", "sc", "bcc", "fcc"])? {
        "none" => LatticeStyle::None,
        "sc" => LatticeStyle::Sc,
        "bcc" => LatticeStyle::Bcc,
        _ => LatticeStyle::Fcc,
    };
    let scale = a.positive("the lattice constant (m)")?;
    if let Some(w) = a.peek() {
        return Err(format!(
            "lattice keyword '{w}' is not supported (only 'lattice STYLE SCALE': cubic cell, default origin and orientation)"
        ));
    }
    Ok(Command::Lattice { style, scale })
}

pub(super) fn create_box(a: &mut Args) -> Result<Command, String> {
    let atom_types = a.atom_types("the number of atom types")?;
    let region = a.id("the region ID")?;
    Ok(Command::CreateBox { atom_types, region })
}

pub(super) fn read_data(a: &mut Args) -> Result<Command, String> {
    let path = PathBuf::from(a.word("the data file name")?);
    if let Some(w) = a.peek() {
        return Err(format!(
            "read_data keyword '{w}' is not supported (only 'read_data FILE')"
        ));
    }
    let data = read_data_file(&path)?;
    Ok(Command::ReadData {
        path,
        data: Box::new(data),
    })
}

pub(super) fn create_atoms(a: &mut Args) -> Result<Command, String> {
    let atom_type = a.count("the atom type")?;
    match a.keyword("create_atoms style", &["single", "box", "region"])? {
        "single" => {
            let position = a.vec3("the position")?;
            let mut lattice_units = false;
            while !a.done() {
                a.keyword("create_atoms keyword", &["units"])?;
                lattice_units = units_keyword(a)?;
            }
            Ok(Command::CreateAtoms {
                atom_type,
                position,
                lattice_units,
            })
        }
        style => {
            let region = if style == "region" {
                Some(a.id("the region ID")?)
            } else {
                None
            };
            if let Some(w) = a.peek() {
                return Err(format!(
                    "create_atoms {style} keyword '{w}' is not supported (the atoms go on the lattice points of the current lattice)"
                ));
            }
            Ok(Command::CreateAtomsLattice { atom_type, region })
        }
    }
}

/// `*`, `n`, `n*`, `*n`, `m*n`.
pub(super) fn id_range(w: &str, what: &str) -> Result<IdRange, String> {
    let bad = || format!("{what} '{w}': expected N, *, N*, *N or M*N");
    let num = |s: &str| s.parse::<u64>().map_err(|_| bad());
    let r = match w.split_once('*') {
        None => {
            let v = num(w)?;
            IdRange { first: v, last: v }
        }
        Some((lo, hi)) => IdRange {
            first: if lo.is_empty() { 0 } else { num(lo)? },
            last: if hi.is_empty() { u64::MAX } else { num(hi)? },
        },
    };
    if r.first > r.last {
        return Err(format!("{what} '{w}': the range is empty"));
    }
    Ok(r)
}

pub(super) const SET_KEYWORDS: &[&str] = &[
    "type",
    "diameter",
    "density",
    "mass",
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "omegax",
    "omegay",
    "omegaz",
    "property/atom",
];

pub(super) fn set(a: &mut Args) -> Result<Command, String> {
    let style = a.keyword("set style", &["atom", "type", "group", "region"])?;
    let target = match style {
        "atom" => SetTarget::Atoms(id_range(a.word("the atom ID range")?, "atom IDs")?),
        "type" => SetTarget::Types(id_range(a.word("the type range")?, "atom types")?),
        "group" => SetTarget::Group(a.id("the group ID")?),
        _ => SetTarget::Region(a.id("the region ID")?),
    };
    let mut values = Vec::new();
    while !a.done() {
        let kw = a.word("a keyword")?;
        let axis = |k: &str| (k.as_bytes()[k.len() - 1] - b'x') as usize;
        let value = match kw {
            "type" => SetValue::Type(a.count("type")?),
            "diameter" => SetValue::Diameter(a.positive("diameter (m)")?),
            "density" => SetValue::Density(a.positive("density (kg/m^3)")?),
            "mass" => SetValue::Mass(a.positive("mass (kg)")?),
            "x" | "y" | "z" => SetValue::Position(axis(kw), a.f64(kw)?),
            "vx" | "vy" | "vz" => SetValue::Velocity(axis(kw), a.f64(kw)?),
            "omegax" | "omegay" | "omegaz" => SetValue::Omega(axis(kw), a.f64(kw)?),
            "property/atom" => {
                let name = a.word("the property name")?;
                let field = HeatField::from_name(name).ok_or_else(|| {
                    format!(
                        "property/atom '{name}' is not one mcdem keeps (supported: Temp heatSource, the properties of fix heat/gran)"
                    )
                })?;
                if field == HeatField::HeatFlux {
                    return Err("property/atom heatFlux is computed by fix heat/gran at every step; set Temp or heatSource".into());
                }
                SetValue::Heat(field, a.f64(name)?)
            }
            _ => return Err(unknown("set keyword", kw, SET_KEYWORDS)),
        };
        values.push(value);
    }
    if values.is_empty() {
        return Err(format!(
            "nothing to set (keywords: {})",
            SET_KEYWORDS.join(" ")
        ));
    }
    Ok(Command::Set(Set { target, values }))
}

pub(super) fn id_selection(a: &mut Args, what: &str) -> Result<IdSelection, String> {
    let first = a.word(&format!("a list of {what}"))?;
    if let Some(op) = Comparison::from_symbol(first) {
        return Ok(IdSelection::Compare(op, a.u64(what)?));
    }
    if first == "<>" {
        let lo = a.u64(what)?;
        let hi = a.u64(what)?;
        return Ok(IdSelection::Between(lo, hi));
    }
    a.i -= 1;
    let mut seqs = Vec::new();
    while let Some(w) = a.peek() {
        a.i += 1;
        let bad = || format!("{what}: '{w}' is not N, A:B or A:B:C");
        let parts: Vec<u64> = w
            .split(':')
            .map(|p| p.parse::<u64>().map_err(|_| bad()))
            .collect::<Result<_, _>>()?;
        let s = match parts.as_slice() {
            [v] => IdSequence {
                first: *v,
                last: *v,
                step: 1,
            },
            [f, l] => IdSequence {
                first: *f,
                last: *l,
                step: 1,
            },
            [f, l, s] if *s > 0 => IdSequence {
                first: *f,
                last: *l,
                step: *s,
            },
            _ => return Err(bad()),
        };
        seqs.push(s);
    }
    Ok(IdSelection::List(seqs))
}

pub(super) fn group(a: &mut Args) -> Result<Command, String> {
    let id = a.id("the group ID")?;
    let style = a.keyword(
        "group style",
        &[
            "id",
            "type",
            "region",
            "delete",
            "union",
            "subtract",
            "intersect",
        ],
    )?;
    let ids = |a: &mut Args| -> Result<Vec<String>, String> {
        let mut v = Vec::new();
        while !a.done() {
            v.push(a.id("a group ID")?);
        }
        Ok(v)
    };
    let style = match style {
        "id" => GroupStyle::Ids(id_selection(a, "atom IDs")?),
        "type" => GroupStyle::Types(id_selection(a, "atom types")?),
        "region" => GroupStyle::Region(a.id("the region ID")?),
        "delete" => GroupStyle::Delete,
        "union" => GroupStyle::Union(ids(a)?),
        "subtract" => GroupStyle::Subtract(ids(a)?),
        _ => GroupStyle::Intersect(ids(a)?),
    };
    match &style {
        GroupStyle::Union(g) if g.is_empty() => return Err("union needs at least one group".into()),
        GroupStyle::Subtract(g) | GroupStyle::Intersect(g) if g.len() < 2 => {
            return Err("subtract and intersect need at least two groups".into())
        }
        _ => {}
    }
    if id == "all" {
        return Err("the group 'all' cannot be redefined or deleted".into());
    }
    Ok(Command::Group(Group { id, style }))
}

pub(super) fn neighbor(a: &mut Args) -> Result<Command, String> {
    let skin = a.non_negative("the skin distance (m)")?;
    a.keyword("neighbor style", &["bin", "nsq"])?;
    Ok(Command::Neighbor { skin })
}

pub(super) fn neigh_modify(a: &mut Args) -> Result<Command, String> {
    const KW: &[&str] = &[
        "delay",
        "every",
        "check",
        "once",
        "one",
        "page",
        "binsize",
        "contact_distance_factor",
    ];
    let mut n = NeighModify::default();
    if a.done() {
        return Err(format!("missing keyword (supported: {})", KW.join(" ")));
    }
    while !a.done() {
        match a.keyword("neigh_modify keyword", KW)? {
            "delay" => n.delay = Some(a.u64("delay")?),
            "every" => n.every = Some(a.count("every")? as u64),
            "check" => n.check = Some(a.yes_no("check")?),
            "once" => {
                if a.yes_no("once")? {
                    return Err("'once yes' is not supported (the neighbour list must follow the particles)".into());
                }
            }
            "one" | "page" => {
                a.count("the list size")?;
            }
            "binsize" => {
                a.non_negative("binsize")?;
            }
            _ => {
                let f = a.f64("contact_distance_factor")?;
                if f < 1.0 {
                    return Err(format!("contact_distance_factor must be >= 1, got {f}"));
                }
                n.contact_distance_factor = Some(f);
            }
        }
    }
    Ok(Command::NeighModify(n))
}
