//! `fix insert/stream` with LIGGGHTS 3.8's statistics (not its random numbers;
//! docs/deck-insert.md, "insert/stream").
//!
//! The insertion face (a planar `fix mesh/surface`) is extruded against the insertion velocity
//! v by the extrusion length L; its normal n is flipped so that v·n > 0. With `extrude_length`
//! the insertion interval is ⌊L/(|v_n|·Δt)⌋ steps, v_n = (v·n)·n; with `insert_every` N,
//! L = N·Δt·|v_n|. Each insertion (the step after the fix is defined, or `start`, then every
//! interval, until the total is reached) inserts ⌊R·N·Δt + U⌋ particles (R the rate in
//! particles per second, `massrate` divided by the distribution's expected mass; U uniform,
//! LIGGGHTS' "varies by 1"), split over the templates as `insert/pack` does. Each is placed at
//! a uniform random point of the face (triangles by area), moved upstream by U·L + r
//! (`overlapcheck yes`) or U·(L − 2r) + r (`no`), and, with `overlapcheck yes`, rejected when
//! it overlaps a particle or another waiting one (at most `maxattempt`·n tries).
//!
//! LIGGGHTS moves the new particles at v_n, with no force acting on them, until they reach the
//! face (their release step, ⌊depth/(|v_n|·Δt)⌋ steps after insertion), and there gives them
//! their velocity v (`vel constant|uniform|gaussian`). mcdem keeps them waiting outside the
//! engine for that time and adds them at their release step where they then are, with v: the
//! same trajectories. Differences: LIGGGHTS counts waiting particles in `atoms` and dumps them,
//! and they can touch particles near the face; mcdem's counts and dumps have them from their
//! release on. On `unfix` the waiting particles are released where they are with v_n, as
//! LIGGGHTS leaves them (velocity v_n, integrated from then on).

use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::deck::command::*;
use crate::engine::ParticleSpec;
use crate::pack::insert::SphereGrid;

use super::insert::{normal, printf_e, seeded, Fill};
use super::state::*;

/// LIGGGHTS' FIX_INSERT_STREAM_TINY, against round-off in the step counts.
const TINY: f64 = 1e-12;

/// A particle inserted but not yet released.
#[derive(Clone, Debug)]
pub(super) struct Waiting {
    spec: ParticleSpec,
    density: f64,
    /// Where it was inserted, m, and at which step (negative after a `reset_timestep` to a
    /// smaller step).
    origin: Vector3<f64>,
    inserted: i64,
    /// The step at which it reaches the face.
    release: i64,
}

/// `insert/stream` between insertions.
pub(crate) struct StreamState {
    spec: InsertStream,
    mask: u32,
    /// The first insertion step and the steps between insertions.
    first: u64,
    every: u64,
    /// Extrusion length L, m.
    extrude: f64,
    /// The face normal along the velocity (v·n > 0) and v_n = (v·n) n.
    normal: Vector3<f64>,
    v_normal: Vector3<f64>,
    /// A point of the face.
    p_ref: Vector3<f64>,
    /// The face's triangles and their cumulative areas.
    triangles: Vec<[Vector3<f64>; 3]>,
    cumulative: Vec<f64>,
    /// Particles per insertion (fractional).
    per_insert: f64,
    /// The total to insert (`None`: unlimited).
    total: Option<u64>,
    waiting: Vec<Waiting>,
    rng: ChaCha8Rng,
    /// Particles and mass inserted so far.
    pub(crate) inserted: u64,
    pub(crate) mass: f64,
}

fn mean_velocity(v: &InsertVelocity) -> [f64; 3] {
    match v {
        InsertVelocity::Constant(m)
        | InsertVelocity::Uniform(m, _)
        | InsertVelocity::Gaussian(m, _) => *m,
    }
}

