//! Triangle meshes: STL reading (ASCII and binary), transforms, topology, flat regions and the
//! sphere–triangle closest point.
//!
//! **Flat regions.** Triangles that share a vertex and lie in one plane form a *region*. The
//! engine counts at most one contact per sphere and region: the closest point of the region
//! (the closest of its triangles' closest points, periodic images included). Over the
//! interior of a region, including exactly over an inner edge or vertex, the contact normal is
//! the region's plane normal and the distance the perpendicular one, so a sphere on a plate
//! made of triangles feels exactly the force of the primitive plane at the same height.
//! LIGGGHTS instead counts per triangle with edge/corner flags and double-counts at some seams
//! of flat meshes. Contacts with two *different* regions are two contacts where the sphere lies
//! over both faces (a concave corner); where its closest points lie on the seam between regions
//! (a convex edge, a vertex of a curved surface) the seam counts once (`super::seams`), or as
//! LIGGGHTS counts it (`SeamRule::Liggghts`, docs/meshes.md).

use std::collections::HashMap;
use std::path::Path;

use nalgebra::Vector3;

use super::error::EngineError;

/// A triangle surface: vertices and triangles as vertex-index triples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions, m.
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// A mesh from vertices and triangles; indices are checked.
    pub fn new(
        vertices: Vec<Vector3<f64>>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<TriMesh, EngineError> {
        let n = vertices.len() as u32;
        if let Some(t) = triangles.iter().position(|t| t.iter().any(|&v| v >= n)) {
            return Err(EngineError::Mesh(format!(
                "triangle {t} refers to a vertex beyond the {n} given"
            )));
        }
        Ok(TriMesh {
            vertices,
            triangles,
        })
    }

    /// Read an STL file (ASCII or binary; detected from the file size).
    pub fn read_stl(path: impl AsRef<Path>) -> Result<TriMesh, EngineError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| {
            EngineError::Mesh(format!("cannot read STL file {}: {e}", path.display()))
        })?;
        TriMesh::from_stl_bytes(&bytes).map_err(|e| match e {
            EngineError::Mesh(m) => EngineError::Mesh(format!("{}: {m}", path.display())),
            e => e,
        })
    }

    /// Parse STL data. Binary if the size is 84 + 50·(triangle count in the header), ASCII
    /// otherwise. Coincident vertices are merged.
    pub fn from_stl_bytes(bytes: &[u8]) -> Result<TriMesh, EngineError> {
        let corners = if bytes.len() >= 84
            && 84 + 50 * u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize
                == bytes.len()
        {
            parse_binary_stl(bytes)
        } else {
            parse_ascii_stl(bytes)?
        };
        if corners.is_empty() {
            return Err(EngineError::Mesh("the STL data holds no triangle".into()));
        }
        if let Some(t) = corners
            .iter()
            .position(|c| c.iter().any(|p| !p.iter().all(|x| x.is_finite())))
        {
            return Err(EngineError::Mesh(format!(
                "triangle {} has a coordinate that is not a finite number",
                t + 1
            )));
        }
        Ok(TriMesh::from_corners(&corners))
    }

    /// A mesh from triangle corner triples, merging coincident vertices (within 1e-9 of the
    /// bounding-box diagonal).
    pub fn from_corners(corners: &[[Vector3<f64>; 3]]) -> TriMesh {
        let (lo, hi) = bounds(corners.iter().flatten());
        let tol = 1e-9 * (hi - lo).norm().max(f64::MIN_POSITIVE);
        let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        let mut vertices: Vec<Vector3<f64>> = Vec::new();
        let mut triangles = Vec::with_capacity(corners.len());
        let key = |x: &Vector3<f64>| {
            [
                (x.x / tol).floor() as i64,
                (x.y / tol).floor() as i64,
                (x.z / tol).floor() as i64,
            ]
        };
        for tri in corners {
            let mut idx = [0u32; 3];
            for (c, x) in tri.iter().enumerate() {
                let k = key(x);
                let mut found = None;
                'search: for dz in -1..=1 {
                    for dy in -1..=1 {
                        for dx in -1..=1 {
                            if let Some(list) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                                for &v in list {
                                    if (vertices[v as usize] - x).norm() <= tol {
                                        found = Some(v);
                                        break 'search;
                                    }
                                }
                            }
                        }
                    }
                }
                idx[c] = found.unwrap_or_else(|| {
                    let v = vertices.len() as u32;
                    vertices.push(*x);
                    grid.entry(k).or_default().push(v);
                    v
                });
            }
            triangles.push(idx);
        }
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// Scale all coordinates by `factor` (LIGGGHTS `scale`).
    pub fn scale(&mut self, factor: f64) {
        for v in &mut self.vertices {
            *v *= factor;
        }
    }

    /// Translate by `offset`, m (LIGGGHTS `move`).
    pub fn translate(&mut self, offset: Vector3<f64>) {
        for v in &mut self.vertices {
            *v += offset;
        }
    }

    /// A rectangle of two triangles normal to `axis` (0, 1, 2) at `position`, spanning
    /// `lo..hi` in the two other axes (in cyclic order: for axis z, x then y).
    pub fn rectangle(axis: usize, position: f64, lo: [f64; 2], hi: [f64; 2]) -> TriMesh {
        TriMesh::grid(axis, position, lo, hi, 1, 1)
    }

    /// A rectangle split into `nu × nv` cells of two triangles each (inner vertices are
    /// shared by six triangles).
    pub fn grid(
        axis: usize,
        position: f64,
        lo: [f64; 2],
        hi: [f64; 2],
        nu: usize,
        nv: usize,
    ) -> TriMesh {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let mut vertices = Vec::new();
        for b in 0..=nv {
            for a in 0..=nu {
                let mut x = Vector3::zeros();
                x[axis] = position;
                x[u] = if a == nu {
                    hi[0]
                } else {
                    lo[0] + (hi[0] - lo[0]) * a as f64 / nu as f64
                };
                x[v] = if b == nv {
                    hi[1]
                } else {
                    lo[1] + (hi[1] - lo[1]) * b as f64 / nv as f64
                };
                vertices.push(x);
            }
        }
        let id = |a: usize, b: usize| (b * (nu + 1) + a) as u32;
        let mut triangles = Vec::new();
        for b in 0..nv {
            for a in 0..nu {
                triangles.push([id(a, b), id(a + 1, b), id(a + 1, b + 1)]);
                triangles.push([id(a, b), id(a + 1, b + 1), id(a, b + 1)]);
            }
        }
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// The mesh as ASCII STL text.
    pub fn to_ascii_stl(&self, name: &str) -> String {
        let mut s = format!("solid {name}\n");
        for t in &self.triangles {
            let [a, b, c] = t.map(|k| self.vertices[k as usize]);
            let n = (b - a).cross(&(c - a)).normalize();
            s.push_str(&format!(
                "  facet normal {:e} {:e} {:e}\n    outer loop\n",
                n.x, n.y, n.z
            ));
            for p in [a, b, c] {
                s.push_str(&format!("      vertex {:e} {:e} {:e}\n", p.x, p.y, p.z));
            }
            s.push_str("    endloop\n  endfacet\n");
        }
        s.push_str(&format!("endsolid {name}\n"));
        s
    }

    /// The mesh as binary STL bytes.
    pub fn to_binary_stl(&self) -> Vec<u8> {
        let mut out = vec![0u8; 80];
        out.extend_from_slice(&(self.triangles.len() as u32).to_le_bytes());
        for t in &self.triangles {
            let [a, b, c] = t.map(|k| self.vertices[k as usize]);
            let n = (b - a).cross(&(c - a)).normalize();
            for p in [n, a, b, c] {
                for k in 0..3 {
                    out.extend_from_slice(&(p[k] as f32).to_le_bytes());
                }
            }
            out.extend_from_slice(&[0, 0]);
        }
        out
    }

    /// Corners of every triangle.
    pub fn corners(&self) -> Vec<[Vector3<f64>; 3]> {
        self.triangles
            .iter()
            .map(|t| t.map(|k| self.vertices[k as usize]))
            .collect()
    }

    /// Group the triangles into flat regions (see the module docs): returns the region of
    /// each triangle (regions numbered by their lowest triangle) and the number of regions.
    pub fn flat_regions(&self) -> Result<(Vec<u32>, usize), EngineError> {
        let corners = self.corners();
        let (lo, hi) = bounds(corners.iter().flatten());
        let size = (hi - lo).norm();
        let mut normals = Vec::with_capacity(corners.len());
        for (t, [a, b, c]) in corners.iter().enumerate() {
            let n = (b - a).cross(&(c - a));
            let longest = (b - a).norm().max((c - b).norm()).max((a - c).norm());
            if !(n.norm() > 1e-12 * longest * longest) {
                return Err(EngineError::Mesh(format!(
                    "facet {} of {} is degenerate (zero area): corners ({a_}), ({b_}), ({c_}) m",
                    t + 1,
                    corners.len(),
                    a_ = xyz(a),
                    b_ = xyz(b),
                    c_ = xyz(c)
                )));
            }
            normals.push(n.normalize());
        }
        let mut parent: Vec<usize> = (0..corners.len()).collect();
        fn find(p: &mut [usize], mut a: usize) -> usize {
            while p[a] != a {
                p[a] = p[p[a]];
                a = p[a];
            }
            a
        }
        let mut by_vertex: Vec<Vec<usize>> = vec![Vec::new(); self.vertices.len()];
        for (t, tri) in self.triangles.iter().enumerate() {
            for &v in tri {
                by_vertex[v as usize].push(t);
            }
        }
        let coplanar = |a: usize, b: usize| {
            normals[a].dot(&normals[b]).abs() >= 1.0 - 1e-10
                && corners[b]
                    .iter()
                    .all(|x| normals[a].dot(&(x - corners[a][0])).abs() <= 1e-9 * size)
        };
        for list in &by_vertex {
            for (k, &a) in list.iter().enumerate() {
                for &b in &list[k + 1..] {
                    if coplanar(a, b) {
                        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                        if ra != rb {
                            parent[ra.max(rb)] = ra.min(rb);
                        }
                    }
                }
            }
        }
        let mut number = vec![u32::MAX; corners.len()];
        let mut region = vec![0u32; corners.len()];
        let mut count = 0usize;
        for (t, slot) in region.iter_mut().enumerate() {
            let r = find(&mut parent, t);
            if number[r] == u32::MAX {
                number[r] = count as u32;
                count += 1;
            }
            *slot = number[r];
        }
        Ok((region, count))
    }
}

