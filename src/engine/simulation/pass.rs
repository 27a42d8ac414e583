//! The force evaluation: one kernel instance per combination of the scene's needs, the pair
//! loop on the team's threads with per-thread buffers added in member order.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use nalgebra::Vector3;

use crate::engine::consistent::Scene;
use crate::engine::error::EngineError;
use crate::engine::fixes::{front, NveShare};
use crate::engine::kernel::{
    mesh_contacts, mesh_part, pair_rows, plane_contacts, Frame, MeshPart, PairRows, Sums,
};
use crate::engine::neighbor::{image_table, PairList};
use crate::engine::particles::Particles;
use crate::engine::stress::{particle_gains, GainPart, StressTrace, EXTRA};
use crate::engine::team::Team;
use crate::engine::walls::MeshState;
use crate::law::{ContactHistory, EvalMode};

use super::{KernelConfig, PassFn, Simulation, ThreadBuffer};

/// The force evaluation for one kernel combination. With a team and `sim.fused_nve` set (by
/// `finish_step`), the end of the evaluation runs on the team in one round ([`post_round`]):
/// the threads' sums added, g_i, and the second half of `nve/sphere` for those groups.
pub(super) fn force_pass<const MC: bool, const H: bool, const T: bool, const G: bool>(
    sim: &mut Simulation,
    update_history: bool,
) -> Result<(), EngineError> {
    let step = sim.step;
    let started = Instant::now();
    sim.fused_done = false;
    if MC {
        sim.stress.begin_pass(step, &sim.particles.radius);
        if sim.evaluation.mode == EvalMode::Consistent {
            let scene = Scene {
                particles: &sim.particles,
                laws: &sim.laws,
                pairs: &sim.neighbor.pairs,
                planes: &sim.planes,
                meshes: &sim.meshes,
                periodicity: sim.domain.periodicity(),
                images: &image_table(&sim.domain.periodicity()),
                history: H,
                step,
            };
            sim.sweeper
                .solve(&scene, &sim.evaluation, &mut sim.stress.trace)?;
        }
    }
    let n = sim.particles.len();
    // the end of the evaluation in one team round: not with cohesion (added after the pass)
    let fuse = sim.team.is_some() && n > 0 && !sim.fused_nve.is_empty() && sim.cohesion.is_none();
    let Particles {
        id,
        atom_type,
        group,
        radius,
        mass,
        position,
        velocity,
        omega,
        force,
        torque,
        ..
    } = &mut sim.particles;
    match sim.gravity {
        Some(g) if G => {
            for i in 0..n {
                force[i] = if group[i] & g.group != 0 {
                    g.acceleration * mass[i]
                } else {
                    Vector3::zeros()
                };
            }
        }
        _ => force.fill(Vector3::zeros()),
    }
    torque.fill(Vector3::zeros());
    let frame = Frame {
        position,
        velocity,
        omega,
        radius,
        mass,
        atom_type,
        id,
        trace: if MC { &sim.stress.trace } else { &[] },
        extras: sim.stress.extras,
        tensor: if MC { &sim.stress.tensor } else { &[] },
        laws: &sim.laws,
        periodicity: sim.domain.periodicity(),
        images: image_table(&sim.domain.periodicity()),
        dt: sim.dt,
        update_history,
        step,
        virial: sim.track_virial,
        lanes: sim.config.lanes,
    };
    let (stress, gain, extra): (&mut [f64], &mut [f64], &mut [f64]) = if MC {
        (
            &mut sim.stress.sum,
            &mut sim.stress.gain_sum,
            &mut sim.stress.extra_sum,
        )
    } else {
        (&mut [], &mut [], &mut [])
    };
    let mut sums = fresh_sums(force, torque, stress, gain, extra);
    let pairs = &mut sim.neighbor.pairs;
    let pairs_started = Instant::now();
    let mut reduction = Duration::ZERO;
    // on the team, the mesh contacts run with the pairs (`parallel_force`)
    let meshes_done = match &sim.team {
        Some(team) if n > 0 => {
            parallel_force::<MC, H, T>(
                &frame,
                pairs,
                &mut sim.meshes,
                &mut sums,
                team,
                &mut sim.buffers,
                &mut sim.shares,
                &mut reduction,
                !fuse,
            )?;
            true
        }
        _ => {
            if n > 0 {
                let list = PairRows {
                    rows: 0..n,
                    row_start: &pairs.row_start,
                    partner: &pairs.partner,
                    image: &pairs.image,
                    constants: &pairs.constants,
                    history: &mut pairs.history,
                };
                pair_rows::<MC, H, T>(&frame, list, &mut sums)?
            }
            false
        }
    };
    let walls_started = Instant::now();
    for (h, plane) in sim.planes.iter_mut().enumerate() {
        plane_contacts::<MC, H, T>(&frame, h, plane, &mut sums)?;
    }
    if !meshes_done {
        for (h, mesh) in sim.meshes.iter_mut().enumerate() {
            mesh_contacts::<MC, H, T>(&frame, h, mesh, &mut sums)?;
        }
    }
    let walls_ended = Instant::now();
    sim.contacts = sums.contacts;
    sim.virial = sums.virial;
    let mut gains = Vec::new();
    if fuse {
        if let Some(team) = &sim.team {
            gains = post_round::<MC, T>(
                team,
                &mut sim.particles,
                &mut sim.stress,
                &sim.buffers,
                &sim.shares,
                &sim.fused_nve,
                sim.dt,
            );
            sim.fused_done = true;
        }
    }
    let post_ended = Instant::now();
    let profile = &mut sim.profile;
    profile.pairs += walls_started - pairs_started - reduction;
    profile.reduction += reduction + (post_ended - walls_ended);
    profile.walls += walls_ended - walls_started;
    if MC {
        if fuse {
            sim.stress.close_pass(step, &sim.particles.id, &gains)?;
        } else {
            sim.stress
                .end_pass(step, &sim.particles.id, &sim.particles.radius)?;
        }
        if sim.evaluation.mode == EvalMode::Consistent {
            // the warning above g = 0.5 is about the lagged evaluation's stability (§11.2)
            sim.stress.warning = None;
        }
    }
    sim.profile.passes += started.elapsed();
    Ok(())
}

