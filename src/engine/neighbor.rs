//! Binned half neighbour list with skin (LAMMPS `neighbor … bin`, `neigh_modify check yes`),
//! and the per-pair contact history carried across rebuilds.
//!
//! Rows are per particle index i and hold the partners j > i within R_i + R_j + skin, sorted
//! by j. The history of pair (i, j) lives next to its list entry; at a rebuild the old and new
//! rows of i are merged by j, so a contact keeps its history in O(1) per entry and no
//! partner is ever searched.

use nalgebra::Vector3;

use crate::law::{ContactConstants, ContactHistory};

use super::domain::Domain;

/// Neighbour-list settings (LIGGGHTS `neighbor SKIN bin`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NeighborSettings {
    /// Skin distance added to R_i + R_j, m. The list is rebuilt when a particle (or a mesh) has
    /// moved more than half of it since the last build.
    pub skin: f64,
}

/// A uniform grid of bins over the box with a counting-sort of particle indices.
#[derive(Clone, Debug, Default)]
pub(crate) struct Bins {
    lo: [f64; 3],
    inv_size: [f64; 3],
    pub(crate) count: [usize; 3],
    periodic: [bool; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Bins {
    /// Sort `positions` into bins of edge at least `min_size` (m) covering `domain`.
    pub(crate) fn build(domain: &Domain, min_size: f64, positions: &[Vector3<f64>]) -> Bins {
        let l = domain.length();
        let mut count = [1usize; 3];
        for k in 0..3 {
            // at most 1024 bins per dimension keeps the grid small for tiny particles
            let n = ((l[k] / min_size).floor() as usize).clamp(1, 1024);
            count[k] = n;
        }
        // The grid's memory is set by the box and the skin, which a deck may set far apart
        // (a 2 km box with a 20 um skin asks for 1024³ bins, 4 GB): at most 2 bins per
        // particle (and at least 2²¹, 8 MB) are kept, by taking bins larger than asked, which only
        // puts more particles in a bin.
        let most = (2 * positions.len()).clamp(1 << 21, 1 << 24) as f64;
        let total = (count[0] * count[1] * count[2]) as f64;
        if total > most {
            let f = (most / total).cbrt();
            for c in &mut count {
                *c = ((*c as f64 * f).floor() as usize).max(1);
            }
        }
        let inv_size = [0, 1, 2].map(|k| count[k] as f64 / l[k]);
        let mut bins = Bins {
            lo: [domain.lo.x, domain.lo.y, domain.lo.z],
            inv_size,
            count,
            periodic: domain.periodic,
            start: vec![0; count[0] * count[1] * count[2] + 1],
            items: vec![0; positions.len()],
        };
        let cell: Vec<usize> = positions.iter().map(|x| bins.cell_of(x)).collect();
        for &c in &cell {
            bins.start[c + 1] += 1;
        }
        for c in 0..bins.start.len() - 1 {
            bins.start[c + 1] += bins.start[c];
        }
        let mut fill = bins.start.clone();
        for (i, &c) in cell.iter().enumerate() {
            bins.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        bins
    }

    /// Bin coordinates of a point (clamped to the grid).
    #[inline]
    pub(crate) fn coords(&self, x: &Vector3<f64>) -> [usize; 3] {
        let mut c = [0usize; 3];
        for k in 0..3 {
            let f = ((x[k] - self.lo[k]) * self.inv_size[k]).floor();
            c[k] = if f <= 0.0 {
                0
            } else {
                (f as usize).min(self.count[k] - 1)
            };
        }
        c
    }

    #[inline]
    fn cell_of(&self, x: &Vector3<f64>) -> usize {
        let c = self.coords(x);
        self.flat(c)
    }

    #[inline]
    fn flat(&self, c: [usize; 3]) -> usize {
        (c[2] * self.count[1] + c[1]) * self.count[0] + c[0]
    }

    /// The distinct bins that may hold a point within `reach` (m) of `x`: the bins whose box is
    /// within `reach` of `x` (periodic images where periodic; a point outside the grid counts at
    /// the nearest point of the grid, as [`Bins::coords`] puts it in the nearest bin).
    pub(crate) fn stencil(&self, x: &Vector3<f64>, reach: f64, out: &mut Vec<usize>) {
        out.clear();
        // (a margin for the round-off of the bins' bounds: a bin too many costs nothing)
        let reach = reach * (1.0 + 1e-9);
        let c = self.coords(x);
        // per dimension: the distinct bins and the least gap from x to any of their images
        let mut per_dim: [Vec<(usize, f64)>; 3] = Default::default();
        for k in 0..3 {
            let n = self.count[k] as isize;
            let size = 1.0 / self.inv_size[k];
            let hi = self.lo[k] + n as f64 * size;
            let xk = x[k].clamp(self.lo[k], hi);
            let m = (reach * self.inv_size[k]).floor().min(n as f64) as isize + 1;
            let list = &mut per_dim[k];
            for off in -m..=m {
                let v = c[k] as isize + off;
                let (a, b) = (
                    self.lo[k] + v as f64 * size,
                    self.lo[k] + (v + 1) as f64 * size,
                );
                let gap = (a - xk).max(xk - b).max(0.0);
                if gap > reach {
                    continue;
                }
                let w = if self.periodic[k] {
                    v.rem_euclid(n)
                } else if v < 0 || v >= n {
                    continue;
                } else {
                    v
                } as usize;
                match list.iter_mut().find(|(u, _)| *u == w) {
                    Some(e) => e.1 = e.1.min(gap),
                    None => list.push((w, gap)),
                }
            }
        }
        let reach_sq = reach * reach;
        for &(z, gz) in &per_dim[2] {
            for &(y, gy) in &per_dim[1] {
                let gyz = gz * gz + gy * gy;
                if gyz > reach_sq {
                    continue;
                }
                for &(x, gx) in &per_dim[0] {
                    if gyz + gx * gx <= reach_sq {
                        out.push(self.flat([x, y, z]));
                    }
                }
            }
        }
    }

    /// Particle indices in bin `cell`.
    #[inline]
    pub(crate) fn items(&self, cell: usize) -> &[u32] {
        &self.items[self.start[cell] as usize..self.start[cell + 1] as usize]
    }
}

/// The bin edge of the list's grid for the largest pair cutoff `cutoff` (2·R_max + skin) and
/// `n` particles: a third of the cutoff, or the edge of a cube of two particles' share of the
/// box if that is larger (monodisperse packings: bins of the cutoff, as LAMMPS), but not more
/// than the cutoff. With spheres of many sizes the cutoff is set by the largest, and bins of
/// its size hold tens of small spheres; the finer grid, with each sphere visiting only the bins
/// within its own reach ([`Bins::stencil`]), tests a few times fewer candidates. The rows
/// are the same whatever the grid (each is sorted by partner).
fn bin_size(domain: &Domain, cutoff: f64, n: usize) -> f64 {
    let l = domain.length();
    let share = (2.0 * l.x * l.y * l.z / n.max(1) as f64).cbrt();
    (cutoff / 3.0).max(share).min(cutoff)
}

/// The 27 image shifts by code (x + 3y + 9z with 0, 1, 2 for −L, 0, +L): subtracting
/// `table[code]` from x_i − x_j gives the minimum image; code 13 is no shift.
pub(crate) fn image_table(per: &super::domain::Periodicity) -> [Vector3<f64>; 27] {
    std::array::from_fn(|code| {
        let mut v = Vector3::zeros();
        let mut c = code;
        for k in 0..3 {
            v[k] = (c % 3) as f64 - 1.0;
            c /= 3;
        }
        // raw d > L/2 (code 2) needs d − L; raw d < −L/2 (code 0) needs d + L
        Vector3::new(
            v.x * per.length[0],
            v.y * per.length[1],
            v.z * per.length[2],
        )
    })
}

/// Pair rows in compressed form with one history per entry.
#[derive(Clone, Debug, Default)]
pub(crate) struct PairList {
    /// Row of particle i is `row_start[i]..row_start[i + 1]`.
    pub(crate) row_start: Vec<u32>,
    /// Partner index j (> i) of each entry.
    pub(crate) partner: Vec<u32>,
    /// Periodic image of each entry: d = x_i − x_j − image_shift(code) is the minimum image
    /// (fixed at the build, valid while nothing moved more than skin/2).
    pub(crate) image: Vec<u8>,
    /// Contact history of each entry.
    pub(crate) history: Vec<ContactHistory>,
    /// Per-contact law constants of each entry (they depend only on the two particles).
    pub(crate) constants: Vec<ContactConstants>,
}

impl PairList {
    pub(crate) fn rows(&self) -> usize {
        self.row_start.len().saturating_sub(1)
    }

    /// Empty the list, its arrays' capacity kept, ready for rows to be pushed (the first row
    /// starts at entry 0).
    pub(crate) fn clear(&mut self) {
        self.row_start.clear();
        self.partner.clear();
        self.image.clear();
        self.history.clear();
        self.constants.clear();
        self.row_start.push(0);
    }
}

/// The neighbour list and what it needs to decide on rebuilds.
#[derive(Clone, Debug, Default)]
pub(crate) struct NeighborList {
    pub(crate) skin: f64,
    pub(crate) pairs: PairList,
    spare: PairList,
    /// Positions at the last build.
    pub(crate) built_at: Vec<Vector3<f64>>,
    /// The particle bins of the last build (reused by the wall candidate search).
    pub(crate) bins: Bins,
    /// Number of builds so far.
    pub(crate) builds: u64,
    row: Vec<u32>,
    stencil: Vec<usize>,
}

impl NeighborList {
    pub(crate) fn new(skin: f64) -> NeighborList {
        NeighborList {
            skin,
            ..NeighborList::default()
        }
    }

    /// (skin/2)², the squared displacement that triggers a rebuild.
    pub(crate) fn trigger_sq(&self) -> f64 {
        0.25 * self.skin * self.skin
    }

    /// Rebuild the list for the current positions (already wrapped into the box). Histories of
    /// pairs present before and after are kept; `keep_history = false` drops all of them.
    pub(crate) fn build(
        &mut self,
        domain: &Domain,
        position: &[Vector3<f64>],
        radius: &[f64],
        keep_history: bool,
        constants: impl Fn(usize, usize) -> ContactConstants,
    ) {
        let n = position.len();
        let rmax = radius.iter().copied().fold(0.0, f64::max);
        let skin = self.skin;
        self.bins = Bins::build(domain, bin_size(domain, 2.0 * rmax + skin, n), position);
        let per = domain.periodicity();
        std::mem::swap(&mut self.pairs, &mut self.spare);
        let old = &self.spare;
        let old_rows = if keep_history { old.rows() } else { 0 };
        let new = &mut self.pairs;
        new.clear();
        let row = &mut self.row;
        let stencil = &mut self.stencil;
        for i in 0..n {
            let xi = position[i];
            let ri = radius[i];
            row.clear();
            // (every partner j is within R_i + R_j + skin <= R_i + R_max + skin)
            self.bins.stencil(&xi, ri + rmax + skin, stencil);
            for &cell in stencil.iter() {
                for &j in self.bins.items(cell) {
                    if (j as usize) <= i {
                        continue;
                    }
                    let mut d = xi - position[j as usize];
                    per.minimum_image(&mut d);
                    let cut = ri + radius[j as usize] + skin;
                    if d.norm_squared() < cut * cut {
                        row.push(j);
                    }
                }
            }
            row.sort_unstable();
            // carry the history of pairs that stay in the list (both rows sorted by j)
            if i < old_rows {
                let o = &old.partner[old.row_start[i] as usize..old.row_start[i + 1] as usize];
                let oh = &old.history[old.row_start[i] as usize..old.row_start[i + 1] as usize];
                let mut k = 0;
                for &j in row.iter() {
                    while k < o.len() && o[k] < j {
                        k += 1;
                    }
                    let h = if k < o.len() && o[k] == j {
                        oh[k]
                    } else {
                        ContactHistory::default()
                    };
                    new.partner.push(j);
                    new.history.push(h);
                }
            } else {
                for &j in row.iter() {
                    new.partner.push(j);
                    new.history.push(ContactHistory::default());
                }
            }
            new.constants
                .extend(row.iter().map(|&j| constants(i, j as usize)));
            new.image.extend(row.iter().map(|&j| {
                let raw = xi - position[j as usize];
                let mut code = 0u8;
                for k in (0..3).rev() {
                    let s = if per.periodic[k] && raw[k].abs() > per.half[k] {
                        if raw[k] < 0.0 {
                            0
                        } else {
                            2
                        }
                    } else {
                        1
                    };
                    code = 3 * code + s;
                }
                code
            }));
            new.row_start.push(new.partner.len() as u32);
        }
        self.built_at.clear();
        self.built_at.extend_from_slice(position);
        self.builds += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dummy_constants() -> ContactConstants {
        ContactConstants {
            effective_radius: 0.0,
            effective_mass: 0.0,
            loading_stiffness: 0.0,
            unloading_stiffness_max: 0.0,
            adhesion_stiffness: 0.0,
            saturation_overlap: 0.0,
            unloading_slope: 0.0,
            saturation_power: 0.0,
            sqrt_effective_radius: 0.0,
            plastic: false,
        }
    }

    /// A 2 km box with a 20 um skin (found by the deck fuzzer: 1024³ bins, 4 GB and 24 s a
    /// build) gets a grid of at most 2²¹ bins, each at least as large as asked.
    #[test]
    fn a_huge_box_keeps_the_grid_small() {
        let domain = Domain::closed_cube(1e3);
        let x = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.98e-4, 0.0, 0.0)];
        let bins = Bins::build(&domain, 2.2e-4, &x);
        assert!(
            bins.count.iter().product::<usize>() <= 1 << 21,
            "{:?}",
            bins.count
        );
        assert!(bins.count.iter().all(|&n| 2e3 / n as f64 >= 2.2e-4));
        assert_eq!(bins.cell_of(&x[0]), bins.cell_of(&x[1]));
    }

    /// Uniform numbers in [0, 1) from a 64-bit linear congruential generator seeded with `seed`.
    fn uniform(mut state: u64) -> impl FnMut() -> f64 {
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// With radii from 2 to 50 mm the bins are a third of the largest cutoff, a sphere's reach
    /// spans more bins than the periodic box has (so that bins are met through two images), and
    /// the list is still exactly the pairs of a brute-force minimum-image search.
    #[test]
    fn fine_bins_for_spheres_of_many_sizes() {
        let l = [0.2, 0.36, 0.27];
        let domain = Domain::new(
            Vector3::zeros(),
            Vector3::new(l[0], l[1], l[2]),
            [true, true, false],
        )
        .unwrap();
        let mut rnd = uniform(987u64);
        let n = 2000;
        let pos: Vec<Vector3<f64>> = (0..n)
            .map(|_| Vector3::new(l[0] * rnd(), l[1] * rnd(), l[2] * rnd()))
            .collect();
        // mostly small spheres, a few large ones
        let rad: Vec<f64> = (0..n).map(|_| 0.002 + 0.048 * rnd().powi(4)).collect();
        let skin = 0.01;
        let rmax = rad.iter().copied().fold(0.0, f64::max);
        assert!(bin_size(&domain, 2.0 * rmax + skin, n) < 0.5 * (2.0 * rmax + skin));
        let mut nl = NeighborList::new(skin);
        nl.build(&domain, &pos, &rad, true, |_, _| {
            ContactConstants::UNDEFINED
        });
        let per = domain.periodicity();
        assert_eq!(listed_pairs(&nl), brute_force_pairs(&per, &pos, &rad, skin));
    }

    /// The pairs (i, j > i) closer than R_i + R_j + `skin` (minimum image), in order.
    fn brute_force_pairs(
        per: &crate::engine::Periodicity,
        pos: &[Vector3<f64>],
        rad: &[f64],
        skin: f64,
    ) -> Vec<(u32, u32)> {
        let n = pos.len();
        let mut pairs = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                let mut d = pos[i] - pos[j];
                per.minimum_image(&mut d);
                let c = rad[i] + rad[j] + skin;
                if d.norm_squared() < c * c {
                    pairs.push((i as u32, j as u32));
                }
            }
        }
        pairs
    }

    /// The list's pairs (i, partner), row by row.
    fn listed_pairs(nl: &NeighborList) -> Vec<(u32, u32)> {
        (0..nl.pairs.rows())
            .flat_map(|i| {
                (nl.pairs.row_start[i]..nl.pairs.row_start[i + 1])
                    .map(move |k| (i as u32, nl.pairs.partner[k as usize]))
            })
            .collect()
    }

    /// The list holds exactly the pairs a brute-force minimum-image search finds.
    #[test]
    fn matches_brute_force_and_keeps_history() {
        let domain = Domain::new(
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 1.2, 0.9),
            [true, true, false],
        )
        .unwrap();
        let mut rnd = uniform(12345u64);
        let n = 400;
        let pos: Vec<Vector3<f64>> = (0..n)
            .map(|_| Vector3::new(rnd(), 1.2 * rnd(), 0.9 * rnd()))
            .collect();
        let rad: Vec<f64> = (0..n).map(|_| 0.02 + 0.03 * rnd()).collect();
        let mut nl = NeighborList::new(0.01);
        let none = |_: usize, _: usize| dummy_constants();
        nl.build(&domain, &pos, &rad, true, none);
        let per = domain.periodicity();
        let got = listed_pairs(&nl);
        assert_eq!(got, brute_force_pairs(&per, &pos, &rad, 0.01));
        let table = image_table(&per);
        for i in 0..n {
            for k in nl.pairs.row_start[i] as usize..nl.pairs.row_start[i + 1] as usize {
                let j = nl.pairs.partner[k] as usize;
                let mut d = pos[i] - pos[j];
                per.minimum_image(&mut d);
                let e = pos[i] - pos[j] - table[nl.pairs.image[k] as usize];
                assert!((d - e).norm() < 1e-15, "image of pair {i} {j}");
            }
        }
        // mark every history, rebuild, and check it is carried
        for (k, h) in nl.pairs.history.iter_mut().enumerate() {
            h.max_overlap = k as f64 + 1.0;
        }
        let before: Vec<(u32, u32, f64)> = got
            .iter()
            .zip(&nl.pairs.history)
            .map(|(&(i, j), h)| (i, j, h.max_overlap))
            .collect();
        nl.build(&domain, &pos, &rad, true, none);
        let after: Vec<(u32, u32, f64)> = (0..n)
            .flat_map(|i| {
                let nl = &nl;
                (nl.pairs.row_start[i]..nl.pairs.row_start[i + 1]).map(move |k| {
                    (
                        i as u32,
                        nl.pairs.partner[k as usize],
                        nl.pairs.history[k as usize].max_overlap,
                    )
                })
            })
            .collect();
        assert_eq!(before, after);
    }
}
