//! Time integration and prescribed motion, in the exact arithmetic of LIGGGHTS' `fix nve/sphere`,
//! `fix move linear`, `fix move rotate` and `fix move/mesh linear` (SI units, so LAMMPS'
//! ftm2v = 1), and LAMMPS' `fix wall/reflect`.

use std::collections::VecDeque;

use nalgebra::Vector3;

use super::domain::Domain;
use super::particles::Particles;
use super::walls::MeshHandle;

/// Moment of inertia prefactor of a solid sphere, I = 0.4·m·R² (LIGGGHTS `INERTIA`).
pub const SPHERE_INERTIA: f64 = 0.4;

/// Handle of a fix in a [`super::Simulation`] (for [`super::Simulation::remove_fix`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FixHandle(pub usize);

/// `fix move linear`: the given velocity components are prescribed, x = x₀ + V·(t − t₀);
/// `None` components (LIGGGHTS `NULL`) are integrated like `nve` (translation only).
#[derive(Clone, Debug, PartialEq)]
pub struct MoveLinear {
    /// Group bitmask of the moved particles.
    pub group: u32,
    /// Prescribed velocity per component, m/s.
    pub velocity: [Option<f64>; 3],
    /// The step at which the fix was created (t₀ = origin_step·dt).
    pub origin_step: u64,
    /// Positions when the fix was created (by particle index; particles added later start
    /// from their position at insertion).
    pub original: Vec<Vector3<f64>>,
}

/// `fix move rotate`: rigid rotation of a group about the axis through `point` along `axis`
/// (right-hand rule) at the angular velocity `omega`, from the positions at the fix's creation.
/// Position, velocity and angular velocity are all prescribed; nothing is integrated.
#[derive(Clone, Debug, PartialEq)]
pub struct MoveRotate {
    /// Group bitmask of the moved particles.
    pub group: u32,
    /// A point on the rotation axis, m.
    pub point: Vector3<f64>,
    /// Unit vector along the axis.
    pub axis: Vector3<f64>,
    /// Angular velocity 2π/period, rad/s.
    pub omega: f64,
    /// The step at which the fix was created.
    pub origin_step: u64,
    /// Positions when the fix was created (by particle index; particles added later start
    /// from their position at insertion).
    pub original: Vec<Vector3<f64>>,
}

/// Gravity (LIGGGHTS `fix gravity`): f += m·g for the particles of a group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gravity {
    /// Acceleration g, m/s² (LIGGGHTS: magnitude × unit direction).
    pub acceleration: Vector3<f64>,
    /// Group bitmask.
    pub group: u32,
}

/// One face of `fix wall/reflect`: a plane normal to `axis` at `position` (m). A low face
/// (`hi` false) keeps particle centres at coordinates ≥ position, a high face at ≤ position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReflectFace {
    /// 0, 1, 2 for x, y, z.
    pub axis: usize,
    /// Whether this is a high face (xhi, yhi, zhi).
    pub hi: bool,
    /// Position of the face, m; [`super::Simulation::set_reflect_position`] moves it.
    pub position: f64,
}

/// `fix wall/reflect` (LAMMPS semantics, applied after the position update of every step):
/// a centre that moved a distance d beyond a face is put back inside by d and that velocity
/// component changes sign. Only the centre is tested (the radius plays no part). With
/// `inelastic` (mcdem's keyword `inelastic yes`, also in the launcher's fix) the centre is put
/// back the same way but an outward velocity component is removed, not reversed.
#[derive(Clone, Debug, PartialEq)]
pub struct WallReflect {
    /// Group bitmask of the reflected particles.
    pub group: u32,
    /// The faces, applied in this order.
    pub faces: Vec<ReflectFace>,
    /// Reflections so far, per face.
    pub count: Vec<u64>,
    /// Momentum given to the particles by the reflections so far, per face: Σ 2·m·|v| along the
    /// face normal, N·s (the time average of the force the face carries is this over the time).
    pub impulse: Vec<f64>,
    /// Steps over which [`WallReflect::mean_force`] averages (≥ 1; deck keyword `average`).
    pub window: usize,
    /// Inelastic faces (deck keyword `inelastic yes`): the centre is mirrored back inside, its
    /// outward velocity component removed (impulse m·|v|), not reversed (2·m·|v|).
    pub inelastic: bool,
    /// Per face, the force of each of the last `window` steps on the face along +axis, oldest
    /// first, N: the step's reflection impulse over its time step, positive at a high face
    /// (the particles push it outward), negative at a low face.
    pub recent: Vec<VecDeque<f64>>,
}

