//! [`LANES`] (eight) particle–particle contacts of one law evaluated together, for engines that
//! can batch their contacts (the `mcdem run` pair loop).
//!
//! This is [`PairLaw::evaluate_with_constants`] for the default options (with or without CDT
//! rolling friction), for the hysteretic law and for its elastic limit k2 = k1 (`model hertz`,
//! with LIGGGHTS `hertz` arithmetic as in the scalar law), written on `[f64; LANES]` lanes: the same operations in the same order, so
//! that the compiler can map each one to vector instructions and every lane's result equals the
//! scalar law's bit for bit (`tests/law_lanes.rs` checks it on random contacts). Branches become
//! selections: both sides are computed and each lane keeps its own.
//!
//! Why eight: the law is a long chain of dependent operations (square roots and divisions among
//! them), so one 256-bit vector of four contacts leaves the processor waiting on latency; eight
//! lanes are two independent vectors per operation, which it overlaps. `cargo bench --bench
//! contact` (AVX2): 16.9–18.5 ns per contact with four lanes, 13.2 with eight. In `mcdem run`
//! the law is a smaller part and code layout alone moves the time by about 5 %: the
//! `bench/engines.sh` deck took 0.454–0.474 s with four lanes and 0.436–0.464 s with eight over
//! three builds; sixteen lanes run out of registers (0.567 s).
//!
//! Rare paths are not duplicated here: a lane that reaches the adhesive reset, has an overlap
//! outside the law's range (or no overlap), or gives a non-finite result is marked in
//! [`LaneOutput::scalar`], and the caller evaluates that contact with the scalar law instead
//! (which then also reports the error). Its outputs in the lane are meaningless.

use std::ops::{Add, Div, Mul, Neg, Not, Sub};

use nalgebra::Vector3;

use super::contact::ContactHistory;
use super::damping::SQRT_FIVE_SIXTHS;
use super::pair::{ContactConstants, PairKind, PairLaw};
use super::params::{Options, Rolling};

/// Number of contacts evaluated together.
pub const LANES: usize = 8;

/// One `f64` per lane (aligned for 256-bit loads).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(64))]
pub struct LaneF64(pub [f64; LANES]);

/// One mask per lane: all bits set (true) or none, the form vector comparisons give, so that a
/// selection is a bitwise blend.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C, align(64))]
pub struct LaneMask(pub [u64; LANES]);

