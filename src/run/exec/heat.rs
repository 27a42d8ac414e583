//! `fix heat/gran`: heat conduction through the particle contacts, as LIGGGHTS 3.8's
//! `heat/gran/conduction` computes it (docs/deck-examples.md).
//!
//! Each touching pair (i, j) at distance r exchanges the heat flow
//! Q = (T_j − T_i)·h_c with h_c = 4·k_i·k_j/(k_i + k_j)·√A, A the area of the two spheres'
//! intersection circle, A = −π/4·(r−R_i−R_j)(r+R_i−R_j)(r−R_i+R_j)(r+R_i+R_j)/r², and k the
//! `thermalConductivity` of each atom type (h_c = 0 when either is below 1e-6, as LIGGGHTS'
//! SMALL). Walls are adiabatic (LIGGGHTS conducts to a wall only when the wall has a
//! temperature, which mcdem does not support). The temperature follows LIGGGHTS' scalar
//! transport equation: at the start of each step T += Δt·(Q_in + heatSource)/(m·c_p), c_p the
//! `thermalCapacity` of the type, with the flows of the previous step; then the step's
//! contacts give the new flows. The values live by atom ID, so they follow re-sorting and
//! insertion (a new particle starts at `initial_temperature`).

use std::collections::HashMap;

use crate::deck::command::HeatField;
use crate::engine::Simulation;

use super::super::laws::Properties;

/// LIGGGHTS' SMALL in the conduction fix: a conductivity below it conducts nothing.
const SMALL: f64 = 1e-6;

/// What a `heat/gran` fix keeps between steps.
#[derive(Clone, Debug)]
pub(crate) struct HeatState {
    /// The fix's group mask (the particles whose temperature is integrated).
    pub(crate) mask: u32,
    /// `initial_temperature`, K.
    pub(crate) initial: f64,
    /// `thermalConductivity` per atom type (index type − 1), W/(m·K).
    pub(crate) conductivity: Vec<f64>,
    /// `thermalCapacity` per atom type, J/(kg·K).
    pub(crate) capacity: Vec<f64>,
    /// Temperature by atom ID, K (missing: `initial`).
    pub(crate) temp: HashMap<u64, f64>,
    /// Heat flowing in through contacts in the last step, by atom ID, W.
    pub(crate) flux: HashMap<u64, f64>,
    /// Heat source by atom ID, W.
    pub(crate) source: HashMap<u64, f64>,
}

impl HeatState {
    /// The fix's state; the two properties must be defined for every atom type.
    pub(crate) fn new(
        props: &Properties,
        ntypes: usize,
        mask: u32,
        initial: f64,
    ) -> Result<HeatState, String> {
        let mut conductivity = Vec::with_capacity(ntypes);
        let mut capacity = Vec::with_capacity(ntypes);
        for t in 1..=ntypes {
            let k = props.per_type("thermalConductivity", t, ntypes)?;
            let c = props.per_type("thermalCapacity", t, ntypes)?;
            if !(k.is_finite() && k >= 0.0) {
                return Err(format!(
                    "thermalConductivity of atom type {t} = {k}: allowed >= 0 W/(m K)"
                ));
            }
            if !(c.is_finite() && c > 0.0) {
                return Err(format!(
                    "thermalCapacity of atom type {t} = {c}: allowed > 0 J/(kg K)"
                ));
            }
            conductivity.push(k);
            capacity.push(c);
        }
        if !initial.is_finite() {
            return Err(format!("initial_temperature = {initial} is not finite"));
        }
        Ok(HeatState {
            mask,
            initial,
            conductivity,
            capacity,
            temp: HashMap::new(),
            flux: HashMap::new(),
            source: HashMap::new(),
        })
    }

    /// A property of the atom with this ID.
    pub(crate) fn value(&self, field: HeatField, id: u64) -> f64 {
        match field {
            HeatField::Temp => self.temp.get(&id).copied().unwrap_or(self.initial),
            HeatField::HeatFlux => self.flux.get(&id).copied().unwrap_or(0.0),
            HeatField::HeatSource => self.source.get(&id).copied().unwrap_or(0.0),
        }
    }

    /// Set a property of the atom with this ID (`set ... property/atom`).
    pub(crate) fn set(&mut self, field: HeatField, id: u64, v: f64) {
        match field {
            HeatField::Temp => self.temp.insert(id, v),
            HeatField::HeatFlux => self.flux.insert(id, v),
            HeatField::HeatSource => self.source.insert(id, v),
        };
    }

    /// The thermal energy Σ m·c_p·T over all particles, J (LIGGGHTS' `f_ID` of the fix).
    pub(crate) fn energy(&self, ids: &[u64], types: &[u32], masses: &[f64]) -> f64 {
        let mut e = 0.0;
        for k in 0..ids.len() {
            let c = self.type_value(&self.capacity, types[k]);
            e += c * masses[k] * self.value(HeatField::Temp, ids[k]);
        }
        e
    }

    fn type_value(&self, v: &[f64], t: u32) -> f64 {
        v.get((t as usize).wrapping_sub(1)).copied().unwrap_or(0.0)
    }

    /// One step after the engine's step: integrate the temperatures with the last flows and
    /// sources, then the new flows from the step's contacts.
    pub(crate) fn step(&mut self, sim: &Simulation) {
        let dt = sim.timestep();
        let p = &sim.particles;
        for k in 0..p.len() {
            if p.group[k] & self.mask == 0 {
                continue;
            }
            let id = p.id[k];
            let c = self.type_value(&self.capacity, p.atom_type[k]);
            let q = self.value(HeatField::HeatFlux, id) + self.value(HeatField::HeatSource, id);
            if q != 0.0 && c > SMALL && p.mass[k] > 0.0 {
                let t = self.value(HeatField::Temp, id) + q * dt / (p.mass[k] * c);
                self.temp.insert(id, t);
            }
        }
        self.flux.clear();
        let index: HashMap<u64, usize> = p.id.iter().enumerate().map(|(k, &id)| (id, k)).collect();
        for c in sim.pair_contacts() {
            let (Some(&i), Some(&j)) = (index.get(&c.id_i), index.get(&c.id_j)) else {
                continue;
            };
            let (ri, rj) = (p.radius[i], p.radius[j]);
            let r = ri + rj - c.overlap;
            if r <= 0.0 {
                continue;
            }
            let area = -std::f64::consts::PI / 4.0
                * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj))
                / (r * r);
            let ki = self.type_value(&self.conductivity, p.atom_type[i]);
            let kj = self.type_value(&self.conductivity, p.atom_type[j]);
            if ki < SMALL || kj < SMALL || area <= 0.0 {
                continue;
            }
            let hc = 4.0 * ki * kj / (ki + kj) * area.sqrt();
            let q =
                (self.value(HeatField::Temp, c.id_j) - self.value(HeatField::Temp, c.id_i)) * hc;
            *self.flux.entry(c.id_i).or_insert(0.0) += q;
            *self.flux.entry(c.id_j).or_insert(0.0) -= q;
        }
    }
}
