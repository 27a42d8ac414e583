//! Periodic re-sorting in spatial order (`Simulation::set_sort`, LIGGGHTS `atom_modify sort`)
//! changes where particles sit in memory, not the physics: the same agitated packing run with
//! and without re-sorting ends in the same state, particle by particle (matched by id), to
//! round-off. Not bit for bit: the sums over a particle's contacts are added in another order
//! after a re-sort, and a pair whose particles exchange their index order is evaluated from the
//! other side.

mod engine_support;

use engine_support::*;
use mcdem::engine::{Simulation, SortSettings, TriMesh, GROUP_ALL};
use mcdem::law::{Options, Rolling};
use nalgebra::Vector3;

/// 216 spheres (radii 0.8–1.2 R) on a jittered cubic lattice that overlaps them slightly, in a
/// box periodic in x and y, on a plane wall (z = 0) under a mesh plate (two triangles) pressing
/// down, random velocities of about 1 m/s and gravity: the paper's law with β = 1.3, tangential
/// history and CDT rolling friction, created in an order far from spatial order (z fastest,
/// descending).
fn scene(sort: SortSettings, rolling: Rolling) -> Simulation {
    let n = 6;
    let spacing = 1.9 * R;
    let l = n as f64 * spacing;
    let options = Options {
        rolling,
        ..Options::default()
    };
    let mut sim = simulation(
        domain([0.0; 3], [l, l, 2.0 * l], [true, true, false]),
        laws(
            &paper_coefficients(0.352, 1.3),
            &paper_coefficients(0.352, 0.0),
            &options,
        ),
        2e-8,
        0.04 * R,
    );
    let mut u = uniform(7);
    let mut id = 1;
    for x in 0..n {
        for y in 0..n {
            for z in (0..n).rev() {
                let r = R * (0.8 + 0.4 * u());
                let jitter = |u: &mut dyn FnMut() -> f64| 0.05 * R * (2.0 * u() - 1.0);
                let p = [
                    (x as f64 + 0.5) * spacing + jitter(&mut u),
                    (y as f64 + 0.5) * spacing + jitter(&mut u),
                    (z as f64 + 0.5) * spacing + 0.2 * R + jitter(&mut u),
                ];
                let v = [u() - 0.5, u() - 0.5, u() - 0.5].map(|c| 2.0 * c);
                sim.add_particle(&sphere(id, r, p, v)).unwrap();
                id += 1;
            }
        }
    }
    add_floor(&mut sim);
    let top = n as f64 * spacing + 0.1 * R;
    let plate = TriMesh::new(
        vec![
            Vector3::new(-l, -l, top),
            Vector3::new(2.0 * l, -l, top),
            Vector3::new(2.0 * l, 2.0 * l, top),
            Vector3::new(-l, 2.0 * l, top),
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    let mesh = sim.add_mesh(&plate, 2, GROUP_ALL).unwrap();
    sim.add_move_mesh_linear(mesh, Vector3::new(0.0, 0.0, -0.5))
        .unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    sim.set_gravity(Some(mcdem::engine::Gravity {
        group: GROUP_ALL,
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    }));
    sim.set_sort(sort);
    sim
}

/// Per id (index id − 1): position, velocity, ω, force, torque, stress trace.
fn state(sim: &Simulation) -> Vec<[f64; 16]> {
    let p = &sim.particles;
    let mut out = vec![[0.0; 16]; p.len()];
    for i in 0..p.len() {
        let o = &mut out[p.id[i] as usize - 1];
        for k in 0..3 {
            o[k] = p.position[i][k];
            o[3 + k] = p.velocity[i][k];
            o[6 + k] = p.omega[i][k];
            o[9 + k] = p.force[i][k];
            o[12 + k] = p.torque[i][k];
        }
        o[15] = sim.stress_trace()[i];
    }
    out
}

#[test]
fn re_sorting_changes_the_order_not_the_physics() {
    same_physics(Rolling::Cdt);
}

/// The same with `rolling_friction epsd2`, whose history holds a spring torque (the torque on
/// j) that changes sign when i and j exchange, as ξ does.
#[test]
fn re_sorting_keeps_the_epsd2_spring_torque() {
    same_physics(Rolling::Epsd2);
}

fn same_physics(rolling: Rolling) {
    let steps = 1200;
    let mut plain = scene(SortSettings::default(), rolling);
    let mut sorted = scene(
        SortSettings {
            every: 50,
            bin: 0.0,
        },
        rolling,
    );
    plain.run(steps).unwrap();
    sorted.run(steps).unwrap();
    assert_eq!(plain.sorts(), 0);
    assert!(
        sorted.sorts() >= 5,
        "re-sorted {} times in {} rebuilds",
        sorted.sorts(),
        sorted.neighbor_builds()
    );
    assert_ne!(plain.particles.id, sorted.particles.id, "another order");
    assert_eq!(plain.neighbor_builds(), sorted.neighbor_builds());
    assert!(plain.mesh_force(mcdem::engine::MeshHandle(0)).z > 0.0);
    let (a, b) = (state(&plain), state(&sorted));
    // scale of each quantity: the largest magnitude over the particles
    let scale: Vec<f64> = (0..16)
        .map(|k| a.iter().map(|s| s[k].abs()).fold(0.0, f64::max))
        .collect();
    let mut worst = [0.0f64; 6];
    for (s, t) in a.iter().zip(&b) {
        for k in 0..16 {
            let rel = (s[k] - t[k]).abs() / scale[k].max(f64::MIN_POSITIVE);
            worst[k / 3] = worst[k / 3].max(rel);
        }
    }
    eprintln!(
        "largest differences relative to the largest value: x {:.1e}, v {:.1e}, ω {:.1e}, F {:.1e}, τ {:.1e}, T {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
    // Round-off: measured 1.0e-13, 3.7e-11, 3.4e-11, 7.5e-10, 4.0e-11 and 2.0e-12; a history
    // left behind at a re-sort, or ξ not negated for a pair seen from the other side, gives
    // 1e-3 or more. Run longer and the two runs part: near step 1450 a contact at the
    // threshold of a branch (touching or not, sliding or not) takes another branch in one
    // run, and the difference grows to that of two different packings (chaos, not a fault).
    let limits = [1e-11, 1e-8, 1e-8, 1e-7, 1e-8, 1e-9];
    for (k, (&w, &lim)) in worst.iter().zip(&limits).enumerate() {
        assert!(
            w <= lim,
            "{}: {w:e} > {lim:e}",
            ["x", "v", "ω", "F", "τ", "T"][k]
        );
    }
}
