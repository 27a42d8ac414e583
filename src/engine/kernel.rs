//! The force kernels: particle pairs, plane walls and mesh walls.
//!
//! Each kernel is generic over compile-time flags (`MC`: multi-contact stress-trace work,
//! `H`: per-contact history storage, `T`: torques), so the combination a scene uses is built
//! without the work of the others; [`super::KernelConfig`] picks the instance once per run.
//! The law itself ([`PairLaw::evaluate_with_constants`], or [`PairLaw::evaluate_lanes`] for
//! eight contacts at a time, [`super::Lanes`]) is called for every contact: the engine adds no
//! physics of its own.
//!
//! Geometry, as LIGGGHTS `pair gran`: for the pair (i, j) with i < j (index order: the order
//! the particles were added in, which `mcdem run` makes a spatial order, [`super::order`]),
//! d = x_i − x_j (minimum image), e_n = d/|d| points from j to i,
//! δ = R_i + R_j − |d|; the force of the law is the force on i, and j gets its negative.

use std::ops::Range;

use nalgebra::Vector3;

use crate::law::lanes::{LaneContact, LaneF64, LaneInput, LaneVec3, LANES};
use crate::law::multicontact::Stress;
use crate::law::{
    ContactConstants, ContactHistory, ContactInput, ContactOutput, LawError, PairLaw,
};

use super::domain::Periodicity;
use super::error::{EngineError, Partner};
use super::laws::LawTable;
use super::mesh_contact::{particle_mesh_contacts, RegionContact};
use super::seams::SeamContact;
use super::simulation::Lanes;
use super::stress::{StressExtras, EXTRA};
use super::walls::{MeshState, PlaneState};

/// Read-only state of one force evaluation.
pub(crate) struct Frame<'a> {
    pub(crate) position: &'a [Vector3<f64>],
    pub(crate) velocity: &'a [Vector3<f64>],
    pub(crate) omega: &'a [Vector3<f64>],
    pub(crate) radius: &'a [f64],
    pub(crate) mass: &'a [f64],
    pub(crate) atom_type: &'a [u32],
    pub(crate) id: &'a [u64],
    /// T_i of the previous step (empty without multi-contact).
    pub(crate) trace: &'a [f64],
    /// The extra per-particle sums of the law variants (none with the default options).
    pub(crate) extras: StressExtras,
    /// σ_i of the previous step (empty unless `extras.tensor`).
    pub(crate) tensor: &'a [Stress],
    pub(crate) laws: &'a LawTable,
    pub(crate) periodicity: Periodicity,
    /// Image shifts by code ([`super::neighbor::image_table`]).
    pub(crate) images: [Vector3<f64>; 27],
    pub(crate) dt: f64,
    pub(crate) update_history: bool,
    pub(crate) step: u64,
    /// Accumulate the box virial Σ d ⊗ F.
    pub(crate) virial: bool,
    /// How [`pair_rows`] evaluates contacts.
    pub(crate) lanes: Lanes,
}

/// Accumulators of one evaluation (the main arrays, or one thread's private copy).
pub(crate) struct Sums<'a> {
    pub(crate) force: &'a mut [Vector3<f64>],
    pub(crate) torque: &'a mut [Vector3<f64>],
    /// S_i = Σ l·F_n,el (empty without multi-contact).
    pub(crate) stress: &'a mut [f64],
    /// Σ β·ν·l·A, the numerator of the gain g_i (empty without multi-contact).
    pub(crate) gain: &'a mut [f64],
    /// The extra sums, [`EXTRA`] per particle (empty unless `Frame::extras.any()`).
    pub(crate) extra: &'a mut [f64],
    /// Number of touching contacts.
    pub(crate) contacts: u64,
    /// Σ d ⊗ F as xx, yy, zz, xy, xz, yz, N·m.
    pub(crate) virial: [f64; 6],
}

