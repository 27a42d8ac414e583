//! The fix lifecycle in the executor: `fix` (each style's deck state), `unfix`, and the engine
//! side of a fix (`activate`, at the first run or when a fix is defined during the run).

use std::collections::VecDeque;

use nalgebra::{Rotation3, Unit, Vector3};

use crate::deck::command::*;
use crate::deck::DeckError;
use crate::engine::{CylinderWall, Gravity, PlaneWall, TriMesh};

use crate::run::laws;
use crate::run::output::LiveFile;

use super::output_cmds::*;
use super::reflect;
use super::state::*;
use super::{err, Executor};

impl Executor<'_> {
    pub(super) fn fix(&mut self, s: &Statement, f: &Fix) -> Result<(), DeckError> {
        if let Some(old) = self.st.fixes.iter().position(|x| x.id == f.id) {
            if self.st.fixes[old].style != f.style.name() {
                return Err(err(
                    s,
                    format!(
                    "fix ID '{}' is already used by a fix {}: unfix it first or choose another ID",
                    f.id, self.st.fixes[old].style
                ),
                ));
            }
            self.unfix(s, &f.id)?;
        }
        let mask = self.st.group_mask(&f.group).map_err(|m| err(s, m))?;
        let step = self.st.step();
        let kind = match &f.style {
            FixStyle::PropertyGlobal(p) => {
                self.st.props.set(&p.name, p.value.clone());
                FixKind::Property(p.name.clone())
            }
            FixStyle::Gravity {
                magnitude,
                direction,
            } => {
                if self
                    .st
                    .fixes
                    .iter()
                    .any(|x| matches!(x.kind, FixKind::Gravity { .. }))
                {
                    return Err(err(s, "a second fix gravity: the engine applies one gravity field (combine them into one vector)"));
                }
                let d = Vector3::from(*direction);
                FixKind::Gravity {
                    acceleration: d / d.norm() * *magnitude,
                    mask,
                }
            }
            FixStyle::NveSphere => FixKind::Nve { mask, handle: None },
            FixStyle::MoveLinear {
                velocity,
                lattice_units,
            } => {
                let a = self.st.length_unit(*lattice_units);
                FixKind::MoveLinear {
                    mask,
                    velocity: velocity.map(|v| v.map(|v| v * a)),
                    handle: None,
                }
            }
            FixStyle::MoveRotate {
                point,
                axis,
                period,
                lattice_units,
            } => FixKind::MoveRotate {
                mask,
                point: Vector3::from(*point) * self.st.length_unit(*lattice_units),
                axis: Vector3::from(*axis),
                period: *period,
                handle: None,
            },
            FixStyle::WallGran(w) => {
                laws::options(&w.model).map_err(|m| err(s, m))?;
                laws::evaluation(&w.model).map_err(|m| err(s, m))?;
                let one_sided = laws::one_sided(&w.model).map_err(|m| err(s, m))?;
                if one_sided && !matches!(w.geometry, WallGeometry::Meshes(_)) {
                    return Err(err(
                        s,
                        "one_sided on: only a mesh wall can be one-sided (a primitive wall has no front side)",
                    ));
                }
                match &w.geometry {
                    WallGeometry::Plane {
                        atom_type,
                        axis,
                        position,
                    } => {
                        self.st.check_type(*atom_type).map_err(|m| err(s, m))?;
                        FixKind::Plane {
                            wall: PlaneWall {
                                axis: *axis,
                                position: *position,
                                wall_type: *atom_type as u32,
                                group: mask,
                            },
                            cylinder: None,
                            model: w.model.clone(),
                            handle: None,
                        }
                    }
                    WallGeometry::Cylinder {
                        atom_type,
                        axis,
                        radius,
                        center,
                    } => {
                        self.st.check_type(*atom_type).map_err(|m| err(s, m))?;
                        let c = CylinderWall {
                            axis: *axis,
                            radius: *radius,
                            center: *center,
                            wall_type: *atom_type as u32,
                            group: mask,
                        };
                        FixKind::Plane {
                            wall: PlaneWall {
                                axis: *axis,
                                position: 0.0,
                                wall_type: c.wall_type,
                                group: mask,
                            },
                            cylinder: Some(c),
                            model: w.model.clone(),
                            handle: None,
                        }
                    }
                    WallGeometry::Meshes(ids) => {
                        if let Some(other) =
                            self.st.fixes.iter().find(|x| {
                                x.id != f.id && matches!(x.kind, FixKind::MeshWall { .. })
                            })
                        {
                            return Err(err(
                                s,
                                format!(
                                    "fix '{}' ({}) is already a mesh wall: LIGGGHTS refuses more than one fix wall/gran of type mesh ('More than one wall of type mesh is not supported'); list every mesh in one fix: mesh n_meshes K meshes ID1 ... IDK",
                                    other.id, other.origin
                                ),
                            ));
                        }
                        for id in ids {
                            let m = self.st.mesh(id).ok_or_else(|| err(s, format!("no fix mesh/surface with ID '{id}' (define the mesh before the wall)")))?;
                            if let Some(w) = &m.wall {
                                return Err(err(
                                    s,
                                    format!("mesh '{id}' is already a wall of fix '{w}'"),
                                ));
                            }
                        }
                        FixKind::MeshWall {
                            meshes: ids.clone(),
                            model: w.model.clone(),
                            mask,
                            attached: false,
                        }
                    }
                }
            }
            FixStyle::MeshSurface(m) => {
                self.st.check_type(m.atom_type).map_err(|e| err(s, e))?;
                if f.group != "all" {
                    self.note("mesh-group", "the group of fix mesh/surface is not used: the particles that see a mesh are those of the fix wall/gran group");
                }
                let ext = m
                    .file
                    .extension()
                    .and_then(|e| e.to_str())
                    .unwrap_or("")
                    .to_ascii_lowercase();
                if ext != "stl" {
                    return Err(err(
                        s,
                        format!(
                            "mesh file {}: only STL files are supported",
                            m.file.display()
                        ),
                    ));
                }
                let mut mesh = TriMesh::read_stl(&m.file).map_err(|e| err(s, e.to_string()))?;
                for t in &m.transforms {
                    match *t {
                        MeshTransform::Scale(k) => mesh.scale(k),
                        MeshTransform::Move(d) => mesh.translate(Vector3::from(d)),
                        MeshTransform::Rotate { axis, angle_deg } => {
                            let r = Rotation3::from_axis_angle(
                                &Unit::new_normalize(Vector3::from(axis)),
                                angle_deg.to_radians(),
                            );
                            for v in &mut mesh.vertices {
                                *v = r * *v;
                            }
                        }
                    }
                }
                if m.curvature.is_some() || m.precision.is_some() || m.curvature_tolerant {
                    self.note("mesh-curvature", "fix mesh/surface curvature/precision/curvature_tolerant are accepted but not used: the engine merges vertices within 1e-9 of the mesh size and treats coplanar neighbours as one flat region");
                }
                FixKind::Mesh(MeshEntry {
                    surface: m.clone(),
                    mesh,
                    handle: None,
                    wall: None,
                })
            }
            FixStyle::MoveMesh { mesh, motion } => {
                let m = self
                    .st
                    .mesh(mesh)
                    .ok_or_else(|| err(s, format!("no fix mesh/surface with ID '{mesh}'")))?;
                if m.wall.is_none() {
                    return Err(err(s, format!("mesh '{mesh}' is not used by a fix wall/gran yet: the engine moves wall meshes only (define the fix wall/gran first)")));
                }
                let (velocity, rotate) = match motion {
                    MeshMotion::Linear(v) => (Vector3::from(*v), None),
                    MeshMotion::Rotate {
                        origin,
                        axis,
                        period,
                    } => (
                        Vector3::zeros(),
                        Some((Vector3::from(*origin), Vector3::from(*axis), *period)),
                    ),
                    MeshMotion::LinearVariable(_) => {
                        return Err(err(s, "move/mesh linear/variable is not supported yet: the engine has no call to change a mesh velocity during a run (use linear, one fix per velocity segment)"))
                    }
                };
                FixKind::MoveMesh {
                    mesh: mesh.clone(),
                    velocity,
                    rotate,
                    handle: None,
                }
            }
            FixStyle::AveTime(a) => {
                for v in &a.values {
                    self.st.check_output_ref(v).map_err(|m| err(s, m))?;
                }
                let file = match &a.file {
                    Some(path) => {
                        let mut pf = LiveFile::create(path, false).map_err(|e| {
                            err(s, format!("cannot create {}: {e}", path.display()))
                        })?;
                        let t1 = a
                            .title1
                            .clone()
                            .unwrap_or_else(|| format!("# Time-averaged data for fix {}", f.id));
                        let t2 = a.title2.clone().unwrap_or_else(|| {
                            let names: Vec<String> = a.values.iter().map(|v| v.text()).collect();
                            format!("# TimeStep {}", names.join(" "))
                        });
                        pf.write_str(&format!("{t1}\n{t2}\n"))
                            .map_err(|e| err(s, e.to_string()))?;
                        Some(pf)
                    }
                    None => None,
                };
                FixKind::AveTime(AveTimeState {
                    nvalid: next_valid(a, step),
                    spec: a.clone(),
                    file,
                    irepeat: 0,
                    accum: vec![0.0; a.values.len()],
                    window: VecDeque::new(),
                    running: vec![0.0; a.values.len()],
                    norm: 0,
                    output: None,
                })
            }
            FixStyle::PropertyAtom { name, defaults } => {
                if name != "mcdemStressTrace" && name != "mcdemGain" {
                    self.note("property-atom", "fix property/atom: the values stay at their defaults (no mcdem model writes them), except mcdemStressTrace, the MC-DEM stress trace, and mcdemGain, the multi-contact gain");
                }
                FixKind::PropertyAtom {
                    name: name.clone(),
                    defaults: defaults.clone(),
                }
            }
            FixStyle::CheckTimestep { .. } => FixKind::CheckTimestep {
                spec: f.style.clone(),
                mask,
                values: [0.0; 3],
            },
            FixStyle::WallReflect {
                faces,
                lattice_units,
                average,
                inelastic,
            } => reflect::reflect_kind(
                &self.st,
                mask,
                faces,
                *lattice_units,
                (*average, *inelastic),
            )
            .map_err(|m| err(s, m))?,
            FixStyle::DtAdapt(d) => self.adapt_kind(d).map_err(|m| err(s, m))?,
            FixStyle::Halt(h) => FixKind::Halt(h.clone()),
            FixStyle::Momentum(m) => FixKind::Momentum { spec: *m, mask },
            FixStyle::Adapt { every, variable } => {
                if self.interp.variables().style(variable)
                    != Some(crate::deck::vars::VariableStyle::Atom)
                {
                    return Err(err(
                        s,
                        format!("fix adapt: v_{variable} is not an atom-style variable (LIGGGHTS: Variable for fix adapt is invalid style)"),
                    ));
                }
                FixKind::AdaptAtom {
                    mask,
                    every: *every,
                    variable: variable.clone(),
                }
            }
            FixStyle::HeatGran {
                initial_temperature,
            } => {
                if self.st.heat().is_some() {
                    return Err(err(s, "a second fix heat/gran (LIGGGHTS allows one)"));
                }
                let ntypes = self.st.box_spec.map(|b| b.ntypes).ok_or_else(|| {
                    err(
                        s,
                        "fix heat/gran before the box exists (create_box or read_data first)",
                    )
                })?;
                FixKind::Heat(Box::new(
                    super::heat::HeatState::new(&self.st.props, ntypes, mask, *initial_temperature)
                        .map_err(|m| err(s, format!("fix heat/gran: {m}")))?,
                ))
            }
            // ---- filling (exec/insert.rs) ----
            FixStyle::ParticleTemplate(_)
            | FixStyle::ParticleDistribution(_)
            | FixStyle::InsertPack(_)
            | FixStyle::InsertStream(_) => {
                FixKind::Fill(Box::new(self.st.fill_kind(f, mask).map_err(|m| err(s, m))?))
            }
            FixStyle::Print(p) => {
                let file = match &p.to.file {
                    Some(path) => {
                        let mut pf = LiveFile::create(path, p.to.append).map_err(|e| {
                            err(s, format!("cannot create {}: {e}", path.display()))
                        })?;
                        match p.title.as_deref() {
                            Some("none") => {}
                            Some(t) => pf
                                .write_str(&format!("{t}\n"))
                                .map_err(|e| err(s, e.to_string()))?,
                            None => pf
                                .write_str(&format!("# Fix print output for fix {}\n", f.id))
                                .map_err(|e| err(s, e.to_string()))?,
                        }
                        Some(pf)
                    }
                    None => None,
                };
                FixKind::Print(PrintState {
                    spec: p.clone(),
                    file,
                })
            }
        };
        let entry = FixEntry {
            id: f.id.clone(),
            style: f.style.name(),
            origin: Origin::of(s),
            kind,
        };
        if self.st.sim.is_some() {
            self.st.check_new_wall_laws(&entry).map_err(|m| err(s, m))?;
        }
        if let FixKind::MeshWall { meshes, .. } = &entry.kind {
            for m in meshes.clone() {
                if let Some(me) = self.st.mesh_mut(&m) {
                    me.wall = Some(f.id.clone());
                }
            }
        }
        self.st.fixes.push(entry);
        if matches!(f.style, FixStyle::InsertStream(_)) {
            let k = self.st.fixes.len() - 1;
            if let Err(m) = self.restore_stream(k) {
                let e = self.st.fixes.pop().expect("just pushed");
                let _ = self.st.close_fix_files(e.kind);
                return Err(err(s, m));
            }
        }
        if self.st.sim.is_some() {
            let k = self.st.fixes.len() - 1;
            if let Err(m) = self.st.activate(k) {
                let e = self.st.fixes.pop().expect("just pushed");
                let _ = self.st.close_fix_files(e.kind);
                return Err(err(s, m));
            }
        }
        Ok(())
    }

    pub(super) fn unfix(&mut self, s: &Statement, id: &str) -> Result<(), DeckError> {
        let k = self
            .st
            .fixes
            .iter()
            .position(|x| x.id == id)
            .ok_or_else(|| err(s, format!("no fix with ID '{id}'")))?;
        let live = self.st.sim.is_some();
        match &self.st.fixes[k].kind {
            FixKind::Plane { .. } | FixKind::MeshWall { .. } if live => {
                return Err(err(
                    s,
                    "the engine cannot remove a wall after the first run yet",
                ));
            }
            FixKind::Mesh(m) if m.wall.is_some() => {
                return Err(err(
                    s,
                    format!(
                        "mesh '{id}' is used by fix wall/gran '{}': unfix the wall first",
                        m.wall.as_deref().unwrap_or("")
                    ),
                ));
            }
            FixKind::Mesh(_)
                if self
                    .st
                    .fixes
                    .iter()
                    .any(|x| matches!(&x.kind, FixKind::MoveMesh { mesh, .. } if mesh == id)) =>
            {
                return Err(err(
                    s,
                    format!("mesh '{id}' is moved by a fix move/mesh: unfix that first"),
                ));
            }
            _ => {}
        }
        // insert/stream: the particles still on their way to the face stay, moving at v_n
        if matches!(&self.st.fixes[k].kind, FixKind::Fill(f) if matches!(&**f, super::insert::Fill::Stream(_)))
        {
            let next = self.st.step() + 1;
            self.st
                .stream_release(k, |_| true, next)
                .map_err(|m| err(s, format!("unfix {id}: {m}")))?;
        }
        let entry = self.st.fixes.remove(k);
        if let Some(sim) = &mut self.st.sim {
            match &entry.kind {
                FixKind::Nve {
                    handle: Some(h), ..
                }
                | FixKind::MoveLinear {
                    handle: Some(h), ..
                }
                | FixKind::MoveRotate {
                    handle: Some(h), ..
                }
                | FixKind::MoveMesh {
                    handle: Some(h), ..
                }
                | FixKind::WallReflect {
                    handle: Some(h), ..
                } => {
                    sim.remove_fix(*h).map_err(|e| err(s, e.to_string()))?;
                }
                FixKind::Gravity { .. } => sim.set_gravity(None),
                _ => {}
            }
        }
        match &entry.kind {
            FixKind::Property(name) => self.st.props.remove(name),
            FixKind::MeshWall { meshes, .. } => {
                for m in meshes {
                    if let Some(me) = self.st.mesh_mut(m) {
                        me.wall = None;
                    }
                }
            }
            _ => {}
        }
        self.st.close_fix_files(entry.kind).map_err(|m| err(s, m))?;
        Ok(())
    }
}

