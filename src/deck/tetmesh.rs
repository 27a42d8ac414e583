//! `region ID mesh/tet file FILE [scale s] [move dx dy dz] [rotate 0 0 0] [units box]`: the
//! volume of a tetrahedral mesh read from a legacy ASCII VTK unstructured grid (the
//! tetrahedra, VTK cell type 10; other cells are skipped), as LIGGGHTS 3.8's `region mesh/tet`.
//! A point is inside when it is strictly inside one tetrahedron: the four signed volumes it
//! forms with each face are all > 0 (tetrahedra given with the opposite orientation are turned
//! over first). Points on a face are outside: LIGGGHTS 3.8 creates 13 121 atoms on the `sc 0.05`
//! lattice in its `mesh_tet` example's mesh, the strict test's count (faces included: 14 583).

use std::path::Path;

/// The tetrahedra of a `mesh/tet` region, m.
#[derive(Clone, Debug, PartialEq)]
pub struct TetRegion {
    /// The tetrahedra's corners, each positively oriented.
    pub tets: Vec<[[f64; 3]; 4]>,
    /// Their bounding boxes, for a quick rejection.
    boxes: Vec<([f64; 3], [f64; 3])>,
}

fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Six times the signed volume of (v0, v1, v2, v3): ((v3 − v1) × (v2 − v1)) · (v0 − v1).
fn volume6(v0: &[f64; 3], v1: &[f64; 3], v2: &[f64; 3], v3: &[f64; 3]) -> f64 {
    let a = sub(v3, v1);
    let b = sub(v2, v1);
    let c = sub(v0, v1);
    let cp = [
        a[1] * b[2] - a[2] * b[1],
        -a[0] * b[2] + a[2] * b[0],
        a[0] * b[1] - a[1] * b[0],
    ];
    cp[0] * c[0] + cp[1] * c[1] + cp[2] * c[2]
}

/// The next of `words` as a number; else the error `bad(missing)`.
fn next_number<'a, T: std::str::FromStr>(
    words: &mut impl Iterator<Item = &'a str>,
    missing: &str,
    bad: &dyn Fn(&str) -> String,
) -> Result<T, String> {
    words
        .next()
        .and_then(|x| x.parse().ok())
        .ok_or_else(|| bad(missing))
}