/// `x, y, z` of a point, for messages.
fn xyz(p: &Vector3<f64>) -> String {
    format!("{:e}, {:e}, {:e}", p.x, p.y, p.z)
}

fn bounds<'a>(points: impl Iterator<Item = &'a Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

fn parse_binary_stl(bytes: &[u8]) -> Vec<[Vector3<f64>; 3]> {
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    let f = |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
    (0..n)
        .map(|t| {
            let base = 84 + 50 * t + 12; // skip the facet normal
            std::array::from_fn(|c| {
                let o = base + 12 * c;
                Vector3::new(f(o) as f64, f(o + 4) as f64, f(o + 8) as f64)
            })
        })
        .collect()
}

/// What a file that is neither a whole binary STL nor UTF-8 text is: the binary header's count
/// against the size (cut short, or not an STL), or too short to be binary.
fn not_stl(bytes: &[u8]) -> String {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        format!(
            "neither ASCII text nor a whole binary STL: the binary header gives {n} triangles, which take 84 + 50·{n} = {} bytes, but the file has {} (cut short, or not an STL file?)",
            84 + 50 * n,
            bytes.len()
        )
    } else {
        format!(
            "neither ASCII text nor a binary STL (a binary STL has at least 84 bytes, this file {})",
            bytes.len()
        )
    }
}

