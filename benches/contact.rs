//! Cost of one full contact evaluation (normal + multi-contact + damping + tangential history +
//! CDT rolling) through the public law API. Run: `cargo bench --bench contact`.
//! Goal (issue 2): under 30 ns per evaluation on the project's 2-core machine.
//!
//! Four figures:
//! * `64 contacts, one at a time`: a set of 64 different contacts (overlaps, directions,
//!   velocities, loading, un/reloading, sticking and sliding), each evaluated once per iteration
//!   with its own history and constants cached, as an engine's force loop does (criterion's time
//!   is per set of 64; the line printed after the group gives ns per contact).
//! * `one contact repeated`: the same contact again and again (its tangential history carries
//!   from one evaluation to the next, so this measures a chain of dependent evaluations).
//! * `64 contacts, 8 at a time`: the same 64 contacts through the lanes law
//!   (`PairLaw::evaluate_lanes`, what `mcdem run` uses), portable and compiled for AVX2.
//! * `constants per call`: as `one contact repeated`, computing R*, m*, k1, δ*_max each time (what
//!   the LIGGGHTS plugin did before it kept R*, √R* and the slope of k2* in the contact history).

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use mcdem::law::lanes::{LaneContact, LaneInput, LANES};
use mcdem::law::{ContactConstants, ContactHistory, ContactInput, PairLaw};
use nalgebra::Vector3;

const RADIUS: f64 = 1e-4;
const DENSITY: f64 = 1541.1;

fn mass(r: f64) -> f64 {
    DENSITY * 4.0 / 3.0 * std::f64::consts::PI * r * r * r
}

/// The single contact of the `one contact repeated` figures, on its un/reloading branch.
fn one_contact() -> (ContactInput<'static>, ContactHistory) {
    common::one_contact(RADIUS, mass(RADIUS), mass(0.8 * RADIUS))
}

