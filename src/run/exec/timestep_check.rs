//! `fix check/timestep/gran`: every N steps the time step as fractions of the smallest Rayleigh
//! time and of LIGGGHTS' Hertz collision-time estimate, and the fastest displacement per step
//! over the skin, with LIGGGHTS' warnings. The times are the law's
//! ([`crate::law::timestep::rayleigh_timestep`], [`crate::law::PairLaw::liggghts_hertz_time`]); the
//! choice of particle, mass, radius and speed is LIGGGHTS': the Rayleigh time of each
//! particle, the Hertz time of each particle against its own type with its full mass, half its
//! radius and an impact speed of max(2·v_max, v_max + the fastest mesh speed).

use crate::deck::command::*;
use crate::deck::DeckError;
use crate::law::timestep::rayleigh_timestep;

use super::state::*;
use super::{err, Executor};

impl Executor<'_> {
    /// Evaluate `fix check/timestep/gran` number `k` now (its step has come).
    pub(super) fn check_timestep(&mut self, s: &Statement, k: usize) -> Result<(), DeckError> {
        let FixKind::CheckTimestep { spec, mask, .. } = &self.st.fixes[k].kind else {
            return Ok(());
        };
        let FixStyle::CheckTimestep {
            rayleigh_limit,
            hertz_limit,
            warn,
            ..
        } = *spec
        else {
            return Ok(());
        };
        let mask = *mask;
        let Some(sim) = self.st.sim.as_ref() else {
            return Ok(());
        };
        let p = &sim.particles;
        let laws = sim.laws();
        let mut rayleigh = f64::INFINITY;
        let (mut vmax, mut rmin) = (0.0f64, f64::INFINITY);
        for i in (0..p.len()).filter(|&i| p.group[i] & mask != 0) {
            let m = laws
                .material(p.atom_type[i])
                .ok_or_else(|| err(s, format!("no material for atom type {}", p.atom_type[i])))?;
            rayleigh = rayleigh.min(rayleigh_timestep(p.radius[i], self.st.density[i], m));
            vmax = vmax.max(p.velocity[i].norm());
            rmin = rmin.min(p.radius[i]);
        }
        // The fastest moving mesh of the mesh walls.
        let mut vmesh = 0.0f64;
        for f in &self.st.fixes {
            if let FixKind::MeshWall { meshes, .. } = &f.kind {
                for name in meshes {
                    if let Some(h) = self.st.mesh(name).and_then(|m| m.handle) {
                        vmesh = vmesh.max(sim.mesh_velocity(h).norm());
                    }
                }
            }
        }
        let speed = (2.0 * vmax).max(vmax + vmesh);
        let mut hertz = f64::INFINITY;
        for i in (0..p.len()).filter(|&i| p.group[i] & mask != 0) {
            let t = p.atom_type[i];
            if let Some(law) = laws.pair(t, t) {
                hertz = hertz.min(law.liggghts_hertz_time(p.radius[i], self.st.density[i], speed));
            }
        }
        let dt = self.st.dt_setting();
        let skin = self.st.skin;
        let values = [dt / rayleigh, dt / hertz, speed * dt / skin];
        if let FixKind::CheckTimestep { values: v, .. } = &mut self.st.fixes[k].kind {
            *v = values;
        }
        if warn {
            if values[2] >= 0.5 {
                self.say(&format!("WARNING: time step too large or skin too small - particles may travel a distance of {:.6} per time-step, but half skin is {:.6}", speed * dt, 0.5 * skin));
            }
            if speed * dt > rmin {
                self.say("WARNING: time step way too large - particles move further than the minimum radius in one step");
            }
            if values[0] > rayleigh_limit {
                self.say(&format!(
                    "WARNING: time-step is {:.6} % of rayleigh time",
                    values[0] * 100.0
                ));
            }
            if values[1] > hertz_limit {
                self.say(&format!(
                    "WARNING: time-step is {:.6} % of hertz time",
                    values[1] * 100.0
                ));
            }
        }
        Ok(())
    }
}
