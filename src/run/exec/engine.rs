//! From the scene to the engine: the law table from the pair style, the wall fixes and the
//! properties; the engine built at the first `run`; the time-step check; law errors located at
//! the deck line that set the property.

use crate::deck::command::*;
use crate::deck::DeckError;
use crate::engine::order::spatial_order;
use crate::engine::{Domain, LawTable, NeighborSettings, ParticleSpec, Simulation, SortSettings};
use crate::law::PairKind;

use crate::run::laws;

use super::state::*;
use super::{err, Executor};

impl State {
    /// The wall types and the model chain of a wall fix (plane or mesh), None for other fixes.
    fn wall_types<'a>(&self, kind: &'a FixKind) -> Option<(Vec<usize>, &'a GranularModel)> {
        match kind {
            FixKind::Plane { wall, model, .. } => Some((vec![wall.wall_type as usize], model)),
            FixKind::MeshWall { meshes, model, .. } => Some((
                meshes
                    .iter()
                    .filter_map(|m| self.mesh(m).map(|e| e.surface.atom_type))
                    .collect(),
                model,
            )),
            _ => None,
        }
    }

    /// (wall type, model) of every wall fix, checked for conflicts.
    pub(super) fn wall_models(&self) -> Result<Vec<(usize, GranularModel)>, String> {
        let mut out: Vec<(usize, GranularModel)> = Vec::new();
        for f in &self.fixes {
            let Some((types, model)) = self.wall_types(&f.kind) else {
                continue;
            };
            for t in types {
                match out.iter().find(|(w, _)| *w == t) {
                    Some((_, m)) if !laws::same_law(m, model) => {
                        return Err(format!(
                            "fix {} '{}' ({}): walls of type {t} already use another model chain; the engine has one law per particle type and wall type (give this wall another type)",
                            f.style, f.id, f.origin
                        ))
                    }
                    Some(_) => {}
                    None => out.push((t, model.clone())),
                }
            }
        }
        Ok(out)
    }

    /// The law table of the current deck state; wall types without a wall yet get laws from
    /// the pair style's chain where those are valid.
    pub(super) fn law_table(&self) -> Result<LawTable, String> {
        let b = self
            .box_spec
            .ok_or("no simulation box: use create_box or read_data first")?;
        let pair = self
            .pair
            .as_ref()
            .ok_or("no pair_style: add 'pair_style gran model ...' and 'pair_coeff * *'")?;
        if !self.pair_coeff {
            return Err(
                "no 'pair_coeff * *' after pair_style (LIGGGHTS: All pair coeffs are not set)"
                    .into(),
            );
        }
        let walls = self.wall_models()?;
        let mut table = laws::law_table(&self.props, b.ntypes, pair, &walls, self.soft, self.hard)?;
        for w in 1..=b.ntypes {
            if walls.iter().any(|(t, _)| *t == w) {
                continue;
            }
            for a in 1..=b.ntypes {
                if let Ok(law) = laws::pair_law(
                    &self.props,
                    pair,
                    a,
                    w,
                    b.ntypes,
                    self.soft,
                    self.hard,
                    PairKind::Wall,
                ) {
                    let _ = table.set_wall(a as u32, w as u32, law);
                }
            }
        }
        Ok(table)
    }

    pub(super) fn check_laws_unchanged(&self) -> Result<(), String> {
        let table = self.law_table()?;
        let sim = self.sim.as_ref().expect("engine exists");
        if !same_laws(&table, sim.laws()) {
            return Err("the contact laws changed since the first run (fix property/global, pair_style or fix wall/gran settings): the engine keeps the laws it was built with and cannot swap them in a running simulation yet".into());
        }
        Ok(())
    }

    /// A wall added after the first run must use laws the engine already has.
    pub(super) fn check_new_wall_laws(&self, entry: &FixEntry) -> Result<(), String> {
        let Some((types, model)) = self.wall_types(&entry.kind) else {
            return Ok(());
        };
        let b = self.box_spec.expect("engine exists");
        let sim = self.sim.as_ref().expect("engine exists");
        for w in types {
            for a in 1..=b.ntypes {
                let law = laws::pair_law(
                    &self.props,
                    model,
                    a,
                    w,
                    b.ntypes,
                    self.soft,
                    self.hard,
                    PairKind::Wall,
                )?;
                if sim.laws().wall(a as u32, w as u32) != Some(&law) {
                    return Err(format!(
                        "this wall's law for particle type {a} against wall type {w} differs from the one the engine was built with at the first run (from the pair style's model chain or an earlier wall): the engine cannot add laws to a running simulation yet; define the wall before the first run"
                    ));
                }
            }
        }
        Ok(())
    }

    /// Create the engine from the deck state (at the first run).
    pub(super) fn build(&mut self) -> Result<(), String> {
        let table = self.law_table()?;
        let b = self.box_spec.expect("checked by law_table");
        let periodic = [0, 1, 2].map(|k| self.boundary[k][0] == BoundaryKind::Periodic);
        let domain = Domain::new(b.lo, b.hi, periodic).map_err(|e| e.to_string())?;
        let mut sim = Simulation::new(domain, table, self.dt, NeighborSettings { skin: self.skin })
            .map_err(|e| e.to_string())?;
        sim.set_clock(self.clock0.0, self.clock0.1);
        sim.set_threads(self.opts.threads)
            .map_err(|e| e.to_string())?;
        sim.set_lanes(self.opts.lanes);
        sim.set_seam_rule(self.opts.mesh_seams);
        if self.pair.as_ref().is_some_and(|m| m.cohesion_sjkr) {
            let table = self.props.cohesion_table(b.ntypes)?;
            sim.set_cohesion(Some(table)).map_err(|e| e.to_string())?;
        }
        // and again every `sort.every` steps, at a neighbour rebuild (the engine re-sorts; the
        // per-particle arrays kept here follow it: `follow_reorder`)
        sim.set_sort(engine_sort(&self.sort));
        let p = std::mem::take(&mut self.particles);
        // Particles close in space close in memory (as LIGGGHTS' default `atom_modify sort 1000
        // 0.0`, at the first run): faster pair loops; the same results to round-off.
        let order: Vec<usize> = if self.sort.every > 0 {
            let bin = if self.sort.binsize > 0.0 {
                self.sort.binsize
            } else {
                0.5 * (2.0 * p.max_radius() + self.skin)
            };
            spatial_order(&p.position, &b.lo, &b.hi, bin)
        } else {
            (0..p.len()).collect()
        };
        self.density = order.iter().map(|&i| self.density[i]).collect();
        for i in order {
            let k = sim
                .add_particle(&ParticleSpec {
                    id: p.id[i],
                    atom_type: p.atom_type[i],
                    group: p.group[i],
                    radius: p.radius[i],
                    mass: p.mass[i],
                    position: p.position[i],
                    velocity: p.velocity[i],
                    omega: p.omega[i],
                })
                .map_err(|e| e.to_string())?;
            sim.particles.image[k] = p.image[i];
        }
        self.sim = Some(sim);
        // Walls first (they are not integration fixes), then the fixes in creation order.
        for pass in 0..2 {
            for k in 0..self.fixes.len() {
                let wall = matches!(
                    self.fixes[k].kind,
                    FixKind::Plane { .. } | FixKind::MeshWall { .. }
                );
                if wall == (pass == 0) {
                    self.activate(k).map_err(|m| {
                        let f = &self.fixes[k];
                        format!("fix {} '{}' ({}): {m}", f.style, f.id, f.origin)
                    })?;
                }
            }
        }
        Ok(())
    }

    /// A law-building error at the `fix property/global` line that set the property it names
    /// (the values are checked at the first run, as LIGGGHTS does; the line to correct is the
    /// one that gave them), else at the `run` line.
    pub(super) fn property_error(&self, s: &Statement, message: String) -> DeckError {
        let word = |c: Option<char>| c.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_');
        let names = |name: &str| {
            message.match_indices(name).any(|(k, _)| {
                !word(message[..k].chars().next_back())
                    && !word(message[k + name.len()..].chars().next())
            })
        };
        let culprit = self.fixes.iter().rev().find(|f| match &f.kind {
            FixKind::Property(name) => names(name),
            _ => false,
        });
        match culprit {
            Some(f) => DeckError {
                file: f.origin.file.to_string(),
                line: f.origin.line,
                command: format!("fix {}", f.style),
                message: format!("{message} (checked at the run, {}:{})", s.file, s.line),
            },
            None => err(s, message),
        }
    }

    /// Refuse a time step that explicit integration cannot run (docs/model.md §12): above the
    /// Rayleigh time step of the smallest particle, or at least 2/ω_max of the current contacts.
    /// The error names the `timestep` line (else the `run` line).
    pub(super) fn check_timestep(&self, s: &Statement) -> Result<(), DeckError> {
        let sim = self.sim.as_ref().expect("built before the check");
        let r = sim.timestep_report();
        let problem = match (r.rayleigh, r.contact) {
            (Some(t), _) if r.dt > t => {
                crate::law::timestep::rayleigh_refusal(r.dt, t).expect("dt > Rayleigh")
            }
            (_, Some(t)) if r.dt >= t => format!(
                "the time step {:.3e} s is not below 2/omega_max = {t:.3e} s of the current contacts (C = {:.2}): the integration is unstable; lower the time step to C = 0.1-0.2 (docs/model.md §12)",
                r.dt,
                r.dt / t
            ),
            _ => return Ok(()),
        };
        let message = format!("{problem} (checked at the run, {}:{})", s.file, s.line);
        Err(match &self.dt_origin {
            Some(o) => DeckError {
                file: o.file.to_string(),
                line: o.line,
                command: "timestep".into(),
                message,
            },
            None => err(s, problem),
        })
    }

    pub(super) fn mesh_index(&self, id: &str) -> Option<usize> {
        self.fixes
            .iter()
            .position(|f| f.id == id && matches!(f.kind, FixKind::Mesh(_)))
    }
}

