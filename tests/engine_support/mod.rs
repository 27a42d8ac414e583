//! Helpers shared by the engine tests (`tests/engine_*.rs`).
#![allow(dead_code)]

use mcdem::engine::{
    sphere_mass, Domain, Gravity, LawTable, NeighborSettings, ParticleSpec, PlaneWall, Simulation,
    GROUP_ALL,
};
use mcdem::law::{Material, Options, PairCoefficients};
use nalgebra::Vector3;

#[path = "../common/mod.rs"]
mod common;

/// docs/model.md §17 common set-up (tests/common): particles E = 2.58e8 Pa, ν = 0.3,
/// ρ = 1541.1 kg/m³, R = 100 µm; walls E = 7.62e10 Pa, ν = 0.31.
#[allow(unused_imports)]
pub use common::{
    assert_ran, law, liggghts_available, scratch, uniform, wall_law, E, FCC_BASIS, NU, R, RHO,
};

pub fn particle_material() -> Material {
    common::particle()
}

pub fn wall_material() -> Material {
    common::wall()
}

/// Type 1 particles, type 2 walls, with the given pair and wall coefficients and options.
pub fn laws(pair: &PairCoefficients, wall: &PairCoefficients, options: &Options) -> LawTable {
    let mut t = LawTable::new(2);
    t.set_material(1, particle_material()).unwrap();
    t.set_material(2, wall_material()).unwrap();
    t.set_pair(1, 1, common::law(*pair, *options)).unwrap();
    t.set_wall(1, 2, common::wall_law(*wall, *options)).unwrap();
    t
}

/// Elastic Hertz laws (LIGGGHTS `hertz tangential history`): pair e, μ and wall e, μ.
pub fn hertz_laws(e: f64, mu: f64, e_wall: f64, mu_wall: f64) -> LawTable {
    laws(
        &PairCoefficients::hertz(e, mu),
        &PairCoefficients::hertz(e_wall, mu_wall),
        &Options::default(),
    )
}

/// The paper's law (Table 3 ratios) with a chosen restitution and multi-contact prefactor β.
#[allow(unused_imports)]
pub use common::paper_coefficients;

pub fn domain(lo: [f64; 3], hi: [f64; 3], periodic: [bool; 3]) -> Domain {
    Domain::new(Vector3::from(lo), Vector3::from(hi), periodic).unwrap()
}

pub fn simulation(domain: Domain, laws: LawTable, dt: f64, skin: f64) -> Simulation {
    Simulation::new(domain, laws, dt, NeighborSettings { skin }).unwrap()
}

/// A type-1 sphere of radius `r` and density [`RHO`].
pub fn sphere(id: u64, r: f64, x: [f64; 3], v: [f64; 3]) -> ParticleSpec {
    let mut s = ParticleSpec::new(id, 1, r, sphere_mass(r, RHO), Vector3::from(x));
    s.velocity = Vector3::from(v);
    s
}

/// |a − b| ≤ tol·scale.
pub fn close(a: f64, b: f64, tol: f64, scale: f64) -> bool {
    (a - b).abs() <= tol * scale
}

/// Spheres of radius R on `cells`³ face-centred cubic cells of lattice constant `a` from the
/// origin, ids from 1 in the order cell x, y, z, site, at rest.
pub fn add_fcc(sim: &mut Simulation, cells: usize, a: f64) {
    let mut id = 1;
    for i in 0..cells {
        for j in 0..cells {
            for k in 0..cells {
                for b in FCC_BASIS {
                    let x = [
                        (i as f64 + b[0]) * a,
                        (j as f64 + b[1]) * a,
                        (k as f64 + b[2]) * a,
                    ];
                    sim.add_particle(&sphere(id, R, x, [0.0; 3])).unwrap();
                    id += 1;
                }
            }
        }
    }
}

/// 2×2×2 periodic fcc cells of spheres R with nearest-neighbour overlap `delta`, no integrator
/// (particles fixed), Δt = 1e-8 s, skin 1e-5 m; the laws from `laws` given the pair
/// coefficients (paper, e = 0.352, β = `beta`) and the wall's (β = 0). Returns the box edge too.
pub fn fcc_cells(
    delta: f64,
    beta: f64,
    laws: impl FnOnce(&PairCoefficients, &PairCoefficients) -> LawTable,
) -> (Simulation, f64) {
    let a = (2.0 * R - delta) * std::f64::consts::SQRT_2;
    let l = 2.0 * a;
    let mut sim = simulation(
        domain([0.0; 3], [l; 3], [true; 3]),
        laws(
            &common::paper_coefficients(0.352, beta),
            &common::paper_coefficients(0.352, 0.0),
        ),
        1e-8,
        1e-5,
    );
    add_fcc(&mut sim, 2, a);
    (sim, l)
}

/// F_H = 4/3·E*·√R*·δ^3/2 and g = 8βν·A·l/V for equal spheres at overlap δ (docs/model.md
/// Eqs. 6, 19, 37), as [`fcc_cells`] holds them.
pub fn fcc_expected(delta: f64, beta: f64) -> (f64, f64) {
    let e_star = E / (2.0 * (1.0 - NU * NU));
    let r_star = R / 2.0;
    let f_hertz = 4.0 / 3.0 * e_star * r_star.sqrt() * delta.powf(1.5);
    let area = std::f64::consts::PI * r_star * delta;
    let arm = R - delta / 2.0;
    let volume = 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    (f_hertz, 8.0 * beta * NU * area * arm / volume)
}

/// The `n` × `n` × `layers` sites of a loose column, `spacing` apart across and 1.9e-4 m apart
/// up from z = R, with ids from 1, x fastest.
pub fn column_sites(
    n: usize,
    layers: usize,
    spacing: f64,
) -> impl Iterator<Item = (u64, [f64; 3])> {
    let sites = (0..layers).flat_map(move |k| {
        (0..n).flat_map(move |j| {
            (0..n).map(move |i| {
                [
                    (i as f64 + 0.5) * spacing,
                    (j as f64 + 0.5) * spacing,
                    R + k as f64 * 1.9e-4,
                ]
            })
        })
    });
    (1..).zip(sites)
}

/// The floor: a type-2 plane wall at z = 0 acting on every particle.
pub fn add_floor(sim: &mut Simulation) {
    sim.add_plane(PlaneWall {
        axis: 2,
        position: 0.0,
        wall_type: 2,
        group: GROUP_ALL,
    })
    .unwrap();
}

/// Gravity of `g` (m/s²) along −z on every particle.
pub fn gravity_down(sim: &mut Simulation, g: f64) {
    sim.set_gravity(Some(Gravity {
        acceleration: Vector3::new(0.0, 0.0, -g),
        group: GROUP_ALL,
    }));
}

/// Set `sim` up, then step it `steps` times and keep `row(sim)` after each step.
pub fn record<T>(
    sim: &mut Simulation,
    steps: usize,
    mut row: impl FnMut(&Simulation) -> T,
) -> Vec<T> {
    sim.setup().unwrap();
    (0..steps)
        .map(|_| {
            sim.step().unwrap();
            row(sim)
        })
        .collect()
}
