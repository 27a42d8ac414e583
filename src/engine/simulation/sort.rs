//! Periodic re-sorting of the particles in spatial order (LIGGGHTS `atom_modify sort N binsize`):
//! at the first neighbour rebuild on or after every N-th step the particles are put in Morton
//! order of bins ([`crate::engine::order::spatial_order`]) and everything the engine keeps per
//! particle index follows them: the particle arrays, the pair histories (a pair whose two
//! particles change their index order gets its tangential displacement negated, as ξ is the
//! displacement of i relative to j), the plane and mesh histories, the stress trace and its sums,
//! and the reference positions of `move linear` and `move rotate`.
//!
//! The physics is unchanged; the order of the sums over contacts is not, so a run with re-sorting
//! agrees with one without to round-off, not bit for bit. Pair i < j of a list is (i, j) in the
//! new order; the force on the new i is minus that on the old one, exactly.

use crate::engine::fixes::Fix;
use crate::engine::neighbor::PairList;
use crate::engine::order::spatial_order;
use crate::law::ContactHistory;

use super::Simulation;

/// `atom_modify sort N binsize` for the engine: every `every` steps (0: never), in cubic bins of
/// edge `bin` (m; 0: half of the largest neighbour cutoff 2·R_max + skin, as LIGGGHTS).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SortSettings {
    /// The interval in steps (LIGGGHTS' default 1000); 0 turns re-sorting off.
    pub every: u64,
    /// The bin edge, m (0: half the largest neighbour cutoff).
    pub bin: f64,
}

impl Simulation {
    /// Re-sort the particles in spatial order at the first neighbour rebuild on or after every
    /// `settings.every`-th step (LIGGGHTS `atom_modify sort`; off by default in the engine, on
    /// by default in `mcdem run`). Results agree with a run without re-sorting to round-off.
    pub fn set_sort(&mut self, settings: SortSettings) {
        self.sort = settings;
        self.next_sort = match self.step.checked_div(settings.every) {
            Some(k) => (k + 1) * settings.every,
            None => u64::MAX,
        };
    }

    /// Number of re-sorts so far.
    pub fn sorts(&self) -> u64 {
        self.sorts
    }

    /// The order of the last re-sorts since the previous call, composed: the particle now at
    /// index k was at index `order[k]` at the previous call (None when there was no re-sort).
    /// A caller that keeps its own per-particle arrays applies it to them.
    pub fn take_reorder(&mut self) -> Option<Vec<usize>> {
        self.reorder.take()
    }

    /// Whether a re-sort is due at this rebuild.
    pub(super) fn sort_due(&self) -> bool {
        self.sort.every > 0 && self.step >= self.next_sort && self.particles.len() > 1
    }

    /// Put the particles in spatial order and move all per-particle state with them (call just
    /// before a neighbour rebuild).
    pub(super) fn sort_particles(&mut self) {
        let every = self.sort.every.max(1);
        self.next_sort = (self.step / every + 1) * every;
        let p = &self.particles;
        let n = p.len();
        let bin = if self.sort.bin > 0.0 {
            self.sort.bin
        } else {
            0.5 * (2.0 * p.max_radius() + self.neighbor.skin)
        };
        let order = spatial_order(&p.position, &self.domain.lo, &self.domain.hi, bin);
        if order.iter().enumerate().all(|(k, &i)| k == i) {
            return;
        }
        let mut inv = vec![0u32; n];
        for (k, &i) in order.iter().enumerate() {
            inv[i] = k as u32;
        }
        self.particles.permute(&order);
        permute_pairs(&mut self.neighbor.pairs, &inv);
        self.neighbor.built_at = order.iter().map(|&i| self.neighbor.built_at[i]).collect();
        for plane in &mut self.planes {
            if plane.history.len() == n {
                plane.history = order.iter().map(|&i| plane.history[i]).collect();
            }
            plane.candidates.clear();
        }
        for mesh in &mut self.meshes {
            if mesh.row_start.len() == n + 1 {
                let mut row_start = Vec::with_capacity(n + 1);
                let mut entries = Vec::with_capacity(mesh.entries.len());
                let mut history = Vec::with_capacity(mesh.history.len());
                row_start.push(0u32);
                for &i in &order {
                    let (a, b) = (mesh.row_start[i] as usize, mesh.row_start[i + 1] as usize);
                    entries.extend_from_slice(&mesh.entries[a..b]);
                    history.extend_from_slice(&mesh.history[a..b]);
                    row_start.push(entries.len() as u32);
                }
                // (the candidates behind the entries are found again by the rebuild)
                mesh.row_start = row_start;
                mesh.entries = entries;
                mesh.history = history;
            }
            mesh.active.clear();
        }
        let s = &mut self.stress;
        for v in [&mut s.trace, &mut s.sum, &mut s.gain_sum, &mut s.gain] {
            if v.len() == n {
                *v = order.iter().map(|&i| v[i]).collect();
            }
        }
        if !s.extra_sum.is_empty() && s.extra_sum.len() % n == 0 {
            let w = s.extra_sum.len() / n;
            s.extra_sum = order
                .iter()
                .flat_map(|&i| s.extra_sum[w * i..w * (i + 1)].to_vec())
                .collect();
        }
        if s.tensor.len() == n {
            s.tensor = order.iter().map(|&i| s.tensor[i]).collect();
        }
        for fix in self.fixes.iter_mut().flatten() {
            let original = match fix {
                Fix::MoveLinear(m) => &mut m.original,
                Fix::MoveRotate(m) => &mut m.original,
                _ => continue,
            };
            // (the reference positions of particles added since the fix are taken lazily,
            // as the fix does: now, before the order changes)
            let position = &self.particles.position;
            while original.len() < n {
                let k = original.len();
                original.push(position[inv[k] as usize]);
            }
            *original = order.iter().map(|&i| original[i]).collect();
        }
        self.reorder = Some(match self.reorder.take() {
            Some(before) => order.iter().map(|&i| before[i]).collect(),
            None => order,
        });
        self.sorts += 1;
    }
}

/// The pair list's rows and histories in the new order (`inv[old] = new`): what the next build
/// merges its rows with. Images and constants are not kept (the build makes them again).
fn permute_pairs(pairs: &mut PairList, inv: &[u32]) {
    let rows = pairs.rows();
    let n = inv.len();
    if rows != n {
        *pairs = PairList::default();
        return;
    }
    let mut entries: Vec<(u32, u32, ContactHistory)> = Vec::with_capacity(pairs.partner.len());
    for i in 0..rows {
        let (a, b) = (pairs.row_start[i] as usize, pairs.row_start[i + 1] as usize);
        for e in a..b {
            let (ni, nj) = (inv[i], inv[pairs.partner[e] as usize]);
            let mut h = pairs.history[e];
            if ni < nj {
                entries.push((ni, nj, h));
            } else {
                h.exchange_partners();
                entries.push((nj, ni, h));
            }
        }
    }
    entries.sort_unstable_by_key(|&(i, j, _)| (i, j));
    pairs.clear();
    let mut k = 0;
    for i in 0..n as u32 {
        while k < entries.len() && entries[k].0 == i {
            pairs.partner.push(entries[k].1);
            pairs.history.push(entries[k].2);
            k += 1;
        }
        pairs.row_start.push(pairs.partner.len() as u32);
    }
}
