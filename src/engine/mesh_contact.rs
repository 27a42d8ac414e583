//! The geometry of sphere–mesh contacts: a sphere's contact with one flat region of a mesh,
//! and its contacts with all regions in reach, seams counted once ([`super::seams`]). Used by
//! the force evaluation, the consistent sweeps and the stiffness query alike.

use nalgebra::Vector3;

use super::domain::Periodicity;
use super::mesh::{closest_point_on_triangle, TriFeature};
use super::seams::{Feature, SeamContact};
use super::walls::{MeshEntry, MeshState};

/// The contact of a sphere (centre `xi`, radius `ri`) with one flat region of a mesh: the
/// closest of the region's candidate triangles over all listed periodic images. Over the
/// region's interior (including exactly over an inner edge or vertex) the normal is the
/// region's plane normal and the distance the perpendicular one.
pub(crate) struct RegionContact {
    /// Unit normal from the wall to the centre.
    pub(crate) normal: Vector3<f64>,
    /// δ = R − distance > 0, m (R + distance, up to 2R, behind a one-sided mesh).
    pub(crate) overlap: f64,
    /// The triangle of the closest point.
    pub(crate) triangle: u32,
    /// Where the closest point lies (a seam or the face; [`super::seams`]; always `Face` on a
    /// mesh without seams).
    pub(crate) feature: Feature,
}

#[inline(always)]
pub(crate) fn region_contact(
    mesh: &MeshState,
    entry: &MeshEntry,
    xi: &Vector3<f64>,
    ri: f64,
    per: &Periodicity,
) -> Option<RegionContact> {
    let nr = mesh.region_normal[entry.region as usize];
    let origin = mesh.corners[mesh.region_origin[entry.region as usize] as usize][0];
    let mut best_sq = f64::INFINITY;
    let mut best = Vector3::zeros();
    let mut best_h = f64::NAN; // set when the best point is over the region's interior
    let mut best_tri = 0u32;
    let mut best_at = TriFeature::Face;
    for cand in &mesh.candidates[entry.first as usize..entry.end as usize] {
        let s = cand.shift;
        let q = if s == [0, 0, 0] {
            *xi
        } else {
            xi + Vector3::new(
                s[0] as f64 * per.length[0],
                s[1] as f64 * per.length[1],
                s[2] as f64 * per.length[2],
            )
        };
        let t = cand.triangle as usize;
        let [a, b, c] = &mesh.corners[t];
        let (cp, at) = closest_point_on_triangle(&q, a, b, c);
        let h = nr.dot(&(q - origin));
        if at == TriFeature::Face || (cp - (q - nr * h)).norm_squared() <= mesh.on_face_tol_sq[t] {
            if h * h < best_sq {
                best_sq = h * h;
                best_h = h;
                best_tri = cand.triangle;
            }
        } else {
            let d = q - cp;
            let dsq = d.norm_squared();
            if dsq < best_sq {
                best_sq = dsq;
                best = d;
                best_h = f64::NAN;
                best_tri = cand.triangle;
                best_at = at;
            }
        }
    }
    if !(best_sq < ri * ri) {
        return None;
    }
    let feature = match &mesh.seams {
        Some(seams) if best_h.is_nan() => seams.feature(best_tri, best_at),
        _ => Feature::Face,
    };
    let (normal, overlap) = if best_h.is_nan() {
        let dist = best_sq.sqrt();
        let n = best * (1.0 / dist);
        if mesh.one_sided && n.dot(&nr) < 0.0 {
            // behind a one-sided mesh: mirrored to its front (module docs of `super::walls`)
            (-n, ri + dist)
        } else {
            (n, ri - dist)
        }
    } else if best_h > 0.0 || mesh.one_sided {
        (nr, ri - best_h)
    } else {
        (-nr, ri + best_h)
    };
    Some(RegionContact {
        normal,
        overlap,
        triangle: best_tri,
        feature,
    })
}

/// The region contacts of particle `i` (centre `xi`, radius `ri`) with `mesh` into `found`,
/// one per entry of its row: None where there is no contact, or where the contact lies on a
/// seam and does not count ([`super::seams`]). `at_seams` is scratch space.
pub(crate) fn particle_mesh_contacts(
    mesh: &MeshState,
    i: usize,
    xi: &Vector3<f64>,
    ri: f64,
    per: &Periodicity,
    found: &mut Vec<Option<RegionContact>>,
    at_seams: &mut Vec<SeamContact>,
) {
    let entries = &mesh.entries[mesh.row_start[i] as usize..mesh.row_start[i + 1] as usize];
    found.clear();
    found.extend(
        entries
            .iter()
            .map(|entry| region_contact(mesh, entry, xi, ri, per)),
    );
    let Some(seams) = &mesh.seams else {
        return;
    };
    if !found
        .iter()
        .any(|c| c.as_ref().is_some_and(|c| c.feature != Feature::Face))
    {
        return;
    }
    at_seams.clear();
    at_seams.extend(found.iter().zip(entries).filter_map(|(c, entry)| {
        c.as_ref().map(|c| SeamContact {
            region: entry.region,
            feature: c.feature,
            triangle: c.triangle,
            normal: c.normal,
        })
    }));
    for (k, c) in found.iter_mut().filter(|c| c.is_some()).enumerate() {
        if !seams.keep(at_seams, k, &mesh.corners) {
            *c = None;
        }
    }
}
