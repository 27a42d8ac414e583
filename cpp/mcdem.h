/*
 * mcdem.h — the C ABI of the mcdem contact law (MC-DEM, Giannis et al. 2021).
 *
 * This header is the hand-written contract. The Rust side of these types is generated from it
 * with bindgen (src/ffi/bindings.rs, committed; `cargo test` checks that it is current).
 *
 * Units are SI throughout. Sign conventions follow LIGGGHTS and docs/model.md §1:
 *   - normal[] is the unit vector from j to i (for a wall: from the wall towards the particle);
 *   - normal forces are positive when repulsive;
 *   - particle stress traces are positive in compression.
 *
 * Every function returns MCDEM_OK (0) or an error code; on error a NUL-terminated message is
 * written into `message` (truncated to `message_len` bytes) when message is not NULL.
 * No Rust panic crosses this boundary.
 */
#ifndef MCDEM_H
#define MCDEM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Version of this ABI; bump when a struct layout or a function signature changes. */
#define MCDEM_ABI_VERSION 8

/** Number of doubles of per-contact history (mcdem_history viewed as a flat array). */
#define MCDEM_HISTORY_LEN 7
/** Number of doubles in mcdem_normal_history. */
#define MCDEM_NORMAL_HISTORY_LEN 6

/** Return codes. */
typedef enum mcdem_status {
    MCDEM_OK = 0,
    /** A parameter is NaN, infinite or outside its allowed range. */
    MCDEM_ERR_INVALID_PARAMETER = 1,
    /** The evaluation produced a non-finite value or an overlap beyond the law's range. */
    MCDEM_ERR_NUMERICAL = 2,
    /** A NULL pointer was passed where an object is required. */
    MCDEM_ERR_NULL_POINTER = 3,
    /** An internal error (a caught Rust panic). */
    MCDEM_ERR_INTERNAL = 4
} mcdem_status;

/** Overlap exponent n of the hysteretic law (docs/model.md §4). */
typedef enum mcdem_exponent {
    /** n = 3/2, the paper's law; stiffnesses in N m^-3/2 (default). */
    MCDEM_EXPONENT_THREE_HALVES = 0,
    /** n = 1, LIGGGHTS `luding`; stiffnesses in N/m, loading_stiffness required. */
    MCDEM_EXPONENT_LINEAR = 1
} mcdem_exponent;

/** How the unloading coefficient k2* depends on the maximum overlap (docs/model.md Eqs. 10, 17). */
typedef enum mcdem_k2_mode {
    /** k2* grows from k1 to k2 with delta_max / delta*_max (default, paper Eq. 10). */
    MCDEM_K2_GROWING = 0,
    /** k2* = k2 always (LIGGGHTS `edinburgh fixKc on`). */
    MCDEM_K2_CONSTANT = 1
} mcdem_k2_mode;

/** How delta_max is lowered on the adhesive branch (docs/model.md Eq. 16). */
typedef enum mcdem_reset_mode {
    /** delta_max = ((k2*+kc)/(k2*-k1))^(1/n) delta (default; LIGGGHTS `luding` for n = 1). */
    MCDEM_RESET_LIGGGHTS = 0,
    /** Solve for the delta_max whose branch passes through the current point (continuous force). */
    MCDEM_RESET_SELF_CONSISTENT = 1,
    /** (k2+kc)/(k2-k1) delta without the exponent: LIGGGHTS `edinburgh` for n = 3/2 (a bug). */
    MCDEM_RESET_LIGGGHTS_LINEAR_BUG = 2
} mcdem_reset_mode;

/** Pair pressure of the multi-contact term (docs/model.md Eqs. 20, 24). */
typedef enum mcdem_pressure_mode {
    /** P = (T_i + T_j)/3 with T = trace of the particle stress (default). */
    MCDEM_PRESSURE_TRACE = 0,
    /** P = tr(s) - en.s.en with s = (sigma_i + sigma_j)/2 (needs the full stress tensors). */
    MCDEM_PRESSURE_LATERAL = 1
} mcdem_pressure_mode;

