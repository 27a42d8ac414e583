//! Contacts where a mesh's flat regions meet (src/engine/seams.rs): a sphere touching a convex
//! edge or vertex feels one contact, however many regions meet there; over a face next to a
//! convex edge, that face's contact alone; in a concave valley, one contact per face it touches,
//! and over a face next to a concave crease the crease's contact too. Checked against the
//! Hertz force of the overlap δ = R − distance, which a single contact must give exactly.
//! Before the seam rule a sphere on a pyramid's apex felt four contacts and one on a roof's
//! ridge two (the LIGGGHTS example movingMeshGran's bucket pushed its first particle three
//! times as hard as in LIGGGHTS).

mod engine_support;

use engine_support::*;
use mcdem::engine::{SeamRule, TriMesh, GROUP_ALL};
use nalgebra::Vector3;

/// Elastic Hertz force of one sphere–wall contact with overlap δ (wall law of `hertz_laws`).
fn hertz(delta: f64) -> f64 {
    let (p, w) = (particle_material(), wall_material());
    let e_star = 1.0
        / ((1.0 - p.poissons_ratio.powi(2)) / p.youngs_modulus
            + (1.0 - w.poissons_ratio.powi(2)) / w.youngs_modulus);
    4.0 / 3.0 * e_star * (R * delta).sqrt() * delta
}

/// The force on a resting sphere at `x` from `mesh`, and the mesh's contact count.
fn touch(mesh: &TriMesh, x: Vector3<f64>) -> (Vector3<f64>, usize) {
    touch_by(mesh, x, SeamRule::Once)
}

/// [`touch`] with the seam rule `rule`.
fn touch_by(mesh: &TriMesh, x: Vector3<f64>, rule: SeamRule) -> (Vector3<f64>, usize) {
    let mut sim = simulation(
        domain([-1e-3; 3], [1e-3; 3], [false; 3]),
        hertz_laws(0.5, 0.5, 0.5, 0.5),
        1e-8,
        1e-5,
    );
    sim.set_seam_rule(rule);
    let h = sim.add_mesh(mesh, 2, GROUP_ALL).unwrap();
    sim.add_particle(&sphere(1, R, [x.x, x.y, x.z], [0.0; 3]))
        .unwrap();
    sim.setup().unwrap();
    let f = sim.particles.force[0];
    assert!((sim.mesh_force(h) + f).norm() <= 1e-12 * f.norm().max(1.0));
    (f, sim.mesh_contact_count(h))
}

fn assert_force(f: Vector3<f64>, want: Vector3<f64>, what: &str) {
    assert!(
        (f - want).norm() <= 1e-9 * want.norm(),
        "{what}: {f:?} against {want:?}"
    );
}

/// A square pyramid's mantle, apex (0, 0, `h`) over the base square of half side `s`: four
/// regions meeting at the apex, neighbours at convex edges.
fn pyramid(s: f64, h: f64) -> TriMesh {
    let apex = Vector3::new(0.0, 0.0, h);
    let base = [[s, -s], [s, s], [-s, s], [-s, -s]].map(|[x, y]| Vector3::new(x, y, 0.0));
    let corners: Vec<[Vector3<f64>; 3]> =
        (0..4).map(|k| [base[k], base[(k + 1) % 4], apex]).collect();
    TriMesh::from_corners(&corners)
}

/// Two rectangles meeting along the y axis at height 0, sloping down (`fold` < 0: a roof,
/// convex from above) or up (`fold` > 0: a valley) by `fold` per unit of |x|.
fn fold(half: f64, fold: f64) -> TriMesh {
    let p = |x: f64, y: f64| Vector3::new(x, y, fold * x.abs());
    let (l, r) = (-half, half);
    TriMesh::from_corners(&[
        [p(l, l), p(0.0, l), p(0.0, r)],
        [p(l, l), p(0.0, r), p(l, r)],
        [p(0.0, l), p(r, l), p(r, r)],
        [p(0.0, l), p(r, r), p(0.0, r)],
    ])
}

#[test]
fn a_sphere_on_a_pyramid_apex_feels_one_contact() {
    let delta = 0.2 * R;
    let (f, n) = touch(
        &pyramid(5e-4, 5e-4),
        Vector3::new(0.0, 0.0, 5e-4 + R - delta),
    );
    assert_eq!(n, 1, "contacts at the apex");
    assert_force(f, Vector3::new(0.0, 0.0, hertz(delta)), "apex");
}

#[test]
fn a_sphere_on_a_ridge_feels_one_contact() {
    let delta = 0.1 * R;
    // over the ridge, outside both faces' prisms (slopes of 1: the faces bend away by 45°)
    let (f, n) = touch(&fold(5e-4, -1.0), Vector3::new(0.0, 1e-5, R - delta));
    assert_eq!(n, 1, "contacts on the ridge");
    assert_force(f, Vector3::new(0.0, 0.0, hertz(delta)), "ridge");
}

