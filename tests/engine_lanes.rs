//! The pair loop eight contacts at a time (`Lanes::Portable`, `Lanes::Avx2`) against one at a
//! time (`Lanes::Off`): a settling, then compressed and released packing of two particle types
//! with different laws (so batches also end where the law changes), with β > 0, gives the same
//! positions, velocities, forces, torques, stress sums, gains and contact histories bit for bit, on one
//! and on two threads; the same for `model hertz` laws (k2 = k1).

mod engine_support;

use engine_support::*;
use mcdem::engine::{
    sphere_mass, LaneChoice, Lanes, LawTable, ParticleSpec, PlaneWall, Simulation, TriMesh,
    GROUP_ALL,
};
use mcdem::law::{Material, Options, PairCoefficients, PairKind, PairLaw, Rolling};
use nalgebra::Vector3;

/// Types 1 and 2: particles of two materials (laws 1–1, 1–2, 2–2 all differ); type 3: walls.
/// `hertz`: the particle laws are `model hertz` (k2 = k1, no adhesion, no β).
fn two_type_laws(options: &Options, hertz: bool) -> LawTable {
    let soft = particle_material();
    let stiff = Material {
        youngs_modulus: 2.0 * soft.youngs_modulus,
        poissons_ratio: 0.25,
    };
    let materials = [soft, stiff];
    let mut t = LawTable::new(3);
    t.set_material(1, soft).unwrap();
    t.set_material(2, stiff).unwrap();
    t.set_material(3, wall_material()).unwrap();
    for a in 0..2 {
        for b in a..2 {
            let mut c = if hertz {
                let mut h = PairCoefficients::hertz(0.4, 0.5);
                h.coefficient_rolling_friction = 0.3;
                h
            } else {
                paper_coefficients(0.4, 1.3)
            };
            c.coefficient_friction = 0.4 + 0.1 * (a + b) as f64;
            let law = PairLaw::new(
                &materials[a],
                &materials[b],
                &c,
                options,
                PairKind::Particle,
            )
            .unwrap();
            t.set_pair(a as u32 + 1, b as u32 + 1, law).unwrap();
        }
        let wall = PairLaw::new(
            &materials[a],
            &wall_material(),
            &paper_coefficients(0.4, 0.0),
            options,
            PairKind::Wall,
        )
        .unwrap();
        t.set_wall(a as u32 + 1, 3, wall).unwrap();
    }
    t
}

/// A packing falling on a floor, then pressed by a plate moving down and back up (loading,
/// unloading and adhesive contacts).
fn packing(lanes: LaneChoice, threads: usize, options: &Options, hertz: bool) -> Simulation {
    let l = 1.2e-3;
    let mut sim = simulation(
        domain([0.0, 0.0, -1e-4], [l, l, 2.6e-3], [true, true, false]),
        two_type_laws(options, hertz),
        2e-8,
        1e-5,
    );
    sim.set_lanes(lanes);
    sim.set_threads(threads).unwrap();
    let floor = |position| PlaneWall {
        axis: 2,
        position,
        wall_type: 3,
        group: GROUP_ALL,
    };
    sim.add_plane(floor(0.0)).unwrap();
    let mut rnd = uniform(11);
    for (id, x) in column_sites(6, 8, 2.05e-4) {
        let r = R * (0.8 + 0.2 * rnd());
        let t = 1 + (rnd() < 0.5) as u32;
        let mut s = ParticleSpec::new(id, t, r, sphere_mass(r, RHO), Vector3::from(x));
        s.velocity = Vector3::new(0.1 * (rnd() - 0.5), 0.1 * (rnd() - 0.5), -0.3);
        sim.add_particle(&s).unwrap();
    }
    sim.add_nve_sphere(GROUP_ALL);
    gravity_down(&mut sim, 9.81);
    sim.run(1500).unwrap();
    // A mesh plate touching the top layer, pressing it 32 µm down and moving back up.
    let plate = TriMesh::rectangle(2, R + 7.0 * 1.9e-4 + R, [0.0, 0.0], [l, l]);
    let top = sim.add_mesh(&plate, 3, GROUP_ALL).unwrap();
    let down = sim
        .add_move_mesh_linear(top, Vector3::new(0.0, 0.0, -2.0))
        .unwrap();
    sim.run(800).unwrap();
    sim.remove_fix(down).unwrap();
    sim.add_move_mesh_linear(top, Vector3::new(0.0, 0.0, 2.0))
        .unwrap();
    sim.run(800).unwrap();
    sim
}

