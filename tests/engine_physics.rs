//! Physics checks of the engine: collisions, resting contact, walls versus meshes, periodic
//! images, history across rebuilds, threads, prescribed motion, error reports.

mod engine_support;

use engine_support::*;
use mcdem::engine::{
    EngineError, Gravity, MeshHandle, Partner, PlaneWall, Simulation, TriMesh, GROUP_ALL,
};
use mcdem::law::{Options, PairCoefficients, Tangential};
use nalgebra::Vector3;

fn plane(axis: usize, position: f64) -> PlaneWall {
    PlaneWall {
        axis,
        position,
        wall_type: 2,
        group: GROUP_ALL,
    }
}

/// Head-on collision of equal spheres: momentum is conserved exactly and the restitution
/// coefficient is close to e (LIGGGHTS' Hertz damping maps e exactly only for a linear spring).
#[test]
fn head_on_collision_conserves_momentum_and_restitutes() {
    for (e, tol) in [(0.9, 1e-3), (0.5, 1e-3)] {
        let mut sim = simulation(
            domain([-1e-3, -1e-3, -1e-3], [1e-3, 1e-3, 1e-3], [false; 3]),
            hertz_laws(e, 0.0, e, 0.0),
            2e-9,
            1e-5,
        );
        let v0 = 0.2;
        sim.add_particle(&sphere(1, R, [-1.01e-4, 0.0, 0.0], [v0, 0.0, 0.0]))
            .unwrap();
        sim.add_particle(&sphere(2, R, [1.01e-4, 0.0, 0.0], [-v0, 0.0, 0.0]))
            .unwrap();
        sim.add_nve_sphere(GROUP_ALL);
        sim.setup().unwrap();
        let mut touched = false;
        for _ in 0..200_000 {
            sim.step().unwrap();
            let p = sim.particles.momentum();
            assert!(
                p.norm() <= 1e-15 * sim.particles.mass[0] * v0,
                "momentum {p}"
            );
            if sim.contact_count() > 0 {
                touched = true;
            } else if touched {
                break;
            }
        }
        assert!(touched);
        let v = &sim.particles.velocity;
        let cor = (v[1].x - v[0].x) / (2.0 * v0);
        println!("e = {e}: restitution {cor}");
        assert!((cor - e).abs() < tol * e, "e = {e}: restitution {cor}");
    }
}

/// A sphere settling on a plane under gravity: the plane carries m·g.
#[test]
fn resting_sphere_weighs_on_the_plane() {
    let mut sim = simulation(
        domain([0.0, 0.0, -1e-4], [6e-4, 6e-4, 6e-4], [true, true, false]),
        hertz_laws(0.3, 0.5, 0.3, 0.5),
        1e-8,
        1e-5,
    );
    let floor = sim.add_plane(plane(2, 0.0)).unwrap();
    sim.add_particle(&sphere(1, R, [3e-4, 3e-4, R], [0.0; 3]))
        .unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    let g = 9.81;
    gravity_down(&mut sim, g);
    sim.run(60_000).unwrap();
    let weight = sim.particles.mass[0] * g;
    let f = sim.plane_force(floor);
    println!("plane force {f}, m g = {weight:e}");
    assert!((f.z + weight).abs() < 1e-9 * weight, "{f} vs {weight}");
    assert!(f.x.abs() + f.y.abs() < 1e-12 * weight);
    assert!(sim.particles.velocity[0].norm() < 1e-9);
}