fn parse_ascii_stl(bytes: &[u8]) -> Result<Vec<[Vector3<f64>; 3]>, EngineError> {
    match std::str::from_utf8(bytes) {
        Ok(text) => parse_ascii_text(text),
        // Text in another encoding (a Latin-1 byte in the solid's name or a comment, which
        // LIGGGHTS reads): the bytes that are not UTF-8 become U+FFFD. If that does not parse
        // either, both readings are told.
        Err(_) if bytes.trim_ascii_start().starts_with(b"solid") => {
            parse_ascii_text(&String::from_utf8_lossy(bytes)).map_err(|e| {
                EngineError::Mesh(format!(
                    "as ASCII STL (with bytes that are not UTF-8): {e}; as binary STL: {}",
                    not_stl(bytes)
                ))
            })
        }
        Err(_) => Err(EngineError::Mesh(not_stl(bytes))),
    }
}

fn parse_ascii_text(text: &str) -> Result<Vec<[Vector3<f64>; 3]>, EngineError> {
    let mesh_err = |line: usize, m: String| EngineError::Mesh(format!("line {line}: {m}"));
    let mut lines = text.lines().enumerate();
    // `solid NAME`: the name is the rest of the first non-blank line.
    let first = lines.by_ref().find(|(_, l)| !l.trim().is_empty());
    let starts_solid = first.is_some_and(|(_, l)| {
        l.split_whitespace()
            .next()
            .is_some_and(|t| t.eq_ignore_ascii_case("solid"))
    });
    if !starts_solid {
        return Err(EngineError::Mesh(
            "ASCII STL must start with 'solid' (and a binary STL's size must be 84 + 50 per triangle)"
                .into(),
        ));
    }
    let mut tokens = lines.flat_map(|(k, l)| l.split_whitespace().map(move |t| (k + 1, t)));
    let mut last_line = first.map_or(1, |(k, _)| k + 1);
    let mut next = |want: &str| -> Result<(usize, &str), EngineError> {
        match tokens.next() {
            Some((line, t)) => {
                last_line = line;
                Ok((line, t))
            }
            None => Err(EngineError::Mesh(format!(
                "the file ends after line {last_line} where '{want}' is expected (a truncated STL?)"
            ))),
        }
    };
    let mut triangles = Vec::new();
    loop {
        let (line, t) = next("facet or endsolid")?;
        if t.eq_ignore_ascii_case("endsolid") {
            break;
        }
        if !t.eq_ignore_ascii_case("facet") {
            return Err(mesh_err(
                line,
                format!("expected 'facet' or 'endsolid', got '{t}'"),
            ));
        }
        let keyword = |(line, t): (usize, &str), want: &str| {
            if t.eq_ignore_ascii_case(want) {
                Ok(())
            } else {
                Err(mesh_err(line, format!("expected '{want}', got '{t}'")))
            }
        };
        let facet = triangles.len() + 1;
        keyword(next("normal")?, "normal")?;
        for _ in 0..3 {
            next("a normal component")?;
        }
        keyword(next("outer")?, "outer")?;
        keyword(next("loop")?, "loop")?;
        let mut corners = [Vector3::zeros(); 3];
        for corner in corners.iter_mut() {
            keyword(next("vertex")?, "vertex")?;
            for k in 0..3 {
                let (line, s) = next("a vertex coordinate")?;
                corner[k] = s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                    mesh_err(
                        line,
                        format!("coordinate {} of a vertex of facet {facet} is not a finite number: '{s}'", k + 1),
                    )
                })?;
            }
        }
        keyword(next("endloop")?, "endloop")?;
        keyword(next("endfacet")?, "endfacet")?;
        triangles.push(corners);
    }
    Ok(triangles)
}

