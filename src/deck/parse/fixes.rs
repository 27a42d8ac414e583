//! `fix` and its styles: move, wall/reflect, property/global, wall/gran, mesh/surface, move/mesh,
//! ave/time, print.

use super::*;

/// `fix ID group move linear vx vy vz | rotate Px Py Pz Rx Ry Rz period [units box]`.
pub(super) fn fix_move(a: &mut Args) -> Result<FixStyle, String> {
    let style = match a.word("the move style (linear or rotate)")? {
        "linear" => {
            let mut velocity = [None; 3];
            for (d, n) in ["vx", "vy", "vz"].iter().enumerate() {
                velocity[d] = match a.peek() {
                    Some("NULL") => {
                        a.i += 1;
                        None
                    }
                    _ => Some(a.f64(&format!("{n} (m/s or NULL)"))?),
                };
            }
            FixStyle::MoveLinear {
                velocity,
                lattice_units: false,
            }
        }
        "rotate" => {
            let point = a.vec3("the rotation point")?;
            let axis = a.direction("the rotation axis", "the rotation axis must not be 0 0 0")?;
            let period = a.positive("the rotation period (s)")?;
            FixStyle::MoveRotate {
                point,
                axis,
                period,
                lattice_units: false,
            }
        }
        w => {
            return Err(format!(
                "move style '{w}' is not supported (supported: linear, rotate)"
            ))
        }
    };
    let units = move_units(a)?;
    Ok(match style {
        FixStyle::MoveLinear { velocity, .. } => FixStyle::MoveLinear {
            velocity,
            lattice_units: units,
        },
        FixStyle::MoveRotate {
            point,
            axis,
            period,
            ..
        } => FixStyle::MoveRotate {
            point,
            axis,
            period,
            lattice_units: units,
        },
        other => other,
    })
}

/// The optional `units box|lattice` of `fix move`: true for lattice units (default box).
pub(super) fn move_units(a: &mut Args) -> Result<bool, String> {
    match a.peek() {
        None => Ok(false),
        Some("units") => {
            a.i += 1;
            let lattice = units_keyword(a)?;
            match a.peek() {
                Some(w) => Err(format!("move keyword '{w}' is not supported")),
                None => Ok(lattice),
            }
        }
        Some(w) => Err(format!("move keyword '{w}' is not supported")),
    }
}

/// Largest `average` of `fix wall/reflect` (steps; the fix keeps one force per face and step).
pub const MAX_REFLECT_AVERAGE: usize = 1_000_000;

/// `fix ID group wall/reflect face arg ... [units box|lattice] [average N] [inelastic yes|no]`,
/// faces xlo xhi ylo yhi zlo zhi, arg EDGE, a number or v_name (LAMMPS FixWallReflect);
/// `average` (mcdem and the launcher's fix): `f_ID[k]` is face k's load averaged over the last
/// N steps (default 1); `inelastic yes` (mcdem and the launcher's fix): a centre beyond a face
/// is mirrored back and its outward velocity removed (default no: reversed, as in LAMMPS).
pub(super) fn wall_reflect(a: &mut Args) -> Result<FixStyle, String> {
    const FACES: [&str; 6] = ["xlo", "xhi", "ylo", "yhi", "zlo", "zhi"];
    let mut faces: Vec<ReflectFaceSpec> = Vec::new();
    let mut lattice_units = false;
    let mut average = 1;
    let mut inelastic = false;
    while let Some(w) = a.peek() {
        if let Some(k) = FACES.iter().position(|f| *f == w) {
            a.i += 1;
            if faces
                .iter()
                .any(|f| f.axis == k / 2 && f.hi == (k % 2 == 1))
            {
                return Err(format!(
                    "wall/reflect: face {w} given twice (LAMMPS: Wall defined twice)"
                ));
            }
            let arg = a.word(&format!(
                "the position of face {w} (EDGE, a number or v_name)"
            ))?;
            let position = if arg == "EDGE" {
                ReflectPosition::Edge
            } else if let Some(name) = arg.strip_prefix("v_") {
                if name.is_empty() {
                    return Err(format!("wall/reflect {w}: 'v_' needs a variable name"));
                }
                ReflectPosition::Variable(name.to_string())
            } else {
                match parse_number(arg) {
                    Some(x) if x.is_finite() => ReflectPosition::Constant(x),
                    _ => {
                        return Err(format!(
                        "wall/reflect {w}: '{arg}' is not EDGE, a number or v_name (an equal-style variable)"
                    ))
                    }
                }
            };
            faces.push(ReflectFaceSpec {
                axis: k / 2,
                hi: k % 2 == 1,
                position,
            });
        } else if w == "units" {
            a.i += 1;
            lattice_units = units_keyword(a)?;
        } else if w == "average" {
            a.i += 1;
            average =
                a.count("wall/reflect average (steps over which f_ID[k] averages a face's load)")?;
            if average > MAX_REFLECT_AVERAGE {
                return Err(format!(
                    "wall/reflect average {average}: at most {MAX_REFLECT_AVERAGE} steps (allowed 1..={MAX_REFLECT_AVERAGE})"
                ));
            }
        } else if w == "inelastic" {
            a.i += 1;
            inelastic = a.yes_no("wall/reflect inelastic")?;
        } else {
            return Err(format!(
                "wall/reflect: '{w}' is not a face ({}), 'units', 'average' or 'inelastic'",
                FACES.join(", ")
            ));
        }
    }
    if faces.is_empty() {
        return Err(format!(
            "wall/reflect needs at least one face: {} followed by EDGE, a number or v_name",
            FACES.join("|")
        ));
    }
    Ok(FixStyle::WallReflect {
        faces,
        lattice_units,
        average,
        inelastic,
    })
}