/// Force on a sphere at `x` pressed into a floor at z = 0 (primitive or mesh) while it moves
/// with velocity `v` and spins with ω: one evaluation and a short sliding run.
fn floor_series(x: [f64; 3], v: [f64; 3], mesh: Option<TriMesh>) -> Vec<[f64; 7]> {
    let l = 6e-4;
    let mut sim = simulation(
        domain([0.0, 0.0, -1e-4], [l, l, 6e-4], [true, true, false]),
        hertz_laws(0.4, 0.5, 0.4, 0.5),
        1e-8,
        1e-5,
    );
    match mesh {
        Some(m) => {
            sim.add_mesh(&m, 2, GROUP_ALL).unwrap();
        }
        None => {
            sim.add_plane(plane(2, 0.0)).unwrap();
        }
    }
    let mut s = sphere(1, R, x, v);
    s.omega = Vector3::new(30.0, -20.0, 10.0);
    sim.add_particle(&s).unwrap();
    // slide along the floor with prescribed motion, pressing in slowly
    sim.add_move_linear(GROUP_ALL, [Some(v[0]), Some(v[1]), Some(v[2])]);
    sim.setup().unwrap();
    let mut out = Vec::new();
    for k in 0..400 {
        if k > 0 {
            sim.step().unwrap();
        }
        let p = &sim.particles;
        out.push([
            p.force[0].x,
            p.force[0].y,
            p.force[0].z,
            p.torque[0].x,
            p.torque[0].y,
            p.torque[0].z,
            sim.contact_count() as f64,
        ]);
    }
    out
}

/// A sphere on a two-triangle plate feels exactly the force of the primitive plane at the
/// same height: inside a triangle, exactly over the shared diagonal, over a corner vertex
/// (which is on the periodic seam), and sliding across the periodic boundary.
#[test]
fn mesh_plate_equals_primitive_plane() {
    let l = 6e-4;
    let z = R - 2e-6;
    let two = TriMesh::rectangle(2, 0.0, [0.0, 0.0], [l, l]);
    let grid = TriMesh::grid(2, 0.0, [0.0, 0.0], [l, l], 4, 4);
    let cases: [([f64; 3], [f64; 3]); 6] = [
        ([1.7e-4, 2.9e-4, z], [0.01, 0.02, -0.001]), // inside a triangle
        ([3e-4, 3e-4, z], [0.0, 0.0, -0.001]),       // exactly over the shared edge, static
        ([2e-4, 2e-4, z], [0.01, 0.01, -0.001]),     // sliding along the shared edge
        ([0.0, 0.0, z], [0.0, 0.0, -0.001]),         // over the corner vertex / seam
        ([l - 2e-6, 3e-4, z], [0.05, 0.0, -0.001]),  // sliding across the periodic seam
        ([1.5e-4, 1.5e-4, z], [0.0, 0.0, -0.001]),   // grid: over an inner vertex (6 triangles)
    ];
    for (x, v) in cases {
        let reference = floor_series(x, v, None);
        for mesh in [&two, &grid] {
            let got = floor_series(x, v, Some(mesh.clone()));
            for (k, (a, b)) in reference.iter().zip(&got).enumerate() {
                for c in 0..7 {
                    let scale = reference.iter().map(|r| r[c].abs()).fold(1e-300, f64::max);
                    assert!(
                        (a[c] - b[c]).abs() <= 1e-12 * scale,
                        "x = {x:?}, {} triangles, step {k}, column {c}: plane {} mesh {}",
                        mesh.triangles.len(),
                        a[c],
                        b[c]
                    );
                }
            }
            assert!(reference.iter().all(|r| r[6] == 1.0), "one contact");
        }
    }
}