/// A centre over the right face of `fold(5e-4, slope)` (`slope` < 0: a roof, > 0: a valley),
/// 0.3 R from the fold with overlap 0.15 R into that face, whose left face's closest point is
/// the fold (within reach); the right face's normal.
fn near_the_fold(slope: f64) -> (Vector3<f64>, Vector3<f64>) {
    let n_right = Vector3::new(-slope, 0.0, 1.0).normalize();
    let foot = Vector3::new(0.3 * R, 0.0, slope * 0.3 * R);
    let x = foot + n_right * (R - 0.15 * R);
    let to_fold = Vector3::new(x.x, 0.0, x.z);
    assert!(to_fold.norm() < R, "the fold is within reach of the sphere");
    (x, n_right)
}

#[test]
fn over_a_face_near_a_ridge_only_the_face_counts() {
    // a gentle roof (slope 0.05)
    let mesh = fold(5e-4, -0.05);
    let (x, n_right) = near_the_fold(-0.05);
    let (f, n) = touch(&mesh, x);
    assert_eq!(n, 1, "contacts over the face");
    assert_force(f, n_right * hertz(0.15 * R), "face near the ridge");
}

#[test]
fn by_liggghts_rule_a_seam_counts_in_its_owners_region_only() {
    // fold's shared edge belongs to triangles 0 (left) and 3 (right): LIGGGHTS gives it to
    // the higher-numbered, the right face. Over the right face the left face's contact at the
    // fold goes; over the left face (the mirror image) the right face's contact at the fold
    // counts next to the face contact, at a ridge as at a crease.
    for slope in [-0.05, 0.05] {
        let mesh = fold(5e-4, slope);
        let (x, n_right) = near_the_fold(slope);
        let (f, n) = touch_by(&mesh, x, SeamRule::Liggghts);
        assert_eq!(n, 1, "slope {slope}: over the right face");
        assert_force(f, n_right * hertz(0.15 * R), "right face");
        let mirror = Vector3::new(-x.x, x.y, x.z);
        let (f, n) = touch_by(&mesh, mirror, SeamRule::Liggghts);
        assert_eq!(n, 2, "slope {slope}: over the left face");
        let n_left = Vector3::new(-n_right.x, 0.0, n_right.z);
        let to_fold = Vector3::new(mirror.x, 0.0, mirror.z);
        let want = n_left * hertz(0.15 * R) + to_fold.normalize() * hertz(R - to_fold.norm());
        assert_force(f, want, "left face and the fold");
    }
    // on the apex and on the ridge: one contact, as by the default rule
    let delta = 0.2 * R;
    let x = Vector3::new(0.0, 0.0, 5e-4 + R - delta);
    let (f, n) = touch_by(&pyramid(5e-4, 5e-4), x, SeamRule::Liggghts);
    assert_eq!(n, 1, "contacts at the apex");
    assert_force(f, Vector3::new(0.0, 0.0, hertz(delta)), "apex");
    let x = Vector3::new(0.0, 1e-5, R - 0.1 * R);
    let (f, n) = touch_by(&fold(5e-4, -1.0), x, SeamRule::Liggghts);
    assert_eq!(n, 1, "contacts on the ridge");
    assert_force(f, Vector3::new(0.0, 0.0, hertz(0.1 * R)), "ridge");
}

#[test]
fn in_a_valley_both_faces_count() {
    // a valley of slope 1 (a right angle): a centre on the axis touches both faces
    let delta = 0.1 * R;
    let d = R - delta;
    let (f, n) = touch(&fold(5e-4, 1.0), Vector3::new(0.0, 0.0, d * 2f64.sqrt()));
    assert_eq!(n, 2, "contacts in the valley");
    // the two normals (∓1, 0, 1)/√2 add up along z
    assert_force(
        f,
        Vector3::new(0.0, 0.0, 2.0 * hertz(delta) / 2f64.sqrt()),
        "valley",
    );
}

#[test]
fn over_a_face_near_a_crease_the_crease_counts_too() {
    // a gentle valley (slope 0.05): the left face's closest point is the crease, and the
    // sphere reaches into the left face there
    let mesh = fold(5e-4, 0.05);
    let (x, n_right) = near_the_fold(0.05);
    let to_crease = Vector3::new(x.x, 0.0, x.z);
    let (f, n) = touch(&mesh, x);
    assert_eq!(n, 2, "contacts over the face next to the crease");
    let want = n_right * hertz(0.15 * R) + to_crease.normalize() * hertz(R - to_crease.norm());
    assert_force(f, want, "face next to a crease");
}
