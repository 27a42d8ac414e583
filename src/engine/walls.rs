//! Walls: primitive planes and triangle meshes, their contact candidates (rebuilt with the
//! neighbour list) and per-contact histories.
//!
//! Geometry conventions: the contact normal points from the wall to the particle centre, the
//! overlap is δ = R − distance, and the wall's velocity enters the relative velocity. The
//! force a wall feels is minus the sum of the contact forces on the particles (LIGGGHTS
//! `fix mesh/surface/stress` `f_ID[1..3]`).
//!
//! Meshes are two-sided, as in LIGGGHTS: the overlap peaks at δ = R when a centre reaches the
//! plane and falls again beyond it, so a sphere squeezed that far is pushed on through. A flat
//! mesh can be made **one-sided** (`one_sided on` on the wall's model): a contact whose normal
//! points to the back of the mesh (the side its corners run clockwise from) is mirrored to the
//! front, normal reversed and overlap 2R − δ = R + distance. The mesh is then a solid
//! half-space: the force on a centre behind the plane keeps growing and pushes it back, up to
//! δ = 2R (the law's wall range; a sphere wholly behind the plane has no contact). Both engines
//! apply the same rule (the plugin in its normal model).

use nalgebra::Vector3;

use crate::law::ContactHistory;

use super::domain::Domain;
use super::error::EngineError;
use super::mesh::{closest_point_on_triangle, TriMesh};
use super::seams::{SeamRule, Seams};

/// A primitive plane wall (LIGGGHTS `fix wall/gran … primitive type T xplane|yplane|zplane POS`).
/// Particles on either side are repelled; one contact history per particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneWall {
    /// Normal axis: 0, 1, 2 for xplane, yplane, zplane.
    pub axis: usize,
    /// Position of the plane along the axis, m.
    pub position: f64,
    /// Wall (atom) type, selects the particle–wall law.
    pub wall_type: u32,
    /// Only particles in this group bitmask see the wall.
    pub group: u32,
}

/// A primitive cylinder wall (LIGGGHTS `fix wall/gran … primitive type T xcylinder|ycylinder|
/// zcylinder RADIUS C1 C2`): the mantle of an infinite cylinder. As in LIGGGHTS, particles on
/// either side are repelled (inside a die and around a rod alike); the gap is |ρ − RADIUS| with
/// ρ the centre's distance from the axis. Added with [`super::Simulation::add_cylinder`]; its
/// handle is a [`PlaneHandle`] (forces and contacts are queried as for planes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderWall {
    /// The axis: 0, 1, 2 for x, y, z.
    pub axis: usize,
    /// The radius of the mantle, m (> 0).
    pub radius: f64,
    /// C1, C2: the axis' coordinates in dimensions (axis+1)%3 and (axis+2)%3 (LIGGGHTS' order:
    /// y z for x, z x for y, x y for z), m.
    pub center: [f64; 2],
    /// Wall (atom) type, selects the particle–wall law.
    pub wall_type: u32,
    /// Only particles in this group bitmask see the wall.
    pub group: u32,
}

impl CylinderWall {
    /// The unit normal from the mantle to a centre at `x` and the centre's distance from the
    /// mantle (≥ 0). On the axis itself the normal is taken along dimension (axis+1)%3.
    pub fn normal_gap(&self, x: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let (a, b) = ((self.axis + 1) % 3, (self.axis + 2) % 3);
        let mut d = Vector3::zeros();
        d[a] = x[a] - self.center[0];
        d[b] = x[b] - self.center[1];
        let rho = d.norm();
        let radial = if rho > 0.0 {
            d / rho
        } else {
            let mut e = Vector3::zeros();
            e[a] = 1.0;
            e
        };
        if rho > self.radius {
            (radial, rho - self.radius)
        } else {
            (-radial, self.radius - rho)
        }
    }
}

/// Handle of a plane wall in a [`super::Simulation`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PlaneHandle(pub usize);

/// Handle of a mesh wall in a [`super::Simulation`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MeshHandle(pub usize);

/// Runtime state of a plane wall.
#[derive(Clone, Debug)]
pub(crate) struct PlaneState {
    /// For a cylinder: its axis, type and group (position unused).
    pub(crate) wall: PlaneWall,
    /// `Some` for a cylinder wall, whose shape this is.
    pub(crate) cylinder: Option<CylinderWall>,
    /// Particles within R + skin of the plane at the last build.
    pub(crate) candidates: Vec<u32>,
    /// Contact history per particle index.
    pub(crate) history: Vec<ContactHistory>,
    /// Force on the wall from the last evaluation, N.
    pub(crate) force: Vector3<f64>,
    /// Contacts in the last evaluation.
    pub(crate) contacts: usize,
}