/// A contact across the periodic x boundary gives the same forces as the same contact in the
/// interior.
#[test]
fn periodic_image_contact_equals_interior_contact() {
    let l = 8e-4;
    let run = |x1: [f64; 3], x2: [f64; 3]| {
        let mut sim = simulation(
            domain([0.0, 0.0, 0.0], [l, l, l], [true, true, false]),
            hertz_laws(0.5, 0.5, 0.5, 0.5),
            1e-8,
            1e-5,
        );
        let mut a = sphere(1, R, x1, [0.03, -0.01, 0.02]);
        a.omega = Vector3::new(10.0, 5.0, -8.0);
        let b = sphere(2, 0.8 * R, x2, [-0.02, 0.01, 0.0]);
        sim.add_particle(&a).unwrap();
        sim.add_particle(&b).unwrap();
        sim.add_nve_sphere(GROUP_ALL);
        record(&mut sim, 300, |sim| {
            let p = &sim.particles;
            [p.force[0], p.force[1], p.torque[0], p.torque[1]]
        })
    };
    let offset = [1.75e-4, 2e-5, -1e-5];
    let interior = run(
        [4e-4, 4e-4, 4e-4],
        [4e-4 + offset[0], 4e-4 + offset[1], 4e-4 + offset[2]],
    );
    let across = run(
        [l - 0.5e-4, 4e-4, 4e-4],
        [offset[0] - 0.5e-4, 4e-4 + offset[1], 4e-4 + offset[2]],
    );
    let scale = interior.iter().map(|r| r[0].norm()).fold(0.0, f64::max);
    assert!(scale > 0.0, "the spheres touch");
    for (a, b) in interior.iter().zip(&across) {
        for c in 0..2 {
            assert!((a[c] - b[c]).norm() <= 1e-9 * scale, "{} vs {}", a[c], b[c]);
        }
        let tscale = interior.iter().map(|r| r[2].norm()).fold(0.0, f64::max);
        for c in 2..4 {
            assert!((a[c] - b[c]).norm() <= 1e-9 * tscale);
        }
    }
}

/// The same sliding contact with a skin that never triggers a rebuild and with one that
/// rebuilds every few steps: identical force series, so the history (δ_max, ξ) survives.
#[test]
fn history_survives_neighbour_rebuilds() {
    let run = |skin: f64| {
        let mut sim = simulation(
            domain([-1e-3, -1e-3, -1e-3], [1e-3, 1e-3, 1e-3], [false; 3]),
            laws(
                &paper_coefficients(0.5, 0.0),
                &paper_coefficients(0.5, 0.0),
                &Options::default(),
            ),
            1e-8,
            skin,
        );
        let i = sim
            .add_particle(&sphere(1, R, [0.0, 0.0, 0.0], [0.0; 3]))
            .unwrap();
        let mut moving = sphere(2, R, [1.97e-4, -1e-5, 0.0], [0.0; 3]);
        moving.group |= 2;
        sim.add_particle(&moving).unwrap();
        sim.particles.group[i] |= 4;
        sim.add_move_linear(2, [Some(-0.01), Some(0.5), Some(0.0)]);
        let out = record(&mut sim, 600, |sim| {
            let c = sim.pair_contacts();
            (sim.particles.force[0], c.first().map(|c| c.history))
        });
        (out, sim.neighbor_builds())
    };
    let (wide, builds_wide) = run(1e-3);
    let (narrow, builds_narrow) = run(2e-8);
    println!("builds: wide skin {builds_wide}, narrow skin {builds_narrow}");
    assert_eq!(builds_wide, 1);
    assert!(builds_narrow > 50);
    assert!(wide
        .iter()
        .any(|(_, h)| h.is_some_and(|h| h.tangential_displacement[1] != 0.0)));
    assert_eq!(wide, narrow);
}

/// The box of the settling packings: edge `l` across (periodic), z from −0.1 to 3 mm; the paper's
/// coefficients with β = 1.3 (walls β = 0); Δt = 2e-8 s, skin 1e-5 m; on `threads` threads.
fn settling_box(l: f64, threads: usize) -> Simulation {
    let mut sim = simulation(
        domain([0.0, 0.0, -1e-4], [l, l, 3e-3], [true, true, false]),
        laws(
            &paper_coefficients(0.4, 1.3),
            &paper_coefficients(0.4, 0.0),
            &Options::default(),
        ),
        2e-8,
        1e-5,
    );
    sim.set_threads(threads).unwrap();
    sim
}

