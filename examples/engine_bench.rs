//! Throughput of the engine on a dense packing:
//! `cargo run --release --example engine_bench -- [cells] [steps] [threads] [law] [scene]`.
//!
//! * scene `plates` (default): a jittered, polydisperse fcc packing of 4·cells²·(cells/2)
//!   spheres at ~12 contacts per particle, periodic in x and y, between a fixed bottom plate
//!   and a top plate (both two-triangle meshes) moving down, with gravity;
//! * scene `fcc`: the packing of `tests/liggghts/bench_dense.in` (4·cells³ spheres, periodic
//!   fcc with 6 µm overlaps and random 2 µm displacements, no walls), for a side-by-side with
//!   LIGGGHTS;
//! * law `paper` (default): Table 3 ratios, β = 1.3, tangential history, CDT rolling;
//!   law `hertz`: the elastic limit (LIGGGHTS `hertz tangential history`).
//!
//! `nve/sphere` on all particles. Prints ns per particle-step.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

/// CPU time of the whole process (all threads), s: unlike wall time, not inflated when the
/// machine is shared.
fn cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

use mcdem::engine::{
    sphere_mass, Domain, Gravity, LawTable, NeighborSettings, ParticleSpec, Simulation, TriMesh,
    GROUP_ALL,
};
use mcdem::law::{Material, Options, PairCoefficients, PairKind, PairLaw, Rolling};
use nalgebra::Vector3;

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .take(3)
        .map(|a| a.parse().expect("numbers: cells steps threads"))
        .collect();
    let cells = args.first().copied().unwrap_or(12);
    let steps = args.get(1).copied().unwrap_or(500);
    let threads = args.get(2).copied().unwrap_or(1);
    let words: Vec<String> = std::env::args().skip(4).collect();
    let hertz = words.first().map(|w| w == "hertz").unwrap_or(false);
    let fcc = words.get(1).map(|w| w == "fcc").unwrap_or(false);

    let r = 1e-4;
    let overlap = 0.03 * r;
    let a = (2.0 * r - overlap) * std::f64::consts::SQRT_2;
    let (nx, nz) = (cells, cells / 2);
    let (lx, lz) = (nx as f64 * a, nz as f64 * a);
    let particle = common::particle();
    let steel = Material {
        youngs_modulus: 7.62e10,
        poissons_ratio: 0.31,
    };
    let coefficients = common::paper_coefficients(0.352, 1.3);
    let (coefficients, options) = if hertz {
        (PairCoefficients::hertz(0.352, 0.561), Options::default())
    } else {
        (
            coefficients,
            Options {
                rolling: Rolling::Cdt,
                ..Options::default()
            },
        )
    };
    let mut laws = LawTable::new(2);
    laws.set_material(1, particle).unwrap();
    laws.set_material(2, steel).unwrap();
    laws.set_pair(
        1,
        1,
        PairLaw::new(
            &particle,
            &particle,
            &coefficients,
            &options,
            PairKind::Particle,
        )
        .unwrap(),
    )
    .unwrap();
    laws.set_wall(
        1,
        2,
        PairLaw::new(&particle, &steel, &coefficients, &options, PairKind::Wall).unwrap(),
    )
    .unwrap();
    if fcc {
        return run_fcc(cells, steps, threads, laws);
    }
    let bottom = 0.0;
    let top = lz - 0.5 * a + 2.0 * r - overlap;
    let domain = Domain::new(
        Vector3::new(0.0, 0.0, bottom - r),
        Vector3::new(lx, lx, top + 2.0 * r),
        [true, true, false],
    )
    .unwrap();
    let mut sim = Simulation::new(domain, laws, 5e-9, NeighborSettings { skin: 0.1 * r }).unwrap();
    sim.set_threads(threads).unwrap();
    let mut uniform = common::uniform(99);
    let mut rnd = || uniform() - 0.5;
    for (id, s) in (1..).zip(fcc_sites(nx, nz)) {
        let x = Vector3::new(
            s[0] * a + 0.004 * r * rnd(),
            s[1] * a + 0.004 * r * rnd(),
            r - overlap + s[2] * a + 0.004 * r * rnd(),
        );
        let radius = r * (1.0 + 0.004 * rnd());
        let spec = ParticleSpec::new(id, 1, radius, sphere_mass(radius, 1541.1), x);
        sim.add_particle(&spec).unwrap();
    }
    let lower = TriMesh::rectangle(2, bottom, [0.0, 0.0], [lx, lx]);
    let upper = TriMesh::rectangle(2, top, [0.0, 0.0], [lx, lx]);
    sim.add_mesh(&lower, 2, GROUP_ALL).unwrap();
    let punch = sim.add_mesh(&upper, 2, GROUP_ALL).unwrap();
    sim.add_move_mesh_linear(punch, Vector3::new(0.0, 0.0, -0.01))
        .unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    sim.set_gravity(Some(Gravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
        group: GROUP_ALL,
    }));
    let n = set_up(&mut sim, " (pairs counted for both)", threads);
    let warm = steps / 10;
    for _ in 0..warm {
        sim.step().unwrap();
    }
    let builds = sim.neighbor_builds();
    let (elapsed, cpu) = timed_steps(&mut sim, steps);
    println!(
        "{steps} steps in {elapsed:.3} s wall, {cpu:.3} s CPU: {:.1} ns per particle-step wall, \
         {:.1} CPU; {} neighbour builds; \
         contacts {}; gain max {:.3} mean {:.3}; punch force {:.4e} N",
        elapsed / (steps as f64 * n as f64) * 1e9,
        cpu / (steps as f64 * n as f64) * 1e9,
        sim.neighbor_builds() - builds,
        sim.contact_count(),
        sim.gain_stats().max,
        sim.gain_stats().mean,
        sim.mesh_force(punch).z
    );
    println!("{}", sim.timestep_report());
}

