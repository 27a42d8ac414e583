//! Running a [`Simulation`]: the set-up before a run, the steps in LIGGGHTS' order, the
//! neighbour-list rebuilds, and the checks and choices made at set-up (scene, evaluation,
//! stress extras, kernel combination, lanes).

use crate::engine::error::EngineError;
use crate::engine::fixes::{
    move_linear_final, move_linear_initial, move_rotate_initial, wall_reflect, Fix,
};
use crate::engine::stress::StressExtras;
use crate::law::{ContactConstants, Evaluation, PairLaw, PressureMode, VolumeMode};

use super::{has_avx2, select_pass, shares, KernelConfig, LaneChoice, Lanes, Simulation};

impl Simulation {
    /// Validate the scene, choose the kernel, rebuild the neighbour lists and evaluate the
    /// forces at the current state without advancing any history (LIGGGHTS `Verlet::setup`).
    pub fn setup(&mut self) -> Result<(), EngineError> {
        self.validate()?;
        self.evaluation = self.resolve_evaluation()?;
        self.stress.extras = self.resolve_extras()?;
        self.config = self.resolve_config();
        self.pass = select_pass(self.config);
        let n = self.particles.len();
        self.stress.resize(n);
        for m in &mut self.meshes {
            m.velocity = m.surface_velocity;
            m.angular = nalgebra::Vector3::zeros();
        }
        for fix in self.fixes.iter().flatten() {
            match fix {
                Fix::MoveMesh { mesh, velocity } => self.meshes[mesh.0].velocity += velocity,
                Fix::MoveMeshRotate {
                    mesh,
                    origin,
                    omega,
                } => {
                    self.meshes[mesh.0].pivot = *origin;
                    self.meshes[mesh.0].angular += omega;
                }
                _ => {}
            }
        }
        self.rebuild(true);
        (self.pass)(self, false)?;
        self.add_cohesion();
        self.prepared = true;
        self.prepared_len = n;
        Ok(())
    }

    /// One time step (LIGGGHTS order): initial integration of every fix in creation order,
    /// `wall/reflect`, NaN and bounds checks, neighbour check/rebuild, forces (pairs, then
    /// walls, with gravity), final integration. Runs [`Simulation::setup`] first if the scene
    /// changed. The same as [`Simulation::begin_step`] then [`Simulation::finish_step`].
    pub fn step(&mut self) -> Result<(), EngineError> {
        self.begin(true)?;
        self.finish_step()
    }

    /// The first part of a step: set-up if the scene changed, step += 1, initial integration
    /// (particles and meshes moved). The caller may then read the state and move reflecting
    /// faces ([`Simulation::set_reflect_position`]) before [`Simulation::finish_step`].
    pub fn begin_step(&mut self) -> Result<(), EngineError> {
        self.begin(false)
    }

    /// [`Simulation::begin_step`]; with `fused` (from [`Simulation::step`], nothing changes the
    /// particles before `finish_step`) the team's first half of `nve/sphere` also does the
    /// neighbour check when it is the only fix that moves particles.
    fn begin(&mut self, fused: bool) -> Result<(), EngineError> {
        self.moved = None;
        if self.mid_step {
            return Err(EngineError::Config(
                "begin_step: the previous step was not finished (finish_step)".into(),
            ));
        }
        if !self.prepared || self.particles.len() != self.prepared_len {
            self.setup()?;
        }
        self.step += 1;
        let dt = self.dt;
        for m in &mut self.meshes {
            m.velocity = m.surface_velocity;
            m.angular = nalgebra::Vector3::zeros();
        }
        let movers = self
            .fixes
            .iter()
            .flatten()
            .filter(|f| {
                matches!(
                    f,
                    Fix::NveSphere { .. }
                        | Fix::MoveLinear(_)
                        | Fix::MoveRotate(_)
                        | Fix::WallReflect(_)
                )
            })
            .count();
        let check = fused
            && self.team.is_some()
            && movers == 1
            && self.neighbor.built_at.len() == self.particles.len();
        for fix in self.fixes.iter_mut().flatten() {
            match fix {
                Fix::NveSphere { group } => {
                    let check = check.then(|| shares::MoveCheck {
                        built_at: &self.neighbor.built_at,
                        trigger: self.neighbor.trigger_sq(),
                        domain: &self.domain,
                    });
                    self.moved = shares::nve(
                        self.team.as_ref(),
                        &self.shares,
                        &mut self.particles,
                        *group,
                        dt,
                        true,
                        check,
                    );
                }
                Fix::MoveLinear(m) => {
                    move_linear_initial(&mut self.particles, m, self.step, dt, &self.domain)
                }
                Fix::MoveRotate(m) => {
                    move_rotate_initial(&mut self.particles, m, self.step, dt, &self.domain)
                }
                Fix::MoveMesh { mesh, velocity } => {
                    let state = &mut self.meshes[mesh.0];
                    state.translate(&(*velocity * dt));
                    state.velocity += *velocity;
                }
                Fix::MoveMeshRotate {
                    mesh,
                    origin,
                    omega,
                } => {
                    let state = &mut self.meshes[mesh.0];
                    state.rotate(origin, omega, omega.norm() * dt);
                    state.pivot = *origin;
                    state.angular += *omega;
                }
                Fix::WallReflect(_) => {}
            }
        }
        self.mid_step = true;
        Ok(())
    }