/// Above this many particles in the band the other threads wrote, the reduction is split
/// between the team's threads (a team round costs more than adding a small band).
const PARALLEL_REDUCTION: usize = 2048;

/// Weight of one mesh entry (a particle's flat region) against one pair-list entry when the
/// rows are split between the threads: the region's closest-point search over its candidate
/// triangles costs a few pair distance checks (the 0.8 mm RVE, one thread: mesh contacts 16 %
/// of the loop for a tenth as many entries as pairs).
const MESH_ENTRY_COST: u64 = 4;

/// The accumulators of one evaluation over these arrays, with no contact counted and a zero
/// virial yet.
fn fresh_sums<'a>(
    force: &'a mut [Vector3<f64>],
    torque: &'a mut [Vector3<f64>],
    stress: &'a mut [f64],
    gain: &'a mut [f64],
    extra: &'a mut [f64],
) -> Sums<'a> {
    Sums {
        force,
        torque,
        stress,
        gain,
        extra,
        contacts: 0,
        virial: [0.0; 6],
    }
}

/// The row bounds of the parts: contiguous row ranges of about equal cost (pair-list entries
/// plus [`MESH_ENTRY_COST`] per mesh entry of the rows' particles).
fn part_bounds(pairs: &PairList, meshes: &[MeshState], n: usize, parts: usize) -> Vec<usize> {
    let cost = |i: usize| -> u64 {
        let mut c = pairs.row_start[i] as u64;
        for m in meshes {
            c += MESH_ENTRY_COST * m.row_start.get(i).copied().unwrap_or(0) as u64;
        }
        c
    };
    balanced_bounds(n, parts, cost)
}