impl State {
    /// The state of a new `insert/stream` fix.
    pub(super) fn stream_kind(&self, p: &InsertStream, mask: u32) -> Result<Fill, String> {
        let dist = match self.fill(&p.common.distribution) {
            Some(Fill::Distribution(d)) => d,
            _ => {
                return Err(format!(
                    "no fix particledistribution/discrete '{}' (distributiontemplate)",
                    p.common.distribution
                ))
            }
        };
        let face = self.mesh(&p.face).ok_or_else(|| {
            format!(
                "insertion_face '{}': no fix mesh/surface with this ID",
                p.face
            )
        })?;
        let triangles = face.mesh.corners();
        let Some(first_tri) = triangles.first() else {
            return Err(format!("insertion_face '{}' has no triangles", p.face));
        };
        let n0 = (first_tri[1] - first_tri[0]).cross(&(first_tri[2] - first_tri[0]));
        if n0.norm() == 0.0 {
            return Err(format!(
                "insertion_face '{}': triangle 0 is degenerate",
                p.face
            ));
        }
        let mut n = n0.normalize();
        let p_ref = first_tri[0];
        let size = triangles
            .iter()
            .flatten()
            .map(|x| (x - p_ref).norm())
            .fold(0.0, f64::max);
        let planar = triangles
            .iter()
            .flatten()
            .all(|x| ((x - p_ref).dot(&n)).abs() <= 1e-9 * size.max(1e-300));
        if !planar {
            return Err(format!(
                "insertion_face '{}' is not planar (LIGGGHTS: command requires a planar face for insertion)",
                p.face
            ));
        }
        let v = Vector3::from(mean_velocity(&p.common.velocity));
        if v.dot(&n) < 0.0 {
            n = -n;
        }
        let vn = v.dot(&n);
        if vn <= 0.0 {
            return Err("the insertion velocity has no component along the face normal (LIGGGHTS: insertion velocity projected on face normal is zero)".into());
        }
        let v_normal = n * vn;
        let dt = self.dt;
        if dt.is_nan() || dt <= 0.0 {
            return Err("the time step must be set before fix insert/stream".into());
        }
        let r_max = dist.max_radius();
        let (every, extrude) = match (p.insert_every, p.extrude_length) {
            (None, Some(l)) => {
                if l < 3.0 * r_max && p.common.overlapcheck {
                    return Err(format!(
                        "'extrude_length' is too small ({l:e} m; at least 3 times the largest radius, {:e} m)",
                        3.0 * r_max
                    ));
                }
                let every = ((l + TINY) / (dt * vn)) as u64;
                if every == 0 {
                    return Err("insertion velocity too high or extrude_length too low".into());
                }
                (every, l)
            }
            (Some(e), None) => {
                let l = e as f64 * dt * vn;
                if l < 2.0 * r_max {
                    return Err(format!("'insert_every' or 'vel' is too small, or (bounding) radius of inserted particles too large (the extrusion {l:e} m is under twice the largest radius)"));
                }
                (e, l)
            }
            _ => unreachable!("checked by the parser"),
        };
        let mass_expect = dist.mass_expect();
        let rate = match p.rate {
            StreamRate::Particles(r) => r,
            StreamRate::Mass(m) => m / mass_expect,
        };
        let total = match p.total {
            StreamTotal::Particles(n) => Some(n),
            StreamTotal::Mass(m) => Some(((m + TINY) / mass_expect) as u64),
            StreamTotal::Unlimited => None,
        };
        let mut cumulative = Vec::with_capacity(triangles.len());
        let mut area = 0.0;
        for [a, b, c] in &triangles {
            area += 0.5 * (b - a).cross(&(c - a)).norm();
            cumulative.push(area);
        }
        let step = self.step();
        Ok(Fill::Stream(Box::new(StreamState {
            spec: p.clone(),
            mask,
            first: p.common.start.unwrap_or(step + 1).max(step + 1),
            every,
            extrude,
            normal: n,
            v_normal,
            p_ref,
            triangles,
            cumulative,
            per_insert: rate * every as f64 * dt,
            total,
            waiting: Vec::new(),
            rng: seeded(p.common.seed),
            inserted: 0,
            mass: 0.0,
        })))
    }

