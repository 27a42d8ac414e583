// A C++ client of the mcdem C ABI (mcdem.h). The Rust tests in tests/abi.rs call these
// functions and compare what C++ got through the ABI with the Rust law called directly.
#include "mcdem.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

namespace {

// Owns one mcdem_law; throws with the library's message when creation fails.
class Law {
public:
    Law(const mcdem_material &i, const mcdem_material &j, const mcdem_pair_coefficients &c,
        const mcdem_options &o, bool wall) {
        char message[256];
        status_ = mcdem_law_new(&i, &j, &c, &o, wall ? 1 : 0, &law_, message, sizeof message);
        if (status_ != MCDEM_OK) throw std::runtime_error(message);
    }
    ~Law() { mcdem_law_free(law_); }
    Law(const Law &) = delete;
    Law &operator=(const Law &) = delete;

    const mcdem_law *get() const { return law_; }

    mcdem_contact_output evaluate(const mcdem_contact_input &in, mcdem_history &h) const {
        mcdem_contact_output out;
        char message[256];
        const int status = mcdem_contact_evaluate(law_, &in, &h, &out, message, sizeof message);
        if (status != MCDEM_OK) throw std::runtime_error(message);
        return out;
    }

private:
    mcdem_law *law_ = nullptr;
    int status_ = MCDEM_OK;
};

const double kRadius = 1e-4;  // m, docs/model.md §17 common set-up
const double kDensity = 1541.1;

double mass(double r) { return kDensity * 4.0 / 3.0 * M_PI * r * r * r; }

mcdem_material particle() { return mcdem_material{2.58e8, 0.3}; }
mcdem_material wall() { return mcdem_material{7.62e10, 0.31}; }

mcdem_pair_coefficients paper(double restitution, double beta) {
    mcdem_pair_coefficients c;
    c.coefficient_restitution = restitution;
    c.coefficient_friction = 0.561;
    c.coefficient_rolling_friction = 0.3;
    c.unloading_stiffness = 120.0;
    c.adhesion_stiffness = 0.5;
    c.plasticity_depth = 0.99;
    c.pull_off_force = 0.0;
    c.multicontact_prefactor = beta;
    c.loading_stiffness = 0.0;
    return c;
}

mcdem_contact_input contact(double overlap) {
    mcdem_contact_input in;
    std::memset(&in, 0, sizeof in);
    in.normal[0] = 1.0;
    in.overlap = overlap;
    in.radius_i = kRadius;
    in.radius_j = kRadius;
    in.mass_i = mass(kRadius);
    in.mass_j = mass(kRadius);
    in.dt = 1e-8;
    in.update_history = 1;
    return in;
}

void copy_message(const std::exception &e, char *buffer, size_t len) {
    if (buffer && len) {
        std::strncpy(buffer, e.what(), len - 1);
        buffer[len - 1] = 0;
    }
}

}  // namespace