/** Contact area A of the multi-contact term. */
typedef enum mcdem_area_mode {
    /** A = pi R* delta, the Hertz contact area (default). */
    MCDEM_AREA_HERTZ = 0,
    /** A = pi a^2 with a the radius of the undeformed spheres' intersection circle. */
    MCDEM_AREA_LENS = 1
} mcdem_area_mode;

/** How the two traces combine into the pair pressure. */
typedef enum mcdem_combine_mode {
    /** P = (T_i + T_j)/3, the paper's sum of the two mean pressures (default). */
    MCDEM_COMBINE_SUM = 0,
    /** P = (T_i + T_j)/6, their average. */
    MCDEM_COMBINE_AVERAGE = 1
} mcdem_combine_mode;

/** Particle volume V_i of the stress T_i = S_i / V_i (docs/model.md §5, stress volume). */
typedef enum mcdem_volume_mode {
    /** V_i = 4/3 pi R^3 (default). */
    MCDEM_VOLUME_SPHERE = 0,
    /** The sphere minus half of each of its caps beyond its contact planes. */
    MCDEM_VOLUME_LENS = 1,
    /** The sphere over the local solid fraction min(1, phi0 / <(l/R)^3>). */
    MCDEM_VOLUME_LOCAL = 2
} mcdem_volume_mode;

/** Number of per-particle volume sums of mcdem_volume_terms / mcdem_stress_volume. */
#define MCDEM_VOLUME_SUMS 2

/** Multi-contact term on particle-wall contacts (docs/model.md §5, Walls). */
typedef enum mcdem_wall_mode {
    /** No multi-contact term on wall contacts (default); they still count in T_i. */
    MCDEM_MC_WALL_OFF = 0,
    /** The wall acts as a mirror particle: P = 2 T_i / 3, A = pi R_i delta. */
    MCDEM_MC_WALL_MIRROR = 1
} mcdem_wall_mode;

/** Normal force used by the constant-directional-torque rolling friction (docs/model.md §8). */
typedef enum mcdem_cdt_force {
    /** max(0, F_hys + F0 + F_mc) (default). */
    MCDEM_CDT_ELASTIC_ACTUAL = 0,
    /** k1 delta^n, the virgin-loading force (LIGGGHTS `luding`). */
    MCDEM_CDT_LIGGGHTS_VIRGIN = 1
} mcdem_cdt_force;

/** Tangential model (docs/model.md §7). */
typedef enum mcdem_tangential {
    /** LIGGGHTS `tangential history`: Mindlin spring with Coulomb limit (default). */
    MCDEM_TANGENTIAL_HISTORY = 0,
    /** LIGGGHTS `tangential no_history`: viscous, with Coulomb limit. */
    MCDEM_TANGENTIAL_NO_HISTORY = 1,
    /** No tangential force. */
    MCDEM_TANGENTIAL_OFF = 2
} mcdem_tangential;

/** Rolling model (docs/model.md §8). */
typedef enum mcdem_rolling {
    /** No rolling friction (default). */
    MCDEM_ROLLING_OFF = 0,
    /** LIGGGHTS `rolling_friction cdt`. */
    MCDEM_ROLLING_CDT = 1,
    /** LIGGGHTS `rolling_friction epsd2`: spring k_r = k_t R*^2 capped at the CDT torque. */
    MCDEM_ROLLING_EPSD2 = 2
} mcdem_rolling;

/** Branch of the hysteretic normal law on which an evaluation landed. */
typedef enum mcdem_branch {
    /** No contact (overlap <= 0). */
    MCDEM_BRANCH_NONE = 0,
    /** Purely elastic law (k2 <= k1): F = k1 delta^n. */
    MCDEM_BRANCH_ELASTIC = 1,
    /** Virgin loading: F = k1 delta^n. */
    MCDEM_BRANCH_LOADING = 2,
    /** Un/reloading on the k2* branch. */
    MCDEM_BRANCH_UNLOADING = 3,
    /** Adhesive branch F = -kc delta^n (delta_max was reset). */
    MCDEM_BRANCH_ADHESIVE = 4,
    /** Saturated plastic overlap (delta_max >= delta*_max): elastic with k2. */
    MCDEM_BRANCH_SATURATED = 5
} mcdem_branch;