const TRUE: u64 = u64::MAX;

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for LaneF64 {
            type Output = LaneF64;
            #[inline(always)]
            fn $method(self, o: LaneF64) -> LaneF64 {
                let (a, b) = (self.0, o.0);
                LaneF64(std::array::from_fn(|k| a[k] $op b[k]))
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

macro_rules! compare {
    ($method:ident, $op:tt, $doc:literal) => {
        #[doc = $doc]
        #[inline(always)]
        pub fn $method(self, o: LaneF64) -> LaneMask {
            let (a, b) = (self.0, o.0);
            let m = |x: bool| if x { TRUE } else { 0 };
            LaneMask(std::array::from_fn(|k| m(a[k] $op b[k])))
        }
    };
}

impl Neg for LaneF64 {
    type Output = LaneF64;
    #[inline(always)]
    fn neg(self) -> LaneF64 {
        let a = self.0;
        LaneF64(std::array::from_fn(|k| -a[k]))
    }
}

impl LaneF64 {
    /// All lanes set to `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> LaneF64 {
        LaneF64([x; LANES])
    }
    /// Square root of each lane.
    #[inline(always)]
    pub fn sqrt(self) -> LaneF64 {
        let a = self.0;
        LaneF64(std::array::from_fn(|k| a[k].sqrt()))
    }
    /// Absolute value of each lane.
    #[inline(always)]
    pub fn abs(self) -> LaneF64 {
        let a = self.0;
        LaneF64(std::array::from_fn(|k| a[k].abs()))
    }
    /// Lanes that are neither NaN nor infinite.
    #[inline(always)]
    pub fn finite(self) -> LaneMask {
        self.abs().lt(LaneF64::splat(f64::INFINITY))
    }
    compare!(lt, <, "Lanes where `self` < `o` (unset where either is NaN).");
    compare!(le, <=, "Lanes where `self` ≤ `o` (unset where either is NaN).");
    compare!(gt, >, "Lanes where `self` > `o` (unset where either is NaN).");
    compare!(ge, >=, "Lanes where `self` ≥ `o` (unset where either is NaN).");
    compare!(eq, ==, "Lanes where `self` = `o` (unset where either is NaN).");
    compare!(ne, !=, "Lanes where `self` ≠ `o` (set where either is NaN).");
}

impl LaneMask {
    /// Whether lane `l` is set.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> bool {
        self.0[l] != 0
    }
    /// Whether every lane is set.
    #[inline(always)]
    pub fn all(&self) -> bool {
        self.0.iter().fold(TRUE, |acc, &m| acc & m) == TRUE
    }
    /// `a` where the lane is set, else `b`.
    #[inline(always)]
    pub fn select(self, a: LaneF64, b: LaneF64) -> LaneF64 {
        let (m, a, b) = (self.0, a.0, b.0);
        let pick = |k: usize| f64::from_bits((m[k] & a[k].to_bits()) | (!m[k] & b[k].to_bits()));
        LaneF64(std::array::from_fn(pick))
    }
    /// [`LaneMask::select`] for each component.
    #[inline(always)]
    pub fn select3(self, a: LaneVec3, b: LaneVec3) -> LaneVec3 {
        LaneVec3 {
            x: self.select(a.x, b.x),
            y: self.select(a.y, b.y),
            z: self.select(a.z, b.z),
        }
    }
    /// `a` where the lane is set, else `b` (masks).
    #[inline(always)]
    fn select_mask(self, a: LaneMask, b: LaneMask) -> LaneMask {
        let (m, a, b) = (self.0, a.0, b.0);
        let pick = |k: usize| (m[k] & a[k]) | (!m[k] & b[k]);
        LaneMask(std::array::from_fn(pick))
    }
    /// Lanes set in both `self` and `o`.
    #[inline(always)]
    pub fn and(self, o: LaneMask) -> LaneMask {
        let (a, b) = (self.0, o.0);
        LaneMask(std::array::from_fn(|k| a[k] & b[k]))
    }
    /// Lanes set in `self` or `o` (or both).
    #[inline(always)]
    pub fn or(self, o: LaneMask) -> LaneMask {
        let (a, b) = (self.0, o.0);
        LaneMask(std::array::from_fn(|k| a[k] | b[k]))
    }
}

impl Not for LaneMask {
    type Output = LaneMask;
    #[inline(always)]
    fn not(self) -> LaneMask {
        let a = self.0;
        LaneMask(std::array::from_fn(|k| !a[k]))
    }
}

/// One three-vector per lane (components as lanes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LaneVec3 {
    /// x components.
    pub x: LaneF64,
    /// y components.
    pub y: LaneF64,
    /// z components.
    pub z: LaneF64,
}

