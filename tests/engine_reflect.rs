//! `wall/reflect` in the engine (LAMMPS semantics): after the position update, a centre that
//! moved a distance d beyond a face is put back inside by d and that velocity component flips;
//! faces moved between `begin_step` and `finish_step` act on that step; only the fix's group is
//! reflected; periodic axes and repeated faces are refused. The load a face carries
//! (WallReflect::mean_force, the reflections' momentum per step over dt, averaged over the
//! fix's window): a sphere resting on a face under gravity loads it with its weight, and the
//! momentum balance over the window holds to round-off.

mod engine_support;

use engine_support::*;
use mcdem::engine::{Fix, FixHandle, ReflectFace, Simulation, GROUP_ALL};

const DT: f64 = 1e-6;

fn free_sphere(z: f64, vz: f64) -> Simulation {
    let mut sim = simulation(
        domain(
            [-1e-2, -1e-2, -1e-2],
            [1e-2, 1e-2, 1e-2],
            [true, true, false],
        ),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        DT,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [0.0, 0.0, z], [0.0, 0.0, vz]))
        .unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    sim
}

/// [`free_sphere`] with a low face at z = 0 (`inelastic`: its `inelastic yes`), and the face's fix.
fn over_low_face(z: f64, vz: f64, inelastic: bool) -> (Simulation, FixHandle) {
    let mut sim = free_sphere(z, vz);
    let h = sim
        .add_wall_reflect(GROUP_ALL, vec![face(2, false, 0.0)])
        .unwrap();
    if inelastic {
        sim.set_reflect_inelastic(h, true).unwrap();
    }
    (sim, h)
}

fn face(axis: usize, hi: bool, position: f64) -> ReflectFace {
    ReflectFace { axis, hi, position }
}

fn counters(sim: &Simulation, h: mcdem::engine::FixHandle) -> (Vec<u64>, Vec<f64>) {
    match sim.fix(h) {
        Some(Fix::WallReflect(w)) => (w.count.clone(), w.impulse.clone()),
        other => panic!("not a wall/reflect: {other:?}"),
    }
}

/// A sphere at z = 0.25 µm moving at −1 m/s crosses zlo = 0 by d = 0.75 µm in one step of
/// 1 µs: it ends at z = +0.75 µm with +1 m/s, then moves on at +1 m/s.
#[test]
fn a_centre_beyond_a_low_face_comes_back_by_the_same_distance() {
    let (mut sim, h) = over_low_face(0.25e-6, -1.0, false);
    sim.run(1).unwrap();
    let (x, v) = (sim.particles.position[0], sim.particles.velocity[0]);
    let z1 = 0.25e-6 - DT; // the position update x += dt·v with v = −1 m/s: −0.75 µm
    assert_eq!(x.z, 0.0 + (0.0 - z1));
    assert!((x.z - 0.75e-6).abs() < 1e-18, "{}", x.z);
    assert_eq!(v.z, 1.0);
    let m = sim.particles.mass[0];
    let (count, impulse) = counters(&sim, h);
    assert_eq!(count, vec![1]);
    assert_eq!(impulse, vec![2.0 * m * 1.0]);
    sim.step().unwrap();
    assert!((sim.particles.position[0].z - 1.75e-6).abs() < 1e-18);
    assert_eq!(counters(&sim, h).0, vec![1], "no second reflection");
}

/// `inelastic yes`: the same centre is mirrored back to +0.75 µm, but its velocity is removed
/// (0, not +1 m/s) and the face's impulse is m·|v|; it then stays where it is. A centre beyond
/// the face moving inward keeps its velocity.
#[test]
fn an_inelastic_face_removes_the_outward_velocity() {
    let (mut sim, h) = over_low_face(0.25e-6, -1.0, true);
    sim.run(1).unwrap();
    let (x, v) = (sim.particles.position[0], sim.particles.velocity[0]);
    assert!((x.z - 0.75e-6).abs() < 1e-18, "{}", x.z);
    assert_eq!(v.z, 0.0);
    let m = sim.particles.mass[0];
    assert_eq!(counters(&sim, h), (vec![1], vec![m * 1.0]));
    sim.step().unwrap();
    assert!((sim.particles.position[0].z - 0.75e-6).abs() < 1e-18);
    assert_eq!(counters(&sim, h).0, vec![1], "no second reflection");
    // behind the face but moving in: put back, the velocity kept, no impulse
    let (mut sim, h) = over_low_face(-2e-6, 0.5, true);
    sim.run(1).unwrap();
    assert!((sim.particles.position[0].z - 1.5e-6).abs() < 1e-18);
    assert_eq!(sim.particles.velocity[0].z, 0.5);
    assert_eq!(counters(&sim, h), (vec![1], vec![0.0]));
}

/// A high face moved below a resting sphere between `begin_step` and `finish_step` acts on
/// that step: the centre at 1 mm is mirrored about 0.9 mm to 0.8 mm.
#[test]
fn a_face_moved_mid_step_acts_on_that_step() {
    let mut sim = free_sphere(1e-3, 0.0);
    let h = sim
        .add_wall_reflect(GROUP_ALL, vec![face(2, true, 5e-3), face(2, false, -5e-3)])
        .unwrap();
    sim.setup().unwrap();
    sim.begin_step().unwrap();
    assert_eq!(
        sim.particles.position[0].z, 1e-3,
        "not reflected before finish_step"
    );
    sim.set_reflect_position(h, 0, 0.9e-3).unwrap();
    sim.finish_step().unwrap();
    let z = sim.particles.position[0].z;
    assert_eq!(z, 0.9e-3 - (1e-3 - 0.9e-3));
    assert!((z - 0.8e-3).abs() < 1e-18);
    assert_eq!(counters(&sim, h).0, vec![1, 0]);
    assert!(sim.finish_step().is_err(), "finish_step twice");
    assert!(sim.set_reflect_position(h, 2, 0.0).is_err(), "no face 2");
}

