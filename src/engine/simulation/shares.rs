//! The per-particle fixes on the team's threads: member k integrates the particles of its share,
//! the rows it evaluated in the last force evaluation, so that their positions and velocities
//! stay in that core's cache. Every particle's arithmetic is the same whichever thread does it:
//! the results do not depend on the number of threads.

use std::sync::Mutex;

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

/// `nve/sphere` (the first half when `first`, else the second) on the team's threads, each
/// its share, or on this thread without a team or with fewer than [`PARALLEL_INTEGRATION`]
/// particles.
pub(super) fn nve(
    team: Option<&Team>,
    shares: &[usize],
    p: &mut Particles,
    group: u32,
    dt: f64,
    first: bool,
) {
    let n = p.len();
    let team = team.filter(|_| n >= PARALLEL_INTEGRATION);
    let bounds = match team {
        Some(team) => share_bounds(shares, n, team.members()),
        None => vec![0, n],
    };
    let parts: Vec<Mutex<NveShare>> = NveShare::split(p, &bounds)
        .into_iter()
        .map(Mutex::new)
        .collect();
    let work = |k: usize| {
        let mut share = parts[k].lock().expect("nve share");
        if first {
            share.initial(group, dt);
        } else {
            share.finish(group, dt);
        }
    };
    match team {
        Some(team) => team.run(work),
        None => work(0),
    }
}
