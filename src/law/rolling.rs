//! Rolling resistance: the constant directional torque (CDT; paper Eq. 5, docs/model.md §8,
//! Eqs. 34–35) and the elastic–plastic spring torque EPSD2 (docs/model.md §8, Eqs. 35a–35b).

use nalgebra::Vector3;

/// What both rolling models read of a contact; each model adds its own normal force (and EPSD2
/// its spring and stored torque).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingContact {
    /// Unit normal e_n.
    pub normal: Vector3<f64>,
    /// Relative angular velocity ω_rel = ω_i − ω_j (for walls ω_i), rad/s.
    pub relative_omega: Vector3<f64>,
    /// Coefficient of rolling friction μ_r.
    pub coefficient: f64,
    /// Effective radius R*, m.
    pub effective_radius: f64,
    /// Keep the torsional part (along e_n) of the torque (LIGGGHTS `torsionTorque`).
    pub torsion_torque: bool,
}

/// The CDT rolling torque M (N·m) of `contact` with the CDT normal force (N). τ_i −= M,
/// τ_j += M. Zero when ω_rel = 0.
#[inline]
pub fn cdt_torque(contact: &RollingContact, normal_force: f64) -> Vector3<f64> {
    let (n, omega) = (&contact.normal, &contact.relative_omega);
    let w = omega.norm();
    if w > 0.0 {
        // 1/|ω| first (it does not wait for the normal force), then multiply.
        let direction_scale = contact.coefficient * contact.effective_radius / w;
        let mut m = omega * (direction_scale * normal_force);
        if !contact.torsion_torque {
            let along = m.dot(n);
            m -= n * along;
        }
        m
    } else {
        Vector3::zeros()
    }
}

/// The EPSD2 rolling torque M (N·m; τ_i −= M, τ_j += M, as [`cdt_torque`]), which is also the
/// contact's new rolling history. A rotational spring of stiffness k_r = k_t·R*² is loaded by the
/// relative rotation of the step, ω_rel·Δt, on top of the stored torque `stored` (N·m), and the
/// sum is capped at the CDT torque μ_r·R*·|F_n| (`normal_force` is the total normal force, N):
/// M = cap(M_old + k_r·Δt·ω_rel). Without `torsion_torque` the component of ω_rel along the normal
/// is removed first. The stored torque is not rotated with the contact (as in LIGGGHTS).
///
/// Unlike CDT, the torque changes by at most k_r·|ω_rel|·Δt in a step, so it does not flip its
/// sign when a step overshoots ω_rel = 0; with k_r = k_t·R*² the rotational spring is no stiffer
/// than the tangential one, so the tangential time step bounds it too.
#[inline]
pub fn epsd2_torque(
    contact: &RollingContact,
    stored: &Vector3<f64>,
    tangential_stiffness: f64,
    normal_force: f64,
    dt: f64,
) -> Vector3<f64> {
    let (n, omega) = (&contact.normal, &contact.relative_omega);
    let r = contact.effective_radius;
    let w = if contact.torsion_torque {
        *omega
    } else {
        omega - n * omega.dot(n)
    };
    let kr = tangential_stiffness * r * r;
    let m = stored + w * (dt * kr);
    let limit = normal_force.abs() * r * contact.coefficient;
    let magnitude = m.norm();
    if magnitude > limit {
        m * (limit / magnitude)
    } else {
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KT: f64 = 2.0e5; // N/m
    const R: f64 = 5.0e-5; // m
    const MU_R: f64 = 0.3;
    const FN: f64 = 4.0e-3; // N
    const DT: f64 = 1.0e-8; // s

    fn contact(w: Vector3<f64>, torsion: bool) -> RollingContact {
        RollingContact {
            normal: Vector3::x(),
            relative_omega: w,
            coefficient: MU_R,
            effective_radius: R,
            torsion_torque: torsion,
        }
    }

    fn step(stored: Vector3<f64>, w: Vector3<f64>, torsion: bool) -> Vector3<f64> {
        epsd2_torque(&contact(w, torsion), &stored, KT, FN, DT)
    }

    #[test]
    fn epsd2_spring_grows_by_kr_omega_dt_per_step() {
        let w = Vector3::new(0.0, 20.0, 0.0);
        let mut m = Vector3::zeros();
        for _ in 0..100 {
            m = step(m, w, false);
        }
        let expected = KT * R * R * 20.0 * DT * 100.0;
        assert!(
            (m.y - expected).abs() <= 1e-12 * expected,
            "{m} vs {expected}"
        );
        assert_eq!((m.x, m.z), (0.0, 0.0));
    }

    #[test]
    fn epsd2_is_capped_at_the_cdt_torque_and_reverses_through_zero() {
        let cap = MU_R * R * FN;
        let w = Vector3::new(0.0, 3.0e3, 1.0e3);
        let mut m = Vector3::zeros();
        for _ in 0..10_000 {
            m = step(m, w, false);
        }
        assert!(
            (m.norm() - cap).abs() <= 1e-12 * cap,
            "{} vs {cap}",
            m.norm()
        );
        // capped along the loaded direction
        assert!((m.normalize() - w.normalize()).norm() < 1e-12);
        // reversed: one step lowers it by k_r |w| dt, it does not flip to −cap as CDT would
        let back = step(m, -w, false);
        let drop = KT * R * R * w.norm() * DT;
        assert!((m.norm() - back.norm() - drop).abs() <= 1e-9 * drop);
        assert!(back.dot(&m) > 0.0);
        // the CDT torque for the same reversed rotation points the other way at full size
        let cdt = cdt_torque(&contact(-w, false), FN);
        assert!((cdt.norm() - cap).abs() <= 1e-12 * cap && cdt.dot(&m) < 0.0);
    }

    #[test]
    fn epsd2_torsion_counts_only_with_torsion_torque() {
        let spin = Vector3::new(50.0, 0.0, 0.0); // about the normal
        assert_eq!(step(Vector3::zeros(), spin, false), Vector3::zeros());
        let m = step(Vector3::zeros(), spin, true);
        assert!((m.x - KT * R * R * 50.0 * DT).abs() <= 1e-12 * m.x.abs());
    }
}
