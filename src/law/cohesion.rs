//! LIGGGHTS' `cohesion sjkr` (simplified JKR): an attraction k·A along the contact normal
//! between two touching spheres, k the `cohesionEnergyDensity` of the type pair (J/m³) and A
//! the area of the circle where the two spheres' surfaces cross,
//! A = −π/4·(r−Rᵢ−Rⱼ)(r+Rᵢ−Rⱼ)(r−Rᵢ+Rⱼ)(r+Rᵢ+Rⱼ)/r². It adds to the normal force after the
//! normal model and does not enter the tangential Coulomb limit (LIGGGHTS'
//! `tangential_reduce` off, its default).

/// The cohesion force along the normal from j to i (negative: attraction), N, for spheres of
/// radii `ri`, `rj` whose centres are `r` apart (r < Rᵢ + Rⱼ), with energy density `k`.
pub fn sjkr_normal_force(k: f64, ri: f64, rj: f64, r: f64) -> f64 {
    if r <= 0.0 || r >= ri + rj {
        return 0.0;
    }
    let area = -std::f64::consts::PI / 4.0
        * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj))
        / (r * r);
    -k * area.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_of_the_lens_circle() {
        // equal spheres R at distance r: the circle's radius² is R² − r²/4
        let (r0, r) = (1e-3, 1.9e-3);
        let f = sjkr_normal_force(2.0, r0, r0, r);
        let area = std::f64::consts::PI * (r0 * r0 - r * r / 4.0);
        assert!((f + 2.0 * area).abs() < 1e-15, "{f}");
        assert_eq!(sjkr_normal_force(2.0, r0, r0, 2.0e-3), 0.0);
    }
}
