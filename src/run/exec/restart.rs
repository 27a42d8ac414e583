//! `write_restart`, `read_restart` (mcdem's own text restart files, src/deck/restart.rs and
//! docs/deck-restart.md) and `reset_timestep`.
//!
//! A restart file keeps what `write_data` keeps (box, atom types, atoms with image flags,
//! velocities, spins) and the step, the simulated time, the time step, the boundary, the groups
//! with each atom's membership and the state of the `insert/stream` fixes (counts, schedule,
//! random generator, the particles on their way to the face). It does not keep the contact
//! history (tangential springs start at zero after `read_restart`), per-atom properties
//! (`heat/gran` temperatures, `property/atom`), moved mesh positions, or other fixes' state;
//! as in LIGGGHTS, fixes, pair style, computes and dumps are defined again after it.

use std::io::Write as _;
use std::path::PathBuf;

use crate::deck::command::Statement;
use crate::deck::restart::{parse_restart, write_restart_text, RestartFile};
use crate::deck::DeckError;
use crate::output::AtomicFile;

use super::insert::Fill;
use super::state::*;
use super::{err, Executor};

impl Executor<'_> {
    /// `write_restart FILE` (`*` in FILE becomes the current step).
    pub(super) fn write_restart(&mut self, s: &Statement, file: &str) -> Result<(), DeckError> {
        let step = self.st.step();
        let path = PathBuf::from(file.replacen('*', &step.to_string(), 1));
        let data = self.data_file().map_err(|m| err(s, m))?;
        let p = self.st.parts();
        let by_id: std::collections::HashMap<u64, u32> =
            p.id.iter().zip(&p.group).map(|(&i, &g)| (i, g)).collect();
        let masks = data.atoms.iter().map(|a| by_id[&a.id]).collect();
        let mut groups: Vec<(String, u32)> = self
            .st
            .groups
            .iter()
            .map(|(n, &b)| (n.clone(), b))
            .collect();
        groups.sort_by_key(|g| g.1);
        let streams = self
            .st
            .fixes
            .iter()
            .filter_map(|f| match &f.kind {
                FixKind::Fill(x) => match &**x {
                    Fill::Stream(st) => Some(st.save(&f.id)),
                    _ => None,
                },
                _ => None,
            })
            .collect();
        let (time, dt) = match &self.st.sim {
            Some(sim) => (sim.time(), sim.timestep()),
            None => (self.st.clock0.1, self.st.dt_setting()),
        };
        let r = RestartFile {
            step,
            time,
            dt,
            boundary: self.st.boundary,
            groups,
            masks,
            streams,
            data,
        };
        let io = |e: std::io::Error| err(s, format!("cannot write {}: {e}", path.display()));
        let mut f = AtomicFile::create(&path).map_err(|e| err(s, e.to_string()))?;
        f.write_all(write_restart_text(&r).as_bytes()).map_err(io)?;
        f.commit().map_err(io)?;
        if !self.st.outputs.contains(&path) {
            self.st.outputs.push(path.clone());
        }
        if self
            .st
            .fixes
            .iter()
            .any(|f| matches!(f.kind, FixKind::Heat(_) | FixKind::PropertyAtom { .. }))
        {
            self.note("restart-peratom", "write_restart: per-atom properties (heat/gran temperatures, property/atom values) are not kept in mcdem restart files");
        }
        self.say(&format!(
            "  {} atoms and the state at step {step} written to {} (mcdem restart file; no contact history)",
            r.data.atoms.len(),
            path.display()
        ));
        Ok(())
    }

    /// `read_restart FILE`: a file of `write_restart`, in place of `create_box`.
    pub(super) fn read_restart(&mut self, s: &Statement, file: &str) -> Result<(), DeckError> {
        if self.st.box_spec.is_some() {
            return Err(err(
                s,
                "read_restart: the simulation box already exists (LIGGGHTS: Cannot read_restart after simulation box is defined)",
            ));
        }
        let bytes = std::fs::read(file)
            .map_err(|e| err(s, format!("cannot read the restart file {file}: {e}")))?;
        let r = parse_restart(&bytes).map_err(|m| err(s, format!("restart file {file}: {m}")))?;
        self.st.boundary = r.boundary;
        self.read_data(s, &r.data)?;
        let p = self.st.parts_mut();
        p.group.copy_from_slice(&r.masks);
        self.st.groups = r.groups.iter().cloned().collect();
        self.st
            .groups
            .entry("all".into())
            .or_insert(crate::engine::GROUP_ALL);
        self.st.dt = r.dt;
        self.st.clock0 = (r.step, r.time);
        self.st.restart_streams = r.streams;
        self.say(&format!(
            "  restart file {file}: step {}, time {}, time step {} s",
            r.step, r.time, r.dt
        ));
        Ok(())
    }

    /// A new `insert/stream` fix `k` takes the state a restart file kept for its ID.
    pub(super) fn restore_stream(&mut self, k: usize) -> Result<(), String> {
        let id = self.st.fixes[k].id.clone();
        let Some(i) = self.st.restart_streams.iter().position(|r| r.id == id) else {
            return Ok(());
        };
        let saved = self.st.restart_streams.remove(i);
        if let FixKind::Fill(f) = &mut self.st.fixes[k].kind {
            if let Fill::Stream(st) = &mut **f {
                st.restore(&saved)?;
                let line = format!(
                    "  fix insert/stream {id}: state of the restart file restored ({} inserted so far, {} on their way to the face)",
                    saved.inserted,
                    saved.waiting.len()
                );
                self.say(&line);
            }
        }
        Ok(())
    }

    /// `reset_timestep N`: the step counter becomes N; the simulated time moves with it as in
    /// LIGGGHTS 3.8 (t + (N − step)·dt, at least 0); the insertion schedules and the waiting
    /// particles of `insert/stream` (and `insert/pack`'s schedule) shift by N − step;
    /// `fix ave/time` samples from the first valid step from N on. Refused with `move` and `move/mesh`
    /// fixes (LIGGGHTS: time-dependent fixes).
    pub(super) fn reset_timestep(&mut self, s: &Statement, n: u64) -> Result<(), DeckError> {
        if let Some(f) = self.st.fixes.iter().find(|f| {
            matches!(
                f.kind,
                FixKind::MoveLinear { .. } | FixKind::MoveRotate { .. }
            ) || f.style == "move/mesh"
        }) {
            return Err(err(
                s,
                format!(
                    "reset_timestep with fix {} '{}' defined (LIGGGHTS: Cannot reset timestep with a time-dependent fix defined)",
                    f.style, f.id
                ),
            ));
        }
        let old = self.st.step();
        let delta = n as i64 - old as i64;
        let (time, dt) = match &self.st.sim {
            Some(sim) => (sim.time(), sim.timestep()),
            None => (self.st.clock0.1, self.st.dt_setting()),
        };
        let time = (time + delta as f64 * dt).max(0.0);
        match &mut self.st.sim {
            Some(sim) => sim.set_clock(n, time),
            None => self.st.clock0 = (n, time),
        }
        for f in &mut self.st.fixes {
            if let FixKind::AveTime(a) = &mut f.kind {
                // its next sample: the first valid step from N on (a window in progress is
                // kept)
                a.nvalid = super::output_cmds::next_valid(&a.spec, n);
            }
            if let FixKind::Fill(x) = &mut f.kind {
                match &mut **x {
                    Fill::Stream(st) => st.shift_steps(delta),
                    Fill::Pack(p) => p.shift_steps(delta),
                    _ => {}
                }
            }
        }
        for r in &mut self.st.restart_streams {
            r.first += delta;
            for w in &mut r.waiting {
                w.inserted += delta;
                w.release += delta;
            }
        }
        Ok(())
    }
}
