//! A fixed loop of contact evaluations, for instruction counting with
//! `valgrind --tool=callgrind target/release/examples/contact_loop` (counts are repeatable on a
//! shared machine, unlike timings). Prints ns per evaluation as a rough figure too; with a second
//! argument `independent`, also for 256 contacts evaluated in turn.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let law = common::cdt_law();
    let r = 1e-4;
    let mass = 1541.1 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let (mut input, mut h) = common::one_contact(r, mass, 0.512 * mass);
    let k_ = law.contact_constants(input.radius_i, input.radius_j, input.mass_i, input.mass_j);
    let mut sum = 0.0;
    let t = Instant::now();
    for i in 0..n {
        input.overlap = 4.6e-6 + 1e-12 * (i & 7) as f64;
        let out = law
            .evaluate_with_constants(&k_, black_box(&input), &mut h)
            .unwrap();
        sum += out.force_i.x;
        h.max_overlap = 5e-6;
    }
    let ns = t.elapsed().as_nanos() as f64 / n as f64;
    println!("{n} evaluations, {ns:.1} ns each (checksum {sum:e})");
    // The same over 256 contacts with their own histories (no chain between evaluations).
    if std::env::args().nth(2).as_deref() != Some("independent") {
        return;
    }
    let mut hs = vec![h; 256];
    let t = Instant::now();
    for i in 0..n {
        let k = i & 255;
        input.overlap = 4.6e-6 + 1e-12 * (k & 7) as f64;
        let out = law
            .evaluate_with_constants(&k_, black_box(&input), &mut hs[k])
            .unwrap();
        sum += out.force_i.x;
        hs[k].max_overlap = 5e-6;
    }
    let ns = t.elapsed().as_nanos() as f64 / n as f64;
    println!("{n} evaluations over 256 contacts, {ns:.1} ns each (checksum {sum:e})");
}