impl LaneVec3 {
    /// Lane `l` of the vector.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vector3<f64> {
        Vector3::new(self.x.0[l], self.y.0[l], self.z.0[l])
    }
    /// Set lane `l` to `v`.
    #[inline(always)]
    pub fn set_lane(&mut self, l: usize, v: &Vector3<f64>) {
        self.x.0[l] = v.x;
        self.y.0[l] = v.y;
        self.z.0[l] = v.z;
    }
    /// a·b as nalgebra computes it for three-vectors: (a_x b_x + a_y b_y) + a_z b_z.
    #[inline(always)]
    pub fn dot(&self, o: &LaneVec3) -> LaneF64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// a × b as nalgebra computes it.
    #[inline(always)]
    pub fn cross(&self, o: &LaneVec3) -> LaneVec3 {
        LaneVec3 {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }
    /// Each component times `s`.
    #[inline(always)]
    pub fn scale(&self, s: LaneF64) -> LaneVec3 {
        LaneVec3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    /// a + b.
    #[inline(always)]
    pub fn plus(&self, o: &LaneVec3) -> LaneVec3 {
        LaneVec3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    /// a − b.
    #[inline(always)]
    pub fn minus(&self, o: &LaneVec3) -> LaneVec3 {
        LaneVec3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

/// The per-contact constants ([`ContactConstants`]) the lanes read, one contact per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LaneConstants {
    /// R*, m (see [`ContactConstants::effective_radius`]).
    pub effective_radius: LaneF64,
    /// √R*, m^½.
    pub sqrt_effective_radius: LaneF64,
    /// m*, kg.
    pub effective_mass: LaneF64,
    /// k1, N·m^-n.
    pub loading_stiffness: LaneF64,
    /// k2, the ceiling of k2*, N·m^-n.
    pub unloading_stiffness_max: LaneF64,
    /// kc, N·m^-n.
    pub adhesion_stiffness: LaneF64,
    /// δ*_max, m; infinite when the law cannot saturate.
    pub saturation_overlap: LaneF64,
    /// (δ*_max)ⁿ, m^n; infinite when the law cannot saturate.
    pub saturation_power: LaneF64,
    /// (k2 − k1)/δ*_max, N·m^-(n+1); 0 when the law cannot saturate.
    pub unloading_slope: LaneF64,
}

/// [`LANES`] contacts' kinematics, constants and stored history (fields as in
/// [`super::ContactInput`], [`ContactConstants`] and [`ContactHistory`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LaneInput {
    /// Unit normal from j towards i.
    pub normal: LaneVec3,
    /// Overlap δ, m.
    pub overlap: LaneF64,
    /// Radius of particle i, m.
    pub radius_i: LaneF64,
    /// Radius of particle j, m.
    pub radius_j: LaneF64,
    /// v_i − v_j, m/s.
    pub relative_velocity: LaneVec3,
    /// Angular velocity of i, rad/s.
    pub omega_i: LaneVec3,
    /// Angular velocity of j, rad/s.
    pub omega_j: LaneVec3,
    /// tr σ_i of the previous step (compression positive), Pa.
    pub trace_i: LaneF64,
    /// tr σ_j of the previous step (compression positive), Pa.
    pub trace_j: LaneF64,
    /// The per-contact constants of each lane's pair.
    pub constants: LaneConstants,
    /// Stored δ_max, m.
    pub max_overlap: LaneF64,
    /// Stored tangential displacement ξ, m.
    pub displacement: LaneVec3,
    /// Stored EPSD2 rolling torque, N·m.
    pub rolling_torque: LaneVec3,
}

/// One contact's data, to be put in a lane with [`LaneInput::set`].
#[derive(Clone, Copy, Debug)]
pub struct LaneContact<'a> {
    /// Unit normal from j towards i.
    pub normal: Vector3<f64>,
    /// Overlap δ, m.
    pub overlap: f64,
    /// Radius of particle i, m.
    pub radius_i: f64,
    /// Radius of particle j, m.
    pub radius_j: f64,
    /// v_i − v_j, m/s.
    pub relative_velocity: Vector3<f64>,
    /// Angular velocity of i, rad/s.
    pub omega_i: Vector3<f64>,
    /// Angular velocity of j, rad/s.
    pub omega_j: Vector3<f64>,
    /// tr σ_i of the previous step (compression positive), Pa.
    pub trace_i: f64,
    /// tr σ_j of the previous step (compression positive), Pa.
    pub trace_j: f64,
    /// The pair's per-contact constants (from [`PairLaw::contact_constants`]).
    pub constants: &'a ContactConstants,
    /// The contact's stored history (δ_max and ξ).
    pub history: &'a ContactHistory,
}

impl LaneInput {
    /// Put contact `c` in lane `l`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, c: &LaneContact) {
        self.normal.set_lane(l, &c.normal);
        self.overlap.0[l] = c.overlap;
        self.radius_i.0[l] = c.radius_i;
        self.radius_j.0[l] = c.radius_j;
        self.relative_velocity.set_lane(l, &c.relative_velocity);
        self.omega_i.set_lane(l, &c.omega_i);
        self.omega_j.set_lane(l, &c.omega_j);
        self.trace_i.0[l] = c.trace_i;
        self.trace_j.0[l] = c.trace_j;
        let (k, s) = (&mut self.constants, c.constants);
        k.effective_radius.0[l] = s.effective_radius;
        k.sqrt_effective_radius.0[l] = s.sqrt_effective_radius;
        k.effective_mass.0[l] = s.effective_mass;
        k.loading_stiffness.0[l] = s.loading_stiffness;
        k.unloading_stiffness_max.0[l] = s.unloading_stiffness_max;
        k.adhesion_stiffness.0[l] = s.adhesion_stiffness;
        k.saturation_overlap.0[l] = s.saturation_overlap;
        k.saturation_power.0[l] = s.saturation_power;
        k.unloading_slope.0[l] = s.unloading_slope;
        self.max_overlap.0[l] = c.history.max_overlap;
        self.displacement
            .set_lane(l, &Vector3::from(c.history.tangential_displacement));
        self.rolling_torque
            .set_lane(l, &Vector3::from(c.history.rolling_torque));
    }
}