fn bits(v: &[Vector3<f64>]) -> Vec<[u64; 3]> {
    v.iter()
        .map(|x| [x.x.to_bits(), x.y.to_bits(), x.z.to_bits()])
        .collect()
}

/// `gains`: the laws have β > 0 (the gains must then be positive).
fn assert_same(a: &Simulation, b: &Simulation, what: &str, gains: bool) {
    let (p, q) = (&a.particles, &b.particles);
    assert_eq!(bits(&p.position), bits(&q.position), "{what}: positions");
    assert_eq!(bits(&p.velocity), bits(&q.velocity), "{what}: velocities");
    assert_eq!(bits(&p.omega), bits(&q.omega), "{what}: angular velocities");
    assert_eq!(bits(&p.force), bits(&q.force), "{what}: forces");
    assert_eq!(bits(&p.torque), bits(&q.torque), "{what}: torques");
    let s = |x: &Simulation| {
        x.stress_sum()
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(s(a), s(b), "{what}: stress sums");
    let g = |x: &Simulation| {
        let g = x.gain_stats();
        (g.max.to_bits(), g.mean.to_bits(), g.max_id)
    };
    assert_eq!(a.gain_stats().max > 0.0, gains, "{what}: gains");
    assert_eq!(g(a), g(b), "{what}: multi-contact gains");
    let h = |x: &Simulation| {
        x.pair_contacts()
            .iter()
            .map(|c| (c.id_i, c.id_j, c.history.as_slice().map(f64::to_bits)))
            .collect::<Vec<_>>()
    };
    assert_eq!(h(a), h(b), "{what}: contact histories");
}

fn lanes_against_the_scalar_loop(hertz: bool) {
    for options in [
        Options::DEFAULT,
        Options::DEFAULT_CDT,
        Options::DEFAULT_EPSD2,
    ] {
        let off = packing(LaneChoice::Off, 1, &options, hertz);
        assert_eq!(off.kernel_config().lanes, Lanes::Off);
        let contacts = off.pair_contacts().len();
        // (without adhesion fewer contacts remain after the plate lifts: 73 for hertz)
        let enough = if hertz { 50 } else { 150 };
        assert!(contacts > enough, "{contacts} contacts");
        let portable = packing(LaneChoice::Portable, 1, &options, hertz);
        assert_eq!(portable.kernel_config().lanes, Lanes::Portable);
        let gains = !hertz;
        assert_same(&off, &portable, "portable lanes", gains);
        let auto = packing(LaneChoice::Auto, 1, &options, hertz);
        let what = format!("{:?} lanes", auto.kernel_config().lanes);
        assert_same(&off, &auto, &what, gains);
        let two_off = packing(LaneChoice::Off, 2, &options, hertz);
        let two_lanes = packing(LaneChoice::Auto, 2, &options, hertz);
        assert_same(&two_off, &two_lanes, "two threads", gains);
    }
}

#[test]
fn lanes_give_the_scalar_loop_bit_for_bit() {
    lanes_against_the_scalar_loop(false);
}

/// `model hertz` (the elastic limit of the law) on the lanes, with and without CDT rolling.
#[test]
fn hertz_lanes_give_the_scalar_loop_bit_for_bit() {
    lanes_against_the_scalar_loop(true);
}

/// Laws the lanes do not serve (here tangential no_history) keep the scalar loop.
#[test]
fn other_laws_keep_one_contact_at_a_time() {
    let options = Options {
        rolling: Rolling::Off,
        tangential: mcdem::law::Tangential::NoHistory,
        ..Options::DEFAULT
    };
    let mut sim = simulation(
        domain([-1e-3; 3], [1e-3; 3], [false; 3]),
        two_type_laws(&options, false),
        1e-8,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [0.0; 3], [0.0; 3])).unwrap();
    sim.setup().unwrap();
    assert_eq!(sim.kernel_config().lanes, Lanes::Off);
}
