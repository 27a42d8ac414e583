//! One full contact evaluation in the fixed order of docs/model.md §10: geometry, hysteretic normal
//! force, multi-contact term, damping, tangential, rolling, stress contribution.

use std::fmt;

use nalgebra::Vector3;

use super::damping::damping_coefficient;
use super::multicontact::{
    combine_factor, contact_area, multicontact_force, pair_pressure, Stress,
};
use super::normal::{hysteretic_force_with_power, pow_n, Branch};
use super::pair::{ContactConstants, PairKind, PairLaw, RadiusConstants};
use super::params::{AreaMode, CdtForce, Exponent, Options, PressureMode, Rolling, Tangential};
use super::rolling::{cdt_torque, epsd2_torque, RollingContact};
use super::stress::{branch_length, trace_contribution};
use super::tangential::{history_force, tangential_torques, tangential_velocity, viscous_force};

/// Per-contact history, laid out as LIGGGHTS stores it: `[δ_max, ξ_x, ξ_y, ξ_z]`.
/// Zero at contact creation; reset with [`ContactHistory::reset`] when the contact breaks.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactHistory {
    /// Maximum overlap δ_max of the current contact, m.
    pub max_overlap: f64,
    /// Accumulated tangential displacement ξ, m.
    pub tangential_displacement: [f64; 3],
    /// The spring rolling torque M_r of `rolling_friction epsd2` after the last step, N·m (the
    /// torque on j; i gets −M_r). Zero for the other rolling models.
    pub rolling_torque: [f64; 3],
}

/// Number of `f64` in a [`ContactHistory`].
pub const HISTORY_LEN: usize = 7;

impl ContactHistory {
    /// View as LIGGGHTS' flat history slots.
    pub fn as_slice(&self) -> &[f64; HISTORY_LEN] {
        // SAFETY: repr(C) struct of HISTORY_LEN f64 with no padding has the layout of
        // [f64; HISTORY_LEN].
        unsafe { &*(self as *const ContactHistory as *const [f64; HISTORY_LEN]) }
    }
    /// Mutable view as LIGGGHTS' flat history slots.
    pub fn as_mut_slice(&mut self) -> &mut [f64; HISTORY_LEN] {
        // SAFETY: as in `as_slice`.
        unsafe { &mut *(self as *mut ContactHistory as *mut [f64; HISTORY_LEN]) }
    }
    /// Interpret flat history slots as a history.
    pub fn from_slice_mut(slots: &mut [f64; HISTORY_LEN]) -> &mut ContactHistory {
        // SAFETY: as in `as_slice`; alignment of f64 is the same.
        unsafe { &mut *(slots as *mut [f64; HISTORY_LEN] as *mut ContactHistory) }
    }
    /// Forget the contact (on separation).
    pub fn reset(&mut self) {
        *self = ContactHistory::default();
    }

    /// The same contact seen from the other particle (an engine that swaps i and j of a stored
    /// pair, e.g. when it re-sorts particles): ξ (the displacement of i relative to j) and the
    /// EPSD2 torque M_r (the torque on j, integrated from ω_i − ω_j) change sign; δ_max does not.
    /// Every history value with an i/j orientation is listed here, so that a new one is not
    /// forgotten by the engine.
    pub fn exchange_partners(&mut self) {
        for x in self
            .tangential_displacement
            .iter_mut()
            .chain(self.rolling_torque.iter_mut())
        {
            *x = -*x;
        }
    }
}

/// Kinematics and state of one contact, seen from particle i.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInput<'a> {
    /// Unit normal from j (or the wall) towards i.
    pub normal: Vector3<f64>,
    /// Overlap δ, m.
    pub overlap: f64,
    /// Radius of particle i, m.
    pub radius_i: f64,
    /// Ignored for walls.
    pub radius_j: f64,
    /// Mass of particle i, kg.
    pub mass_i: f64,
    /// ≤ 0: immovable partner. Ignored for walls.
    pub mass_j: f64,
    /// Velocity of particle i, m/s.
    pub velocity_i: Vector3<f64>,
    /// For walls: the wall's velocity at the contact.
    pub velocity_j: Vector3<f64>,
    /// Angular velocity of particle i, rad/s.
    pub omega_i: Vector3<f64>,
    /// Ignored for walls.
    pub omega_j: Vector3<f64>,
    /// tr σ_i of the previous step (compression positive), Pa.
    pub trace_i: f64,
    /// Ignored for walls.
    pub trace_j: f64,
    /// Full stress tensors, needed only by the lateral pressure variant.
    pub stress: Option<(&'a Stress, &'a Stress)>,
    /// Time step, s.
    pub dt: f64,
    /// Advance the history; `false` evaluates without side effects.
    pub update_history: bool,
}