#[inline(always)]
fn add_virial(v: &mut [f64; 6], d: &Vector3<f64>, f: &Vector3<f64>) {
    v[0] += d.x * f.x;
    v[1] += d.y * f.y;
    v[2] += d.z * f.z;
    v[3] += 0.5 * (d.x * f.y + d.y * f.x);
    v[4] += 0.5 * (d.x * f.z + d.z * f.x);
    v[5] += 0.5 * (d.y * f.z + d.z * f.y);
}

fn missing_pair_law(a: u32, b: u32) -> EngineError {
    EngineError::Config(format!(
        "no particle–particle law for atom types {a} and {b}"
    ))
}

fn missing_wall_law(a: u32, w: u32) -> EngineError {
    EngineError::Config(format!(
        "no particle–wall law for particle type {a} against wall type {w}"
    ))
}

fn law_error(fr: &Frame, i: usize, partner: Partner, overlap: f64, e: LawError) -> EngineError {
    EngineError::Law {
        id: fr.id[i],
        partner,
        step: fr.step,
        overlap,
        message: e.message,
    }
}

impl<'a> Frame<'a> {
    /// The particle–particle law of atom types `a` and `b`.
    #[inline(always)]
    fn pair_law(&self, a: u32, b: u32) -> Result<&'a PairLaw, EngineError> {
        self.laws.pair(a, b).ok_or_else(|| missing_pair_law(a, b))
    }

    /// The particle–wall law of particle type `a` against wall type `w`.
    #[inline(always)]
    fn wall_law(&self, a: u32, w: u32) -> Result<&'a PairLaw, EngineError> {
        self.laws.wall(a, w).ok_or_else(|| missing_wall_law(a, w))
    }

    /// σ_i and σ_j of the previous step for the law, when it reads them (multi-contact with
    /// `extras.tensor`).
    #[inline(always)]
    fn stresses<const MC: bool>(&self, i: usize, j: usize) -> Option<(&'a Stress, &'a Stress)> {
        if MC && self.extras.tensor {
            Some((&self.tensor[i], &self.tensor[j]))
        } else {
            None
        }
    }

    /// The law's result for particle `i`'s contact `input` with `partner`; an error of the law
    /// names the particle, the partner, the step and the overlap.
    #[inline(always)]
    fn evaluate(
        &self,
        law: &PairLaw,
        c: &ContactConstants,
        input: &ContactInput,
        history: &mut ContactHistory,
        i: usize,
        partner: impl FnOnce() -> Partner,
    ) -> Result<ContactOutput, EngineError> {
        law.evaluate_with_constants(c, input, history)
            .map_err(|e| law_error(self, i, partner(), input.overlap, e))
    }
}

/// The entries one [`pair_rows`] call evaluates: the rows `rows` of a pair list
/// ([`super::neighbor::PairList`]) with the histories of their entries (`history[0]` is the
/// history of the first entry of `rows`).
pub(crate) struct PairRows<'a> {
    pub(crate) rows: Range<usize>,
    pub(crate) row_start: &'a [u32],
    pub(crate) partner: &'a [u32],
    pub(crate) image: &'a [u8],
    pub(crate) constants: &'a [ContactConstants],
    pub(crate) history: &'a mut [ContactHistory],
}

impl PairRows<'_> {
    /// The index in the list of the entry whose history is `history[0]`.
    fn base(&self) -> usize {
        self.row_start[self.rows.start] as usize
    }
}

/// The per-particle arrays the pair loops read, each re-sliced to the particle count: the
/// checks of `j < n` for all of them are then one comparison (the compiler merges bounds checks
/// on equal lengths). `trace` is empty without multi-contact (`MC`).
struct PairArrays<'a> {
    position: &'a [Vector3<f64>],
    velocity: &'a [Vector3<f64>],
    omega: &'a [Vector3<f64>],
    radius: &'a [f64],
    mass: &'a [f64],
    atom_type: &'a [u32],
    trace: &'a [f64],
}

