//! The multi-contact variants (`mc_area`, `mc_combine`) and the gain numerators the law returns,
//! against closed-form geometry and the paper's formulas (docs/model.md §5, §18).

mod common;

use common::*;
use mcdem::law::multicontact::{area_over_pi, combine_factor};
use mcdem::law::stress::branch_length;
use mcdem::law::{
    AreaMode, CombineMode, ContactHistory, ContactInput, ContactOutput, Options, PairCoefficients,
    PairKind, PairLaw, VolumeMode, WallMode,
};
use nalgebra::Vector3;

fn input(overlap: f64, ri: f64, rj: f64) -> ContactInput<'static> {
    ContactInput {
        trace_i: 3.0 * 10e6,
        trace_j: 3.0 * 20e6,
        ..contact_input(overlap, ri, rj)
    }
}

fn mc_law(options: Options, kind: PairKind) -> PairLaw {
    let mut c = PairCoefficients::hertz(1.0, 0.5);
    c.multicontact_prefactor = 1.3;
    PairLaw::new(&particle(), &particle(), &c, &options, kind).unwrap()
}

/// The law at a contact with no history.
fn fresh(law: &PairLaw, input: &ContactInput) -> ContactOutput {
    law.evaluate(input, &mut ContactHistory::default()).unwrap()
}

/// The particle law with the default options (hertz area, summed) and with `variant`, each at a
/// fresh contact `input`.
fn default_and(variant: Options, input: &ContactInput) -> [ContactOutput; 2] {
    [Options::default(), variant].map(|o| fresh(&mc_law(o, PairKind::Particle), input))
}

#[test]
fn lens_area_of_equal_spheres_and_of_a_wall() {
    let (r, d) = (5e-5, 4e-6);
    // Two equal spheres: the intersection plane halves the gap, a² = R² − (R − δ/2)².
    let a2 = area_over_pi(AreaMode::Lens, r / 2.0, r, r, d, false);
    assert_rel(a2, r * d - d * d / 4.0, 1e-12);
    // Small overlaps: twice the Hertz area (docs/model.md Eq. 19).
    let small = 1e-9;
    let ratio = area_over_pi(AreaMode::Lens, r / 2.0, r, r, small, false)
        / area_over_pi(AreaMode::Hertz, r / 2.0, r, r, small, false);
    assert_rel(ratio, 2.0 - small / (2.0 * r), 1e-9);
    // A wall: the plane at R − δ from the centre.
    assert_rel(
        area_over_pi(AreaMode::Lens, r, r, 0.0, d, true),
        r * r - (r - d) * (r - d),
        1e-12,
    );
    // Hertz: R*·δ whatever the radii.
    assert_eq!(
        area_over_pi(AreaMode::Hertz, 3e-5, r, 7e-5, d, false),
        3e-5 * d
    );
}

#[test]
fn lens_area_of_unequal_spheres_is_the_same_circle_seen_from_both() {
    let (ri, rj, d) = (2e-5, 9e-5, 6e-6);
    let dist = ri + rj - d;
    let a2 = area_over_pi(AreaMode::Lens, ri * rj / (ri + rj), ri, rj, d, false);
    let a2_swapped = area_over_pi(AreaMode::Lens, ri * rj / (ri + rj), rj, ri, d, false);
    assert_rel(a2, a2_swapped, 1e-10);
    // The circle's points lie on both spheres: x_i + x_j = distance.
    let xi = (ri * ri - a2).sqrt();
    let xj = (rj * rj - a2).sqrt();
    assert_rel(xi + xj, dist, 1e-12);
}

#[test]
fn combine_average_halves_the_multicontact_force_and_the_gain() {
    assert_eq!(combine_factor(CombineMode::Sum), 1.0);
    assert_eq!(combine_factor(CombineMode::Average), 0.5);
    let inp = input(2e-6, R, R);
    let o = Options {
        mc_combine: CombineMode::Average,
        ..Options::default()
    };
    let [a, b] = default_and(o, &inp);
    // The paper's value (docs/model.md §17 T6): 3.675663e-3 N with the sum.
    assert_printed(a.multicontact_force, "3.675663e-3");
    assert_rel(b.multicontact_force, 0.5 * a.multicontact_force, 1e-14);
    assert_eq!(a.hysteretic_force, b.hysteretic_force);
    assert_rel(b.gain_i, 0.5 * a.gain_i, 1e-14);
}

