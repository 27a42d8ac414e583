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
//! [`Team::run`] hands every member (the calling thread is member 0) the same closure with its
//! member index and returns when all have finished, so the closure may borrow the caller's data
//! (as with scoped threads). A panic in a worker is re-raised in the caller.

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
    /// Workers that finished the current round.
    finished: AtomicUsize,
    /// The current round's job (valid while the caller waits in `run`).
    job: UnsafeCell<Option<JobPtr>>,
    /// The first panic payload of a worker in this round.
    panic: Mutex<Option<Box<dyn std::any::Any + Send>>>,
    quit: AtomicBool,
}

// SAFETY: `job` is written only by the caller before it publishes a round (Release on `round`)
// and read by workers after they observe the round (Acquire); the pointee is `Sync` and outlives
// the round because the caller waits for every worker before returning from `run`.
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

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
            finished: AtomicUsize::new(0),
            job: UnsafeCell::new(None),
            panic: Mutex::new(None),
            quit: AtomicBool::new(false),
        });
        let mut workers = Vec::with_capacity(members.saturating_sub(1));
        for index in 1..members.max(2) {
            let shared = Arc::clone(&shared);
            let handle = thread::Builder::new()
                .name(format!("mcdem-worker-{index}"))
                .spawn(move || worker(&shared, index))?;
            workers.push(handle);
        }
        Ok(Team { shared, workers })
    }

    /// Number of members, the caller included.
    pub(crate) fn members(&self) -> usize {
        self.workers.len() + 1
    }

    /// Run `job(k)` for every member k (k = 0 on the calling thread) and wait for all.
    pub(crate) fn run<F: Fn(usize) + Sync>(&self, job: F) {
        let shared = &*self.shared;
        let erased: &(dyn Fn(usize) + Sync) = &job;
        // SAFETY: only the lifetime is erased; `Waiter` below keeps `job` alive (this frame
        // does not return or unwind) until every worker has finished with it.
        let erased: JobPtr = unsafe { std::mem::transmute(erased) };
        unsafe { *shared.job.get() = Some(erased) };
        shared.finished.store(0, Ordering::Relaxed);
        shared.round.fetch_add(1, Ordering::Release);
        for w in &self.workers {
            w.thread().unpark();
        }
        // Waits for the workers when dropped, also if `job(0)` panics here.
        struct Waiter<'a>(&'a Shared, usize);
        impl Drop for Waiter<'_> {
            fn drop(&mut self) {
                let mut spins = 0u32;
                while self.0.finished.load(Ordering::Acquire) < self.1 {
                    spins = spins.wrapping_add(1);
                    if spins % 1024 == 0 {
                        thread::yield_now();
                    } else {
                        std::hint::spin_loop();
                    }
                }
                // SAFETY: no worker reads `job` any more.
                unsafe { *self.0.job.get() = None };
            }
        }
        let waiter = Waiter(shared, self.workers.len());
        job(0);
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

fn worker(shared: &Shared, index: usize) {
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
        // SAFETY: published before `round` (Acquire above); valid until we report `finished`.
        let job = unsafe { (*shared.job.get()).expect("a job is published with each round") };
        let result = catch_unwind(AssertUnwindSafe(|| unsafe { (*job)(index) }));
        if let Err(payload) = result {
            let mut slot = shared.panic.lock().expect("team panic slot");
            slot.get_or_insert(payload);
        }
        shared.finished.fetch_add(1, Ordering::Release);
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