impl PlaneState {
    pub(crate) fn new(wall: PlaneWall) -> PlaneState {
        PlaneState {
            wall,
            cylinder: None,
            candidates: Vec::new(),
            history: Vec::new(),
            force: Vector3::zeros(),
            contacts: 0,
        }
    }

    /// A cylinder wall's state.
    pub(crate) fn new_cylinder(c: CylinderWall) -> PlaneState {
        let mut s = PlaneState::new(PlaneWall {
            axis: c.axis,
            position: 0.0,
            wall_type: c.wall_type,
            group: c.group,
        });
        s.cylinder = Some(c);
        s
    }

    /// The unit normal from the wall to a centre at `x` and the centre's distance from the
    /// wall (≥ 0): the overlap of a sphere of radius R is R minus that distance.
    #[inline]
    pub(crate) fn normal_gap(&self, x: &Vector3<f64>) -> (Vector3<f64>, f64) {
        match &self.cylinder {
            Some(c) => c.normal_gap(x),
            None => {
                let dist = x[self.wall.axis] - self.wall.position;
                let mut n = Vector3::zeros();
                n[self.wall.axis] = if dist > 0.0 { 1.0 } else { -1.0 };
                (n, dist.abs())
            }
        }
    }

    pub(crate) fn build(
        &mut self,
        position: &[Vector3<f64>],
        radius: &[f64],
        group: &[u32],
        skin: f64,
    ) {
        self.history
            .resize(position.len(), ContactHistory::default());
        self.candidates.clear();
        for i in 0..position.len() {
            if group[i] & self.wall.group != 0 && self.normal_gap(&position[i]).1 < radius[i] + skin
            {
                self.candidates.push(i as u32);
            } else {
                // out of reach: the contact, if any, has ended
                self.history[i] = ContactHistory::default();
            }
        }
    }
}

/// One (particle, flat region) pair of a mesh within reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MeshEntry {
    pub(crate) region: u32,
    pub(crate) first: u32,
    pub(crate) end: u32,
}

/// A triangle of a region, seen from a periodic image of the particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MeshCandidate {
    pub(crate) triangle: u32,
    /// Image shift of the particle in box lengths.
    pub(crate) shift: [i8; 3],
}

/// Runtime state of a mesh wall.
#[derive(Clone, Debug)]
pub(crate) struct MeshState {
    pub(crate) wall_type: u32,
    pub(crate) group: u32,
    /// Current corners of each triangle, m (moved incrementally like LIGGGHTS' nodes).
    pub(crate) corners: Vec<[Vector3<f64>; 3]>,
    /// Flat region of each triangle.
    pub(crate) region_of: Vec<u32>,
    /// Unit normal of each region.
    pub(crate) region_normal: Vec<Vector3<f64>>,
    /// A triangle of each region whose first corner is the region's reference point.
    pub(crate) region_origin: Vec<u32>,
    /// (1e-12 × longest edge)², the tolerance for "exactly over an inner edge or vertex".
    pub(crate) on_face_tol_sq: Vec<f64>,
    /// Where regions meet (None for a mesh of separate flat regions): which of a sphere's
    /// region contacts count there ([`super::seams`]).
    pub(crate) seams: Option<Seams>,
    /// One-sided contact (`one_sided on`): a contact whose normal points to the back of the
    /// (flat) mesh is mirrored to its front side, with overlap 2R − δ.
    pub(crate) one_sided: bool,
    /// Velocity of the mesh in the current step (sum of its `move/mesh` fixes and its surface
    /// velocity), m/s.
    pub(crate) velocity: Vector3<f64>,
    /// `surface_vel`: the velocity of the surface along itself, m/s (the mesh does not move).
    pub(crate) surface_velocity: Vector3<f64>,
    /// Angular velocity of the mesh in the current step (`move/mesh rotate`), rad/s, about
    /// the axis through `pivot`: a contact at x sees the wall velocity
    /// `velocity + angular × (x − pivot)`.
    pub(crate) angular: Vector3<f64>,
    /// See `angular`, m.
    pub(crate) pivot: Vector3<f64>,
    /// Displacement since the last candidate build, m.
    pub(crate) moved: Vector3<f64>,
    /// The largest node displacement by rotations since the last candidate build, m (added to
    /// |moved| for the rebuild trigger).
    pub(crate) rotated: f64,
    /// Force on the mesh from the last evaluation, N.
    pub(crate) force: Vector3<f64>,
    /// The same force per triangle (each contact's force on the triangle of its closest
    /// point), N: LIGGGHTS `mesh/surface/stress`'s per-face force, for the mesh dumps.
    pub(crate) face_force: Vec<Vector3<f64>>,
    pub(crate) contacts: usize,
    /// Per particle index, its entries `row_start[i]..row_start[i + 1]`.
    pub(crate) row_start: Vec<u32>,
    pub(crate) entries: Vec<MeshEntry>,
    pub(crate) history: Vec<ContactHistory>,
    pub(crate) candidates: Vec<MeshCandidate>,
    /// Particles that have entries.
    pub(crate) active: Vec<u32>,
}

