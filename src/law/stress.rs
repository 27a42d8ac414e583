//! The per-contact contribution to the particle stress (Love–Weber, docs/model.md Eqs. 21–22)
//! and the particle's stress volume (docs/model.md §5, `mc_volume`).

use nalgebra::Vector3;

use super::multicontact::Stress;
use super::params::VolumeMode;

/// Branch length from the centre of a particle of radius `radius` to the contact point:
/// R − δ/2 against a particle, R − δ against a wall (docs/model.md §5), m. Against a one-sided
/// wall whose plane the centre has crossed (R < δ < 2R) the contact point would lie behind the
/// centre; the branch length is then 0 (the contact adds nothing to the particle stress).
#[inline(always)]
pub fn branch_length(radius: f64, overlap: f64, wall: bool) -> f64 {
    if wall {
        (radius - overlap).max(0.0)
    } else {
        radius - 0.5 * overlap
    }
}

/// Volume of the sphere used for the particle stress, 4/3 π R³ (m³).
#[inline(always)]
pub fn particle_volume(radius: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * radius * radius * radius
}

/// Contribution l·F_n,el of one contact to S_i = Σ l F (N·m); T_i = S_i / V_i (Eq. 22).
#[inline(always)]
pub fn trace_contribution(branch_length: f64, elastic_normal_force: f64) -> f64 {
    branch_length * elastic_normal_force
}

/// The particle stress T_i = S_i / V_i (docs/model.md Eq. 22), Pa, from the particle's sum
/// S_i = Σ_c l·F_n,el over its contacts ([`trace_contribution`], N·m) and its stress volume V_i
/// ([`particle_volume`] or [`stress_volume`], m³). Each component of the tensor sum
/// Σ_c l·F_n,el n⊗n ([`tensor_contribution`]) gives the same component of σ_i.
#[inline(always)]
pub fn particle_stress(sum: f64, volume: f64) -> f64 {
    sum / volume
}

/// The solid fraction of a packing whose contacts just touch, φ₀ = 0.64 (random dense packing,
/// Arzt 1982), the reference of [`VolumeMode::Local`].
pub const LOCAL_REFERENCE_FRACTION: f64 = 0.64;

/// Volume of a spherical cap of height `height` cut from a sphere of radius `radius`,
/// π h² (3R − h)/3 (m³); h is clamped to [0, 2R].
#[inline]
pub fn cap_volume(radius: f64, height: f64) -> f64 {
    let h = height.clamp(0.0, 2.0 * radius);
    std::f64::consts::PI * h * h * (3.0 * radius - h) / 3.0
}

/// Height of the cap of particle i beyond the plane of its contact (m): against a particle of
/// radius `radius_j` the plane of the circle where the undeformed spheres intersect, at
/// x = (d² + R_i² − R_j²)/(2d) from i's centre, d = R_i + R_j − δ, so h = R_i − x (δ/2 for equal
/// spheres); against a wall (`wall`) the wall plane, h = δ.
#[inline]
pub fn cap_height(radius_i: f64, radius_j: f64, overlap: f64, wall: bool) -> f64 {
    if wall {
        overlap
    } else {
        let d = radius_i + radius_j - overlap;
        radius_i - (d * d + radius_i * radius_i - radius_j * radius_j) / (2.0 * d)
    }
}

/// One contact's two terms in particle i's volume sums (W_i, Z_i) of the stress volume
/// ([`stress_volume`]):
/// * [`VolumeMode::Sphere`]: (0, 0);
/// * [`VolumeMode::Lens`]: (½·cap_i, 0), the half cap of i beyond the contact plane, m³;
/// * [`VolumeMode::Local`]: (δ·(l_i/R_i)³, δ), m, the overlap-weighted sums of the cubed
///   relative branch length l_i/R_i ([`branch_length`]).
#[inline]
pub fn volume_terms(
    mode: VolumeMode,
    radius_i: f64,
    radius_j: f64,
    overlap: f64,
    wall: bool,
) -> [f64; 2] {
    match mode {
        VolumeMode::Sphere => [0.0, 0.0],
        VolumeMode::Lens => [
            0.5 * cap_volume(radius_i, cap_height(radius_i, radius_j, overlap, wall)),
            0.0,
        ],
        VolumeMode::Local => {
            let x = branch_length(radius_i, overlap, wall) / radius_i;
            [overlap * x * x * x, overlap]
        }
    }
}

/// The volume V_i of T_i = S_i/V_i (m³) from particle i's volume sums `sums` = (W_i, Z_i) over
/// its contacts ([`volume_terms`]):
/// * [`VolumeMode::Sphere`]: 4/3 π R³;
/// * [`VolumeMode::Lens`]: 4/3 π R³ − W_i, not below half the sphere (a guard against
///   overlaps far beyond the model's range);
/// * [`VolumeMode::Local`]: 4/3 π R³ / φ_i with the local solid fraction
///   φ_i = min(1, φ₀/⟨(l/R)³⟩), ⟨(l/R)³⟩ = W_i/Z_i the overlap-weighted mean over the contacts
///   (1 without contacts) and φ₀ = [`LOCAL_REFERENCE_FRACTION`].
#[inline]
pub fn stress_volume(mode: VolumeMode, radius: f64, sums: [f64; 2]) -> f64 {
    let sphere = particle_volume(radius);
    match mode {
        VolumeMode::Sphere => sphere,
        VolumeMode::Lens => (sphere - sums[0]).max(0.5 * sphere),
        VolumeMode::Local => {
            let mean = if sums[1] > 0.0 {
                sums[0] / sums[1]
            } else {
                1.0
            };
            (sphere * mean / LOCAL_REFERENCE_FRACTION).max(sphere)
        }
    }
}

/// The local solid fraction φ_i = 4/3 π R³ / V_i of [`VolumeMode::Local`].
#[inline]
pub fn local_solid_fraction(radius: f64, sums: [f64; 2]) -> f64 {
    particle_volume(radius) / stress_volume(VolumeMode::Local, radius, sums)
}

/// One contact's term in Σ_c l·F_n,el n⊗n, the elastic normal part of the particle stress
/// tensor V_i·σ_i (docs/model.md Eq. 21), from its trace contribution `stress` = l·F_n,el
/// ([`trace_contribution`]) and the contact normal: xx, yy, zz, xy, xz, yz (N·m). Its trace is
/// `stress`, so tr σ_i = T_i.
#[inline(always)]
pub fn tensor_contribution(stress: f64, normal: &Vector3<f64>) -> Stress {
    let (x, y, z) = (normal.x, normal.y, normal.z);
    [
        stress * x * x,
        stress * y * y,
        stress * z * z,
        stress * x * y,
        stress * x * z,
        stress * y * z,
    ]
}