/// Spheres at the `column_sites(columns, layers, 2.05e-4)`, radii 0.8-1.0 R and small random
/// velocities (falling at 0.2 m/s) from the generator `seed`, integrated under gravity for `steps`.
fn settle(sim: &mut Simulation, columns: usize, layers: usize, seed: u64, steps: u64) {
    let mut rnd = uniform(seed);
    for (id, x) in column_sites(columns, layers, 2.05e-4) {
        let r = R * (0.8 + 0.2 * rnd());
        let v = [0.1 * (rnd() - 0.5), 0.1 * (rnd() - 0.5), -0.2];
        sim.add_particle(&sphere(id, r, x, v)).unwrap();
    }
    sim.add_nve_sphere(GROUP_ALL);
    gravity_down(sim, 9.81);
    sim.run(steps).unwrap();
}

/// A small random packing settling under gravity on a floor (a plane wall, or a mesh of 32
/// triangles when `mesh`), for the thread tests.
fn settling_packing(threads: usize, steps: usize, mesh: bool) -> Simulation {
    let l = 1.2e-3;
    let mut sim = settling_box(l, threads);
    if mesh {
        // a floor and a ceiling that touch the larger spheres of the first and the last layer
        // (the first and the last particles: different threads' shares)
        let floor = TriMesh::grid(2, 0.15 * R, [0.0, 0.0], [l, l], 4, 4);
        let ceiling = TriMesh::grid(2, 1.85 * R + 9.0 * 1.9e-4, [0.0, 0.0], [l, l], 4, 4);
        sim.add_mesh(&floor, 2, GROUP_ALL).unwrap();
        sim.add_mesh(&ceiling, 2, GROUP_ALL).unwrap();
    } else {
        sim.add_plane(plane(2, 0.0)).unwrap();
    }
    settle(&mut sim, 6, 10, 7, steps as u64);
    sim
}

/// One and two (and three) threads agree to round-off; a thread count is reproducible bit for
/// bit. With a plane floor and with a mesh floor (whose contacts the threads share).
#[test]
fn threads_agree_to_round_off() {
    let steps = 300;
    for mesh in [false, true] {
        let one = settling_packing(1, steps, mesh);
        let two = settling_packing(2, steps, mesh);
        let again = settling_packing(2, steps, mesh);
        let three = settling_packing(3, steps, mesh);
        assert!(
            one.contact_count() > 100,
            "{} contacts",
            one.contact_count()
        );
        assert_eq!(one.kernel_config(), two.kernel_config());
        let fscale = one
            .particles
            .force
            .iter()
            .map(|f| f.norm())
            .fold(0.0, f64::max);
        for other in [&two, &three] {
            assert_eq!(one.contact_count(), other.contact_count());
            for i in 0..one.particles.len() {
                let (a, b) = (&one.particles, &other.particles);
                assert!((a.position[i] - b.position[i]).norm() < 1e-15);
                assert!((a.force[i] - b.force[i]).norm() < 1e-9 * fscale);
            }
            let (s1, s2) = (one.stress_sum(), other.stress_sum());
            let sscale = s1.iter().map(|s| s.abs()).fold(0.0, f64::max);
            assert!(sscale > 0.0);
            for i in 0..s1.len() {
                assert!((s1[i] - s2[i]).abs() <= 1e-9 * sscale);
            }
        }
        for i in 0..one.particles.len() {
            assert_eq!(two.particles.force[i], again.particles.force[i]);
            assert_eq!(two.particles.position[i], again.particles.position[i]);
            assert_eq!(two.particles.torque[i], again.particles.torque[i]);
        }
        assert_eq!(two.stress_sum(), again.stress_sum());
        if mesh {
            for h in [MeshHandle(0), MeshHandle(1)] {
                let wall = one.mesh_force(h);
                let count = one.mesh_contact_count(h);
                assert!(
                    wall.z.abs() > 0.0 && count > 5,
                    "{count} contacts, force {wall:?}"
                );
                for other in [&two, &three] {
                    assert_eq!(count, other.mesh_contact_count(h));
                    let scale = 1e-9 * wall.norm();
                    assert!((wall - other.mesh_force(h)).norm() < scale);
                    for (a, b) in one
                        .mesh_face_forces(h)
                        .iter()
                        .zip(other.mesh_face_forces(h))
                    {
                        assert!((a - b).norm() < scale);
                    }
                }
                assert_eq!(two.mesh_force(h), again.mesh_force(h));
                assert_eq!(two.mesh_face_forces(h), again.mesh_face_forces(h));
            }
        }
    }
}

