//! Output commands in the executor: `dump`, `print`, thermo lines (header, columns, formats),
//! the gain lines, `fix ave/time` averaging and the `--compaction-csv` table.

use std::io::Write;

use crate::deck::command::*;
use crate::deck::format::{format_g, format_g_width};
use crate::deck::{DeckError, EvalContext};

use crate::run::compaction::CompactionLog;
use crate::run::output::{self, c_format, CValue};

use super::state::*;
use super::{err, Executor};

/// The ID of the temperature compute LIGGGHTS creates for thermo output.
const THERMO_TEMP: &str = "thermo_temp";

impl Executor<'_> {
    pub(super) fn dump(&mut self, s: &Statement, d: &Dump) -> Result<(), DeckError> {
        if self.st.dumps.iter().any(|x| x.dump.id == d.id) {
            return Err(err(
                s,
                format!("dump ID '{}' is already used (undump it first)", d.id),
            ));
        }
        let mask = self.st.group_mask(&d.group).map_err(|m| err(s, m))?;
        if let DumpStyle::MeshVtk { meshes, .. } | DumpStyle::MeshStl { meshes } = &d.style {
            for m in meshes {
                if self.st.mesh(m).is_none() {
                    return Err(err(s, format!("no fix mesh/surface with ID '{m}'")));
                }
            }
        }
        if let DumpStyle::CustomVtk(cols) | DumpStyle::Custom(cols) = &d.style {
            if let Some(c) = cols.iter().find(|c| matches!(c, DumpColumn::Heat(_))) {
                if self.st.heat().is_none() {
                    return Err(err(
                        s,
                        format!(
                            "dump column {}: no fix heat/gran defines it (LIGGGHTS: Could not find dump custom/vtk fix ID)",
                            c.name()
                        ),
                    ));
                }
            }
        }
        if !d.file.contains('*') {
            self.note(
                "dump-single-file",
                "a dump file name without '*' is rewritten at every snapshot (as LIGGGHTS does for VTK dumps)",
            );
        }
        self.st.dumps.push(DumpEntry {
            dump: d.clone(),
            mask,
            last: None,
        });
        Ok(())
    }

    pub(super) fn print(&mut self, s: &Statement, p: &Print) -> Result<(), DeckError> {
        if p.to.screen {
            if p.newline {
                self.say(&p.text);
            } else {
                let _ = write!(self.screen, "{}", p.text);
                if let Some(log) = self.log.as_mut() {
                    let _ = write!(log, "{}", p.text);
                }
            }
        }
        if let Some(path) = &p.to.file {
            let text = if p.newline {
                format!("{}\n", p.text)
            } else {
                p.text.clone()
            };
            let r = if p.to.append {
                std::fs::OpenOptions::new()
                    .create(true)
                    .append(true)
                    .open(path)
                    .and_then(|mut f| f.write_all(text.as_bytes()))
            } else {
                output::write_atomically(path, &text)
            };
            r.map_err(|e| err(s, format!("cannot write {}: {e}", path.display())))?;
            if !self.st.outputs.contains(path) {
                self.st.outputs.push(path.clone());
            }
        }
        Ok(())
    }

    /// Open the `--compaction-csv` table on the plates of the deck's mesh walls.
    pub(super) fn open_compaction(&mut self) -> Result<(), String> {
        let Some(path) = self.st.opts.compaction_csv.clone() else {
            return Ok(());
        };
        let mut handles = Vec::new();
        for f in &self.st.fixes {
            if let FixKind::MeshWall { meshes, .. } = &f.kind {
                handles.extend(meshes.iter().filter_map(|m| self.st.mesh(m)?.handle));
            }
        }
        let sim = self.st.sim.as_mut().expect("built");
        self.compaction = Some(CompactionLog::create(&path, sim, &handles)?);
        Ok(())
    }

    /// A row of the compaction table at a thermo output.
    pub(super) fn record_compaction(&mut self, s: &Statement) -> Result<(), DeckError> {
        if let (Some(log), Some(sim)) = (&mut self.compaction, &self.st.sim) {
            log.record(sim)
                .map_err(|m| err(s, format!("--compaction-csv: {m}")))?;
        }
        Ok(())
    }

    pub(super) fn close_compaction(&mut self) -> Result<(), DeckError> {
        if let Some(log) = self.compaction.take() {
            let path = log.close().map_err(|m| DeckError {
                file: String::new(),
                line: 0,
                command: "--compaction-csv".into(),
                message: m,
            })?;
            self.st.outputs.push(path);
        }
        Ok(())
    }

    pub(super) fn thermo_header(&mut self) {
        let mut line = String::new();
        for c in &self.st.thermo.columns {
            let (name, int) = thermo_name(c);
            if int {
                line.push_str(&format!("{name:>8} "));
            } else {
                line.push_str(&format!("{name:>14} "));
            }
        }
        self.say(&line);
    }

    /// The law's warning on the multi-contact gain, once, when a force evaluation drew it.
    pub(super) fn gain_warning(&mut self) {
        if let Some(m) = self.st.sim.as_mut().and_then(|x| x.take_gain_warning()) {
            self.say(&format!("WARNING: {m}"));
        }
    }

    /// After a thermo line, when some law has a multi-contact term: the feedback gain of the
    /// last force pass (docs/model.md §11.4 D1; the engine stops at g ≥ GAIN_LIMIT).
    pub(super) fn gain_line(&mut self) {
        let Some(sim) = self.st.sim.as_ref() else {
            return;
        };
        if !sim
            .laws()
            .pair_laws()
            .chain(sim.laws().wall_laws())
            .any(|l| l.coefficients.multicontact_prefactor > 0.0)
        {
            return;
        }
        let g = sim.gain_stats();
        let line = crate::law::gain::gain_report(g.max, g.max_id, g.mean);
        self.say(&format!("  {line}"));
    }

    pub(super) fn thermo_line(&mut self, s: &Statement) -> Result<(), DeckError> {
        let mut line = String::new();
        let natoms = self.st.parts().len().max(1) as f64;
        for (k, c) in self.st.thermo.columns.iter().enumerate() {
            let (_, int) = thermo_name(c);
            let v = match c {
                ThermoColumn::Keyword(kw) => self.st.thermo(kw),
                ThermoColumn::Ref(r) => self.st.output_value(&self.interp, r),
            }
            .map_err(|m| err(s, format!("thermo column {}: {m}", thermo_name(c).0)))?;
            let extensive = matches!(c, ThermoColumn::Keyword(kw) if kw == "ke" || kw == "erotate")
                || matches!(c, ThermoColumn::Ref(OutputRef::Compute(..)));
            let v = if self.st.thermo.norm && extensive {
                v / natoms
            } else {
                v
            };
            let fmt = self
                .st
                .thermo
                .formats
                .iter()
                .rev()
                .find(|(t, _)| *t == ThermoFormatTarget::Column(k + 1))
                .or_else(|| {
                    self.st.thermo.formats.iter().rev().find(|(t, _)| {
                        *t == if int {
                            ThermoFormatTarget::Int
                        } else {
                            ThermoFormatTarget::Float
                        }
                    })
                })
                .map(|(_, f)| f.clone());
            let text = match fmt {
                Some(f) => c_format(
                    &f,
                    if int {
                        CValue::Int(v as i64)
                    } else {
                        CValue::Float(v)
                    },
                )
                .map_err(|m| err(s, m))?,
                None if int => format!("{:>8}", v as i64),
                None => format_g_width(v, 14, 8),
            };
            line.push_str(&text);
            line.push(' ');
        }
        self.say(&line);
        Ok(())
    }
}