    /// Before step `next`: the insertion due at it (if any), then the particles that reach the
    /// face. Returns the lines to print.
    pub(super) fn stream_before_step(
        &mut self,
        k: usize,
        next: u64,
    ) -> Result<Vec<String>, String> {
        let id = self.fixes[k].id.clone();
        let FixKind::Fill(f) = &mut self.fixes[k].kind else {
            unreachable!()
        };
        let Fill::Stream(st) = &mut **f else {
            unreachable!()
        };
        let due = next >= st.first && (next - st.first) % st.every == 0;
        let remaining = st.total.map_or(u64::MAX, |t| t.saturating_sub(st.inserted));
        let mut lines = Vec::new();
        if due && remaining > 0 {
            let u: f64 = st.rng.gen();
            let wanted = ((st.per_insert + u).floor() as u64).min(remaining);
            let dist_id = st.spec.common.distribution.clone();
            let mask = st.mask;
            let dist_k = self
                .fixes
                .iter()
                .position(|f| {
                    f.id == dist_id
                        && matches!(&f.kind, FixKind::Fill(x) if matches!(&**x, Fill::Distribution(_)))
                })
                .ok_or_else(|| format!("the distribution '{dist_id}' was removed"))?;
            let FixKind::Fill(dk) = &mut self.fixes[dist_k].kind else {
                unreachable!()
            };
            let Fill::Distribution(dist) = &mut **dk else {
                unreachable!()
            };
            let draws = dist.draws(wanted, mask)?;
            let placed = self.stream_place(k, &draws, next)?;
            let FixKind::Fill(f) = &mut self.fixes[k].kind else {
                unreachable!()
            };
            let Fill::Stream(st) = &mut **f else {
                unreachable!()
            };
            let mass: f64 = placed.iter().map(|w| w.spec.mass).sum();
            st.inserted += placed.len() as u64;
            st.mass += mass;
            if (placed.len() as u64) < wanted {
                lines.push(format!(
                    "WARNING: Particle insertion: Less insertions than requested ({} of {wanted}; fix insert/stream {id}, maxattempt {})",
                    placed.len(),
                    st.spec.common.maxattempt
                ));
            }
            if st.spec.common.verbose {
                lines.push(format!(
                    "INFO: Particle insertion {id}: inserted {} particle templates (mass {}) at step {next}\n - a total of {} particle templates (mass {}) inserted so far.",
                    placed.len(),
                    printf_e(mass),
                    st.inserted,
                    printf_e(st.mass)
                ));
            }
            st.waiting.extend(placed);
        }
        self.stream_release(k, |w| w.release <= next as i64, next)?;
        Ok(lines)
    }

    /// Before step `next`: add the waiting particles that `ready` selects to the simulation,
    /// where their ballistic motion at v_n has taken them in the steps since their insertion,
    /// with their velocity, or with v_n when they have not reached their release step (an
    /// `unfix`).
    pub(super) fn stream_release(
        &mut self,
        k: usize,
        ready: impl Fn(&Waiting) -> bool,
        next: u64,
    ) -> Result<(), String> {
        let FixKind::Fill(f) = &mut self.fixes[k].kind else {
            return Ok(());
        };
        let Fill::Stream(st) = &mut **f else {
            return Ok(());
        };
        let dt = self.dt;
        let v_normal = st.v_normal;
        let (go, stay): (Vec<Waiting>, Vec<Waiting>) = std::mem::take(&mut st.waiting)
            .into_iter()
            .partition(&ready);
        st.waiting = stay;
        let first_id = self.parts().id.iter().cloned().max().unwrap_or(0) + 1;
        for (id, w) in (first_id..).zip(go) {
            let moved = (next as i64).min(w.release) - w.inserted;
            let mut spec = w.spec;
            spec.id = id;
            spec.position = w.origin + v_normal * (moved.max(0) as f64 * dt);
            if (next as i64) < w.release {
                spec.velocity = v_normal;
            }
            self.add_particle(&spec, w.density)?;
        }
        Ok(())
    }

