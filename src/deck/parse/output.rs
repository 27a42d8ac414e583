//! Computes and output: `compute`, `compute_modify`, `thermo_style`, `thermo_modify`, `dump`,
//! `run`, `print`.

use super::*;

pub(super) fn compute(a: &mut Args) -> Result<Command, String> {
    let id = a.id("the compute ID")?;
    let group = a.id("the group ID")?;
    let style = match a.word("the compute style")? {
        "erotate/sphere" => ComputeStyle::ErotateSphere,
        "property/atom" => {
            let w = a.word("the per-atom property")?;
            let c = DumpColumn::from_name(w)
                .ok_or_else(|| unknown("property/atom attribute", w, DumpColumn::NAMES))?;
            if let Some(more) = a.peek() {
                return Err(format!(
                    "property/atom with more than one attribute ('{more}') is a per-atom array: mcdem supports one attribute (a per-atom vector)"
                ));
            }
            ComputeStyle::PropertyAtom(c)
        }
        w => return Err(unknown("compute style", w, COMPUTE_STYLES)),
    };
    if let Some(w) = a.peek() {
        return Err(format!("compute option '{w}' is not supported"));
    }
    Ok(Command::Compute(Compute { id, group, style }))
}

pub(super) fn compute_modify(a: &mut Args) -> Result<Command, String> {
    let id = a.id("the compute ID")?;
    if a.done() {
        return Err("missing keyword".into());
    }
    let mut extra_dof = None;
    while !a.done() {
        match a.keyword(
            "compute_modify keyword",
            &["extra", "extra/dof", "dynamic", "dynamic/dof", "thermo"],
        )? {
            "extra" | "extra/dof" => {
                extra_dof = Some(a.f64("extra")?);
            }
            _ => {
                a.yes_no("yes or no")?;
            }
        }
    }
    Ok(Command::ComputeModify { id, extra_dof })
}

pub(super) fn thermo_style(a: &mut Args) -> Result<Command, String> {
    match a.word("the thermo style (custom or one)")? {
        "one" => Ok(Command::ThermoStyle(
            ["step", "atoms", "ke", "cpu"]
                .iter()
                .map(|k| ThermoColumn::Keyword(k.to_string()))
                .collect(),
        )),
        "custom" => {
            let mut cols = Vec::new();
            while let Some(w) = a.peek() {
                a.i += 1;
                if THERMO_KEYWORDS.contains(&w) {
                    cols.push(ThermoColumn::Keyword(w.to_string()));
                } else if let Some(r) = output_ref(w) {
                    cols.push(ThermoColumn::Ref(r));
                } else {
                    return Err(format!(
                        "unknown thermo keyword '{w}' (supported: {} and c_ID, c_ID[N], f_ID, f_ID[N], v_name)",
                        THERMO_KEYWORDS.join(" ")
                    ));
                }
            }
            if cols.is_empty() {
                return Err("custom needs at least one keyword".into());
            }
            Ok(Command::ThermoStyle(cols))
        }
        w => Err(unknown("thermo style", w, &["custom", "one"])),
    }
}

pub(super) fn thermo_modify(a: &mut Args) -> Result<Command, String> {
    let mut t = ThermoModify::default();
    if a.done() {
        return Err("missing keyword (lost, norm, flush, line, format)".into());
    }
    while !a.done() {
        match a.keyword(
            "thermo_modify keyword",
            &["lost", "norm", "flush", "line", "format"],
        )? {
            "lost" => t.lost = Some(a.keyword("lost", &["ignore", "warn", "error"])?.to_string()),
            "norm" => t.norm = Some(a.yes_no("norm")?),
            "flush" => t.flush = Some(a.yes_no("flush")?),
            "line" => {
                a.keyword("line", &["one"])?;
            }
            _ => {
                let which = a.word("int, float or a column number")?;
                let target = match which {
                    "int" => ThermoFormatTarget::Int,
                    "float" => ThermoFormatTarget::Float,
                    w => ThermoFormatTarget::Column(w.parse().ok().filter(|k| *k > 0).ok_or_else(
                        || format!("format: expected int, float or a column number, got '{w}'"),
                    )?),
                };
                let fmt = a.word("the C format string")?.to_string();
                if !fmt.contains('%') {
                    return Err(format!("format '{fmt}' has no % conversion"));
                }
                t.formats.push((target, fmt));
            }
        }
    }
    Ok(Command::ThermoModify(t))
}