pub(super) fn fix(a: &mut Args) -> Result<Command, String> {
    let id = a.id("the fix ID")?;
    let group = a.id("the group ID")?;
    let style = a.word("the fix style")?;
    let style = match style {
        "property/global" => property_global(a)?,
        "gravity" => {
            let magnitude = a.f64("the gravity magnitude (m/s^2)")?;
            a.expect("the gravity style (vector)", "vector", |w| {
                format!("gravity style '{w}' is not supported (supported: vector)")
            })?;
            let direction = a.direction(
                "the gravity direction",
                "the gravity direction must not be 0 0 0",
            )?;
            FixStyle::Gravity {
                magnitude,
                direction,
            }
        }
        "nve/sphere" => {
            if let Some(w) = a.peek() {
                return Err(format!("nve/sphere option '{w}' is not supported"));
            }
            FixStyle::NveSphere
        }
        "move" => fix_move(a)?,
        "wall/gran" => wall_gran(a)?,
        "mesh/surface" => mesh_surface(a, false)?,
        "mesh/surface/stress" => mesh_surface(a, true)?,
        "move/mesh" => move_mesh(a)?,
        "ave/time" => ave_time(a)?,
        "print" => fix_print(a)?,
        "wall/reflect" => wall_reflect(a)?,
        "dt/adapt/mcdem" => super::run_fixes::dt_adapt(a)?,
        "halt" => super::run_fixes::halt(a)?,
        "momentum" => super::run_fixes::momentum(a)?,
        "check/timestep/gran" => {
            let every = a.count("N (check every N steps)")? as u64;
            let rayleigh_limit = a.non_negative("the Rayleigh fraction")?;
            let hertz_limit = a.non_negative("the Hertz fraction")?;
            let mut warn = true;
            if !a.done() {
                a.keyword("check/timestep/gran keyword", &["warn"])?;
                warn = a.yes_no("warn")?;
            }
            FixStyle::CheckTimestep {
                every,
                rayleigh_limit,
                hertz_limit,
                warn,
            }
        }
        "property/atom" => {
            let name = a.word("the property name")?.to_string();
            let style = a.keyword("property/atom style", &["scalar", "vector"])?;
            for what in [
                "restart (yes/no)",
                "ghost communication (yes/no)",
                "reverse communication (yes/no)",
            ] {
                a.yes_no(what)?;
            }
            let defaults = numbers(a, &format!("{name} default value"))?;
            if defaults.is_empty() || (style == "scalar" && defaults.len() != 1) {
                return Err(format!(
                    "{name}: give one default value per column ({style} style)"
                ));
            }
            FixStyle::PropertyAtom { name, defaults }
        }
        "adapt" => {
            let every = a.count("N (change every N steps)")? as u64;
            match a.word("the attribute kind (atom)")? {
                "atom" => {}
                "pair" | "kspace" => {
                    return Err("fix adapt pair/kspace: only 'atom diameter' is supported".into())
                }
                w => {
                    return Err(format!(
                        "fix adapt: unknown attribute kind '{w}' (supported: atom)"
                    ))
                }
            }
            a.keyword("fix adapt atom attribute", &["diameter"])?;
            let v = a.word("the atom-style variable (v_name)")?;
            let variable = v
                .strip_prefix("v_")
                .filter(|n| !n.is_empty())
                .ok_or_else(|| format!("fix adapt atom diameter: expected v_name, got '{v}'"))?
                .to_string();
            while !a.done() {
                let kw = a.keyword("fix adapt keyword", &["reset", "scale"])?;
                if a.yes_no(kw)? {
                    return Err(format!(
                        "fix adapt {kw} yes is not supported (the diameters keep their last values; {kw} no is LAMMPS' default)"
                    ));
                }
            }
            FixStyle::Adapt { every, variable }
        }
        "heat/gran" => {
            let mut initial_temperature = None;
            while !a.done() {
                match a.keyword(
                    "heat/gran keyword",
                    &["initial_temperature", "area_correction"],
                )? {
                    "initial_temperature" => {
                        initial_temperature = Some(a.f64("initial_temperature (K)")?)
                    }
                    _ => {
                        if a.yes_no("area_correction")? {
                            return Err("area_correction yes is not supported (it needs youngsModulusOriginal; mcdem conducts through the contact's own overlap)".into());
                        }
                    }
                }
            }
            FixStyle::HeatGran {
                initial_temperature: initial_temperature
                    .ok_or("initial_temperature T0 is required (LIGGGHTS: Fix heat/gran needs initial_temperature)")?,
            }
        }
        // ---- filling (parse/insert.rs) ----
        "particletemplate/sphere" => particle_template(a)?,
        "particledistribution/discrete" | "particledistribution/discrete/massbased" => {
            particle_distribution(a, true)?
        }
        "particledistribution/discrete/numberbased" => particle_distribution(a, false)?,
        "insert/pack" => insert_pack(a)?,
        "insert/stream" => insert_stream(a)?,
        w => return Err(unknown("fix style", w, FIX_STYLES)),
    };
    Ok(Command::Fix(Fix { id, group, style }))
}

