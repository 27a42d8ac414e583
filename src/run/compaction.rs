//! `mcdem run DECK --compaction-csv FILE`: the compaction study's table, one row per thermo
//! output, written natively from the engine state (the decks themselves stay plain LIGGGHTS).
//!
//! The two plates are the two meshes of the deck's `fix wall/gran … mesh` (the lower one is the
//! bottom plate). Quantities (docs/model.md §14, SI units, compression positive):
//! * H0: plate distance of the first row (the start of compression); H: current distance;
//!   `strain` = (H0 − H)/H (docs/model.md §14 (b), the study's definition), `eng_strain` = 1 − H/H0,
//!   `true_strain` = ln(H0/H);
//! * `sigma_top`, `sigma_bottom`: plate loads over the plate area Lx·Ly: the mesh force plus
//!   the load of a `fix wall/reflect` z face at the plate's height (its force averaged over the
//!   fix's `average` steps, [`crate::engine::WallReflect::mean_force`]; docs/compaction.md
//!   "Plate stress"); `sigma_top_faces` is the face's part of `sigma_top`;
//! * `sigma_xx`, `sigma_yy`, `sigma_zz`: Love–Weber box stress Σ_c d_c ⊗ F_c / (Lx·Ly·H) over
//!   pair and plate contacts (total contact forces); `mean_pressure` = their mean;
//! * `D_nom` = ΣV_p/(Lx·Ly·H) over the particles whose centre lies between the plates;
//!   `D_corr` subtracts the lens volume of every touching pair (docs/model.md §14) and the cap of
//!   every sphere beyond a plate; `behind_plates` counts the particles whose centre is not
//!   between the plates (fines squeezed through a plate);
//! * `coordination` = 2·(touching pairs)/N; `max_overlap_ratio` = max δ/min(R_i, R_j) over pairs
//!   (δ/R for plates);
//! * `gain_max`, `gain_mean`: the multi-contact gain g_i of docs/model.md Eq. 37 (0 when β = 0);
//! * `kinetic_J`; `elastic_J`: the energy the pair contacts would return when unloaded along
//!   their current un/reloading branch (hysteretic force only, no multi-contact term);
//!   `ke_ratio` = kinetic/elastic;
//! * `inertial_number` I = (|v_top|/H)·d̄·√(ρ̄/p) with the number-mean diameter d̄, the mean
//!   density ρ̄ and p = `mean_pressure` (NaN while p ≤ 0);
//! * `dt_s` and `dt_over_2_omega`: the time step as a fraction C of 2/ω_max of the current
//!   contacts (docs/model.md §12: keep C ≲ 0.1–0.2).

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use crate::engine::{Fix, MeshHandle, Simulation};
use crate::law::stress::cap_volume;

use super::output::LiveFile;

/// Column names of the table, in order.
pub const COLUMNS: [&str; 29] = [
    "step",
    "time_s",
    "H0_m",
    "H_m",
    "strain",
    "eng_strain",
    "true_strain",
    "plate_speed_m_s",
    "sigma_top_Pa",
    "sigma_bottom_Pa",
    "sigma_top_faces_Pa",
    "sigma_xx_Pa",
    "sigma_yy_Pa",
    "sigma_zz_Pa",
    "mean_pressure_Pa",
    "D_nom",
    "D_corr",
    "coordination",
    "max_overlap_ratio",
    "gain_max",
    "gain_mean",
    "kinetic_J",
    "elastic_J",
    "ke_ratio",
    "inertial_number",
    "dt_s",
    "dt_over_2_omega",
    "behind_plates",
    "contacts",
];

/// The open table and what it needs to know of the scene.
pub(crate) struct CompactionLog {
    file: LiveFile,
    bottom: MeshHandle,
    top: MeshHandle,
    h0: Option<f64>,
    last_step: Option<u64>,
}

/// Height of a mesh: z of its first vertex (the plates are flat and horizontal).
fn plate_z(sim: &Simulation, h: MeshHandle) -> f64 {
    sim.mesh_corners(h).first().map_or(f64::NAN, |c| c[0].z)
}