    /// Positions, velocities and release steps for the draws of one insertion at step `step`.
    fn stream_place(
        &mut self,
        k: usize,
        draws: &[super::insert::Draw],
        step: u64,
    ) -> Result<Vec<Waiting>, String> {
        let b = self
            .box_spec
            .ok_or("insert/stream needs the simulation box")?;
        let periodic = [0, 1, 2].map(|d| self.boundary[d][0] == BoundaryKind::Periodic);
        let dt = self.dt;
        let r_old = self.parts().radius.iter().cloned().fold(0.0, f64::max);
        let r_new = draws.iter().map(|d| d.radius).fold(0.0, f64::max);
        let FixKind::Fill(f) = &mut self.fixes[k].kind else {
            unreachable!()
        };
        let Fill::Stream(st) = &mut **f else {
            unreachable!()
        };
        let spec = st.spec.clone();
        let mut grid = SphereGrid::new(b.lo.into(), b.hi.into(), r_new.max(r_old), periodic);
        if spec.common.overlapcheck {
            let reach = st.extrude + 3.0 * r_new.max(r_old);
            let p = match &self.sim {
                Some(s) => &s.particles,
                None => &self.particles,
            };
            for i in 0..p.len() {
                let depth = (st.p_ref - p.position[i]).dot(&st.normal);
                if depth > -reach && depth < reach {
                    grid.insert(p.position[i], p.radius[i]);
                }
            }
            for w in &st.waiting {
                let x = w.origin + st.v_normal * ((step as i64 - w.inserted) as f64 * dt);
                grid.insert(x, w.spec.radius);
            }
        }
        let total_area = *st.cumulative.last().unwrap_or(&0.0);
        let max_tries = (draws.len() as u64).saturating_mul(spec.common.maxattempt);
        let mut tries = 0u64;
        let mut out = Vec::with_capacity(draws.len());
        let vn = st.v_normal.norm();
        'particles: for d in draws {
            let r = d.radius;
            while tries < max_tries {
                tries += 1;
                // a uniform point of the face: a triangle by area, then barycentric
                let a = st.rng.gen::<f64>() * total_area;
                let t = st
                    .cumulative
                    .partition_point(|&c| c < a)
                    .min(st.triangles.len() - 1);
                let [p0, p1, p2] = st.triangles[t];
                let (mut s1, mut s2): (f64, f64) = (st.rng.gen(), st.rng.gen());
                if s1 + s2 > 1.0 {
                    s1 = 1.0 - s1;
                    s2 = 1.0 - s2;
                }
                let on_face = p0 + (p1 - p0) * s1 + (p2 - p0) * s2;
                let u: f64 = st.rng.gen();
                let depth = if spec.common.overlapcheck {
                    u * st.extrude + r
                } else {
                    u * (st.extrude - 2.0 * r) + r
                };
                let x = on_face - st.normal * depth;
                let inside = (0..3).all(|d| periodic[d] || (x[d] >= b.lo[d] && x[d] <= b.hi[d]));
                if !inside {
                    continue;
                }
                if spec.common.overlapcheck {
                    if (0..3).any(|d| !periodic[d] && (x[d] - b.lo[d] < r || b.hi[d] - x[d] < r)) {
                        continue;
                    }
                    if grid.overlaps(&x, r) {
                        continue;
                    }
                    grid.insert(x, r);
                }
                let v = match spec.common.velocity {
                    InsertVelocity::Constant(v) => v,
                    InsertVelocity::Uniform(v, a) => {
                        std::array::from_fn(|k| v[k] + a[k] * (2.0 * st.rng.gen::<f64>() - 1.0))
                    }
                    InsertVelocity::Gaussian(v, sd) => {
                        std::array::from_fn(|k| v[k] + sd[k] * normal(&mut st.rng))
                    }
                };
                let dist_normal = (st.p_ref - x).dot(&st.normal);
                let n_steps = ((dist_normal + TINY) / (vn * dt)).max(0.0) as u64;
                out.push(Waiting {
                    spec: ParticleSpec {
                        id: 0,
                        atom_type: d.atom_type as u32,
                        group: d.mask,
                        radius: r,
                        mass: crate::engine::sphere_mass(r, d.density),
                        position: x,
                        velocity: Vector3::from(v),
                        omega: Vector3::from(spec.common.omega),
                    },
                    density: d.density,
                    origin: x,
                    inserted: step as i64,
                    release: (step + n_steps) as i64,
                });
                continue 'particles;
            }
            break;
        }
        Ok(out)
    }
}

