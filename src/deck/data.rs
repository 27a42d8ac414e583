//! LIGGGHTS/LAMMPS data files for `atom_style sphere|granular` (`read_data`).
//!
//! Header: the first line is a title and skipped; then `N atoms`, `N atom types`,
//! `xlo xhi`, `ylo yhi`, `zlo zhi` (other counts such as `bonds` must be 0; a non-zero tilt
//! `xy xz yz` is refused). Sections: `Atoms` with lines `id type diameter density x y z
//! [ix iy iz]`, optional `Velocities` with `id vx vy vz wx wy wz`; `Masses` is ignored (sphere
//! masses come from diameter and density). `#` starts a comment.
//!
//! [`write_data_text`] writes the same format as LIGGGHTS 3.8's `write_data` for these styles:
//! the header, `Atoms` with image flags, `Velocities` with the angular velocities, every number
//! with 17 significant digits (C's `%-1.16e`), so that a file read back gives the same doubles.

use std::collections::HashMap;
use std::path::Path;

/// One particle of a data file.
#[derive(Clone, Debug, PartialEq)]
pub struct DataAtom {
    /// Atom ID (`Atoms` column 1), ≥ 1 and unique.
    pub id: u64,
    /// Atom type (`Atoms` column 2), in 1..=`atom types`.
    pub atom_type: usize,
    /// m (> 0).
    pub diameter: f64,
    /// kg/m³ (> 0).
    pub density: f64,
    /// m.
    pub position: [f64; 3],
    /// Periodic image flags (0 when not given).
    pub image: [i32; 3],
    /// m/s (0 without a Velocities section).
    pub velocity: [f64; 3],
    /// rad/s.
    pub omega: [f64; 3],
}

/// A data file's content.
#[derive(Clone, Debug, PartialEq)]
pub struct DataFile {
    /// Number of atom types (the header's `N atom types`).
    pub atom_types: usize,
    /// Box lower corner, m.
    pub box_lo: [f64; 3],
    /// Box upper corner, m.
    pub box_hi: [f64; 3],
    /// In file order.
    pub atoms: Vec<DataAtom>,
}

/// Read and check a data file. The error is a sentence naming the data file's line.
pub fn read_data_file(path: &Path) -> Result<DataFile, String> {
    let bytes = std::fs::read(path)
        .map_err(|e| format!("cannot read data file {}: {e}", path.display()))?;
    let text = super::script::decode_text(&bytes)
        .map_err(|(line, e)| format!("{}:{line}: {e}", path.display()))?;
    parse_data(&text).map_err(|e| at_file(&path.display().to_string(), &e))
}

/// `FILE:LINE: message` for a [`parse_data`] error that starts with its line number,
/// `FILE: message` for one about the whole file.
pub fn at_file(file: &str, e: &str) -> String {
    if e.starts_with(|c: char| c.is_ascii_digit()) {
        format!("{file}:{e}")
    } else {
        format!("{file}: {e}")
    }
}

const SECTIONS: &[&str] = &[
    "Atoms",
    "Velocities",
    "Masses",
    "Bonds",
    "Angles",
    "Dihedrals",
    "Impropers",
    "Ellipsoids",
    "Lines",
    "Triangles",
    "Bodies",
    "Pair Coeffs",
    "PairIJ Coeffs",
    "Bond Coeffs",
    "Angle Coeffs",
    "Dihedral Coeffs",
    "Improper Coeffs",
];

