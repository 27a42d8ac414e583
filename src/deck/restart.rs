//! mcdem's restart files (`write_restart`, `read_restart`): a text format of mcdem's own, NOT
//! LIGGGHTS' binary restart format (docs/deck-restart.md). A LIGGGHTS restart file given to
//! `read_restart` is refused with a pointer to `write_data`/`read_data`.
//!
//! Layout: the first line is [`MAGIC`]; then one record per line — `step N`, `time T`, `dt DT`,
//! `boundary` with six letters (x lo, x hi, y lo, ...), `group NAME BIT` for each group,
//! `stream ...` for each `insert/stream` fix followed by its `waiting ...` particles, `mask ID
//! MASK` for each atom (its group bits) — and a line `data`, after which the rest of the file
//! is a data file as `write_data` writes it (box, atom types, atoms with image flags,
//! velocities and spins). Numbers are written so that they read back to the same doubles.

use std::fmt::Write as _;

use super::command::BoundaryKind;
use super::data::{parse_data, write_data_text, DataFile};

/// The first line of every mcdem restart file.
pub const MAGIC: &str = "mcdem restart file, format 1";

/// A particle of an `insert/stream` fix that has not reached the insertion face yet.
#[derive(Clone, Debug, PartialEq)]
pub struct WaitingSave {
    /// The step it was inserted at and the step it reaches the face (may be negative after a
    /// `reset_timestep` to a smaller step).
    pub inserted: i64,
    /// See `inserted`.
    pub release: i64,
    /// Atom type and group bits.
    pub atom_type: u32,
    /// See `atom_type`.
    pub group: u32,
    /// m, kg, kg/m³.
    pub radius: f64,
    /// See `radius`.
    pub mass: f64,
    /// See `radius`.
    pub density: f64,
    /// Where it was inserted (m), the velocity it gets at the face (m/s), its spin (rad/s).
    pub origin: [f64; 3],
    /// See `origin`.
    pub velocity: [f64; 3],
    /// See `origin`.
    pub omega: [f64; 3],
}

/// The state of one `insert/stream` fix, restored by a fix of the same ID after
/// `read_restart` (as LIGGGHTS restores its insertion fixes).
#[derive(Clone, Debug, PartialEq)]
pub struct StreamSave {
    /// The fix ID.
    pub id: String,
    /// The first insertion step of its schedule.
    pub first: i64,
    /// Particles and mass (kg) inserted so far.
    pub inserted: u64,
    /// See `inserted`.
    pub mass: f64,
    /// The random generator: its 32-byte seed in hex and its word position.
    pub rng_seed: String,
    /// See `rng_seed`.
    pub rng_word: u128,
    /// The particles on their way to the face.
    pub waiting: Vec<WaitingSave>,
}

/// A restart file's content.
#[derive(Clone, Debug, PartialEq)]
pub struct RestartFile {
    /// The step counter and the simulated time (s) when it was written.
    pub step: u64,
    /// See `step`.
    pub time: f64,
    /// The time step, s.
    pub dt: f64,
    /// The `boundary` setting.
    pub boundary: [[BoundaryKind; 2]; 3],
    /// The groups: name and bit.
    pub groups: Vec<(String, u32)>,
    /// The group bits of each atom, in the order of `data.atoms`.
    pub masks: Vec<u32>,
    /// The `insert/stream` fixes.
    pub streams: Vec<StreamSave>,
    /// Box, atom types and atoms.
    pub data: DataFile,
}

fn letter(b: BoundaryKind) -> char {
    match b {
        BoundaryKind::Periodic => 'p',
        BoundaryKind::Fixed => 'f',
        BoundaryKind::Shrink => 's',
        BoundaryKind::ShrinkMin => 'm',
    }
}

fn v3(v: &[f64; 3]) -> String {
    format!("{:e} {:e} {:e}", v[0], v[1], v[2])
}

/// The text of a restart file.
pub fn write_restart_text(r: &RestartFile) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "{MAGIC}");
    let _ = writeln!(
        t,
        "# written by mcdem {}; read it with mcdem's read_restart (not a LIGGGHTS restart file)",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(t, "step {}", r.step);
    let _ = writeln!(t, "time {:e}", r.time);
    let _ = writeln!(t, "dt {:e}", r.dt);
    let b: Vec<String> = r
        .boundary
        .iter()
        .flatten()
        .map(|&k| letter(k).to_string())
        .collect();
    let _ = writeln!(t, "boundary {}", b.join(" "));
    for (name, bit) in &r.groups {
        let _ = writeln!(t, "group {name} {bit}");
    }
    for s in &r.streams {
        let _ = writeln!(
            t,
            "stream {} first {} inserted {} mass {:e} rng {} {} waiting {}",
            s.id,
            s.first,
            s.inserted,
            s.mass,
            s.rng_seed,
            s.rng_word,
            s.waiting.len()
        );
        for w in &s.waiting {
            let _ = writeln!(
                t,
                "waiting {} {} {} {} {:e} {:e} {:e} {} {} {}",
                w.inserted,
                w.release,
                w.atom_type,
                w.group,
                w.radius,
                w.mass,
                w.density,
                v3(&w.origin),
                v3(&w.velocity),
                v3(&w.omega)
            );
        }
    }
    for (a, m) in r.data.atoms.iter().zip(&r.masks) {
        let _ = writeln!(t, "mask {} {m}", a.id);
    }
    let _ = writeln!(t, "data");
    t.push_str(&write_data_text(
        &format!(
            "LAMMPS data file in an mcdem restart file, timestep = {}",
            r.step
        ),
        &r.data,
    ));
    t
}