impl StreamState {
    /// What a restart file keeps of this fix (deck/restart.rs).
    pub(super) fn save(&self, id: &str) -> crate::deck::restart::StreamSave {
        use crate::deck::restart::{StreamSave, WaitingSave};
        let seed: String = self
            .rng
            .get_seed()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        StreamSave {
            id: id.to_string(),
            first: self.first as i64,
            inserted: self.inserted,
            mass: self.mass,
            rng_seed: seed,
            rng_word: self.rng.get_word_pos(),
            waiting: self
                .waiting
                .iter()
                .map(|w| WaitingSave {
                    inserted: w.inserted,
                    release: w.release,
                    atom_type: w.spec.atom_type,
                    group: w.spec.group,
                    radius: w.spec.radius,
                    mass: w.spec.mass,
                    density: w.density,
                    origin: w.origin.into(),
                    velocity: w.spec.velocity.into(),
                    omega: w.spec.omega.into(),
                })
                .collect(),
        }
    }

    /// Continue from a restart file's state: the counts, the schedule, the random generator
    /// and the waiting particles (LIGGGHTS' FixInsert restart: ninserted, massinserted, the
    /// insertion steps, the generator; its waiting particles are atoms of the restart file).
    pub(super) fn restore(&mut self, r: &crate::deck::restart::StreamSave) -> Result<(), String> {
        let bytes: Vec<u8> = (0..r.rng_seed.len() / 2)
            .filter_map(|i| u8::from_str_radix(r.rng_seed.get(2 * i..2 * i + 2)?, 16).ok())
            .collect();
        let seed: [u8; 32] = bytes.try_into().map_err(|_| {
            format!(
                "restart file: the random seed of fix '{}' is not 32 hex bytes",
                r.id
            )
        })?;
        use rand::SeedableRng as _;
        self.rng = ChaCha8Rng::from_seed(seed);
        self.rng.set_word_pos(r.rng_word);
        self.first = phase(r.first, self.every);
        self.inserted = r.inserted;
        self.mass = r.mass;
        self.waiting = r
            .waiting
            .iter()
            .map(|w| Waiting {
                spec: ParticleSpec {
                    id: 0,
                    atom_type: w.atom_type,
                    group: w.group,
                    radius: w.radius,
                    mass: w.mass,
                    position: Vector3::from(w.origin),
                    velocity: Vector3::from(w.velocity),
                    omega: Vector3::from(w.omega),
                },
                density: w.density,
                origin: Vector3::from(w.origin),
                inserted: w.inserted,
                release: w.release,
            })
            .collect();
        Ok(())
    }

    /// `reset_timestep`: the schedule and the waiting particles' steps move by `delta` (as
    /// LIGGGHTS' FixInsertStream::reset_timestep shifts its insertion and release steps).
    pub(super) fn shift_steps(&mut self, delta: i64) {
        self.first = phase(self.first as i64 + delta, self.every);
        for w in &mut self.waiting {
            w.inserted += delta;
            w.release += delta;
        }
    }
}

/// An insertion schedule's first step after a shift: itself when not negative, else the first
/// step ≥ 0 of the same phase modulo `every` (the insertions due from then on are the same).
pub(super) fn phase(first: i64, every: u64) -> u64 {
    if first >= 0 {
        first as u64
    } else {
        first.rem_euclid(every.max(1) as i64) as u64
    }
}