/// Parse data-file text (see the module docs). Errors start with the line number.
pub fn parse_data(text: &str) -> Result<DataFile, String> {
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.split('#').next().unwrap_or("").trim()))
        .collect();
    let mut natoms: Option<usize> = None;
    let mut ntypes: Option<usize> = None;
    let mut lo = [None; 3];
    let mut hi = [None; 3];
    let mut k = 1; // skip the title line
                   // Header.
    while k < lines.len() {
        let (n, l) = lines[k];
        if l.is_empty() {
            k += 1;
            continue;
        }
        if SECTIONS.iter().any(|s| l.starts_with(s)) {
            break;
        }
        let w: Vec<&str> = l.split_whitespace().collect();
        let tail = w[1..].join(" ");
        let count = |s: &str| -> Result<usize, String> {
            s.parse()
                .map_err(|_| format!("{n}: expected a count, got '{s}' in '{l}'"))
        };
        match tail.as_str() {
            "atoms" => natoms = Some(count(w[0])?),
            "atom types" => {
                let t = count(w[0])?;
                ntypes = Some(
                    super::parse::check_atom_types(t, "'atom types'")
                        .map_err(|e| format!("{n}: {e}"))?,
                )
            }
            "bonds"
            | "angles"
            | "dihedrals"
            | "impropers"
            | "bond types"
            | "angle types"
            | "dihedral types"
            | "improper types"
            | "ellipsoids"
            | "lines"
            | "triangles"
            | "bodies"
            | "extra bond per atom"
            | "extra angle per atom"
            | "extra dihedral per atom"
            | "extra improper per atom"
            | "extra special per atom" => {
                if count(w[0])? != 0 {
                    return Err(format!(
                        "{n}: '{l}': only spheres are supported (atom_style sphere/granular)"
                    ));
                }
            }
            _ if w.len() == 4
                && ["xlo xhi", "ylo yhi", "zlo zhi"].contains(&w[2..].join(" ").as_str()) =>
            {
                let d = match w[2] {
                    "xlo" => 0,
                    "ylo" => 1,
                    _ => 2,
                };
                let a = float(w[0], n, l)?;
                let b = float(w[1], n, l)?;
                if b <= a {
                    return Err(format!("{n}: '{l}': the upper bound must exceed the lower"));
                }
                lo[d] = Some(a);
                hi[d] = Some(b);
            }
            _ if w.len() == 6 && w[3..] == ["xy", "xz", "yz"] => {
                if (0..3).any(|i| !w[i].parse::<f64>().is_ok_and(|v| v == 0.0)) {
                    return Err(format!("{n}: '{l}': triclinic boxes are not supported"));
                }
            }
            _ => return Err(format!("{n}: unknown header line '{l}'")),
        }
        k += 1;
    }
    let natoms = natoms.ok_or("the header has no 'N atoms' line")?;
    let ntypes = ntypes.ok_or("the header has no 'N atom types' line")?;
    if ntypes == 0 {
        return Err("'atom types' must be at least 1".into());
    }
    let mut box_lo = [0.0; 3];
    let mut box_hi = [0.0; 3];
    for d in 0..3 {
        let names = ["xlo xhi", "ylo yhi", "zlo zhi"][d];
        box_lo[d] = lo[d].ok_or_else(|| format!("the header has no '{names}' line"))?;
        box_hi[d] = hi[d].expect("set together with lo");
    }

    let mut atoms: Vec<DataAtom> = Vec::new();
    let mut index: HashMap<u64, usize> = HashMap::new();
    let mut have_velocities = false;
    // The last section read and the header count that gave its lines.
    let mut previous: Option<(&str, usize)> = None;
    // Sections.
    while k < lines.len() {
        let (n, l) = lines[k];
        if l.is_empty() {
            k += 1;
            continue;
        }
        // The style hint after '#' was stripped with the comment; LIGGGHTS ignores it too.
        let section = l;
        let rows = match section {
            "Atoms" => natoms,
            "Velocities" => natoms,
            "Masses" => ntypes,
            _ => {
                let numbers = l
                    .split_whitespace()
                    .next()
                    .is_some_and(|w| w.parse::<f64>().is_ok());
                return Err(match previous {
                    // A row past the count: the header's count is smaller than the section.
                    Some((prev, rows)) if numbers => format!(
                        "{n}: a line of numbers after the {rows} lines of section {prev}: the header declares {} but the section has more lines ('{l}')",
                        if prev == "Masses" {
                            format!("{ntypes} atom types")
                        } else {
                            format!("{natoms} atoms")
                        }
                    ),
                    _ => format!(
                        "{n}: section '{section}' is not supported (only Atoms, Velocities, Masses)"
                    ),
                });
            }
        };
        previous = Some((section, rows));
        // Rows follow after one (usually blank) line.
        k += 1;
        while k < lines.len() && lines[k].1.is_empty() {
            k += 1;
        }
        let mut read = 0;
        while read < rows {
            let Some(&(m, row)) = lines.get(k) else {
                return Err(format!(
                    "{n}: section {section} ends after {read} of {rows} lines"
                ));
            };
            if SECTIONS.contains(&row) {
                return Err(format!(
                    "{n}: section {section} ends after {read} of {rows} lines"
                ));
            }
            k += 1;
            if row.is_empty() {
                continue;
            }
            let w: Vec<&str> = row.split_whitespace().collect();
            match section {
                "Atoms" => {
                    if w.len() != 7 && w.len() != 10 {
                        return Err(format!(
                            "{m}: an Atoms line has 7 values (id type diameter density x y z) or 10 (with ix iy iz), got {}: '{row}'",
                            w.len()
                        ));
                    }
                    let id: u64 = int(w[0], m, row)?;
                    let atom_type: usize = int(w[1], m, row)?;
                    if atom_type == 0 || atom_type > ntypes {
                        return Err(format!(
                            "{m}: atom type {atom_type} is outside 1..{ntypes} ('atom types' in the header)"
                        ));
                    }
                    let diameter = float(w[2], m, row)?;
                    let density = float(w[3], m, row)?;
                    if diameter <= 0.0 || density <= 0.0 {
                        return Err(format!(
                            "{m}: atom {id}: diameter and density must be > 0 (point particles are not supported)"
                        ));
                    }
                    let position = [
                        float(w[4], m, row)?,
                        float(w[5], m, row)?,
                        float(w[6], m, row)?,
                    ];
                    let mut image = [0; 3];
                    if w.len() == 10 {
                        for d in 0..3 {
                            image[d] = w[7 + d].parse().map_err(|_| {
                                format!(
                                    "{m}: image flag '{}' is not an integer in {}..={}",
                                    w[7 + d],
                                    i32::MIN,
                                    i32::MAX
                                )
                            })?;
                        }
                    }
                    if id == 0 {
                        return Err(format!("{m}: atom IDs must be positive"));
                    }
                    if index.insert(id, atoms.len()).is_some() {
                        return Err(format!("{m}: atom ID {id} appears twice"));
                    }
                    atoms.push(DataAtom {
                        id,
                        atom_type,
                        diameter,
                        density,
                        position,
                        image,
                        velocity: [0.0; 3],
                        omega: [0.0; 3],
                    });
                }
                "Velocities" => {
                    if w.len() != 7 {
                        return Err(format!(
                            "{m}: a Velocities line has 7 values (id vx vy vz wx wy wz), got {}",
                            w.len()
                        ));
                    }
                    let id: u64 = int(w[0], m, row)?;
                    let &i = index.get(&id).ok_or_else(|| {
                        format!("{m}: Velocities for atom {id}, which is not in the Atoms section (Atoms must come first)")
                    })?;
                    for d in 0..3 {
                        atoms[i].velocity[d] = float(w[1 + d], m, row)?;
                        atoms[i].omega[d] = float(w[4 + d], m, row)?;
                    }
                    have_velocities = true;
                }
                _ => {} // Masses: ignored
            }
            read += 1;
        }
    }
    let _ = have_velocities;
    if atoms.len() != natoms {
        return Err(format!(
            "the header says {natoms} atoms but the Atoms section has {}",
            atoms.len()
        ));
    }
    Ok(DataFile {
        atom_types: ntypes,
        box_lo,
        box_hi,
        atoms,
    })
}

