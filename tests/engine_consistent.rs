//! The consistent (in-step) evaluation of the multi-contact term, `mc_eval consistent`
//! (docs/model.md §11.3), in `mcdem run`'s engine:
//! * on a fixed fcc lattice the sweeps reach the analytic fixed point F = F_H/(1 − g) in one
//!   force evaluation, in the number of Jacobi sweeps the contraction g predicts (and fewer
//!   with over-relaxation ω_r = 2/(2 − g));
//! * on a fixed cluster of unequal spheres on a mirror wall they reach the solution of the
//!   linear system (I − M)·u = b of Eq. 36, built here from the formulas of docs/model.md and
//!   solved directly;
//! * a sphere held on a plate at gain 0.8 and ω·Δt = 0.2: the lagged evaluation diverges (the
//!   §11.2 instability), the consistent one settles at the equilibrium;
//! * non-convergence and the gain limit stop the run with the step, the particle and the figure.

mod engine_support;

use engine_support::*;
use mcdem::engine::{EngineError, LawTable, Simulation, GROUP_ALL};
use mcdem::law::stability::{consistent_amplification, lagged_amplification};
use mcdem::law::{
    EvalMode, Evaluation, Material, Options, PairCoefficients, PairKind, PairLaw, WallMode,
};
use nalgebra::{DMatrix, DVector};

const PI: f64 = std::f64::consts::PI;

fn consistent(tolerance: f64, max_sweeps: u32, relaxation: f64) -> Evaluation {
    Evaluation {
        mode: EvalMode::Consistent,
        tolerance,
        max_sweeps,
        relaxation,
        trace_floor: 1.0,
    }
}

/// Type 1 particles, type 2 walls, both laws with evaluation `ev`.
fn laws_with(
    pair: &PairCoefficients,
    wall: &PairCoefficients,
    options: &Options,
    ev: Evaluation,
) -> LawTable {
    let mut t = LawTable::new(2);
    t.set_material(1, particle_material()).unwrap();
    t.set_material(2, wall_material()).unwrap();
    let make = |m: &Material, c: &PairCoefficients, kind| {
        PairLaw::new(&particle_material(), m, c, options, kind)
            .unwrap()
            .with_evaluation(ev)
            .unwrap()
    };
    t.set_pair(1, 1, make(&particle_material(), pair, PairKind::Particle))
        .unwrap();
    t.set_wall(1, 2, make(&wall_material(), wall, PairKind::Wall))
        .unwrap();
    t
}

/// [`fcc_cells`] with the evaluation `ev`.
fn fcc(delta: f64, beta: f64, ev: Evaluation) -> Simulation {
    fcc_cells(delta, beta, |p, w| laws_with(p, w, &Options::default(), ev)).0
}

/// Sweeps the uniform mode needs from u = 0 to tolerance `tol` with error factor `q` per
/// sweep: the first k with |u_k+1 − u_k| = q^k(1 − q)u* ≤ tol·(1 − q^k)u*.
fn predicted_sweeps(q: f64, tol: f64) -> u32 {
    (1..1000)
        .find(|&k| q.powi(k) * (1.0 - q) <= tol * (1.0 - q.powi(k)))
        .unwrap() as u32
        + 1
}