impl WallReflect {
    /// A fix on `group` with `faces`, no reflection yet, averaging over one step.
    pub fn new(group: u32, faces: Vec<ReflectFace>) -> WallReflect {
        let n = faces.len();
        WallReflect {
            group,
            faces,
            count: vec![0; n],
            impulse: vec![0.0; n],
            window: 1,
            inelastic: false,
            recent: vec![VecDeque::new(); n],
        }
    }

    /// The load face `k` carried: the mean over the last `window` steps (fewer before that
    /// many have run; 0 before any) of the force on the face along +axis, N — docs/compaction.md
    /// "Plate stress". Summed oldest first, as the launcher's fix does.
    pub fn mean_force(&self, k: usize) -> f64 {
        let r = &self.recent[k];
        if r.is_empty() {
            return 0.0;
        }
        r.iter().sum::<f64>() / r.len() as f64
    }

    /// Set the averaging window (steps, ≥ 1); forces of older steps are dropped.
    pub fn set_window(&mut self, steps: usize) {
        self.window = steps.max(1);
        for r in &mut self.recent {
            while r.len() > self.window {
                r.pop_front();
            }
        }
    }
}

/// A fix of the integration stages, applied in the order of creation.
#[derive(Clone, Debug, PartialEq)]
pub enum Fix {
    /// `fix nve/sphere`.
    NveSphere {
        /// Group bitmask of the integrated particles.
        group: u32,
    },
    /// `fix move linear`.
    MoveLinear(MoveLinear),
    /// `fix move rotate`.
    MoveRotate(MoveRotate),
    /// `fix move/mesh linear`: the mesh is translated by v·dt every step.
    MoveMesh {
        /// The moved mesh.
        mesh: MeshHandle,
        /// Its velocity, m/s.
        velocity: Vector3<f64>,
    },
    /// `fix move/mesh rotate`: the mesh turns about the axis through `origin` at the angular
    /// velocity `omega` (rad/s, right-hand rule), its nodes rotated by |ω|·dt every step.
    MoveMeshRotate {
        /// The moved mesh.
        mesh: MeshHandle,
        /// A point of the axis, m.
        origin: Vector3<f64>,
        /// ω = 2π/period along the unit axis, rad/s.
        omega: Vector3<f64>,
    },
    /// `fix wall/reflect` (post-integrate stage).
    WallReflect(WallReflect),
}

/// The first `len` elements off the front of `rest` (all that is left if it is shorter).
pub(crate) fn front<'a, X>(rest: &mut &'a mut [X], len: usize) -> &'a mut [X] {
    // (the length before `take` empties `rest`)
    let len = len.min(rest.len());
    let (head, tail) = std::mem::take(rest).split_at_mut(len);
    *rest = tail;
    head
}

/// The arrays `nve/sphere` reads and writes, for one share of the particles (all of them, or
/// one range): index 0 is the share's first particle. The force and torque are mutable so
/// that the team's fused end of a force evaluation can add the threads' buffers to a share
/// before it integrates it; the integration only reads them.
pub(crate) struct NveShare<'a> {
    group: &'a [u32],
    pub(crate) radius: &'a [f64],
    mass: &'a [f64],
    pub(crate) force: &'a mut [Vector3<f64>],
    pub(crate) torque: &'a mut [Vector3<f64>],
    position: &'a mut [Vector3<f64>],
    velocity: &'a mut [Vector3<f64>],
    omega: &'a mut [Vector3<f64>],
}