/** What an engine does with the largest multi-contact feedback gain of a force evaluation
 *  (docs/model.md §11.4 D1): the verdict of mcdem_gain_check. */
typedef enum mcdem_gain_verdict {
    /** g <= 0.5: go on. */
    MCDEM_GAIN_OK = 0,
    /** 0.5 < g < 0.95: the lagged evaluation is close to its stability limit; warn once. */
    MCDEM_GAIN_WARN = 1,
    /** g >= 0.95: the model is ill-posed; stop the run with the message. */
    MCDEM_GAIN_STOP = 2
} mcdem_gain_verdict;

/** What an engine does with the contact-stiffness ratio C = dt/(2/omega_max) of the current
 *  contacts while a run goes on (docs/model.md §12): the verdict of mcdem_stability_check. */
typedef enum mcdem_stability_verdict {
    /** C at most max(0.5, the C the run started with): go on. */
    MCDEM_STABILITY_OK = 0,
    /** Above that, below 1: the contacts have stiffened; warn once. */
    MCDEM_STABILITY_WARN = 1,
    /** C >= 1: the integration is unstable; stop the run with the message. */
    MCDEM_STABILITY_STOP = 2
} mcdem_stability_verdict;

/** The law's options (docs/model.md decisions table). Fields hold the enums above as int32_t. */
typedef struct mcdem_options {
    int32_t exponent;           /**< mcdem_exponent */
    int32_t k2_mode;            /**< mcdem_k2_mode */
    int32_t reset;              /**< mcdem_reset_mode */
    int32_t pressure;           /**< mcdem_pressure_mode */
    int32_t mc_wall;            /**< mcdem_wall_mode */
    int32_t cdt_force;          /**< mcdem_cdt_force */
    int32_t tangential;         /**< mcdem_tangential */
    int32_t rolling;            /**< mcdem_rolling */
    int32_t tangential_damping; /**< 1: tangential viscous damping on (default), 0: off */
    int32_t limit_force;        /**< 1: clamp the total normal force at >= 0; default 0 */
    int32_t torsion_torque;     /**< 1: keep the torsional part of the CDT torque; default 0 */
    int32_t clamp_pressure;     /**< 1: clamp the pair pressure P at >= 0; default 0 */
    int32_t mc_area;            /**< mcdem_area_mode */
    int32_t mc_combine;         /**< mcdem_combine_mode */
    int32_t mc_volume;          /**< mcdem_volume_mode */
} mcdem_options;

/** Per-atom-type material (LIGGGHTS per-type properties). */
typedef struct mcdem_material {
    double youngs_modulus; /**< youngsModulus, Pa, > 0 */
    double poissons_ratio; /**< poissonsRatio, [0, 0.5] (LIGGGHTS 3.8 accepts 0.5) */
} mcdem_material;

/** Per-type-pair coefficients (LIGGGHTS per-type-pair properties). */
typedef struct mcdem_pair_coefficients {
    double coefficient_restitution;      /**< coefficientRestitution, (0.05, 1] */
    double coefficient_friction;         /**< coefficientFriction (sliding), >= 0 */
    double coefficient_rolling_friction; /**< coefficientRollingFriction, >= 0 */
    double unloading_stiffness;          /**< UnloadingStiffness = k2/k1, >= 1 */
    double adhesion_stiffness;           /**< coefficientAdhesionStiffness = kc/k1, >= 0 */
    double plasticity_depth;             /**< coefficientPlasticityDepth = phi_f, (0, 1) */
    double pull_off_force;               /**< pullOffForce = F0, N (attractive if < 0) */
    double multicontact_prefactor;       /**< multicontactPrefactor = beta, >= 0 */
    double loading_stiffness;            /**< LoadingStiffness = k1, N/m; linear exponent only, else 0 */
} mcdem_pair_coefficients;

/** Validated pair law with precomputed constants (opaque). One per type pair, or per particle
 *  type and wall type. Immutable after creation, safe to share between threads. */
typedef struct mcdem_law mcdem_law;

/** Per-contact history. Zero-initialise at contact creation. As a flat array of
 *  MCDEM_HISTORY_LEN doubles: [delta_max, xi_x, xi_y, xi_z, Mr_x, Mr_y, Mr_z]. */