impl Default for ContactInput<'_> {
    fn default() -> Self {
        ContactInput {
            normal: Vector3::z(),
            overlap: 0.0,
            radius_i: 0.0,
            radius_j: 0.0,
            mass_i: 0.0,
            mass_j: 0.0,
            velocity_i: Vector3::zeros(),
            velocity_j: Vector3::zeros(),
            omega_i: Vector3::zeros(),
            omega_j: Vector3::zeros(),
            trace_i: 0.0,
            trace_j: 0.0,
            stress: None,
            dt: 0.0,
            update_history: true,
        }
    }
}

/// The full result of one contact evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactOutput {
    /// Total normal force F_hys + F0 + F_mc + F_d, N (repulsive positive).
    pub normal_force: f64,
    /// F_hys + F0 + F_mc, N: the force that enters the particle stress.
    pub elastic_normal_force: f64,
    /// F_hys + F0, N.
    pub hysteretic_force: f64,
    /// F_mc, N.
    pub multicontact_force: f64,
    /// F_d = −γ_n v_n, N.
    pub damping_force: f64,
    /// LIGGGHTS' kn: the CDT normal force divided by δ, N/m.
    pub kn: f64,
    /// Tangential stiffness k_t, N/m.
    pub kt: f64,
    /// γ_n, N·s/m.
    pub gamman: f64,
    /// γ_t, N·s/m (0 with tangential damping off).
    pub gammat: f64,
    /// Tangent stiffness S_n used for the damping, N/m.
    pub sn: f64,
    /// k2* used, N·m^-n.
    pub unloading_coefficient: f64,
    /// δ_max after this evaluation (stored only when the history is updated), m.
    pub max_overlap: f64,
    /// Total force on i (normal + tangential), N.
    pub force_i: Vector3<f64>,
    /// Tangential force on i (Eqs. 30–33), N; zero with `tangential off`.
    pub tangential_force: Vector3<f64>,
    /// Torque on i (tangential and rolling), N·m.
    pub torque_i: Vector3<f64>,
    /// Torque on j (tangential and rolling), N·m (0 for walls).
    pub torque_j: Vector3<f64>,
    /// l_i·F_n,el, N·m (docs/model.md Eq. 22).
    pub stress_i: f64,
    /// l_j·F_n,el, N·m (0 for walls).
    pub stress_j: f64,
    /// β·ν·c·A·l_i, m³: the contact's share of the numerator of the gain g_i (Eq. 37).
    pub gain_i: f64,
    /// β·ν·c·A·l_j, m³ (0 for walls).
    pub gain_j: f64,
    /// Branch of the hysteretic law the evaluation landed on.
    pub branch: Branch,
    /// The Coulomb limit μ·|F_n| capped the tangential force.
    pub sliding: bool,
}

/// Numerical trouble in one evaluation: the overlap is outside the law's range or a result is
/// not finite. The message says which.
#[derive(Clone, Debug, PartialEq)]
pub struct LawError {
    /// What went wrong, with the figures involved (e.g. the overlap and its limit), in words.
    pub message: String,
}

impl fmt::Display for LawError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for LawError {}

/// Largest overlap the law evaluates as it is: δ < 2·min(R_i, R_j) for particles (beyond it the
/// smaller sphere lies wholly inside the larger; the law is evaluated at this limit, up to
/// δ < R_i + R_j where the centres meet) and δ < 2·R_i for walls, the end of its range: a
/// two-sided wall never gives δ > R_i (the overlap falls again once the centre has crossed),
/// a one-sided wall (`one_sided on`) gives R_i < δ < 2R_i while the centre is behind its plane
/// and the sphere not yet wholly through (docs/model.md §4, §9).
#[inline(always)]
pub fn overlap_limit(kind: PairKind, radius_i: f64, radius_j: f64) -> f64 {
    match kind {
        PairKind::Wall => 2.0 * radius_i,
        // (a plain comparison: radii are validated finite, no NaN handling needed)
        PairKind::Particle => {
            2.0 * if radius_i < radius_j {
                radius_i
            } else {
                radius_j
            }
        }
    }
}

