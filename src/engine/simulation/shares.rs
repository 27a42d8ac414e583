//! The per-particle fixes on the team's threads: member k integrates the particles of its share,
//! the rows it evaluated in the last force evaluation, so that their positions and velocities
//! stay in that core's cache. Every particle's arithmetic is the same whichever thread does it:
//! the results do not depend on the number of threads.

use std::sync::Mutex;

use nalgebra::Vector3;

use crate::engine::domain::Domain;
use crate::engine::fixes::NveShare;
use crate::engine::particles::Particles;
use crate::engine::team::Team;

/// The share bounds for `n` particles: `shares` (the last force evaluation's split) when it
/// fits, else equal ranges.
pub(super) fn share_bounds(shares: &[usize], n: usize, members: usize) -> Vec<usize> {
    if shares.len() == members + 1 && shares.last() == Some(&n) {
        return shares.to_vec();
    }
    (0..=members).map(|k| n * k / members).collect()
}

/// From this many particles `nve/sphere` runs on the team. Below, a team round (a chance for
/// the caller to wait for a worker the scheduler has not run) costs more than half the
/// integration: on the 0.8 mm RVE (698 spheres, load 7) two threads took 0.78× of one thread's
/// speed end to end with it on the team, 0.89× without.
const PARALLEL_INTEGRATION: usize = 4096;

/// The neighbour check of the next force evaluation, done by the first half of `nve/sphere`
/// on the team right after it moved each share (when nothing else moves particles before the
/// evaluation): whether a particle moved more than the trigger distance since the last build,
/// and whether one is not finite or outside the box (then the caller repeats the check on one
/// thread for its exact error).
pub(super) struct MoveCheck<'a> {
    /// The positions at the last neighbour build.
    pub(super) built_at: &'a [Vector3<f64>],
    /// The squared trigger distance.
    pub(super) trigger: f64,
    /// The box.
    pub(super) domain: &'a Domain,
}

/// What [`MoveCheck`] found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Moved {
    /// Some particle moved more than the trigger distance.
    pub(super) far: bool,
    /// Some position is not finite or outside the box.
    pub(super) bad: bool,
}

/// `nve/sphere` (the first half when `first`, else the second) on the team's threads, each
/// its share, or on this thread without a team or with fewer than [`PARALLEL_INTEGRATION`]
/// particles. With `check` and the team, each share is checked after it moved
/// ([`MoveCheck`]; the result is returned), else `None`.
pub(super) fn nve(
    team: Option<&Team>,
    shares: &[usize],
    p: &mut Particles,
    group: u32,
    dt: f64,
    first: bool,
    check: Option<MoveCheck>,
) -> Option<Moved> {
    let n = p.len();
    let team = team.filter(|_| n >= PARALLEL_INTEGRATION);
    let bounds = match team {
        Some(team) => share_bounds(shares, n, team.members()),
        None => vec![0, n],
    };
    let check = check.filter(|_| team.is_some() && first);
    let parts: Vec<Mutex<(NveShare, usize, Moved)>> = NveShare::split(p, &bounds)
        .into_iter()
        .zip(&bounds)
        .map(|(share, &start)| Mutex::new((share, start, Moved::default())))
        .collect();
    let work = |k: usize| {
        let mut guard = parts[k].lock().expect("nve share");
        let (share, start, moved) = &mut *guard;
        if first {
            share.initial(group, dt);
        } else {
            share.finish(group, dt);
        }
        if let Some(c) = &check {
            let built = &c.built_at[*start..*start + share.position().len()];
            for (x, b) in share.position().iter().zip(built) {
                moved.bad |= !(x.x.is_finite() && x.y.is_finite() && x.z.is_finite())
                    || c.domain.outside(x).is_some();
                moved.far |= (x - b).norm_squared() > c.trigger;
            }
        }
    };
    match team {
        Some(team) => team.run(work),
        None => work(0),
    }
    check.map(|_| {
        parts.into_iter().fold(Moved::default(), |m, part| {
            let (_, _, k) = part.into_inner().expect("nve share");
            Moved {
                far: m.far || k.far,
                bad: m.bad || k.bad,
            }
        })
    })
}