typedef struct mcdem_history {
    double delta_max;                  /**< maximum overlap of the current contact, m */
    double tangential_displacement[3]; /**< accumulated tangential displacement xi, m */
    double rolling_torque[3];          /**< EPSD2 spring rolling torque (on j; i gets -Mr), N m */
} mcdem_history;

/** One contact, seen from particle i. */
typedef struct mcdem_contact_input {
    double normal[3];     /**< unit normal from j (or the wall) to i */
    double overlap;       /**< delta = R_i + R_j - |x_i - x_j| (wall: R_i - distance), m */
    double radius_i;      /**< m */
    double radius_j;      /**< m; ignored for walls */
    double mass_i;        /**< kg */
    double mass_j;        /**< kg; <= 0 means immovable (m* = m_i); ignored for walls */
    double velocity_i[3]; /**< m/s */
    double velocity_j[3]; /**< m/s; for a wall: the wall's velocity at the contact */
    double omega_i[3];    /**< rad/s */
    double omega_j[3];    /**< rad/s; ignored for walls */
    double trace_i;       /**< tr sigma_i, Pa, compression positive (previous step) */
    double trace_j;       /**< tr sigma_j, Pa; ignored for walls */
    const double *stress_i; /**< sigma_i as xx,yy,zz,xy,xz,yz (Pa); lateral pressure only, else NULL */
    const double *stress_j; /**< sigma_j likewise; lateral pressure only, else NULL */
    double dt;            /**< time step, s (tangential history increment) */
    int32_t update_history; /**< 1: advance the history; 0: evaluate without side effects */
} mcdem_contact_input;

/** Everything a LIGGGHTS normal model writes back, and the full contact result. */
typedef struct mcdem_contact_output {
    double fn;             /**< total normal force F_hys + F0 + F_mc + F_d, N (repulsive +) */
    double fn_elastic;     /**< F_hys + F0 + F_mc, N: enters the particle stress */
    double f_hysteretic;   /**< F_hys + F0, N */
    double f_multicontact; /**< F_mc = beta nu A P, N */
    double f_damping;      /**< F_d = -gamman vn, N */
    double kn;             /**< LIGGGHTS' kn: (CDT normal force)/delta, N/m, so kn*delta feeds rolling */
    double kt;             /**< tangential stiffness 8 G* sqrt(R* delta), N/m (n = 1: k1) */
    double gamman;         /**< normal damping coefficient, N s/m */
    double gammat;         /**< tangential damping coefficient, N s/m */
    double sn;             /**< tangent stiffness used for damping, N/m */
    double unloading_coefficient; /**< current k2* (N m^-n) */
    double delta_max;      /**< delta_max after this evaluation, m */
    double force_i[3];     /**< total force on i (normal + tangential), N; j receives -force_i */
    double tangential_force[3]; /**< tangential force on i, N */
    double torque_i[3];    /**< torque on i (tangential + rolling), N m */
    double torque_j[3];    /**< torque on j, N m (0 for walls) */
    double stress_i;       /**< contribution l_i * fn_elastic to S_i = sum l F (docs/model.md Eq. 22), N m */
    double stress_j;       /**< contribution l_j * fn_elastic to S_j, N m (0 for walls) */
    double gain_i;         /**< beta nu c A l_i, this contact's share of the gain numerator of i, m^3 */
    double gain_j;         /**< beta nu c A l_j, m^3 (0 for walls) */
    int32_t branch;        /**< mcdem_branch */
    int32_t sliding;       /**< 1 if the Coulomb limit was active */
} mcdem_contact_output;

/** Per-contact storage of the lean normal evaluation, MCDEM_NORMAL_HISTORY_LEN doubles, all 0 for
 *  a new contact (a LIGGGHTS model reserves them as consecutive contact history values).
 *  Besides delta_max it keeps the contact's constants that cost a division or a square root,
 *  with the radii they were made for: mcdem_normal_evaluate computes them at the first
 *  evaluation and again only when a radius changes, and gives the same results as without
 *  them. A caller only ever writes delta_max (0 when the contact separates). */