/// Where on a triangle (corners 0, 1, 2) its closest point lies: inside the face, at a corner,
/// or on edge k, the edge from corner k to corner (k + 1) % 3.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TriFeature {
    /// Inside the face (not on an edge or a corner).
    Face,
    /// At corner k.
    Vertex(u8),
    /// On edge k (between its end corners).
    Edge(u8),
}

/// Closest point of triangle (a, b, c) to `p`, and where on the triangle it lies. The
/// Voronoi-region walk of Ericson, *Real-Time Collision Detection*, §5.1.5.
#[inline]
pub(crate) fn closest_point_on_triangle(
    p: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    c: &Vector3<f64>,
) -> (Vector3<f64>, TriFeature) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (*a, TriFeature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (*b, TriFeature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, TriFeature::Edge(0));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (*c, TriFeature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, TriFeature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, TriFeature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (a + ab * v + ac * w, TriFeature::Face)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_cases() {
        let a = Vector3::new(0.0, 0.0, 0.0);
        let b = Vector3::new(1.0, 0.0, 0.0);
        let c = Vector3::new(0.0, 1.0, 0.0);
        let (q, f) = closest_point_on_triangle(&Vector3::new(0.2, 0.2, 0.5), &a, &b, &c);
        assert!(f == TriFeature::Face && (q - Vector3::new(0.2, 0.2, 0.0)).norm() < 1e-15);
        let (q, f) = closest_point_on_triangle(&Vector3::new(-1.0, -1.0, 0.3), &a, &b, &c);
        assert!(f == TriFeature::Vertex(0) && q == a);
        let (q, f) = closest_point_on_triangle(&Vector3::new(2.0, -0.5, 0.0), &a, &b, &c);
        assert!(f == TriFeature::Vertex(1) && q == b);
        let (q, f) = closest_point_on_triangle(&Vector3::new(-0.5, 2.0, 0.0), &a, &b, &c);
        assert!(f == TriFeature::Vertex(2) && q == c);
        let (q, f) = closest_point_on_triangle(&Vector3::new(0.5, -2.0, 0.0), &a, &b, &c);
        assert!(f == TriFeature::Edge(0) && (q - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
        let (q, f) = closest_point_on_triangle(&Vector3::new(1.0, 1.0, 0.0), &a, &b, &c);
        assert!(f == TriFeature::Edge(1) && (q - Vector3::new(0.5, 0.5, 0.0)).norm() < 1e-15);
        let (q, f) = closest_point_on_triangle(&Vector3::new(-1.0, 0.5, 0.2), &a, &b, &c);
        assert!(f == TriFeature::Edge(2) && (q - Vector3::new(0.0, 0.5, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn stl_round_trips_and_regions() {
        let m = TriMesh::grid(2, 0.5, [0.0, 0.0], [1.0, 2.0], 3, 2);
        assert_eq!(m.triangles.len(), 12);
        for parsed in [
            TriMesh::from_stl_bytes(m.to_ascii_stl("plate").as_bytes()).unwrap(),
            TriMesh::from_stl_bytes(&m.to_binary_stl()).unwrap(),
        ] {
            assert_eq!(parsed.triangles.len(), 12);
            assert_eq!(parsed.vertices.len(), 12, "shared vertices are merged");
            let (region, count) = parsed.flat_regions().unwrap();
            assert_eq!(count, 1);
            assert!(region.iter().all(|&r| r == 0));
        }
        // two plates at different heights and a wall normal to x: three regions
        let mut corners = TriMesh::rectangle(2, 0.0, [0.0, 0.0], [1.0, 1.0]).corners();
        corners.extend(TriMesh::rectangle(2, 1.0, [0.0, 0.0], [1.0, 1.0]).corners());
        corners.extend(TriMesh::rectangle(0, 0.0, [0.0, 0.0], [1.0, 1.0]).corners());
        let (region, count) = TriMesh::from_corners(&corners).flat_regions().unwrap();
        assert_eq!(count, 3);
        assert_eq!(region, vec![0, 0, 1, 1, 2, 2]);
        assert!(TriMesh::from_stl_bytes(b"solid x\n vertex 1 2\n").is_err());
        // A file cut anywhere (here: after each line but the last) is refused, naming the end.
        let text = m.to_ascii_stl("plate");
        let lines: Vec<&str> = text.lines().collect();
        for cut in 1..lines.len() {
            let e = TriMesh::from_stl_bytes(lines[..cut].join("\n").as_bytes()).unwrap_err();
            assert!(e.to_string().contains("truncated"), "{cut}: {e}");
        }
        // A facet of zero area is numbered from 1 as in the reader's messages, with its
        // corners (before: "triangle 0 is degenerate").
        let flat = TriMesh::from_stl_bytes(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\nendloop\nendfacet\nendsolid x\n").unwrap();
        let e = flat.flat_regions().unwrap_err().to_string();
        assert!(e.contains("facet 1 of 1 is degenerate (zero area): corners (0e0, 0e0, 0e0), (1e0, 0e0, 0e0), (2e0, 0e0, 0e0) m"), "{e}");
        // A binary STL cut short or with bytes after its triangles: the message gives the
        // header's count, the size it implies and the file's.
        let binary = m.to_binary_stl();
        for bytes in [
            &binary[..binary.len() - 30],
            &[&binary[..], b"\xffjunk"].concat(),
        ] {
            let e = TriMesh::from_stl_bytes(bytes).unwrap_err().to_string();
            let expect = format!(
                "12 triangles, which take 84 + 50·12 = 684 bytes, but the file has {}",
                bytes.len()
            );
            assert!(e.contains(&expect), "{e}");
        }
        // An ASCII STL with a Latin-1 byte in its name (not UTF-8) reads as the same mesh.
        let ascii = m.to_ascii_stl("plate");
        let mut latin1 = ascii.replacen("plate", "pl?te", 1).into_bytes();
        let at = latin1.iter().position(|&b| b == b'?').unwrap();
        latin1[at] = 0xe4; // 'ä' in Latin-1
        assert!(std::str::from_utf8(&latin1).is_err());
        assert_eq!(
            TriMesh::from_stl_bytes(&latin1).unwrap(),
            TriMesh::from_stl_bytes(ascii.as_bytes()).unwrap()
        );
        // ... and one that is broken as well says what each reading found.
        let broken = [&latin1[..latin1.len() / 2], b"\n"].concat();
        let e = TriMesh::from_stl_bytes(&broken).unwrap_err().to_string();
        assert!(
            e.contains("as ASCII STL") && e.contains("as binary STL"),
            "{e}"
        );
    }
}