#[test]
fn lens_area_scales_the_multicontact_force_by_the_area_ratio() {
    let d = 2e-6;
    let inp = input(d, R, R);
    let o = Options {
        mc_area: AreaMode::Lens,
        ..Options::default()
    };
    let [a, b] = default_and(o, &inp);
    let ratio = (R * d - d * d / 4.0) / (R / 2.0 * d);
    assert_rel(b.multicontact_force / a.multicontact_force, ratio, 1e-12);
    assert_rel(b.gain_i / a.gain_i, ratio, 1e-12);
}

#[test]
fn gain_numerators_are_beta_nu_area_branch() {
    let law = mc_law(Options::default(), PairKind::Particle);
    let (ri, rj, d) = (4e-5, 6e-5, 3e-6);
    let out = fresh(&law, &input(d, ri, rj));
    let rstar = ri * rj / (ri + rj);
    let bn = 1.3 * law.poisson_eq;
    let area = std::f64::consts::PI * rstar * d;
    assert_rel(out.gain_i, bn * area * branch_length(ri, d, false), 1e-13);
    assert_rel(out.gain_j, bn * area * branch_length(rj, d, false), 1e-13);
    // Without β, no gain.
    let plain = common::law(PairCoefficients::hertz(1.0, 0.5), Options::default());
    let o = fresh(&plain, &input(d, ri, rj));
    assert_eq!((o.gain_i, o.gain_j), (0.0, 0.0));
    // A wall without the mirror term has no gain; with it, l = R − δ and j's side is 0.
    let wall_off = mc_law(Options::default(), PairKind::Wall);
    let w = fresh(&wall_off, &input(d, ri, 0.0));
    assert_eq!((w.gain_i, w.gain_j), (0.0, 0.0));
    let mirror = mc_law(
        Options {
            mc_wall: WallMode::Mirror,
            ..Options::default()
        },
        PairKind::Wall,
    );
    let m = fresh(&mirror, &input(d, ri, 0.0));
    let area_w = std::f64::consts::PI * ri * d;
    assert_rel(m.gain_i, bn * area_w * (ri - d), 1e-13);
    assert_eq!(m.gain_j, 0.0);
}

#[test]
fn the_law_line_names_the_variants() {
    let o = Options {
        mc_area: AreaMode::Lens,
        mc_combine: CombineMode::Average,
        ..Options::default()
    };
    let line = o.describe();
    assert!(line.contains("mc_area=lens"), "{line}");
    assert!(line.contains("mc_combine=average"), "{line}");
    assert!(Options::default()
        .describe()
        .contains("mc_area=hertz mc_combine=sum"));
}

/// The volume of the lens where two spheres of radii a, b at centre distance d overlap, in
/// closed form: π (a + b − d)² (d² + 2d(a + b) − 3(a − b)²) / (12 d).
fn lens_volume(a: f64, b: f64, d: f64) -> f64 {
    let s = a + b - d;
    std::f64::consts::PI * s * s * (d * d + 2.0 * d * (a + b) - 3.0 * (a - b) * (a - b))
        / (12.0 * d)
}

#[test]
fn cap_volumes_of_equal_and_unequal_spheres_and_of_a_wall() {
    use mcdem::law::stress::{cap_height, cap_volume};
    let pi = std::f64::consts::PI;
    // A hemisphere and a full sphere.
    assert_rel(cap_volume(R, R), 2.0 / 3.0 * pi * R.powi(3), 1e-14);
    assert_rel(cap_volume(R, 2.0 * R), 4.0 / 3.0 * pi * R.powi(3), 1e-14);
    assert_eq!(cap_volume(R, -1e-9), 0.0);
    // Equal spheres: the plane halves the overlap, each cap is half the lens.
    let d = 8e-6;
    assert_rel(cap_height(R, R, d, false), d / 2.0, 1e-9);
    let lens = lens_volume(R, R, 2.0 * R - d);
    assert_rel(cap_volume(R, cap_height(R, R, d, false)), lens / 2.0, 1e-9);
    // Unequal spheres: the two caps make up the lens, and the small one's cap is the deeper.
    let (ri, rj, d) = (3e-5, 8e-5, 5e-6);
    let (hi, hj) = (cap_height(ri, rj, d, false), cap_height(rj, ri, d, false));
    assert_rel(hi + hj, d, 1e-9);
    assert!(hi > hj);
    assert_rel(
        cap_volume(ri, hi) + cap_volume(rj, hj),
        lens_volume(ri, rj, ri + rj - d),
        1e-9,
    );
    // A wall: the cap of depth δ, π δ² (3R − δ)/3.
    assert_eq!(cap_height(R, 0.0, d, true), d);
    assert_rel(cap_volume(R, d), pi * d * d * (3.0 * R - d) / 3.0, 1e-14);
}