typedef struct mcdem_normal_history {
    double delta_max;             /**< maximum overlap of the current contact, m */
    double radius_sum;            /**< R_i + R_j the constants below belong to, m (0: none yet) */
    double radius_product;        /**< R_i R_j, m^2 */
    double effective_radius;      /**< R*, m */
    double sqrt_effective_radius; /**< sqrt(R*), m^(1/2) */
    double unloading_slope;       /**< (k2 - k1)/delta*_max, N m^-(n+1) */
} mcdem_normal_history;

/** Result of the lean normal evaluation (fields as in mcdem_contact_output). */
typedef struct mcdem_normal_output {
    double fn;         /**< total normal force, N (repulsive +) */
    double fn_elastic; /**< F_hys + F0 + F_mc, N */
    double kn;         /**< LIGGGHTS' kn, N/m (kn*delta is the CDT normal force) */
    double kt;         /**< tangential stiffness, N/m */
    double gamman;     /**< N s/m */
    double gammat;     /**< N s/m */
    double stress_i;   /**< l_i * fn_elastic, N m */
    double stress_j;   /**< l_j * fn_elastic, N m (0 for walls) */
    double gain_i;     /**< beta nu c A l_i, share of the gain numerator of i, m^3 */
    double gain_j;     /**< beta nu c A l_j, m^3 (0 for walls) */
    int32_t branch;    /**< mcdem_branch */
} mcdem_normal_output;

/** Fill `options` with the defaults of the decisions table. */
void mcdem_options_default(mcdem_options *options);

/** Create a validated pair law for particle types i and j (is_wall = 0), or for a particle of
 *  material i against a wall of material j (is_wall = 1). */
mcdem_status mcdem_law_new(const mcdem_material *material_i, const mcdem_material *material_j,
                           const mcdem_pair_coefficients *coefficients,
                           const mcdem_options *options, int32_t is_wall, mcdem_law **out,
                           char *message, size_t message_len);

/** Free a law created by mcdem_law_new (NULL is allowed). */
void mcdem_law_free(mcdem_law *law);

/** Evaluate one contact. `history` is read, and advanced when input->update_history is 1. */
mcdem_status mcdem_contact_evaluate(const mcdem_law *law, const mcdem_contact_input *input,
                                    mcdem_history *history, mcdem_contact_output *output,
                                    char *message, size_t message_len);

/** Evaluate the normal part of one contact: what a LIGGGHTS normal model needs (no tangential
 *  or rolling work; the lean call). The contact's inputs are scalar arguments, so that they
 *  arrive in registers (x86-64 System V: all eight doubles and all six other arguments):
 *    overlap          delta, m
 *    radius_i         m
 *    radius_j         m; ignored for walls
 *    mass_i           kg
 *    mass_j           kg; <= 0 means an immovable partner (m* = m_i); ignored for walls
 *    normal_velocity  (v_i - v_j) . normal, m/s (negative when approaching)
 *    trace_i          tr sigma_i of the previous step, Pa (compression positive)
 *    trace_j          tr sigma_j, Pa; ignored for walls
 *    update_history   1: store the new delta_max; 0: evaluate without side effects
 *  `history` is the contact's storage: read, and written only when update_history is 1
 *  (delta_max advanced, the constants stored when they were made). Not available with the
 *  lateral pressure variant. */
mcdem_status mcdem_normal_evaluate(const mcdem_law *law, double overlap, double radius_i,
                                   double radius_j, double mass_i, double mass_j,
                                   double normal_velocity, double trace_i, double trace_j,
                                   int32_t update_history, mcdem_normal_history *history,
                                   mcdem_normal_output *output, char *message, size_t message_len);

/** Evaluate the normal part of one contact with the particle stress tensors, for the lateral
 *  pressure variant (docs/model.md Eq. 24); arguments as mcdem_normal_evaluate, and
 *    normal     unit normal from j (or the wall) to i
 *    stress_i   sigma_i of the previous step as xx, yy, zz, xy, xz, yz, Pa (compression +)
 *    stress_j   sigma_j likewise; ignored for walls (may then be NULL) */
