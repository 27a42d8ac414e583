//! The consistent (in-step) evaluation of the multi-contact term (docs/model.md §11.3).
//!
//! Before the force pass of a step, with positions and histories as that pass will see them:
//! 1. one pass over every contact (pairs, plane walls, meshes, the kernels' geometry) asks the
//!    law for the normal part ([`PairLaw::evaluate_normal`], pure) and the contact's
//!    [`TraceLink`] (its elastic normal force as an affine function of the two traces), and
//!    sums the gain numerators: the run stops at g_max ≥ 0.95 (the law's verdict,
//!    `crate::law::gain`) before any sweep;
//! 2. Jacobi sweeps from u = the previous step's traces: S_i = Σ_c l_ic·F_n,el,c(u) from the
//!    links, u_new = S/V, u += ω_r·(u_new − u), until [`Evaluation::converged`]; more than
//!    k_max sweeps stop the run;
//! 3. the force pass then runs as in the lagged mode with T = u (the converged traces), so that
//!    F_mc, the Coulomb limit, rolling and the wall forces all see the same u, and the S it
//!    accumulates is S(u) (the next step's warm start).
//!
//! The pre-pass and the sweeps run on one thread; they are the only extra work of the mode.

use nalgebra::Vector3;

use crate::law::gain::{gain_message, gain_verdict, largest_gain, particle_gain, GainVerdict};
use crate::law::stress::{particle_stress, particle_volume};
use crate::law::sweep::relax;
use crate::law::{ContactHistory, Evaluation, LawError, NormalInput, PairLaw, TraceLink};

use super::domain::Periodicity;
use super::error::{EngineError, Partner};
use super::laws::LawTable;
use super::mesh_contact::particle_mesh_contacts;
use super::neighbor::PairList;
use super::particles::Particles;
use super::walls::{MeshState, PlaneState};

/// Sweep counts of the consistent evaluation over the force passes of a simulation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SweepStats {
    /// Force passes solved (one per step, plus set-ups).
    pub passes: u64,
    /// Sweeps over all passes.
    pub sweeps: u64,
    /// The most sweeps one pass took.
    pub max_sweeps: u32,
    /// Sweeps of the last pass.
    pub last_sweeps: u32,
    /// max_i |u_new,i − u_i| / max(max_i |u_i|, T_floor) at the last pass's last sweep.
    pub last_residual: f64,
}

impl SweepStats {
    /// Mean sweeps per pass (0 before the first).
    pub fn mean(&self) -> f64 {
        if self.passes == 0 {
            0.0
        } else {
            self.sweeps as f64 / self.passes as f64
        }
    }
}

/// A contact's link with the particle indices (`j` = `u32::MAX` for a wall).
#[derive(Clone, Copy, Debug)]
struct Link {
    i: u32,
    j: u32,
    link: TraceLink,
}

/// Work arrays of the sweeps, kept between steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct Sweeper {
    links: Vec<Link>,
    sum: Vec<f64>,
    gain: Vec<f64>,
    pub(crate) stats: SweepStats,
}

/// What the pre-pass reads.
pub(crate) struct Scene<'a> {
    pub(crate) particles: &'a Particles,
    pub(crate) laws: &'a LawTable,
    pub(crate) pairs: &'a PairList,
    pub(crate) planes: &'a [PlaneState],
    pub(crate) meshes: &'a [MeshState],
    pub(crate) periodicity: Periodicity,
    pub(crate) images: &'a [Vector3<f64>; 27],
    /// The contact lists keep histories (otherwise δ_max = 0, as the kernels' scratch).
    pub(crate) history: bool,
    pub(crate) step: u64,
}

fn law_error(scene: &Scene, i: usize, partner: Partner, overlap: f64, e: LawError) -> EngineError {
    EngineError::Law {
        id: scene.particles.id[i],
        partner,
        step: scene.step,
        overlap,
        message: e.message,
    }
}

fn missing(what: &str, a: u32, b: u32) -> EngineError {
    EngineError::Config(format!("no {what} law for types {a} and {b}"))
}