/// C's `printf("%.16e", v)`: 17 significant digits, a signed exponent of at least two digits
/// (`-1.0000000000000000e-03`), as LAMMPS' `write_data` prints numbers.
pub fn format_e16(v: f64) -> String {
    if !v.is_finite() {
        return super::format::format_g(v, 6);
    }
    let s = format!("{v:.16e}");
    let (mantissa, exp) = s.split_once('e').expect("{:e} always has an exponent");
    let x: i32 = exp.parse().expect("{:e} exponent is an integer");
    let sign = if x < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", x.abs())
}

/// The text of a data file holding `data` (see the module docs), atoms in the order given;
/// `title` is the first line. Every atom's velocity and angular velocity go into `Velocities`,
/// as LIGGGHTS writes them.
pub fn write_data_text(title: &str, data: &DataFile) -> String {
    use std::fmt::Write;
    let mut t = String::new();
    let e = format_e16;
    let _ = writeln!(t, "{}", title.replace('\n', " "));
    let _ = writeln!(t);
    let _ = writeln!(t, "{} atoms", data.atoms.len());
    let _ = writeln!(t, "{} atom types", data.atom_types);
    let _ = writeln!(t);
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let (lo, hi) = (e(data.box_lo[k]), e(data.box_hi[k]));
        let _ = writeln!(t, "{lo} {hi} {axis}lo {axis}hi");
    }
    if data.atoms.is_empty() {
        return t;
    }
    let _ = writeln!(t, "\nAtoms\n");
    for a in &data.atoms {
        let [x, y, z] = a.position.map(e);
        let [ix, iy, iz] = a.image;
        let (d, rho) = (e(a.diameter), e(a.density));
        let _ = writeln!(
            t,
            "{} {} {d} {rho} {x} {y} {z} {ix} {iy} {iz}",
            a.id, a.atom_type
        );
    }
    let _ = writeln!(t, "\nVelocities\n");
    for a in &data.atoms {
        let [vx, vy, vz] = a.velocity.map(e);
        let [wx, wy, wz] = a.omega.map(e);
        let _ = writeln!(t, "{} {vx} {vy} {vz} {wx} {wy} {wz}", a.id);
    }
    t
}