mcdem_status mcdem_normal_evaluate_tensor(const mcdem_law *law, double overlap, double radius_i,
                                          double radius_j, double mass_i, double mass_j,
                                          double normal_velocity, double trace_i, double trace_j,
                                          const double normal[3], const double stress_i[6],
                                          const double stress_j[6], int32_t update_history,
                                          mcdem_normal_history *history,
                                          mcdem_normal_output *output, char *message,
                                          size_t message_len);

/** Particle volume 4/3 pi R^3 (m^3): the stress volume of mcdem_volume_mode SPHERE. */
double mcdem_particle_volume(double radius);

/** The particle stress T_i = S_i / V_i (Pa, docs/model.md Eq. 22) from the particle's sum
 *  S_i = sum of l F_n,el over its contacts of the pass (N m) and its stress volume V_i (m^3,
 *  mcdem_particle_volume or mcdem_stress_volume); each component of the stress tensor sum gives
 *  the same component of sigma_i. */
double mcdem_particle_stress(double sum, double volume);

/** The multi-contact feedback gain g_i = 2 gain_sum / (3 V_i) of a particle (docs/model.md
 *  Eq. 37): gain_sum is the sum of the gain numerators (gain_i / gain_j of the outputs, m^3) of
 *  its contacts, radius its radius (m). */
double mcdem_particle_gain(double gain_sum, double radius);

/** The same gain with the particle's stress volume `volume` (m^3, from mcdem_stress_volume) in
 *  place of the sphere's: for the variants mc_volume lens|local. */
double mcdem_particle_gain_volume(double gain_sum, double volume);

/** 1 if the gain `gain` ties with the largest gain `max` (within a relative 1e-9), else 0. The
 *  particle a message names is the lowest id among those that tie, so that engines that round
 *  differently name the same one. */
int32_t mcdem_gain_ties(double gain, double max);

/** The verdict (mcdem_gain_verdict) on the largest gain `gain` of the force evaluation at
 *  `step`, reached by the particle with id `particle`. For MCDEM_GAIN_WARN and MCDEM_GAIN_STOP
 *  the message (the same as mcdem run's) is written into `message` (truncated to `message_len`
 *  bytes) when message is not NULL; for MCDEM_GAIN_OK it is left alone. */
int32_t mcdem_gain_check(double gain, int64_t particle, int64_t step, char *message,
                         size_t message_len);

/** The line mcdem run prints after every thermo output when a law has a multi-contact term,
 *  "multi-contact gain: max G (particle ID), mean M (limit 0.95)": `max` the largest gain of the
 *  force evaluation, `particle` the id named for it (mcdem_gain_ties), `mean` the mean gain over
 *  all particles. Written into `message` (NUL-terminated, truncated to `message_len` bytes) when
 *  message is not NULL. */
void mcdem_gain_report(double max, int64_t particle, double mean, char *message,
                       size_t message_len);

/** Normal tangent stiffness of one contact for the time-step estimate (docs/model.md §12), N/m:
 *  max(n k2* delta^(n-1), 2 E* sqrt(R* delta)) plus the multi-contact term's beta nu c pi R* P.
 *  delta_max is the contact's maximum overlap (its history), trace_i / trace_j the particle
 *  stress traces of the evaluation (Pa; trace_j ignored for walls). NaN if law is NULL. */
double mcdem_contact_stiffness(const mcdem_law *law, double overlap, double radius_i,
                               double radius_j, double delta_max, double trace_i, double trace_j);

/** K_i of a particle from the sum of its contacts' mcdem_contact_stiffness and its gain g_i:
 *  the sum / (1 - g_i), g_i capped at 0.95 (N/m). */
double mcdem_particle_stiffness(double stiffness_sum, double gain);

/** The Rayleigh time step pi R sqrt(rho/G)/(0.1631 nu + 0.8766) of one particle (s), G = E/(2(1+nu));
 *  NaN when a value is out of its range. */
double mcdem_rayleigh_timestep(double radius, double density, double youngs_modulus,
                               double poissons_ratio);

/** 1 when the time step `dt` (s) exceeds `rayleigh`, the smallest Rayleigh time step of the
 *  particles: the run is refused, as mcdem run refuses it, and the message is written into
 *  `message` when it is not NULL; else 0. */
int32_t mcdem_rayleigh_check(double dt, double rayleigh, char *message, size_t message_len);

