//! Seams of a mesh: the edges and vertices where two or more flat regions meet, and which of
//! a sphere's region contacts count there.
//!
//! The engine counts one contact per sphere and flat region (module docs of [`super::mesh`]).
//! Where regions meet at an angle, a sphere near the seam can find its closest point of two or
//! more regions on the seam itself: at a convex edge, the edge is the closest point of both
//! regions; near a vertex of a curved surface (a bucket, a drum, a sphere made of triangles)
//! every triangle around the vertex reports that vertex. Counted per region, the same touch
//! would push two, three or six times. A region contact whose closest point lies on a seam is
//! therefore dropped where it repeats a nearer contact across a *convex* seam, i.e. where its
//! triangle lies behind the other contact's plane as seen from the sphere:
//!
//! - a region sharing the seam has a face contact (the sphere lies over that face, whose plane
//!   is nearer than the seam: at a convex edge the face contact alone is the touch);
//! - for a vertex: a region around it has an edge contact on an edge ending there (that edge's
//!   closest point is at least as near as its end);
//! - and whatever the angle, a region with a lower number reports the same seam point (the
//!   same contact twice: one for the edge or vertex, whichever regions meet there).
//!
//! Across a *concave* seam (the sphere in a crease) the seam contact is a second, real
//! penetration into the other face near the crease, and counts.
//!
//! Face contacts always count: a sphere in a concave corner over the faces of two regions
//! touches both (a die's wall and floor). A mesh without seams (a flat plate, two separate
//! plates) is not affected at all.
//!
//! [`SeamRule::Liggghts`] counts instead as LIGGGHTS' per-triangle "active" edges and corners
//! do: each seam belongs to one of its triangles (the highest-numbered), and a seam contact
//! counts only in that triangle's region, even next to a face contact of another region
//! (docs/meshes.md, with the figures of LIGGGHTS' example movingMeshGran).

use std::collections::HashMap;

use nalgebra::Vector3;

use super::mesh::{TriFeature, TriMesh};

/// Where a region contact's closest point lies, in mesh-wide numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Feature {
    /// Over the region's face (including exactly over an inner edge or vertex).
    Face,
    /// On mesh edge k (see [`Seams::edge_vertices`]).
    Edge(u32),
    /// At mesh vertex k.
    Vertex(u32),
}

/// One region contact of a sphere, as the seam rule sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SeamContact {
    /// The region.
    pub(crate) region: u32,
    /// Where its closest point lies.
    pub(crate) feature: Feature,
    /// The triangle of the closest point.
    pub(crate) triangle: u32,
    /// Unit normal from the wall to the sphere's centre.
    pub(crate) normal: Vector3<f64>,
}

/// The seams of a mesh (see the module docs).
#[derive(Clone, Debug)]
pub(crate) struct Seams {
    /// Mesh vertex of each triangle's corners.
    tri_vertex: Vec<[u32; 3]>,
    /// Mesh edge of each triangle's edges (edge k from corner k to corner (k + 1) % 3).
    tri_edge: Vec<[u32; 3]>,
    /// The two vertices of each mesh edge.
    edge_vertices: Vec<[u32; 2]>,
    /// The regions that share each edge (sorted, each once).
    edge_regions: Vec<Vec<u32>>,
    /// The regions that share each vertex (sorted, each once).
    vertex_regions: Vec<Vec<u32>>,
    /// Region of each triangle.
    tri_region: Vec<u32>,
    /// LIGGGHTS' owner of each edge: the highest-numbered triangle sharing it.
    edge_owner: Vec<u32>,
    /// LIGGGHTS' owner of each vertex: the highest-numbered triangle around it, None where
    /// two of its edges are colinear or none of its edges is active.
    vertex_owner: Vec<Option<u32>>,
    /// Which contacts count at a seam.
    rule: SeamRule,
}