    /// The rest of a step begun with [`Simulation::begin_step`]: post-integration
    /// (`wall/reflect`), checks, neighbour rebuild if needed, forces, final integration.
    pub fn finish_step(&mut self) -> Result<(), EngineError> {
        if !self.mid_step {
            return Err(EngineError::Config("finish_step without begin_step".into()));
        }
        self.mid_step = false;
        let dt = self.dt;
        for fix in self.fixes.iter_mut().flatten() {
            if let Fix::WallReflect(w) = fix {
                wall_reflect(&mut self.particles, w, dt);
            }
        }
        let rebuild = match self.moved.take() {
            Some(moved) if !moved.bad => moved.far || self.meshes_moved(),
            _ => self.needs_rebuild()?,
        };
        if rebuild {
            if self.sort_due() {
                self.sort_particles();
            }
            self.rebuild(true);
        }
        // With a team, the evaluation's last round integrates too when every fix of the final
        // stage is nve/sphere (or has no final stage).
        self.fused_nve.clear();
        if self.team.is_some() {
            let mut fusable = true;
            for fix in self.fixes.iter().flatten() {
                match fix {
                    Fix::NveSphere { group } => self.fused_nve.push(*group),
                    Fix::MoveLinear(_) => fusable = false,
                    _ => {}
                }
            }
            if !fusable {
                self.fused_nve.clear();
            }
        }
        let pass = (self.pass)(self, true);
        self.fused_nve.clear();
        pass?;
        self.add_cohesion();
        let fused = std::mem::take(&mut self.fused_done);
        for fix in self.fixes.iter().flatten() {
            match fix {
                Fix::NveSphere { .. } if fused => {}
                Fix::NveSphere { group } => {
                    shares::nve(
                        self.team.as_ref(),
                        &self.shares,
                        &mut self.particles,
                        *group,
                        dt,
                        false,
                        None,
                    );
                }
                Fix::MoveLinear(m) => move_linear_final(&mut self.particles, m, dt),
                Fix::MoveRotate(_)
                | Fix::MoveMesh { .. }
                | Fix::MoveMeshRotate { .. }
                | Fix::WallReflect(_) => {}
            }
        }
        Ok(())
    }