/** C = dt / (2/omega_max) from the time step (s) and omega_max^2 = max_i K_i/m_i (1/s^2). */
double mcdem_stability_ratio(double dt, double omega_sq_max);

/** The verdict (mcdem_stability_verdict) on the ratio C = `ratio` at `step` with the time step
 *  `dt`, the run having started at C = `start` (0 without contacts then); `particle` is the id
 *  of the particle with the largest K_i/m_i, `partner` the id at the other side of its stiffest
 *  contact (negative: a wall). For MCDEM_STABILITY_WARN and MCDEM_STABILITY_STOP the message
 *  (the same as mcdem run's) is written into `message` when it is not NULL. */
int32_t mcdem_stability_check(double ratio, double start, double dt, int64_t step,
                              int64_t particle, int64_t partner, char *message,
                              size_t message_len);

/** One contact's MCDEM_VOLUME_SUMS terms in the volume sums of particle i (radius_i; partner
 *  radius_j, ignored when is_wall = 1; overlap delta) for the stress volume `mode`
 *  (mcdem_volume_mode); both 0 for SPHERE. A particle's sums over all its particle and wall
 *  contacts give its volume through mcdem_stress_volume. */
mcdem_status mcdem_volume_terms(int32_t mode, double radius_i, double radius_j, double overlap,
                                int32_t is_wall, double terms[2]);

/** The stress volume V_i (m^3) of a particle of radius `radius` with the volume sums `sums`
 *  (mcdem_volume_terms added over its contacts of the pass): T_i = S_i / V_i. */
mcdem_status mcdem_stress_volume(int32_t mode, double radius, const double sums[2],
                                 double *volume);

/** One contact's term l F_n,el n (x) n in V_i sigma_i (xx, yy, zz, xy, xz, yz; N m) from its
 *  trace contribution `stress` (mcdem_normal_output stress_i or stress_j) and the contact's
 *  unit normal. */
void mcdem_stress_tensor_contribution(double stress, const double normal[3], double out[6]);


/* ---------------------------------------------------------------------------------------------
 * The law's table of parameters and settings (src/law/table.rs): a client names nothing itself.
 * It lists them (mcdem_parameter_describe, mcdem_setting_describe), sets parameters and options
 * by their names (mcdem_parameter_set, mcdem_option_set) and checks a deck's value
 * (mcdem_setting_check); the messages are mcdem run's. The strings of the descriptions are
 * static (NUL-terminated, valid for the life of the program).
 * ------------------------------------------------------------------------------------------- */

/** When a deck must give a pair parameter (mcdem_parameter_info.need). */
typedef enum mcdem_need {
    /** Always. */
    MCDEM_NEED_ALWAYS = 0,
    /** With a tangential model, or the mcdem normal model. */
    MCDEM_NEED_FRICTION = 1,
    /** With a rolling model. */
    MCDEM_NEED_ROLLING = 2,
    /** With the mcdem normal model. */
    MCDEM_NEED_MCDEM = 3,
    /** Never: the default stands where it is not given (the mcdem normal model reads it). */
    MCDEM_NEED_OPTIONAL = 4,
    /** With the linear overlap exponent (and then only). */
    MCDEM_NEED_LINEAR_EXPONENT = 5
} mcdem_need;

/** One parameter of the law (a LIGGGHTS global property). */
typedef struct mcdem_parameter_info {
    const char *name;        /**< the property's name, e.g. "UnloadingStiffness" */
    const char *symbol;      /**< its symbol in docs/model.md, e.g. "k2/k1" */
    const char *unit;        /**< SI unit ("1" for a ratio) */
    const char *allowed;     /**< the allowed range in words, as the messages say it */
    const char *description; /**< what it is */
    double default_value;    /**< the value where it is not given (has_default = 1) */
    int32_t has_default;     /**< 1 if default_value applies, 0: required */
    int32_t need;            /**< mcdem_need (pair parameters) */
    int32_t per_type;        /**< 1: per atom type (mcdem_material); 0: per type pair */
} mcdem_parameter_info;

/** Number of parameters: the per-type ones first, then the per-type-pair ones. */
int32_t mcdem_parameter_count(void);