/// `move linear` prescribes x = x0 + V·(step − step0)·dt exactly and integrates the `NULL`
/// components like `nve` (exact for a constant force).
#[test]
fn move_linear_prescribes_and_integrates() {
    let mut sim = simulation(
        domain([-1e-2, -1e-2, -1e-2], [1e-2, 1e-2, 1e-2], [false; 3]),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        1e-6,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [1e-3, 2e-3, 3e-3], [0.0, 0.0, 0.0]))
        .unwrap();
    sim.run(10).unwrap(); // the fix starts at step 10
    sim.add_move_linear(GROUP_ALL, [Some(0.25), None, Some(-0.5)]);
    let g = -9.81;
    sim.set_gravity(Some(Gravity {
        acceleration: Vector3::new(0.0, g, 0.0),
        group: GROUP_ALL,
    }));
    sim.run(1000).unwrap();
    let p = &sim.particles;
    let t = 1000.0 * 1e-6;
    assert_eq!(p.position[0].x, 1e-3 + 0.25 * (1000.0 * 1e-6));
    assert_eq!(p.position[0].z, 3e-3 + -0.5 * (1000.0 * 1e-6));
    assert_eq!(p.velocity[0].x, 0.25);
    assert!((p.position[0].y - (2e-3 + 0.5 * g * t * t)).abs() < 1e-15);
    assert!((p.velocity[0].y - g * t).abs() < 1e-13);
}

/// Errors name the particles and the step.
#[test]
fn errors_name_particles_and_step() {
    // leaving the fixed z boundary
    let mut sim = simulation(
        domain([0.0, 0.0, 0.0], [1e-3, 1e-3, 1e-3], [true, true, false]),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        1e-6,
        1e-5,
    );
    sim.add_particle(&sphere(7, R, [5e-4, 5e-4, 9.9e-4], [0.0, 0.0, 1.0]))
        .unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    match sim.run(100) {
        Err(EngineError::LeftBox { id, step, axis, .. }) => {
            assert_eq!((id, step, axis), (7, 11, 2))
        }
        other => panic!("{other:?}"),
    }
    // overlap beyond the law's range: the centres meet (a sphere wholly inside another, its
    // centre elsewhere, is evaluated at full embedding, tests/law_properties.rs)
    let mut sim = simulation(
        domain([-1e-3, -1e-3, -1e-3], [1e-3, 1e-3, 1e-3], [false; 3]),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        1e-8,
        1e-5,
    );
    sim.add_particle(&sphere(3, R, [0.0, 0.0, 0.0], [0.0; 3]))
        .unwrap();
    sim.add_particle(&sphere(9, 0.4 * R, [0.0, 0.0, 0.0], [0.0; 3]))
        .unwrap();
    match sim.setup() {
        Err(EngineError::Law {
            id, partner, step, ..
        }) => {
            assert_eq!((id, partner, step), (3, Partner::Particle(9), 0));
        }
        other => panic!("{other:?}"),
    }
    // a missing wall law
    let mut t = hertz_laws(0.5, 0.5, 0.5, 0.5);
    t = {
        let _ = &mut t;
        t
    };
    let mut sim = simulation(
        domain([-1e-3, -1e-3, -1e-3], [1e-3, 1e-3, 1e-3], [false; 3]),
        t,
        1e-8,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [0.0; 3], [0.0; 3])).unwrap();
    sim.add_plane(PlaneWall {
        axis: 2,
        position: -5e-4,
        wall_type: 1,
        group: GROUP_ALL,
    })
    .unwrap();
    let e = sim.setup().unwrap_err();
    assert!(e.to_string().contains("wall type 1"), "{e}");
}

