//! A fixed team of worker threads that wait for work by spinning, for the force pass.
//!
//! Why not a thread pool: the pair loop of one step takes a few hundred microseconds, and between
//! two steps the engine runs serial code (integration, walls, neighbour checks). A pool's idle
//! threads go to sleep in that gap and must be woken by the OS for the next step; on the
//! project's 2-core virtual machine that costs about 40 µs per wake-up (a rayon
//! `install` + `join` after a pause: 81 µs, against 20 µs back to back), which ate the whole gain
//! of the second core on decks of a few thousand spheres. Team workers instead spin for a while
//! (`SPIN_LIMIT`) after each job and only then park, so consecutive steps reach them in well
//! under a microsecond; an idle team parks and costs nothing.
//!
//! [`Team::run`] runs the same closure once for every part index 0..members and returns when all
//! parts are done, so the closure may borrow the caller's data (as with scoped threads). The
//! members *claim* the parts (an atomic counter), the calling thread included: on a machine
//! whose cores are busy with other processes a worker may not get a core for milliseconds, and
//! the caller then does that worker's part itself instead of waiting for it (a worker that
//! arrives after the round is over does nothing). Which thread ran a part does not change what
//! the part computes, so results stay the same bit for bit. A panic in a part is re-raised in the
//! caller.

use std::cell::UnsafeCell;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

/// How long an idle worker spins before it parks.
const SPIN_LIMIT: Duration = Duration::from_millis(2);

/// The job of one round, as a lifetime-erased pointer to the caller's closure.
type JobPtr = *const (dyn Fn(usize) + Sync);

struct Shared {
    /// Round counter: the caller increments it to publish a job.
    round: AtomicU64,
    /// The last round the caller has closed (no worker may start on it any more).
    closed: AtomicU64,
    /// The next part to claim in the current round.
    next: AtomicUsize,
    /// Parts finished in the current round.
    done: AtomicUsize,
    /// Parts of the current round.
    parts: AtomicUsize,
    /// Workers inside the current round (between claiming and reporting).
    active: AtomicUsize,
    /// The current round's job (valid while the caller waits in `run`).
    job: UnsafeCell<Option<JobPtr>>,
    /// The first panic payload of a part in this round.
    panic: Mutex<Option<Box<dyn std::any::Any + Send>>>,
    quit: AtomicBool,
    /// Nanoseconds the caller has waited for the workers after it found no part left to claim.
    waited: AtomicU64,
}

// SAFETY: `job` is written only by the caller before it publishes a round (Release on `round`)
// and read by workers after they observe the round (Acquire) and have registered in `active`
// while the round was not closed; the caller closes the round and waits for `active` to drop to
// zero before it returns from `run` (SeqCst on both sides: either the worker sees the round
// closed, or the caller sees the worker active). The pointee is `Sync`.
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

impl Shared {
    /// Claim and run parts of the current round until none is left.
    fn claim(&self, job: &(dyn Fn(usize) + Sync)) {
        let parts = self.parts.load(Ordering::Acquire);
        loop {
            let k = self.next.fetch_add(1, Ordering::AcqRel);
            if k >= parts {
                return;
            }
            if let Err(payload) = catch_unwind(AssertUnwindSafe(|| job(k))) {
                let mut slot = self.panic.lock().expect("team panic slot");
                slot.get_or_insert(payload);
            }
            self.done.fetch_add(1, Ordering::AcqRel);
        }
    }
}

/// `members − 1` spinning worker threads plus the calling thread.
pub(crate) struct Team {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
}

impl Team {
    /// A team of `members` (≥ 2) threads: the caller and `members − 1` workers.
    pub(crate) fn new(members: usize) -> std::io::Result<Team> {
        let shared = Arc::new(Shared {
            round: AtomicU64::new(0),
            closed: AtomicU64::new(0),
            next: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
            parts: AtomicUsize::new(0),
            active: AtomicUsize::new(0),
            job: UnsafeCell::new(None),
            panic: Mutex::new(None),
            quit: AtomicBool::new(false),
            waited: AtomicU64::new(0),
        });
        let mut workers = Vec::with_capacity(members.saturating_sub(1));
        for index in 1..members.max(2) {
            let shared = Arc::clone(&shared);
            let handle = thread::Builder::new()
                .name(format!("mcdem-worker-{index}"))
                .spawn(move || worker(&shared))?;
            workers.push(handle);
        }
        Ok(Team { shared, workers })
    }

    /// Number of members, the caller included.
    pub(crate) fn members(&self) -> usize {
        self.workers.len() + 1
    }

    /// The time the calling thread has spent waiting for the workers, after it found no part
    /// left to claim, over all rounds so far.
    pub(crate) fn waited(&self) -> Duration {
        Duration::from_nanos(self.shared.waited.load(Ordering::Relaxed))
    }