/** Describe parameter `index` (0 .. mcdem_parameter_count() - 1) into `info`;
 *  MCDEM_ERR_INVALID_PARAMETER for another index. */
mcdem_status mcdem_parameter_describe(int32_t index, mcdem_parameter_info *info);

/** Set the parameter `name` to `value` in `material` (a per-type parameter) or in
 *  `coefficients` (a per-type-pair one; the other pointer may be NULL). The range is checked by
 *  mcdem_law_new; an unknown name is MCDEM_ERR_INVALID_PARAMETER with a message. */
mcdem_status mcdem_parameter_set(mcdem_material *material, mcdem_pair_coefficients *coefficients,
                                 const char *name, double value, char *message,
                                 size_t message_len);

/** What a setting's value may be (mcdem_setting_info.kind). */
typedef enum mcdem_setting_kind {
    /** One of a list of names. */
    MCDEM_SETTING_CHOICE = 0,
    /** A switch: on|off (or yes|no), LIGGGHTS' on/off settings. */
    MCDEM_SETTING_ON_OFF = 1,
    /** A number. */
    MCDEM_SETTING_NUMBER = 2
} mcdem_setting_kind;

/** The normal models of mcdem_setting_info.models (bits). */
#define MCDEM_MODEL_MCDEM 1
#define MCDEM_MODEL_HERTZ 2
#define MCDEM_MODEL_HOOKE 4

/** One setting of a model chain (`KEYWORD VALUE` after the model keywords of pair_style gran or
 *  fix wall/gran): an option of the law, the multi-contact evaluation or the wall's geometry. */
typedef struct mcdem_setting_info {
    const char *name;          /**< the deck's keyword, e.g. "k2_mode" */
    const char *field;         /**< the name in the law's option line (a field of mcdem_options) */
    const char *values;        /**< the allowed values in words: "one of a|b", "on or off", a range */
    const char *default_value; /**< the default, as a deck writes it */
    const char *description;   /**< what it is */
    int32_t kind;              /**< mcdem_setting_kind */
    int32_t models;            /**< the normal models that accept it (MCDEM_MODEL_* bits) */
    int32_t by_model;          /**< 1: given by the chain's own keyword (tangential, rolling_friction) */
    int32_t plugin;            /**< 1: the LIGGGHTS plugin implements it; 0: mcdem run only */
    int32_t option;            /**< 1: a field of mcdem_options, set by mcdem_option_set */
} mcdem_setting_info;

/** Number of settings. */
int32_t mcdem_setting_count(void);

/** Describe setting `index` (0 .. mcdem_setting_count() - 1) into `info`;
 *  MCDEM_ERR_INVALID_PARAMETER for another index. */
mcdem_status mcdem_setting_describe(int32_t index, mcdem_setting_info *info);

/** The name the law writes for the value `code` of the choice or on/off setting `index` (static;
 *  NULL if there is none). The options' rows come first, in the order of the fields of
 *  mcdem_options: the row of a field is offsetof(mcdem_options, field) / sizeof(int32_t). */
const char *mcdem_setting_value_name(int32_t index, int32_t code);

/** Check the deck's `value` of the setting `name`: MCDEM_OK, or MCDEM_ERR_INVALID_PARAMETER with
 *  the message naming the setting and what it takes (e.g. "k2_mode 'x': the value must be one of
 *  growing|constant"), also for a name that is no setting. */
mcdem_status mcdem_setting_check(const char *name, const char *value, char *message,
                                 size_t message_len);

/** Set the option `name` of `options` from the deck's `value`, checked as mcdem_setting_check;
 *  a setting that is not a field of mcdem_options is checked only. */
mcdem_status mcdem_option_set(mcdem_options *options, const char *name, const char *value,
                              char *message, size_t message_len);

/** The law's option line of `options` ("exponent=3/2 k2_mode=growing ...", as mcdem run prints
 *  it), NUL-terminated and truncated to `text_len` bytes; an invalid code is reported as
 *  mcdem_law_new reports it. */
mcdem_status mcdem_options_describe(const mcdem_options *options, char *text, size_t text_len);

#ifdef __cplusplus
}
#endif

#endif /* MCDEM_H */