/// Particles outside the fix's group pass a face.
#[test]
fn only_the_group_is_reflected() {
    let mut sim = free_sphere(0.25e-6, -1.0);
    let h = sim.add_wall_reflect(2, vec![face(2, false, 0.0)]).unwrap();
    sim.run(1).unwrap();
    assert!((sim.particles.position[0].z + 0.75e-6).abs() < 1e-18);
    assert_eq!(sim.particles.velocity[0].z, -1.0);
    assert_eq!(counters(&sim, h).0, vec![0]);
}

/// x and y faces in a box fixed in x: an x face reflects x only.
#[test]
fn faces_act_on_their_own_axis() {
    let mut sim = simulation(
        domain([-1e-2, -1e-2, -1e-2], [1e-2, 1e-2, 1e-2], [false; 3]),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        DT,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [0.0, 0.0, 0.0], [2.0, 3.0, -4.0]))
        .unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    sim.add_wall_reflect(GROUP_ALL, vec![face(0, true, 1e-6)])
        .unwrap();
    sim.run(1).unwrap();
    let (x, v) = (sim.particles.position[0], sim.particles.velocity[0]);
    assert_eq!(x.x, 1e-6 - (2e-6 - 1e-6));
    assert_eq!((v.x, v.y, v.z), (-2.0, 3.0, -4.0));
    assert_eq!((x.y, x.z), (3e-6, -4e-6));
}

#[test]
fn periodic_axes_and_repeated_faces_are_refused() {
    let mut sim = free_sphere(0.0, 0.0);
    let e = sim
        .add_wall_reflect(GROUP_ALL, vec![face(0, false, 0.0)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("axis x is periodic"), "{e}");
    let e = sim
        .add_wall_reflect(GROUP_ALL, vec![face(2, true, 1.0), face(2, true, 2.0)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("face zhi given twice"), "{e}");
    assert!(sim.add_wall_reflect(GROUP_ALL, vec![]).is_err());
    assert!(sim
        .add_wall_reflect(GROUP_ALL, vec![face(2, true, f64::NAN)])
        .is_err());
}

fn mean_force(sim: &Simulation, h: FixHandle, k: usize) -> f64 {
    match sim.fix(h) {
        Some(Fix::WallReflect(w)) => w.mean_force(k),
        other => panic!("not a wall/reflect: {other:?}"),
    }
}

/// A sphere released at rest on a low face under gravity bounces on it by about g·dt²; the
/// face's load averaged over a window of N steps is −(m·g + m·Δv/(N·dt)) exactly (momentum:
/// the reflections are the only other force), so −m·g within 3/N.
#[test]
fn a_sphere_resting_on_a_face_loads_it_with_its_weight() {
    const G: f64 = 9.81;
    const N: usize = 1000;
    let mut sim = free_sphere(0.0, 0.0);
    gravity_down(&mut sim, G);
    let h = sim
        .add_wall_reflect(GROUP_ALL, vec![face(2, false, 0.0), face(2, true, 1e-3)])
        .unwrap();
    assert!(sim.set_reflect_window(h, 0).is_err(), "a window of 0 steps");
    sim.set_reflect_window(h, N).unwrap();
    assert_eq!(mean_force(&sim, h, 0), 0.0, "no step yet");
    let m = sim.particles.mass[0];
    let weight = m * G;
    // Fewer steps than the window: the mean over the steps run.
    let steps = 500;
    sim.run(steps as u64).unwrap();
    let v = sim.particles.velocity[0].z;
    let expected = -(weight + m * v / (steps as f64 * DT));
    let f = mean_force(&sim, h, 0);
    assert!((f - expected).abs() <= 1e-12 * weight, "{f} vs {expected}");
    assert_eq!(
        mean_force(&sim, h, 1),
        0.0,
        "the high face is never reached"
    );
    // A full window after more steps than it holds: only the last N steps count.
    sim.run(700).unwrap();
    let v0 = sim.particles.velocity[0].z;
    sim.run(N as u64).unwrap();
    let v1 = sim.particles.velocity[0].z;
    let expected = -(weight + m * (v1 - v0) / (N as f64 * DT));
    let f = mean_force(&sim, h, 0);
    assert!((f - expected).abs() <= 1e-12 * weight, "{f} vs {expected}");
    assert!(
        (f + weight).abs() <= 3.0 / N as f64 * weight,
        "{f} vs −{weight}"
    );
    assert!(sim.particles.position[0].z.abs() < 10.0 * G * DT * DT);
    let (count, _) = counters(&sim, h);
    assert!(count[0] > 100, "{count:?}");
}

/// A high face pushed outward is loaded along +axis: one reflection at 1 m/s in a window of
/// one step is +2·m·(1 m/s)/dt, and the next step (no reflection) drops it.
#[test]
fn a_high_face_is_loaded_outward() {
    let mut sim = free_sphere(-0.25e-6, 1.0);
    let h = sim
        .add_wall_reflect(GROUP_ALL, vec![face(2, true, 0.0)])
        .unwrap();
    sim.run(1).unwrap();
    let m = sim.particles.mass[0];
    assert_eq!(mean_force(&sim, h, 0), 2.0 * m * 1.0 / DT);
    sim.run(1).unwrap();
    assert_eq!(mean_force(&sim, h, 0), 0.0);
    sim.set_reflect_window(h, 2).unwrap();
    assert_eq!(
        mean_force(&sim, h, 0),
        0.0,
        "the window grows with new steps"
    );
}