/// The engine's re-sorting settings for `atom_modify sort N binsize`.
pub(super) fn engine_sort(sort: &AtomSort) -> SortSettings {
    SortSettings {
        every: sort.every,
        bin: sort.binsize,
    }
}

impl State {
    /// Apply the engine's re-sorts since the last call to the per-particle arrays kept here.
    pub(super) fn follow_reorder(&mut self) {
        if let Some(order) = self.sim.as_mut().and_then(|s| s.take_reorder()) {
            self.density = order.iter().map(|&i| self.density[i]).collect();
        }
    }
}

/// Whether two law tables hold the same laws.
pub(super) fn same_laws(a: &LawTable, b: &LawTable) -> bool {
    if a.ntypes() != b.ntypes() {
        return false;
    }
    let n = a.ntypes() as u32;
    (1..=n).all(|i| (1..=n).all(|j| a.pair(i, j) == b.pair(i, j) && a.wall(i, j) == b.wall(i, j)))
}

impl Executor<'_> {
    /// The pair style, checked now (its options, its evaluation); fixed once the engine exists.
    pub(super) fn pair_style(&mut self, s: &Statement, m: &GranularModel) -> Result<(), DeckError> {
        laws::options(m).map_err(|e| err(s, e))?;
        laws::evaluation(m).map_err(|e| err(s, e))?;
        if m.settings.iter().any(|(k, _)| k == "one_sided") {
            return Err(err(
                s,
                "one_sided is a setting of mesh walls (fix wall/gran ... mesh), not of the pair style",
            ));
        }
        if self.st.sim.is_some() && self.st.pair.as_ref() != Some(m) {
            return Err(err(s, "the engine cannot change the pair style after the first run (it keeps the contact laws of the first run)"));
        }
        self.st.pair = Some(m.clone());
        Ok(())
    }

    /// `pair_coeff * *` after the pair style.
    pub(super) fn pair_coeff(&mut self, s: &Statement) -> Result<(), DeckError> {
        if self.st.pair.is_none() {
            return Err(err(s, "pair_coeff before pair_style"));
        }
        self.st.pair_coeff = true;
        Ok(())
    }

    /// The time step, and where it was set; the engine takes it at once if it exists.
    pub(super) fn timestep(&mut self, s: &Statement, dt: &f64) -> Result<(), DeckError> {
        self.st.dt = *dt;
        self.st.dt_origin = Some(Origin::of(s));
        if let Some(sim) = &mut self.st.sim {
            sim.set_timestep(*dt).map_err(|e| err(s, e.to_string()))?;
        }
        Ok(())
    }
}