    /// LIGGGHTS `run n`: [`Simulation::setup`], then `n` steps.
    pub fn run(&mut self, n: u64) -> Result<(), EngineError> {
        self.setup()?;
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    pub(super) fn needs_rebuild(&self) -> Result<bool, EngineError> {
        let p = &self.particles;
        let trigger = self.neighbor.trigger_sq();
        // one scan without branches; the one with the error below only when it found one
        let (lo, hi) = (self.domain.lo, self.domain.hi);
        let open = self.domain.periodic.map(|periodic| !periodic);
        let (mut far, mut bad) = (false, false);
        for (x, b) in p.position.iter().zip(&self.neighbor.built_at) {
            // (a comparison with NaN is false: a NaN coordinate is "not inside")
            let inside = |k: usize| !open[k] | ((x[k] >= lo[k]) & (x[k] <= hi[k]));
            let finite = x.x.is_finite() & x.y.is_finite() & x.z.is_finite();
            bad |= !(finite & inside(0) & inside(1) & inside(2));
            far |= (x - b).norm_squared() > trigger;
        }
        if !bad && p.position.len() == self.neighbor.built_at.len() {
            return Ok(far || self.meshes_moved());
        }
        let mut rebuild = false;
        for (i, x) in p.position.iter().enumerate() {
            if !(x.x.is_finite() && x.y.is_finite() && x.z.is_finite()) {
                return Err(EngineError::NotFinite {
                    id: p.id[i],
                    step: self.step,
                    quantity: "position",
                });
            }
            if let Some(axis) = self.domain.outside(x) {
                return Err(EngineError::LeftBox {
                    id: p.id[i],
                    step: self.step,
                    axis,
                    position: [x.x, x.y, x.z],
                });
            }
            rebuild |= (x - self.neighbor.built_at[i]).norm_squared() > trigger;
        }
        Ok(rebuild || self.meshes_moved())
    }

    /// Whether a mesh moved more than the trigger distance since the last build.
    fn meshes_moved(&self) -> bool {
        let trigger = self.neighbor.trigger_sq();
        self.meshes
            .iter()
            .any(|m| (m.moved.norm() + m.rotated).powi(2) > trigger)
    }

    pub(super) fn rebuild(&mut self, keep_history: bool) {
        let p = &mut self.particles;
        for (x, image) in p.position.iter_mut().zip(&mut p.image) {
            self.domain.wrap(x, image);
        }
        let skin = self.neighbor.skin;
        let laws = &self.laws;
        let constants = |i: usize, j: usize| match laws.pair(p.atom_type[i], p.atom_type[j]) {
            Some(law) => law.contact_constants(p.radius[i], p.radius[j], p.mass[i], p.mass[j]),
            None => ContactConstants::UNDEFINED,
        };
        self.neighbor.build(
            &self.domain,
            &p.position,
            &p.radius,
            keep_history,
            constants,
        );
        for plane in &mut self.planes {
            plane.build(&p.position, &p.radius, &p.group, skin);
        }
        for mesh in &mut self.meshes {
            mesh.build(
                &self.domain,
                &p.position,
                &p.radius,
                &p.group,
                skin,
                keep_history,
            );
        }
    }

    pub(super) fn validate(&self) -> Result<(), EngineError> {
        let p = &self.particles;
        let mut present = vec![false; self.laws.ntypes() + 1];
        for &t in &p.atom_type {
            if t as usize >= present.len() {
                return Err(EngineError::Config(format!(
                    "atom type {t} is beyond the {} types of the law table",
                    self.laws.ntypes()
                )));
            }
            present[t as usize] = true;
        }
        let types: Vec<u32> = (1..present.len() as u32)
            .filter(|&t| present[t as usize])
            .collect();
        for &a in &types {
            for &b in &types {
                if self.laws.pair(a, b).is_none() {
                    return Err(EngineError::Config(format!(
                        "no particle–particle law for atom types {a} and {b}"
                    )));
                }
            }
        }
        let mut walls: Vec<(u32, u32, String)> = Vec::new();
        for (k, w) in self.planes.iter().enumerate() {
            walls.push((w.wall.wall_type, w.wall.group, format!("plane wall {k}")));
        }
        for (k, m) in self.meshes.iter().enumerate() {
            walls.push((m.wall_type, m.group, format!("mesh {k}")));
        }
        for (w, group, name) in &walls {
            let mut seen = vec![false; present.len()];
            for i in 0..p.len() {
                if p.group[i] & group != 0 {
                    seen[p.atom_type[i] as usize] = true;
                }
            }
            for t in (1..seen.len() as u32).filter(|&t| seen[t as usize]) {
                if self.laws.wall(t, *w).is_none() {
                    return Err(EngineError::Config(format!(
                        "{name}: no particle–wall law for particle type {t} against wall type {w}"
                    )));
                }
            }
        }
        self.resolve_extras()?;
        let cutoff = 2.0 * p.max_radius() + self.neighbor.skin;
        let l = self.domain.length();
        for k in 0..3 {
            if self.domain.periodic[k] && !p.is_empty() && l[k] <= 2.0 * cutoff {
                return Err(EngineError::Config(format!(
                    "the periodic box length {:e} m in dimension {k} must exceed twice the \
                     neighbour cutoff 2·R_max + skin = {cutoff:e} m (minimum image)",
                    l[k]
                )));
            }
        }
        Ok(())
    }

    /// The one evaluation mode of the laws with a multi-contact term (they must agree: the
    /// sweeps solve for all particles at once); lagged when no law has one.
    pub(super) fn resolve_evaluation(&self) -> Result<Evaluation, EngineError> {
        let active = |l: &&PairLaw| l.multicontact_active();
        let mut laws = self
            .laws
            .pair_laws()
            .chain(self.laws.wall_laws())
            .filter(active);
        let Some(first) = laws.next() else {
            return Ok(Evaluation::DEFAULT);
        };
        let e = first.evaluation;
        if let Some(other) = laws.find(|l| l.evaluation != e) {
            return Err(EngineError::Config(format!(
                "the contact laws disagree on the multi-contact evaluation ({} against {}): \
                 give every model chain the same mc_eval and sweep settings",
                e.describe(),
                other.evaluation.describe()
            )));
        }
        Ok(e)
    }

    /// The per-particle sums the law variants need: the stress volume of the pair laws (one for
    /// all; a wall law may only repeat it or keep the default) and the stress tensor when some
    /// law uses the lateral pressure.
    pub(super) fn resolve_extras(&self) -> Result<StressExtras, EngineError> {
        let mut volume: Option<VolumeMode> = None;
        for l in self.laws.pair_laws() {
            let v = l.options.mc_volume;
            match volume {
                Some(w) if w != v => {
                    return Err(EngineError::Config(format!(
                        "the particle–particle laws disagree on mc_volume ({} and {}): the \
                         stress volume is one per particle, give every pair the same",
                        w.name(),
                        v.name()
                    )))
                }
                _ => volume = Some(v),
            }
        }
        let volume = volume.unwrap_or(VolumeMode::Sphere);
        if let Some(l) = self
            .laws
            .wall_laws()
            .find(|l| l.options.mc_volume != VolumeMode::Sphere && l.options.mc_volume != volume)
        {
            return Err(EngineError::Config(format!(
                "a wall law has mc_volume {} but the particle–particle laws {}: the stress volume \
                 is the pair style's; give the wall the same or leave it out",
                l.options.mc_volume.name(),
                volume.name()
            )));
        }
        let tensor = self
            .laws
            .pair_laws()
            .chain(self.laws.wall_laws())
            .any(|l| l.options.pressure == PressureMode::Lateral);
        Ok(StressExtras { volume, tensor })
    }

    pub(super) fn resolve_config(&self) -> KernelConfig {
        let laws = || self.laws.pair_laws().chain(self.laws.wall_laws());
        KernelConfig {
            multicontact: self.track_stress || laws().any(PairLaw::multicontact_active),
            history: laws().any(PairLaw::needs_history),
            torques: laws().any(PairLaw::makes_torque),
            gravity: self.gravity.is_some(),
            lanes: self.resolve_lanes(),
        }
    }

    pub(super) fn resolve_lanes(&self) -> Lanes {
        // The lanes serve particle laws with the default options (hysteretic or hertz), which
        // keep history.
        let served = !self.stress.extras.any()
            && self.laws.pair_laws().all(PairLaw::supports_lanes)
            && self.laws.pair_laws().any(PairLaw::needs_history);
        match self.lane_choice {
            _ if !served => Lanes::Off,
            LaneChoice::Off => Lanes::Off,
            LaneChoice::Portable => Lanes::Portable,
            LaneChoice::Auto | LaneChoice::Avx2 if has_avx2() => Lanes::Avx2,
            LaneChoice::Auto | LaneChoice::Avx2 => Lanes::Portable,
        }
    }
}