impl Sweeper {
    /// Solve for the traces of this pass: `trace` holds the warm start (the previous step's T)
    /// and receives the converged u.
    pub(crate) fn solve(
        &mut self,
        scene: &Scene,
        evaluation: &Evaluation,
        trace: &mut [f64],
    ) -> Result<(), EngineError> {
        let n = scene.particles.len();
        self.links.clear();
        self.gain.clear();
        self.gain.resize(n, 0.0);
        self.collect_pairs(scene, trace)?;
        self.collect_planes(scene, trace)?;
        self.collect_meshes(scene, trace)?;
        let p = scene.particles;
        let volume: Vec<f64> = p.radius.iter().map(|&r| particle_volume(r)).collect();
        // The gain before any sweep: the sweeps cannot converge at g ≥ 1.
        // (the law's gain, tie rule and verdict, as the force pass applies them afterwards)
        let gains: Vec<f64> = self
            .gain
            .iter()
            .zip(&p.radius)
            .map(|(&numerator, &r)| particle_gain(numerator, r))
            .collect();
        let (gmax, id) = largest_gain(&gains, &p.id);
        if gain_verdict(gmax) == GainVerdict::Stop {
            return Err(EngineError::Gain {
                id,
                step: scene.step,
                gain: gmax,
                message: gain_message(GainVerdict::Stop, gmax, id, scene.step),
            });
        }
        self.sum.resize(n, 0.0);
        let relaxation = evaluation.relaxation;
        let trace = &mut trace[..n];
        let mut sweeps = 0u32;
        loop {
            sweeps += 1;
            let sum = &mut self.sum[..n];
            sum.fill(0.0);
            for l in &self.links {
                let (i, j) = (l.i as usize, l.j as usize);
                if l.link.wall {
                    let (si, _) = l.link.stress_contributions(trace[i], 0.0);
                    sum[i] += si;
                } else {
                    let (si, sj) = l.link.stress_contributions(trace[i], trace[j]);
                    sum[i] += si;
                    sum[j] += sj;
                }
            }
            let (mut change, mut worst, mut largest) = (0.0f64, 0usize, 0.0f64);
            for (i, ((s, v), u)) in sum.iter().zip(&volume).zip(trace.iter()).enumerate() {
                let d = (particle_stress(*s, *v) - u).abs();
                if d > change {
                    (change, worst) = (d, i);
                }
                largest = largest.max(u.abs());
            }
            if !change.is_finite() {
                return Err(not_converged(
                    scene, evaluation, sweeps, worst, change, largest, gmax,
                ));
            }
            if evaluation.converged(change, largest) {
                let s = &mut self.stats;
                s.passes += 1;
                s.sweeps += sweeps as u64;
                s.max_sweeps = s.max_sweeps.max(sweeps);
                s.last_sweeps = sweeps;
                s.last_residual =
                    change / largest.max(evaluation.trace_floor).max(f64::MIN_POSITIVE);
                return Ok(());
            }
            if sweeps >= evaluation.max_sweeps {
                return Err(not_converged(
                    scene, evaluation, sweeps, worst, change, largest, gmax,
                ));
            }
            for ((u, s), v) in trace.iter_mut().zip(sum.iter()).zip(&volume) {
                *u = relax(*u, particle_stress(*s, *v), relaxation);
            }
        }
    }

    fn push(&mut self, i: usize, j: Option<usize>, link: TraceLink, gain: (f64, f64)) {
        // (zero numerators from a law without an active multi-contact term)
        self.gain[i] += gain.0;
        if let Some(j) = j {
            self.gain[j] += gain.1;
        }
        self.links.push(Link {
            i: i as u32,
            j: j.map_or(u32::MAX, |j| j as u32),
            link,
        });
    }

