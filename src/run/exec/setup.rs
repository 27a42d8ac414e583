//! Set-up commands in the executor: the box (`create_box`, `read_data`), the atoms
//! (`create_atoms`, on a lattice or one at a time), `set` and `group`: the scene the first `run`
//! hands to the engine.

use nalgebra::Vector3;

use crate::deck::command::*;
use crate::deck::DeckError;
use crate::engine::{ParticleSpec, GROUP_ALL};

use super::state::*;
use super::{err, Executor};

fn axis_name(k: usize) -> &'static str {
    ["x", "y", "z"][k]
}

/// Default diameter and density of `create_atoms` for spheres (LAMMPS), m and kg/m³.
pub(super) const DEFAULT_DIAMETER: f64 = 1.0;

pub(super) const DEFAULT_DENSITY: f64 = 1.0;

/// Group bits available (LAMMPS allows 32 groups, `all` included).
pub(super) const MAX_GROUPS: usize = 32;

/// Most lattice cells `create_atoms box|region` walks through (each holds 1, 2 or 4 sites).
pub(super) const MAX_LATTICE_CELLS: f64 = 1e7;

impl Executor<'_> {
    pub(super) fn create_box(
        &mut self,
        s: &Statement,
        ntypes: usize,
        region: &str,
    ) -> Result<(), DeckError> {
        if self.st.box_spec.is_some() {
            return Err(err(s, "the simulation box already exists"));
        }
        let r = self
            .st
            .regions
            .get(region)
            .ok_or_else(|| err(s, format!("no region with ID '{region}'")))?;
        if r.outside || r.lo.iter().chain(&r.hi).any(|v| !v.is_finite()) {
            return Err(err(
                s,
                format!("region '{region}' must be a finite block (side in) to define the box"),
            ));
        }
        self.st.box_spec = Some(BoxSpec {
            lo: Vector3::from(r.lo),
            hi: Vector3::from(r.hi),
            ntypes,
        });
        Ok(())
    }

    pub(super) fn read_data(
        &mut self,
        s: &Statement,
        data: &crate::deck::data::DataFile,
    ) -> Result<(), DeckError> {
        if self.st.box_spec.is_some() {
            return Err(err(s, "read_data: the simulation box already exists"));
        }
        self.st.box_spec = Some(BoxSpec {
            lo: Vector3::from(data.box_lo),
            hi: Vector3::from(data.box_hi),
            ntypes: data.atom_types,
        });
        for a in &data.atoms {
            let radius = 0.5 * a.diameter;
            let spec = ParticleSpec {
                id: a.id,
                atom_type: a.atom_type as u32,
                group: GROUP_ALL,
                radius,
                mass: crate::engine::sphere_mass(radius, a.density),
                position: Vector3::from(a.position),
                velocity: Vector3::from(a.velocity),
                omega: Vector3::from(a.omega),
            };
            self.st
                .add_particle(&spec, a.density)
                .map_err(|m| err(s, m))?;
            if let Some(image) = self.st.parts_mut().image.last_mut() {
                *image = a.image;
            }
        }
        let n = data.atoms.len();
        self.say(&format!("  {n} atoms read from the data file"));
        Ok(())
    }

    pub(super) fn create_atoms(
        &mut self,
        s: &Statement,
        atom_type: usize,
        position: [f64; 3],
    ) -> Result<(), DeckError> {
        let b = self.st.box_spec.ok_or_else(|| {
            err(
                s,
                "create_atoms needs the simulation box (create_box or read_data first)",
            )
        })?;
        if atom_type > b.ntypes {
            return Err(err(
                s,
                format!(
                    "atom type {atom_type} is outside 1..{} (create_box)",
                    b.ntypes
                ),
            ));
        }
        let mut x = Vector3::from(position);
        for k in 0..3 {
            let periodic = self.st.boundary[k][0] == BoundaryKind::Periodic;
            if periodic {
                let l = b.hi[k] - b.lo[k];
                x[k] = b.lo[k] + (x[k] - b.lo[k]).rem_euclid(l);
            } else if !(x[k] >= b.lo[k] && x[k] <= b.hi[k]) {
                return Err(err(
                    s,
                    format!(
                        "the position {} = {} is outside the box [{}, {}]",
                        axis_name(k),
                        x[k],
                        b.lo[k],
                        b.hi[k]
                    ),
                ));
            }
        }
        let id = self.st.next_id();
        let radius = 0.5 * DEFAULT_DIAMETER;
        let spec = ParticleSpec::new(
            id,
            atom_type as u32,
            radius,
            crate::engine::sphere_mass(radius, DEFAULT_DENSITY),
            x,
        );
        self.st
            .add_particle(&spec, DEFAULT_DENSITY)
            .map_err(|m| err(s, m))?;
        Ok(())
    }

    /// `create_atoms TYPE box|region ID`: an atom on every lattice point in the box (lo ≤ x < hi
    /// in each direction, as LIGGGHTS creates them) and, with a region, inside it; numbered in
    /// LIGGGHTS' order (z cells outermost, then y, then x, then the basis atoms of a cell).
    pub(super) fn create_atoms_on_lattice(
        &mut self,
        s: &Statement,
        atom_type: usize,
        region: Option<&str>,
    ) -> Result<(), DeckError> {
        let (style, a) = match self.st.lattice {
            Some((style, a)) if style != LatticeStyle::None => (style, a),
            _ => {
                return Err(err(
                    s,
                    "create_atoms box|region needs a lattice: define one first with 'lattice sc|bcc|fcc SCALE'",
                ))
            }
        };
        let b = self.st.box_spec.ok_or_else(|| {
            err(
                s,
                "create_atoms needs the simulation box (create_box or read_data first)",
            )
        })?;
        let region = match region {
            Some(id) => Some(
                self.st
                    .regions
                    .get(id)
                    .cloned()
                    .ok_or_else(|| err(s, format!("no region with ID '{id}'")))?,
            ),
            None => None,
        };
        let cells = |k: usize| {
            let lo = ((b.lo[k] / a).floor() as i64).saturating_sub(1);
            let hi = ((b.hi[k] / a).ceil() as i64).saturating_add(1);
            lo..=hi
        };
        let n_cells: f64 = (0..3)
            .map(|k| *cells(k).end() as f64 - *cells(k).start() as f64 + 1.0)
            .product();
        if n_cells > MAX_LATTICE_CELLS {
            return Err(err(
                s,
                format!(
                    "lattice constant {a:e} m gives {n_cells:.3e} lattice cells in the box (at most {MAX_LATTICE_CELLS:e}): use a larger lattice constant or a smaller box"
                ),
            ));
        }
        let mut points = Vec::new();
        for kz in cells(2) {
            for ky in cells(1) {
                for kx in cells(0) {
                    for basis in style.basis() {
                        let x = Vector3::new(
                            (kx as f64 + basis[0]) * a,
                            (ky as f64 + basis[1]) * a,
                            (kz as f64 + basis[2]) * a,
                        );
                        let in_box = (0..3).all(|k| x[k] >= b.lo[k] && x[k] < b.hi[k]);
                        if in_box && region.as_ref().map_or(true, |r| in_region(r, &x)) {
                            points.push(x);
                        }
                    }
                }
            }
        }
        if points.is_empty() {
            return Err(err(s, "create_atoms: no lattice point lies in the box"));
        }
        for x in points {
            self.create_atoms(s, atom_type, [x.x, x.y, x.z])?;
        }
        Ok(())
    }

    pub(super) fn set(&mut self, s: &Statement, set: &Set) -> Result<(), DeckError> {
        let selected = self.st.select(&set.target).map_err(|m| err(s, m))?;
        let ntypes = self.st.box_spec.map_or(0, |b| b.ntypes);
        if set.values.iter().any(|v| matches!(v, SetValue::Heat(..))) && self.st.heat().is_none() {
            return Err(err(
                s,
                "set property/atom: no fix heat/gran defines Temp and heatSource (LIGGGHTS: Fix property/atom not found)",
            ));
        }
        let st = &mut self.st;
        for v in &set.values {
            if let SetValue::Heat(field, x) = *v {
                let ids: Vec<u64> = selected.iter().map(|&i| st.parts().id[i]).collect();
                if let Some(h) = st.heat_mut() {
                    for id in ids {
                        h.set(field, id, x);
                    }
                }
                continue;
            }
            for &i in &selected {
                let density = st.density[i];
                let p = st.parts_mut();
                match *v {
                    SetValue::Type(t) => {
                        if t > ntypes {
                            return Err(err(s, format!("type {t} is outside 1..{ntypes}")));
                        }
                        p.atom_type[i] = t as u32;
                    }
                    SetValue::Diameter(d) => {
                        p.radius[i] = 0.5 * d;
                        p.mass[i] = crate::engine::sphere_mass(p.radius[i], density);
                    }
                    SetValue::Density(rho) => {
                        p.mass[i] = crate::engine::sphere_mass(p.radius[i], rho);
                        st.density[i] = rho;
                    }
                    SetValue::Mass(m) => {
                        p.mass[i] = m;
                        let r = p.radius[i];
                        st.density[i] = m / (4.0 / 3.0 * std::f64::consts::PI * r * r * r);
                    }
                    SetValue::Position(k, x) => p.position[i][k] = x,
                    SetValue::Velocity(k, x) => p.velocity[i][k] = x,
                    SetValue::Omega(k, x) => p.omega[i][k] = x,
                    SetValue::Heat(..) => {}
                }
            }
        }
        let line = format!("  {} settings made", selected.len() * set.values.len());
        self.say(&line);
        Ok(())
    }

    pub(super) fn group(&mut self, s: &Statement, g: &Group) -> Result<(), DeckError> {
        let st = &mut self.st;
        if let GroupStyle::Delete = g.style {
            if st.groups.remove(&g.id).is_none() {
                return Err(err(s, format!("no group '{}'", g.id)));
            }
            return Ok(());
        }
        let bit = match st.groups.get(&g.id) {
            Some(b) => *b,
            None => {
                let used: u32 = st.groups.values().fold(0, |a, b| a | b);
                let free = (0..MAX_GROUPS as u32)
                    .map(|k| 1u32 << k)
                    .find(|b| used & b == 0);
                let b = free.ok_or_else(|| {
                    err(
                        s,
                        format!(
                            "more than {MAX_GROUPS} groups (delete one with 'group ID delete')"
                        ),
                    )
                })?;
                // A deleted group's bit may still be set on particles: clear it.
                for m in st.parts_mut().group.iter_mut() {
                    *m &= !b;
                }
                st.groups.insert(g.id.clone(), b);
                b
            }
        };
        let n = st.parts().len();
        let member: Vec<bool> = match &g.style {
            GroupStyle::Ids(sel) => (0..n).map(|i| sel.contains(st.parts().id[i])).collect(),
            GroupStyle::Types(sel) => (0..n)
                .map(|i| sel.contains(st.parts().atom_type[i] as u64))
                .collect(),
            GroupStyle::Region(r) => {
                let region = st
                    .regions
                    .get(r)
                    .ok_or_else(|| err(s, format!("no region with ID '{r}'")))?;
                (0..n)
                    .map(|i| in_region(region, &st.parts().position[i]))
                    .collect()
            }
            GroupStyle::Union(gs) | GroupStyle::Subtract(gs) | GroupStyle::Intersect(gs) => {
                let masks: Vec<u32> = gs
                    .iter()
                    .map(|x| st.group_mask(x))
                    .collect::<Result<_, _>>()
                    .map_err(|m| err(s, m))?;
                let groups = &st.parts().group;
                (0..n)
                    .map(|i| {
                        let inside: Vec<bool> = masks.iter().map(|m| groups[i] & m != 0).collect();
                        match &g.style {
                            GroupStyle::Union(_) => inside.iter().any(|b| *b),
                            GroupStyle::Intersect(_) => inside.iter().all(|b| *b),
                            _ => inside[0] && !inside[1..].iter().any(|b| *b),
                        }
                    })
                    .collect()
            }
            GroupStyle::Delete => unreachable!(),
        };
        let p = st.parts_mut();
        let mut count = 0;
        for (i, m) in member.iter().enumerate() {
            if *m {
                p.group[i] |= bit;
            }
            if p.group[i] & bit != 0 {
                count += 1;
            }
        }
        let line = format!("  {count} atoms in group {}", g.id);
        self.say(&line);
        Ok(())
    }
}