#[test]
fn fcc_lattice_reaches_the_analytic_fixed_point_in_one_evaluation() {
    for (delta, beta) in [(10e-6, 1.3), (30e-6, 1.3), (30e-6, 2.5)] {
        let (f_hertz, g) = fcc_expected(delta, beta);
        let tol = 1e-12;
        let arm = R - delta / 2.0;
        for relaxation in [1.0, 2.0 / (2.0 - g)] {
            let mut sim = fcc(delta, beta, consistent(tol, 200, relaxation));
            sim.setup().unwrap();
            assert_eq!(sim.evaluation().mode, EvalMode::Consistent);
            let want = f_hertz / (1.0 - g);
            for &s in sim.stress_sum() {
                let f = s / (12.0 * arm);
                assert!(
                    close(f, want, 1e-10, want),
                    "δ = {delta:e}, β = {beta}, ω_r = {relaxation}: F = {f:e}, expected F_H/(1 − g) = {want:e}"
                );
            }
            // the traces used are the fixed point too
            let volume = 4.0 / 3.0 * PI * R.powi(3);
            let t_star = 12.0 * arm * want / volume;
            for &t in sim.stress_trace() {
                assert!(
                    close(t, t_star, 1e-10, t_star),
                    "T = {t:e}, T* = {t_star:e}"
                );
            }
            // the contraction of the uniform mode: g per sweep (ω_r = 1), g/(2 − g) with the
            // over-relaxation of §11.3
            let q = 1.0 - relaxation * (1.0 - g);
            let want_sweeps = predicted_sweeps(q.abs(), tol);
            let got = sim.sweep_stats().last_sweeps;
            assert!(
                got.abs_diff(want_sweeps) <= 1,
                "δ = {delta:e}, β = {beta}, g = {g:.4}, ω_r = {relaxation:.4}: {got} sweeps, the contraction predicts {want_sweeps}"
            );
            println!("δ = {delta:e}, β = {beta}, g = {g:.4}, ω_r = {relaxation:.4}: {got} sweeps (predicted {want_sweeps})");
            // at rest the next steps start at the fixed point: one sweep each
            for _ in 0..3 {
                sim.step().unwrap();
                assert_eq!(sim.sweep_stats().last_sweeps, 1);
            }
            assert_eq!(sim.sweep_stats().passes, 4);
        }
    }
}

/// Lagged mode unchanged: the same lattice gives the lagged iterates F_H(1 − g^(k+1))/(1 − g),
/// and no sweeps are counted.
#[test]
fn lagged_default_is_untouched() {
    let (delta, beta) = (30e-6, 1.3);
    let (f_hertz, g) = fcc_expected(delta, beta);
    let mut sim = fcc(delta, beta, Evaluation::default());
    sim.setup().unwrap();
    let arm = R - delta / 2.0;
    for k in 0..5 {
        let want = f_hertz * (1.0 - g.powi(k + 1)) / (1.0 - g);
        let f = sim.stress_sum()[0] / (12.0 * arm);
        assert!(close(f, want, 1e-9, want));
        sim.step().unwrap();
    }
    assert_eq!(sim.sweep_stats().passes, 0);
}