impl<'a> NveShare<'a> {
    /// All particles as one share.
    pub(crate) fn all(p: &'a mut Particles) -> NveShare<'a> {
        NveShare {
            group: &p.group,
            radius: &p.radius,
            mass: &p.mass,
            force: &mut p.force,
            torque: &mut p.torque,
            position: &mut p.position,
            velocity: &mut p.velocity,
            omega: &mut p.omega,
        }
    }

    /// The share's first `len` particles, leaving the rest in `self`; panics if the share has
    /// fewer (as slicing past the end does).
    pub(crate) fn take_front(&mut self, len: usize) -> NveShare<'a> {
        fn cut_shared<'a, X>(rest: &mut &'a [X], len: usize) -> &'a [X] {
            let (head, tail) = rest.split_at(len);
            *rest = tail;
            head
        }
        NveShare {
            group: cut_shared(&mut self.group, len),
            radius: cut_shared(&mut self.radius, len),
            mass: cut_shared(&mut self.mass, len),
            force: front(&mut self.force, len),
            torque: front(&mut self.torque, len),
            position: front(&mut self.position, len),
            velocity: front(&mut self.velocity, len),
            omega: front(&mut self.omega, len),
        }
    }

    /// The shares `bounds[k]..bounds[k + 1]` (`bounds` ascending from 0 to the particle count).
    pub(crate) fn split(p: &'a mut Particles, bounds: &[usize]) -> Vec<NveShare<'a>> {
        let mut rest = NveShare::all(p);
        bounds
            .windows(2)
            .map(|w| rest.take_front(w[1] - w[0]))
            .collect()
    }

    /// The share's positions (after [`NveShare::initial`]: those of this step).
    pub(crate) fn position(&self) -> &[Vector3<f64>] {
        self.position
    }

    /// Half kick of particle `i`'s velocity: v += ½dt·f/m (`dtf` = ½dt).
    #[inline(always)]
    fn kick_velocity(&mut self, i: usize, dtf: f64) {
        let dtfm = dtf / self.mass[i];
        let v = &mut self.velocity[i];
        let f = &self.force[i];
        v.x += dtfm * f.x;
        v.y += dtfm * f.y;
        v.z += dtfm * f.z;
    }

    /// Half kick of particle `i`'s angular velocity: ω += ½dt·τ/(0.4·m·R²)
    /// (`dtfrotate` = ½dt/0.4).
    #[inline(always)]
    fn kick_omega(&mut self, i: usize, dtfrotate: f64) {
        let r = self.radius[i];
        let dtirotate = dtfrotate / (r * r * self.mass[i]);
        let w = &mut self.omega[i];
        let t = &self.torque[i];
        w.x += dtirotate * t.x;
        w.y += dtirotate * t.y;
        w.z += dtirotate * t.z;
    }

    /// First half of `nve/sphere` on the share: v += ½dt·f/m, x += dt·v, ω += ½dt·τ/(0.4·m·R²).
    pub(crate) fn initial(&mut self, group: u32, dt: f64) {
        self.half_step::<true>(group, dt);
    }

    /// Second half of `nve/sphere` on the share: v += ½dt·f/m, ω += ½dt·τ/(0.4·m·R²).
    pub(crate) fn finish(&mut self, group: u32, dt: f64) {
        self.half_step::<false>(group, dt);
    }

    /// The half steps of `nve/sphere` on the share's particles in `group`: the velocity kick,
    /// with `DRIFT` (the first half) the drift x += dt·v of the kicked velocity, then the
    /// angular velocity kick.
    #[inline(always)]
    fn half_step<const DRIFT: bool>(&mut self, group: u32, dt: f64) {
        let dtf = 0.5 * dt;
        let dtfrotate = dtf / SPHERE_INERTIA;
        for i in 0..self.position.len() {
            if self.group[i] & group != 0 {
                self.kick_velocity(i, dtf);
                if DRIFT {
                    let v = self.velocity[i];
                    let x = &mut self.position[i];
                    x.x += dt * v.x;
                    x.y += dt * v.y;
                    x.z += dt * v.z;
                }
                self.kick_omega(i, dtfrotate);
            }
        }
    }
}

/// Keep the positions of the particles inserted since the fix was defined (or last called) as
/// their original positions, x₀ of `fix move`.
fn record_original(original: &mut Vec<Vector3<f64>>, p: &Particles) {
    let k = original.len();
    if k < p.len() {
        original.extend_from_slice(&p.position[k..]);
    }
}

