//! What a [`Simulation`] tells: box, laws, time, wall forces and contacts, stresses and gains,
//! the time-step estimates.

use nalgebra::Vector3;

use crate::engine::consistent::SweepStats;
use crate::engine::domain::{Domain, Periodicity};
use crate::engine::laws::LawTable;
use crate::engine::mesh_contact::particle_mesh_contacts;
use crate::engine::neighbor::PairList;
use crate::engine::stress::GainStats;
use crate::engine::timestep::{rayleigh_timestep, ContactStability, TimestepReport};
use crate::engine::walls::{MeshHandle, PlaneHandle, PlaneWall};
use crate::law::stress::particle_volume;
use crate::law::timestep::{particle_stiffness, stability_ratio};
use crate::law::Evaluation;

use super::{KernelConfig, PairContact, PassProfile, Simulation};

impl Simulation {
    /// The box.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The contact laws.
    pub fn laws(&self) -> &LawTable {
        &self.laws
    }

    /// The time step, s.
    pub fn timestep(&self) -> f64 {
        self.dt
    }

    /// The step counter (LIGGGHTS `step`).
    pub fn current_step(&self) -> u64 {
        self.step
    }

    /// Simulated time since creation, s: the time at the last change of dt or of the step
    /// counter plus the steps since then times dt (LAMMPS `atime + (ntimestep − atimestep)·dt`).
    pub fn time(&self) -> f64 {
        self.time + (self.step - self.time_step) as f64 * self.dt
    }

    /// The kernel combination chosen at the last set-up.
    pub fn kernel_config(&self) -> KernelConfig {
        self.config
    }

    /// Threads used by the pair loop.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Where the force evaluations' time went so far ([`PassProfile`]).
    pub fn pass_profile(&self) -> PassProfile {
        PassProfile {
            waited: self
                .team
                .as_ref()
                .map_or_else(Default::default, |t| t.waited()),
            ..self.profile
        }
    }

    /// Number of neighbour-list builds so far.
    pub fn neighbor_builds(&self) -> u64 {
        self.neighbor.builds
    }

    /// Touching contacts (pairs and walls) in the last evaluation.
    pub fn contact_count(&self) -> u64 {
        self.contacts
    }

    /// Force the particles exert on a plane wall in the last evaluation, N.
    pub fn plane_force(&self, h: PlaneHandle) -> Vector3<f64> {
        self.planes[h.0].force
    }

    /// Contacts of a plane wall in the last evaluation.
    pub fn plane_contact_count(&self, h: PlaneHandle) -> usize {
        self.planes[h.0].contacts
    }

    /// The plane wall behind a handle.
    pub fn plane(&self, h: PlaneHandle) -> &PlaneWall {
        &self.planes[h.0].wall
    }

    /// Force the particles exert on a mesh in the last evaluation (LIGGGHTS
    /// `fix mesh/surface/stress` `f_ID[1..3]`), N.
    pub fn mesh_force(&self, h: MeshHandle) -> Vector3<f64> {
        self.meshes[h.0].force
    }

    /// Force the particles exert on each triangle of a mesh in the last evaluation (in the
    /// order of [`Simulation::mesh_corners`]), N: a contact's whole force goes to the triangle
    /// of its closest point.
    pub fn mesh_face_forces(&self, h: MeshHandle) -> &[Vector3<f64>] {
        &self.meshes[h.0].face_force
    }

    /// Contacts of a mesh (one per particle and flat region) in the last evaluation.
    pub fn mesh_contact_count(&self, h: MeshHandle) -> usize {
        self.meshes[h.0].contacts
    }

    /// Current triangle corners of a mesh, m.
    pub fn mesh_corners(&self, h: MeshHandle) -> &[[Vector3<f64>; 3]] {
        &self.meshes[h.0].corners
    }

    /// Velocity of a mesh in the current step, m/s.
    pub fn mesh_velocity(&self, h: MeshHandle) -> Vector3<f64> {
        self.meshes[h.0].velocity
    }

    /// T_i used by the last evaluation (the previous step's S_i/V_i), Pa; empty unless the
    /// kernel runs with multi-contact.
    pub fn stress_trace(&self) -> &[f64] {
        if self.config.multicontact {
            &self.stress.trace
        } else {
            &[]
        }
    }