pub(super) fn numbers(a: &mut Args, what: &str) -> Result<Vec<f64>, String> {
    let mut v = Vec::new();
    while !a.done() {
        v.push(a.f64(what)?);
    }
    Ok(v)
}

pub(super) fn property_global(a: &mut Args) -> Result<FixStyle, String> {
    let name = a.word("the property name")?.to_string();
    const STYLES: &[&str] = &[
        "scalar",
        "vector",
        "peratomtype",
        "atomtype",
        "peratomtypepair",
        "atomtypepair",
        "matrix",
    ];
    let style = a.keyword("property/global style", STYLES)?;
    let what = format!("{name} value");
    let value = match style {
        "scalar" => PropertyValue::Scalar(a.f64(&what)?),
        "vector" | "peratomtype" | "atomtype" => {
            let v = numbers(a, &what)?;
            if v.is_empty() {
                return Err(format!("{name}: give at least one value"));
            }
            if style == "vector" {
                PropertyValue::Vector(v)
            } else {
                PropertyValue::PerAtomType(v)
            }
        }
        "peratomtypepair" | "atomtypepair" => {
            let n = a.atom_types("the number of atom types N")?;
            let values = numbers(a, &what)?;
            if values.len() != n * n {
                return Err(format!(
                    "{name} {style} {n}: expected {} values (N x N), got {}",
                    n * n,
                    values.len()
                ));
            }
            PropertyValue::PerAtomTypePair { n, values }
        }
        _ => {
            let columns = a.count("the number of columns")?;
            let values = numbers(a, &what)?;
            if values.is_empty() || values.len() % columns != 0 {
                return Err(format!(
                    "{name} matrix {columns}: the number of values ({}) must be a positive multiple of {columns}",
                    values.len()
                ));
            }
            PropertyValue::Matrix { columns, values }
        }
    };
    Ok(FixStyle::PropertyGlobal(PropertyGlobal { name, value }))
}