/// Three unequal spheres touching each other and a mirror wall below them: u = b + M·u solved
/// directly, with b and M from docs/model.md Eqs. 6, 19–22 and 36 (first loading, so F_hys is
/// the virgin k1·δ^3/2).
#[test]
fn unequal_cluster_on_a_mirror_wall_matches_the_direct_solve() {
    let beta = 2.0;
    let options = Options {
        mc_wall: WallMode::Mirror,
        ..Options::default()
    };
    let mut wall_coefficients = paper_coefficients(0.352, beta);
    wall_coefficients.coefficient_rolling_friction = 0.0;
    let mut sim = simulation(
        domain([-5e-4; 3], [5e-4; 3], [false; 3]),
        laws_with(
            &paper_coefficients(0.352, beta),
            &wall_coefficients,
            &options,
            consistent(1e-13, 200, 1.0),
        ),
        1e-8,
        1e-5,
    );
    let radii = [1.0e-4, 0.7e-4, 1.3e-4];
    // on the wall z = 0 with overlaps 4, 6, 3 µm; in contact with each other by construction
    let wall_overlap = [4e-6, 6e-6, 3e-6];
    let z: Vec<f64> = (0..3).map(|k| radii[k] - wall_overlap[k]).collect();
    let pair_overlap = [(0, 1, 5e-6), (0, 2, 7e-6), (1, 2, 4e-6)];
    // x_0 = (0, 0); x_1 on the x axis; x_2 from the two distances
    let dist = |a: usize, b: usize, d: f64| {
        let r = radii[a] + radii[b] - d;
        (r * r - (z[a] - z[b]).powi(2)).sqrt() // horizontal distance
    };
    let h01 = dist(0, 1, pair_overlap[0].2);
    let h02 = dist(0, 2, pair_overlap[1].2);
    let h12 = dist(1, 2, pair_overlap[2].2);
    let x2 = (h02 * h02 - h12 * h12 + h01 * h01) / (2.0 * h01);
    let y2 = (h02 * h02 - x2 * x2).sqrt();
    let xy = [[0.0, 0.0], [h01, 0.0], [x2, y2]];
    for k in 0..3 {
        sim.add_particle(&sphere(
            k as u64 + 1,
            radii[k],
            [xy[k][0], xy[k][1], z[k]],
            [0.0; 3],
        ))
        .unwrap();
    }
    add_floor(&mut sim);
    sim.setup().unwrap();
    assert_eq!(sim.contact_count(), 6);

    // Eq. 36 by hand
    let (e, nu) = (E, NU);
    let wall = wall_material();
    let pair_e_star = 1.0 / (2.0 * (1.0 - nu * nu) / e);
    let wall_e_star =
        1.0 / ((1.0 - nu * nu) / e + (1.0 - wall.poissons_ratio.powi(2)) / wall.youngs_modulus);
    let wall_nu = 2.0 * nu * wall.poissons_ratio / (nu + wall.poissons_ratio);
    let volume: Vec<f64> = radii.iter().map(|r| 4.0 / 3.0 * PI * r.powi(3)).collect();
    let mut m = DMatrix::<f64>::zeros(3, 3);
    let mut b = DVector::<f64>::zeros(3);
    for &(i, j, d) in &pair_overlap {
        let r_star = radii[i] * radii[j] / (radii[i] + radii[j]);
        let f_hys = 4.0 / 3.0 * pair_e_star * r_star.sqrt() * d.powf(1.5);
        let slope = beta * nu * PI * r_star * d / 3.0; // F_mc = slope·(u_i + u_j)
        for (a, c) in [(i, j), (j, i)] {
            let arm = radii[a] - d / 2.0;
            b[a] += arm * f_hys / volume[a];
            m[(a, a)] += arm * slope / volume[a];
            m[(a, c)] += arm * slope / volume[a];
        }
    }
    for k in 0..3 {
        let d = wall_overlap[k];
        let f_hys = 4.0 / 3.0 * wall_e_star * radii[k].sqrt() * d.powf(1.5);
        let slope = beta * wall_nu * PI * radii[k] * d / 3.0; // mirror: F_mc = slope·2u_k
        let arm = radii[k] - d;
        b[k] += arm * f_hys / volume[k];
        m[(k, k)] += 2.0 * arm * slope / volume[k];
    }
    let u = (DMatrix::<f64>::identity(3, 3) - &m)
        .lu()
        .solve(&b)
        .expect("I − M is regular");
    let lagged_first = &b; // what the lagged mode would use after one evaluation
    for k in 0..3 {
        let got = sim.stress_sum()[k] / volume[k];
        assert!(
            close(got, u[k], 1e-10, u[k]),
            "particle {k}: T = {got:e} from the sweeps, {:e} from the direct solve",
            u[k]
        );
        assert!(close(sim.stress_trace()[k], u[k], 1e-10, u[k]));
        // the feedback is not negligible here (so the test can tell the modes apart)
        assert!((u[k] - lagged_first[k]).abs() > 1e-3 * u[k]);
    }
    // the gains printed by the engine are the row sums of M (Eq. 37)
    for k in 0..3 {
        let row: f64 = (0..3).map(|c| m[(k, c)]).sum();
        assert!(close(sim.particle_gain()[k], row, 1e-12, 1.0));
    }
    println!(
        "u = {:?} Pa, gains {:?}, {} sweeps",
        u.as_slice(),
        sim.particle_gain(),
        sim.sweep_stats().last_sweeps
    );
}