impl TetRegion {
    /// Read `path`, scale every coordinate by `scale`, then shift by `shift`.
    pub fn read(path: &Path, scale: f64, shift: [f64; 3]) -> Result<TetRegion, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let bad = |m: &str| format!("{}: {m}", path.display());
        let mut words = text.split_whitespace();
        let mut points: Vec<[f64; 3]> = Vec::new();
        let mut cells: Vec<Vec<usize>> = Vec::new();
        let mut types: Vec<u32> = Vec::new();
        while let Some(w) = words.next() {
            match w {
                "POINTS" => {
                    let n: usize = next_number(&mut words, "POINTS without a count", &bad)?;
                    words.next();
                    for _ in 0..n {
                        let mut p = [0.0; 3];
                        for c in &mut p {
                            let x: f64 = next_number(
                                &mut words,
                                "a point coordinate is missing or not a number",
                                &bad,
                            )?;
                            if !x.is_finite() {
                                return Err(bad(&format!(
                                    "point {}: coordinate {x} is not a finite number",
                                    points.len()
                                )));
                            }
                            *c = x * scale;
                        }
                        for k in 0..3 {
                            p[k] += shift[k];
                        }
                        points.push(p);
                    }
                }
                "CELLS" => {
                    let n: usize = next_number(&mut words, "CELLS without a count", &bad)?;
                    words.next();
                    for _ in 0..n {
                        let k: usize =
                            next_number(&mut words, "a cell's point count is missing", &bad)?;
                        // Not `with_capacity(k)`: k is the file's word, any size.
                        let mut c = Vec::new();
                        for _ in 0..k {
                            c.push(next_number(
                                &mut words,
                                "a cell's point index is missing",
                                &bad,
                            )?);
                        }
                        cells.push(c);
                    }
                }
                "CELL_TYPES" => {
                    let n: usize = next_number(&mut words, "CELL_TYPES without a count", &bad)?;
                    for _ in 0..n {
                        types.push(next_number(&mut words, "a cell type is missing", &bad)?);
                    }
                }
                _ => {}
            }
        }
        if types.len() != cells.len() {
            return Err(bad("CELLS and CELL_TYPES differ in number"));
        }
        let mut tets = Vec::new();
        for (c, t) in cells.iter().zip(&types) {
            if *t != 10 {
                continue;
            }
            if c.len() != 4 || c.iter().any(|&i| i >= points.len()) {
                return Err(bad(
                    "a tetrahedron (cell type 10) needs 4 valid point indices",
                ));
            }
            let mut v = [points[c[0]], points[c[1]], points[c[2]], points[c[3]]];
            if volume6(&v[0], &v[1], &v[2], &v[3]) < 0.0 {
                v.swap(0, 1);
            }
            tets.push(v);
        }
        if tets.is_empty() {
            return Err(bad("no tetrahedra (VTK cell type 10) in the file"));
        }
        let boxes = tets
            .iter()
            .map(|t| {
                let lo =
                    std::array::from_fn(|k| t.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min));
                let hi = std::array::from_fn(|k| {
                    t.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max)
                });
                (lo, hi)
            })
            .collect();
        Ok(TetRegion { tets, boxes })
    }

    /// The bounding box of all tetrahedra.
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for (l, h) in &self.boxes {
            for k in 0..3 {
                lo[k] = lo[k].min(l[k]);
                hi[k] = hi[k].max(h[k]);
            }
        }
        (lo, hi)
    }

    /// Whether `x` is strictly inside a tetrahedron.
    pub fn contains(&self, x: &[f64; 3]) -> bool {
        self.tets.iter().zip(&self.boxes).any(|(t, (lo, hi))| {
            (0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k])
                && volume6(&t[0], &t[1], &t[2], x) > 0.0
                && volume6(&t[0], &t[1], x, &t[3]) > 0.0
                && volume6(&t[0], x, &t[2], &t[3]) > 0.0
                && volume6(x, &t[1], &t[2], &t[3]) > 0.0
        })
    }

    /// The total volume, m³.
    pub fn volume(&self) -> f64 {
        self.tets
            .iter()
            .map(|t| volume6(&t[0], &t[1], &t[2], &t[3]) / 6.0)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_tetrahedron() {
        let (dir, f) = crate::deck::scratch_file(
            "tet",
            "t.vtk",
            "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 2 7\n1 0\n4 0 1 2 3\nCELL_TYPES 2\n1\n10\n",
        );
        let t = TetRegion::read(&f, 2.0, [1.0, 0.0, 0.0]).unwrap();
        assert_eq!(t.tets.len(), 1);
        assert!((t.volume() - 8.0 / 6.0).abs() < 1e-12);
        assert!(t.contains(&[1.5, 0.5, 0.5]));
        assert!(
            !t.contains(&[1.0, 0.0, 0.0]),
            "a corner is on the faces: outside"
        );
        assert!(!t.contains(&[1.5, 0.5, 0.0]), "on a face: outside");
        assert!(!t.contains(&[0.9, 0.5, 0.5]));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Counts and coordinates from the file are checked, not trusted (before: a cell of
    /// 10^17 points aborted the run allocating them; a NaN coordinate gave an empty region).
    #[test]
    fn huge_counts_and_nan_coordinates_are_errors() {
        let good = "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n";
        for (from, to, says) in [
            (
                "\n4 0 1 2 3",
                "\n99999999999999999 0 1 2 3",
                "a cell's point index is missing",
            ),
            (
                "\n1 0 0\n",
                "\nnan 0 0\n",
                "point 1: coordinate NaN is not a finite number",
            ),
        ] {
            let (dir, f) = crate::deck::scratch_file("tet-bad", "t.vtk", &good.replace(from, to));
            let e = TetRegion::read(&f, 1.0, [0.0; 3]).unwrap_err();
            assert!(e.ends_with(says), "{to}: {e}");
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }
}