extern "C" {

// 1 if mcdem_options_default gives the decisions table of docs/model.md.
int mcdem_cpp_defaults_ok() {
    mcdem_options o;
    std::memset(&o, 0xff, sizeof o);
    mcdem_options_default(&o);
    return o.exponent == MCDEM_EXPONENT_THREE_HALVES && o.k2_mode == MCDEM_K2_GROWING &&
           o.reset == MCDEM_RESET_LIGGGHTS && o.pressure == MCDEM_PRESSURE_TRACE &&
           o.mc_wall == MCDEM_MC_WALL_OFF && o.cdt_force == MCDEM_CDT_ELASTIC_ACTUAL &&
           o.tangential == MCDEM_TANGENTIAL_HISTORY && o.rolling == MCDEM_ROLLING_OFF &&
           o.tangential_damping == 1 && o.limit_force == 0 && o.torsion_torque == 0 &&
           o.clamp_pressure == 0 && o.mc_area == MCDEM_AREA_HERTZ &&
           o.mc_combine == MCDEM_COMBINE_SUM && o.mc_volume == MCDEM_VOLUME_SPHERE;
}

// Creation with a bad coefficient of restitution: returns the status, the message in buffer.
int mcdem_cpp_invalid_restitution(char *buffer, size_t len) {
    mcdem_options o;
    mcdem_options_default(&o);
    mcdem_pair_coefficients c = paper(0.01, 1.3);
    mcdem_material m = particle();
    mcdem_law *law = nullptr;
    const int status = mcdem_law_new(&m, &m, &c, &o, 0, &law, buffer, len);
    mcdem_law_free(law);
    return status;
}

// The docs/model.md T3 path (quasi-static, default options): forces, branches, delta_max.
int mcdem_cpp_t3_path(const double *overlaps, int n, double *forces, int *branches,
                      double *max_overlaps, char *buffer, size_t len) {
    try {
        mcdem_options o;
        mcdem_options_default(&o);
        Law law(particle(), particle(), paper(1.0, 0.0), o, false);
        mcdem_history h = {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        for (int k = 0; k < n; ++k) {
            const mcdem_contact_output out = law.evaluate(contact(overlaps[k]), h);
            forces[k] = out.fn;
            branches[k] = out.branch;
            max_overlaps[k] = h.delta_max;
        }
        return 0;
    } catch (const std::exception &e) {
        copy_message(e, buffer, len);
        return 1;
    }
}

// docs/model.md T11 (Hertz, tangential history, CDT) replayed through the ABI. Writes f_y and
// tau_z of i and j at steps 1000, 5000, 9000, 10000 and 12001 (15 values), the slip step.
int mcdem_cpp_t11(double *values, int *slip_step, char *buffer, size_t len) {
    try {
        mcdem_options o;
        mcdem_options_default(&o);
        o.rolling = MCDEM_ROLLING_CDT;
        mcdem_pair_coefficients c = paper(0.352, 0.0);
        c.unloading_stiffness = 1.0;
        c.adhesion_stiffness = 0.0;
        c.plasticity_depth = 0.5;
        Law law(particle(), particle(), c, o, false);
        mcdem_history h = {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        const int report[5] = {1000, 5000, 9000, 10000, 12001};
        int r = 0;
        double y = 0.0;
        *slip_step = -1;
        for (int step = 1; step <= 12003; ++step) {
            const bool moving = step <= 12000;
            if (moving) y = step * 1e-8 * 0.01;
            const double xj[3] = {1.98e-4, y, 0.0};
            const double dist = std::sqrt(xj[0] * xj[0] + xj[1] * xj[1] + xj[2] * xj[2]);
            mcdem_contact_input in = contact(2.0 * kRadius - dist);
            for (int d = 0; d < 3; ++d) in.normal[d] = -xj[d] / dist;
            if (moving) in.velocity_j[1] = 0.01;
            else in.omega_j[2] = 100.0;
            const mcdem_contact_output out = law.evaluate(in, h);
            if (out.sliding && *slip_step < 0) *slip_step = step;
            if (r < 5 && step == report[r]) {
                values[3 * r] = out.force_i[1];
                values[3 * r + 1] = out.torque_i[2];
                values[3 * r + 2] = out.torque_j[2];
                ++r;
            }
        }
        return 0;
    } catch (const std::exception &e) {
        copy_message(e, buffer, len);
        return 1;
    }
}

// EPSD2 through the ABI: a 2 um contact with omega_i = (0, w, 0) rad/s for `steps` steps; writes
// the stored rolling torque and tau_i, tau_j (y components) after each step.
int mcdem_cpp_epsd2(int steps, double w, double *stored, double *torque_i, double *torque_j,
                    char *buffer, size_t len) {
    try {
        mcdem_options o;
        mcdem_options_default(&o);
        o.rolling = MCDEM_ROLLING_EPSD2;
        Law law(particle(), particle(), paper(0.352, 0.0), o, false);
        mcdem_history h = {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        for (int k = 0; k < steps; ++k) {
            mcdem_contact_input in = contact(2e-6);
            in.omega_i[1] = w;
            const mcdem_contact_output out = law.evaluate(in, h);
            stored[k] = h.rolling_torque[1];
            torque_i[k] = out.torque_i[1];
            torque_j[k] = out.torque_j[1];
        }
        return 0;
    } catch (const std::exception &e) {
        copy_message(e, buffer, len);
        return 1;
    }
}

// docs/model.md T9: MCC-A particle against the plate material at overlap delta (m).
double mcdem_cpp_wall_force(double overlap) {
    mcdem_options o;
    mcdem_options_default(&o);
    Law law(particle(), wall(), paper(1.0, 0.0), o, true);
    mcdem_history h = {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    mcdem_contact_input in = contact(overlap);
    in.normal[0] = 0.0;
    in.normal[2] = 1.0;
    return law.evaluate(in, h).fn;
}

// An overlap beyond the law's range: returns the status, the message in buffer.
int mcdem_cpp_overlap_error(char *buffer, size_t len) {
    mcdem_options o;
    mcdem_options_default(&o);
    mcdem_material m = particle();
    mcdem_pair_coefficients c = paper(0.352, 1.3);
    mcdem_law *law = nullptr;
    if (mcdem_law_new(&m, &m, &c, &o, 0, &law, buffer, len) != MCDEM_OK) return -1;
    mcdem_history h = {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    mcdem_contact_input in = contact(2.0 * kRadius);
    mcdem_contact_output out;
    const int status = mcdem_contact_evaluate(law, &in, &h, &out, buffer, len);
    mcdem_law_free(law);
    return status;
}

// The flat history view: MCDEM_HISTORY_LEN doubles, delta_max first.
int mcdem_cpp_history_layout() {
    return sizeof(mcdem_history) == MCDEM_HISTORY_LEN * sizeof(double) &&
           offsetof(mcdem_history, delta_max) == 0;
}

// The lean normal call along a path of overlaps with damping and particle stresses; R_j
// becomes 0.8 R from step `change` on (the stored constants must follow). Per step: the force
// of a call with update_history 0 (which must leave the history as it was: else returns 2),
// then the advancing call's force and the history after it (MCDEM_NORMAL_HISTORY_LEN values).
int mcdem_cpp_normal_path(const double *overlaps, int n, int change, double *probe_forces,
                          double *forces, double *histories, char *buffer, size_t len) {
    try {
        mcdem_options o;
        mcdem_options_default(&o);
        Law law(particle(), particle(), paper(0.352, 1.3), o, false);
        mcdem_normal_history h;
        std::memset(&h, 0, sizeof h);
        for (int k = 0; k < n; ++k) {
            const double radius_j = k < change ? kRadius : 0.8 * kRadius;
            mcdem_normal_output out;
            auto evaluate = [&](int32_t update_history) {
                return mcdem_normal_evaluate(law.get(), overlaps[k], kRadius, radius_j,
                                             mass(kRadius), mass(radius_j), -0.01, 1e6, 2e6,
                                             update_history, &h, &out, buffer, len);
            };
            const mcdem_normal_history before = h;
            if (evaluate(0) != MCDEM_OK) return 1;
            if (std::memcmp(&before, &h, sizeof h) != 0) return 2;
            probe_forces[k] = out.fn;
            if (evaluate(1) != MCDEM_OK) return 1;
            forces[k] = out.fn;
            std::memcpy(histories + k * MCDEM_NORMAL_HISTORY_LEN, &h, sizeof h);
        }
        return 0;
    } catch (const std::exception &e) {
        copy_message(e, buffer, len);
        return 1;
    }
}

// The lean history as a flat array: MCDEM_NORMAL_HISTORY_LEN doubles, delta_max first.
int mcdem_cpp_normal_history_layout() {
    return sizeof(mcdem_normal_history) == MCDEM_NORMAL_HISTORY_LEN * sizeof(double) &&
           offsetof(mcdem_normal_history, delta_max) == 0;
}

// The gain check as the LIGGGHTS plugin makes it: g of a particle from its summed numerators,
// the tie test, then the verdict and its message on the largest gain.
int mcdem_cpp_gain_check(double gain_sum, double radius, int64_t particle, int64_t step,
                         double *gain, int *ties, char *buffer, size_t len) {
    *gain = mcdem_particle_gain(gain_sum, radius);
    *ties = mcdem_gain_ties(*gain * (1.0 - 1e-12), *gain);
    return mcdem_gain_check(*gain, particle, step, buffer, len);
}

// The plugin's stability watch on one contact: the paper law (beta 1.3) between two particles of
// the common set-up at `overlap` with delta_max and traces, the particle's K with `gain`, C for
// `dt`, and the verdict (message in buffer).
int mcdem_cpp_stability(double overlap, double delta_max, double trace_i, double trace_j,
                        double gain, double dt, double *stiffness, double *ratio, char *buffer,
                        size_t len) {
    mcdem_options o;
    mcdem_options_default(&o);
    Law law(particle(), particle(), paper(0.352, 1.3), o, false);
    *stiffness = mcdem_contact_stiffness(law.get(), overlap, kRadius, kRadius, delta_max, trace_i,
                                         trace_j);
    const double k = mcdem_particle_stiffness(*stiffness, gain);
    *ratio = mcdem_stability_ratio(dt, k / mass(kRadius));
    return mcdem_stability_check(*ratio, 0.1, dt, 500, 3, 8, buffer, len);
}

// The law's table through the ABI, as the LIGGGHTS plugin uses it: every setting's default
// passes mcdem_setting_check; the options k2_mode constant and limitForce on set by name give
// the enum values and the law's option line (into buffer). Returns the number of settings, or
// -1 when a check fails.
int mcdem_cpp_settings(char *buffer, size_t len) {
    const int n = mcdem_setting_count();
    char message[256];
    for (int k = 0; k < n; ++k) {
        mcdem_setting_info info;
        if (mcdem_setting_describe(k, &info) != MCDEM_OK) return -1;
        if (mcdem_setting_check(info.name, info.default_value, message, sizeof message) != MCDEM_OK)
            return -1;
    }
    mcdem_setting_info past;
    if (mcdem_setting_describe(n, &past) != MCDEM_ERR_INVALID_PARAMETER) return -1;
    mcdem_options o;
    mcdem_options_default(&o);
    if (mcdem_option_set(&o, "k2_mode", "constant", message, sizeof message) != MCDEM_OK ||
        mcdem_option_set(&o, "limitForce", "on", message, sizeof message) != MCDEM_OK)
        return -1;
    if (o.k2_mode != MCDEM_K2_CONSTANT || o.limit_force != 1) return -1;
    if (mcdem_options_describe(&o, buffer, len) != MCDEM_OK) return -1;
    return n;
}

// A value the setting `name` does not take: the status of mcdem_option_set, its message in
// buffer; the options are left as they were (-1 if not).
int mcdem_cpp_option_error(const char *name, const char *value, char *buffer, size_t len) {
    mcdem_options o, before;
    mcdem_options_default(&o);
    before = o;
    const int status = mcdem_option_set(&o, name, value, buffer, len);
    return std::memcmp(&o, &before, sizeof o) == 0 ? status : -1;
}

// The paper's pair (beta 1.3) with every parameter set by its name from the table's list:
// the defaults where the table has one, else the paper's value; returns mcdem_law_new's
// status (message in buffer), the number of parameters in *count.
int mcdem_cpp_parameters_by_name(int *count, char *buffer, size_t len) {
    const mcdem_pair_coefficients want = paper(0.352, 1.3);
    mcdem_material m;
    mcdem_pair_coefficients c;
    std::memset(&m, 0, sizeof m);
    std::memset(&c, 0, sizeof c);
    *count = mcdem_parameter_count();
    const mcdem_material p = particle();
    for (int k = 0; k < *count; ++k) {
        mcdem_parameter_info info;
        if (mcdem_parameter_describe(k, &info) != MCDEM_OK) return -1;
        double value = info.has_default ? info.default_value : 0.0;
        const std::string name(info.name);
        if (name == "youngsModulus") value = p.youngs_modulus;
        if (name == "poissonsRatio") value = p.poissons_ratio;
        if (name == "coefficientRestitution") value = want.coefficient_restitution;
        if (name == "coefficientFriction") value = want.coefficient_friction;
        if (name == "UnloadingStiffness") value = want.unloading_stiffness;
        if (name == "coefficientAdhesionStiffness") value = want.adhesion_stiffness;
        if (name == "coefficientPlasticityDepth") value = want.plasticity_depth;
        if (name == "multicontactPrefactor") value = want.multicontact_prefactor;
        const int status = mcdem_parameter_set(&m, &c, info.name, value, buffer, len);
        if (status != MCDEM_OK) return status;
    }
    if (c.unloading_stiffness != 120.0 || c.multicontact_prefactor != 1.3 ||
        m.youngs_modulus != p.youngs_modulus)
        return -1;
    mcdem_options o;
    mcdem_options_default(&o);
    mcdem_law *law = nullptr;
    const int status = mcdem_law_new(&m, &m, &c, &o, 0, &law, buffer, len);
    mcdem_law_free(law);
    if (status != MCDEM_OK) return status;
    return mcdem_parameter_set(&m, &c, "youngModulus", 1.0, buffer, len);
}

}  // extern "C"