/// Without tangential history and with an elastic law the kernel stores no history, and
/// without β no stress trace: the chosen combination is reported.
#[test]
fn kernel_combination_follows_the_laws() {
    let elastic = PairCoefficients::hertz(0.5, 0.5);
    let options = Options {
        tangential: Tangential::NoHistory,
        ..Options::default()
    };
    let mut sim = simulation(
        domain([-1e-3, -1e-3, -1e-3], [1e-3, 1e-3, 1e-3], [false; 3]),
        laws(&elastic, &elastic, &options),
        1e-8,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [0.0; 3], [0.0; 3])).unwrap();
    sim.setup().unwrap();
    let c = sim.kernel_config();
    assert!(!c.multicontact && !c.history && c.torques && !c.gravity);
    assert_eq!(
        c.to_string(),
        "kernel: multicontact off, contact history off, torques on, gravity off, pairs one contact at a time"
    );
    sim.set_track_stress(true);
    sim.setup().unwrap();
    assert!(sim.kernel_config().multicontact);
}

/// A `zcylinder` primitive wall (LIGGGHTS primitive_wall_definitions: the gap is |ρ − radius|,
/// both sides repel): a sphere pressed by δ against the mantle from inside and from outside
/// feels the Hertz force 4/3·E*·√(Rδ)·δ along the radius (the wall is flat to the law, as in
/// LIGGGHTS), and the wall force is its opposite.
#[test]
fn zcylinder_wall_presses_with_the_hertz_force() {
    use mcdem::engine::CylinderWall;
    let (rc, delta) = (0.6e-3, 1e-6);
    let (p, w) = (particle_material(), wall_material());
    let e_star = 1.0
        / ((1.0 - p.poissons_ratio.powi(2)) / p.youngs_modulus
            + (1.0 - w.poissons_ratio.powi(2)) / w.youngs_modulus);
    let hertz = 4.0 / 3.0 * e_star * (R * delta).sqrt() * delta;
    for (rho, outward) in [(rc - R + delta, 1.0), (rc + R - delta, -1.0)] {
        let mut sim = simulation(
            domain([-1e-3, -1e-3, -1e-3], [1e-3, 1e-3, 1e-3], [false; 3]),
            hertz_laws(0.5, 0.5, 0.5, 0.5),
            1e-8,
            1e-5,
        );
        // off the x axis, so the normal has two components: centre (0.1 mm, 0.2 mm)
        let dir = Vector3::new(0.6, 0.8, 0.0);
        let x = Vector3::new(1e-4, 2e-4, 0.0) + dir * rho;
        sim.add_particle(&sphere(1, R, [x.x, x.y, 0.3e-3], [0.0; 3]))
            .unwrap();
        let h = sim
            .add_cylinder(CylinderWall {
                axis: 2,
                radius: rc,
                center: [1e-4, 2e-4],
                wall_type: 2,
                group: GROUP_ALL,
            })
            .unwrap();
        sim.setup().unwrap();
        let f = sim.particles.force[0];
        let expected = -dir * outward * hertz;
        assert!(
            (f - expected).norm() < 1e-9 * hertz,
            "rho {rho:e}: force {f:?}, Hertz {expected:?}"
        );
        assert!((sim.plane_force(h) + f).norm() < 1e-12 * hertz);
        assert_eq!(sim.plane_contact_count(h), 1);
    }
    // on the axis, far from the mantle: no contact
    let mut sim = simulation(
        domain([-1e-3, -1e-3, -1e-3], [1e-3, 1e-3, 1e-3], [false; 3]),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        1e-8,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [0.0; 3], [0.0; 3])).unwrap();
    let h = sim
        .add_cylinder(CylinderWall {
            axis: 2,
            radius: rc,
            center: [0.0, 0.0],
            wall_type: 2,
            group: GROUP_ALL,
        })
        .unwrap();
    sim.setup().unwrap();
    assert_eq!(sim.plane_contact_count(h), 0);
    assert_eq!(sim.particles.force[0], Vector3::zeros());
}