impl PairLaw {
    /// Evaluate one contact (docs/model.md §10, steps 2–6). `history` is advanced only when
    /// `input.update_history`. A non-positive overlap returns zero forces and, when updating,
    /// resets the history.
    pub fn evaluate(
        &self,
        input: &ContactInput,
        history: &mut ContactHistory,
    ) -> Result<ContactOutput, LawError> {
        let c = self.contact_constants(input.radius_i, input.radius_j, input.mass_i, input.mass_j);
        self.evaluate_with_constants(&c, input, history)
    }

    /// [`PairLaw::evaluate`] with per-contact constants computed once by the caller (an engine
    /// can cache them per contact: they depend only on the radii and masses).
    #[inline(always)]
    pub fn evaluate_with_constants(
        &self,
        c: &ContactConstants,
        input: &ContactInput,
        history: &mut ContactHistory,
    ) -> Result<ContactOutput, LawError> {
        match self.spec() {
            SpecId::Default(PairKind::Particle) => {
                self.evaluate_spec::<Fixed<false, false>>(c, input, history)
            }
            SpecId::Default(PairKind::Wall) => {
                self.evaluate_spec::<Fixed<true, false>>(c, input, history)
            }
            SpecId::DefaultCdt(PairKind::Particle) => {
                self.evaluate_spec::<Fixed<false, true>>(c, input, history)
            }
            SpecId::DefaultCdt(PairKind::Wall) => {
                self.evaluate_spec::<Fixed<true, true>>(c, input, history)
            }
            SpecId::General => self.evaluate_spec::<General>(c, input, history),
        }
    }

    /// [`PairLaw::evaluate_with_constants`] through the general instance, whatever the options
    /// (for tests that compare the specialised instances with it).
    #[doc(hidden)]
    pub fn evaluate_with_constants_general(
        &self,
        c: &ContactConstants,
        input: &ContactInput,
        history: &mut ContactHistory,
    ) -> Result<ContactOutput, LawError> {
        self.evaluate_spec::<General>(c, input, history)
    }

    /// [`PairLaw::evaluate_normal`] through the general instance (for tests, as above).
    #[doc(hidden)]
    pub fn evaluate_normal_general(
        &self,
        c: &ContactConstants,
        input: &NormalInput,
        stored_max_overlap: f64,
    ) -> Result<NormalOutput, LawError> {
        self.evaluate_normal_spec::<General>(c, input, stored_max_overlap)
    }

    /// Which compiled instance of the law serves this law's options (see [`Spec`]).
    #[inline(always)]
    fn spec(&self) -> SpecId {
        if self.options.same_as(&Options::DEFAULT) {
            SpecId::Default(self.kind)
        } else if self.options.same_as(&Options::DEFAULT_CDT) {
            SpecId::DefaultCdt(self.kind)
        } else {
            SpecId::General
        }
    }

    /// The instance for the normal part alone, which does not read `tangential` and `rolling`
    /// (the LIGGGHTS plugin turns both off in the law: LIGGGHTS computes them).
    #[inline(always)]
    fn normal_spec(&self) -> SpecId {
        if self.options.same_normal_part(&Options::DEFAULT) {
            SpecId::Default(self.kind)
        } else {
            SpecId::General
        }
    }

    /// [`PairLaw::evaluate_with_constants`] for the options and kind that `S` fixes.
    #[inline(always)]
    fn evaluate_spec<S: Spec>(
        &self,
        c: &ContactConstants,
        input: &ContactInput,
        history: &mut ContactHistory,
    ) -> Result<ContactOutput, LawError> {
        let wall = S::kind(self) == PairKind::Wall;
        let n = &input.normal;
        let rel_v = input.velocity_i - input.velocity_j;
        let normal_input = NormalInput {
            overlap: input.overlap,
            radius_i: input.radius_i,
            radius_j: input.radius_j,
            normal_velocity: rel_v.dot(n),
            trace_i: input.trace_i,
            trace_j: input.trace_j,
            stress: input.stress,
            normal: *n,
        };
        let normal = self.evaluate_normal_spec::<S>(c, &normal_input, history.max_overlap)?;
        if normal.branch == Branch::None {
            if input.update_history {
                history.reset();
            }
            return Ok(ContactOutput::no_contact(c.loading_stiffness));
        }
        let opts = &S::options(self);
        let coef = &self.coefficients;
        let delta = input.overlap;
        let NormalOutput {
            normal_force,
            kt,
            gammat,
            ..
        } = normal;

        // Tangential (Eqs. 28–33).
        let arm_i = input.radius_i - 0.5 * delta;
        let arm_j = if wall {
            0.0
        } else {
            input.radius_j - 0.5 * delta
        };
        let (tangential_force, torque_t_i, torque_t_j, sliding) = match opts.tangential {
            Tangential::Off => (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), false),
            tangential => {
                let spin = if wall {
                    input.omega_i * arm_i
                } else {
                    input.omega_i * arm_i + input.omega_j * arm_j
                };
                let vtr = tangential_velocity(n, &rel_v, &spin);
                let t = if tangential == Tangential::History {
                    let stored = Vector3::from(history.tangential_displacement);
                    let t = history_force(
                        n,
                        &vtr,
                        &stored,
                        kt,
                        gammat,
                        coef.coefficient_friction,
                        normal_force,
                        input.dt,
                        input.update_history,
                    );
                    if input.update_history {
                        history.tangential_displacement = t.displacement.into();
                    }
                    t
                } else {
                    viscous_force(&vtr, gammat, coef.coefficient_friction, normal_force)
                };
                let (ti, tj) = tangential_torques(n, &t.force, arm_i, arm_j);
                (
                    t.force,
                    ti,
                    if wall { Vector3::zeros() } else { tj },
                    t.sliding,
                )
            }
        };