    fn collect_pairs(&mut self, scene: &Scene, trace: &[f64]) -> Result<(), EngineError> {
        let p = scene.particles;
        let pairs = scene.pairs;
        for i in 0..p.len() {
            let (k0, k1) = (pairs.row_start[i] as usize, pairs.row_start[i + 1] as usize);
            for k in k0..k1 {
                let j = pairs.partner[k] as usize;
                let d = p.position[i] - p.position[j] - scene.images[pairs.image[k] as usize];
                let rsq = d.norm_squared();
                let radsum = p.radius[i] + p.radius[j];
                if rsq >= radsum * radsum {
                    continue;
                }
                let (ti, tj) = (p.atom_type[i], p.atom_type[j]);
                let law = scene
                    .laws
                    .pair(ti, tj)
                    .ok_or_else(|| missing("particle–particle", ti, tj))?;
                let r = rsq.sqrt();
                let delta = radsum - r;
                let input = NormalInput {
                    overlap: delta,
                    radius_i: p.radius[i],
                    radius_j: p.radius[j],
                    normal_velocity: 0.0,
                    trace_i: trace[i],
                    trace_j: trace[j],
                    stress: None,
                    normal: d * (1.0 / r),
                };
                let c = &pairs.constants[k];
                let stored = if scene.history {
                    pairs.history[k].max_overlap
                } else {
                    0.0
                };
                let out = law
                    .evaluate_normal(c, &input, stored)
                    .map_err(|e| law_error(scene, i, Partner::Particle(p.id[j]), delta, e))?;
                let link = law.trace_link(c, &input, &out);
                self.push(i, Some(j), link, (out.gain_i, out.gain_j));
            }
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn wall_link(
        &mut self,
        scene: &Scene,
        law: &PairLaw,
        i: usize,
        normal: Vector3<f64>,
        delta: f64,
        hist: Option<&ContactHistory>,
        trace: &[f64],
        partner: impl FnOnce() -> Partner,
    ) -> Result<(), EngineError> {
        let p = scene.particles;
        let ri = p.radius[i];
        let c = law.contact_constants(ri, 0.0, p.mass[i], 0.0);
        let input = NormalInput {
            overlap: delta,
            radius_i: ri,
            radius_j: 0.0,
            normal_velocity: 0.0,
            trace_i: trace[i],
            trace_j: 0.0,
            stress: None,
            normal,
        };
        let stored = match hist {
            Some(h) if scene.history => h.max_overlap,
            _ => 0.0,
        };
        let out = law
            .evaluate_normal(&c, &input, stored)
            .map_err(|e| law_error(scene, i, partner(), delta, e))?;
        let link = law.trace_link(&c, &input, &out);
        // (the law's gain numerator is zero unless its wall contacts feed the gain)
        self.push(i, None, link, (out.gain_i, 0.0));
        Ok(())
    }

    fn collect_planes(&mut self, scene: &Scene, trace: &[f64]) -> Result<(), EngineError> {
        let p = scene.particles;
        for (handle, wall) in scene.planes.iter().enumerate() {
            for &q in &wall.candidates {
                let i = q as usize;
                let (normal, gap) = wall.normal_gap(&p.position[i]);
                let ri = p.radius[i];
                let delta = ri - gap;
                if !(delta > 0.0) {
                    continue;
                }
                let ti = p.atom_type[i];
                let law = scene
                    .laws
                    .wall(ti, wall.wall.wall_type)
                    .ok_or_else(|| missing("particle–wall", ti, wall.wall.wall_type))?;

                self.wall_link(
                    scene,
                    law,
                    i,
                    normal,
                    delta,
                    wall.history.get(i),
                    trace,
                    || Partner::Plane(handle),
                )?;
            }
        }
        Ok(())
    }

    fn collect_meshes(&mut self, scene: &Scene, trace: &[f64]) -> Result<(), EngineError> {
        let p = scene.particles;
        let (mut found, mut at_seams) = (Vec::new(), Vec::new());
        for (handle, mesh) in scene.meshes.iter().enumerate() {
            for &a in &mesh.active {
                let i = a as usize;
                let (xi, ri) = (p.position[i], p.radius[i]);
                let per = &scene.periodicity;
                particle_mesh_contacts(mesh, i, &xi, ri, per, &mut found, &mut at_seams);
                let rows = mesh.row_start[i] as usize..mesh.row_start[i + 1] as usize;
                for (e, contact) in rows.zip(found.drain(..)) {
                    let Some(contact) = contact else {
                        continue;
                    };
                    let ti = p.atom_type[i];
                    let law = scene
                        .laws
                        .wall(ti, mesh.wall_type)
                        .ok_or_else(|| missing("particle–wall", ti, mesh.wall_type))?;
                    let triangle = contact.triangle as usize;
                    self.wall_link(
                        scene,
                        law,
                        i,
                        contact.normal,
                        contact.overlap,
                        mesh.history.get(e),
                        trace,
                        || Partner::Mesh {
                            mesh: handle,
                            triangle,
                        },
                    )?;
                }
            }
        }
        Ok(())
    }
}

#[cold]
fn not_converged(
    scene: &Scene,
    evaluation: &Evaluation,
    sweeps: u32,
    worst: usize,
    change: f64,
    largest: f64,
    gain: f64,
) -> EngineError {
    EngineError::Sweeps {
        step: scene.step,
        id: scene.particles.id.get(worst).copied().unwrap_or(0),
        sweeps,
        change,
        threshold: evaluation.threshold(largest),
        gain,
    }
}
