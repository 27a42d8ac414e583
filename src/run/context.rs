//! What formulas and outputs can ask of a running deck: thermo keywords, atom values, fix and
//! compute outputs, group functions ([`EvalContext`] for the executor's state), and the text of
//! dump snapshots.

use nalgebra::Vector3;

use crate::deck::command::{BoundaryKind, ComputeStyle, DumpColumn, DumpStyle, MeshField};
use crate::deck::format::format_g;
use crate::deck::EvalContext;
use crate::engine::{Particles, SPHERE_INERTIA};

use super::exec::{FixKind, State};
use super::output::{ascii_stl, mesh_vtk, particle_vtk, VtkArray};

/// Boltzmann's constant of LIGGGHTS' `units si`, J/K.
const BOLTZMANN: f64 = 1.3806504e-23;

fn translational_ke(p: &Particles, mask: u32) -> f64 {
    (0..p.len())
        .filter(|&i| p.group[i] & mask != 0)
        .map(|i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
        .sum()
}

fn rotational_ke(p: &Particles, mask: u32) -> f64 {
    (0..p.len())
        .filter(|&i| p.group[i] & mask != 0)
        .map(|i| {
            let r = p.radius[i];
            0.5 * SPHERE_INERTIA * p.mass[i] * r * r * p.omega[i].norm_squared()
        })
        .sum()
}

fn dim(word: &str) -> Result<usize, String> {
    match word {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(format!("the dimension must be x, y or z, got '{word}'")),
    }
}

impl State {
    fn box_bounds(&self) -> Result<(Vector3<f64>, Vector3<f64>), String> {
        if let Some(sim) = &self.sim {
            let d = sim.domain();
            return Ok((d.lo, d.hi));
        }
        self.box_spec
            .map(|b| (b.lo, b.hi))
            .ok_or_else(|| "the simulation box does not exist yet".to_string())
    }

    /// Particle indices of a group.
    fn members(&self, group: &str) -> Result<Vec<usize>, String> {
        let m = self.group_mask(group)?;
        let p = self.parts();
        Ok((0..p.len()).filter(|&i| p.group[i] & m != 0).collect())
    }

    /// The text of one snapshot of a dump.
    pub(crate) fn dump_text(
        &self,
        d: &super::exec::DumpEntry,
        step: u64,
    ) -> Result<String, String> {
        match &d.dump.style {
            DumpStyle::CustomVtk(cols) => {
                let p = self.parts();
                let idx: Vec<usize> = (0..p.len()).filter(|&i| p.group[i] & d.mask != 0).collect();
                let pos: Vec<Vector3<f64>> = idx.iter().map(|&i| p.position[i]).collect();
                let arrays = vtk_fields(cols)
                    .into_iter()
                    .map(|f| match f {
                        VtkField::Scalar(c) if c.is_integer() => VtkArray::Int(
                            c.name(),
                            idx.iter()
                                .map(|&i| self.column_value(c, i) as i64)
                                .collect(),
                        ),
                        VtkField::Scalar(c) => VtkArray::Double(
                            c.name(),
                            idx.iter().map(|&i| self.column_value(c, i)).collect(),
                        ),
                        VtkField::Vector(name, DumpColumn::Image(_)) => {
                            VtkArray::IntVector(name, idx.iter().map(|&i| p.image[i]).collect())
                        }
                        VtkField::Vector(name, c) => VtkArray::Vector(
                            name,
                            idx.iter()
                                .map(|&i| {
                                    Vector3::from_fn(|k, _| self.column_value(c.component(k), i))
                                })
                                .collect(),
                        ),
                    })
                    .collect::<Vec<_>>();
                Ok(particle_vtk(step, &pos, &arrays))
            }
            DumpStyle::Custom(cols) => {
                let p = self.parts();
                let idx: Vec<usize> = (0..p.len()).filter(|&i| p.group[i] & d.mask != 0).collect();
                let (lo, hi) = self.box_bounds()?;
                let letter = |k: BoundaryKind| match k {
                    BoundaryKind::Periodic => 'p',
                    BoundaryKind::Fixed => 'f',
                    BoundaryKind::Shrink => 's',
                    BoundaryKind::ShrinkMin => 'm',
                };
                let bounds: Vec<String> = self
                    .boundary
                    .iter()
                    .map(|b| format!("{}{}", letter(b[0]), letter(b[1])))
                    .collect();
                let names: Vec<&str> = cols.iter().map(|c| c.name()).collect();
                let mut s = format!(
                    "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS {}\n",
                    idx.len(),
                    bounds.join(" ")
                );
                for k in 0..3 {
                    s += &format!("{} {}\n", format_g(lo[k], 6), format_g(hi[k], 6));
                }
                s += &format!("ITEM: ATOMS {} \n", names.join(" "));
                for &i in &idx {
                    for c in cols {
                        let v = self.column_value(*c, i);
                        if c.is_integer() {
                            s += &format!("{} ", v as i64);
                        } else {
                            s += &format_g(v, 6);
                            s.push(' ');
                        }
                    }
                    s.push('\n');
                }
                Ok(s)
            }
            DumpStyle::MeshVtk { fields, meshes } => {
                let MeshFaces {
                    tris,
                    ids,
                    vel,
                    force,
                } = self.mesh_triangles(meshes)?;
                let area: Vec<f64> = tris
                    .iter()
                    .map(|[a, b, c]| 0.5 * (b - a).cross(&(c - a)).norm())
                    .collect();
                let per_area = |k: usize| if area[k] > 0.0 { 1.0 / area[k] } else { 0.0 };
                let mut arrays = Vec::new();
                for f in fields {
                    match f {
                        MeshField::Id => arrays.push(VtkArray::Int(
                            "meshid",
                            ids.iter().map(|&k| k as i64).collect(),
                        )),
                        MeshField::Area => arrays.push(VtkArray::Double("area", area.clone())),
                        MeshField::Vel => arrays.push(VtkArray::Vector("v", vel.clone())),
                        MeshField::Stress => {
                            // LIGGGHTS' two per-face averages: the force the particles exert
                            // on the face, along the face normal and across it, per area.
                            let mut normal = Vec::with_capacity(tris.len());
                            let mut shear = Vec::with_capacity(tris.len());
                            for (k, [a, b, c]) in tris.iter().enumerate() {
                                let n = (b - a).cross(&(c - a));
                                let n = if n.norm() > 0.0 { n.normalize() } else { n };
                                let fnorm = force[k].dot(&n);
                                normal.push(fnorm * per_area(k));
                                shear.push((force[k] - n * fnorm).norm() * per_area(k));
                            }
                            arrays.push(VtkArray::Double("normal_stress_average", normal));
                            arrays.push(VtkArray::Double("shear_stress_average", shear));
                        }
                        MeshField::StressComponents => arrays.push(VtkArray::Vector(
                            "stress",
                            (0..tris.len()).map(|k| force[k] * per_area(k)).collect(),
                        )),
                    }
                }
                Ok(mesh_vtk(step, &tris, &arrays))
            }
            DumpStyle::MeshStl { meshes } => {
                let tris = self.mesh_triangles(meshes)?.tris;
                Ok(ascii_stl(&format!("mcdem_step_{step}"), &tris))
            }
        }
    }

    /// The value of per-atom column `c` for particle `i`.
    pub(crate) fn column_value(&self, c: DumpColumn, i: usize) -> f64 {
        let p = self.parts();
        match c {
            DumpColumn::Id => p.id[i] as f64,
            DumpColumn::Type => p.atom_type[i] as f64,
            DumpColumn::Mass => p.mass[i],
            DumpColumn::Density => self.density[i],
            DumpColumn::X(k) => p.position[i][k],
            DumpColumn::Image(k) => p.image[i][k] as f64,
            DumpColumn::V(k) => p.velocity[i][k],
            DumpColumn::F(k) => p.force[i][k],
            DumpColumn::Omega(k) => p.omega[i][k],
            DumpColumn::Torque(k) => p.torque[i][k],
            DumpColumn::Radius => p.radius[i],
            DumpColumn::Diameter => 2.0 * p.radius[i],
            DumpColumn::Heat(f) => self.heat().map_or(0.0, |h| h.value(f, p.id[i])),
        }
    }

    /// The `*_boundingBox.vtk` file LIGGGHTS writes next to each `custom/vtk` snapshot: the box
    /// as a 2×2×2 rectilinear grid.
    pub(crate) fn bounding_box_vtk(&self) -> Result<String, String> {
        let (lo, hi) = self.box_bounds()?;
        let mut s = String::from(
            "# vtk DataFile Version 3.0\nGenerated by mcdem\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 2 2 2\n",
        );
        for (k, axis) in ["X", "Y", "Z"].iter().enumerate() {
            s += &format!(
                "{axis}_COORDINATES 2 double\n{} {}\n",
                super::output::num(lo[k]),
                super::output::num(hi[k])
            );
        }
        Ok(s)
    }

    /// Current triangles of the named meshes (all when empty), with the mesh index and velocity
    /// of each triangle.
    #[allow(clippy::type_complexity)]
    fn mesh_triangles(&self, names: &[String]) -> Result<MeshFaces, String> {
        let mut out = MeshFaces::default();
        let mut k = 0;
        for f in &self.fixes {
            let FixKind::Mesh(m) = &f.kind else { continue };
            if !names.is_empty() && !names.contains(&f.id) {
                continue;
            }
            let (corners, v, forces) = match (&self.sim, m.handle) {
                (Some(sim), Some(h)) => (
                    sim.mesh_corners(h).to_vec(),
                    sim.mesh_velocity(h),
                    sim.mesh_face_forces(h).to_vec(),
                ),
                _ => (m.mesh.corners(), Vector3::zeros(), Vec::new()),
            };
            for (t, c) in corners.into_iter().enumerate() {
                out.tris.push(c);
                out.ids.push(k);
                out.vel.push(v);
                out.force
                    .push(forces.get(t).copied().unwrap_or_else(Vector3::zeros));
            }
            k += 1;
        }
        Ok(out)
    }
}

impl State {
    /// The fix `id` of a formula's `f_id`; else the error naming it.
    fn fix_with_id(&self, id: &str) -> Result<&super::exec::FixEntry, String> {
        let f = self.fixes.iter().find(|f| f.id == id);
        f.ok_or_else(|| format!("no fix with ID '{id}'"))
    }
}

impl EvalContext for State {
    fn thermo(&self, keyword: &str) -> Result<f64, String> {
        let p = self.parts();
        let elapsed_wall = || {
            self.run
                .and_then(|r| r.clock)
                .map_or(0.0, |c| c.elapsed().as_secs_f64())
        };
        let step = self.step() as f64;
        Ok(match keyword {
            "step" => step,
            "elapsed" => self.run.map_or(0.0, |r| step - r.start as f64),
            "elaplong" => step - self.first_step.unwrap_or(0) as f64,
            "dt" => self
                .sim
                .as_ref()
                .map_or(self.dt_setting(), |s| s.timestep()),
            "time" => self.sim.as_ref().map_or(self.clock0.1, |s| s.time()),
            "cpu" => elapsed_wall(),
            "tpcpu" | "spcpu" | "cpuremain" => {
                let Some(r) = self.run else { return Ok(0.0) };
                let t = elapsed_wall();
                let done = step - r.start as f64;
                let rate = if t > 0.0 { done / t } else { 0.0 };
                match keyword {
                    "spcpu" => rate,
                    "tpcpu" => rate * self.sim.as_ref().map_or(0.0, |s| s.timestep()),
                    _ => {
                        if rate > 0.0 {
                            (r.stop as f64 - step) / rate
                        } else {
                            0.0
                        }
                    }
                }
            }
            "part" => 0.0,
            "atoms" => p.len() as f64,
            "ke" => translational_ke(p, u32::MAX),
            "temp" => {
                // LAMMPS' compute temp: T = 2·KE/(dof·k_B), dof = 3N − extra (units si).
                let dof = 3.0 * p.len() as f64 - self.temp_extra_dof;
                if dof > 0.0 {
                    2.0 * translational_ke(p, u32::MAX) / (dof * BOLTZMANN)
                } else {
                    0.0
                }
            }
            "erotate" => rotational_ke(p, u32::MAX),
            "fmax" => p
                .force
                .iter()
                .flat_map(|f| [f.x.abs(), f.y.abs(), f.z.abs()])
                .fold(0.0, f64::max),
            "fnorm" => p.force.iter().map(|f| f.norm_squared()).sum::<f64>().sqrt(),
            _ => {
                let (lo, hi) = self.box_bounds()?;
                let l = hi - lo;
                match keyword {
                    "vol" => l.x * l.y * l.z,
                    "lx" => l.x,
                    "ly" => l.y,
                    "lz" => l.z,
                    "xlo" => lo.x,
                    "xhi" => hi.x,
                    "ylo" => lo.y,
                    "yhi" => hi.y,
                    "zlo" => lo.z,
                    "zhi" => hi.z,
                    _ => return Err("not computed by mcdem".into()),
                }
            }
        })
    }

    fn atom(&self, what: &str, id: u64) -> Result<f64, String> {
        let p = self.parts();
        let i = p
            .index_of(id)
            .ok_or_else(|| format!("there is no atom with ID {id}"))?;
        let comp = |v: &Vector3<f64>, k: usize| v[k];
        Ok(match what {
            "id" => p.id[i] as f64,
            "type" => p.atom_type[i] as f64,
            "mass" => p.mass[i],
            "x" | "y" | "z" => comp(&p.position[i], dim(what)?),
            "vx" | "vy" | "vz" => comp(&p.velocity[i], dim(&what[1..])?),
            "fx" | "fy" | "fz" => comp(&p.force[i], dim(&what[1..])?),
            "omegax" | "omegay" | "omegaz" => comp(&p.omega[i], dim(&what[5..])?),
            "tqx" | "tqy" | "tqz" => comp(&p.torque[i], dim(&what[2..])?),
            "radius" | "r" => p.radius[i],
            "density" => self.density[i],
            _ => return Err(format!("atom value '{what}' is not available")),
        })
    }

    fn fix(&self, id: &str, index: Option<usize>) -> Result<f64, String> {
        let f = self.fix_with_id(id)?;
        match &f.kind {
            FixKind::AveTime(a) => {
                let n = a.spec.values.len();
                let k = match index {
                    None if n == 1 => 1,
                    None => return Err(format!("fix ave/time {id} averages {n} values: write f_{id}[1..{n}]")),
                    Some(k) if k >= 1 && k <= n => k,
                    Some(k) => return Err(format!("fix ave/time {id} has {n} values, not {k}")),
                };
                Ok(a.output.as_ref().map_or(0.0, |v| v[k - 1]))
            }
            FixKind::Mesh(m) if m.surface.stress => {
                let k = index.ok_or_else(|| {
                    format!("fix mesh/surface/stress {id} is a vector: f_{id}[1..3] force, [7..9] reference point")
                })?;
                let force = match (&self.sim, m.handle) {
                    (Some(sim), Some(h)) => sim.mesh_force(h),
                    _ => Vector3::zeros(),
                };
                match k {
                    1..=3 => Ok(force[k - 1]),
                    4..=6 => Err(format!("f_{id}[{k}]: the engine does not compute the torque on a mesh yet")),
                    7..=9 => {
                        // The reference point moves with the mesh (translations only).
                        let shift = match (&self.sim, m.handle) {
                            (Some(sim), Some(h)) => {
                                let now = sim.mesh_corners(h).first().map(|c| c[0]);
                                let then = m.mesh.corners().first().map(|c| c[0]);
                                match (now, then) {
                                    (Some(a), Some(b)) => a - b,
                                    _ => Vector3::zeros(),
                                }
                            }
                            _ => Vector3::zeros(),
                        };
                        Ok(m.surface.reference_point[k - 7] + shift[k - 7])
                    }
                    _ => Err(format!("fix mesh/surface/stress {id} has 9 values, not {k}")),
                }
            }
            FixKind::Heat(h) => {
                let p = self.parts();
                Ok(h.energy(&p.id, &p.atom_type, &p.mass))
            }
            FixKind::Mesh(_) => Err(format!(
                "fix mesh/surface {id} has no output: use fix mesh/surface/stress for the force on the mesh"
            )),
            FixKind::WallReflect { faces, handle, .. } => {
                let n = faces.len();
                let k = match index {
                    None if n == 1 => 1,
                    None => return Err(format!("fix wall/reflect {id} has {n} faces: write f_{id}[1..{n}] (the load of each face, in the order given)")),
                    Some(k) if k >= 1 && k <= n => k,
                    Some(k) => return Err(format!("fix wall/reflect {id} has {n} face{}, not {k}", if n == 1 { "" } else { "s" })),
                };
                match (&self.sim, handle) {
                    (Some(sim), Some(h)) => match sim.fix(*h) {
                        Some(crate::engine::Fix::WallReflect(w)) => Ok(w.mean_force(k - 1)),
                        _ => Ok(0.0),
                    },
                    _ => Ok(0.0),
                }
            }
            // f_ID[I] of a one-column fix property/atom: the value of atom I (LAMMPS' rule for
            // a per-atom vector)
            FixKind::PropertyAtom { defaults, .. } if defaults.len() == 1 && index.is_some() => {
                self.fix_atom(id, index.unwrap_or(0) as u64, 1)
            }
            FixKind::CheckTimestep { values, .. } => match index {
                Some(k @ 1..=3) => Ok(values[k - 1]),
                _ => Err(format!(
                    "fix check/timestep/gran {id} is a vector: f_{id}[1] (Rayleigh fraction), [2] (Hertz fraction), [3] (displacement per step over the skin)"
                )),
            },
            _ => Err(format!("fix {} {id} produces no global value", f.style)),
        }
    }

    fn fix_atom(&self, id: &str, atom: u64, column: usize) -> Result<f64, String> {
        let f = self.fix_with_id(id)?;
        let FixKind::PropertyAtom { name, defaults } = &f.kind else {
            return Err(format!(
                "fix {} {id} is not a per-atom fix (fix property/atom)",
                f.style
            ));
        };
        let i = self
            .parts()
            .index_of(atom)
            .ok_or_else(|| format!("there is no atom with ID {atom}"))?;
        if column == 0 || column > defaults.len() {
            return Err(format!(
                "fix property/atom {id} has {} column(s), not {column}",
                defaults.len()
            ));
        }
        if name == "mcdemStressTrace" {
            let Some(sim) = &self.sim else { return Ok(0.0) };
            let v = if column == 1 {
                sim.stress_trace()
            } else {
                sim.stress_sum()
            };
            return Ok(v.get(i).copied().unwrap_or(0.0));
        }
        if name == "mcdemGain" {
            // g_i of the last force evaluation, as the LIGGGHTS plugin writes it there
            let Some(sim) = &self.sim else { return Ok(0.0) };
            return Ok(sim.particle_gain().get(i).copied().unwrap_or(0.0));
        }
        Ok(defaults[column - 1])
    }

    fn compute(&self, id: &str, index: Option<usize>) -> Result<f64, String> {
        let c = self.computes.iter().find(|c| c.id == id);
        let c = c.ok_or_else(|| format!("no compute with ID '{id}'"))?;
        if let Some(k) = index {
            return Err(format!(
                "compute {id} is a scalar: write c_{id}, not c_{id}[{k}]"
            ));
        }
        match c.style {
            ComputeStyle::ErotateSphere => {
                Ok(rotational_ke(self.parts(), self.group_mask(&c.group)?))
            }
            ComputeStyle::PropertyAtom(_) => Err(format!(
                "compute {id} (property/atom) is per-atom: use c_{id} in an atom-style variable (LIGGGHTS: Compute used in variable is not global)"
            )),
        }
    }

    fn group(&self, function: &str, args: &[String]) -> Result<f64, String> {
        let (g, rest) = args.split_first().ok_or("missing the group")?;
        let idx = self.members(g)?;
        let p = self.parts();
        let mass: f64 = idx.iter().map(|&i| p.mass[i]).sum();
        let need = |n: usize| -> Result<(), String> {
            if rest.len() == n {
                Ok(())
            } else {
                Err(format!("{function}() takes the group and {n} more argument(s); regions are not supported"))
            }
        };
        Ok(match function {
            "count" => {
                need(0)?;
                idx.len() as f64
            }
            "mass" => {
                need(0)?;
                mass
            }
            "ke" => {
                need(0)?;
                let m = self.group_mask(g)?;
                translational_ke(p, m)
            }
            "xcm" | "vcm" => {
                need(1)?;
                let k = dim(&rest[0])?;
                if mass == 0.0 {
                    return Ok(0.0);
                }
                let v = |i: usize| if function == "xcm" { p.position[i][k] } else { p.velocity[i][k] };
                idx.iter().map(|&i| p.mass[i] * v(i)).sum::<f64>() / mass
            }
            "fcm" => {
                need(1)?;
                let k = dim(&rest[0])?;
                idx.iter().map(|&i| p.force[i][k]).sum()
            }
            "bound" => {
                need(1)?;
                let (k, max) = match rest[0].as_str() {
                    "xmin" => (0, false),
                    "xmax" => (0, true),
                    "ymin" => (1, false),
                    "ymax" => (1, true),
                    "zmin" => (2, false),
                    "zmax" => (2, true),
                    w => return Err(format!("bound(): expected xmin, xmax, ymin, ymax, zmin or zmax, got '{w}'")),
                };
                let vals = idx.iter().map(|&i| p.position[i][k]);
                if max {
                    vals.fold(f64::NEG_INFINITY, f64::max)
                } else {
                    vals.fold(f64::INFINITY, f64::min)
                }
            }
            f => return Err(format!("group function {f}() is not supported (supported: count mass ke xcm vcm fcm bound)")),
        })
    }

    fn run_bounds(&self) -> Option<(u64, u64)> {
        self.run.map(|r| r.bounds)
    }
}

/// One field of a `custom/vtk` snapshot.
#[derive(Clone, Copy, Debug, PartialEq)]
enum VtkField {
    /// A column written on its own.
    Scalar(DumpColumn),
    /// A complete x/y/z triple, named as LIGGGHTS names it; the column is its x component.
    Vector(&'static str, DumpColumn),
}

/// The fields of a `custom/vtk` dump as LIGGGHTS writes them: each column once, in LIGGGHTS'
/// order ([`DumpColumn::vtk_rank`]), the positions left out (they are the points), and every
/// complete triple as one vector.
fn vtk_fields(cols: &[DumpColumn]) -> Vec<VtkField> {
    let mut cols: Vec<DumpColumn> = cols
        .iter()
        .copied()
        .filter(|c| !matches!(c, DumpColumn::X(_)))
        .collect();
    cols.sort_by_key(|c| c.vtk_rank());
    cols.dedup();
    let mut out = Vec::new();
    let mut k = 0;
    while k < cols.len() {
        let c = cols[k];
        if let Some(name) = c.vector_name() {
            if cols.get(k + 1) == Some(&c.component(1)) && cols.get(k + 2) == Some(&c.component(2))
            {
                out.push(VtkField::Vector(name, c));
                k += 3;
                continue;
            }
        }
        out.push(VtkField::Scalar(c));
        k += 1;
    }
    out
}

/// The triangles of the meshes a mesh dump writes, with each face's mesh index, velocity and
/// the force the particles exert on it.
#[derive(Default)]
struct MeshFaces {
    tris: Vec<[Vector3<f64>; 3]>,
    ids: Vec<usize>,
    vel: Vec<Vector3<f64>>,
    force: Vec<Vector3<f64>>,
}