/// Which of a sphere's region contacts count where regions of a mesh meet (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SeamRule {
    /// A seam contact counts unless it repeats a nearer contact across a convex seam, and the
    /// same seam point once (the default: a rigid surface touched once, whatever the order of
    /// its triangles).
    #[default]
    Once,
    /// LIGGGHTS' active edges and corners: each seam edge belongs to the highest-numbered of
    /// its two triangles, each seam vertex to the highest-numbered triangle around it (none
    /// where two of its edges are colinear or none of its edges is active), and a seam
    /// contact counts only in the region of that owner, also next to a face contact of
    /// another region. The count then depends on the triangles' order in the file.
    Liggghts,
}

impl Seams {
    /// The seams of `mesh` whose triangles lie in the regions `region_of`; None when no edge
    /// or vertex is shared by two regions (then every region contact counts).
    pub(crate) fn new(mesh: &TriMesh, region_of: &[u32], rule: SeamRule) -> Option<Seams> {
        let mut vertex_regions: Vec<Vec<u32>> = vec![Vec::new(); mesh.vertices.len()];
        let mut edge_index: HashMap<[u32; 2], u32> = HashMap::new();
        let mut edge_vertices: Vec<[u32; 2]> = Vec::new();
        let mut edge_regions: Vec<Vec<u32>> = Vec::new();
        let mut tri_edge = Vec::with_capacity(mesh.triangles.len());
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let r = region_of[t];
            let mut edges = [0u32; 3];
            for k in 0..3 {
                vertex_regions[tri[k] as usize].push(r);
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let key = [a.min(b), a.max(b)];
                let e = *edge_index.entry(key).or_insert_with(|| {
                    edge_vertices.push(key);
                    edge_regions.push(Vec::new());
                    (edge_vertices.len() - 1) as u32
                });
                edge_regions[e as usize].push(r);
                edges[k] = e;
            }
            tri_edge.push(edges);
        }
        let mut shared = false;
        for list in vertex_regions.iter_mut().chain(edge_regions.iter_mut()) {
            list.sort_unstable();
            list.dedup();
            shared |= list.len() > 1;
        }
        let mut edge_owner = vec![0u32; edge_vertices.len()];
        let mut edge_count = vec![0u32; edge_vertices.len()];
        let mut vertex_max = vec![0u32; mesh.vertices.len()];
        for (t, edges) in tri_edge.iter().enumerate() {
            for &e in edges {
                edge_owner[e as usize] = edge_owner[e as usize].max(t as u32);
                edge_count[e as usize] += 1;
            }
            for &v in &mesh.triangles[t] {
                vertex_max[v as usize] = vertex_max[v as usize].max(t as u32);
            }
        }
        // LIGGGHTS: an edge is active (for its owner) where two regions meet or at the mesh's
        // border; inside a flat region it is not
        let active = |e: u32| edge_count[e as usize] == 1 || edge_regions[e as usize].len() > 1;
        let mut any_active = vec![false; mesh.vertices.len()];
        let mut dirs: Vec<Vec<(Vector3<f64>, u32)>> = vec![Vec::new(); mesh.vertices.len()];
        for (t, tri) in mesh.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let e = tri_edge[t][k];
                if active(e) && edge_owner[e as usize] == t as u32 {
                    any_active[a as usize] = true;
                    any_active[b as usize] = true;
                }
                let d = (mesh.vertices[b as usize] - mesh.vertices[a as usize]).normalize();
                dirs[a as usize].push((d, b));
                dirs[b as usize].push((-d, a));
            }
        }
        let vertex_owner = (0..mesh.vertices.len())
            .map(|v| {
                let list = &dirs[v];
                let colinear = list.iter().enumerate().any(|(i, (d, end))| {
                    list[i + 1..]
                        .iter()
                        .any(|(w, end2)| end != end2 && d.dot(w).abs() > 1.0 - 1e-5)
                });
                (!colinear && any_active[v]).then_some(vertex_max[v])
            })
            .collect();
        shared.then(|| Seams {
            tri_vertex: mesh.triangles.clone(),
            tri_edge,
            edge_vertices,
            edge_regions,
            vertex_regions,
            tri_region: region_of.to_vec(),
            edge_owner,
            vertex_owner,
            rule,
        })
    }

    /// Count seam contacts by `rule` from now on.
    pub(crate) fn set_rule(&mut self, rule: SeamRule) {
        self.rule = rule;
    }

    /// The mesh-wide feature of a closest point on triangle `triangle`.
    pub(crate) fn feature(&self, triangle: u32, at: TriFeature) -> Feature {
        let t = triangle as usize;
        match at {
            TriFeature::Face => Feature::Face,
            TriFeature::Edge(k) => Feature::Edge(self.tri_edge[t][k as usize]),
            TriFeature::Vertex(k) => Feature::Vertex(self.tri_vertex[t][k as usize]),
        }
    }

    /// Whether contact `k` of one sphere's region contacts counts (module docs); `corners`
    /// are the mesh's current triangle corners.
    pub(crate) fn keep(
        &self,
        contacts: &[SeamContact],
        k: usize,
        corners: &[[Vector3<f64>; 3]],
    ) -> bool {
        let c = contacts[k];
        let t = c.triangle as usize;
        if self.rule == SeamRule::Liggghts {
            let owner = match c.feature {
                Feature::Face => return true,
                Feature::Edge(e) => Some(self.edge_owner[e as usize]),
                Feature::Vertex(v) => self.vertex_owner[v as usize],
            };
            return owner.is_some_and(|o| self.tri_region[o as usize] == c.region);
        }
        // a vertex of the seam (on the plane or edge of every region sharing it), and whether
        // c's triangle lies behind the plane through it normal to another contact's normal
        let seam_vertex = match c.feature {
            Feature::Face => return true,
            Feature::Edge(e) => self.edge_vertices[e as usize][0],
            Feature::Vertex(v) => v,
        };
        let Some(corner) = self.tri_vertex[t].iter().position(|&v| v == seam_vertex) else {
            return true;
        };
        let [a, b, d] = &corners[t];
        let off_seam = (a + b + d) / 3.0 - corners[t][corner];
        let convex = |other: &SeamContact| off_seam.dot(&other.normal) < 0.0;
        let sharing = match c.feature {
            Feature::Edge(e) => &self.edge_regions[e as usize],
            _ => &self.vertex_regions[seam_vertex as usize],
        };
        !contacts.iter().enumerate().any(|(j, other)| {
            j != k
                && other.region != c.region
                && sharing.binary_search(&other.region).is_ok()
                && match (c.feature, other.feature) {
                    (mine, theirs) if mine == theirs => other.region < c.region,
                    (_, Feature::Face) => convex(other),
                    (Feature::Vertex(v), Feature::Edge(e)) => {
                        self.edge_vertices[e as usize].contains(&v) && convex(other)
                    }
                    _ => false,
                }
        })
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;

    /// Four triangles of a square pyramid's mantle around the apex (0, 0, 1): four regions
    /// meeting at the apex, each pair of neighbours at a convex edge.
    fn pyramid() -> (TriMesh, Vec<u32>) {
        let apex = Vector3::new(0.0, 0.0, 1.0);
        let base = [
            Vector3::new(1.0, -1.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(-1.0, 1.0, 0.0),
            Vector3::new(-1.0, -1.0, 0.0),
        ];
        let corners: Vec<[Vector3<f64>; 3]> =
            (0..4).map(|k| [base[k], base[(k + 1) % 4], apex]).collect();
        let mesh = TriMesh::from_corners(&corners);
        let (region, count) = mesh.flat_regions().unwrap();
        assert_eq!(count, 4);
        (mesh, region)
    }

    #[test]
    fn a_flat_plate_has_no_seams() {
        let plate = TriMesh::grid(2, 0.0, [0.0, 0.0], [1.0, 1.0], 3, 3);
        let (region, _) = plate.flat_regions().unwrap();
        assert!(Seams::new(&plate, &region, SeamRule::Once).is_none());
    }

    fn contact(region: u32, feature: Feature, triangle: u32, normal: [f64; 3]) -> SeamContact {
        SeamContact {
            region,
            feature,
            triangle,
            normal: Vector3::from(normal).normalize(),
        }
    }

    fn kept(seams: &Seams, mesh: &TriMesh, contacts: &[SeamContact]) -> Vec<bool> {
        let corners = mesh.corners();
        (0..contacts.len())
            .map(|k| seams.keep(contacts, k, &corners))
            .collect()
    }

    #[test]
    fn the_apex_counts_once_and_an_edge_once() {
        let (mesh, region) = pyramid();
        let seams = Seams::new(&mesh, &region, SeamRule::Once).unwrap();
        let apex = mesh.vertices.iter().position(|v| v.z == 1.0).unwrap() as u32;
        let up = [0.0, 0.0, 1.0];
        // every region reports the apex: only the lowest-numbered one counts
        let at_apex: Vec<SeamContact> = (0..4)
            .map(|r| contact(r, Feature::Vertex(apex), r, up))
            .collect();
        assert_eq!(kept(&seams, &mesh, &at_apex), [true, false, false, false]);
        // regions 0 and 1 share an edge: one contact for it; the apex contacts of the others
        // lie behind the edge contact's plane (convex) and go
        let shared = seams.tri_edge[0]
            .iter()
            .copied()
            .find(|e| seams.tri_edge[1].contains(e))
            .unwrap();
        let over_edge = [1.0, 1.0, 1.0];
        let contacts = [
            contact(0, Feature::Edge(shared), 0, over_edge),
            contact(1, Feature::Edge(shared), 1, over_edge),
            contact(2, Feature::Vertex(apex), 2, over_edge),
            contact(3, Feature::Vertex(apex), 3, over_edge),
        ];
        assert_eq!(kept(&seams, &mesh, &contacts), [true, false, false, false]);
        // over the face of region 2 (the face through (-1, 1, 0), (-1, -1, 0) and the apex,
        // normal (-1, 0, 1)/√2): its neighbours' seam contacts go, a face contact stays
        let face2 = [-1.0, 0.0, 1.0];
        let contacts = [
            contact(1, Feature::Edge(seams.tri_edge[1][1]), 1, face2),
            contact(2, Feature::Face, 2, face2),
            contact(3, Feature::Vertex(apex), 3, face2),
            contact(0, Feature::Face, 0, [1.0, 0.0, 1.0]),
        ];
        assert_eq!(kept(&seams, &mesh, &contacts), [false, true, false, true]);
    }

    #[test]
    fn across_a_concave_seam_both_count() {
        // the pyramid seen from inside (a funnel): a centre under the face of region 1 (the
        // +y face) whose closest point of region 2 (the -x face) is their common edge — a
        // second penetration, kept
        let (mesh, region) = pyramid();
        let seams = Seams::new(&mesh, &region, SeamRule::Once).unwrap();
        let shared = seams.tri_edge[1][1];
        assert!(seams.tri_edge[2].contains(&shared));
        let contacts = [
            contact(1, Feature::Face, 1, [0.0, -1.0, -1.0]),
            contact(2, Feature::Edge(shared), 2, [1.0, -1.0, -1.0]),
        ];
        assert_eq!(kept(&seams, &mesh, &contacts), [true, true]);
        // the same two seen from above (convex): the edge contact goes
        let contacts = [
            contact(1, Feature::Face, 1, [0.0, 1.0, 1.0]),
            contact(2, Feature::Edge(shared), 2, [-1.0, 1.0, 1.0]),
        ];
        assert_eq!(kept(&seams, &mesh, &contacts), [true, false]);
    }

    #[test]
    fn a_seam_contact_away_from_the_other_regions_counts() {
        let (mesh, region) = pyramid();
        let seams = Seams::new(&mesh, &region, SeamRule::Once).unwrap();
        // a base corner of region 0 is not shared with region 2 (opposite face): both count
        let corner = seams.tri_vertex[0][0];
        assert!(!seams.vertex_regions[corner as usize].contains(&2));
        let contacts = [
            contact(0, Feature::Vertex(corner), 0, [1.0, -1.0, 0.0]),
            contact(2, Feature::Face, 2, [-1.0, 0.0, 1.0]),
        ];
        assert_eq!(kept(&seams, &mesh, &contacts), [true, true]);
    }
}