/// What the lanes give: the outputs an engine accumulates, and the new history.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LaneOutput {
    /// Total force on i, N.
    pub force_i: LaneVec3,
    /// Torque on i (tangential and rolling), N·m.
    pub torque_i: LaneVec3,
    /// Torque on j (tangential and rolling), N·m.
    pub torque_j: LaneVec3,
    /// l_i·F_n,el and l_j·F_n,el, N·m.
    pub stress_i: LaneF64,
    /// l_j·F_n,el, N·m.
    pub stress_j: LaneF64,
    /// β·ν·c·A·l_i and β·ν·c·A·l_j, m³: the numerators of the gains (0 without β).
    pub gain_i: LaneF64,
    /// β·ν·c·A·l_j, m³.
    pub gain_j: LaneF64,
    /// The history after the evaluation (store it only when updating).
    pub max_overlap: LaneF64,
    /// Tangential displacement ξ after the evaluation, m.
    pub displacement: LaneVec3,
    /// EPSD2 rolling torque after the evaluation, N·m (zero for the other rolling models).
    pub rolling_torque: LaneVec3,
    /// Lanes to evaluate with the scalar law instead (their outputs here are meaningless).
    pub scalar: LaneMask,
}

impl LaneOutput {
    /// Lane `l`'s new history.
    #[inline(always)]
    pub fn history(&self, l: usize) -> ContactHistory {
        let d = self.displacement.lane(l);
        let m = self.rolling_torque.lane(l);
        ContactHistory {
            max_overlap: self.max_overlap.0[l],
            tangential_displacement: [d.x, d.y, d.z],
            rolling_torque: [m.x, m.y, m.z],
        }
    }
}

impl PairLaw {
    /// Whether [`PairLaw::evaluate_lanes`] serves this law: two particles and the default
    /// options with or without CDT or EPSD2 rolling friction, for the hysteretic law (k2 > k1) and its
    /// elastic limit (k2 = k1, `model hertz`) alike.
    pub fn supports_lanes(&self) -> bool {
        self.kind == PairKind::Particle
            && (self.options.same_as(&Options::DEFAULT)
                || self.options.same_as(&Options::DEFAULT_CDT)
                || self.options.same_as(&Options::DEFAULT_EPSD2))
    }