        // Rolling (Eqs. 34–35), with LIGGGHTS' normal force kn·δ.
        let cdt_force = normal.cdt_force;
        let (mut torque_i, mut torque_j) = (torque_t_i, torque_t_j);
        if opts.rolling != Rolling::Off {
            let rolling = RollingContact {
                normal: *n,
                relative_omega: if wall {
                    input.omega_i
                } else {
                    input.omega_i - input.omega_j
                },
                coefficient: coef.coefficient_rolling_friction,
                effective_radius: c.effective_radius,
                torsion_torque: opts.torsion_torque,
            };
            let m = if opts.rolling == Rolling::Cdt {
                cdt_torque(&rolling, cdt_force)
            } else {
                let stored = Vector3::from(history.rolling_torque);
                let m = epsd2_torque(&rolling, &stored, kt, normal_force, input.dt);
                if input.update_history {
                    history.rolling_torque = m.into();
                }
                m
            };
            torque_i -= m;
            if !wall {
                torque_j += m;
            }
        }

        if input.update_history {
            history.max_overlap = normal.max_overlap;
        }

        let out = ContactOutput::assemble(
            &normal,
            n * normal_force + tangential_force,
            tangential_force,
            torque_i,
            torque_j,
            sliding,
        );
        // One test for all outputs: a NaN or an infinity anywhere makes the sum non-finite.
        // (summed as a tree, so that the test waits for few dependent additions)
        let (f, ti, tj) = (&out.force_i, &out.torque_i, &out.torque_j);
        let probe = ((out.normal_force + f.x) + (f.y + f.z))
            + ((ti.x + ti.y) + (ti.z + tj.x))
            + (tj.y + tj.z);
        if !probe.is_finite() {
            return Err(non_finite(
                delta,
                normal.hysteretic_force,
                normal.multicontact_force,
                normal.damping_force,
            ));
        }
        Ok(out)
    }
}

impl PairLaw {
    /// The normal part of a contact alone (docs/model.md §10 steps 2–3 and damping): what a LIGGGHTS
    /// normal model computes and writes back (F_n, kn, kt, γ_n, γ_t) plus the stress-trace
    /// contributions. Pure: the caller stores `max_overlap` when it advances the history, and
    /// resets its history when `branch` is [`Branch::None`] (no contact).
    #[inline(always)]
    pub fn evaluate_normal(
        &self,
        c: &ContactConstants,
        input: &NormalInput,
        stored_max_overlap: f64,
    ) -> Result<NormalOutput, LawError> {
        match self.normal_spec() {
            SpecId::Default(PairKind::Particle) | SpecId::DefaultCdt(PairKind::Particle) => {
                self.evaluate_normal_spec::<Fixed<false, false>>(c, input, stored_max_overlap)
            }
            SpecId::Default(PairKind::Wall) | SpecId::DefaultCdt(PairKind::Wall) => {
                self.evaluate_normal_spec::<Fixed<true, false>>(c, input, stored_max_overlap)
            }
            SpecId::General => self.evaluate_normal_spec::<General>(c, input, stored_max_overlap),
        }
    }