/// A one-sided plate (`Simulation::set_mesh_one_sided`): a sphere whose centre is a distance d
/// behind the plate's plane feels the Hertz force of the overlap R + d pushing it back to the
/// front, where the two-sided plate pushes it on with the overlap R − d; in front, both are
/// the same. A mesh whose triangles face two ways cannot be one-sided.
#[test]
fn one_sided_plate_pushes_a_centre_behind_it_back() {
    let l = 6e-4;
    let (p, w) = (particle_material(), wall_material());
    let e_star = 1.0
        / ((1.0 - p.poissons_ratio.powi(2)) / p.youngs_modulus
            + (1.0 - w.poissons_ratio.powi(2)) / w.youngs_modulus);
    let hertz = |delta: f64| 4.0 / 3.0 * e_star * (R * delta).sqrt() * delta;
    let force = |z: f64, one_sided: bool| {
        let mut sim = simulation(
            domain([0.0, 0.0, -2e-4], [l, l, 6e-4], [true, true, false]),
            hertz_laws(0.5, 0.5, 0.5, 0.5),
            1e-8,
            1e-5,
        );
        let h = sim
            .add_mesh(
                &TriMesh::rectangle(2, 0.0, [0.0, 0.0], [l, l]),
                2,
                GROUP_ALL,
            )
            .unwrap();
        sim.set_mesh_one_sided(h, one_sided).unwrap();
        sim.add_particle(&sphere(1, R, [1.7e-4, 2.9e-4, z], [0.0; 3]))
            .unwrap();
        sim.setup().unwrap();
        assert!((sim.mesh_force(h) + sim.particles.force[0]).norm() <= 1e-12 * hertz(R));
        sim.particles.force[0]
    };
    let d = 0.3 * R;
    for (z, one, expected) in [
        (d, true, hertz(R - d)),
        (d, false, hertz(R - d)),
        (-d, true, hertz(R + d)),
        (-d, false, -hertz(R - d)),
        (-0.9 * R, true, hertz(1.9 * R)),
    ] {
        let f = force(z, one);
        let want = Vector3::new(0.0, 0.0, expected);
        assert!(
            (f - want).norm() <= 1e-9 * hertz(R),
            "z {z:e}, one-sided {one}: {f:?} against {want:?}"
        );
    }
    // a mesh of two triangles facing opposite ways has no front side
    let a = Vector3::new(0.0, 0.0, 0.0);
    let (b, c) = (Vector3::new(l, 0.0, 0.0), Vector3::new(0.0, l, 0.0));
    let folded = TriMesh::from_corners(&[[a, b, c], [a, c + Vector3::new(0.0, 0.0, l), b]]);
    let mut sim = simulation(
        domain([-1e-3; 3], [1e-3; 3], [false; 3]),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        1e-8,
        1e-5,
    );
    let h = sim.add_mesh(&folded, 2, GROUP_ALL).unwrap();
    let e = sim.set_mesh_one_sided(h, true).unwrap_err().to_string();
    assert!(e.contains("flat mesh"), "{e}");
    sim.set_mesh_one_sided(h, false).unwrap();
}