    /// Run `job(k)` once for every part k in 0..members (each on whichever member claims it,
    /// the calling thread included) and wait for all.
    pub(crate) fn run<F: Fn(usize) + Sync>(&self, job: F) {
        let shared = &*self.shared;
        let erased: &(dyn Fn(usize) + Sync) = &job;
        // SAFETY: only the lifetime is erased; `Waiter` below keeps `job` alive (this frame
        // does not return or unwind) until no worker can use it any more.
        let erased: JobPtr = unsafe { std::mem::transmute(erased) };
        unsafe { *shared.job.get() = Some(erased) };
        let parts = self.members();
        shared.parts.store(parts, Ordering::Relaxed);
        shared.next.store(0, Ordering::Relaxed);
        shared.done.store(0, Ordering::Relaxed);
        let round = shared.round.fetch_add(1, Ordering::Release) + 1;
        for w in &self.workers {
            w.thread().unpark();
        }
        // Waits for the parts and closes the round when dropped, also if `claim` panics here.
        struct Waiter<'a> {
            shared: &'a Shared,
            parts: usize,
            round: u64,
        }
        impl Drop for Waiter<'_> {
            fn drop(&mut self) {
                let s = self.shared;
                let started = Instant::now();
                let mut spins = 0u32;
                let mut wait = |until: &dyn Fn() -> bool| {
                    while !until() {
                        spins = spins.wrapping_add(1);
                        if spins % 1024 == 0 {
                            thread::yield_now();
                        } else {
                            std::hint::spin_loop();
                        }
                    }
                };
                // (parts claimed by a worker that is running them)
                wait(&|| s.done.load(Ordering::Acquire) >= self.parts);
                s.closed.store(self.round, Ordering::SeqCst);
                wait(&|| s.active.load(Ordering::SeqCst) == 0);
                // SAFETY: no worker reads `job` any more.
                unsafe { *s.job.get() = None };
                let waited = started.elapsed().as_nanos() as u64;
                s.waited.fetch_add(waited, Ordering::Relaxed);
            }
        }
        let waiter = Waiter {
            shared,
            parts,
            round,
        };
        shared.claim(&job);
        drop(waiter);
        let payload = shared.panic.lock().expect("team panic slot").take();
        if let Some(payload) = payload {
            resume_unwind(payload);
        }
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        self.shared.quit.store(true, Ordering::Release);
        self.shared.round.fetch_add(1, Ordering::Release);
        for w in self.workers.drain(..) {
            w.thread().unpark();
            let _ = w.join();
        }
    }
}

fn worker(shared: &Shared) {
    let mut seen = 0u64;
    loop {
        // Wait for the next round: spin, then park (an unpark or the timeout re-checks).
        let started = Instant::now();
        let mut spins = 0u32;
        let round = loop {
            let r = shared.round.load(Ordering::Acquire);
            if r != seen {
                break r;
            }
            spins = spins.wrapping_add(1);
            if spins % 256 == 0 && started.elapsed() > SPIN_LIMIT {
                thread::park_timeout(Duration::from_millis(50));
            } else {
                std::hint::spin_loop();
            }
        };
        seen = round;
        if shared.quit.load(Ordering::Acquire) {
            return;
        }
        shared.active.fetch_add(1, Ordering::SeqCst);
        if shared.closed.load(Ordering::SeqCst) < round {
            // SAFETY: published before `round` (Acquire above); the round is not closed and we
            // are registered in `active`, so the caller keeps the job alive until we leave.
            let job = unsafe { (*shared.job.get()).expect("a job is published with each round") };
            shared.claim(unsafe { &*job });
        }
        shared.active.fetch_sub(1, Ordering::SeqCst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    #[test]
    fn every_member_runs_once_per_round_and_sees_borrowed_data() {
        let team = Team::new(3).unwrap();
        assert_eq!(team.members(), 3);
        let data: Vec<u64> = (1..=300).collect();
        for round in 0..200u64 {
            let sums: Vec<AtomicU64> = (0..3).map(|_| AtomicU64::new(0)).collect();
            team.run(|k| {
                let part: u64 = data[k * 100..(k + 1) * 100].iter().sum();
                sums[k].fetch_add(part + round, Ordering::Relaxed);
            });
            let total: u64 = sums.iter().map(|s| s.load(Ordering::Relaxed)).sum();
            assert_eq!(total, 300 * 301 / 2 + 3 * round);
        }
    }

    #[test]
    fn a_worker_panic_reaches_the_caller_and_the_team_survives() {
        let team = Team::new(2).unwrap();
        let caught = catch_unwind(AssertUnwindSafe(|| {
            team.run(|k| {
                if k == 1 {
                    panic!("worker failure");
                }
            })
        }));
        assert!(caught.is_err());
        let ran = AtomicUsize::new(0);
        team.run(|_| {
            ran.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(ran.load(Ordering::Relaxed), 2);
    }

    #[test]
    fn an_idle_team_wakes_up() {
        let team = Team::new(2).unwrap();
        thread::sleep(SPIN_LIMIT * 3);
        let ran = AtomicUsize::new(0);
        team.run(|_| {
            ran.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(ran.load(Ordering::Relaxed), 2);
    }
}