pub(super) fn wall_gran(a: &mut Args) -> Result<FixStyle, String> {
    if matches!(a.peek(), Some("primitive") | Some("mesh")) {
        return Err(format!(
            "'{}' before the model: write 'fix ID group wall/gran model ... [tangential ...] {} ...' (LIGGGHTS: Invalid model specified)",
            a.peek().unwrap_or(""),
            a.peek().unwrap_or("")
        ));
    }
    let mut model = model_chain(a)?;
    if model.cohesion_sjkr {
        return Err("cohesion sjkr on a wall is not supported (mcdem applies it between particles only; walls take 'cohesion off')".into());
    }
    let geometry =
        match a.peek() {
            Some("primitive") => {
                a.i += 1;
                a.expect("'type'", "type", |w| {
                    format!("primitive: expected 'type N', got '{w}'")
                })?;
                let atom_type = a.count("the wall's atom type")?;
                let shape = a.word("the primitive shape")?;
                const SHAPES: &[&str] = &[
                    "xplane",
                    "yplane",
                    "zplane",
                    "xcylinder",
                    "ycylinder",
                    "zcylinder",
                ];
                let Some(k) = SHAPES.iter().position(|s| *s == shape) else {
                    return Err(unknown("primitive wall", shape, SHAPES));
                };
                let axis = k % 3;
                if k < 3 {
                    let position = a.f64(&format!("the {shape} position (m)"))?;
                    WallGeometry::Plane {
                        atom_type,
                        axis,
                        position,
                    }
                } else {
                    let radius = a.positive(&format!("the {shape} radius (m)"))?;
                    let center = [
                        a.f64(&format!("the {shape} axis' first coordinate (m)"))?,
                        a.f64(&format!("the {shape} axis' second coordinate (m)"))?,
                    ];
                    WallGeometry::Cylinder {
                        atom_type,
                        axis,
                        radius,
                        center,
                    }
                }
            }
            Some("mesh") => {
                a.i += 1;
                a.expect("'n_meshes'", "n_meshes", |w| {
                    format!("mesh: expected 'n_meshes K meshes ID...', got '{w}'")
                })?;
                let n = a.count("n_meshes")?;
                a.expect("'meshes'", "meshes", |w| {
                    format!("mesh: expected 'meshes ID...', got '{w}'")
                })?;
                let mut ids = Vec::new();
                for k in 0..n {
                    ids.push(a.id(&format!("mesh ID {} of {n}", k + 1))?);
                }
                WallGeometry::Meshes(ids)
            }
            Some(w) => {
                return Err(format!(
            "unknown keyword '{w}' (expected the model keywords {}, then 'primitive' or 'mesh')",
            CHAIN.join(" ")
        ))
            }
            None => return Err(
                "missing the wall: 'primitive type N zplane POS' or 'mesh n_meshes K meshes ID...'"
                    .into(),
            ),
        };
    const UNSUPPORTED: &[&str] = &[
        "shear",
        "temperature",
        "contact_area",
        "store_force",
        "store_force_contact",
        "store_force_contact_stress",
    ];
    if let Some(w) = a.peek().filter(|w| UNSUPPORTED.contains(w)) {
        return Err(format!("wall/gran keyword '{w}' is not supported"));
    }
    let place = match geometry {
        WallGeometry::Plane { .. } | WallGeometry::Cylinder { .. } => "primitive",
        WallGeometry::Meshes(_) => "mesh",
    };
    model_settings(a, &mut model, place)?;
    Ok(FixStyle::WallGran(WallGran { model, geometry }))
}