/// `fix move linear` initial_integrate at step `step`.
pub(crate) fn move_linear_initial(
    p: &mut Particles,
    m: &mut MoveLinear,
    step: u64,
    dt: f64,
    domain: &Domain,
) {
    record_original(&mut m.original, p);
    let elapsed = (step - m.origin_step) as f64 * dt;
    let dtf = 0.5 * dt;
    for i in 0..p.len() {
        if p.group[i] & m.group == 0 {
            continue;
        }
        let old = p.position[i];
        let dtfm = dtf / p.mass[i];
        for k in 0..3 {
            match m.velocity[k] {
                Some(vk) => {
                    p.velocity[i][k] = vk;
                    p.position[i][k] = m.original[i][k] + vk * elapsed;
                }
                None => {
                    p.velocity[i][k] += dtfm * p.force[i][k];
                    p.position[i][k] += dt * p.velocity[i][k];
                }
            }
        }
        domain.remap_near(&mut p.position[i], &old);
    }
}

/// `fix move rotate` initial_integrate at step `step` (LAMMPS FixMove, style rotate):
/// with d = x₀ − P split into c = (d·r̂)r̂ along the axis and a = d − c across it, and b = r̂ × a,
/// x = P + c + a·cos(ωt) + b·sin(ωt), v = ω r̂ × (a·cos(ωt) + b·sin(ωt)), ω_particle = ω r̂.
pub(crate) fn move_rotate_initial(
    p: &mut Particles,
    m: &mut MoveRotate,
    step: u64,
    dt: f64,
    domain: &Domain,
) {
    record_original(&mut m.original, p);
    let angle = m.omega * ((step - m.origin_step) as f64 * dt);
    let (sine, cosine) = (angle.sin(), angle.cos());
    let r = m.axis;
    for i in 0..p.len() {
        if p.group[i] & m.group == 0 {
            continue;
        }
        let old = p.position[i];
        let d = m.original[i] - m.point;
        let along = d.x * r.x + d.y * r.y + d.z * r.z;
        let c = Vector3::new(along * r.x, along * r.y, along * r.z);
        let a = d - c;
        let b = Vector3::new(
            r.y * a.z - r.z * a.y,
            r.z * a.x - r.x * a.z,
            r.x * a.y - r.y * a.x,
        );
        let disp = Vector3::new(
            a.x * cosine + b.x * sine,
            a.y * cosine + b.y * sine,
            a.z * cosine + b.z * sine,
        );
        p.position[i] = Vector3::new(
            m.point.x + c.x + disp.x,
            m.point.y + c.y + disp.y,
            m.point.z + c.z + disp.z,
        );
        p.velocity[i] = Vector3::new(
            m.omega * (r.y * disp.z - r.z * disp.y),
            m.omega * (r.z * disp.x - r.x * disp.z),
            m.omega * (r.x * disp.y - r.y * disp.x),
        );
        p.omega[i] = Vector3::new(m.omega * r.x, m.omega * r.y, m.omega * r.z);
        domain.remap_near(&mut p.position[i], &old);
    }
}

/// `fix move linear` final_integrate: the free (`None`) components get the second half-kick.
pub(crate) fn move_linear_final(p: &mut Particles, m: &MoveLinear, dt: f64) {
    if m.velocity.iter().all(|v| v.is_some()) {
        return;
    }
    let dtf = 0.5 * dt;
    for i in 0..p.len() {
        if p.group[i] & m.group == 0 {
            continue;
        }
        let dtfm = dtf / p.mass[i];
        for k in 0..3 {
            if m.velocity[k].is_none() {
                p.velocity[i][k] += dtfm * p.force[i][k];
            }
        }
    }
}