    /// [`LANES`] contacts of this law at once: for every lane not marked in
    /// [`LaneOutput::scalar`], the result of [`PairLaw::evaluate_with_constants`] with time step
    /// `dt` and `update_history`, bit for bit. A law that [`PairLaw::supports_lanes`] denies
    /// marks every lane.
    #[inline(always)]
    pub fn evaluate_lanes(&self, input: &LaneInput, dt: f64, update_history: bool) -> LaneOutput {
        if !self.supports_lanes() {
            return LaneOutput {
                scalar: LaneMask([TRUE; LANES]),
                ..LaneOutput::default()
            };
        }
        let cdt = self.options.rolling == Rolling::Cdt;
        let epsd2 = self.options.rolling == Rolling::Epsd2;
        let coef = &self.coefficients;
        let c = &input.constants;
        let zero = LaneF64::splat(0.0);
        let half = LaneF64::splat(0.5);
        let delta = input.overlap;
        let (ri, rj) = (input.radius_i, input.radius_j);
        let n = &input.normal;
        let rel_v = &input.relative_velocity;

        // Range: 0 < δ < 2·min(R_i, R_j) (a NaN overlap fails both); an embedded sphere
        // (δ ≥ 2·min) goes to the scalar law, which evaluates it at full embedding.
        let smaller = ri.lt(rj).select(ri, rj);
        let in_range = zero.lt(delta).and(delta.lt(LaneF64::splat(2.0) * smaller));
        let mut scalar = !in_range;

        let vn = rel_v.dot(n);
        let normal = if coef.unloading_stiffness > 1.0 {
            self.hysteretic_lanes(input, &mut scalar)
        } else {
            self.hertz_lanes(input)
        };
        let LaneNormal {
            elastic,
            kt,
            gamman,
            gammat,
            cdt_force,
            max_overlap,
        } = normal;
        let damping = -gamman * vn;
        let normal_force = elastic + damping;
        let arm_i = ri - half * delta;
        let arm_j = rj - half * delta;
        let stress_i = arm_i * elastic;
        let stress_j = arm_j * elastic;
        scalar = scalar.or(!(normal_force + cdt_force).finite());

        // Tangential history (Eqs. 28–33).
        let spin = input.omega_i.scale(arm_i).plus(&input.omega_j.scale(arm_j));
        let vtr = rel_v.minus(&n.scale(vn)).plus(&n.cross(&spin));
        let mut xi = input.displacement;
        if update_history {
            xi = xi.plus(&vtr.scale(LaneF64::splat(dt)));
            let along = xi.dot(n);
            xi = xi.minus(&n.scale(along));
        }
        let xi_mag = xi.dot(&xi).sqrt();
        let elastic_t = xi.scale(-kt);
        let shear = kt * xi_mag;
        let inverse_shear = LaneF64::splat(1.0) / shear;
        let limit = LaneF64::splat(coef.coefficient_friction) * normal_force.abs();
        let sliding = shear.gt(limit);
        // (sliding without displacement cannot happen for a finite force; left to the scalar law)
        scalar = scalar.or(sliding.and(xi_mag.eq(zero)));
        let ratio = limit * inverse_shear;
        let tangential =
            sliding.select3(elastic_t.scale(ratio), elastic_t.minus(&vtr.scale(gammat)));
        let displacement = if update_history {
            sliding.select3(xi.scale(ratio), xi)
        } else {
            xi
        };
        let t = n.cross(&tangential);
        let mut torque_i = t.scale(-arm_i);
        let mut torque_j = t.scale(-arm_j);

        // CDT rolling friction (Eqs. 34–35), without the torsion part.
        if cdt {
            let w = input.omega_i.minus(&input.omega_j);
            let w_mag = w.dot(&w).sqrt();
            let direction_scale =
                (LaneF64::splat(coef.coefficient_rolling_friction) * c.effective_radius) / w_mag;
            let mut m = w.scale(direction_scale * cdt_force);
            let along = m.dot(n);
            m = m.minus(&n.scale(along));
            let rolling = w_mag.gt(zero);
            let none = LaneVec3::default();
            m = rolling.select3(m, none);
            torque_i = torque_i.minus(&m);
            torque_j = torque_j.plus(&m);
        }

        // EPSD2 rolling friction (Eqs. 35a–35b), without the torsion part, as `epsd2_torque`.
        // (the other rolling models leave the stored value as it is, as the scalar law does)
        let mut rolling_torque = input.rolling_torque;
        if epsd2 {
            let w = input.omega_i.minus(&input.omega_j);
            let along = w.dot(n);
            let w = w.minus(&n.scale(along));
            let kr = kt * c.effective_radius * c.effective_radius;
            let m = input.rolling_torque.plus(&w.scale(LaneF64::splat(dt) * kr));
            let limit = normal_force.abs()
                * c.effective_radius
                * LaneF64::splat(coef.coefficient_rolling_friction);
            let magnitude = m.dot(&m).sqrt();
            let m = magnitude.gt(limit).select3(m.scale(limit / magnitude), m);
            torque_i = torque_i.minus(&m);
            torque_j = torque_j.plus(&m);
            rolling_torque = m;
        }

        let force_i = n.scale(normal_force).plus(&tangential);
        let (f, ti, tj) = (&force_i, &torque_i, &torque_j);
        let probe =
            ((normal_force + f.x) + (f.y + f.z)) + ((ti.x + ti.y) + (ti.z + tj.x)) + (tj.y + tj.z);
        scalar = scalar.or(!probe.finite());

        // The numerators of the gains, β·ν·A·l with A = (π·R*)·δ, as the scalar law computes them.
        let bn = self.multicontact_gain_prefactor;
        let (gain_i, gain_j) = if bn > 0.0 {
            let a = LaneF64::splat(std::f64::consts::PI) * c.effective_radius * delta;
            (
                LaneF64::splat(bn) * a * arm_i,
                LaneF64::splat(bn) * a * arm_j,
            )
        } else {
            (zero, zero)
        };

        LaneOutput {
            force_i,
            torque_i,
            torque_j,
            stress_i,
            stress_j,
            gain_i,
            gain_j,
            max_overlap,
            displacement,
            rolling_torque,
            scalar,
        }
    }