#[test]
fn stress_volumes_from_the_volume_sums() {
    use mcdem::law::stress::{
        cap_volume, local_solid_fraction, particle_volume, stress_volume, volume_terms,
    };
    let vs = particle_volume(R);
    let (d1, d2) = (6e-6, 2e-6);
    // Sphere: no terms, the sphere whatever the sums.
    assert_eq!(
        volume_terms(VolumeMode::Sphere, R, R, d1, false),
        [0.0, 0.0]
    );
    assert_eq!(stress_volume(VolumeMode::Sphere, R, [1.0, 1.0]), vs);
    // Lens: minus half of each cap (a particle of equal size, and a wall).
    let t1 = volume_terms(VolumeMode::Lens, R, R, d1, false);
    let t2 = volume_terms(VolumeMode::Lens, R, 0.0, d2, true);
    assert_rel(t1[0], 0.5 * cap_volume(R, d1 / 2.0), 1e-9);
    assert_rel(t2[0], 0.5 * cap_volume(R, d2), 1e-14);
    let v = stress_volume(VolumeMode::Lens, R, [t1[0] + t2[0], 0.0]);
    assert_rel(v, vs - t1[0] - t2[0], 1e-14);
    assert_eq!(stress_volume(VolumeMode::Lens, R, [vs, 0.0]), 0.5 * vs);
    // Local: the overlap-weighted mean of (l/R)³ over φ₀ = 0.64, never below the sphere.
    let l1 = volume_terms(VolumeMode::Local, R, R, d1, false);
    let l2 = volume_terms(VolumeMode::Local, R, 0.0, d2, true);
    assert_rel(l1[0], d1 * (1.0 - d1 / (2.0 * R)).powi(3), 1e-14);
    assert_eq!(l1[1], d1);
    assert_rel(l2[0], d2 * (1.0 - d2 / R).powi(3), 1e-14);
    let sums = [l1[0] + l2[0], l1[1] + l2[1]];
    let mean = sums[0] / sums[1];
    assert_rel(
        stress_volume(VolumeMode::Local, R, sums),
        vs * mean / 0.64,
        1e-14,
    );
    assert_rel(local_solid_fraction(R, sums), 0.64 / mean, 1e-14);
    // no contacts: φ = φ₀; a dense neighbourhood: φ capped at 1
    assert_rel(
        stress_volume(VolumeMode::Local, R, [0.0, 0.0]),
        vs / 0.64,
        1e-14,
    );
    assert_eq!(stress_volume(VolumeMode::Local, R, [0.5, 1.0]), vs);
}

#[test]
fn lateral_pressure_of_an_isotropic_state_is_twice_the_mean_pressure() {
    use mcdem::law::multicontact::{lateral_pressure, trace_pressure};
    use mcdem::law::stress::tensor_contribution;
    // Six equal contacts along ±x, ±y, ±z: Σ l F n⊗n = l F · 2·I.
    let s = 3.5e-3;
    let mut sum = [0.0; 6];
    for n in [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
    ] {
        let t = tensor_contribution(s, &n);
        assert_rel(t[0] + t[1] + t[2], s, 1e-15);
        for (a, b) in sum.iter_mut().zip(t) {
            *a += b;
        }
    }
    let v = 4e-12;
    let sigma: [f64; 6] = std::array::from_fn(|k| sum[k] / v);
    let p = 2.0 * s / v;
    assert_eq!(&sigma[3..], &[0.0; 3]);
    for s in &sigma[..3] {
        assert_rel(*s, p, 1e-15);
    }
    let oblique = Vector3::new(1.0, 2.0, -2.0) / 3.0;
    for n in [Vector3::x(), oblique] {
        assert_rel(lateral_pressure(&sigma, &sigma, &n), 2.0 * p, 1e-14);
    }
    assert_rel(trace_pressure(3.0 * p, 3.0 * p), 2.0 * p, 1e-15);
    // Uniaxial along x: nothing in the plane of an x contact, 2σ_xx/2 = σ_xx for a y contact.
    let uni = [p, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(lateral_pressure(&uni, &uni, &Vector3::x()), 0.0);
    assert_rel(lateral_pressure(&uni, &uni, &Vector3::y()), p, 1e-15);
}

#[test]
fn the_law_line_names_the_stress_variants() {
    let o = Options {
        mc_volume: VolumeMode::Local,
        pressure: mcdem::law::PressureMode::Lateral,
        ..Options::default()
    };
    let line = o.describe();
    assert!(line.contains("mc_volume=local"), "{line}");
    assert!(line.contains("pressure=lateral"), "{line}");
    assert!(Options::default().describe().contains("mc_volume=sphere"));
}