impl State {
    pub(super) fn add_particle(&mut self, spec: &ParticleSpec, density: f64) -> Result<(), String> {
        if let Some(b) = self.opts.budget {
            if self.parts().len() >= b.max_atoms {
                return Err(format!(
                    "atom {}: over the deck's budget of {} atoms",
                    spec.id, b.max_atoms
                ));
            }
        }
        if let Some(b) = self.box_spec {
            if spec.atom_type as usize > b.ntypes || spec.atom_type == 0 {
                return Err(format!(
                    "atom {}: type {} is outside 1..{}",
                    spec.id, spec.atom_type, b.ntypes
                ));
            }
        }
        match &mut self.sim {
            Some(s) => s.add_particle(spec).map(|_| ()),
            None => self.particles.push(spec).map(|_| ()),
        }
        .map_err(|e| e.to_string())?;
        self.density.push(density);
        Ok(())
    }

    pub(super) fn check_type(&self, t: usize) -> Result<(), String> {
        match self.box_spec {
            Some(b) if t > b.ntypes => Err(format!(
                "type {t} is outside 1..{} (create_box / read_data)",
                b.ntypes
            )),
            None => Err("the simulation box must exist first (create_box or read_data)".into()),
            _ => Ok(()),
        }
    }

    pub(super) fn select(&self, target: &SetTarget) -> Result<Vec<usize>, String> {
        let p = self.parts();
        let n = p.len();
        Ok(match target {
            SetTarget::Atoms(r) => (0..n).filter(|&i| r.contains(p.id[i])).collect(),
            SetTarget::Types(r) => (0..n)
                .filter(|&i| r.contains(p.atom_type[i] as u64))
                .collect(),
            SetTarget::Group(g) => {
                let m = self.group_mask(g)?;
                (0..n).filter(|&i| p.group[i] & m != 0).collect()
            }
            SetTarget::Region(r) => {
                let region = self
                    .regions
                    .get(r)
                    .ok_or_else(|| format!("no region with ID '{r}'"))?;
                (0..n)
                    .filter(|&i| in_region(region, &p.position[i]))
                    .collect()
            }
        })
    }
}