/// Parse a restart file's bytes. `Err` is a sentence; a file that is not an mcdem restart file
/// (LIGGGHTS' binary restart files among them) is refused at its first line.
pub fn parse_restart(bytes: &[u8]) -> Result<RestartFile, String> {
    let first = bytes.split(|&b| b == b'\n').next().unwrap_or(&[]);
    if first.strip_suffix(b"\r").unwrap_or(first) != MAGIC.as_bytes() {
        let binary = bytes.iter().take(4096).any(|&b| b == 0);
        return Err(format!(
            "not an mcdem restart file ({}); mcdem reads only the restart files of its own write_restart. To carry a LIGGGHTS state into mcdem, use LIGGGHTS' write_data and read_data here",
            if binary {
                "a binary file: LIGGGHTS' restart files are a binary dump of its objects, which mcdem cannot read".to_string()
            } else {
                format!("the first line is not '{MAGIC}'")
            }
        ));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}"))?;
    let mut r = RestartFile {
        step: 0,
        time: 0.0,
        dt: f64::NAN,
        boundary: [[BoundaryKind::Periodic; 2]; 3],
        groups: Vec::new(),
        masks: Vec::new(),
        streams: Vec::new(),
        data: DataFile {
            atom_types: 0,
            box_lo: [0.0; 3],
            box_hi: [0.0; 3],
            atoms: Vec::new(),
        },
    };
    let mut masks: Vec<(u64, u32)> = Vec::new();
    let mut offset = 0;
    let mut data = None;
    let mut data_line = 0;
    for (k, line) in text.split_inclusive('\n').enumerate() {
        let n = k + 1;
        offset += line.len();
        let w: Vec<&str> = line.split_whitespace().collect();
        let bad = |what: &str| format!("line {n}: {what}: '{}'", line.trim_end());
        let num = |i: usize| -> Result<f64, String> {
            w.get(i)
                .and_then(|x| x.parse::<f64>().ok())
                .ok_or_else(|| bad("expected a number"))
        };
        let int = |i: usize| -> Result<i64, String> {
            w.get(i)
                .and_then(|x| x.parse::<i64>().ok())
                .ok_or_else(|| bad("expected an integer"))
        };
        if n == 1 || w.is_empty() || w[0].starts_with('#') {
            continue;
        }
        match w[0] {
            "step" => r.step = int(1)?.try_into().map_err(|_| bad("negative step"))?,
            "time" => r.time = num(1)?,
            "dt" => r.dt = num(1)?,
            "boundary" => {
                if w.len() != 7 {
                    return Err(bad("boundary needs six letters"));
                }
                for (i, x) in w[1..].iter().enumerate() {
                    r.boundary[i / 2][i % 2] = match *x {
                        "p" => BoundaryKind::Periodic,
                        "f" => BoundaryKind::Fixed,
                        "s" => BoundaryKind::Shrink,
                        "m" => BoundaryKind::ShrinkMin,
                        _ => return Err(bad("a boundary letter is p, f, s or m")),
                    };
                }
            }
            "group" if w.len() == 3 => {
                let bit = int(2)?;
                if bit <= 0 || bit > u32::MAX as i64 || (bit as u32).count_ones() != 1 {
                    return Err(bad("a group bit is a power of 2"));
                }
                r.groups.push((w[1].to_string(), bit as u32));
            }
            "mask" if w.len() == 3 => {
                let m = int(2)?;
                masks.push((
                    int(1)? as u64,
                    u32::try_from(m).map_err(|_| bad("mask out of range"))?,
                ));
            }
            "stream" if w.len() == 13 => r.streams.push(StreamSave {
                id: w[1].to_string(),
                first: int(3)?,
                inserted: int(5)?.try_into().map_err(|_| bad("negative count"))?,
                mass: num(7)?,
                rng_seed: w[9].to_string(),
                rng_word: w[10].parse().map_err(|_| bad("bad rng word position"))?,
                waiting: Vec::with_capacity(int(12)?.clamp(0, 1 << 20) as usize),
            }),
            "waiting" if w.len() == 17 => {
                let s = r
                    .streams
                    .last_mut()
                    .ok_or_else(|| bad("'waiting' before any 'stream'"))?;
                let f = |i: usize| -> Result<[f64; 3], String> {
                    Ok([num(i)?, num(i + 1)?, num(i + 2)?])
                };
                s.waiting.push(WaitingSave {
                    inserted: int(1)?,
                    release: int(2)?,
                    atom_type: u32::try_from(int(3)?).map_err(|_| bad("bad atom type"))?,
                    group: u32::try_from(int(4)?).map_err(|_| bad("bad group mask"))?,
                    radius: num(5)?,
                    mass: num(6)?,
                    density: num(7)?,
                    origin: f(8)?,
                    velocity: f(11)?,
                    omega: f(14)?,
                });
            }
            "data" => {
                data = Some(&text[offset..]);
                data_line = n;
                break;
            }
            _ => return Err(bad("unknown record")),
        }
    }
    let data = data.ok_or("no 'data' line (the file is cut short)")?;
    r.data = parse_data(data).map_err(|e| {
        // The data part's line numbers are counted from the line after 'data'.
        let digits = e.bytes().take_while(u8::is_ascii_digit).count();
        match (e[..digits].parse::<usize>(), e[digits..].strip_prefix(": ")) {
            (Ok(m), Some(rest)) => format!("line {}: {rest} (in its data part)", data_line + m),
            _ => format!("in its data part: {e}"),
        }
    })?;
    if r.dt.is_nan() || r.dt <= 0.0 {
        return Err("no positive 'dt' record".into());
    }
    let ids: std::collections::HashMap<u64, u32> = masks.into_iter().collect();
    r.masks = r
        .data
        .atoms
        .iter()
        .map(|a| ids.get(&a.id).copied().unwrap_or(1))
        .collect();
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::data::DataAtom;

    #[test]
    fn a_restart_file_reads_back_to_the_same_values() {
        let r = RestartFile {
            step: 2001,
            time: 0.02001,
            dt: 1e-5,
            boundary: [
                [BoundaryKind::Periodic; 2],
                [BoundaryKind::Fixed, BoundaryKind::ShrinkMin],
                [BoundaryKind::Shrink; 2],
            ],
            groups: vec![("all".into(), 1), ("nve_group".into(), 2)],
            masks: vec![3],
            streams: vec![StreamSave {
                id: "ins".into(),
                first: -7,
                inserted: 20,
                mass: 0.1 + 0.2,
                rng_seed: "00ff".into(),
                rng_word: 123456789012345678901234567890,
                waiting: vec![WaitingSave {
                    inserted: -5,
                    release: 30000,
                    atom_type: 1,
                    group: 3,
                    radius: 0.015,
                    mass: 1.0 / 3.0,
                    density: 2500.0,
                    origin: [0.1, -0.2, 2.0 / 3.0],
                    velocity: [0.0, -0.5, -2.0],
                    omega: [0.0; 3],
                }],
            }],
            data: DataFile {
                atom_types: 1,
                box_lo: [-1.0, -1.0, -0.05],
                box_hi: [1.0, 1.0, 2.85],
                atoms: vec![DataAtom {
                    id: 4,
                    atom_type: 1,
                    diameter: 0.03,
                    density: 2500.0,
                    position: [0.1, 0.2, 1.0 / 7.0],
                    image: [1, 0, 0],
                    velocity: [0.5, 0.0, -1.0 / 3.0],
                    omega: [1.0, 2.0, 3.0],
                }],
            },
        };
        let text = write_restart_text(&r);
        assert!(text.starts_with(MAGIC));
        assert_eq!(parse_restart(text.as_bytes()).unwrap(), r);
    }

    #[test]
    fn other_files_are_refused() {
        // LAMMPS/LIGGGHTS restart files start with binary integers
        let e = parse_restart(b"\x00\x00\x00\x00\x0b\x00\x00\x00LammpS").unwrap_err();
        assert!(e.contains("binary") && e.contains("write_data"), "{e}");
        let e = parse_restart(b"LAMMPS data file\n\n1 atoms\n").unwrap_err();
        assert!(e.contains("not an mcdem restart file"), "{e}");
        let e = parse_restart(format!("{MAGIC}\nstep 3\ndt 1e-5\n").as_bytes()).unwrap_err();
        assert!(e.contains("no 'data' line"), "{e}");
        let e = parse_restart(format!("{MAGIC}\nstep x\n").as_bytes()).unwrap_err();
        assert!(e.starts_with("line 2: expected an integer"), "{e}");
        let e = parse_restart(format!("{MAGIC}\nfoo 1\n").as_bytes()).unwrap_err();
        assert!(e.contains("unknown record"), "{e}");
        // An error in the data part names the file's line, not the data part's.
        let e = parse_restart(
            format!("{MAGIC}\nstep 3\ndt 1e-5\ndata\ntitle\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n1 1 0.1 1000 0.5 0.5\n")
                .as_bytes(),
        )
        .unwrap_err();
        assert!(
            e.starts_with("line 15: an Atoms line has 7 values")
                && e.ends_with("(in its data part)"),
            "{e}"
        );
    }
}