fn float(s: &str, line: usize, text: &str) -> Result<f64, String> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("{line}: '{s}' is not a number in '{text}'"))
}

fn int<T: std::str::FromStr>(s: &str, line: usize, text: &str) -> Result<T, String> {
    s.parse()
        .map_err(|_| format!("{line}: '{s}' is not a non-negative integer in '{text}'"))
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "LIGGGHTS data file
# comment

 2 atoms
 1 atom types
-5e-4 5e-4 xlo xhi
-3e-4 3e-4 ylo yhi
-3e-4 3e-4 zlo zhi
0 0 0 xy xz yz

Atoms # granular

2 1 2e-4 1541.1 1e-4 0 0
1 1 2e-4 1541.1 -1e-4 0 0 0 1 -1

Velocities

1 0.1 0 0 0 0 5
2 0 0 0 0 0 0
";

    #[test]
    fn reads_header_atoms_and_velocities() {
        let d = parse_data(GOOD).unwrap();
        assert_eq!(d.atom_types, 1);
        assert_eq!(d.box_lo, [-5e-4, -3e-4, -3e-4]);
        assert_eq!(d.box_hi, [5e-4, 3e-4, 3e-4]);
        assert_eq!(d.atoms.len(), 2);
        assert_eq!(d.atoms[0].id, 2);
        assert_eq!(d.atoms[1].image, [0, 1, -1]);
        assert_eq!(d.atoms[1].velocity, [0.1, 0.0, 0.0]);
        assert_eq!(d.atoms[1].omega, [0.0, 0.0, 5.0]);
        assert_eq!(d.atoms[0].velocity, [0.0; 3]);
    }

    #[test]
    fn numbers_are_printed_as_c_does() {
        assert_eq!(format_e16(-1e-3), "-1.0000000000000000e-03");
        assert_eq!(format_e16(0.0), "0.0000000000000000e+00");
        assert_eq!(format_e16(1541.1), "1.5410999999999999e+03");
        assert_eq!(format_e16(2e-4), "2.0000000000000001e-04");
        assert_eq!(format_e16(1.5e120), "1.5000000000000001e+120");
    }

    #[test]
    fn written_files_read_back_bit_for_bit() {
        let mut d = parse_data(GOOD).unwrap();
        d.atoms[0].position = [1.0 / 3.0, -2.0 / 7.0, 1e-300];
        d.atoms[0].velocity = [f64::MIN_POSITIVE, -0.1, 3.0e8];
        d.atoms[0].image = [-2, 0, 7];
        let text = write_data_text("LAMMPS data file via write_data, mcdem", &d);
        assert!(text.contains("\nAtoms\n\n2 1 2.0000000000000001e-04 1.5410999999999999e+03 "));
        assert!(text.contains(" -2 0 7\n"), "{text}");
        assert_eq!(parse_data(&text).unwrap(), d);
    }

    #[test]
    fn errors_about_the_whole_file_read_as_a_sentence() {
        let dir = std::env::temp_dir().join(format!("mcdem-data-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.data");
        std::fs::write(&path, "title\n").unwrap();
        let e = read_data_file(&path).unwrap_err();
        assert!(
            e.ends_with("a.data: the header has no 'N atoms' line"),
            "{e}"
        );
        std::fs::write(&path, GOOD.replace("2 1 2e-4", "2 2 2e-4")).unwrap();
        let e = read_data_file(&path).unwrap_err();
        assert!(
            e.ends_with("a.data:13: atom type 2 is outside 1..1 ('atom types' in the header)"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn masses_section_is_ignored() {
        let t = GOOD.replace("Atoms # granular", "Masses\n\n1 1.0\n\nAtoms");
        assert_eq!(parse_data(&t).unwrap().atoms.len(), 2);
    }

    #[test]
    fn errors_name_the_line() {
        let error = |from: &str, to: &str| parse_data(&GOOD.replace(from, to)).unwrap_err();
        let e = error("2 1 2e-4", "2 2 2e-4");
        assert!(e.starts_with("13: atom type 2 is outside 1..1"), "{e}");
        let e = error("1541.1 1e-4 0 0", "1541.1 1e-4 0");
        assert!(e.starts_with("13: an Atoms line has 7 values"), "{e}");
        // (the text replaced, its replacement, what the message says)
        let cases = [
            ("2 atoms", "3 atoms", "ends after 2 of 3"),
            ("2 1 2e-4 1541.1", "1 1 2e-4 1541.1", "appears twice"),
            ("0 0 0 xy", "0.1 0 0 xy", "triclinic"),
            ("Velocities", "Bonds", "section 'Bonds' is not supported"),
            (" 1 atom types", " 1 atom types\n 3 bonds", "only spheres"),
            ("-3e-4 3e-4 zlo zhi", "", "zlo zhi"),
            ("2 1 2e-4 1541.1", "2 1 0 1541.1", "point particles"),
            ("1 0.1 0 0", "7 0.1 0 0", "atom 7"),
            (
                "2 0 0 0 0 0 0\n",
                "",
                "section Velocities ends after 1 of 2",
            ),
            (
                " 1 atom types",
                " 1 atom types\n 4 wombats",
                "unknown header line '4 wombats'",
            ),
            // More rows than the header's count (before: "section '1 1 2e-4 ...' is not
            // supported").
            (
                "2 atoms",
                "1 atoms",
                "14: a line of numbers after the 1 lines of section Atoms: the header declares 1 atoms but the section has more lines",
            ),
            (
                "-1e-4 0 0 0 1 -1",
                "-1e-4 0 0 0 99999999999 -1",
                "image flag '99999999999' is not an integer in -2147483648..=2147483647",
            ),
        ];
        for (from, to, says) in cases {
            let e = error(from, to);
            assert!(e.contains(says), "{from} -> {to}: {e}");
        }
    }
}