/// `parts + 1` bounds `0 = b_0 ≤ b_1 ≤ … ≤ b_parts = n` cutting `0..n` into ranges of about
/// equal cost: `b_t` is the first i whose prefix cost `cost(i)` (monotone in i, `cost(0) = 0`)
/// reaches t/parts of `cost(n)`.
fn balanced_bounds(n: usize, parts: usize, cost: impl Fn(usize) -> u64) -> Vec<usize> {
    let total = cost(n);
    let mut bounds = vec![0usize];
    for t in 1..parts {
        let target = total * t as u64 / parts as u64;
        let (mut lo, mut hi) = (*bounds.last().unwrap(), n);
        while lo < hi {
            let mid = (lo + hi) / 2;
            if cost(mid) < target {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        bounds.push(lo);
    }
    bounds.push(n);
    bounds
}

/// The pair loop and the mesh contacts on the team's threads. Part k takes the rows
/// `bounds[k]..bounds[k + 1]` ([`part_bounds`]) and the mesh contacts of those particles;
/// part 0 writes the main arrays, part k > 0 its private buffer, which (the list being a half
/// list, partners j > i) it writes only from `bounds[k]` on: only that band is cleared and
/// then added to the main arrays, in member order. A result thus depends on the number of
/// threads only through the order of those additions (round-off), never on the scheduling.
#[allow(clippy::too_many_arguments)]
pub(super) fn parallel_force<const MC: bool, const H: bool, const T: bool>(
    fr: &Frame,
    pairs: &mut PairList,
    meshes: &mut [MeshState],
    main: &mut Sums,
    team: &Team,
    buffers: &mut Vec<ThreadBuffer>,
    shares: &mut Vec<usize>,
    reduction: &mut Duration,
    reduce: bool,
) -> Result<(), EngineError> {
    let threads = team.members();
    let n = fr.position.len();
    let bounds = part_bounds(pairs, meshes, n, threads);
    shares.clone_from(&bounds);
    buffers.resize_with(threads - 1, ThreadBuffer::default);
    for b in buffers.iter_mut() {
        b.force.resize(n, Vector3::zeros());
        if T {
            b.torque.resize(n, Vector3::zeros());
        }
        if MC {
            b.stress.resize(n, 0.0);
            b.gain.resize(n, 0.0);
            b.extra.resize(main.extra.len(), 0.0);
        }
        b.faces.resize_with(meshes.len(), Vec::new);
        for (f, m) in b.faces.iter_mut().zip(meshes.iter()) {
            f.clear();
            f.resize(m.face_force.len(), Vector3::zeros());
        }
    }

    /// One part's share of one mesh.
    struct MeshShare<'a> {
        active: std::ops::Range<usize>,
        history: &'a mut [ContactHistory],
        face: &'a mut [Vector3<f64>],
        total: Vector3<f64>,
        contacts: usize,
    }
    struct Job<'a> {
        rows: std::ops::Range<usize>,
        history: &'a mut [ContactHistory],
        sums: Sums<'a>,
        meshes: Vec<MeshShare<'a>>,
        result: Result<(), EngineError>,
    }
    // the meshes' histories and face forces, out of the meshes while the parts write them
    let mut mesh_history: Vec<Vec<ContactHistory>> = meshes
        .iter_mut()
        .map(|m| std::mem::take(&mut m.history))
        .collect();
    let mut mesh_face: Vec<Vec<Vector3<f64>>> = meshes
        .iter_mut()
        .map(|m| {
            let mut f = std::mem::take(&mut m.face_force);
            f.fill(Vector3::zeros());
            f
        })
        .collect();
    let meshes_read: &[MeshState] = meshes;
    let row_start = &pairs.row_start;
    let partner = &pairs.partner;
    let image = &pairs.image;
    let constants = &pairs.constants;
    let mut rest: &mut [ContactHistory] = &mut pairs.history;
    let mut mesh_rest: Vec<&mut [ContactHistory]> =
        mesh_history.iter_mut().map(|h| h.as_mut_slice()).collect();
    let mut offset = 0usize;
    let mut mesh_offset = vec![0usize; meshes_read.len()];
    let mut jobs: Vec<Mutex<Job>> = Vec::with_capacity(threads);
    let mut buffer_iter = buffers.iter_mut();
    let mut main_sums = Some(fresh_sums(
        &mut *main.force,
        &mut *main.torque,
        &mut *main.stress,
        &mut *main.gain,
        &mut *main.extra,
    ));
    let mut main_faces = Some(mesh_face.iter_mut());
    for t in 0..threads {
        let (a, b) = (bounds[t], bounds[t + 1]);
        let end = row_start[b] as usize;
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(end - offset);
        rest = tail;
        offset = end;
        let (sums, faces): (Sums, Vec<&mut [Vector3<f64>]>) = if t == 0 {
            let faces = main_faces
                .take()
                .expect("thread 0 writes the meshes' faces");
            (
                main_sums.take().expect("thread 0 writes the main arrays"),
                faces.map(|f| f.as_mut_slice()).collect(),
            )
        } else {
            let buf = buffer_iter.next().expect("one buffer per extra thread");
            let (stress, gain, extra): (&mut [f64], &mut [f64], &mut [f64]) = if MC {
                (&mut buf.stress, &mut buf.gain, &mut buf.extra)
            } else {
                (&mut [], &mut [], &mut [])
            };
            let torque: &mut [Vector3<f64>] = if T { &mut buf.torque } else { &mut [] };
            (
                fresh_sums(&mut buf.force, torque, stress, gain, extra),
                buf.faces.iter_mut().map(|f| f.as_mut_slice()).collect(),
            )
        };
        let mut shares = Vec::with_capacity(meshes_read.len());
        for (((m, hist), off), face) in meshes_read
            .iter()
            .zip(mesh_rest.iter_mut())
            .zip(mesh_offset.iter_mut())
            .zip(faces)
        {
            let first = m.active.partition_point(|&i| (i as usize) < a);
            let last = m.active.partition_point(|&i| (i as usize) < b);
            let end = m.row_start.get(b).map_or(0, |&e| e as usize);
            let (head, tail) = std::mem::take(hist).split_at_mut(end - *off);
            *hist = tail;
            *off = end;
            shares.push(MeshShare {
                active: first..last,
                history: head,
                face,
                total: Vector3::zeros(),
                contacts: 0,
            });
        }
        jobs.push(Mutex::new(Job {
            rows: a..b,
            history: head,
            sums,
            meshes: shares,
            result: Ok(()),
        }));
    }
    // Each member locks only its own job: the locks are never contended.
    team.run(|k| {
        let mut guard = jobs[k].lock().expect("force job");
        let job = &mut *guard;
        if k > 0 {
            // (a buffer is written only from the part's first row on)
            let lo = job.rows.start;
            job.sums.force[lo..].fill(Vector3::zeros());
            if T {
                job.sums.torque[lo..].fill(Vector3::zeros());
            }
            if MC {
                job.sums.stress[lo..].fill(0.0);
                job.sums.gain[lo..].fill(0.0);
                job.sums.extra.fill(0.0);
            }
        }
        if job.rows.start < job.rows.end {
            let list = PairRows {
                rows: job.rows.clone(),
                row_start,
                partner,
                image,
                constants,
                history: &mut *job.history,
            };
            job.result = pair_rows::<MC, H, T>(fr, list, &mut job.sums);
        }
        for (h, share) in job.meshes.iter_mut().enumerate() {
            if job.result.is_err() {
                break;
            }
            if share.active.is_empty() {
                continue;
            }
            let part = MeshPart {
                active: share.active.clone(),
                history: share.history,
                face: share.face,
            };
            match mesh_part::<MC, H, T>(fr, h, &meshes_read[h], part, &mut job.sums) {
                Ok((total, contacts)) => {
                    share.total = total;
                    share.contacts = contacts;
                }
                Err(e) => job.result = Err(e),
            }
        }
    });
    let mut contacts = 0;
    let mut virial = [0.0; 6];
    let mut totals = vec![(Vector3::zeros(), 0usize); meshes_read.len()];
    let mut result = Ok(());
    for job in jobs {
        let job = job.into_inner().expect("force job");
        if result.is_ok() {
            result = job.result;
        }
        contacts += job.sums.contacts;
        for (v, w) in virial.iter_mut().zip(job.sums.virial) {
            *v += w;
        }
        for (t, share) in totals.iter_mut().zip(&job.meshes) {
            t.0 += share.total;
            t.1 += share.contacts;
        }
    }
    drop(mesh_rest);
    for (h, (((m, history), mut face), (total, count))) in meshes
        .iter_mut()
        .zip(mesh_history)
        .zip(mesh_face)
        .zip(totals)
        .enumerate()
    {
        m.history = history;
        for b in buffers.iter() {
            for (a, x) in face.iter_mut().zip(&b.faces[h]) {
                *a += x;
            }
        }
        m.face_force = face;
        m.force = total;
        m.contacts = count;
    }
    result?;
    main.contacts += contacts;
    for (v, w) in main.virial.iter_mut().zip(virial) {
        *v += w;
    }
    if reduce {
        let reduction_started = Instant::now();
        add_buffers::<MC, T>(main, buffers, &bounds, team);
        *reduction += reduction_started.elapsed();
    }
    Ok(())
}