    /// The multi-contact term (Eq. 18, trace variant), as the scalar law computes it.
    #[inline(always)]
    fn multicontact_lanes(&self, input: &LaneInput) -> LaneF64 {
        if self.coefficients.multicontact_prefactor == 0.0 {
            LaneF64::splat(0.0)
        } else {
            let c = &input.constants;
            LaneF64::splat(self.multicontact_trace_prefactor)
                * (c.effective_radius * input.overlap)
                * (input.trace_i + input.trace_j)
        }
    }

    /// The normal part of the hysteretic law (k2 > k1): `hysteretic_force_with_power`, the
    /// multi-contact term and the damping coefficients with one square root for both. Lanes on
    /// the adhesive branch (the reset of δ_max) are marked in `scalar`.
    #[inline(always)]
    fn hysteretic_lanes(&self, input: &LaneInput, scalar: &mut LaneMask) -> LaneNormal {
        let coef = &self.coefficients;
        let c = &input.constants;
        let zero = LaneF64::splat(0.0);
        let delta = input.overlap;
        // Hysteretic force (docs/model.md Eqs. 9–13), as `hysteretic_force_with_power`.
        let sd = delta.sqrt();
        let sqrt_rd = c.sqrt_effective_radius * sd;
        let dn = delta * sd;
        let k1 = c.loading_stiffness;
        let kc = c.adhesion_stiffness;
        let stored = input.max_overlap;
        let max_overlap = stored.gt(delta).select(stored, delta);
        let saturated = max_overlap.ge(c.saturation_overlap);
        let adhesive_limit = -kc * dn;
        // saturated regime (Eq. 11)
        let dsn = c.saturation_power;
        let trial_saturated = c.unloading_stiffness_max * (dn - dsn) + k1 * dsn;
        let saturated_ok = trial_saturated.ge(adhesive_limit);
        // plastic-flow regime (Eq. 10, growing k2*)
        let k2s = k1 + c.unloading_slope * max_overlap;
        // On virgin loading δ_max = δ: reuse δⁿ; when every lane loads, skip (δ_max)ⁿ.
        let virgin_lanes = max_overlap.eq(delta);
        let dmn = if virgin_lanes.all() {
            dn
        } else {
            virgin_lanes.select(dn, max_overlap * max_overlap.sqrt())
        };
        let trial = k2s * (dn - dmn) + k1 * dmn;
        let virgin = k1 * dn;
        let loading = trial.ge(virgin);
        let flow_ok = loading.or(trial.gt(adhesive_limit));
        let flow_force = loading.select(virgin, trial);
        // the adhesive branch resets δ_max: the scalar law's rare path
        *scalar = scalar.or(!saturated.select_mask(saturated_ok, flow_ok));
        let hysteretic =
            saturated.select(trial_saturated, flow_force) + LaneF64::splat(coef.pull_off_force);
        let elastic = hysteretic + self.multicontact_lanes(input);

        // Damping (Eqs. 25–27), one square root for γ_n and γ_t.
        let kt = LaneF64::splat(8.0 * self.effective_shear_modulus) * sqrt_rd;
        let q = (c.effective_mass * sqrt_rd).sqrt();
        LaneNormal {
            elastic,
            kt,
            gamman: LaneF64::splat(self.damping_normal_prefactor) * q,
            gammat: LaneF64::splat(self.damping_tangential_prefactor) * q,
            cdt_force: elastic.gt(zero).select(elastic, zero),
            max_overlap,
        }
    }

