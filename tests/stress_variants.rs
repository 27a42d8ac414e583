//! The law variants of the particle stress in the engine, against hand computations:
//! `mc_volume sphere|lens|local` (the volume V_i of T_i = S_i/V_i and of the gain) on a periodic
//! fcc lattice and on a particle between two plates, and `pressure lateral` (docs/model.md
//! Eq. 24): equal to the trace variant in the isotropic fcc state, zero in a uniaxial chain.

mod engine_support;

use engine_support::*;
use mcdem::engine::{PlaneWall, Simulation, GROUP_ALL};
use mcdem::law::{Options, PressureMode, VolumeMode};

const PI: f64 = std::f64::consts::PI;

fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r
}

/// The cap of height h of a sphere of radius r, by hand: π h² (3r − h)/3.
fn cap(r: f64, h: f64) -> f64 {
    PI * h * h * (3.0 * r - h) / 3.0
}

/// [`fcc_cells`] (32 particles) with `options`.
fn fcc(delta: f64, beta: f64, options: Options) -> Simulation {
    fcc_cells(delta, beta, |p, w| laws(p, w, &options)).0
}

fn with_volume(v: VolumeMode) -> Options {
    Options {
        mc_volume: v,
        ..Options::default()
    }
}

/// T_i = S_i/V_i with V_i by hand for the fcc lattice (12 contacts at δ, arm l = R − δ/2):
/// sphere 4/3πR³; lens 4/3πR³ − 12·½·cap(δ/2); local 4/3πR³·(l/R)³/0.64, at least the sphere.
/// The gain uses the same V: g = 8βνAl/V.
#[test]
fn fcc_trace_and_gain_under_each_volume() {
    let beta = 1.3;
    for delta in [10e-6, 30e-6] {
        let arm = R - delta / 2.0;
        let vs = sphere_volume(R);
        let x = arm / R;
        for (mode, volume) in [
            (VolumeMode::Sphere, vs),
            (VolumeMode::Lens, vs - 6.0 * cap(R, delta / 2.0)),
            (VolumeMode::Local, (vs * x * x * x / 0.64).max(vs)),
        ] {
            let mut sim = fcc(delta, beta, with_volume(mode));
            sim.setup().unwrap();
            let s0 = sim.stress_sum().to_vec();
            // g = 2·12·βν·A·l/(3V), A = πR*δ
            let g = 8.0 * beta * NU * (PI * R / 2.0 * delta) * arm / volume;
            let stats = sim.gain_stats();
            assert!(
                close(stats.max, g, 1e-12, 1.0) && close(stats.mean, g, 1e-12, 1.0),
                "{mode:?} δ {delta:e}: gain {stats:?}, expected {g}"
            );
            sim.step().unwrap();
            for (t, s) in sim.stress_trace().iter().zip(&s0) {
                let want = s / volume;
                assert!(
                    close(*t, want, 1e-12, want),
                    "{mode:?} δ {delta:e}: T = {t:e}, expected {want:e}"
                );
            }
            println!(
                "{mode:?} δ = {delta:e}: V/V_sphere = {:.6}, g = {g:.6}",
                volume / vs
            );
        }
    }
    // the local variant's guard: at δ = 30 µm, (l/R)³/0.64 = 0.96 < 1, so V = the sphere
    assert!((0.85f64.powi(3) / 0.64) < 1.0);
}

/// One fixed particle between two plates with overlaps δ₁, δ₂ (no pair contacts): the wall caps
/// have the depth of the overlap and the local mean is weighted by the overlaps.
#[test]
fn particle_between_plates_under_each_volume() {
    let (d1, d2) = (4e-6, 9e-6);
    let h = 2.0 * R - d1 - d2;
    for (mode, volume) in [
        (VolumeMode::Sphere, sphere_volume(R)),
        (
            VolumeMode::Lens,
            sphere_volume(R) - 0.5 * cap(R, d1) - 0.5 * cap(R, d2),
        ),
        (VolumeMode::Local, {
            let m = (d1 * ((R - d1) / R).powi(3) + d2 * ((R - d2) / R).powi(3)) / (d1 + d2);
            (sphere_volume(R) * m / 0.64).max(sphere_volume(R))
        }),
    ] {
        let mut sim = simulation(
            domain([-1e-3, -1e-3, -1e-4], [1e-3, 1e-3, 1e-3], [false; 3]),
            laws(
                &paper_coefficients(0.352, 1.3),
                &paper_coefficients(0.352, 0.0),
                &with_volume(mode),
            ),
            1e-8,
            1e-5,
        );
        sim.set_track_stress(true);
        sim.add_particle(&sphere(1, R, [0.0, 0.0, R - d1], [0.0; 3]))
            .unwrap();
        for z in [0.0, h] {
            sim.add_plane(PlaneWall {
                axis: 2,
                position: z,
                wall_type: 2,
                group: GROUP_ALL,
            })
            .unwrap();
        }
        sim.setup().unwrap();
        assert_eq!(sim.contact_count(), 2);
        let s = sim.stress_sum()[0];
        assert!(s > 0.0);
        sim.step().unwrap();
        let t = sim.stress_trace()[0];
        assert!(
            close(t, s / volume, 1e-12, s / volume),
            "{mode:?}: T = {t:e}"
        );
    }
}

