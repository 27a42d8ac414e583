//! The force evaluation: one kernel instance per combination of the scene's needs, the pair
//! loop on the team's threads with per-thread buffers added in member order.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use nalgebra::Vector3;

use crate::engine::consistent::Scene;
use crate::engine::error::EngineError;
use crate::engine::kernel::{mesh_contacts, pair_rows, plane_contacts, Frame, Sums};
use crate::engine::neighbor::{image_table, PairList};
use crate::engine::particles::Particles;
use crate::engine::team::Team;
use crate::law::{ContactHistory, EvalMode};

use super::{KernelConfig, PassFn, Simulation, ThreadBuffer};

/// The force evaluation for one kernel combination.
pub(super) fn force_pass<const MC: bool, const H: bool, const T: bool, const G: bool>(
    sim: &mut Simulation,
    update_history: bool,
) -> Result<(), EngineError> {
    let step = sim.step;
    let started = Instant::now();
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
    let n = position.len();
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
    let mut sums = Sums {
        force,
        torque,
        stress,
        gain,
        extra,
        contacts: 0,
        virial: [0.0; 6],
    };
    let pairs = &mut sim.neighbor.pairs;
    let pairs_started = Instant::now();
    let mut reduction = Duration::ZERO;
    match &sim.team {
        Some(team) if n > 0 => parallel_pairs::<MC, H, T>(
            &frame,
            pairs,
            &mut sums,
            team,
            &mut sim.buffers,
            &mut reduction,
        )?,
        _ => {
            if n > 0 {
                pair_rows::<MC, H, T>(
                    &frame,
                    0..n,
                    &pairs.row_start,
                    &pairs.partner,
                    &pairs.image,
                    &pairs.constants,
                    &mut pairs.history,
                    &mut sums,
                )?
            }
        }
    }
    let walls_started = Instant::now();
    for (h, plane) in sim.planes.iter_mut().enumerate() {
        plane_contacts::<MC, H, T>(&frame, h, plane, &mut sums)?;
    }
    for (h, mesh) in sim.meshes.iter_mut().enumerate() {
        mesh_contacts::<MC, H, T>(&frame, h, mesh, &mut sums)?;
    }
    let walls_ended = Instant::now();
    let profile = &mut sim.profile;
    profile.pairs += walls_started - pairs_started - reduction;
    profile.reduction += reduction;
    profile.walls += walls_ended - walls_started;
    sim.contacts = sums.contacts;
    sim.virial = sums.virial;
    if MC {
        sim.stress.end_pass(step, id, radius)?;
        if sim.evaluation.mode == EvalMode::Consistent {
            // the warning above g = 0.5 is about the lagged evaluation's stability (§11.2)
            sim.stress.warning = None;
        }
    }
    sim.profile.passes += started.elapsed();
    Ok(())
}