pub(super) fn in_region(r: &Region, x: &Vector3<f64>) -> bool {
    r.contains(&[x.x, x.y, x.z])
}

impl Executor<'_> {
    /// The boundary of each face: before the box exists.
    pub(super) fn boundary(
        &mut self,
        s: &Statement,
        b: &[[BoundaryKind; 2]; 3],
    ) -> Result<(), DeckError> {
        if self.st.box_spec.is_some() {
            return Err(err(s, "boundary must come before create_box / read_data"));
        }
        if b.iter()
            .flatten()
            .any(|k| matches!(k, BoundaryKind::Shrink | BoundaryKind::ShrinkMin))
        {
            self.note(
                "boundary",
                "boundary s/m (shrink-wrapped) runs as f (fixed): the box does not follow the particles",
            );
        }
        self.st.boundary = *b;
        Ok(())
    }

    /// A region, stored in metres with its INF and EDGE bounds resolved.
    pub(super) fn region(&mut self, s: &Statement, r: &Region) -> Result<(), DeckError> {
        if self.st.regions.contains_key(&r.id) {
            return Err(err(s, format!("region ID '{}' is already used", r.id)));
        }
        // Stored in metres: lattice units scale by the spacing of the lattice defined now.
        let mut r = r.clone();
        let a = self.st.length_unit(r.lattice_units);
        for v in r.lo.iter_mut().chain(r.hi.iter_mut()) {
            *v *= a;
        }
        if let Some(c) = &mut r.cylinder {
            c.center = c.center.map(|v| v * a);
            c.radius *= a;
        }
        r.lattice_units = false;
        let open = r.lo.iter().chain(r.hi.iter()).any(|v| v.is_infinite());
        let edged = r.edge.iter().flatten().any(|&e| e);
        if open || edged {
            // As LIGGGHTS (region_block): INF and EDGE are read against an existing box.
            let bx = self.st.box_spec.ok_or_else(|| {
                err(
                    s,
                    format!(
                        "region {}: INF or EDGE bounds need the box (create_box or read_data first; LIGGGHTS: Cannot use region INF or EDGE when box does not exist)",
                        r.id
                    ),
                )
            })?;
            for k in 0..3 {
                if r.edge[k][0] {
                    r.lo[k] = bx.lo[k];
                }
                if r.edge[k][1] {
                    r.hi[k] = bx.hi[k];
                }
                if r.hi[k] <= r.lo[k] {
                    return Err(err(
                        s,
                        format!(
                            "region {}: {}hi ({}) must be greater than {}lo ({}) once EDGE is the box face",
                            r.id, ["x", "y", "z"][k], r.hi[k], ["x", "y", "z"][k], r.lo[k]
                        ),
                    ));
                }
            }
            r.edge = [[false; 2]; 3];
        }
        self.st.regions.insert(r.id.clone(), r);
        Ok(())
    }

    /// The neighbour skin: fixed once the engine exists.
    pub(super) fn neighbor(&mut self, s: &Statement, skin: &f64) -> Result<(), DeckError> {
        if self.st.sim.is_some() && *skin != self.st.skin {
            return Err(err(
                s,
                "the engine cannot change the skin after the first run",
            ));
        }
        self.st.skin = *skin;
        Ok(())
    }

    /// neigh_modify: the settings the engine does not follow are noted once.
    pub(super) fn neigh_modify(&mut self, n: &NeighModify) {
        if n.delay.is_some_and(|d| d != 0)
            || n.every.is_some_and(|e| e != 1)
            || n.check == Some(false)
        {
            self.note(
                "neigh_modify",
                "neigh_modify: the engine checks every step and rebuilds when a particle or mesh moved more than half the skin (delay 0 every 1 check yes)",
            );
        }
        if n.contact_distance_factor.is_some() {
            self.note(
                "contact_distance_factor",
                "contact_distance_factor: the engine resets a contact's history whenever it separates",
            );
        }
    }
}