/// In the isotropic fcc state (Σ n⊗n = 4·I over the twelve neighbours) the lateral pressure
/// tr σ̄ − e_n·σ̄·e_n is 2p, the trace variant's (T_i + T_j)/3: the same iterates.
#[test]
fn lateral_pressure_equals_the_trace_variant_in_the_isotropic_fcc() {
    let delta = 10e-6;
    let mut trace = fcc(delta, 1.3, Options::default());
    let mut lateral = fcc(
        delta,
        1.3,
        Options {
            pressure: PressureMode::Lateral,
            ..Options::default()
        },
    );
    trace.setup().unwrap();
    lateral.setup().unwrap();
    for _ in 0..20 {
        trace.step().unwrap();
        lateral.step().unwrap();
    }
    let (a, b) = (trace.stress_sum(), lateral.stress_sum());
    // F_mc is about 11 % of the force here (g = 0.11): a wrong P would show at that level
    for (x, y) in a.iter().zip(b) {
        assert!(close(*x, *y, 1e-10, *x), "trace {x:e}, lateral {y:e}");
    }
}

/// A periodic chain along x (two contacts per particle, both along x): σ has only its xx
/// component, so the lateral pressure of every contact is 0 and no multi-contact force arises,
/// while the trace variant adds one.
#[test]
fn lateral_pressure_vanishes_in_a_uniaxial_chain() {
    let delta = 10e-6;
    let n = 6;
    let spacing = 2.0 * R - delta;
    let run = |pressure: PressureMode| {
        let mut sim = simulation(
            domain(
                [0.0, -1e-3, -1e-3],
                [n as f64 * spacing, 1e-3, 1e-3],
                [true, false, false],
            ),
            laws(
                &paper_coefficients(0.352, 1.3),
                &paper_coefficients(0.352, 0.0),
                &Options {
                    pressure,
                    ..Options::default()
                },
            ),
            1e-8,
            1e-5,
        );
        for k in 0..n {
            sim.add_particle(&sphere(
                k as u64 + 1,
                R,
                [k as f64 * spacing, 0.0, 0.0],
                [0.0; 3],
            ))
            .unwrap();
        }
        sim.setup().unwrap();
        let s0 = sim.stress_sum()[0];
        for _ in 0..5 {
            sim.step().unwrap();
        }
        (s0, sim.stress_sum()[0])
    };
    let (s0, lateral) = run(PressureMode::Lateral);
    assert_eq!(s0, lateral, "no multi-contact force in the lateral variant");
    let (t0, trace) = run(PressureMode::Trace);
    assert_eq!(s0, t0);
    assert!(
        trace > 1.01 * t0,
        "the trace variant adds F_mc: {trace:e} vs {t0:e}"
    );
}

/// Different stress volumes on the pair and a wall law are refused with a message.
#[test]
fn a_wall_with_another_stress_volume_is_refused() {
    let mut table = laws(
        &paper_coefficients(0.352, 1.3),
        &paper_coefficients(0.352, 0.0),
        &with_volume(VolumeMode::Lens),
    );
    let wall = mcdem::law::PairLaw::new(
        &wall_material(),
        &wall_material(),
        &paper_coefficients(0.352, 0.0),
        &with_volume(VolumeMode::Local),
        mcdem::law::PairKind::Wall,
    )
    .unwrap();
    table.set_wall(1, 2, wall).unwrap();
    let mut sim = simulation(domain([-1e-3; 3], [1e-3; 3], [false; 3]), table, 1e-8, 1e-5);
    sim.add_particle(&sphere(1, R, [0.0; 3], [0.0; 3])).unwrap();
    let e = sim.setup().unwrap_err().to_string();
    assert!(e.contains("mc_volume local") && e.contains("lens"), "{e}");
}