/// `fix wall/reflect` post_integrate: every centre of the group beyond a face is mirrored back
/// inside it (x → c + (c − x) for a low face, c − (x − c) for a high face: LAMMPS' arithmetic)
/// and its velocity component along the face normal flips; with `inelastic` an outward
/// velocity component is set to 0 instead. (A centre put exactly on the face would have no
/// contact normal with a mesh in the plane in LIGGGHTS: its distance is 0.)
/// The step's impulse on each face over `dt` joins the face's recent forces.
pub(crate) fn wall_reflect(p: &mut Particles, w: &mut WallReflect, dt: f64) {
    for (k, face) in w.faces.iter().enumerate() {
        let (d, c) = (face.axis, face.position);
        let mut step_impulse = 0.0;
        for i in 0..p.len() {
            if p.group[i] & w.group == 0 {
                continue;
            }
            let x = p.position[i][d];
            let outside = if face.hi { x > c } else { x < c };
            if outside && w.inelastic {
                p.position[i][d] = if face.hi { c - (x - c) } else { c + (c - x) };
                let v = p.velocity[i][d];
                let moving_out = if face.hi { v > 0.0 } else { v < 0.0 };
                if moving_out {
                    p.velocity[i][d] = 0.0;
                    step_impulse += p.mass[i] * v.abs();
                }
                w.count[k] += 1;
            } else if outside {
                p.position[i][d] = if face.hi { c - (x - c) } else { c + (c - x) };
                let v = p.velocity[i][d];
                p.velocity[i][d] = -v;
                w.count[k] += 1;
                step_impulse += 2.0 * p.mass[i] * v.abs();
            }
        }
        w.impulse[k] += step_impulse;
        let force = if face.hi { step_impulse } else { -step_impulse } / dt;
        let r = &mut w.recent[k];
        r.push_back(force);
        while r.len() > w.window {
            r.pop_front();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::particles::{ParticleSpec, GROUP_ALL};

    /// `nve/sphere` on shares (as the team's threads run it) gives the same bits as on all
    /// particles at once.
    #[test]
    fn nve_on_shares_equals_nve_on_all() {
        let mut p = Particles::of((0..10u64).map(|k| {
            let x = k as f64;
            ParticleSpec::new(
                k + 1,
                1,
                0.1 + 0.01 * x,
                1.0 + x,
                Vector3::new(x, 0.5 * x, 1.0),
            )
        }));
        for k in 0..10 {
            let x = k as f64;
            p.velocity[k] = Vector3::new(0.3 * x, -0.1, 0.7);
            p.force[k] = Vector3::new(1.0 / (1.0 + x), x, -2.0);
            p.torque[k] = Vector3::new(0.1, 0.2 * x, 0.3);
        }
        let mut q = p.clone();
        for first in [true, false] {
            for (particles, bounds) in [(&mut p, vec![0, 10]), (&mut q, vec![0, 3, 3, 10])] {
                for mut share in NveShare::split(particles, &bounds) {
                    if first {
                        share.initial(GROUP_ALL, 1e-3);
                    } else {
                        share.finish(GROUP_ALL, 1e-3);
                    }
                }
            }
        }
        assert_eq!(p.position, q.position);
        assert_eq!(p.velocity, q.velocity);
        assert_eq!(p.omega, q.omega);
        assert_ne!(p.omega[3], Vector3::zeros());
    }

    /// A quarter turn about the z axis through (1, 1, 0): x, v and ω of the rigid rotation;
    /// a particle on the axis only spins.
    #[test]
    fn move_rotate_is_a_rigid_rotation() {
        let domain = Domain::closed_cube(5.0);
        let mut p = Particles::of([
            ParticleSpec::new(1, 1, 0.1, 1.0, Vector3::new(2.0, 1.0, 0.5)),
            ParticleSpec::new(2, 1, 0.1, 1.0, Vector3::new(1.0, 1.0, 3.0)),
        ]);
        let omega = std::f64::consts::FRAC_PI_2; // period 4 s
        let mut m = MoveRotate {
            group: GROUP_ALL,
            point: Vector3::new(1.0, 1.0, 0.0),
            axis: Vector3::new(0.0, 0.0, 1.0),
            omega,
            origin_step: 10,
            original: p.position.clone(),
        };
        move_rotate_initial(&mut p, &mut m, 11, 1.0, &domain);
        let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() < 1e-12;
        assert!(
            close(p.position[0], Vector3::new(1.0, 2.0, 0.5)),
            "{}",
            p.position[0]
        );
        assert!(
            close(p.velocity[0], Vector3::new(-omega, 0.0, 0.0)),
            "{}",
            p.velocity[0]
        );
        assert!(close(p.omega[0], Vector3::new(0.0, 0.0, omega)));
        assert!(close(p.position[1], Vector3::new(1.0, 1.0, 3.0)));
        assert!(close(p.velocity[1], Vector3::zeros()));
        assert!(close(p.omega[1], Vector3::new(0.0, 0.0, omega)));
    }
}