    /// [`PairLaw::evaluate_normal`] for callers that cannot keep [`ContactConstants`] (the
    /// LIGGGHTS plugin): the constants are made here, inside the compiled instance, from the
    /// masses (`mass_j <= 0`: immovable partner; ignored for walls) and from `cached`, the
    /// contact's stored [`RadiusConstants`], when they match the input radii. Returns the
    /// output and, when `cached` did not match, the fresh radius constants for the caller to
    /// store (results are the same either way, bit for bit).
    #[inline(always)]
    pub fn evaluate_normal_cached(
        &self,
        input: &NormalInput,
        mass_i: f64,
        mass_j: f64,
        stored_max_overlap: f64,
        cached: &RadiusConstants,
    ) -> Result<(NormalOutput, Option<RadiusConstants>), LawError> {
        let (m, d, r) = (mass_i, stored_max_overlap, cached);
        match self.normal_spec() {
            SpecId::Default(PairKind::Particle) | SpecId::DefaultCdt(PairKind::Particle) => {
                self.evaluate_normal_cached_spec::<Fixed<false, false>>(input, m, mass_j, d, r)
            }
            SpecId::Default(PairKind::Wall) | SpecId::DefaultCdt(PairKind::Wall) => {
                self.evaluate_normal_cached_spec::<Fixed<true, false>>(input, m, mass_j, d, r)
            }
            SpecId::General => self.evaluate_normal_cached_spec::<General>(input, m, mass_j, d, r),
        }
    }

    /// [`PairLaw::evaluate_normal_cached`] for the options and kind that `S` fixes.
    #[inline(always)]
    fn evaluate_normal_cached_spec<S: Spec>(
        &self,
        input: &NormalInput,
        mass_i: f64,
        mass_j: f64,
        stored_max_overlap: f64,
        cached: &RadiusConstants,
    ) -> Result<(NormalOutput, Option<RadiusConstants>), LawError> {
        let (kind, exponent) = (S::kind(self), S::options(self).exponent);
        let (ri, rj) = (input.radius_i, input.radius_j);
        let (radius, fresh) = if cached.matches(ri, rj) {
            (*cached, None)
        } else {
            let r = self.radius_constants_for(kind, exponent, ri, rj);
            (r, Some(r))
        };
        let c = self.constants_from_radii_for(kind, exponent, &radius, mass_i, mass_j);
        let out = self.evaluate_normal_spec::<S>(&c, input, stored_max_overlap)?;
        Ok((out, fresh))
    }

