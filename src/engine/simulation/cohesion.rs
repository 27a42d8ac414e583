//! `cohesion sjkr` of the pair style: after each force evaluation, every touching pair gets
//! the law's cohesion force ([`crate::law::cohesion`]) along its normal. Walls have none (the
//! deck's `fix wall/gran` models carry no cohesion).

use crate::engine::error::EngineError;
use crate::law::cohesion::sjkr_normal_force;

use super::queries::touching_pairs;
use super::Simulation;

impl Simulation {
    /// Turn `cohesion sjkr` on with the energy density of each type pair (J/m³, row-major over
    /// types 1..=n, n×n values, symmetric); `None` turns it off.
    pub fn set_cohesion(&mut self, table: Option<Vec<f64>>) -> Result<(), EngineError> {
        if let Some(t) = &table {
            let n = self.laws.ntypes();
            if t.len() != n * n {
                return Err(EngineError::Config(format!(
                    "cohesion: {} values for {n} atom types (expected {})",
                    t.len(),
                    n * n
                )));
            }
            if let Some(k) = t.iter().find(|k| !(k.is_finite() && **k >= 0.0)) {
                return Err(EngineError::Config(format!(
                    "cohesionEnergyDensity {k}: allowed >= 0 J/m^3"
                )));
            }
        }
        self.cohesion = table;
        self.prepared = false;
        Ok(())
    }

    /// Add the cohesion forces of the touching pairs in the neighbour list.
    pub(super) fn add_cohesion(&mut self) {
        let Some(table) = &self.cohesion else { return };
        let n = self.laws.ntypes();
        let p = &mut self.particles;
        let per = self.domain.periodicity();
        let list = &self.neighbor.pairs;
        for (i, j, _, d, r) in touching_pairs(list, &p.position, &p.radius, per) {
            let (ti, tj) = (p.atom_type[i] as usize, p.atom_type[j] as usize);
            let coh = table[(ti - 1) * n + (tj - 1)];
            if r <= 0.0 || coh == 0.0 {
                continue;
            }
            let f = d * (sjkr_normal_force(coh, p.radius[i], p.radius[j], r) / r);
            p.force[i] += f;
            p.force[j] -= f;
        }
    }
}