impl State {
    /// Create the engine side of fix `k`.
    pub(super) fn activate(&mut self, k: usize) -> Result<(), String> {
        // Meshes of a mesh wall: add each to the engine and store its handle.
        if let FixKind::MeshWall {
            meshes,
            mask,
            model,
            ..
        } = &self.fixes[k].kind
        {
            let (meshes, mask) = (meshes.clone(), *mask);
            let one_sided = laws::one_sided(model)?;
            for id in &meshes {
                let j = self
                    .mesh_index(id)
                    .ok_or_else(|| format!("no fix mesh/surface with ID '{id}'"))?;
                let FixKind::Mesh(entry) = &self.fixes[j].kind else {
                    unreachable!()
                };
                let sim = self.sim.as_mut().expect("engine exists");
                let h = sim
                    .add_mesh(&entry.mesh, entry.surface.atom_type as u32, mask)
                    .map_err(|e| format!("mesh '{id}' ({}): {e}", entry.surface.file.display()))?;
                sim.set_mesh_one_sided(h, one_sided)
                    .map_err(|e| format!("mesh '{id}': {e}"))?;
                if let Some(v) = entry.surface.surface_velocity {
                    sim.set_mesh_surface_velocity(h, Vector3::from(v))
                        .map_err(|e| e.to_string())?;
                }
                if let FixKind::Mesh(entry) = &mut self.fixes[j].kind {
                    entry.handle = Some(h);
                }
            }
            if let FixKind::MeshWall { attached, .. } = &mut self.fixes[k].kind {
                *attached = true;
            }
            return Ok(());
        }
        let mesh_handle = match &self.fixes[k].kind {
            FixKind::MoveMesh { mesh, .. } => Some(
                self.mesh(mesh)
                    .and_then(|m| m.handle)
                    .ok_or_else(|| format!("mesh '{mesh}' is not a wall yet"))?,
            ),
            _ => None,
        };
        let sim = self.sim.as_mut().expect("engine exists");
        match &mut self.fixes[k].kind {
            FixKind::Gravity { acceleration, mask } => sim.set_gravity(Some(Gravity {
                acceleration: *acceleration,
                group: *mask,
            })),
            FixKind::Nve { mask, handle } => *handle = Some(sim.add_nve_sphere(*mask)),
            FixKind::MoveLinear {
                mask,
                velocity,
                handle,
            } => *handle = Some(sim.add_move_linear(*mask, *velocity)),
            FixKind::MoveRotate {
                mask,
                point,
                axis,
                period,
                handle,
            } => {
                *handle = Some(
                    sim.add_move_rotate(*mask, *point, *axis, *period)
                        .map_err(|e| e.to_string())?,
                )
            }
            FixKind::Plane {
                wall,
                cylinder,
                handle,
                ..
            } => {
                *handle = Some(
                    match cylinder {
                        Some(c) => sim.add_cylinder(*c),
                        None => sim.add_plane(*wall),
                    }
                    .map_err(|e| e.to_string())?,
                )
            }
            FixKind::MoveMesh {
                velocity,
                rotate,
                handle,
                ..
            } => {
                let h = mesh_handle.expect("looked up above");
                *handle = Some(
                    match rotate {
                        Some((origin, axis, period)) => {
                            sim.add_move_mesh_rotate(h, *origin, *axis, *period)
                        }
                        None => sim.add_move_mesh_linear(h, *velocity),
                    }
                    .map_err(|e| e.to_string())?,
                );
            }
            FixKind::MeshWall { .. } => unreachable!("handled above"),
            FixKind::WallReflect {
                mask,
                faces,
                average,
                inelastic,
                handle,
                ..
            } => {
                let h = sim
                    .add_wall_reflect(*mask, faces.clone())
                    .map_err(|e| e.to_string())?;
                sim.set_reflect_window(h, *average)
                    .map_err(|e| e.to_string())?;
                sim.set_reflect_inelastic(h, *inelastic)
                    .map_err(|e| e.to_string())?;
                *handle = Some(h)
            }
            FixKind::PropertyAtom { name, .. } => {
                if name == "mcdemStressTrace" {
                    sim.set_track_stress(true);
                }
            }
            FixKind::Property(_)
            | FixKind::Mesh(_)
            | FixKind::AveTime(_)
            | FixKind::Print(_)
            | FixKind::DtAdapt(_)
            | FixKind::Halt(_) => {}
            FixKind::Fill(_) | FixKind::Heat(_) | FixKind::AdaptAtom { .. } => {}
            FixKind::CheckTimestep { .. } | FixKind::Momentum { .. } => {}
        }
        Ok(())
    }
}
