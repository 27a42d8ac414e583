//! Random sequential insertion of non-overlapping spheres into a box periodic in x and y and
//! bounded by plates in z, largest spheres first, with a cell grid for the overlap test.

use nalgebra::Vector3;
use rand::Rng;

/// Attempts per sphere before insertion gives up.
const ATTEMPTS: usize = 20_000;

/// Place spheres of `radii` (m) into `[0, edge]² × [0, height]` without overlaps, periodic in
/// x and y and at least one radius from the plates in z. Returns positions in the order of
/// `radii`, or an error when the box is too full for random insertion.
pub fn insert_spheres(
    radii: &[f64],
    edge: f64,
    height: f64,
    rng: &mut impl Rng,
) -> Result<Vec<Vector3<f64>>, String> {
    let r_max = radii.iter().cloned().fold(0.0, f64::max);
    let cell = (2.0 * r_max).max(1e-300);
    let n = [
        ((edge / cell).floor() as usize).max(1),
        ((edge / cell).floor() as usize).max(1),
        ((height / cell).floor() as usize).max(1),
    ];
    let size = [edge / n[0] as f64, edge / n[1] as f64, height / n[2] as f64];
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); n[0] * n[1] * n[2]];
    let cell_of = |p: &Vector3<f64>| -> [usize; 3] {
        std::array::from_fn(|k| {
            ((p[k] / size[k]).floor() as isize).clamp(0, n[k] as isize - 1) as usize
        })
    };
    let mut order: Vec<usize> = (0..radii.len()).collect();
    order.sort_by(|&a, &b| radii[b].total_cmp(&radii[a]));
    let mut positions = vec![Vector3::zeros(); radii.len()];
    let mut placed = vec![false; radii.len()];
    for &i in &order {
        let r = radii[i];
        if 2.0 * r >= height {
            return Err(format!(
                "a sphere of diameter {:e} m does not fit the box height {height:e} m",
                2.0 * r
            ));
        }
        let mut ok = false;
        for _ in 0..ATTEMPTS {
            let p = Vector3::new(
                rng.gen::<f64>() * edge,
                rng.gen::<f64>() * edge,
                r + rng.gen::<f64>() * (height - 2.0 * r),
            );
            let c = cell_of(&p);
            let mut free = true;
            'search: for dx in -1i64..=1 {
                for dy in -1i64..=1 {
                    for dz in -1i64..=1 {
                        let cz = c[2] as i64 + dz;
                        if cz < 0 || cz >= n[2] as i64 {
                            continue;
                        }
                        let cx = (c[0] as i64 + dx).rem_euclid(n[0] as i64) as usize;
                        let cy = (c[1] as i64 + dy).rem_euclid(n[1] as i64) as usize;
                        for &j in &cells[(cz as usize * n[1] + cy) * n[0] + cx] {
                            let mut d = p - positions[j];
                            d.x -= edge * (d.x / edge).round();
                            d.y -= edge * (d.y / edge).round();
                            if d.norm() < r + radii[j] {
                                free = false;
                                break 'search;
                            }
                        }
                    }
                }
            }
            if free {
                positions[i] = p;
                placed[i] = true;
                cells[(c[2] * n[1] + c[1]) * n[0] + c[0]].push(i);
                ok = true;
                break;
            }
        }
        if !ok {
            let done = placed.iter().filter(|&&b| b).count();
            return Err(format!(
                "random insertion stalled after {done} of {} spheres: start the growth from a lower solid fraction",
                radii.len()
            ));
        }
    }
    // With small n per dimension a sphere can meet another through two images: check pairs
    // exactly for small systems as a guard.
    if radii.len() <= 4000 {
        for a in 0..radii.len() {
            for b in a + 1..radii.len() {
                let mut d = positions[a] - positions[b];
                d.x -= edge * (d.x / edge).round();
                d.y -= edge * (d.y / edge).round();
                if d.norm() < radii[a] + radii[b] {
                    return Err("internal: insertion produced an overlap".into());
                }
            }
        }
    }
    Ok(positions)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn inserts_without_overlap_and_reproducibly() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let radii: Vec<f64> = (0..300).map(|k| 20e-6 + 1e-7 * (k % 50) as f64).collect();
        let p = insert_spheres(&radii, 0.5e-3, 0.5e-3, &mut rng).unwrap();
        for (r, x) in radii.iter().zip(&p) {
            assert!(x.z >= *r && x.z <= 0.5e-3 - r);
        }
        let mut again = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        assert_eq!(
            insert_spheres(&radii, 0.5e-3, 0.5e-3, &mut again).unwrap(),
            p
        );
    }

    #[test]
    fn too_full_boxes_fail_clearly() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let radii = vec![0.1e-3; 200];
        let e = insert_spheres(&radii, 0.5e-3, 0.5e-3, &mut rng).unwrap_err();
        assert!(e.contains("stalled"), "{e}");
    }
}