pub(super) fn mesh_surface(a: &mut Args, stress: bool) -> Result<FixStyle, String> {
    a.expect("'file'", "file", |w| {
        format!("expected 'file NAME' first, got '{w}'")
    })?;
    let file = PathBuf::from(a.word("the mesh file name")?);
    let mut m = MeshSurface {
        file,
        atom_type: 0,
        transforms: Vec::new(),
        curvature: None,
        curvature_tolerant: false,
        precision: None,
        stress,
        reference_point: [0.0; 3],
        surface_velocity: None,
    };
    let mut kw: Vec<&str> = vec![
        "type",
        "scale",
        "move",
        "rotate",
        "curvature",
        "curvature_tolerant",
        "precision",
        "heal",
        "verbose",
        "surface_vel",
    ];
    if stress {
        kw.extend(["stress", "reference_point", "wear"]);
    }
    while !a.done() {
        match a.keyword("mesh/surface keyword", &kw)? {
            "type" => m.atom_type = a.count("type")?,
            "scale" => m
                .transforms
                .push(MeshTransform::Scale(a.positive("scale")?)),
            "move" => m.transforms.push(MeshTransform::Move(a.vec3("move")?)),
            "rotate" => {
                a.expect("'axis'", "axis", |w| {
                    format!("rotate: expected 'axis ax ay az angle deg', got '{w}'")
                })?;
                let axis =
                    a.direction("the rotation axis", "rotate: the axis must not be 0 0 0")?;
                a.expect("'angle'", "angle", |w| {
                    format!("rotate: expected 'angle deg', got '{w}'")
                })?;
                let angle_deg = a.f64("the rotation angle (degrees)")?;
                m.transforms.push(MeshTransform::Rotate { axis, angle_deg });
            }
            "curvature" => {
                let c = a.f64("curvature (degrees)")?;
                if !(c > 0.0 && c <= 180.0) {
                    return Err(format!("curvature must be in (0, 180] degrees, got {c}"));
                }
                m.curvature = Some(c);
            }
            "curvature_tolerant" => m.curvature_tolerant = a.yes_no("curvature_tolerant")?,
            "precision" => m.precision = Some(a.positive("precision (m)")?),
            "heal" => {
                a.keyword("heal", &["auto_remove_duplicates", "no"])?;
            }
            "verbose" => {
                a.yes_no("verbose")?;
            }
            "stress" => {
                if !a.yes_no("stress (on or off)")? {
                    return Err("'stress off' is not supported: use fix mesh/surface for a mesh without force output".into());
                }
            }
            "reference_point" => m.reference_point = a.vec3("reference_point")?,
            "surface_vel" => m.surface_velocity = Some(a.vec3("surface_vel (m/s)")?),
            _ => {
                a.keyword("wear", &["off"])?;
            }
        }
    }
    if m.atom_type == 0 {
        return Err("missing 'type N' (the wall's material type)".into());
    }
    Ok(FixStyle::MeshSurface(m))
}

pub(super) fn move_mesh(a: &mut Args) -> Result<FixStyle, String> {
    a.expect("'mesh'", "mesh", |w| {
        format!("expected 'mesh MESH-ID', got '{w}'")
    })?;
    let mesh = a.id("the mesh ID")?;
    let motion = match a.word("the motion style")? {
        "linear" => {
            let v = a.vec3("the velocity (m/s)")?;
            MeshMotion::Linear(v)
        }
        "linear/variable" => {
            let mut names: [String; 3] = Default::default();
            for (d, n) in ["vx", "vy", "vz"].iter().enumerate() {
                let w = a.word(&format!("the {n} variable"))?;
                names[d] = w
                    .strip_prefix("v_")
                    .ok_or_else(|| {
                        format!("{n}: expected an equal-style variable v_NAME, got '{w}'")
                    })?
                    .to_string();
            }
            MeshMotion::LinearVariable(names)
        }
        "rotate" => {
            a.keyword("move/mesh rotate keyword", &["origin"])?;
            let origin = a.vec3("the rotation origin (m)")?;
            a.keyword("move/mesh rotate keyword", &["axis"])?;
            let axis = a.direction(
                "the rotation axis",
                "move/mesh rotate: the axis must not be 0 0 0",
            )?;
            a.keyword("move/mesh rotate keyword", &["period"])?;
            let period = a.positive("the rotation period (s)")?;
            MeshMotion::Rotate {
                origin,
                axis,
                period,
            }
        }
        w => {
            return Err(unknown(
                "move/mesh style",
                w,
                &["linear", "linear/variable", "rotate"],
            ));
        }
    };
    if let Some(w) = a.peek() {
        return Err(format!("move/mesh keyword '{w}' is not supported"));
    }
    Ok(FixStyle::MoveMesh { mesh, motion })
}

