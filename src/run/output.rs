//! Output files of a run: tables written line by line under their final name ([`LiveFile`]),
//! whole files written under a temporary name (`NAME.partial`) and renamed when complete
//! ([`PartialFile`], snapshots and other tools' outputs), legacy ASCII VTK writers for particles
//! and meshes, ASCII STL, and the C `printf` subset used by `thermo_modify format`.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use crate::deck::format::format_g;

/// The temporary name of `path` while it is being written.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}

/// A text file that appears under its real name only when [`PartialFile::commit`] is called;
/// [`PartialFile::discard`] (or dropping it) removes the partial file.
pub struct PartialFile {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl PartialFile {
    /// Start `path` (under `path.partial`); with `append` the existing content is kept.
    pub fn create(path: &Path, append: bool) -> io::Result<PartialFile> {
        let tmp = partial_path(path);
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            crate::output::create_folder(dir)?;
        }
        if append && path.exists() {
            std::fs::copy(path, &tmp)?;
        }
        let file = OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(&tmp)?;
        Ok(PartialFile {
            path: path.to_path_buf(),
            tmp,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// The final name.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Append text.
    pub fn write_str(&mut self, s: &str) -> io::Result<()> {
        self.writer
            .as_mut()
            .expect("not committed")
            .write_all(s.as_bytes())
    }

    /// Flush and rename to the final name.
    pub fn commit(mut self) -> io::Result<PathBuf> {
        if let Some(mut w) = self.writer.take() {
            w.flush()?;
        }
        std::fs::rename(&self.tmp, &self.path)?;
        Ok(self.path.clone())
    }

    /// Remove the partial file.
    pub fn discard(mut self) {
        self.writer.take();
        let _ = std::fs::remove_file(&self.tmp);
    }
}

impl Drop for PartialFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// An output file written as the run goes (`fix print`, `fix ave/time`, the compaction table),
/// as LIGGGHTS users expect: opened under its final name (a stale file of that name is replaced
/// at open, or appended to with `append`), each [`LiveFile::write_str`] goes to the operating
/// system at once, so the file holds whole lines up to the last output step even if the run
/// fails, is interrupted or is killed.
pub struct LiveFile {
    path: PathBuf,
    file: File,
}

impl LiveFile {
    /// Open `path` (truncated, or appended to with `append`); its folder is created if needed.
    pub fn create(path: &Path, append: bool) -> io::Result<LiveFile> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            crate::output::create_folder(dir)?;
        }
        let file = OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(path)?;
        Ok(LiveFile {
            path: path.to_path_buf(),
            file,
        })
    }

    /// The file name.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Write whole lines (one system call; nothing is held back in a buffer).
    pub fn write_str(&mut self, s: &str) -> io::Result<()> {
        self.file.write_all(s.as_bytes())
    }