/// The load (N, along +z) of the `wall/reflect` z faces at height `z` — high faces for the
/// top plate (`hi`), low ones for the bottom plate — within 1e-9 of the plate distance `h`.
fn face_load(sim: &Simulation, z: f64, hi: bool, h: f64) -> f64 {
    let mut load = 0.0;
    for fix in sim.fixes() {
        let Fix::WallReflect(w) = fix else { continue };
        for (k, f) in w.faces.iter().enumerate() {
            if f.axis == 2 && f.hi == hi && (f.position - z).abs() <= 1e-9 * h.abs() {
                load += w.mean_force(k);
            }
        }
    }
    load
}

/// Volume of the lens shared by spheres R1, R2 at centre distance d (docs/model.md §14).
pub fn lens_volume(r1: f64, r2: f64, d: f64) -> f64 {
    let overlap = r1 + r2 - d;
    if overlap <= 0.0 || d <= 0.0 {
        return 0.0;
    }
    PI * overlap
        * overlap
        * (d * d + 2.0 * d * r1 + 2.0 * d * r2 - 3.0 * r1 * r1 - 3.0 * r2 * r2 + 6.0 * r1 * r2)
        / (12.0 * d)
}

impl CompactionLog {
    /// Open `path` for the scene of `sim` with plate meshes `meshes` (exactly two; the lower
    /// is the bottom plate). Turns on the engine's virial accumulation.
    pub(crate) fn create(
        path: &Path,
        sim: &mut Simulation,
        meshes: &[MeshHandle],
    ) -> Result<CompactionLog, String> {
        let [a, b] = meshes else {
            return Err(format!(
                "--compaction-csv needs the two plates as the meshes of fix wall/gran (found {} mesh{})",
                meshes.len(),
                if meshes.len() == 1 { "" } else { "es" }
            ));
        };
        let (bottom, top) = if plate_z(sim, *a) <= plate_z(sim, *b) {
            (*a, *b)
        } else {
            (*b, *a)
        };
        for h in [bottom, top] {
            let corners = sim.mesh_corners(h);
            let z0 = plate_z(sim, h);
            if corners.iter().flatten().any(|v| (v.z - z0).abs() > 1e-12) {
                return Err(
                    "--compaction-csv: the plate meshes must be flat and horizontal (all vertices at one z)"
                        .into(),
                );
            }
        }
        if !(sim.domain().periodic[0] && sim.domain().periodic[1]) {
            return Err("--compaction-csv: the box must be periodic in x and y".into());
        }
        sim.set_track_virial(true);
        let mut file = LiveFile::create(path, false)
            .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        file.write_str(&format!("{}\n", COLUMNS.join(",")))
            .map_err(|e| e.to_string())?;
        Ok(CompactionLog {
            file,
            bottom,
            top,
            h0: None,
            last_step: None,
        })
    }

