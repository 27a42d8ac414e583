//! `fix momentum N [linear xflag yflag zflag] [angular] [rescale]` with LAMMPS' semantics:
//! at the end of every step that is a multiple of N, for the particles of the group,
//!
//! * `linear`: the centre-of-mass velocity v_cm = Σ m v / Σ m is subtracted from every
//!   velocity in the flagged directions;
//! * `angular`: the rigid rotation is removed — with x_cm the centre of mass of the unwrapped
//!   positions, L = Σ m (x − x_cm) × v, I = Σ m (|r|² 1 − r rᵀ) (r = x − x_cm, point masses),
//!   ω = I⁻¹ L, every velocity loses ω × (x − x_cm) (nothing when I is singular, as for
//!   fewer than 3 particles on a line);
//! * `rescale`: afterwards the velocities are scaled so that Σ ½ m v² is what it was before.
//!
//! Spins are not changed (LAMMPS' fix momentum changes only v).

use nalgebra::{Matrix3, Vector3};

use crate::deck::command::Momentum;
use crate::engine::{Domain, Particles};

use super::state::*;
use super::Executor;

/// Apply `m` to the particles of `mask` (see the module docs).
pub(crate) fn zero_momentum(p: &mut Particles, domain: &Domain, mask: u32, m: &Momentum) {
    let members: Vec<usize> = (0..p.len()).filter(|&i| p.group[i] & mask != 0).collect();
    let total: f64 = members.iter().map(|&i| p.mass[i]).sum();
    if members.is_empty() || total <= 0.0 {
        return;
    }
    let ke = |p: &Particles| -> f64 {
        members
            .iter()
            .map(|&i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
            .sum()
    };
    let ke_before = if m.rescale { ke(p) } else { 0.0 };
    if let Some(flags) = m.linear {
        let vcm = members
            .iter()
            .map(|&i| p.velocity[i] * p.mass[i])
            .sum::<Vector3<f64>>()
            / total;
        for &i in &members {
            for k in (0..3).filter(|&k| flags[k]) {
                p.velocity[i][k] -= vcm[k];
            }
        }
    }
    if m.angular {
        let length = domain.hi - domain.lo;
        let unwrapped = |i: usize| -> Vector3<f64> {
            let mut x = p.position[i];
            for k in (0..3).filter(|&k| domain.periodic[k]) {
                x[k] += p.image[i][k] as f64 * length[k];
            }
            x
        };
        let xcm = members
            .iter()
            .map(|&i| unwrapped(i) * p.mass[i])
            .sum::<Vector3<f64>>()
            / total;
        let mut l = Vector3::zeros();
        let mut inertia = Matrix3::zeros();
        for &i in &members {
            let r = unwrapped(i) - xcm;
            l += r.cross(&p.velocity[i]) * p.mass[i];
            inertia += (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * p.mass[i];
        }
        let scale = inertia.norm();
        let omega = if scale > 0.0 && inertia.determinant().abs() > 1e-12 * scale.powi(3) {
            inertia.try_inverse().map(|inv| inv * l)
        } else {
            None
        };
        if let Some(w) = omega {
            for &i in &members {
                let r = unwrapped(i) - xcm;
                p.velocity[i] -= w.cross(&r);
            }
        }
    }
    if m.rescale {
        let after = ke(p);
        if after > 0.0 {
            let f = (ke_before / after).sqrt();
            for &i in &members {
                p.velocity[i] *= f;
            }
        }
    }
}

impl Executor<'_> {
    /// The `fix momentum` fixes due at the end of this step.
    pub(super) fn momentum_step(&mut self, setup: bool) {
        if setup {
            return;
        }
        let step = self.st.step();
        let due: Vec<(Momentum, u32)> = self
            .st
            .fixes
            .iter()
            .filter_map(|f| match &f.kind {
                FixKind::Momentum { spec, mask } if step % spec.every == 0 => Some((*spec, *mask)),
                _ => None,
            })
            .collect();
        let Some(sim) = self.st.sim.as_mut() else {
            return;
        };
        let domain = sim.domain().clone();
        for (spec, mask) in due {
            zero_momentum(&mut sim.particles, &domain, mask, &spec);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::ParticleSpec;

    fn three() -> (Particles, Domain) {
        let xs = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.5]];
        let vs = [[1.0, 2.0, 3.0], [-0.5, 0.25, 1.0], [0.1, -0.3, 0.7]];
        let p = Particles::of(
            xs.iter()
                .zip(vs)
                .enumerate()
                .map(|(k, (x, v))| ParticleSpec {
                    id: k as u64 + 1,
                    atom_type: 1,
                    group: 1,
                    radius: 0.1,
                    mass: 1.0 + k as f64,
                    position: Vector3::from(*x),
                    velocity: Vector3::from(v),
                    omega: Vector3::zeros(),
                }),
        );
        let d = Domain::closed_cube(5.0);
        (p, d)
    }

    fn momentum(p: &Particles) -> Vector3<f64> {
        (0..p.len()).map(|i| p.velocity[i] * p.mass[i]).sum()
    }

    #[test]
    fn linear_zeroes_the_flagged_components() {
        let (mut p, d) = three();
        let before = momentum(&p);
        let m = Momentum {
            every: 1,
            linear: Some([true, true, false]),
            angular: false,
            rescale: false,
        };
        zero_momentum(&mut p, &d, 1, &m);
        let after = momentum(&p);
        assert!(after.x.abs() < 1e-14 && after.y.abs() < 1e-14, "{after:?}");
        assert_eq!(after.z, before.z);
    }

    #[test]
    fn angular_zeroes_the_angular_momentum_and_rescale_keeps_the_energy() {
        let (mut p, d) = three();
        let ke = |p: &Particles| -> f64 {
            (0..p.len())
                .map(|i| 0.5 * p.mass[i] * p.velocity[i].norm_squared())
                .sum()
        };
        let e0 = ke(&p);
        let m = Momentum {
            every: 1,
            linear: Some([true; 3]),
            angular: true,
            rescale: true,
        };
        zero_momentum(&mut p, &d, 1, &m);
        let total: f64 = p.mass.iter().sum();
        let xcm: Vector3<f64> = (0..3)
            .map(|i| p.position[i] * p.mass[i])
            .sum::<Vector3<f64>>()
            / total;
        let l: Vector3<f64> = (0..3)
            .map(|i| (p.position[i] - xcm).cross(&p.velocity[i]) * p.mass[i])
            .sum();
        assert!(l.norm() < 1e-12, "{l:?}");
        assert!(momentum(&p).norm() < 1e-12);
        assert!((ke(&p) - e0).abs() < 1e-12 * e0);
    }
}