/// The pair loop on the team's threads: contiguous row ranges of about equal pair counts,
/// member 0 writing the main arrays and the others private buffers, then added to the main
/// arrays in member order (so a result depends on the number of threads only through the order
/// of those additions, i.e. to round-off).
pub(super) fn parallel_pairs<const MC: bool, const H: bool, const T: bool>(
    fr: &Frame,
    pairs: &mut PairList,
    main: &mut Sums,
    team: &Team,
    buffers: &mut Vec<ThreadBuffer>,
    reduction: &mut Duration,
) -> Result<(), EngineError> {
    let threads = team.members();
    let n = fr.position.len();
    let total = pairs.partner.len();
    let mut bounds = vec![0usize];
    for t in 1..threads {
        let target = (total * t / threads) as u32;
        let row = pairs.row_start[..n].partition_point(|&s| s < target);
        bounds.push(row.clamp(*bounds.last().unwrap(), n));
    }
    bounds.push(n);
    buffers.resize_with(threads - 1, ThreadBuffer::default);
    for b in buffers.iter_mut() {
        b.force.resize(n, Vector3::zeros());
        b.torque.resize(n, Vector3::zeros());
        if MC {
            b.stress.resize(n, 0.0);
            b.gain.resize(n, 0.0);
            b.extra.resize(main.extra.len(), 0.0);
        }
    }

    struct Job<'a> {
        rows: std::ops::Range<usize>,
        history: &'a mut [ContactHistory],
        sums: Sums<'a>,
        zero: bool,
        result: Result<(), EngineError>,
    }
    let row_start = &pairs.row_start;
    let partner = &pairs.partner;
    let image = &pairs.image;
    let constants = &pairs.constants;
    let mut rest: &mut [ContactHistory] = &mut pairs.history;
    let mut offset = 0usize;
    let mut jobs: Vec<Mutex<Job>> = Vec::with_capacity(threads);
    let mut buffer_iter = buffers.iter_mut();
    let mut main_sums = Some(Sums {
        force: &mut *main.force,
        torque: &mut *main.torque,
        stress: &mut *main.stress,
        gain: &mut *main.gain,
        extra: &mut *main.extra,
        contacts: 0,
        virial: [0.0; 6],
    });
    for t in 0..threads {
        let (a, b) = (bounds[t], bounds[t + 1]);
        let end = row_start[b] as usize;
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(end - offset);
        rest = tail;
        offset = end;
        let sums = if t == 0 {
            main_sums.take().expect("thread 0 writes the main arrays")
        } else {
            let buf = buffer_iter.next().expect("one buffer per extra thread");
            let (stress, gain, extra): (&mut [f64], &mut [f64], &mut [f64]) = if MC {
                (&mut buf.stress, &mut buf.gain, &mut buf.extra)
            } else {
                (&mut [], &mut [], &mut [])
            };
            Sums {
                force: &mut buf.force,
                torque: &mut buf.torque,
                stress,
                gain,
                extra,
                contacts: 0,
                virial: [0.0; 6],
            }
        };
        jobs.push(Mutex::new(Job {
            rows: a..b,
            history: head,
            sums,
            zero: t > 0,
            result: Ok(()),
        }));
    }
    // Each member locks only its own job: the locks are never contended.
    team.run(|k| {
        let mut guard = jobs[k].lock().expect("pair job");
        let job = &mut *guard;
        if job.zero {
            job.sums.force.fill(Vector3::zeros());
            if T {
                job.sums.torque.fill(Vector3::zeros());
            }
            if MC {
                job.sums.stress.fill(0.0);
                job.sums.gain.fill(0.0);
                job.sums.extra.fill(0.0);
            }
        }
        if job.rows.start < job.rows.end {
            job.result = pair_rows::<MC, H, T>(
                fr,
                job.rows.clone(),
                row_start,
                partner,
                image,
                constants,
                job.history,
                &mut job.sums,
            );
        }
    });
    let mut contacts = 0;
    let mut virial = [0.0; 6];
    for job in jobs {
        let job = job.into_inner().expect("pair job");
        job.result?;
        contacts += job.sums.contacts;
        for (v, w) in virial.iter_mut().zip(job.sums.virial) {
            *v += w;
        }
    }
    main.contacts += contacts;
    for (v, w) in main.virial.iter_mut().zip(virial) {
        *v += w;
    }

    // Add the buffers to the main arrays, each member over its own range of particles.
    let reduction_started = Instant::now();
    let chunk = n.div_ceil(threads);
    /// One member's range of the main force, torque, stress and gain arrays.
    type Range<'a> = (
        &'a mut [Vector3<f64>],
        &'a mut [Vector3<f64>],
        &'a mut [f64],
        &'a mut [f64],
    );
    let parts: Vec<Mutex<Range>> = {
        let mut force = &mut *main.force;
        let mut torque: &mut [Vector3<f64>] = if T { &mut *main.torque } else { &mut [] };
        let mut stress: &mut [f64] = if MC { &mut *main.stress } else { &mut [] };
        let mut gain: &mut [f64] = if MC { &mut *main.gain } else { &mut [] };
        (0..threads)
            .map(|_| {
                // (the lengths are read before `take` empties the slices)
                let (nf, nt, ns, ng) = (
                    chunk.min(force.len()),
                    chunk.min(torque.len()),
                    chunk.min(stress.len()),
                    chunk.min(gain.len()),
                );
                let (f, f_rest) = std::mem::take(&mut force).split_at_mut(nf);
                force = f_rest;
                let (t, t_rest) = std::mem::take(&mut torque).split_at_mut(nt);
                torque = t_rest;
                let (s, s_rest) = std::mem::take(&mut stress).split_at_mut(ns);
                stress = s_rest;
                let (g, g_rest) = std::mem::take(&mut gain).split_at_mut(ng);
                gain = g_rest;
                Mutex::new((f, t, s, g))
            })
            .collect()
    };
    let buffers = &*buffers;
    team.run(|k| {
        let mut guard = parts[k].lock().expect("reduction range");
        let (force, torque, stress, gain) = &mut *guard;
        // (members past the last particle have an empty range: more threads than particles)
        let start = (k * chunk).min(n);
        for b in buffers {
            let range = start..start + force.len();
            for (a, x) in force.iter_mut().zip(&b.force[range.clone()]) {
                *a += x;
            }
            if T {
                for (a, x) in torque.iter_mut().zip(&b.torque[range.clone()]) {
                    *a += x;
                }
            }
            if MC {
                for (a, x) in stress.iter_mut().zip(&b.stress[range.clone()]) {
                    *a += x;
                }
                for (a, x) in gain.iter_mut().zip(&b.gain[range]) {
                    *a += x;
                }
            }
        }
    });
    // The law variants' extra sums (rare: added on the calling thread, in member order).
    if MC && !main.extra.is_empty() {
        for b in buffers {
            for (a, x) in main.extra.iter_mut().zip(&b.extra) {
                *a += x;
            }
        }
    }
    *reduction += reduction_started.elapsed();
    Ok(())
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