/// Add the buffers over the particles `start..start + force.len()`.
fn add_band<const MC: bool, const T: bool>(
    buffers: &[ThreadBuffer],
    bounds: &[usize],
    start: usize,
    force: &mut [Vector3<f64>],
    torque: &mut [Vector3<f64>],
    stress: &mut [f64],
    gain: &mut [f64],
) {
    let end = start + force.len();
    for (k, b) in buffers.iter().enumerate() {
        let from = bounds[k + 1].clamp(start, end);
        let (o, range) = (from - start, from..end);
        for (a, x) in force[o..].iter_mut().zip(&b.force[range.clone()]) {
            *a += x;
        }
        if T {
            for (a, x) in torque[o..].iter_mut().zip(&b.torque[range.clone()]) {
                *a += x;
            }
        }
        if MC {
            for (a, x) in stress[o..].iter_mut().zip(&b.stress[range.clone()]) {
                *a += x;
            }
            for (a, x) in gain[o..].iter_mut().zip(&b.gain[range]) {
                *a += x;
            }
        }
    }
}

/// Add the buffers to the main arrays: buffer k (of part k + 1) from its part's first row on,
/// each element in member order. A large band is split between the team's threads (the split
/// does not change any sum).
fn add_buffers<const MC: bool, const T: bool>(
    main: &mut Sums,
    buffers: &[ThreadBuffer],
    bounds: &[usize],
    team: &Team,
) {
    let n = main.force.len();
    let lo = bounds[1].min(n);
    let band = n - lo;
    let force = &mut main.force[lo..];
    let torque: &mut [Vector3<f64>] = if T { &mut main.torque[lo..] } else { &mut [] };
    let (stress, gain): (&mut [f64], &mut [f64]) = if MC {
        (&mut main.stress[lo..], &mut main.gain[lo..])
    } else {
        (&mut [], &mut [])
    };
    if band < PARALLEL_REDUCTION {
        add_band::<MC, T>(buffers, bounds, lo, force, torque, stress, gain);
    } else {
        // one chunk of the band per member
        let members = team.members();
        let chunk = band.div_ceil(members);
        /// One member's chunk of the main force, torque, stress and gain arrays.
        type Chunk<'a> = (
            usize,
            &'a mut [Vector3<f64>],
            &'a mut [Vector3<f64>],
            &'a mut [f64],
            &'a mut [f64],
        );
        let mut parts: Vec<Mutex<Chunk>> = Vec::with_capacity(members);
        let (mut f, mut t, mut s, mut g) = (force, torque, stress, gain);
        let mut start = lo;
        for _ in 0..members {
            // (the torque, stress and gain chunks were empty here before: `len.min(t.len())`
            // read the length after `take`, and the band's torques, S_i and gains of the
            // other threads were lost from 2048 particles in the band on)
            let len = chunk.min(f.len());
            let f0 = front(&mut f, len);
            let t0 = front(&mut t, len);
            let s0 = front(&mut s, len);
            let g0 = front(&mut g, len);
            parts.push(Mutex::new((start, f0, t0, s0, g0)));
            start += len;
        }
        team.run(|k| {
            let mut guard = parts[k].lock().expect("reduction chunk");
            let (start, f, t, s, g) = &mut *guard;
            add_band::<MC, T>(buffers, bounds, *start, f, t, s, g);
        });
    }
    // The law variants' extra sums (rare: added on the calling thread, in member order).
    if MC && !main.extra.is_empty() {
        for b in buffers {
            for (a, x) in main.extra.iter_mut().zip(&b.extra) {
                *a += x;
            }
        }
    }
}