impl MeshState {
    pub(crate) fn new(
        mesh: &TriMesh,
        wall_type: u32,
        group: u32,
    ) -> Result<MeshState, EngineError> {
        if mesh.triangles.is_empty() {
            return Err(EngineError::Mesh("the mesh has no triangle".into()));
        }
        let corners = mesh.corners();
        let (region_of, count) = mesh.flat_regions()?;
        let mut region_origin = vec![u32::MAX; count];
        let mut region_normal = vec![Vector3::zeros(); count];
        for (t, &r) in region_of.iter().enumerate() {
            if region_origin[r as usize] == u32::MAX {
                region_origin[r as usize] = t as u32;
                let [a, b, c] = corners[t];
                region_normal[r as usize] = (b - a).cross(&(c - a)).normalize();
            }
        }
        let on_face_tol_sq = corners
            .iter()
            .map(|[a, b, c]| {
                let l = (b - a).norm().max((c - b).norm()).max((a - c).norm());
                (1e-12 * l) * (1e-12 * l)
            })
            .collect();
        let face_force = vec![Vector3::zeros(); corners.len()];
        let seams = Seams::new(mesh, &region_of, SeamRule::default());
        Ok(MeshState {
            wall_type,
            group,
            corners,
            region_of,
            region_normal,
            region_origin,
            on_face_tol_sq,
            seams,
            one_sided: false,
            velocity: Vector3::zeros(),
            surface_velocity: Vector3::zeros(),
            angular: Vector3::zeros(),
            pivot: Vector3::zeros(),
            moved: Vector3::zeros(),
            rotated: 0.0,
            force: Vector3::zeros(),
            face_force,
            contacts: 0,
            row_start: Vec::new(),
            entries: Vec::new(),
            history: Vec::new(),
            candidates: Vec::new(),
            active: Vec::new(),
        })
    }

    /// The unit normal of the front side of a flat mesh, the side its triangles face (corners
    /// counter-clockwise seen from it, the STL convention), or None when the triangles do not
    /// all face one direction (within 1e-10).
    pub(crate) fn front_normal(&self) -> Option<Vector3<f64>> {
        let n0 = self.region_normal[0];
        self.region_normal
            .iter()
            .all(|n| n.dot(&n0) >= 1.0 - 1e-10)
            .then_some(n0)
    }

    /// Translate every node by `dx` (LIGGGHTS `MultiNodeMesh::move` with an increment).
    pub(crate) fn translate(&mut self, dx: &Vector3<f64>) {
        for tri in &mut self.corners {
            for c in tri.iter_mut() {
                *c += dx;
            }
        }
        self.moved += dx;
    }