    /// Close the file; returns its name.
    pub fn close(mut self) -> io::Result<PathBuf> {
        self.file.flush()?;
        Ok(self.path)
    }
}

/// Write a whole file atomically (temporary name, then rename).
pub fn write_atomically(path: &Path, content: &str) -> io::Result<()> {
    let mut f = PartialFile::create(path, false)?;
    f.write_str(content)?;
    f.commit().map(|_| ())
}

/// A snapshot file name: `*` replaced by the step (LIGGGHTS dump naming).
pub fn snapshot_name(pattern: &str, step: u64) -> PathBuf {
    PathBuf::from(pattern.replacen('*', &step.to_string(), 1))
}

/// A per-point or per-cell data array of a VTK file.
pub enum VtkArray {
    /// A named array of integers, one per point or cell (VTK type `int`).
    Int(&'static str, Vec<i64>),
    /// A named array of floating-point values, one per point or cell (VTK type `double`).
    Double(&'static str, Vec<f64>),
    /// Three components per tuple.
    Vector(&'static str, Vec<Vector3<f64>>),
    /// Three integers per tuple (image flags).
    IntVector(&'static str, Vec<[i32; 3]>),
}

impl VtkArray {
    fn write(&self, s: &mut String) {
        use std::fmt::Write as _;
        match self {
            VtkArray::Int(name, v) => {
                let _ = writeln!(s, "{name} 1 {} int", v.len());
                for x in v {
                    let _ = writeln!(s, "{x}");
                }
            }
            VtkArray::Double(name, v) => {
                let _ = writeln!(s, "{name} 1 {} double", v.len());
                for x in v {
                    let _ = writeln!(s, "{}", num(*x));
                }
            }
            VtkArray::IntVector(name, v) => {
                let _ = writeln!(s, "{name} 3 {} int", v.len());
                for [a, b, c] in v {
                    let _ = writeln!(s, "{a} {b} {c}");
                }
            }
            VtkArray::Vector(name, v) => {
                let _ = writeln!(s, "{name} 3 {} double", v.len());
                for x in v {
                    let _ = writeln!(s, "{} {} {}", num(x.x), num(x.y), num(x.z));
                }
            }
        }
    }
}

/// The shortest text that reads back as exactly `x`.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn points(s: &mut String, pts: impl ExactSizeIterator<Item = Vector3<f64>>) {
    use std::fmt::Write as _;
    let _ = writeln!(s, "POINTS {} double", pts.len());
    for p in pts {
        let _ = writeln!(s, "{} {} {}", num(p.x), num(p.y), num(p.z));
    }
}

fn field(s: &mut String, section: &str, n: usize, arrays: &[VtkArray]) {
    use std::fmt::Write as _;
    if arrays.is_empty() {
        return;
    }
    let _ = writeln!(s, "{section} {n}");
    let _ = writeln!(s, "FIELD FieldData {}", arrays.len());
    for a in arrays {
        a.write(s);
    }
}

/// Legacy ASCII VTK (version 3.0) POLYDATA with one vertex per particle and point data arrays.
pub fn particle_vtk(step: u64, positions: &[Vector3<f64>], arrays: &[VtkArray]) -> String {
    use std::fmt::Write as _;
    let n = positions.len();
    let mut s = format!(
        "# vtk DataFile Version 3.0\nGenerated by mcdem, step {step}\nASCII\nDATASET POLYDATA\n"
    );
    points(&mut s, positions.iter().copied());
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for k in 0..n {
        let _ = writeln!(s, "1 {k}");
    }
    field(&mut s, "POINT_DATA", n, arrays);
    s
}

/// Legacy ASCII VTK POLYDATA of triangles (three points per triangle, as LIGGGHTS writes them)
/// with cell data arrays.
pub fn mesh_vtk(step: u64, triangles: &[[Vector3<f64>; 3]], arrays: &[VtkArray]) -> String {
    use std::fmt::Write as _;
    let m = triangles.len();
    let mut s = format!(
        "# vtk DataFile Version 3.0\nGenerated by mcdem, step {step}\nASCII\nDATASET POLYDATA\n"
    );
    points(
        &mut s,
        triangles
            .iter()
            .flatten()
            .copied()
            .collect::<Vec<_>>()
            .into_iter(),
    );
    let _ = writeln!(s, "POLYGONS {m} {}", 4 * m);
    for k in 0..m {
        let _ = writeln!(s, "3 {} {} {}", 3 * k, 3 * k + 1, 3 * k + 2);
    }
    field(&mut s, "CELL_DATA", m, arrays);
    s
}

/// ASCII STL of triangles.
pub fn ascii_stl(name: &str, triangles: &[[Vector3<f64>; 3]]) -> String {
    use std::fmt::Write as _;
    let mut s = format!("solid {name}\n");
    for [a, b, c] in triangles {
        let n = (b - a).cross(&(c - a));
        let n = if n.norm() > 0.0 { n.normalize() } else { n };
        let _ = writeln!(
            s,
            "  facet normal {:e} {:e} {:e}\n    outer loop",
            n.x, n.y, n.z
        );
        for p in [a, b, c] {
            let _ = writeln!(s, "      vertex {:e} {:e} {:e}", p.x, p.y, p.z);
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    let _ = writeln!(s, "endsolid {name}");
    s
}

/// A value for [`c_format`].
#[derive(Clone, Copy, Debug)]
pub enum CValue {
    /// The value of an integer thermo column (`step`, `atoms`, …); float conversions convert it.
    Int(i64),
    /// The value of a floating-point thermo column; integer conversions truncate it.
    Float(f64),
}

/// Largest field width and precision of a [`c_format`] conversion (a line of a table, not an
/// allocation set by a typo).
pub const MAX_FORMAT_WIDTH: usize = 200;

/// Format one value with a C `printf` format holding one conversion (`%d %i %u %e %E %f %g %G`,
/// flags `-+ 0`, width, precision); text around the conversion is kept. Integer conversions of
/// a float truncate it, float conversions of an integer convert it.
pub fn c_format(fmt: &str, value: CValue) -> Result<String, String> {
    let start = fmt
        .find('%')
        .ok_or_else(|| format!("format '{fmt}' has no % conversion"))?;
    let b = fmt.as_bytes();
    let mut i = start + 1;
    let (mut left, mut plus, mut space, mut zero) = (false, false, false, false);
    while i < b.len() && b"-+ 0#".contains(&b[i]) {
        match b[i] {
            b'-' => left = true,
            b'+' => plus = true,
            b' ' => space = true,
            b'0' => zero = true,
            _ => {}
        }
        i += 1;
    }
    let w0 = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let bounded = |digits: &str, what: &str| -> Result<usize, String> {
        match digits.parse::<usize>() {
            _ if digits.is_empty() => Ok(0),
            Ok(v) if v <= MAX_FORMAT_WIDTH => Ok(v),
            _ => Err(format!(
                "format '{fmt}': {what} {digits} is too large (at most {MAX_FORMAT_WIDTH})"
            )),
        }
    };
    let width = bounded(&fmt[w0..i], "field width")?;
    let mut precision: Option<usize> = None;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let p0 = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        precision = Some(bounded(&fmt[p0..i], "precision")?);
    }
    while i < b.len() && b"lhqLjzt".contains(&b[i]) {
        i += 1;
    }
    let conv = *b
        .get(i)
        .ok_or_else(|| format!("format '{fmt}' ends inside a conversion"))? as char;
    let x = match value {
        CValue::Int(v) => v as f64,
        CValue::Float(v) => v,
    };
    let mut body = match conv {
        'd' | 'i' | 'u' => {
            let v = match value {
                CValue::Int(v) => v,
                CValue::Float(v) => v as i64,
            };
            v.abs().to_string()
        }
        'f' | 'F' => format!("{:.*}", precision.unwrap_or(6), x.abs()),
        'e' | 'E' => {
            let s = c_exp(x.abs(), precision.unwrap_or(6));
            if conv == 'E' {
                s.to_uppercase()
            } else {
                s
            }
        }
        'g' | 'G' => {
            let s = format_g(x.abs(), precision.unwrap_or(6));
            if conv == 'G' {
                s.to_uppercase()
            } else {
                s
            }
        }
        c => {
            return Err(format!(
                "format '{fmt}': conversion '%{c}' is not supported (use d, e, f or g)"
            ))
        }
    };
    let negative =
        x < 0.0 || (x == 0.0 && x.is_sign_negative() && !matches!(conv, 'd' | 'i' | 'u'));
    let sign = if negative {
        "-"
    } else if plus {
        "+"
    } else if space {
        " "
    } else {
        ""
    };
    if zero && !left && width > body.len() + sign.len() && x.is_finite() {
        body = format!("{}{}", "0".repeat(width - body.len() - sign.len()), body);
    }
    let num = format!("{sign}{body}");
    let padded = if left {
        format!("{num:<width$}")
    } else {
        format!("{num:>width$}")
    };
    Ok(format!("{}{}{}", &fmt[..start], padded, &fmt[i + 1..]))
}

/// C `%.{p}e` (exponent with sign and at least two digits).
fn c_exp(x: f64, p: usize) -> String {
    let s = format!("{:.*e}", p, x);
    match s.split_once('e') {
        Some((m, e)) => {
            let v: i32 = e.parse().unwrap_or(0);
            format!("{m}e{}{:02}", if v < 0 { '-' } else { '+' }, v.abs())
        }
        None => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_formats() {
        assert_eq!(
            c_format("%14.8g", CValue::Float(8e-9)).unwrap(),
            "         8e-09"
        );
        assert_eq!(c_format("%8d", CValue::Int(50)).unwrap(), "      50");
        assert_eq!(c_format("%-6d|", CValue::Int(5)).unwrap(), "5     |");
        assert_eq!(
            c_format("%.3e", CValue::Float(-12345.678)).unwrap(),
            "-1.235e+04"
        );
        assert_eq!(
            c_format("%10.4f", CValue::Float(1.23456789)).unwrap(),
            "    1.2346"
        );
        assert_eq!(
            c_format("%08.2f", CValue::Float(-1.23456)).unwrap(),
            "-0001.23"
        );
        assert_eq!(c_format("%+g", CValue::Float(2.0)).unwrap(), "+2");
        assert_eq!(c_format("x=%g s", CValue::Int(3)).unwrap(), "x=3 s");
        assert_eq!(c_format("%ld", CValue::Float(7.9)).unwrap(), "7");
        assert!(c_format("%s", CValue::Int(1)).is_err());
        assert!(c_format("abc", CValue::Int(1)).is_err());
        assert!(c_format("%.65536f", CValue::Float(1.0))
            .unwrap_err()
            .contains("at most 200"));
        assert!(c_format("%70000d", CValue::Int(1))
            .unwrap_err()
            .contains("at most 200"));
        assert!(c_format("%99999999999999999999999g", CValue::Int(1)).is_err());
        assert_eq!(c_format("%5.200f", CValue::Int(0)).unwrap().len(), 202);
    }

    #[test]
    fn vtk_layout() {
        let s = particle_vtk(
            20,
            &[Vector3::new(0.0, 0.0, 0.0), Vector3::new(3e-4, 0.0, 0.0)],
            &[
                VtkArray::Int("id", vec![1, 2]),
                VtkArray::Double("radius", vec![1e-4, 5e-5]),
            ],
        );
        assert_eq!(
            s,
            "# vtk DataFile Version 3.0\nGenerated by mcdem, step 20\nASCII\nDATASET POLYDATA\nPOINTS 2 double\n0 0 0\n0.0003 0 0\nVERTICES 2 4\n1 0\n1 1\nPOINT_DATA 2\nFIELD FieldData 2\nid 1 2 int\n1\n2\nradius 1 2 double\n0.0001\n5e-5\n"
        );
        let tri = [[Vector3::zeros(), Vector3::x(), Vector3::y()]];
        let m = mesh_vtk(0, &tri, &[VtkArray::Double("area", vec![0.5])]);
        assert!(m.contains("POINTS 3 double\n0 0 0\n1 0 0\n0 1 0\nPOLYGONS 1 4\n3 0 1 2\nCELL_DATA 1\nFIELD FieldData 1\narea 1 1 double\n0.5\n"), "{m}");
        let stl = ascii_stl("m", &tri);
        assert!(
            stl.starts_with("solid m\n  facet normal 0e0 0e0 1e0\n"),
            "{stl}"
        );
    }

    #[test]
    fn live_files_hold_every_line_at_once() {
        let dir = std::env::temp_dir().join(format!("mcdem-live-{}", std::process::id()));
        let p = dir.join("sub/t.txt");
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, "stale output of an earlier run\n").unwrap();
        let mut f = LiveFile::create(&p, false).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "", "replaced at open");
        f.write_str("# title\n").unwrap();
        f.write_str("1 2\n").unwrap();
        // Readable before the file is closed (as after a kill -9).
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "# title\n1 2\n");
        drop(f);
        let mut g = LiveFile::create(&p, true).unwrap();
        g.write_str("3 4\n").unwrap();
        assert_eq!(g.close().unwrap(), p);
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "# title\n1 2\n3 4\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn partial_files_appear_only_on_commit() {
        let dir = std::env::temp_dir().join(format!("mcdem-out-{}", std::process::id()));
        let p = dir.join("sub/a.txt");
        let mut f = PartialFile::create(&p, false).unwrap();
        f.write_str("x\n").unwrap();
        assert!(!p.exists() && partial_path(&p).exists());
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "x\n");
        let mut g = PartialFile::create(&p, true).unwrap();
        g.write_str("y\n").unwrap();
        g.discard();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "x\n");
        assert!(!partial_path(&p).exists());
        let mut h = PartialFile::create(&p, true).unwrap();
        h.write_str("y\n").unwrap();
        h.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "x\ny\n");
        {
            let _dropped = PartialFile::create(&dir.join("b.txt"), false).unwrap();
        }
        assert!(!partial_path(&dir.join("b.txt")).exists());
        assert_eq!(
            snapshot_name("post/p_*.vtk", 40),
            PathBuf::from("post/p_40.vtk")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