    /// [`PairLaw::evaluate_normal`] for the options and kind that `S` fixes.
    #[inline(always)]
    fn evaluate_normal_spec<S: Spec>(
        &self,
        c: &ContactConstants,
        input: &NormalInput,
        stored_max_overlap: f64,
    ) -> Result<NormalOutput, LawError> {
        let kind = S::kind(self);
        let wall = kind == PairKind::Wall;
        let delta = input.overlap;
        if delta.is_nan() {
            return Err(nan_overlap());
        }
        if delta <= 0.0 {
            return Ok(NormalOutput::no_contact(c.loading_stiffness));
        }
        let limit = overlap_limit(kind, input.radius_i, input.radius_j);
        // The overlap the law is evaluated at: the actual one, or for an embedded sphere
        // (2·R_min ≤ δ < R_i + R_j, the smaller sphere wholly inside the larger) the overlap of
        // full embedding, 2·R_min: the force stops growing there (docs/model.md §4).
        let delta_actual = delta;
        let delta = if delta < limit {
            delta
        } else if wall {
            return Err(beyond_range(delta, limit, wall));
        } else if delta < input.radius_i + input.radius_j {
            limit
        } else {
            return Err(beyond_range(delta, input.radius_i + input.radius_j, wall));
        };
        // The normal part reads neither `tangential` nor `rolling` (see `normal_spec`).
        let opts = &S::options(self);
        let coef = &self.coefficients;

        // Hysteretic force and history (Eqs. 9–16). For the paper's law one √δ gives both δ^3/2
        // and √(R*δ) = √R*·√δ; the elastic limit keeps LIGGGHTS' own arithmetic (below).
        let fast = c.plastic && opts.exponent == Exponent::ThreeHalves;
        let (sqrt_rd, dn) = if fast {
            let sd = delta.sqrt();
            (c.sqrt_effective_radius * sd, delta * sd)
        } else {
            (
                (c.effective_radius * delta).sqrt(),
                pow_n(opts.exponent, delta),
            )
        };
        let mut hys = hysteretic_force_with_power(
            opts.exponent,
            opts.k2_mode,
            opts.reset,
            c,
            coef.pull_off_force,
            delta,
            dn,
            stored_max_overlap,
        );
        // The elastic limit written exactly as LIGGGHTS `hertz` does (kn = 4/3·E*·√(R*δ),
        // F = kn·δ), so that k2 = k1 reproduces the built-in model to the last bit.
        let hertz_kn = (4.0 / 3.0 * self.effective_youngs_modulus) * sqrt_rd;
        if !c.plastic && opts.exponent == Exponent::ThreeHalves {
            hys.force = hertz_kn * delta + coef.pull_off_force;
        }

        // Multi-contact term (Eq. 18): P from the previous step's particle stresses.
        let beta = coef.multicontact_prefactor;
        let area_pi = self.multicontact_area_over_pi(opts, wall, c, input, delta);
        let mc = if let Some(area_pi) = area_pi {
            let (ti, tj) = if wall {
                (input.trace_i, input.trace_i)
            } else {
                (input.trace_i, input.trace_j)
            };
            if opts.pressure == PressureMode::Trace {
                // β·ν·A·(T_i + T_j)/3 with the constants folded: β·ν·π/3 × R*·δ × (T_i + T_j).
                let traces = ti + tj;
                let traces = if opts.clamp_pressure {
                    traces.max(0.0)
                } else {
                    traces
                };
                self.multicontact_trace_prefactor * area_pi * traces
            } else {
                let stress = if wall {
                    input.stress.map(|(a, _)| (a, a))
                } else {
                    input.stress
                };
                let pressure = pair_pressure(opts.pressure, ti, tj, stress, &input.normal)
                    .ok_or_else(lateral_needs_stress)?;
                let pressure = if opts.clamp_pressure {
                    pressure.max(0.0)
                } else {
                    pressure
                };
                let area = if opts.mc_area == AreaMode::Hertz {
                    contact_area(c.effective_radius, delta)
                } else {
                    std::f64::consts::PI * area_pi
                };
                multicontact_force(
                    beta * combine_factor(opts.mc_combine),
                    self.poisson_eq,
                    area,
                    pressure,
                )
            }
        } else {
            0.0
        };
        let elastic = hys.force + mc;

        // Damping (Eqs. 25–27).
        let (sn, kt) = match opts.exponent {
            Exponent::ThreeHalves => (
                2.0 * self.effective_youngs_modulus * sqrt_rd,
                8.0 * self.effective_shear_modulus * sqrt_rd,
            ),
            Exponent::Linear => (c.loading_stiffness, c.loading_stiffness),
        };
        let (gamman, gammat) = if fast {
            // One square root for both: γ = prefactor·√(m*·√(R*δ)).
            let q = (c.effective_mass * sqrt_rd).sqrt();
            let gt = if opts.tangential_damping {
                self.damping_tangential_prefactor * q
            } else {
                0.0
            };
            (self.damping_normal_prefactor * q, gt)
        } else {
            let gn = damping_coefficient(opts.exponent, self.damping_factor, sn, c.effective_mass);
            let gt = if opts.tangential_damping {
                damping_coefficient(opts.exponent, self.damping_factor, kt, c.effective_mass)
            } else {
                0.0
            };
            (gn, gt)
        };
        let damping_force = -gamman * input.normal_velocity;
        let mut normal_force = elastic + damping_force;
        if opts.limit_force && normal_force < 0.0 {
            normal_force = 0.0;
        }

        // LIGGGHTS' kn: kn·δ is the normal force its CDT rolling model uses (docs/model.md §8);
        // exactly Hertz' kn in the elastic limit.
        // The CDT force itself is kept too, so that a caller that needs only the force does not
        // pay for the division (an unused kn is optimised away when this is inlined).
        let (kn, cdt_force) = match opts.cdt_force {
            CdtForce::ElasticActual
                if !c.plastic
                    && opts.exponent == Exponent::ThreeHalves
                    && mc == 0.0
                    && coef.pull_off_force == 0.0 =>
            {
                (hertz_kn, hertz_kn * delta)
            }
            // kn over the actual overlap: LIGGGHTS forms its CDT force as kn times its own δ.
            CdtForce::ElasticActual => {
                let f = if elastic > 0.0 { elastic } else { 0.0 };
                (f / delta_actual, f)
            }
            CdtForce::LiggghtsVirgin => {
                let f = c.loading_stiffness * pow_n(opts.exponent, delta);
                (f / delta_actual, f)
            }
        };
        // Numerators of the feedback gains (docs/model.md Eq. 37): β·ν·c·A·l on each side.
        let (gain_i, gain_j) = if let Some(area_pi) = area_pi {
            // (π·R*)·δ for Hertz: the engine's arithmetic before the gain moved into the law.
            let area = match opts.mc_area {
                AreaMode::Hertz => std::f64::consts::PI * c.effective_radius * delta,
                AreaMode::Lens => std::f64::consts::PI * area_pi,
            };
            let bn = self.multicontact_gain_prefactor;
            (
                bn * area * branch_length(input.radius_i, delta, wall),
                if wall {
                    0.0
                } else {
                    bn * area * branch_length(input.radius_j, delta, false)
                },
            )
        } else {
            (0.0, 0.0)
        };
        let out = NormalOutput {
            normal_force,
            elastic_normal_force: elastic,
            hysteretic_force: hys.force,
            multicontact_force: mc,
            damping_force,
            kn,
            cdt_force,
            kt,
            gamman,
            gammat,
            sn,
            unloading_coefficient: hys.unloading_coefficient,
            max_overlap: hys.max_overlap,
            stress_i: trace_contribution(branch_length(input.radius_i, delta, wall), elastic),
            stress_j: if wall {
                0.0
            } else {
                trace_contribution(branch_length(input.radius_j, delta, false), elastic)
            },
            gain_i,
            gain_j,
            branch: hys.branch,
        };
        if !(normal_force + cdt_force).is_finite() {
            return Err(non_finite(delta, hys.force, mc, damping_force));
        }
        Ok(out)
    }
}