    /// S_i = Σ l·F_n,el of the last evaluation (T_i of the next step is S_i/V_i), N·m.
    pub fn stress_sum(&self) -> &[f64] {
        if self.config.multicontact {
            &self.stress.sum
        } else {
            &[]
        }
    }

    /// Multi-contact gain g_i of the last evaluation (docs/model.md Eq. 37).
    pub fn particle_gain(&self) -> &[f64] {
        if self.config.multicontact {
            &self.stress.gain
        } else {
            &[]
        }
    }

    /// Sweep counts of the consistent multi-contact evaluation (all zero in the lagged mode).
    pub fn sweep_stats(&self) -> SweepStats {
        self.sweeper.stats
    }

    /// The run's evaluation of the multi-contact term (known after [`Simulation::setup`]).
    pub fn evaluation(&self) -> Evaluation {
        self.evaluation
    }

    /// Max and mean of g_i in the last evaluation.
    pub fn gain_stats(&self) -> GainStats {
        self.stress.stats
    }

    /// The law's warning on the gain (`law::gain::gain_verdict`), the first time an evaluation
    /// drew one in this simulation; None afterwards.
    pub fn take_gain_warning(&mut self) -> Option<String> {
        self.stress.warning.take()
    }

    /// Σ_c d_c ⊗ F_c over the contacts of the last evaluation (pairs: d = x_i − x_j and the
    /// force on i; walls: the branch vector (R − δ)·n and the force on the particle), as
    /// xx, yy, zz, xy, xz, yz, N·m; zero unless [`Simulation::set_track_virial`] is on.
    pub fn virial(&self) -> [f64; 6] {
        self.virial
    }

    /// Love–Weber stress of the contacts in `volume` (m³): virial / volume, compression
    /// positive, Pa.
    pub fn box_stress(&self, volume: f64) -> [f64; 6] {
        self.virial.map(|v| v / volume)
    }

    /// Touching particle pairs with their geometry and history.
    pub fn pair_contacts(&self) -> Vec<PairContact> {
        let p = &self.particles;
        let list = &self.neighbor.pairs;
        touching_pairs(list, &p.position, &p.radius, self.domain.periodicity())
            .map(|(i, j, k, d, r)| PairContact {
                id_i: p.id[i],
                id_j: p.id[j],
                overlap: p.radius[i] + p.radius[j] - r,
                normal: d / r,
                history: list.history[k],
            })
            .collect()
    }

    /// Smallest Rayleigh time step over the particles whose type has a material, s.
    pub fn rayleigh_timestep(&self) -> Option<f64> {
        let p = &self.particles;
        (0..p.len())
            .filter_map(|i| {
                let m = self.laws.material(p.atom_type[i])?;
                let density = p.mass[i] / particle_volume(p.radius[i]);
                Some(rayleigh_timestep(p.radius[i], density, m))
            })
            .reduce(f64::min)
    }

    /// 2/ω_max from the current contacts (docs/model.md §12): ω²_max = max_i K_i/m_i with
    /// K_i from the law: Σ_c k_c (`PairLaw::contact_stiffness`) amplified by the particle's gain
    /// (`law::timestep::particle_stiffness`). Multiply by C ≈ 0.1–0.2 for a stable step. None
    /// without contacts.
    pub fn contact_timestep(&self) -> Option<f64> {
        self.contact_stability().map(|s| s.two_over_omega)
    }

