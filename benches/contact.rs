//! Cost of one full contact evaluation (normal + multi-contact + damping + tangential history +
//! CDT rolling) through the public law API. Run: `cargo bench --bench contact`.
//! Goal (issue 2): under 30 ns per evaluation on the project's 2-core machine.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use mcdem::law::{
    ContactHistory, ContactInput, Material, Options, PairCoefficients, PairKind, PairLaw, Rolling,
};
use nalgebra::Vector3;

fn setup() -> (PairLaw, ContactInput<'static>) {
    let m = Material {
        youngs_modulus: 2.58e8,
        poissons_ratio: 0.3,
    };
    let c = PairCoefficients {
        coefficient_restitution: 0.352,
        coefficient_friction: 0.561,
        coefficient_rolling_friction: 0.3,
        unloading_stiffness: 120.0,
        adhesion_stiffness: 0.5,
        plasticity_depth: 0.99,
        pull_off_force: 0.0,
        multicontact_prefactor: 1.3,
        loading_stiffness: 0.0,
    };
    let o = Options {
        rolling: Rolling::Cdt,
        ..Options::default()
    };
    let law = PairLaw::new(&m, &m, &c, &o, PairKind::Particle).unwrap();
    let r = 1e-4;
    let mass = 1541.1 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let input = ContactInput {
        normal: Vector3::new(0.6, 0.0, 0.8),
        overlap: 4.6e-6,
        radius_i: r,
        radius_j: 0.8 * r,
        mass_i: mass,
        mass_j: 0.512 * mass,
        velocity_i: Vector3::new(0.0, 0.01, -0.02),
        velocity_j: Vector3::new(0.001, 0.0, 0.0),
        omega_i: Vector3::new(0.0, 0.0, 3.0),
        omega_j: Vector3::new(1.0, 0.0, 0.0),
        trace_i: 2e7,
        trace_j: 3e7,
        dt: 1e-8,
        update_history: true,
        ..Default::default()
    };
    (law, input)
}

fn bench(c: &mut Criterion) {
    let (law, input) = setup();
    let constants =
        law.contact_constants(input.radius_i, input.radius_j, input.mass_i, input.mass_j);
    // On the un/reloading branch: the history holds a larger δ_max; each call advances ξ.
    let start = ContactHistory {
        max_overlap: 5e-6,
        tangential_displacement: [0.0; 3],
    };
    let mut history = start;
    c.bench_function("contact evaluate (cached constants)", |b| {
        b.iter(|| {
            let out = law
                .evaluate_with_constants(&constants, black_box(&input), &mut history)
                .unwrap();
            black_box(out.force_i);
            history.max_overlap = start.max_overlap;
        })
    });
    let mut history = start;
    c.bench_function("contact evaluate (constants per call)", |b| {
        b.iter(|| {
            let out = law.evaluate(black_box(&input), &mut history).unwrap();
            black_box(out.force_i);
            history.max_overlap = start.max_overlap;
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