/// A sphere pressed onto a plate (gravity, `mc_wall mirror`, elastic law) at the overlap where
/// the mirror contact's gain is `g`; the initial overlap 2 % above the equilibrium; no
/// integrator yet ([`deviation`] adds it).
fn sphere_on_plate(g_target: f64, omega_dt: f64, ev: Evaluation) -> (Simulation, f64, f64) {
    let x = 0.1; // δ/R at the equilibrium
    let wall = wall_material();
    let nu_eq = 2.0 * NU * wall.poissons_ratio / (NU + wall.poissons_ratio);
    // g = 2βν/(3V)·l·A = βν·x(1 − x)/2 (A = πRδ, l = R − δ)
    let beta = g_target / (nu_eq * x * (1.0 - x) / 2.0);
    let elastic = |beta: f64| PairCoefficients {
        unloading_stiffness: 1.0,
        adhesion_stiffness: 0.0,
        coefficient_rolling_friction: 0.0,
        ..paper_coefficients(0.352, beta)
    };
    let options = Options {
        mc_wall: WallMode::Mirror,
        ..Options::default()
    };
    let e_star =
        1.0 / ((1.0 - NU * NU) / E + (1.0 - wall.poissons_ratio.powi(2)) / wall.youngs_modulus);
    let delta = x * R;
    let mass = RHO * 4.0 / 3.0 * PI * R.powi(3);
    let f_hys = 4.0 / 3.0 * e_star * R.sqrt() * delta.powf(1.5);
    let weight = f_hys / (1.0 - g_target);
    // ω·Δt with the Hertz tangent stiffness 2E*√(Rδ) of the hysteretic part
    let omega = (2.0 * e_star * (R * delta).sqrt() / mass).sqrt();
    let dt = omega_dt / omega;
    let mut sim = simulation(
        domain([-3e-4, -3e-4, -1e-4], [3e-4, 3e-4, 1e-3], [false; 3]),
        laws_with(&elastic(0.0), &elastic(beta), &options, ev),
        dt,
        1e-5,
    );
    sim.add_particle(&sphere(1, R, [0.0, 0.0, R - 1.02 * delta], [0.0; 3]))
        .unwrap();
    add_floor(&mut sim);
    gravity_down(&mut sim, weight / mass);
    (sim, delta, dt)
}

/// How a run released after 300 steps held in place went (held, so that the lagged traces,
/// too, start at their fixed point: 0.8^300 ≈ 1e-29).
struct Released {
    /// max |δ − δ_eq| over the steps from `from` on (or to the error).
    late: f64,
    /// max |δ − δ_eq| over all steps after the release.
    all: f64,
    /// Steps done after the release, and the error that stopped the run.
    steps: usize,
    error: Option<EngineError>,
}

fn release(sim: &mut Simulation, delta_eq: f64, from: usize, to: usize) -> Released {
    let mut r = Released {
        late: 0.0,
        all: 0.0,
        steps: 0,
        error: None,
    };
    let held = sim
        .setup()
        .and_then(|_| (0..300).try_for_each(|_| sim.step()));
    if let Err(e) = held {
        r.error = Some(e);
        return r;
    }
    sim.add_nve_sphere(GROUP_ALL);
    for step in 0..to {
        if let Err(e) = sim.step() {
            r.error = Some(e);
            return r;
        }
        r.steps += 1;
        let d = (R - sim.particles.position[0].z - delta_eq).abs();
        r.all = r.all.max(d);
        if step >= from {
            r.late = r.late.max(d);
        }
    }
    r
}