/// The LIGGGHTS column header and whether the column is an integer.
pub(super) fn thermo_name(c: &ThermoColumn) -> (String, bool) {
    match c {
        ThermoColumn::Keyword(k) => {
            let (name, int) = match k.as_str() {
                "step" => ("Step", true),
                "elapsed" => ("Elapsed", true),
                "elaplong" => ("Elaplong", true),
                "atoms" => ("Atoms", true),
                "part" => ("Part", true),
                "dt" => ("Dt", false),
                "time" => ("Time", false),
                "cpu" => ("CPU", false),
                "tpcpu" => ("T/CPU", false),
                "spcpu" => ("S/CPU", false),
                "cpuremain" => ("CPULeft", false),
                "ke" => ("KinEng", false),
                "temp" => ("Temp", false),
                "erotate" => ("RotKEng", false),
                "vol" => ("Volume", false),
                "lx" => ("Lx", false),
                "ly" => ("Ly", false),
                "lz" => ("Lz", false),
                "xlo" => ("Xlo", false),
                "xhi" => ("Xhi", false),
                "ylo" => ("Ylo", false),
                "yhi" => ("Yhi", false),
                "zlo" => ("Zlo", false),
                "zhi" => ("Zhi", false),
                "fmax" => ("Fmax", false),
                "fnorm" => ("Fnorm", false),
                other => (other, false),
            };
            (name.to_string(), int)
        }
        ThermoColumn::Ref(r) => {
            let t = r.text();
            (t[2..].to_string(), false)
        }
    }
}

/// LAMMPS FixAveTime::nextvalid.
pub(super) fn next_valid(a: &AveTime, step: u64) -> u64 {
    let mut nvalid = (step / a.nfreq) * a.nfreq + a.nfreq;
    while nvalid < a.start {
        nvalid += a.nfreq;
    }
    if nvalid - a.nfreq == step && a.nrepeat == 1 {
        nvalid = step;
    } else {
        nvalid -= (a.nrepeat - 1) * a.nevery;
    }
    if nvalid < step {
        nvalid += a.nfreq;
    }
    nvalid
}