/// The bounds of the fused end's chunks ([`post_round`]): about equal work, a particle
/// counting 2 (g_i and the integration) plus 1 for each buffer that covers it (buffer k from
/// `bounds[k + 1]` on).
fn post_bounds(n: usize, bounds: &[usize], members: usize) -> Vec<usize> {
    let cost = |i: usize| -> u64 {
        let covered: usize = bounds[1..bounds.len() - 1]
            .iter()
            .map(|&b| i.saturating_sub(b))
            .sum();
        (2 * i + covered) as u64
    };
    balanced_bounds(n, members, cost)
}

/// The end of a force evaluation in one team round, each member a chunk of the particles
/// ([`post_bounds`]): the buffers added to the main arrays (each element in member order, as
/// [`add_buffers`]), g_i ([`particle_gains`], with each chunk's share of their statistics,
/// returned in chunk order), then the second half of `nve/sphere` for each
/// group of `nve` in order. Every particle's arithmetic is that of the unfused end, whichever
/// thread runs its chunk. The law variants' extra sums are added first, on this thread.
fn post_round<const MC: bool, const T: bool>(
    team: &Team,
    p: &mut Particles,
    st: &mut StressTrace,
    buffers: &[ThreadBuffer],
    bounds: &[usize],
    nve: &[u32],
    dt: f64,
) -> Vec<GainPart> {
    let n = p.len();
    if MC && !st.extra_sum.is_empty() {
        for b in buffers {
            for (a, x) in st.extra_sum.iter_mut().zip(&b.extra) {
                *a += x;
            }
        }
    }
    let members = team.members();
    let chunks = post_bounds(n, bounds, members);
    /// One member's chunk.
    struct Chunk<'a> {
        start: usize,
        /// The chunk's particle arrays: the buffers are added to its force and torque.
        share: NveShare<'a>,
        stress: &'a mut [f64],
        gain_sum: &'a mut [f64],
        gain: &'a mut [f64],
        extra: &'a [f64],
        /// The chunk's gain statistics (with multi-contact).
        gains: Option<GainPart>,
    }
    let mut rest = NveShare::all(p);
    let extras = st.extras;
    let extra_all: &[f64] = &st.extra_sum;
    let (mut s, mut gs, mut g): (&mut [f64], &mut [f64], &mut [f64]) = if MC {
        (&mut st.sum[..n], &mut st.gain_sum[..n], &mut st.gain[..n])
    } else {
        (&mut [], &mut [], &mut [])
    };
    let mut jobs: Vec<Mutex<Chunk>> = Vec::with_capacity(members);
    for k in 0..members {
        let (a, b) = (chunks[k], chunks[k + 1]);
        let len = b - a;
        jobs.push(Mutex::new(Chunk {
            start: a,
            share: rest.take_front(len),
            stress: front(&mut s, len),
            gain_sum: front(&mut gs, len),
            gain: front(&mut g, len),
            extra: if MC && extras.any() {
                &extra_all[EXTRA * a..EXTRA * b]
            } else {
                &[]
            },
            gains: None,
        }));
    }
    team.run(|k| {
        let mut guard = jobs[k].lock().expect("post chunk");
        let c = &mut *guard;
        let torque: &mut [Vector3<f64>] = if T { &mut *c.share.torque } else { &mut [] };
        add_band::<MC, T>(
            buffers,
            bounds,
            c.start,
            c.share.force,
            torque,
            c.stress,
            c.gain_sum,
        );
        if MC {
            c.gains = Some(particle_gains(
                extras,
                c.gain_sum,
                c.extra,
                c.share.radius,
                c.gain,
                c.start,
            ));
        }
        for &group in nve {
            c.share.finish(group, dt);
        }
    });
    jobs.into_iter()
        .filter_map(|c| c.into_inner().expect("post chunk").gains)
        .collect()
}