    /// [`Simulation::contact_timestep`] with the particle that sets it and the other side of
    /// that particle's stiffest contact.
    pub fn contact_stability(&self) -> Option<ContactStability> {
        let p = &self.particles;
        let n = p.len();
        let mut k = vec![0.0; n];
        // the stiffest contact of each particle: its k_c and the partner (None: a wall)
        let mut stiffest: Vec<(f64, Option<u64>)> = vec![(0.0, None); n];
        let mut add = |i: usize, s: f64, partner: Option<u64>| {
            k[i] += s;
            if s > stiffest[i].0 {
                stiffest[i] = (s, partner);
            }
        };
        let per = self.domain.periodicity();
        let trace = |i: usize| {
            if self.config.multicontact {
                self.stress.trace.get(i).copied().unwrap_or(0.0)
            } else {
                0.0
            }
        };
        let gain = |i: usize| {
            if self.config.multicontact {
                self.stress.gain.get(i).copied().unwrap_or(0.0)
            } else {
                0.0
            }
        };
        let list = &self.neighbor.pairs;
        let mut any = false;
        for i in 0..list.rows().min(n) {
            for e in list.row_start[i] as usize..list.row_start[i + 1] as usize {
                let j = list.partner[e] as usize;
                let mut d = p.position[i] - p.position[j];
                per.minimum_image(&mut d);
                let delta = p.radius[i] + p.radius[j] - d.norm();
                if !(delta > 0.0) {
                    continue;
                }
                let Some(law) = self.laws.pair(p.atom_type[i], p.atom_type[j]) else {
                    continue;
                };
                let s = law.contact_stiffness(
                    p.radius[i],
                    p.radius[j],
                    delta,
                    list.history[e].max_overlap,
                    trace(i),
                    trace(j),
                );
                add(i, s, Some(p.id[j]));
                add(j, s, Some(p.id[i]));
                any = true;
            }
        }
        for plane in &self.planes {
            for &q in &plane.candidates {
                let i = q as usize;
                let delta = p.radius[i] - plane.normal_gap(&p.position[i]).1;
                if !(delta > 0.0) {
                    continue;
                }
                let Some(law) = self.laws.wall(p.atom_type[i], plane.wall.wall_type) else {
                    continue;
                };
                let max_overlap = plane.history[i].max_overlap;
                let s = law.contact_stiffness(p.radius[i], 0.0, delta, max_overlap, trace(i), 0.0);
                add(i, s, None);
                any = true;
            }
        }
        let (mut found, mut at_seams) = (Vec::new(), Vec::new());
        for mesh in &self.meshes {
            for &q in &mesh.active {
                let i = q as usize;
                let (xi, ri) = (p.position[i], p.radius[i]);
                particle_mesh_contacts(mesh, i, &xi, ri, &per, &mut found, &mut at_seams);
                let rows = mesh.row_start[i] as usize..mesh.row_start[i + 1] as usize;
                for (e, contact) in rows.zip(found.drain(..)) {
                    let Some(contact) = contact else {
                        continue;
                    };
                    let Some(law) = self.laws.wall(p.atom_type[i], mesh.wall_type) else {
                        continue;
                    };
                    let s = law.contact_stiffness(
                        p.radius[i],
                        0.0,
                        contact.overlap,
                        mesh.history[e].max_overlap,
                        trace(i),
                        0.0,
                    );
                    add(i, s, None);
                    any = true;
                }
            }
        }
        if !any {
            return None;
        }
        let (i, omega_sq) = (0..n)
            .map(|i| (i, particle_stiffness(k[i], gain(i)) / p.mass[i]))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        Some(ContactStability {
            two_over_omega: 1.0 / stability_ratio(1.0, omega_sq),
            particle: p.id[i],
            partner: stiffest[i].1,
        })
    }

    /// The time step with both estimates.
    pub fn timestep_report(&self) -> TimestepReport {
        TimestepReport {
            dt: self.dt,
            rayleigh: self.rayleigh_timestep(),
            contact: self.contact_timestep(),
        }
    }
}

/// The touching pairs of `list` (centre distance r < R_i + R_j), in list order: (i, j, the
/// list entry, d = x_i − x_j by the minimum image, r = |d|).
pub(super) fn touching_pairs<'a>(
    list: &'a PairList,
    position: &'a [Vector3<f64>],
    radius: &'a [f64],
    per: Periodicity,
) -> impl Iterator<Item = (usize, usize, usize, Vector3<f64>, f64)> + 'a {
    (0..list.rows().min(position.len())).flat_map(move |i| {
        (list.row_start[i] as usize..list.row_start[i + 1] as usize).filter_map(move |k| {
            let j = list.partner[k] as usize;
            let mut d = position[i] - position[j];
            per.minimum_image(&mut d);
            let r = d.norm();
            (r < radius[i] + radius[j]).then_some((i, j, k, d, r))
        })
    })
}
