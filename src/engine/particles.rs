//! Particle state as structure-of-arrays (one `Vec` per quantity, like LAMMPS' `atom->x`,
//! `atom->v`, …). Index order is the order of insertion and never changes.

use std::collections::HashMap;

use nalgebra::Vector3;

use super::error::EngineError;

/// Group bit that every particle carries (LAMMPS group `all`).
pub const GROUP_ALL: u32 = 1;

/// Mass of a solid sphere, ρ·4/3·π·R³ (kg), computed as LIGGGHTS' `set density` does.
pub fn sphere_mass(radius: f64, density: f64) -> f64 {
    4.0 * std::f64::consts::PI / 3.0 * radius * radius * radius * density
}

/// One particle to insert.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleSpec {
    /// Unique id (LIGGGHTS tag), ≥ 1 by convention.
    pub id: u64,
    /// Atom type (material), 1-based as in LIGGGHTS.
    pub atom_type: u32,
    /// Group bitmask; [`GROUP_ALL`] is added on insertion.
    pub group: u32,
    /// Radius R, m.
    pub radius: f64,
    /// Mass m, kg.
    pub mass: f64,
    /// Centre, m.
    pub position: Vector3<f64>,
    /// Velocity, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity ω, rad/s.
    pub omega: Vector3<f64>,
}

impl ParticleSpec {
    /// A particle at rest in group `all`.
    pub fn new(
        id: u64,
        atom_type: u32,
        radius: f64,
        mass: f64,
        position: Vector3<f64>,
    ) -> ParticleSpec {
        ParticleSpec {
            id,
            atom_type,
            group: GROUP_ALL,
            radius,
            mass,
            position,
            velocity: Vector3::zeros(),
            omega: Vector3::zeros(),
        }
    }
}

/// All particles, one array per quantity. Forces and torques hold the result of the last
/// force evaluation.
#[derive(Clone, Debug, Default)]
pub struct Particles {
    /// Ids (tags).
    pub id: Vec<u64>,
    /// Atom types, 1-based.
    pub atom_type: Vec<u32>,
    /// Group bitmasks.
    pub group: Vec<u32>,
    /// Radii, m.
    pub radius: Vec<f64>,
    /// Masses, kg.
    pub mass: Vec<f64>,
    /// Centres, m (wrapped into the box at neighbour rebuilds, as LAMMPS does).
    pub position: Vec<Vector3<f64>>,
    /// Velocities, m/s.
    pub velocity: Vec<Vector3<f64>>,
    /// Angular velocities, rad/s.
    pub omega: Vec<Vector3<f64>>,
    /// Forces of the last evaluation, N.
    pub force: Vec<Vector3<f64>>,
    /// Torques of the last evaluation, N·m.
    pub torque: Vec<Vector3<f64>>,
    /// Image flags (LAMMPS `ix iy iz`): the periods a particle crossed in each periodic
    /// dimension since it was created, counted when positions are wrapped.
    pub image: Vec<[i32; 3]>,
    index: HashMap<u64, usize>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.id.len()
    }

    /// No particles.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// Append a particle and return its index. Ids must be unique; radius and mass positive.
    pub fn push(&mut self, p: &ParticleSpec) -> Result<usize, EngineError> {
        if self.index.contains_key(&p.id) {
            return Err(EngineError::Config(format!(
                "particle id {} is used twice",
                p.id
            )));
        }
        if !(p.radius > 0.0 && p.radius.is_finite() && p.mass > 0.0 && p.mass.is_finite()) {
            return Err(EngineError::Config(format!(
                "particle {}: radius ({:e} m) and mass ({:e} kg) must be positive and finite",
                p.id, p.radius, p.mass
            )));
        }
        if p.atom_type == 0 {
            return Err(EngineError::Config(format!(
                "particle {}: atom types start at 1",
                p.id
            )));
        }
        let k = self.id.len();
        self.index.insert(p.id, k);
        self.id.push(p.id);
        self.atom_type.push(p.atom_type);
        self.group.push(p.group | GROUP_ALL);
        self.radius.push(p.radius);
        self.mass.push(p.mass);
        self.position.push(p.position);
        self.velocity.push(p.velocity);
        self.omega.push(p.omega);
        self.force.push(Vector3::zeros());
        self.torque.push(Vector3::zeros());
        self.image.push([0; 3]);
        Ok(k)
    }

    /// Put the particles in a new order: the particle at index `order[k]` moves to index k
    /// (`order` a permutation of 0..len).
    pub(crate) fn permute(&mut self, order: &[usize]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            *v = order.iter().map(|&i| v[i]).collect();
        }
        apply(&mut self.id, order);
        apply(&mut self.atom_type, order);
        apply(&mut self.group, order);
        apply(&mut self.radius, order);
        apply(&mut self.mass, order);
        apply(&mut self.position, order);
        apply(&mut self.velocity, order);
        apply(&mut self.omega, order);
        apply(&mut self.force, order);
        apply(&mut self.torque, order);
        apply(&mut self.image, order);
        for (k, &id) in self.id.iter().enumerate() {
            self.index.insert(id, k);
        }
    }

    /// Index of the particle with id `id`.
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.index.get(&id).copied()
    }

    /// Translational plus rotational kinetic energy Σ ½mv² + ½·0.4·mR²ω², J.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                let m = self.mass[i];
                let r = self.radius[i];
                0.5 * m * self.velocity[i].norm_squared()
                    + 0.5 * 0.4 * m * r * r * self.omega[i].norm_squared()
            })
            .sum()
    }

    /// Total linear momentum Σ m v, kg·m/s.
    pub fn momentum(&self) -> Vector3<f64> {
        (0..self.len()).fold(Vector3::zeros(), |acc, i| {
            acc + self.velocity[i] * self.mass[i]
        })
    }

    /// Largest radius, m (0 if empty).
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().copied().fold(0.0, f64::max)
    }

    /// The particles `specs` in this order, for tests (each must be valid for [`Particles::push`]).
    #[cfg(test)]
    pub(crate) fn of(specs: impl IntoIterator<Item = ParticleSpec>) -> Particles {
        let mut p = Particles::default();
        for s in specs {
            p.push(&s).unwrap();
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every per-particle array follows a permutation, the image flags included (they were added
    /// after the re-sort and missed it once).
    #[test]
    fn permute_moves_every_per_particle_array() {
        let mut p = Particles::of((0..3u64).map(|k| {
            let r = 1e-3 * (k + 1) as f64;
            ParticleSpec::new(k + 1, 1, r, 1.0, Vector3::zeros())
        }));
        for k in 0..3 {
            p.image[k] = [k as i32, -(k as i32), 2 * k as i32];
        }
        p.permute(&[2, 0, 1]);
        assert_eq!(p.id, vec![3, 1, 2]);
        assert_eq!(p.radius, vec![3e-3, 1e-3, 2e-3]);
        assert_eq!(p.image, vec![[2, -2, 4], [0, 0, 0], [1, -1, 2]]);
        assert_eq!(p.index_of(3), Some(0));
    }

    /// A tiny radius is written as a number one can read (before: 300 decimals).
    #[test]
    fn a_bad_radius_is_written_short() {
        let mut p = Particles::of(std::iter::empty());
        let e = p
            .push(&ParticleSpec::new(7, 1, 5e-301, 0.0, Vector3::zeros()))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("particle 7: radius (5e-301 m) and mass (0e0 kg)"),
            "{e}"
        );
    }
}