    /// The normal part of the elastic law (k2 = k1, `model hertz`), written as the scalar law's
    /// elastic limit: LIGGGHTS `hertz` arithmetic (kn = 4/3·E*·√(R*δ), F = kn·δ), γ from the
    /// tangent stiffnesses 2E*·√(R*δ) and 8G*·√(R*δ), and the CDT force kn·δ while there is no
    /// multi-contact term or pull-off force (else max(0, F_el)).
    #[inline(always)]
    fn hertz_lanes(&self, input: &LaneInput) -> LaneNormal {
        let coef = &self.coefficients;
        let c = &input.constants;
        let zero = LaneF64::splat(0.0);
        let delta = input.overlap;
        let stored = input.max_overlap;
        let max_overlap = stored.gt(delta).select(stored, delta);
        let sqrt_rd = (c.effective_radius * delta).sqrt();
        let hertz_kn = LaneF64::splat(4.0 / 3.0 * self.effective_youngs_modulus) * sqrt_rd;
        let hertz_force = hertz_kn * delta;
        let hysteretic = hertz_force + LaneF64::splat(coef.pull_off_force);
        let mc = self.multicontact_lanes(input);
        let elastic = hysteretic + mc;
        let sn = LaneF64::splat(2.0 * self.effective_youngs_modulus) * sqrt_rd;
        let kt = LaneF64::splat(8.0 * self.effective_shear_modulus) * sqrt_rd;
        // γ = −2√(5/6)·β_e·√(S·m*), as `damping_coefficient`
        let prefactor = LaneF64::splat(-2.0 * SQRT_FIVE_SIXTHS * self.damping_factor);
        let m = c.effective_mass;
        let positive = elastic.gt(zero).select(elastic, zero);
        let cdt_force = if coef.pull_off_force == 0.0 {
            mc.eq(zero).select(hertz_force, positive)
        } else {
            positive
        };
        LaneNormal {
            elastic,
            kt,
            gamman: prefactor * (sn * m).sqrt(),
            gammat: prefactor * (kt * m).sqrt(),
            cdt_force,
            max_overlap,
        }
    }
}

/// The normal part of [`LANES`] contacts, for the tangential and rolling parts that follow.
struct LaneNormal {
    /// F_hys + F0 + F_mc, N.
    elastic: LaneF64,
    /// k_t, N/m.
    kt: LaneF64,
    /// γ_n, N·s/m.
    gamman: LaneF64,
    /// γ_t, N·s/m.
    gammat: LaneF64,
    /// The normal force of CDT rolling friction, N.
    cdt_force: LaneF64,
    /// δ_max after the evaluation, m.
    max_overlap: LaneF64,
}