    /// Rotate every node by `angle` (rad) about the unit `axis` through `origin`, and the
    /// region normals with them (LIGGGHTS `MultiNodeMesh::rotate` with an increment).
    pub(crate) fn rotate(&mut self, origin: &Vector3<f64>, axis: &Vector3<f64>, angle: f64) {
        let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(*axis), angle);
        let mut largest = 0.0f64;
        for tri in &mut self.corners {
            for c in tri.iter_mut() {
                let new = origin + r * (*c - origin);
                largest = largest.max((new - *c).norm());
                *c = new;
            }
        }
        for n in &mut self.region_normal {
            *n = r * *n;
        }
        self.rotated += largest;
    }

    /// Rebuild the (particle, region) entries for the current positions; histories of entries
    /// that persist are kept (rows merged by region).
    pub(crate) fn build(
        &mut self,
        domain: &Domain,
        position: &[Vector3<f64>],
        radius: &[f64],
        group: &[u32],
        skin: f64,
        keep_history: bool,
    ) {
        let n = position.len();
        let rmax = radius.iter().copied().fold(0.0, f64::max);
        let reach = rmax + skin;
        let grid = TriangleGrid::new(&self.corners, reach);
        let per = domain.periodicity();
        let mut shifts: Vec<[i8; 3]> = vec![[0, 0, 0]];
        for k in 0..3 {
            if per.periodic[k] {
                let mut more = Vec::new();
                for s in &shifts {
                    for o in [-1i8, 1] {
                        let mut t = *s;
                        t[k] = o;
                        more.push(t);
                    }
                }
                shifts.extend(more);
            }
        }
        let old_row_start = std::mem::take(&mut self.row_start);
        let old_entries = std::mem::take(&mut self.entries);
        let old_history = std::mem::take(&mut self.history);
        let old_rows = if keep_history {
            old_row_start.len().saturating_sub(1)
        } else {
            0
        };
        self.candidates.clear();
        self.active.clear();
        self.row_start.push(0);
        let mut found: Vec<(u32, u32, [i8; 3])> = Vec::new();
        for i in 0..n {
            found.clear();
            if group[i] & self.group != 0 {
                let cut = radius[i] + skin;
                for s in &shifts {
                    let q = position[i]
                        + Vector3::new(
                            s[0] as f64 * per.length[0],
                            s[1] as f64 * per.length[1],
                            s[2] as f64 * per.length[2],
                        );
                    for &t in grid.query(&q) {
                        let [a, b, c] = &self.corners[t as usize];
                        let (cp, _) = closest_point_on_triangle(&q, a, b, c);
                        if (q - cp).norm_squared() < cut * cut {
                            found.push((self.region_of[t as usize], t, *s));
                        }
                    }
                }
            }
            found.sort_unstable();
            let (o0, o1) = if i < old_rows {
                (old_row_start[i] as usize, old_row_start[i + 1] as usize)
            } else {
                (0, 0)
            };
            let mut o = o0;
            let mut k = 0;
            while k < found.len() {
                let region = found[k].0;
                let first = self.candidates.len() as u32;
                while k < found.len() && found[k].0 == region {
                    self.candidates.push(MeshCandidate {
                        triangle: found[k].1,
                        shift: found[k].2,
                    });
                    k += 1;
                }
                while o < o1 && old_entries[o].region < region {
                    o += 1;
                }
                let h = if o < o1 && old_entries[o].region == region {
                    old_history[o]
                } else {
                    ContactHistory::default()
                };
                self.entries.push(MeshEntry {
                    region,
                    first,
                    end: self.candidates.len() as u32,
                });
                self.history.push(h);
            }
            if self.entries.len() as u32 > *self.row_start.last().unwrap() {
                self.active.push(i as u32);
            }
            self.row_start.push(self.entries.len() as u32);
        }
        self.moved = Vector3::zeros();
        self.rotated = 0.0;
    }
}

/// A uniform grid of triangle indices over the mesh's bounding box grown by the reach.
struct TriangleGrid {
    lo: Vector3<f64>,
    inv: f64,
    count: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleGrid {
    fn new(corners: &[[Vector3<f64>; 3]], reach: f64) -> TriangleGrid {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for t in corners {
            for c in t {
                lo = lo.inf(c);
                hi = hi.sup(c);
            }
        }
        lo -= Vector3::repeat(reach);
        hi += Vector3::repeat(reach);
        let ext = hi - lo;
        let cell = (2.0 * reach).max(ext.max() / 64.0);
        let count = [0, 1, 2].map(|k| ((ext[k] / cell).ceil() as usize).max(1));
        let inv = 1.0 / cell;
        let cells = count[0] * count[1] * count[2];
        let range = |t: &[Vector3<f64>; 3], k: usize| {
            let a = t.iter().map(|c| c[k]).fold(f64::INFINITY, f64::min) - reach;
            let b = t.iter().map(|c| c[k]).fold(f64::NEG_INFINITY, f64::max) + reach;
            let c0 = (((a - lo[k]) * inv).floor().max(0.0) as usize).min(count[k] - 1);
            let c1 = (((b - lo[k]) * inv).floor().max(0.0) as usize).min(count[k] - 1);
            (c0, c1)
        };
        let mut start = vec![0u32; cells + 1];
        let pass = |fill: &mut dyn FnMut(usize, u32)| {
            for (t, tri) in corners.iter().enumerate() {
                let (x0, x1) = range(tri, 0);
                let (y0, y1) = range(tri, 1);
                let (z0, z1) = range(tri, 2);
                for z in z0..=z1 {
                    for y in y0..=y1 {
                        for x in x0..=x1 {
                            fill((z * count[1] + y) * count[0] + x, t as u32);
                        }
                    }
                }
            }
        };
        pass(&mut |c, _| start[c + 1] += 1);
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut items = vec![0u32; start[cells] as usize];
        let mut fill = start.clone();
        pass(&mut |c, t| {
            items[fill[c] as usize] = t;
            fill[c] += 1;
        });
        TriangleGrid {
            lo,
            inv,
            count,
            start,
            items,
        }
    }

    /// Triangles whose grown bounding box may contain `q` (none if `q` is outside the grid).
    fn query(&self, q: &Vector3<f64>) -> &[u32] {
        let mut c = [0usize; 3];
        for k in 0..3 {
            let f = (q[k] - self.lo[k]) * self.inv;
            if !(f >= 0.0 && f < self.count[k] as f64) {
                return &[];
            }
            c[k] = f as usize;
        }
        let cell = (c[2] * self.count[1] + c[1]) * self.count[0] + c[0];
        &self.items[self.start[cell] as usize..self.start[cell + 1] as usize]
    }
}