pub(super) fn dump(a: &mut Args) -> Result<Command, String> {
    let id = a.id("the dump ID")?;
    let group = a.id("the group ID")?;
    let style = a.word("the dump style")?;
    let every = a.count("N (dump every N steps)")? as u64;
    let file = a.word("the file name")?.to_string();
    let style = match style {
        "custom/vtk" => {
            if !file.ends_with(".vtk") {
                return Err(format!(
                    "file '{file}': mcdem writes legacy VTK only; the name must end in .vtk"
                ));
            }
            DumpStyle::CustomVtk(dump_columns(a, "custom/vtk")?)
        }
        "custom" => DumpStyle::Custom(dump_columns(a, "custom")?),
        "mesh/vtk" => {
            if !file.ends_with(".vtk") {
                return Err(format!("file '{file}': the name must end in .vtk"));
            }
            let mut fields = Vec::new();
            let mut meshes = Vec::new();
            if a.peek() == Some("output") {
                a.i += 1;
                a.keyword("output", &["face"])?;
            }
            while let Some(w) = a.peek() {
                a.i += 1;
                let f = match w {
                    "stress" => Some(MeshField::Stress),
                    "id" => Some(MeshField::Id),
                    "vel" => Some(MeshField::Vel),
                    "area" => Some(MeshField::Area),
                    "stresscomponents" => Some(MeshField::StressComponents),
                    "wear" | "owner" | "aedges" | "acorners" | "nneigs" => {
                        return Err(format!(
                            "mesh/vtk field '{w}' is not supported (supported: stress stresscomponents id vel area)"
                        ))
                    }
                    _ => None,
                };
                match f {
                    Some(f) if meshes.is_empty() => {
                        if !fields.contains(&f) {
                            fields.push(f)
                        }
                    }
                    Some(_) => {
                        return Err(format!("field '{w}' after the mesh IDs: fields come first"))
                    }
                    None => {
                        a.i -= 1;
                        meshes.push(a.id("a mesh ID")?);
                    }
                }
            }
            DumpStyle::MeshVtk { fields, meshes }
        }
        "mesh/stl" => {
            let mut meshes = Vec::new();
            while !a.done() {
                meshes.push(a.id("a mesh ID")?);
            }
            DumpStyle::MeshStl { meshes }
        }
        w => return Err(unknown("dump style", w, DUMP_STYLES)),
    };
    Ok(Command::Dump(Dump {
        id,
        group,
        every,
        file,
        style,
    }))
}

/// The per-atom columns of `dump custom` and `custom/vtk`, in deck order (repeats kept: the
/// text dump writes them twice, as LAMMPS does).
fn dump_columns(a: &mut Args, style: &str) -> Result<Vec<DumpColumn>, String> {
    let mut cols = Vec::new();
    while let Some(w) = a.peek() {
        a.i += 1;
        let c = DumpColumn::from_name(w)
            .ok_or_else(|| unknown(&format!("{style} column"), w, DumpColumn::NAMES))?;
        cols.push(c);
    }
    if cols.is_empty() {
        return Err(format!(
            "no columns (LIGGGHTS: No dump {style} arguments specified)"
        ));
    }
    Ok(cols)
}

pub(super) fn run(a: &mut Args) -> Result<Command, String> {
    let steps = a.u64("the number of steps N")?;
    let mut r = Run {
        steps,
        upto: false,
        start: None,
        stop: None,
        pre: true,
        post: true,
        every: None,
    };
    while !a.done() {
        match a.keyword(
            "run keyword",
            &["upto", "start", "stop", "pre", "post", "every"],
        )? {
            "upto" => r.upto = true,
            "start" => r.start = Some(a.u64("start")?),
            "stop" => r.stop = Some(a.u64("stop")?),
            "pre" => r.pre = a.yes_no("pre")?,
            "post" => r.post = a.yes_no("post")?,
            _ => {
                let m = a.count("every M")? as u64;
                let mut cmds = Vec::new();
                while let Some(w) = a.peek() {
                    a.i += 1;
                    if w != "NULL" {
                        cmds.push(w.to_string());
                    }
                }
                r.every = Some((m, cmds));
            }
        }
    }
    Ok(Command::Run(r))
}

pub(super) fn print(a: &mut Args) -> Result<Command, String> {
    let text = a.word("the text")?.to_string();
    let mut newline = true;
    let to = print_keywords(a, "print keyword", "newline", |a| {
        newline = a.yes_no("newline")?;
        Ok(())
    })?;
    Ok(Command::Print(Print { text, to, newline }))
}

/// The keywords of `print` or `fix print` (`what`) to the end of the line: `file F`, `append F`
/// and `screen yes|no` into the returned target, the command's own keyword `own` by `read_own`.
pub(super) fn print_keywords(
    a: &mut Args,
    what: &str,
    own: &str,
    mut read_own: impl FnMut(&mut Args) -> Result<(), String>,
) -> Result<PrintTarget, String> {
    let mut to = PrintTarget::default();
    while !a.done() {
        match a.keyword(what, &["file", "append", "screen", own])? {
            k @ ("file" | "append") => {
                to.file = Some(PathBuf::from(a.word("the file name")?));
                to.append = k == "append";
            }
            "screen" => to.screen = a.yes_no("screen")?,
            _ => read_own(a)?,
        }
    }
    Ok(to)
}
