//! Random sequential insertion of non-overlapping spheres into a box periodic in x and y and
//! bounded by plates in z, largest spheres first, with a cell grid for the overlap test.

use nalgebra::Vector3;
use rand::Rng;

/// Attempts per sphere before insertion gives up.
const ATTEMPTS: usize = 20_000;

/// Spheres on a cell grid over a box, for overlap tests during random insertion (`mcdem pack`
/// and `fix insert/pack`). Dimensions may be periodic (minimum image); positions outside the
/// box fall into its edge cells, which keeps the test exact in non-periodic dimensions.
pub struct SphereGrid {
    lo: [f64; 3],
    size: [f64; 3],
    n: [usize; 3],
    /// The box length of each periodic dimension.
    period: [Option<f64>; 3],
    cells: Vec<Vec<usize>>,
    centres: Vec<Vector3<f64>>,
    radii: Vec<f64>,
}

/// Most cells of a [`SphereGrid`]; larger boxes get larger cells.
const MAX_CELLS: f64 = 4e6;

impl SphereGrid {
    /// An empty grid over `[lo, hi]` (m) for spheres of radius at most `r_max` (m).
    pub fn new(lo: [f64; 3], hi: [f64; 3], r_max: f64, periodic: [bool; 3]) -> SphereGrid {
        let len: [f64; 3] = std::array::from_fn(|k| (hi[k] - lo[k]).max(1e-300));
        let mut cell = (2.0 * r_max).max(1e-300);
        let count = |c: f64| {
            len.iter()
                .map(|l| (l / c).floor().max(1.0))
                .product::<f64>()
        };
        while count(cell) > MAX_CELLS {
            cell *= 1.5;
        }
        let n: [usize; 3] = std::array::from_fn(|k| ((len[k] / cell).floor() as usize).max(1));
        SphereGrid {
            lo,
            size: std::array::from_fn(|k| len[k] / n[k] as f64),
            n,
            period: std::array::from_fn(|k| periodic[k].then_some(len[k])),
            cells: vec![Vec::new(); n[0] * n[1] * n[2]],
            centres: Vec::new(),
            radii: Vec::new(),
        }
    }

    fn cell_of(&self, p: &Vector3<f64>) -> [i64; 3] {
        std::array::from_fn(|k| {
            let c = ((p[k] - self.lo[k]) / self.size[k]).floor() as i64;
            match self.period[k] {
                Some(_) => c.rem_euclid(self.n[k] as i64),
                None => c.clamp(0, self.n[k] as i64 - 1),
            }
        })
    }

    /// Whether a sphere of radius `r` at `p` overlaps one on the grid (`r` at most the grid's
    /// `r_max`).
    pub fn overlaps(&self, p: &Vector3<f64>, r: f64) -> bool {
        let c = self.cell_of(p);
        let range = |k: usize| -> Vec<usize> {
            let n = self.n[k] as i64;
            let mut v: Vec<usize> = (-1i64..=1)
                .filter_map(|d| {
                    let x = c[k] + d;
                    match self.period[k] {
                        Some(_) => Some(x.rem_euclid(n) as usize),
                        None => (0..n).contains(&x).then_some(x as usize),
                    }
                })
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let (rx, ry, rz) = (range(0), range(1), range(2));
        for &z in &rz {
            for &y in &ry {
                for &x in &rx {
                    for &j in &self.cells[(z * self.n[1] + y) * self.n[0] + x] {
                        let mut d = p - self.centres[j];
                        for k in 0..3 {
                            if let Some(l) = self.period[k] {
                                d[k] -= l * (d[k] / l).round();
                            }
                        }
                        if d.norm_squared() < (r + self.radii[j]).powi(2) {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// Put a sphere on the grid.
    pub fn insert(&mut self, p: Vector3<f64>, r: f64) {
        let c = self.cell_of(&p);
        let k = (c[2] as usize * self.n[1] + c[1] as usize) * self.n[0] + c[0] as usize;
        self.cells[k].push(self.centres.len());
        self.centres.push(p);
        self.radii.push(r);
    }
}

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
    let mut grid = SphereGrid::new([0.0; 3], [edge, edge, height], r_max, [true, true, false]);
    let mut order: Vec<usize> = (0..radii.len()).collect();
    order.sort_by(|&a, &b| radii[b].total_cmp(&radii[a]));
    let mut positions = vec![Vector3::zeros(); radii.len()];
    for (done, &i) in order.iter().enumerate() {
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
            if !grid.overlaps(&p, r) {
                positions[i] = p;
                grid.insert(p, r);
                ok = true;
                break;
            }
        }
        if !ok {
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