/// 64 different contacts: k cycles through loading (δ_max < δ), un/reloading (δ_max > δ),
/// sticking (small ξ) and sliding (large ξ), with directions and velocities varying smoothly;
/// one adhesive reset.
fn contact_set(law: &PairLaw) -> Vec<(ContactInput<'static>, ContactConstants, ContactHistory)> {
    (0..64)
        .map(|k| {
            let t = k as f64 / 64.0;
            let phase = 2.0 * std::f64::consts::PI * t;
            let normal = Vector3::new(phase.cos() * 0.8, phase.sin() * 0.8, 0.6);
            let tangent = Vector3::new(-phase.sin(), phase.cos(), 0.0);
            let (ri, rj) = (RADIUS * (0.8 + 0.4 * t), RADIUS * (1.2 - 0.3 * t));
            let overlap = 1e-6 + 5e-6 * ((k * 37) % 64) as f64 / 64.0;
            // With k2/k1 = 120 the un/reloading branch spans δ_max down to ≈ 0.995 δ_max (below
            // it the contact is adhesive and δ_max is reset): un/reloading contacts sit within
            // it, and one contact in 64 reaches the adhesive reset.
            let max_overlap = if k == 63 {
                1.3 * overlap
            } else if k % 2 == 0 {
                0.5 * overlap
            } else {
                (1.0 + 0.004 * t) * overlap
            };
            let xi = if k % 4 < 2 { 1e-9 } else { 2e-6 };
            let input = ContactInput {
                normal,
                overlap,
                radius_i: ri,
                radius_j: rj,
                mass_i: mass(ri),
                mass_j: mass(rj),
                velocity_i: tangent * 0.01 - normal * (0.02 * (t - 0.5)),
                velocity_j: Vector3::new(0.001, 0.0, 0.0),
                omega_i: Vector3::new(0.0, 0.0, 3.0 * t),
                omega_j: Vector3::new(1.0 - t, 0.0, 0.0),
                trace_i: 2e7 * (1.0 + t),
                trace_j: 3e7,
                dt: 1e-8,
                update_history: true,
                ..Default::default()
            };
            let constants = law.contact_constants(ri, rj, input.mass_i, input.mass_j);
            let history = ContactHistory {
                max_overlap,
                tangential_displacement: (tangent * xi).into(),
                ..Default::default()
            };
            (input, constants, history)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let law = common::cdt_law();

    let set = contact_set(&law);
    let start: Vec<ContactHistory> = set.iter().map(|s| s.2).collect();
    let mut histories = start.clone();
    let mut group = c.benchmark_group("contact evaluate");
    group.throughput(Throughput::Elements(set.len() as u64));
    group.bench_function("64 contacts, one at a time (cached constants)", |b| {
        b.iter(|| scalar_set(&law, &set, &mut histories, &start))
    });
    // The same 64 contacts LANES at a time (PairLaw::evaluate_lanes), every output consumed.
    let lanes: Vec<LaneInput> = set
        .chunks(LANES)
        .map(|chunk| {
            let mut l = LaneInput::default();
            for (k, (input, constants, history)) in chunk.iter().enumerate() {
                l.set(
                    k,
                    &LaneContact {
                        normal: input.normal,
                        overlap: input.overlap,
                        radius_i: input.radius_i,
                        radius_j: input.radius_j,
                        relative_velocity: input.velocity_i - input.velocity_j,
                        omega_i: input.omega_i,
                        omega_j: input.omega_j,
                        trace_i: input.trace_i,
                        trace_j: input.trace_j,
                        constants,
                        history,
                    },
                );
            }
            l
        })
        .collect();
    // Lanes the lanes hand back (here the contacts that reach the adhesive branch) go through
    // the scalar law, as in the engine: the figure covers the same work as `contacts`.
    let handed_back: usize = lanes
        .iter()
        .map(|l| {
            let m = law.evaluate_lanes(l, 1e-8, true).scalar;
            (0..LANES).filter(|&k| m.lane(k)).count()
        })
        .sum();
    println!(
        "lanes: {handed_back} of {} contacts handed to the scalar law",
        set.len()
    );
    let mut scratch = start.clone();
    group.bench_function("64 contacts, 8 at a time (portable lanes)", |b| {
        b.iter(|| lanes_portable(&law, &lanes, &set, &mut scratch))
    });
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        group.bench_function("64 contacts, 8 at a time (AVX2 lanes)", |b| {
            // SAFETY: AVX2 is present (checked above).
            b.iter(|| unsafe { lanes_avx2(&law, &lanes, &set, &mut scratch) })
        });
    }
    group.finish();

    // The figures per contact, timed here directly (best of 7 rounds of 2000 sets).
    let per_contact = |f: &mut dyn FnMut()| {
        (0..7)
            .map(|_| {
                let t = std::time::Instant::now();
                for _ in 0..2000 {
                    f();
                }
                t.elapsed().as_secs_f64() * 1e9 / (2000.0 * set.len() as f64)
            })
            .fold(f64::INFINITY, f64::min)
    };
    let one = per_contact(&mut || scalar_set(&law, &set, &mut histories, &start));
    let portable = per_contact(&mut || lanes_portable(&law, &lanes, &set, &mut scratch));
    #[cfg(target_arch = "x86_64")]
    let avx2 = std::arch::is_x86_feature_detected!("avx2").then(|| {
        // SAFETY: AVX2 is present (checked).
        per_contact(&mut || unsafe { lanes_avx2(&law, &lanes, &set, &mut scratch) })
    });
    #[cfg(not(target_arch = "x86_64"))]
    let avx2: Option<f64> = None;
    println!(
        "ns per full contact evaluation (normal, multi-contact, damping, tangential history, CDT rolling), 64 different contacts: one at a time {one:.1}; {LANES} at a time {portable:.1} (portable), {} (AVX2)",
        avx2.map_or("n/a".to_string(), |t| format!("{t:.1}"))
    );

    let (input, start) = one_contact();
    let constants =
        law.contact_constants(input.radius_i, input.radius_j, input.mass_i, input.mass_j);
    let mut history = start;
    c.bench_function(
        "contact evaluate: one contact repeated (cached constants)",
        |b| {
            b.iter(|| {
                let out = law
                    .evaluate_with_constants(&constants, black_box(&input), &mut history)
                    .unwrap();
                black_box(out.force_i);
                history.max_overlap = start.max_overlap;
            })
        },
    );
    let mut history = start;
    c.bench_function(
        "contact evaluate: one contact repeated (constants per call)",
        |b| {
            b.iter(|| {
                let out = law.evaluate(black_box(&input), &mut history).unwrap();
                black_box(out.force_i);
                history.max_overlap = start.max_overlap;
            })
        },
    );
}

type Set = [(ContactInput<'static>, ContactConstants, ContactHistory)];

/// Every contact of `set` through the scalar law, each with its own history (restored from
/// `start` afterwards); the outputs the engine uses are consumed.
#[inline(never)]
fn scalar_set(
    law: &PairLaw,
    set: &Set,
    histories: &mut [ContactHistory],
    start: &[ContactHistory],
) {
    for ((input, constants, _), history) in set.iter().zip(histories.iter_mut()) {
        let out = law
            .evaluate_with_constants(constants, black_box(input), history)
            .unwrap();
        black_box(out.force_i);
        black_box(out.torque_i);
        black_box(out.torque_j);
        black_box(out.stress_i);
        black_box(out.stress_j);
    }
    histories.copy_from_slice(start);
}

/// Every batch of `lanes` through the law, the lanes it hands back through the scalar law
/// (on a copy of their history in `scratch`).
#[inline(always)]
fn lanes_body(law: &PairLaw, lanes: &[LaneInput], set: &Set, scratch: &mut [ContactHistory]) {
    for (b, l) in lanes.iter().enumerate() {
        let out = law.evaluate_lanes(black_box(l), 1e-8, true);
        for k in 0..LANES {
            if out.scalar.lane(k) {
                let (input, constants, history) = &set[b * LANES + k];
                scratch[b * LANES + k] = *history;
                let o = law.evaluate_with_constants(constants, input, &mut scratch[b * LANES + k]);
                black_box(o.unwrap().force_i);
            }
        }
        black_box(out);
    }
}

#[inline(never)]
fn lanes_portable(law: &PairLaw, lanes: &[LaneInput], set: &Set, scratch: &mut [ContactHistory]) {
    lanes_body(law, lanes, set, scratch)
}

/// [`lanes_body`] compiled for AVX2 (as the engine's pair loop is).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn lanes_avx2(
    law: &PairLaw,
    lanes: &[LaneInput],
    set: &Set,
    scratch: &mut [ContactHistory],
) {
    lanes_body(law, lanes, set, scratch)
}

criterion_group!(benches, bench);
criterion_main!(benches);