impl<'a> PairArrays<'a> {
    #[inline(always)]
    fn new<const MC: bool>(fr: &Frame<'a>) -> PairArrays<'a> {
        let n = fr.position.len();
        PairArrays {
            position: &fr.position[..n],
            velocity: &fr.velocity[..n],
            omega: &fr.omega[..n],
            radius: &fr.radius[..n],
            mass: &fr.mass[..n],
            atom_type: &fr.atom_type[..n],
            trace: if MC { &fr.trace[..n] } else { &[][..] },
        }
    }

    /// What the contacts of row `i` read of particle i: x_i, R_i, m_i, its atom type, v_i, ω_i
    /// and T_i (0 without multi-contact).
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn particle<const MC: bool>(
        &self,
        i: usize,
    ) -> (Vector3<f64>, f64, f64, u32, Vector3<f64>, Vector3<f64>, f64) {
        let trace = if MC { self.trace[i] } else { 0.0 };
        (
            self.position[i],
            self.radius[i],
            self.mass[i],
            self.atom_type[i],
            self.velocity[i],
            self.omega[i],
            trace,
        )
    }

    /// The entry (i, j) of particle i at `xi` with radius `ri` and the image shift `shift`:
    /// d = x_i − x_j − shift, |d|², R_j and R_i + R_j.
    #[inline(always)]
    fn gap(
        &self,
        xi: &Vector3<f64>,
        ri: f64,
        j: usize,
        shift: &Vector3<f64>,
    ) -> (Vector3<f64>, f64, f64, f64) {
        let d = xi - self.position[j] - shift;
        let rj = self.radius[j];
        (d, d.norm_squared(), rj, ri + rj)
    }
}

/// Pair contacts of `list`'s rows: [`LANES`] at a time with the lanes on (`fr.lanes`), else one
/// contact at a time.
#[inline(never)]
pub(crate) fn pair_rows<const MC: bool, const H: bool, const T: bool>(
    fr: &Frame,
    list: PairRows,
    sums: &mut Sums,
) -> Result<(), EngineError> {
    // (the lanes serve only laws with history: `Simulation::resolve_lanes`)
    if H {
        match fr.lanes {
            Lanes::Off => {}
            Lanes::Avx2 => return pair_rows_lanes::<MC, T, true>(fr, list, sums),
            Lanes::Portable => return pair_rows_lanes::<MC, T, false>(fr, list, sums),
        }
    }
    let base = list.base();
    let mut scratch: ContactHistory;
    let a = PairArrays::new::<MC>(fr);
    let n = a.position.len();
    let force = &mut sums.force[..n];
    let torque = if T {
        &mut sums.torque[..n]
    } else {
        &mut [][..]
    };
    let (stress, gain) = if MC {
        (&mut sums.stress[..n], &mut sums.gain[..n])
    } else {
        (&mut [][..], &mut [][..])
    };
    let (mut contacts, mut virial) = (0u64, sums.virial);
    for i in list.rows {
        let (k0, k1) = (list.row_start[i] as usize, list.row_start[i + 1] as usize);
        if k0 == k1 {
            continue;
        }
        let (xi, ri, mi, ti, vi, wi, trace_i) = a.particle::<MC>(i);
        let mut fi = Vector3::zeros();
        let mut taui = Vector3::zeros();
        let mut si = 0.0;
        let mut gi = 0.0;
        // The row's entries as slices of one length (no per-entry bounds checks on them).
        let row_partner = &list.partner[k0..k1];
        let row_image = &list.image[k0..k1][..row_partner.len()];
        let row_constants = &list.constants[k0..k1][..row_partner.len()];
        let row_history: &mut [ContactHistory] = if H {
            &mut list.history[k0 - base..k1 - base][..row_partner.len()]
        } else {
            &mut []
        };
        for e in 0..row_partner.len() {
            let j = row_partner[e] as usize;
            let (d, rsq, rj, radsum) = a.gap(&xi, ri, j, &fr.images[row_image[e] as usize]);
            let hist: &mut ContactHistory = if H {
                &mut row_history[e]
            } else {
                scratch = ContactHistory::default();
                &mut scratch
            };
            if rsq >= radsum * radsum {
                // separated: the contact is over (LIGGGHTS surfacesClose)
                if H {
                    *hist = ContactHistory::default();
                }
                continue;
            }
            let law = fr.pair_law(ti, a.atom_type[j])?;
            let r = rsq.sqrt();
            let normal = d * (1.0 / r);
            let delta = radsum - r;
            let mj = a.mass[j];
            let c = &row_constants[e];
            let input = ContactInput {
                normal,
                overlap: delta,
                radius_i: ri,
                radius_j: rj,
                mass_i: mi,
                mass_j: mj,
                velocity_i: vi,
                velocity_j: a.velocity[j],
                omega_i: wi,
                omega_j: a.omega[j],
                trace_i,
                trace_j: if MC { a.trace[j] } else { 0.0 },
                stress: fr.stresses::<MC>(i, j),
                dt: fr.dt,
                update_history: fr.update_history,
            };
            let out = fr.evaluate(law, c, &input, hist, i, || Partner::Particle(fr.id[j]))?;
            if MC && !sums.extra.is_empty() {
                let x = &fr.extras;
                let e = &mut *sums.extra;
                x.add(
                    &mut e[EXTRA * i..EXTRA * (i + 1)],
                    ri,
                    rj,
                    delta,
                    false,
                    &normal,
                    out.stress_i,
                );
                x.add(
                    &mut e[EXTRA * j..EXTRA * (j + 1)],
                    rj,
                    ri,
                    delta,
                    false,
                    &normal,
                    out.stress_j,
                );
            }
            fi += out.force_i;
            force[j] -= out.force_i;
            if T {
                taui += out.torque_i;
                torque[j] += out.torque_j;
            }
            if MC {
                si += out.stress_i;
                stress[j] += out.stress_j;
                gi += out.gain_i;
                gain[j] += out.gain_j;
            }
            if fr.virial {
                add_virial(&mut virial, &d, &out.force_i);
            }
            contacts += 1;
        }
        force[i] += fi;
        if T {
            torque[i] += taui;
        }
        if MC {
            stress[i] += si;
            gain[i] += gi;
        }
    }
    sums.contacts += contacts;
    sums.virial = virial;
    Ok(())
}

/// Where a lane's contact came from.
#[derive(Clone, Copy, Default)]
struct LaneSlot {
    i: usize,
    j: usize,
    /// Index of the entry in the list (constants) and in `history` (offset by the rows' base).
    entry: usize,
    history: usize,
}

/// The running sums of the row being accumulated (flushed when the row changes), as the scalar
/// loop keeps them: the same additions in the same order.
struct RowSums {
    row: usize,
    force: Vector3<f64>,
    torque: Vector3<f64>,
    stress: f64,
    gain: f64,
}

impl RowSums {
    #[inline(always)]
    fn flush<const MC: bool, const T: bool>(&mut self, sums: &mut Sums) {
        if self.row != usize::MAX {
            sums.force[self.row] += self.force;
            if T {
                sums.torque[self.row] += self.torque;
            }
            if MC {
                sums.stress[self.row] += self.stress;
                sums.gain[self.row] += self.gain;
            }
        }
        *self = RowSums::new(self.row);
    }
    fn new(row: usize) -> RowSums {
        RowSums {
            row,
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            stress: 0.0,
            gain: 0.0,
        }
    }
}

/// The state of one [`pair_rows_lanes`] call: what its batches read and write, the batch being
/// filled (its first `filled` lanes, contacts of `law`; the other lanes are ignored) and the
/// running sums of the row being accumulated.
struct LanePass<'p, 's> {
    fr: &'p Frame<'p>,
    constants: &'p [ContactConstants],
    history: &'p mut [ContactHistory],
    sums: &'p mut Sums<'s>,
    /// The law of the batch's contacts (None while the batch is empty).
    law: Option<&'p PairLaw>,
    input: LaneInput,
    geometry: LaneGeometry,
    slots: [LaneSlot; LANES],
    filled: usize,
    row: RowSums,
}

impl LanePass<'_, '_> {
    /// [`LanePass::flush_body`] compiled for AVX2 (`AVX`) or in portable code.
    #[inline(always)]
    fn flush<const MC: bool, const T: bool, const AVX: bool>(&mut self) -> Result<(), EngineError> {
        #[cfg(target_arch = "x86_64")]
        if AVX {
            // SAFETY: `Lanes::Avx2` (AVX = true) is chosen only when the processor has AVX2.
            return unsafe { self.flush_avx2::<MC, T>() };
        }
        self.flush_portable::<MC, T>()
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn flush_avx2<const MC: bool, const T: bool>(&mut self) -> Result<(), EngineError> {
        self.flush_body::<MC, T>()
    }

    #[inline(never)]
    fn flush_portable<const MC: bool, const T: bool>(&mut self) -> Result<(), EngineError> {
        self.flush_body::<MC, T>()
    }

    /// The batch's lanes evaluated together and accumulated in list order (lanes on a rare path
    /// go through the scalar law); the batch is then empty.
    #[inline(always)]
    fn flush_body<const MC: bool, const T: bool>(&mut self) -> Result<(), EngineError> {
        let Some(law) = self.law.take() else {
            return Ok(());
        };
        let fr = self.fr;
        let filled = std::mem::take(&mut self.filled);
        // The geometry of the scalar loop, lane by lane: |d|, e_n = d·(1/|d|), δ = R_i + R_j − |d|.
        let d = &self.geometry.d;
        let r = self.geometry.distance_squared.sqrt();
        self.input.normal = d.scale(LaneF64::splat(1.0) / r);
        self.input.overlap = self.geometry.radius_sum - r;
        let batch = &self.input;
        let (history, row, sums) = (&mut *self.history, &mut self.row, &mut *self.sums);
        let out = law.evaluate_lanes(batch, fr.dt, fr.update_history);
        for (l, s) in self.slots[..filled].iter().enumerate() {
            let (i, j) = (s.i, s.j);
            let (force_i, torque_i, torque_j, stress_i, stress_j, gain_i, gain_j);
            if out.scalar.lane(l) {
                let c = &self.constants[s.entry];
                let o = scalar_lane(fr, law, batch, l, s, c, &mut history[s.history])?;
                (force_i, torque_i, torque_j) = (o.force_i, o.torque_i, o.torque_j);
                (stress_i, stress_j) = (o.stress_i, o.stress_j);
                (gain_i, gain_j) = (o.gain_i, o.gain_j);
            } else {
                if fr.update_history {
                    history[s.history] = out.history(l);
                }
                force_i = out.force_i.lane(l);
                (torque_i, torque_j) = (out.torque_i.lane(l), out.torque_j.lane(l));
                (stress_i, stress_j) = (out.stress_i.0[l], out.stress_j.0[l]);
                (gain_i, gain_j) = (out.gain_i.0[l], out.gain_j.0[l]);
            }
            if row.row != i {
                row.flush::<MC, T>(sums);
                row.row = i;
            }
            row.force += force_i;
            sums.force[j] -= force_i;
            if T {
                row.torque += torque_i;
                sums.torque[j] += torque_j;
            }
            if MC {
                row.stress += stress_i;
                sums.stress[j] += stress_j;
                row.gain += gain_i;
                sums.gain[j] += gain_j;
            }
            if fr.virial {
                add_virial(&mut sums.virial, &d.lane(l), &force_i);
            }
            sums.contacts += 1;
        }
        Ok(())
    }
}

/// The result of the scalar law for lane `l` of `batch` (a rare path: kept out of line).
#[cold]
#[inline(never)]
fn scalar_lane(
    fr: &Frame,
    law: &PairLaw,
    batch: &LaneInput,
    l: usize,
    slot: &LaneSlot,
    c: &ContactConstants,
    history: &mut ContactHistory,
) -> Result<ContactOutput, EngineError> {
    let (i, j) = (slot.i, slot.j);
    let input = ContactInput {
        normal: batch.normal.lane(l),
        overlap: batch.overlap.0[l],
        radius_i: fr.radius[i],
        radius_j: fr.radius[j],
        mass_i: fr.mass[i],
        mass_j: fr.mass[j],
        velocity_i: fr.velocity[i],
        velocity_j: fr.velocity[j],
        omega_i: fr.omega[i],
        omega_j: fr.omega[j],
        trace_i: batch.trace_i.0[l],
        trace_j: batch.trace_j.0[l],
        stress: None,
        dt: fr.dt,
        update_history: fr.update_history,
    };
    fr.evaluate(law, c, &input, history, i, || Partner::Particle(fr.id[j]))
}

/// The separations of a batch's contacts; [`LanePass::flush`] turns them into normals and
/// overlaps.
#[derive(Clone, Copy, Default)]
struct LaneGeometry {
    /// d = x_i − x_j (minimum image), m.
    d: LaneVec3,
    /// |d|², m².
    distance_squared: LaneF64,
    /// R_i + R_j, m.
    radius_sum: LaneF64,
}

/// [`pair_rows`]'s loop with the contacts taken [`LANES`] at a time: the loop finds the touching
/// pairs and writes each one's data into the next lane of a [`LaneInput`]; [`LanePass::flush`]
/// evaluates a full batch with [`PairLaw::evaluate_lanes`] (a batch also ends where the law
/// changes, and at the end of the rows). The forces, torques and stresses are added in the
/// scalar loop's order, so the results are the same bit for bit (`tests/engine_lanes.rs`).
/// (Writing the data as the contacts are found measured faster than gathering it at the
/// flush, and faster than writing every entry without a branch.)
#[inline(always)]
fn pair_rows_lanes<const MC: bool, const T: bool, const AVX: bool>(
    fr: &Frame,
    list: PairRows,
    sums: &mut Sums,
) -> Result<(), EngineError> {
    let base = list.base();
    let a = PairArrays::new::<MC>(fr);
    let mut pass = LanePass {
        fr,
        constants: list.constants,
        history: list.history,
        sums,
        law: None,
        input: LaneInput::default(),
        geometry: LaneGeometry::default(),
        slots: [LaneSlot::default(); LANES],
        filled: 0,
        row: RowSums::new(usize::MAX),
    };
    for i in list.rows {
        let (k0, k1) = (list.row_start[i] as usize, list.row_start[i + 1] as usize);
        if k0 == k1 {
            continue;
        }
        let (xi, ri, _, ti, vi, wi, trace_i) = a.particle::<MC>(i);
        let row_partner = &list.partner[k0..k1];
        let row_image = &list.image[k0..k1][..row_partner.len()];
        for e in 0..row_partner.len() {
            let j = row_partner[e] as usize;
            let (d, rsq, rj, radsum) = a.gap(&xi, ri, j, &fr.images[row_image[e] as usize]);
            let k = k0 + e;
            if rsq >= radsum * radsum {
                // separated: the contact is over (LIGGGHTS surfacesClose)
                pass.history[k - base] = ContactHistory::default();
                continue;
            }
            let law = fr.pair_law(ti, a.atom_type[j])?;
            if pass.law.is_some_and(|b| !std::ptr::eq(b, law)) {
                pass.flush::<MC, T, AVX>()?;
            }
            pass.law = Some(law);
            let l = pass.filled;
            pass.geometry.d.set_lane(l, &d);
            pass.geometry.distance_squared.0[l] = rsq;
            pass.geometry.radius_sum.0[l] = radsum;
            pass.input.set(
                l,
                &LaneContact {
                    // (e_n and δ follow from the geometry when the batch is evaluated)
                    normal: Vector3::zeros(),
                    overlap: 0.0,
                    radius_i: ri,
                    radius_j: rj,
                    relative_velocity: vi - a.velocity[j],
                    omega_i: wi,
                    omega_j: a.omega[j],
                    trace_i,
                    trace_j: if MC { a.trace[j] } else { 0.0 },
                    constants: &pass.constants[k],
                    history: &pass.history[k - base],
                },
            );
            pass.slots[l] = LaneSlot {
                i,
                j,
                entry: k,
                history: k - base,
            };
            pass.filled = l + 1;
            if pass.filled == LANES {
                pass.flush::<MC, T, AVX>()?;
            }
        }
    }
    pass.flush::<MC, T, AVX>()?;
    pass.row.flush::<MC, T>(pass.sums);
    Ok(())
}

/// Contact of particle `i` with a wall along `normal` (from the wall to the centre) with
/// overlap `delta` > 0; returns the force on the particle.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn wall_contact<const MC: bool, const T: bool>(
    fr: &Frame,
    i: usize,
    law: &PairLaw,
    normal: Vector3<f64>,
    delta: f64,
    wall_velocity: &Vector3<f64>,
    hist: &mut ContactHistory,
    sums: &mut Sums,
    partner: impl FnOnce() -> Partner,
) -> Result<Vector3<f64>, EngineError> {
    let ri = fr.radius[i];
    let c = law.contact_constants(ri, 0.0, fr.mass[i], 0.0);
    let input = ContactInput {
        normal,
        overlap: delta,
        radius_i: ri,
        radius_j: 0.0,
        mass_i: fr.mass[i],
        mass_j: 0.0,
        velocity_i: fr.velocity[i],
        velocity_j: *wall_velocity,
        omega_i: fr.omega[i],
        omega_j: Vector3::zeros(),
        trace_i: if MC { fr.trace[i] } else { 0.0 },
        trace_j: 0.0,
        stress: fr.stresses::<MC>(i, i),
        dt: fr.dt,
        update_history: fr.update_history,
    };
    let out = fr.evaluate(law, &c, &input, hist, i, partner)?;
    sums.force[i] += out.force_i;
    if T {
        sums.torque[i] += out.torque_i;
    }
    if MC {
        sums.stress[i] += out.stress_i;
        // (zero unless the law's wall contacts feed the gain: `PairLaw::multicontact_active`)
        sums.gain[i] += out.gain_i;
        if !sums.extra.is_empty() {
            fr.extras.add(
                &mut sums.extra[EXTRA * i..EXTRA * (i + 1)],
                ri,
                0.0,
                delta,
                true,
                &normal,
                out.stress_i,
            );
        }
    }
    if fr.virial {
        add_virial(&mut sums.virial, &(normal * (ri - delta)), &out.force_i);
    }
    sums.contacts += 1;
    Ok(out.force_i)
}

/// Contacts of the candidates of one plane wall.
pub(crate) fn plane_contacts<const MC: bool, const H: bool, const T: bool>(
    fr: &Frame,
    handle: usize,
    wall: &mut PlaneState,
    sums: &mut Sums,
) -> Result<(), EngineError> {
    let wtype = wall.wall.wall_type;
    let zero = Vector3::zeros();
    let mut scratch: ContactHistory;
    let mut total = Vector3::zeros();
    let mut contacts = 0;
    for &p in &wall.candidates {
        let i = p as usize;
        let (normal, gap) = wall.normal_gap(&fr.position[i]);
        let ri = fr.radius[i];
        let delta = ri - gap;
        let hist: &mut ContactHistory = if H {
            &mut wall.history[i]
        } else {
            scratch = ContactHistory::default();
            &mut scratch
        };
        if !(delta > 0.0) {
            if H {
                *hist = ContactHistory::default();
            }
            continue;
        }
        let law = fr.wall_law(fr.atom_type[i], wtype)?;
        let f = wall_contact::<MC, T>(fr, i, law, normal, delta, &zero, hist, sums, || {
            Partner::Plane(handle)
        })?;
        total -= f;
        contacts += 1;
    }
    wall.force = total;
    wall.contacts = contacts;
    Ok(())
}

/// Contacts of one mesh wall: one per particle and flat region (module docs of
/// [`super::mesh`]), except where regions meet ([`super::seams`]).
pub(crate) fn mesh_contacts<const MC: bool, const H: bool, const T: bool>(
    fr: &Frame,
    handle: usize,
    mesh: &mut MeshState,
    sums: &mut Sums,
) -> Result<(), EngineError> {
    let mut history = std::mem::take(&mut mesh.history);
    let mut face = std::mem::take(&mut mesh.face_force);
    face.fill(Vector3::zeros());
    let part = MeshPart {
        active: 0..mesh.active.len(),
        history: &mut history,
        face: &mut face,
    };
    let result = mesh_part::<MC, H, T>(fr, handle, mesh, part, sums);
    mesh.history = history;
    mesh.face_force = face;
    let (total, contacts) = result?;
    mesh.force = total;
    mesh.contacts = contacts;
    Ok(())
}

/// A share of one mesh's contacts: the active particles `mesh.active[active]`, the histories
/// of their entries (`history[0]` is the entry `mesh.row_start[mesh.active[active.start]]`),
/// and the force per triangle to add this share's forces to.
pub(crate) struct MeshPart<'a> {
    pub(crate) active: Range<usize>,
    pub(crate) history: &'a mut [ContactHistory],
    pub(crate) face: &'a mut [Vector3<f64>],
}