/// Set `sim` up and print its particle count, contacts per particle (`note` after them), kernel
/// and threads; the particle count.
fn set_up(sim: &mut Simulation, note: &str, threads: usize) -> usize {
    sim.setup().unwrap();
    let n = sim.particles.len();
    println!(
        "{n} particles, {:.2} contacts per particle{note}, {}, threads {threads}",
        2.0 * sim.contact_count() as f64 / n as f64,
        sim.kernel_config()
    );
    n
}

/// Run `steps` steps of `sim`: the wall and CPU seconds they took.
fn timed_steps(sim: &mut Simulation, steps: usize) -> (f64, f64) {
    let start = Instant::now();
    let cpu = cpu_seconds();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    (start.elapsed().as_secs_f64(), cpu_seconds() - cpu)
}

/// The sites of `nx` × `nx` × `nz` face-centred cubic cells in units of the lattice constant,
/// z outermost, then y, x and the cell's site.
fn fcc_sites(nx: usize, nz: usize) -> impl Iterator<Item = [f64; 3]> {
    (0..nz).flat_map(move |k| {
        (0..nx).flat_map(move |j| {
            (0..nx).flat_map(move |i| {
                common::FCC_BASIS.map(|b| [i as f64 + b[0], j as f64 + b[1], k as f64 + b[2]])
            })
        })
    })
}

/// The packing of `tests/liggghts/bench_dense.in`.
fn run_fcc(n: usize, steps: usize, threads: usize, laws: LawTable) {
    let a = 2.743574e-4;
    let l = n as f64 * a;
    let domain = Domain::new(Vector3::zeros(), Vector3::repeat(l), [true; 3]).unwrap();
    let mut sim = Simulation::new(domain, laws, 1e-8, NeighborSettings { skin: 2e-5 }).unwrap();
    sim.set_threads(threads).unwrap();
    let mut uniform = common::uniform(123457);
    let mut rnd = || uniform() - 0.5;
    for (id, s) in (1..).zip(fcc_sites(n, n)) {
        let x = Vector3::new(
            s[0] * a + 4e-6 * rnd(),
            s[1] * a + 4e-6 * rnd(),
            s[2] * a + 4e-6 * rnd(),
        );
        let spec = ParticleSpec::new(id, 1, 1e-4, sphere_mass(1e-4, 1541.1), x);
        sim.add_particle(&spec).unwrap();
    }
    sim.add_nve_sphere(GROUP_ALL);
    let count = set_up(&mut sim, "", threads);
    for _ in 0..steps / 10 {
        sim.step().unwrap();
    }
    let (elapsed, cpu) = timed_steps(&mut sim, steps);
    println!(
        "{steps} steps in {elapsed:.3} s wall, {cpu:.3} s CPU: {:.1} ns per particle-step wall, \
         {:.1} CPU",
        elapsed / (steps as f64 * count as f64) * 1e9,
        cpu / (steps as f64 * count as f64) * 1e9
    );
}