    /// Append the row of the current state (once per step).
    pub(crate) fn record(&mut self, sim: &Simulation) -> Result<(), String> {
        let step = sim.current_step();
        if self.last_step == Some(step) {
            return Ok(());
        }
        self.last_step = Some(step);
        let row = self.row(sim);
        let mut line = String::new();
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            if k == 0 || k + 2 >= row.len() {
                let _ = write!(line, "{}", *v as u64);
            } else if v.is_finite() {
                let _ = write!(line, "{v:.9e}");
            } else {
                line.push_str("NaN");
            }
        }
        line.push('\n');
        self.file.write_str(&line).map_err(|e| e.to_string())
    }

    fn row(&mut self, sim: &Simulation) -> [f64; COLUMNS.len()] {
        let p = &sim.particles;
        let n = p.len();
        let l = sim.domain().length();
        let area = l.x * l.y;
        let (zb, zt) = (plate_z(sim, self.bottom), plate_z(sim, self.top));
        let h = zt - zb;
        let h0 = *self.h0.get_or_insert(h);
        let volume = area * h;
        let speed = sim.mesh_velocity(self.top).z - sim.mesh_velocity(self.bottom).z;
        let face_top = face_load(sim, zt, true, h);
        let face_bottom = face_load(sim, zb, false, h);
        let sigma_top = (sim.mesh_force(self.top).z + face_top) / area;
        let sigma_bottom = -(sim.mesh_force(self.bottom).z + face_bottom) / area;
        let stress = sim.box_stress(volume);
        let mean_pressure = (stress[0] + stress[1] + stress[2]) / 3.0;

        let between = |i: usize| (zb..=zt).contains(&p.position[i].z);
        let behind = (0..n).filter(|&i| !between(i)).count();
        let solid: f64 = (0..n)
            .filter(|&i| between(i))
            .map(|i| 4.0 / 3.0 * PI * p.radius[i].powi(3))
            .sum();
        let mut lost = 0.0;
        let mut max_ratio = 0.0f64;
        let mut elastic = 0.0;
        let contacts = sim.pair_contacts();
        for c in &contacts {
            let (Some(i), Some(j)) = (p.index_of(c.id_i), p.index_of(c.id_j)) else {
                continue;
            };
            let (ri, rj) = (p.radius[i], p.radius[j]);
            lost += lens_volume(ri, rj, ri + rj - c.overlap);
            max_ratio = max_ratio.max(c.overlap / ri.min(rj));
            if let Some(law) = sim.laws().pair(p.atom_type[i], p.atom_type[j]) {
                let k = law.contact_constants(ri, rj, p.mass[i], p.mass[j]);
                elastic += law.recoverable_energy(&k, c.overlap, c.history.max_overlap);
            }
        }
        for i in (0..n).filter(|&i| between(i)) {
            let (z, r) = (p.position[i].z, p.radius[i]);
            for gap in [z - zb, zt - z] {
                if gap < r {
                    lost += cap_volume(r, r - gap);
                    max_ratio = max_ratio.max((r - gap) / r);
                }
            }
        }
        let kinetic = p.kinetic_energy();
        let gain = sim.gain_stats();
        let (d_mean, rho) = if n > 0 {
            let d = p.radius.iter().map(|r| 2.0 * r).sum::<f64>() / n as f64;
            let m: f64 = p.mass.iter().sum();
            let v: f64 = p.radius.iter().map(|r| 4.0 / 3.0 * PI * r.powi(3)).sum();
            (d, m / v)
        } else {
            (0.0, 0.0)
        };
        let inertial = if mean_pressure > 0.0 {
            speed.abs() / h * d_mean * (rho / mean_pressure).sqrt()
        } else {
            f64::NAN
        };
        let dt = sim.timestep();
        let c = sim.contact_timestep().map_or(f64::NAN, |t| dt / t);
        [
            sim.current_step() as f64,
            sim.time(),
            h0,
            h,
            (h0 - h) / h,
            1.0 - h / h0,
            (h0 / h).ln(),
            speed,
            sigma_top,
            sigma_bottom,
            face_top / area,
            stress[0],
            stress[1],
            stress[2],
            mean_pressure,
            solid / volume,
            (solid - lost) / volume,
            if n > 0 {
                2.0 * contacts.len() as f64 / n as f64
            } else {
                0.0
            },
            max_ratio,
            gain.max,
            gain.mean,
            kinetic,
            elastic,
            if elastic > 0.0 {
                kinetic / elastic
            } else {
                f64::NAN
            },
            inertial,
            dt,
            c,
            behind as f64,
            contacts.len() as f64,
        ]
    }

    /// Close the file (kept as written, also when the deck failed); returns its name.
    pub(crate) fn close(self) -> Result<std::path::PathBuf, String> {
        self.file
            .close()
            .map_err(|e| format!("cannot finish the compaction table: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lens_of_equal_spheres_and_caps() {
        // Equal spheres: V = πδ²(3R − δ/2)/6 (docs/model.md §14).
        let (r, delta) = (1.0e-4, 2.0e-5);
        let expected = PI * delta * delta * (3.0 * r - delta / 2.0) / 6.0;
        let v = lens_volume(r, r, 2.0 * r - delta);
        assert!((v / expected - 1.0).abs() < 1e-12, "{v} {expected}");
        assert_eq!(lens_volume(r, r, 2.0 * r), 0.0);
        // A lens is the sum of the two caps cut by the radical plane.
        let (r1, r2, d) = (1.0e-4, 0.6e-4, 1.3e-4);
        let x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
        let caps = cap_volume(r1, r1 - x) + cap_volume(r2, r2 - (d - x));
        assert!((lens_volume(r1, r2, d) / caps - 1.0).abs() < 1e-12);
        assert!((cap_volume(r, 2.0 * r) / (4.0 / 3.0 * PI * r * r * r) - 1.0).abs() < 1e-12);
    }
}