#[test]
fn high_gain_lagged_diverges_consistent_is_stable() {
    let (g, omega_dt) = (0.8, 0.2);
    // the scalar model of §11.2 (ζ of the Hertz damping at e = 0.352: √(5/6)·|β_e|)
    let beta_e = (0.352f64).ln() / ((0.352f64).ln().powi(2) + PI * PI).sqrt();
    let zeta = (5.0f64 / 6.0).sqrt() * beta_e.abs();
    let lagged_z = lagged_amplification(g, zeta, omega_dt);
    let consistent_z = consistent_amplification(g, zeta, omega_dt);
    println!("ζ = {zeta:.3}: |z| lagged {lagged_z:.4}, consistent {consistent_z:.4}");
    assert!(lagged_z > 1.0 && consistent_z < 1.0);

    let steps = 3000;
    let (mut sim, delta_eq, _) = sphere_on_plate(g, omega_dt, consistent(1e-10, 200, 1.0));
    let initial = 0.02 * delta_eq;
    let c = release(&mut sim, delta_eq, steps - steps / 10, steps);
    assert!(c.error.is_none(), "consistent: {:?}", c.error);
    println!(
        "consistent: max |δ − δ_eq|/δ_eq {:.3e} after the release (start 2e-2), {:.3e} over the last tenth of {steps} steps; sweeps per evaluation mean {:.2}, max {}",
        c.all / delta_eq,
        c.late / delta_eq,
        sim.sweep_stats().mean(),
        sim.sweep_stats().max_sweeps
    );
    assert!(c.all <= 1.001 * initial, "consistent: the deviation grew");
    assert!(
        c.late < 1e-6 * initial,
        "consistent: the oscillation did not decay ({:e} m)",
        c.late
    );
    assert!(close(sim.gain_stats().max, g, 1e-6, 1.0));

    let (mut sim, _, _) = sphere_on_plate(g, omega_dt, Evaluation::default());
    let l = release(&mut sim, delta_eq, steps - steps / 10, steps);
    println!(
        "lagged: max |δ − δ_eq|/δ_eq {:.3e} in {} steps after the release; {}",
        l.all / delta_eq,
        l.steps,
        l.error
            .as_ref()
            .map_or("no error".to_string(), |e| e.to_string())
    );
    // the oscillation grows until the gain limit stops the run (or, without it, grows on)
    assert!(l.all > 5.0 * initial, "lagged: no growth");
    match &l.error {
        Some(EngineError::Gain { .. }) => assert!(l.steps < steps),
        Some(e) => panic!("lagged: unexpected error {e}"),
        None => assert!(l.late > 5.0 * initial),
    }
}

#[test]
fn non_convergence_names_step_particle_and_figure() {
    // g ≈ 0.3 needs ~20 sweeps to 1e-12 from T = 0: allow 3
    let mut sim = fcc(30e-6, 1.3, consistent(1e-12, 3, 1.0));
    let e = sim.setup().unwrap_err();
    let EngineError::Sweeps {
        step,
        sweeps,
        change,
        threshold,
        gain,
        ..
    } = e.clone()
    else {
        panic!("expected a sweep error, got {e}");
    };
    assert_eq!((step, sweeps), (0, 3));
    assert!(change > threshold && gain > 0.29 && gain < 0.31);
    let text = e.to_string();
    assert!(
        text.contains("did not converge at step 0") && text.contains("particle"),
        "{text}"
    );
    println!("{text}");
}

#[test]
fn gain_limit_stops_before_the_sweeps() {
    // g = 8βνAl/V ≥ 0.95 on the lattice
    let (delta, _) = (30e-6, 0.0);
    let (_, g1) = fcc_expected(delta, 1.0);
    let beta = 0.96 / g1;
    let mut sim = fcc(delta, beta, consistent(1e-10, 20, 1.0));
    match sim.setup() {
        Err(EngineError::Gain { gain, step, .. }) => {
            assert_eq!(step, 0);
            assert!(gain >= 0.95, "{gain}");
        }
        other => panic!("expected the gain error, got {other:?}"),
    }
}

#[test]
fn settings_are_checked() {
    let law = law(paper_coefficients(0.352, 1.0), Options::default());
    for (ev, name) in [
        (consistent(0.0, 20, 1.0), "mc_tol"),
        (consistent(1e-2, 20, 1.0), "mc_tol"),
        (consistent(1e-10, 0, 1.0), "mc_sweeps"),
        (consistent(1e-10, 20, 2.0), "mc_relax"),
        (consistent(1e-10, 20, 0.0), "mc_relax"),
        (
            Evaluation {
                trace_floor: -1.0,
                ..consistent(1e-10, 20, 1.0)
            },
            "mc_floor",
        ),
    ] {
        let e = law.clone().with_evaluation(ev).unwrap_err();
        assert_eq!(e.name, name, "{e}");
    }
    let lateral = PairLaw::new(
        &particle_material(),
        &particle_material(),
        &paper_coefficients(0.352, 1.0),
        &Options {
            pressure: mcdem::law::PressureMode::Lateral,
            ..Options::default()
        },
        PairKind::Particle,
    )
    .unwrap();
    assert_eq!(
        lateral
            .with_evaluation(consistent(1e-10, 20, 1.0))
            .unwrap_err()
            .name,
        "mc_eval"
    );
}