/// The kernel instance for a combination.
pub(super) fn select_pass(c: KernelConfig) -> PassFn {
    macro_rules! pick {
        ($(($mc:literal, $h:literal, $t:literal, $g:literal)),* $(,)?) => {
            match (c.multicontact, c.history, c.torques, c.gravity) {
                $(($mc, $h, $t, $g) => force_pass::<$mc, $h, $t, $g>,)*
            }
        };
    }
    pick!(
        (false, false, false, false),
        (false, false, false, true),
        (false, false, true, false),
        (false, false, true, true),
        (false, true, false, false),
        (false, true, false, true),
        (false, true, true, false),
        (false, true, true, true),
        (true, false, false, false),
        (true, false, false, true),
        (true, false, true, false),
        (true, false, true, true),
        (true, true, false, false),
        (true, true, false, true),
        (true, true, true, false),
        (true, true, true, true),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_split_reduction_adds_every_sum_of_the_band() {
        let n = 5000;
        let bounds = [0, 1000, n];
        assert!(n - bounds[1] >= PARALLEL_REDUCTION);
        let value = |i: usize| i as f64 + 0.5;
        let buffer = ThreadBuffer {
            force: (0..n).map(|i| Vector3::repeat(value(i))).collect(),
            torque: (0..n).map(|i| Vector3::repeat(2.0 * value(i))).collect(),
            stress: (0..n).map(|i| 3.0 * value(i)).collect(),
            gain: (0..n).map(|i| 4.0 * value(i)).collect(),
            ..ThreadBuffer::default()
        };
        let mut force = vec![Vector3::repeat(1.0); n];
        let mut torque = vec![Vector3::repeat(1.0); n];
        let (mut stress, mut gain) = (vec![1.0; n], vec![1.0; n]);
        let mut main = fresh_sums(&mut force, &mut torque, &mut stress, &mut gain, &mut []);
        let team = Team::new(2).unwrap();
        add_buffers::<true, true>(&mut main, std::slice::from_ref(&buffer), &bounds, &team);
        for i in 0..n {
            let added = if i >= bounds[1] { value(i) } else { 0.0 };
            assert_eq!(force[i], Vector3::repeat(1.0 + added), "force {i}");
            assert_eq!(torque[i], Vector3::repeat(1.0 + 2.0 * added), "torque {i}");
            assert_eq!(stress[i], 1.0 + 3.0 * added, "stress {i}");
            assert_eq!(gain[i], 1.0 + 4.0 * added, "gain {i}");
        }
    }
}