/// `c_ID`, `c_ID[k]`, `f_ID`, `f_ID[k]`, `v_name`.
pub fn output_ref(w: &str) -> Option<OutputRef> {
    let (base, index) = match w.split_once('[') {
        Some((b, rest)) => {
            let k: usize = rest.strip_suffix(']')?.parse().ok()?;
            if k == 0 {
                return None;
            }
            (b, Some(k))
        }
        None => (w, None),
    };
    let ok_id = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if let Some(id) = base.strip_prefix("c_").filter(|s| ok_id(s)) {
        return Some(OutputRef::Compute(id.into(), index));
    }
    if let Some(id) = base.strip_prefix("f_").filter(|s| ok_id(s)) {
        return Some(OutputRef::Fix(id.into(), index));
    }
    if let Some(id) = base.strip_prefix("v_").filter(|s| ok_id(s)) {
        if index.is_none() {
            return Some(OutputRef::Variable(id.into()));
        }
    }
    None
}

pub(super) fn ave_time(a: &mut Args) -> Result<FixStyle, String> {
    let nevery = a.count("Nevery")? as u64;
    let nrepeat = a.count("Nrepeat")? as u64;
    let nfreq = a.count("Nfreq")? as u64;
    if nfreq % nevery != 0 || (nrepeat - 1) * nevery >= nfreq {
        return Err(format!(
            "Nevery {nevery}, Nrepeat {nrepeat}, Nfreq {nfreq}: Nfreq must be a multiple of Nevery and greater than (Nrepeat-1)*Nevery"
        ));
    }
    const KW: &[&str] = &["file", "mode", "ave", "start", "title1", "title2", "title3"];
    let mut values = Vec::new();
    while let Some(w) = a.peek() {
        if KW.contains(&w) {
            break;
        }
        a.i += 1;
        values.push(output_ref(w).ok_or_else(|| {
            format!(
                "'{w}' is not a value (c_ID, c_ID[N], f_ID, f_ID[N] or v_name) nor a keyword ({})",
                KW.join(" ")
            )
        })?);
    }
    if values.is_empty() {
        return Err("no values to average (c_ID, f_ID[N], v_name ...)".into());
    }
    let mut t = AveTime {
        nevery,
        nrepeat,
        nfreq,
        values,
        file: None,
        averaging: Averaging::One,
        start: 0,
        title1: None,
        title2: None,
    };
    while !a.done() {
        let w = a.word("a keyword")?;
        match w {
            "file" => t.file = Some(PathBuf::from(a.word("the file name")?)),
            "mode" => match a.word("the mode")? {
                "scalar" => {}
                m => return Err(format!("mode '{m}' is not supported (supported: scalar)")),
            },
            "ave" => {
                t.averaging = match a.keyword("ave", &["one", "running", "window"])? {
                    "one" => Averaging::One,
                    "running" => Averaging::Running,
                    _ => Averaging::Window(a.count("the window size M")?),
                }
            }
            "start" => t.start = a.u64("start")?,
            "title1" => t.title1 = Some(a.word("title1")?.to_string()),
            "title2" => t.title2 = Some(a.word("title2")?.to_string()),
            "title3" => {
                a.word("title3")?; // only used in vector mode, as in LIGGGHTS
            }
            _ => {
                return Err(format!(
                    "unknown keyword '{w}' (supported: {}; values must come before keywords)",
                    KW.join(" ")
                ))
            }
        }
    }
    Ok(FixStyle::AveTime(t))
}

pub(super) fn fix_print(a: &mut Args) -> Result<FixStyle, String> {
    let every = a.count("N (print every N steps)")? as u64;
    let text = a.word("the text to print")?.to_string();
    let mut title = None;
    let to = print_keywords(a, "fix print keyword", "title", |a| {
        title = Some(a.word("the title")?.to_string());
        Ok(())
    })?;
    Ok(FixStyle::Print(FixPrint {
        every,
        text,
        to,
        title,
    }))
}