/// Compile-time specialisation of the law. An evaluation reads its options and kind through
/// `S`: [`General`] reads them from the law at run time; [`Fixed`] makes them constants (the
/// default options, with or without CDT rolling, for particles or walls), so that the compiler
/// drops every branch and computation that those options do not use. One source, several
/// compiled instances; `tests/law_properties.rs` checks that they agree.
trait Spec {
    fn options(law: &PairLaw) -> Options;
    fn kind(law: &PairLaw) -> PairKind;
}

/// Options and kind as stored in the law.
struct General;

impl Spec for General {
    #[inline(always)]
    fn options(law: &PairLaw) -> Options {
        law.options
    }
    #[inline(always)]
    fn kind(law: &PairLaw) -> PairKind {
        law.kind
    }
}

/// [`Options::DEFAULT`] (`CDT`: [`Options::DEFAULT_CDT`]) against a particle (`WALL`: a wall).
struct Fixed<const WALL: bool, const CDT: bool>;

impl<const WALL: bool, const CDT: bool> Spec for Fixed<WALL, CDT> {
    #[inline(always)]
    fn options(_: &PairLaw) -> Options {
        if CDT {
            Options::DEFAULT_CDT
        } else {
            Options::DEFAULT
        }
    }
    #[inline(always)]
    fn kind(_: &PairLaw) -> PairKind {
        if WALL {
            PairKind::Wall
        } else {
            PairKind::Particle
        }
    }
}

/// The instance [`PairLaw::spec`] picks.
#[derive(Clone, Copy)]
enum SpecId {
    Default(PairKind),
    DefaultCdt(PairKind),
    General,
}

/// The normal part of a contact's kinematics and state (see [`PairLaw::evaluate_normal`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalInput<'a> {
    /// Overlap δ, m.
    pub overlap: f64,
    /// Radius of particle i, m.
    pub radius_i: f64,
    /// Ignored for walls.
    pub radius_j: f64,
    /// (v_i − v_j)·e_n, m/s (negative when approaching).
    pub normal_velocity: f64,
    /// tr σ_i of the previous step, Pa.
    pub trace_i: f64,
    /// Ignored for walls.
    pub trace_j: f64,
    /// Stress tensors for the lateral pressure variant.
    pub stress: Option<(&'a Stress, &'a Stress)>,
    /// Unit normal (used only by the lateral pressure variant).
    pub normal: Vector3<f64>,
}