/// The contacts of a [`MeshPart`], in the order of [`mesh_contacts`]; returns the force on the
/// mesh from them and their number.
pub(crate) fn mesh_part<const MC: bool, const H: bool, const T: bool>(
    fr: &Frame,
    handle: usize,
    mesh: &MeshState,
    part: MeshPart,
    sums: &mut Sums,
) -> Result<(Vector3<f64>, usize), EngineError> {
    let wtype = mesh.wall_type;
    let velocity = mesh.velocity;
    let (angular, pivot) = (mesh.angular, mesh.pivot);
    let per = fr.periodicity;
    let mut scratch: ContactHistory;
    let mut total = Vector3::zeros();
    let mut contacts = 0;
    let base = match mesh.active.get(part.active.start) {
        Some(&i) if !part.active.is_empty() => mesh.row_start[i as usize] as usize,
        _ => 0,
    };
    let mut found: Vec<Option<RegionContact>> = Vec::new();
    let mut at_seams: Vec<SeamContact> = Vec::new();
    for a in part.active {
        let i = mesh.active[a] as usize;
        let xi = fr.position[i];
        let ri = fr.radius[i];
        let rows = mesh.row_start[i] as usize..mesh.row_start[i + 1] as usize;
        particle_mesh_contacts(mesh, i, &xi, ri, &per, &mut found, &mut at_seams);
        for (e, contact) in rows.zip(found.drain(..)) {
            let hist: &mut ContactHistory = if H {
                &mut part.history[e - base]
            } else {
                scratch = ContactHistory::default();
                &mut scratch
            };
            let Some(RegionContact {
                normal,
                overlap: delta,
                triangle,
                ..
            }) = contact
            else {
                if H {
                    *hist = ContactHistory::default();
                }
                continue;
            };
            let law = fr.wall_law(fr.atom_type[i], wtype)?;
            // a rotating mesh: the wall velocity at the contact point x_i − n (R_i − δ)
            let velocity = if angular == Vector3::zeros() {
                velocity
            } else {
                velocity + angular.cross(&(xi - normal * (ri - delta) - pivot))
            };
            let f =
                wall_contact::<MC, T>(fr, i, law, normal, delta, &velocity, hist, sums, || {
                    Partner::Mesh {
                        mesh: handle,
                        triangle: triangle as usize,
                    }
                })?;
            total -= f;
            if let Some(face) = part.face.get_mut(triangle as usize) {
                *face -= f;
            }
            contacts += 1;
        }
    }
    Ok((total, contacts))
}