/// The simulated time is LAMMPS' `atime + (step − atimestep)·dt`: after 40 001 steps of 1 µs it
/// is the product 40001·1e-6 exactly (0.040000999999999995, what LIGGGHTS 3.8 prints; summing
/// the steps gave 0.040001000000019347), and after a change of dt it goes on from there.
#[test]
fn time_is_steps_times_dt_as_in_lammps() {
    let mut sim = simulation(
        domain([-1e-3; 3], [1e-3; 3], [false; 3]),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        1e-6,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [0.0; 3], [0.0; 3])).unwrap();
    sim.run(40001).unwrap();
    assert_eq!(sim.time(), 40001.0 * 1e-6);
    assert_eq!(sim.time(), 0.040000999999999995);
    sim.set_timestep(1.2e-6).unwrap();
    sim.run(3).unwrap();
    assert_eq!(sim.time(), 40001.0 * 1e-6 + 3.0 * 1.2e-6);
    sim.set_current_step(0);
    assert_eq!(
        sim.time(),
        40001.0 * 1e-6 + 3.0 * 1.2e-6,
        "reset_timestep keeps the time"
    );
    sim.run(2).unwrap();
    assert_eq!(sim.time(), 40001.0 * 1e-6 + 3.0 * 1.2e-6 + 2.0 * 1.2e-6);
}

/// A settling packing of 20 × 20 × 11 = 4400 spheres on a plane floor (more than the team's
/// thresholds for `nve/sphere` on the team, 4096, and a split reduction, 2048 in the band).
fn wide_packing(threads: usize, steps: u64) -> Simulation {
    let l = 20.0 * 2.05e-4;
    let mut sim = settling_box(l, threads);
    sim.add_plane(plane(2, 0.0)).unwrap();
    settle(&mut sim, 20, 11, 11, steps);
    sim
}

/// From 4096 particles (the team's integration, its neighbour check and the fused end of the
/// force evaluation) one and two threads agree to round-off in every per-particle sum, the
/// torques and the stress sums of the second thread's rows included (a split reduction once
/// dropped them), and in the gain statistics.
#[test]
fn threads_agree_from_4096_particles() {
    let (one, two) = (wide_packing(1, 40), wide_packing(2, 40));
    let (a, b) = (&one.particles, &two.particles);
    assert!(a.len() > 4096);
    assert!(
        one.contact_count() > 300,
        "{} contacts",
        one.contact_count()
    );
    assert_eq!(one.contact_count(), two.contact_count());
    let scale = |v: &[Vector3<f64>]| v.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let (fs, ts, vs, ws) = (
        scale(&a.force),
        scale(&a.torque),
        scale(&a.velocity),
        scale(&a.omega),
    );
    assert!(ts > 0.0 && ws > 0.0);
    for i in 0..a.len() {
        assert!(
            (a.position[i] - b.position[i]).norm() < 1e-15,
            "position {i}"
        );
        assert!((a.force[i] - b.force[i]).norm() <= 1e-9 * fs, "force {i}");
        assert!(
            (a.torque[i] - b.torque[i]).norm() <= 1e-9 * ts,
            "torque {i}"
        );
        assert!(
            (a.velocity[i] - b.velocity[i]).norm() <= 1e-9 * vs,
            "velocity {i}"
        );
        assert!((a.omega[i] - b.omega[i]).norm() <= 1e-9 * ws, "omega {i}");
    }
    let (s1, s2) = (one.stress_sum(), two.stress_sum());
    let sscale = s1.iter().map(|s| s.abs()).fold(0.0, f64::max);
    assert!(sscale > 0.0);
    for i in 0..s1.len() {
        assert!((s1[i] - s2[i]).abs() <= 1e-9 * sscale, "stress sum {i}");
    }
    let (g1, g2) = (one.gain_stats(), two.gain_stats());
    assert!(g1.max > 0.0);
    assert!((g1.max - g2.max).abs() <= 1e-9 * g1.max);
    assert!((g1.mean - g2.mean).abs() <= 1e-9 * g1.mean);
}