/// What the normal part of a contact gives (fields as in [`ContactOutput`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalOutput {
    /// Total normal force, N (repulsive positive).
    pub normal_force: f64,
    /// F_hys + F0 + F_mc, N.
    pub elastic_normal_force: f64,
    /// F_hys + F0, N.
    pub hysteretic_force: f64,
    /// F_mc, N.
    pub multicontact_force: f64,
    /// F_d = −γ_n v_n, N.
    pub damping_force: f64,
    /// LIGGGHTS' kn: the CDT normal force divided by δ, N/m.
    pub kn: f64,
    /// The normal force of the CDT rolling model, kn·δ (up to rounding), N.
    pub cdt_force: f64,
    /// Tangential stiffness k_t, N/m.
    pub kt: f64,
    /// γ_n, N·s/m.
    pub gamman: f64,
    /// γ_t, N·s/m.
    pub gammat: f64,
    /// Tangent stiffness S_n used for the damping, N/m.
    pub sn: f64,
    /// k2* used, N·m^-n.
    pub unloading_coefficient: f64,
    /// δ_max after this evaluation (0 without contact), m.
    pub max_overlap: f64,
    /// l_i·F_n,el, N·m.
    pub stress_i: f64,
    /// l_j·F_n,el, N·m (0 for walls).
    pub stress_j: f64,
    /// β·ν·c·A·l_i, the contact's share of the numerator of g_i (docs/model.md Eq. 37), m³; 0 without
    /// a multi-contact term.
    pub gain_i: f64,
    /// β·ν·c·A·l_j, m³ (0 for walls).
    pub gain_j: f64,
    /// Branch of the hysteretic law the evaluation landed on.
    pub branch: Branch,
}

impl NormalOutput {
    fn no_contact(loading_stiffness: f64) -> NormalOutput {
        NormalOutput {
            normal_force: 0.0,
            elastic_normal_force: 0.0,
            hysteretic_force: 0.0,
            multicontact_force: 0.0,
            damping_force: 0.0,
            kn: 0.0,
            cdt_force: 0.0,
            kt: 0.0,
            gamman: 0.0,
            gammat: 0.0,
            sn: 0.0,
            unloading_coefficient: loading_stiffness,
            max_overlap: 0.0,
            stress_i: 0.0,
            stress_j: 0.0,
            gain_i: 0.0,
            gain_j: 0.0,
            branch: Branch::None,
        }
    }
}

#[cold]
#[inline(never)]
fn nan_overlap() -> LawError {
    LawError {
        message: "overlap is NaN".into(),
    }
}

#[cold]
#[inline(never)]
fn beyond_range(delta: f64, limit: f64, wall: bool) -> LawError {
    LawError {
        message: format!(
            "overlap {delta:e} m is beyond the law's range (must be < {limit:e} m: {})",
            if wall {
                "the particle would lie wholly behind the wall"
            } else {
                "the particle centres would meet"
            }
        ),
    }
}

#[cold]
#[inline(never)]
fn lateral_needs_stress() -> LawError {
    LawError {
        message: "the lateral pressure variant needs the particle stress tensors".into(),
    }
}

#[cold]
#[inline(never)]
fn non_finite(delta: f64, hysteretic: f64, multicontact: f64, damping: f64) -> LawError {
    LawError {
        message: format!(
            "non-finite contact force at overlap {delta:e} m (F_hys = {hysteretic:e} N, F_mc = {multicontact:e} N, F_d = {damping:e} N)"
        ),
    }
}

impl ContactOutput {
    fn no_contact(loading_stiffness: f64) -> ContactOutput {
        let zero = Vector3::zeros();
        ContactOutput::assemble(
            &NormalOutput::no_contact(loading_stiffness),
            zero,
            zero,
            zero,
            zero,
            false,
        )
    }

    /// The full output from the normal part and the tangential and rolling results.
    #[inline(always)]
    fn assemble(
        normal: &NormalOutput,
        force_i: Vector3<f64>,
        tangential_force: Vector3<f64>,
        torque_i: Vector3<f64>,
        torque_j: Vector3<f64>,
        sliding: bool,
    ) -> ContactOutput {
        ContactOutput {
            normal_force: normal.normal_force,
            elastic_normal_force: normal.elastic_normal_force,
            hysteretic_force: normal.hysteretic_force,
            multicontact_force: normal.multicontact_force,
            damping_force: normal.damping_force,
            kn: normal.kn,
            kt: normal.kt,
            gamman: normal.gamman,
            gammat: normal.gammat,
            sn: normal.sn,
            unloading_coefficient: normal.unloading_coefficient,
            max_overlap: normal.max_overlap,
            force_i,
            tangential_force,
            torque_i,
            torque_j,
            stress_i: normal.stress_i,
            stress_j: normal.stress_j,
            gain_i: normal.gain_i,
            gain_j: normal.gain_j,
            branch: normal.branch,
            sliding,
        }
    }
}