impl AveTimeState {
    /// Take the values of step `step` (== nvalid); returns the file row when an average is
    /// complete.
    pub(super) fn sample(&mut self, step: u64, values: &[f64]) -> Option<String> {
        if self.irepeat == 0 {
            self.accum.iter_mut().for_each(|x| *x = 0.0);
        }
        for (a, v) in self.accum.iter_mut().zip(values) {
            *a += v;
        }
        self.irepeat += 1;
        let s = &self.spec;
        if self.irepeat < s.nrepeat {
            self.nvalid += s.nevery;
            return None;
        }
        self.irepeat = 0;
        self.nvalid = step + s.nfreq - (s.nrepeat - 1) * s.nevery;
        let avg: Vec<f64> = self.accum.iter().map(|x| x / s.nrepeat as f64).collect();
        let out = match s.averaging {
            Averaging::One => avg,
            Averaging::Running => {
                for (r, a) in self.running.iter_mut().zip(&avg) {
                    *r += a;
                }
                self.norm += 1;
                self.running.iter().map(|r| r / self.norm as f64).collect()
            }
            Averaging::Window(m) => {
                self.window.push_back(avg);
                if self.window.len() > m {
                    self.window.pop_front();
                }
                let n = self.window.len() as f64;
                (0..self.accum.len())
                    .map(|k| self.window.iter().map(|w| w[k]).sum::<f64>() / n)
                    .collect()
            }
        };
        let mut row = step.to_string();
        for v in &out {
            row.push(' ');
            row.push_str(&format_g(*v, 6));
        }
        row.push('\n');
        self.output = Some(out);
        Some(row)
    }
}

impl Executor<'_> {
    /// A compute (a new one replaces one of the same ID).
    pub(super) fn compute(&mut self, s: &Statement, c: &Compute) -> Result<(), DeckError> {
        self.st.group_mask(&c.group).map_err(|m| err(s, m))?;
        self.st.computes.retain(|x| x.id != c.id);
        self.st.computes.push(c.clone());
        Ok(())
    }

    /// `compute_modify ID extra/dof N`.
    pub(super) fn compute_modify(
        &mut self,
        s: &Statement,
        id: &str,
        extra_dof: &Option<f64>,
    ) -> Result<(), DeckError> {
        // thermo_temp is the temperature compute LIGGGHTS creates for thermo output
        // (the `temp` keyword); mcdem counts the atoms at every output, as with
        // `dynamic yes`.
        if id == THERMO_TEMP {
            if let Some(x) = extra_dof {
                self.st.temp_extra_dof = *x;
            }
        } else if !self.st.computes.iter().any(|c| c.id == id) {
            return Err(err(
                s,
                format!("no compute with ID '{id}' (nor the built-in {THERMO_TEMP})"),
            ));
        }
        Ok(())
    }

    /// `thermo_style custom ...`: new columns, the formats reset, the interval kept.
    pub(super) fn thermo_style(&mut self, cols: &[ThermoColumn]) {
        self.st.thermo = ThermoSettings {
            columns: cols.to_vec(),
            every: self.st.thermo.every,
            ..ThermoSettings::default()
        };
    }

    /// `thermo_modify norm/lost/format`: each format checked on a probe value.
    pub(super) fn thermo_modify(
        &mut self,
        s: &Statement,
        t: &ThermoModify,
    ) -> Result<(), DeckError> {
        if let Some(n) = t.norm {
            self.st.thermo.norm = n;
        }
        if t.lost.as_deref() == Some("ignore") {
            self.note(
                "lost",
                "thermo_modify lost ignore: the engine stops with an error when a particle leaves a fixed boundary",
            );
        }
        for (target, f) in &t.formats {
            let n = self.st.thermo.columns.len();
            if let ThermoFormatTarget::Column(k) = target {
                if *k > n {
                    return Err(err(
                        s,
                        format!("format {k}: the thermo output has {n} columns (allowed 1..={n})"),
                    ));
                }
            }
            let probe = match target {
                ThermoFormatTarget::Int => CValue::Int(1),
                _ => CValue::Float(1.0),
            };
            c_format(f, probe).map_err(|m| err(s, m))?;
            self.st.thermo.formats.retain(|(t2, _)| t2 != target);
            self.st.thermo.formats.push((*target, f.clone()));
        }
        Ok(())
    }

    /// `undump ID`.
    pub(super) fn undump(&mut self, s: &Statement, id: &str) -> Result<(), DeckError> {
        let n = self.st.dumps.len();
        self.st.dumps.retain(|d| d.dump.id != id);
        if self.st.dumps.len() == n {
            return Err(err(s, format!("no dump with ID '{id}'")));
        }
        Ok(())
    }
}
