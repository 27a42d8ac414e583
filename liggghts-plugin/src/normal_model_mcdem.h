/*
 * normal_model_mcdem.h — LIGGGHTS normal model `mcdem`: the MC-DEM contact law of
 * Giannis et al. 2021 (see docs/model.md), evaluated by the Rust law through the C ABI
 * of cpp/mcdem.h.
 *
 * What this shim owns, and what it leaves to LIGGGHTS:
 *   - It evaluates the normal part of every contact with mcdem_normal_evaluate() and writes
 *     Fn, kn, kt, gamman, gammat back into SurfacesIntersectData. LIGGGHTS' own tangential
 *     (`history` / `no_history`) and rolling (`cdt`, `epsd2`) models then read them, exactly as they do
 *     after `model hertz` (kn * deltan is the normal force CDT rolling uses).
 *   - Per-contact history: mcdem_normal_history (cpp/mcdem.h) as MCDEM_NORMAL_HISTORY_LEN
 *     consecutive values: delta_max (docs/model.md Eq. 9), advanced only when computeflag &&
 *     shearupdate and cleared in surfacesClose, then the contact's constants (R*, sqrt R*, the
 *     slope of k2*) that the Rust law stores at the first evaluation, so that a contact pays
 *     their division and square root once.
 *   - Per-particle stress trace (docs/model.md Eqs. 21-23, explicit lagged): a fix property/atom
 *     named mcdemStressTrace with two columns (f_mcdemStressTrace[1], [2] in a deck),
 *         [0] T_i of the previous step, Pa (compression positive), forward-communicated;
 *         [1] accumulator S_i = sum over particle AND wall contacts of l * Fn_el, N m.
 *     The pair pass rotates [1] -> [0] / V_i once per step (beginPass); wall contacts add to
 *     [1] in post_force of the same step. T = 0 at the first step.
 *   - The multi-contact gain check (docs/model.md §11.4 D1), at the end of every pair pass that
 *     applies forces (the setup passes included), as mcdem run does it: the law's gain
 *     numerators (gain_i, gain_j) summed per owned particle, g_i = mcdem_particle_gain, the
 *     largest over all ranks (MPI_Allreduce), the lowest id among the particles that tie with it
 *     (mcdem_gain_ties), then mcdem_gain_check: a warning once, or error->all with the law's
 *     message. Wall contacts (whose share is non-zero only with mc_wall mirror) are evaluated
 *     after the pair pass, in post_force, and are not part of the plugin's check.
 *   - The gain report, as mcdem run prints it: at every set-up pass and at the steps that print
 *     thermo, the line of mcdem_gain_report (the largest g_i, the particle named for it, the
 *     mean over all atoms) on the screen and in the log, just before LIGGGHTS' thermo line of
 *     that step. A deck that defines `fix mcdemGain all property/atom mcdemGain scalar no no no
 *     0.` also gets g_i per atom there (owned atoms, every pair pass): `dump ... f_mcdemGain`,
 *     `compute reduce max f_mcdemGain`.
 *   - The time-step stability watch (docs/model.md §12), as mcdem run makes it: in the pair
 *     passes of the set-up, of steps that rebuilt the neighbour lists and of thermo output steps,
 *     each contact's mcdem_contact_stiffness is summed per owned particle, K_i =
 *     mcdem_particle_stiffness(sum, g_i), omega^2 = max K_i/m_i over all ranks, C =
 *     mcdem_stability_ratio, then mcdem_stability_check against the C of the run's set-up: a
 *     warning once, or error->all with the step, the pair and the figure. Pair contacts only
 *     (the walls come after the pair pass, see above).
 *   - The Rayleigh start check (docs/model.md §12), as mcdem run makes it: in the set-up pair
 *     pass of every run, a time step above the smallest mcdem_rayleigh_timestep of the
 *     particles (all ranks) stops the run with the message of mcdem_rayleigh_check.
 *   - With mc_volume lens|local or pressure lateral (set on the pair style; a wall repeats the
 *     pair style's value or keeps the default), a second fix property/atom mcdemStressExtra with
 *     14 columns: [0], [1] the volume sums W_i, Z_i of mcdem_volume_terms (V_i =
 *     mcdem_stress_volume(W_i, Z_i)); [2..7] sigma_i of the previous step (xx yy zz xy xz yz, Pa,
 *     forward-communicated); [8..13] their accumulator sum l Fn_el n (x) n. Rotated with [1]
 *     above, by the same rules.
 *
 * Parameters and settings come from the law's table (src/law/table.rs, listed in
 * docs/parameters.md) through the C ABI, so that this model names none of them itself:
 *   - the per-type-pair parameters (fix property/global NAME peratomtypepair N ...), each read
 *     when the table's `need` says the model needs it (mcdem_parameter_describe) and set by
 *     name into the law's coefficients (mcdem_parameter_set); youngsModulus and poissonsRatio
 *     come through LIGGGHTS' property registry, as for LIGGGHTS' own models;
 *   - the settings after the model keywords on pair_style gran / fix wall/gran
 *     (mcdem_setting_describe): on/off ones as LIGGGHTS on/off settings (torsionTorque and
 *     tangential_damping shared with LIGGGHTS' tangential and rolling models), the others
 *     checked by the law when the deck is read (mcdem_setting_check, the messages of mcdem
 *     run) and set into mcdem_options by name (mcdem_option_set). A setting the plugin does
 *     not implement (the consistent evaluation and its sweep parameters) is refused unless it
 *     keeps its default.
 */
#ifndef MCDEM_NORMAL_MODEL_MCDEM_H
#define MCDEM_NORMAL_MODEL_MCDEM_H

#include <algorithm>
#include <climits>
#include <cstddef>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "contact_models.h"
#include "normal_model_base.h"
#include "global_properties.h"
#include "settings.h"
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "output.h"
#include "tri_mesh.h"
#include "pair_gran.h"
#include "update.h"

#include <mpi.h>

#include "mcdem.h"
#include "mcdem_model_id.h"

namespace LIGGGHTS {
namespace ContactModels {
/** LIGGGHTS' compile-time identifier of the mcdem normal model. */
static const int MCDEM = MCDEM_NORMAL_MODEL_ID;
}
}

/* The model combinations the plugin registers: X(tangential model, rolling model). Cohesion is
 * always off and the surface model is `default`. Used by the registration and by the model
 * itself to find out which LIGGGHTS sub-models it is combined with. */
#define MCDEM_FOR_EACH_COMBINATION(X)          \
    X(TANGENTIAL_HISTORY, ROLLING_OFF)         \
    X(TANGENTIAL_HISTORY, ROLLING_CDT)         \
    X(TANGENTIAL_HISTORY, ROLLING_EPSD2)       \
    X(TANGENTIAL_NO_HISTORY, ROLLING_OFF)      \
    X(TANGENTIAL_NO_HISTORY, ROLLING_CDT)

namespace mcdem_liggghts {

using namespace LAMMPS_NS;

/** Size of the message buffers handed to the C ABI. */
static const size_t MESSAGE_LEN = 512;

/* --------------------------------------------------------------------------------------------
 * Keyword settings with a fixed set of named values.
 *
 * LIGGGHTS' Settings only offers on/off, yes/no and double settings publicly; its table of
 * settings is private. The two declarations below obtain a pointer to that member through an
 * explicit template instantiation (where access checks do not apply), so that a
 * `ChoiceSetting` can be added to the table like any built-in setting.
 * ------------------------------------------------------------------------------------------ */
namespace detail {
template <typename Tag, typename Tag::type Member>
struct ExposeMember {
    friend typename Tag::type exposed(Tag) { return Member; }
};
struct SettingsTable {
    typedef std::map<std::string, Setting *> Settings::*type;
    friend type exposed(SettingsTable);
};
template struct ExposeMember<SettingsTable, &Settings::settings>;
}  // namespace detail

/** A keyword followed by a value that the law's table checks, e.g. `k2_mode constant`. */
class TableSetting : public Setting {
public:
    TableSetting(const std::string &keyword, const char *default_value, const char *values)
        : Setting(keyword, 1), value_(default_value), values_(values) {}

    void add_target(std::string &target) {
        targets_.push_back(&target);
        target = value_;
    }

    int parseArguments(char **args) {
        if (name != args[0]) return 0;
        if (args[1] == NULL) {
            error_message = "mcdem: keyword '" + name + "' needs a value: " + values_;
            return -1;
        }
        char message[MESSAGE_LEN];
        if (mcdem_setting_check(name.c_str(), args[1], message, sizeof message) != MCDEM_OK) {
            error_message = std::string("mcdem: ") + message;
            return -1;
        }
        value_ = args[1];
        for (size_t t = 0; t < targets_.size(); ++t) *targets_[t] = value_;
        return 2;
    }

    void print_value(FILE *out) { std::fprintf(out, "%s", value_.c_str()); }

private:
    std::string value_;
    std::string values_;
    std::vector<std::string *> targets_;
};

/** Adds (or joins) the keyword of setting `info` in `settings`; `target` receives its value. */
inline void register_table_setting(Settings &settings, const mcdem_setting_info &info,
                                   std::string &target) {
    std::map<std::string, Setting *> &table = settings.*exposed(detail::SettingsTable());
    TableSetting *setting = NULL;
    std::map<std::string, Setting *>::iterator it = table.find(info.name);
    if (it == table.end()) {
        setting = new TableSetting(info.name, info.default_value, info.values);
        table[info.name] = setting;  // Settings' destructor deletes it
    } else {
        setting = dynamic_cast<TableSetting *>(it->second);
    }
    if (setting) setting->add_target(target);
}

/** The table's description of setting `k`. */
inline mcdem_setting_info setting_info(int k) {
    mcdem_setting_info info;
    mcdem_setting_describe(k, &info);
    return info;
}

/** Whether this model reads setting `info` from the deck (mcdem's, and not a model keyword). */
inline bool model_setting(const mcdem_setting_info &info) {
    return (info.models & MCDEM_MODEL_MCDEM) && !info.by_model;
}

/** The largest number of settings the model keeps (checked against the table). */
static const int MAX_SETTINGS = 64;

/** The name of the value `code` of the option `field_offset` (offsetof in mcdem_options). */
inline const char *option_value_name(size_t field_offset, int code) {
    const char *name = mcdem_setting_value_name((int)(field_offset / sizeof(int32_t)), code);
    return name ? name : "?";
}

/** Finds the mcdemStressTrace fix property/atom, creating it if the deck does not define it. */
inline FixPropertyAtom *find_or_create_stress_fix(Modify *modify, const char *caller) {
    Fix *found = modify->find_fix_property(MCDEM_STRESS_FIX_NAME, "property/atom", "vector", 2, 0,
                                           caller, false);
    if (found) return static_cast<FixPropertyAtom *>(found);
    // columns: [0] T previous step (Pa), [1] accumulator S (N m); restart yes, forward
    // communication yes, no reverse communication (see NormalModel<MCDEM>::surfacesIntersect)
    const char *args[] = {MCDEM_STRESS_FIX_NAME, "all", "property/atom", MCDEM_STRESS_FIX_NAME,
                          "vector", "yes", "yes", "no", "0.", "0."};
    return modify->add_fix_property_atom(10, const_cast<char **>(args), caller);
}

/** The mcdemGain fix property/atom (scalar, g_i of the last pair pass) if the deck defines it,
 *  else NULL: `fix mcdemGain all property/atom mcdemGain scalar no no no 0.` */
inline FixPropertyAtom *find_gain_fix(Modify *modify, const char *caller) {
    return static_cast<FixPropertyAtom *>(modify->find_fix_property(
        MCDEM_GAIN_FIX_NAME, "property/atom", "scalar", 0, 0, caller, false));
}

/** Columns of the mcdemStressExtra fix (see the file comment). */
static const int EXTRA_COLUMNS = 14;
static const int EXTRA_SIGMA = 2;  // first of the six components of sigma_i
static const int EXTRA_ACCUM = 8;  // first of the six components of its accumulator

/** Finds the mcdemStressExtra fix property/atom, creating it if `create` and it is absent. */
inline FixPropertyAtom *find_extra_fix(Modify *modify, const char *caller, bool create) {
    Fix *found = modify->find_fix_property(MCDEM_EXTRA_FIX_NAME, "property/atom", "vector",
                                           EXTRA_COLUMNS, 0, caller, false);
    if (found || !create) return static_cast<FixPropertyAtom *>(found);
    // restart yes, forward communication yes (sigma to the ghosts), no reverse communication
    const char *args[] = {MCDEM_EXTRA_FIX_NAME, "all", "property/atom", MCDEM_EXTRA_FIX_NAME,
                          "vector", "yes", "yes", "no", "0.", "0.", "0.", "0.", "0.", "0.", "0.",
                          "0.", "0.", "0.", "0.", "0.", "0.", "0."};
    return modify->add_fix_property_atom(8 + EXTRA_COLUMNS, const_cast<char **>(args), caller);
}

/** The particle-stress settings of the pair style (one per run): the stress volume and whether
 *  the stress tensor is accumulated. Set by the pair model, read by the wall models. */
struct SharedStressSettings {
    bool set;
    int volume;
    bool tensor;
    SharedStressSettings() : set(false), volume(MCDEM_VOLUME_SPHERE), tensor(false) {}
};

inline SharedStressSettings &shared_stress_settings() {
    static SharedStressSettings settings;
    return settings;
}

/** Adds one contact side's terms to the extra sums `row` (EXTRA_COLUMNS values) of a particle. */
inline void add_extra_terms(double *row, int volume, bool tensor, double radius, double partner,
                            double overlap, bool wall, const double *normal, double stress) {
    if (volume != MCDEM_VOLUME_SPHERE) {
        double terms[MCDEM_VOLUME_SUMS];
        mcdem_volume_terms(volume, radius, partner, overlap, wall ? 1 : 0, terms);
        row[0] += terms[0];
        row[1] += terms[1];
    }
    if (tensor) {
        double t[6];
        mcdem_stress_tensor_contribution(stress, normal, t);
        for (int k = 0; k < 6; ++k) row[EXTRA_ACCUM + k] += t[k];
    }
}

/** The particle-stress sums S_i of a setup force pass, by atom tag.
 *
 * LIGGGHTS (3.8) resets every fix property/atom to its default values in Modify::setup of the
 * first run, i.e. after the setup force pass has accumulated S_i (pair, then walls). The
 * models therefore also record the setup contributions here, and the next regular pair pass
 * puts them back before turning S_i into T_i. Shared by the pair and wall models that use one
 * stress fix. */
struct SetupStressBackup {
    bool pending;
    std::map<int, double> sum_by_tag;
    std::map<int, std::vector<double> > extra_by_tag;  // the extra fix's accumulators, if any
    SetupStressBackup() : pending(false) {}
};

inline SetupStressBackup &setup_backup(const FixPropertyAtom *fix) {
    static std::map<const FixPropertyAtom *, SetupStressBackup> backups;
    return backups[fix];
}

/** Adds `row`'s accumulator columns (W, Z and the tensor sum) to the backup of atom `tag`. */
inline void backup_extra(SetupStressBackup &backup, int tag, const double *row) {
    std::vector<double> &b = backup.extra_by_tag[tag];
    if (b.empty()) b.assign(EXTRA_COLUMNS, 0.0);
    for (int k = 0; k < EXTRA_COLUMNS; ++k)
        if (k < EXTRA_SIGMA || k >= EXTRA_ACCUM) b[k] += row[k];
}

/** Which LIGGGHTS tangential/rolling models a ContactModel combines with mcdem (defined below,
 *  after NormalModel<MCDEM> is complete). */
inline bool detect_submodels(LIGGGHTS::ContactModels::ContactModelBase *cmb, int &tangential,
                             int &rolling);

}  // namespace mcdem_liggghts

namespace LIGGGHTS {
namespace ContactModels {

template <>
class NormalModel<MCDEM> : public NormalModelBase {
public:
    NormalModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *cmb)
        : NormalModelBase(lmp, hsetup, cmb),
          cmb_(cmb),
          is_wall_(false),
          setting_text_(mcdem_setting_count()),
          stress_volume_(MCDEM_VOLUME_SPHERE),
          stress_tensor_(false),
          one_sided_(false),
          tangential_(MCDEM_TANGENTIAL_HISTORY),
          rolling_(MCDEM_ROLLING_OFF),
          ntypes_(0),
          youngs_modulus_(NULL),
          poissons_ratio_(NULL),
          stress_fix_(NULL),
          extra_fix_(NULL),
          stress_active_(false),
          last_pass_step_(-1),
          reported_(false),
          multicontact_(false),
          gain_warned_(false),
          stiffness_pass_(false),
          stability_start_(0.0),
          stability_warned_(false) {
        // mcdem_normal_history: delta_max, then the contact's constants and the radii they
        // belong to (consecutive values; symmetric in i and j, so no sign change on a swap)
        static const char *const names[MCDEM_NORMAL_HISTORY_LEN] = {
            "mcdemDeltaMax", "mcdemRadiusSum", "mcdemRadiusProduct", "mcdemEffectiveRadius",
            "mcdemSqrtEffectiveRadius", "mcdemUnloadingSlope"};
        if (mcdem_setting_count() > mcdem_liggghts::MAX_SETTINGS)
            error->all(FLERR, "model mcdem: internal error: the law has more settings than the model keeps");
        std::fill(setting_flag_, setting_flag_ + mcdem_liggghts::MAX_SETTINGS, false);
        mcdem_options_default(&options_);
        history_offset_ = hsetup->add_history_value(names[0], "0");
        for (int k = 1; k < MCDEM_NORMAL_HISTORY_LEN; ++k)
            if (hsetup->add_history_value(names[k], "0") != history_offset_ + k)
                error->all(FLERR, "model mcdem: internal error: contact history values are not consecutive");
    }

    ~NormalModel() { free_laws(); }

    void registerSettings(Settings &settings) {
        using namespace mcdem_liggghts;
        for (int k = 0; k < mcdem_setting_count(); ++k) {
            const mcdem_setting_info info = setting_info(k);
            if (!model_setting(info)) continue;
            // on/off: LIGGGHTS' own kind, so that a keyword LIGGGHTS' tangential or rolling
            // model also registers (torsionTorque, tangential_damping) has one value for both
            if (info.kind == MCDEM_SETTING_ON_OFF)
                settings.registerOnOff(info.name, setting_flag_[k], std::strcmp(info.default_value, "on") == 0);
            else
                register_table_setting(settings, info, setting_text_[k]);
        }
    }

    void postSettings(IContactHistorySetup *, ContactModelBase *cmb) {
        cmb_ = cmb;
        is_wall_ = cmb->is_wall();
        apply_settings();
        if (one_sided_ && !is_wall_)
            error->all(FLERR, "pair_style gran model mcdem: one_sided is a setting of mesh walls "
                              "(fix wall/gran ... mesh), not of the pair style");
        if (!mcdem_liggghts::detect_submodels(cmb, tangential_, rolling_))
            error->all(FLERR, "model mcdem: internal error: unregistered combination of sub-models");
        stress_fix_ = mcdem_liggghts::find_or_create_stress_fix(modify, caller());
        // the pair style's settings decide the extra sums; a wall needing them creates the fix too
        if (!is_wall_) {
            mcdem_liggghts::SharedStressSettings &shared = mcdem_liggghts::shared_stress_settings();
            shared.set = true;
            shared.volume = options_.mc_volume;
            shared.tensor = options_.pressure == MCDEM_PRESSURE_LATERAL;
        }
        if (options_.mc_volume != MCDEM_VOLUME_SPHERE || options_.pressure == MCDEM_PRESSURE_LATERAL)
            extra_fix_ = mcdem_liggghts::find_extra_fix(modify, caller(), true);
    }

    void connectToProperties(PropertyRegistry &registry) {
        is_wall_ = cmb_->is_wall();
        if (std::strcmp(update->unit_style, "si") != 0)
            error->all(FLERR, "model mcdem: the mcdem law works in SI units; use 'units si'");
        if (force->cg_active()) error->cg(FLERR, "model mcdem");

        registry.registerProperty("youngsModulus", &MODEL_PARAMS::createYoungsModulus, true);
        registry.registerProperty("poissonsRatio", &MODEL_PARAMS::createPoissonsRatio, true);
        registry.connect("youngsModulus", youngs_modulus_, caller());
        registry.connect("poissonsRatio", poissons_ratio_, caller());

        // surfacesClose (which clears delta_max) is only called for pairs within
        // contact_distance_factor * (r_i + r_j): make that factor exceed 1
        neighbor->register_contact_dist_factor(1.01);

        build_laws(registry.max_type());

        stress_fix_ = mcdem_liggghts::find_or_create_stress_fix(modify, caller());
        if (is_wall_) {
            // wall contacts feed S_i; only a mcdem pair style turns S_i into T_i each step
            PairGran *pair = force->pair ? dynamic_cast<PairGran *>(force->pair) : NULL;
            stress_active_ = pair && pair->contact_match("normal", MCDEM_NORMAL_MODEL_NAME);
            if (!stress_active_ && options_.mc_wall == MCDEM_MC_WALL_MIRROR)
                error->all(FLERR, "fix wall/gran model mcdem: 'mc_wall mirror' needs the particle "
                                  "stress of a 'pair_style gran model mcdem'");
        } else {
            stress_active_ = true;
        }
        resolve_stress_settings();
        report();
    }

    double stressStrainExponent() { return options_.exponent == MCDEM_EXPONENT_LINEAR ? 1.0 : 1.5; }

    void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces) {
        if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
        const bool advance = sidata.computeflag && sidata.shearupdate;
        const bool wall = sidata.is_wall;
        const int i = sidata.i;
        const int j = sidata.j;

        if (sidata.itype > ntypes_ || sidata.jtype > ntypes_) missing_law(sidata);
        const mcdem_law *law = laws_[sidata.itype * (ntypes_ + 1) + sidata.jtype];
        if (!law) missing_law(sidata);
        if (wall && one_sided_) mirror_to_front(sidata);
        double **trace = stress_fix_->array_atom;

        // The lean normal-only call: LIGGGHTS' own tangential and rolling models do the rest
        // from what is written back into sidata. LIGGGHTS has already resolved m* (frozen
        // groups, rigid bodies, walls) into meff: hand it over as the mass of i against an
        // immovable partner, so that m* = meff. sidata.vn is LIGGGHTS' (v_i - v_j).e_n.
        mcdem_normal_history *const history =
            reinterpret_cast<mcdem_normal_history *>(&sidata.contact_history[history_offset_]);
        mcdem_normal_output out;
        char message[mcdem_liggghts::MESSAGE_LEN];
        double **extra = extra_fix_ ? extra_fix_->array_atom : NULL;
        const mcdem_status status =
            options_.pressure == MCDEM_PRESSURE_LATERAL
                ? mcdem_normal_evaluate_tensor(
                      law, sidata.deltan, sidata.radi, wall ? 0.0 : sidata.radj, sidata.meff, 0.0,
                      sidata.vn, trace[i][0], wall ? 0.0 : trace[j][0], sidata.en,
                      &extra[i][mcdem_liggghts::EXTRA_SIGMA],
                      wall ? NULL : &extra[j][mcdem_liggghts::EXTRA_SIGMA], advance ? 1 : 0,
                      history, &out, message, sizeof message)
                : mcdem_normal_evaluate(law, sidata.deltan, sidata.radi, wall ? 0.0 : sidata.radj,
                                        sidata.meff, 0.0, sidata.vn, trace[i][0],
                                        wall ? 0.0 : trace[j][0], advance ? 1 : 0, history, &out,
                                        message, sizeof message);
        if (status != MCDEM_OK) evaluation_failed(sidata, message);

        sidata.Fn = out.fn;
        sidata.kn = out.kn;
        sidata.kt = out.kt;
        sidata.gamman = out.gamman;
        sidata.gammat = out.gammat;

        if (wall) {
            const double fn = out.fn * sidata.area_ratio;
            for (int k = 0; k < 3; ++k) i_forces.delta_F[k] += fn * sidata.en[k];
        } else {
            for (int k = 0; k < 3; ++k) {
                const double f = out.fn * sidata.en[k];
                i_forces.delta_F[k] += f;
                j_forces.delta_F[k] -= f;
            }
        }

        // S_i += l_i Fn_el (docs/model.md Eq. 22). LIGGGHTS requires newton off for granular pair
        // styles with contact history, so a pair with a ghost is computed on both ranks: each
        // rank adds to its own atoms only, and no reverse communication is needed.
        if (sidata.computeflag && stress_active_) {
            trace[i][1] += out.stress_i;
            if (!wall && j < atom->nlocal) trace[j][1] += out.stress_j;
            if (!wall && multicontact_) {
                // the gain numerators, on the owner only, like S_i
                gain_sum_[i] += out.gain_i;
                if (j < atom->nlocal) gain_sum_[j] += out.gain_j;
            }
            if (!wall && stiffness_pass_) {
                const double k = mcdem_contact_stiffness(law, sidata.deltan, sidata.radi, sidata.radj,
                                                         history->delta_max, trace[i][0], trace[j][0]);
                add_stiffness(i, k, atom->tag[j]);
                if (j < atom->nlocal) add_stiffness(j, k, atom->tag[i]);
            }
            if (wall && update->setupflag)
                mcdem_liggghts::setup_backup(stress_fix_).sum_by_tag[atom->tag[i]] += out.stress_i;
            if (extra && (stress_volume_ != MCDEM_VOLUME_SPHERE || stress_tensor_)) {
                using mcdem_liggghts::add_extra_terms;
                const bool backup = wall && update->setupflag;
                double row[mcdem_liggghts::EXTRA_COLUMNS] = {0.0};
                double *target_i = backup ? row : extra[i];
                add_extra_terms(target_i, stress_volume_, stress_tensor_, sidata.radi,
                                wall ? 0.0 : sidata.radj, sidata.deltan, wall, sidata.en, out.stress_i);
                if (backup) {
                    for (int k = 0; k < mcdem_liggghts::EXTRA_COLUMNS; ++k) extra[i][k] += row[k];
                    mcdem_liggghts::backup_extra(mcdem_liggghts::setup_backup(stress_fix_),
                                                 atom->tag[i], row);
                }
                if (!wall && j < atom->nlocal)
                    add_extra_terms(extra[j], stress_volume_, stress_tensor_, sidata.radj, sidata.radi,
                                    sidata.deltan, false, sidata.en, out.stress_j);
            }
        }
    }

    void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &) {
        if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_NORMAL_MODEL;
        scdata.contact_history[history_offset_] = 0.0;  // delta_max (the constants stay valid)
    }

    /** Pair pass only: on a new step, T_i <- S_i / V_i for owned atoms; then S <- 0 and
     *  T is sent to the ghosts. A second force pass in the same step (the setup of a
     *  following `run`) restarts the sum without moving T. Passes that apply no force
     *  (computeflag 0, e.g. compute pair/gran/local) leave the fix alone. */
    void beginPass(SurfacesIntersectData &sidata, ForceData &, ForceData &) {
        if (is_wall_ || !sidata.computeflag || !stress_fix_) return;
        const bigint step = update->ntimestep;
        double **trace = stress_fix_->array_atom;
        const int nlocal = atom->nlocal;
        const int nall = nlocal + atom->nghost;
        mcdem_liggghts::SetupStressBackup &backup = mcdem_liggghts::setup_backup(stress_fix_);
        if (update->setupflag) {
            backup.sum_by_tag.clear();
            backup.extra_by_tag.clear();
            backup.pending = false;
        } else if (backup.pending) {
            restore_setup_sums(backup);
        }
        double **extra = extra_fix_ ? extra_fix_->array_atom : NULL;
        if (step != last_pass_step_) {
            const double *radius = atom->radius;
            if (extra) {
                using namespace mcdem_liggghts;
                for (int i = 0; i < nlocal; ++i) {
                    double volume = 0.0;
                    mcdem_stress_volume(stress_volume_, radius[i], extra[i], &volume);
                    trace[i][0] = mcdem_particle_stress(trace[i][1], volume);
                    for (int k = 0; k < 6; ++k)
                        extra[i][EXTRA_SIGMA + k] =
                            stress_tensor_ ? mcdem_particle_stress(extra[i][EXTRA_ACCUM + k], volume) : 0.0;
                }
            } else {
                for (int i = 0; i < nlocal; ++i)
                    trace[i][0] = mcdem_particle_stress(trace[i][1], mcdem_particle_volume(radius[i]));
            }
        }
        for (int i = 0; i < nall; ++i) trace[i][1] = 0.0;
        if (extra) {
            using namespace mcdem_liggghts;
            for (int i = 0; i < nall; ++i)
                for (int k = 0; k < EXTRA_COLUMNS; ++k)
                    if (k < EXTRA_SIGMA || k >= EXTRA_ACCUM) extra[i][k] = 0.0;
        }
        stress_fix_->do_forward_comm();
        if (extra) extra_fix_->do_forward_comm();
        last_pass_step_ = step;
        if (multicontact_) gain_sum_.assign(nall, 0.0);
        stiffness_pass_ = update->setupflag || neighbor->ago == 0 || output->next_thermo == step;
        if (stiffness_pass_) {
            stiffness_sum_.assign(nall, 0.0);
            stiffest_.assign(nall, 0.0);
            stiffest_partner_.assign(nall, -1);
        }
    }

    /** Pair pass only: after a setup pass, record S for the next regular pass (see
     *  SetupStressBackup). */
    void endPass(SurfacesIntersectData &sidata, ForceData &, ForceData &) {
        if (is_wall_ || !sidata.computeflag || !stress_fix_) return;
        double **trace = stress_fix_->array_atom;
        const int nlocal = atom->nlocal;
        if (update->setupflag) {
            mcdem_liggghts::SetupStressBackup &backup = mcdem_liggghts::setup_backup(stress_fix_);
            const int *tag = atom->tag;
            for (int i = 0; i < nlocal; ++i) backup.sum_by_tag[tag[i]] += trace[i][1];
            if (extra_fix_)
                for (int i = 0; i < nlocal; ++i)
                    mcdem_liggghts::backup_extra(backup, tag[i], extra_fix_->array_atom[i]);
            backup.pending = true;
        }
        if (update->setupflag) check_rayleigh();
        std::vector<double> gain;
        if (multicontact_) check_gain(gain);
        if (stiffness_pass_) check_stability(gain);
        stiffness_pass_ = false;
    }

private:
    NormalModel(const NormalModel &);
    NormalModel &operator=(const NormalModel &);

    /** Puts the S_i recorded at the last setup pass back into the accumulator (LIGGGHTS may
     *  have reset it since), matching owned atoms by tag. */
    void restore_setup_sums(mcdem_liggghts::SetupStressBackup &backup) {
        double **trace = stress_fix_->array_atom;
        const int *tag = atom->tag;
        for (int i = 0; i < atom->nlocal; ++i) {
            std::map<int, double>::const_iterator it = backup.sum_by_tag.find(tag[i]);
            trace[i][1] = it == backup.sum_by_tag.end() ? 0.0 : it->second;
            if (extra_fix_) {
                using namespace mcdem_liggghts;
                std::map<int, std::vector<double> >::const_iterator e = backup.extra_by_tag.find(tag[i]);
                double *row = extra_fix_->array_atom[i];
                for (int k = 0; k < EXTRA_COLUMNS; ++k)
                    if (k < EXTRA_SIGMA || k >= EXTRA_ACCUM) row[k] = e == backup.extra_by_tag.end() ? 0.0 : e->second[k];
            }
        }
        backup.sum_by_tag.clear();
        backup.extra_by_tag.clear();
        backup.pending = false;
    }

    /** The particle-stress settings this model works with: the pair style's. A wall model may
     *  repeat the pair style's mc_volume or keep the default; pressure lateral on a wall needs it
     *  on the pair style (which keeps the tensors). */
    void resolve_stress_settings() {
        const mcdem_liggghts::SharedStressSettings &shared = mcdem_liggghts::shared_stress_settings();
        stress_volume_ = options_.mc_volume;
        stress_tensor_ = options_.pressure == MCDEM_PRESSURE_LATERAL;
        if (is_wall_ && stress_active_ && shared.set) {
            if (options_.mc_volume != MCDEM_VOLUME_SPHERE && options_.mc_volume != shared.volume) {
                char message[mcdem_liggghts::MESSAGE_LEN];
                std::snprintf(message, sizeof message,
                              "%s: 'mc_volume %s' differs from the pair style's 'mc_volume %s': the "
                              "stress volume is the pair style's; repeat it or leave it out",
                              caller(),
                              mcdem_liggghts::option_value_name(offsetof(mcdem_options, mc_volume), options_.mc_volume),
                              mcdem_liggghts::option_value_name(offsetof(mcdem_options, mc_volume), shared.volume));
                error->all(FLERR, message);
            }
            if (options_.pressure == MCDEM_PRESSURE_LATERAL && !shared.tensor)
                error->all(FLERR, "fix wall/gran model mcdem: 'pressure lateral' needs 'pressure lateral' "
                                  "on the pair style, which keeps the particle stress tensors");
            stress_volume_ = shared.volume;
            stress_tensor_ = shared.tensor;
        }
        if (stress_volume_ != MCDEM_VOLUME_SPHERE || stress_tensor_) {
            extra_fix_ = mcdem_liggghts::find_extra_fix(modify, caller(), !is_wall_);
            if (!extra_fix_)
                error->all(FLERR, "model mcdem: internal error: the mcdemStressExtra fix is missing");
        } else {
            extra_fix_ = NULL;
        }
    }

    const char *caller() const { return is_wall_ ? "fix wall/gran model mcdem" : "pair_style gran model mcdem"; }

    /** The gain check of one pair pass (collective: every rank calls it at its endPass); the
     *  owned atoms' gains are left in `gain`. */
    void check_gain(std::vector<double> &gain) {
        const int nlocal = atom->nlocal;
        const double *radius = atom->radius;
        const int *tag = atom->tag;
        gain.assign(nlocal, 0.0);
        double local_max = 0.0;
        double local_total = 0.0;
        for (int i = 0; i < nlocal; ++i) {
            if (extra_fix_ && stress_volume_ != MCDEM_VOLUME_SPHERE) {
                // the variant's volume from this pass's sums (particle contacts: the walls'
                // terms are added after the pair pass)
                double volume = 0.0;
                mcdem_stress_volume(stress_volume_, radius[i], extra_fix_->array_atom[i], &volume);
                gain[i] = mcdem_particle_gain_volume(gain_sum_[i], volume);
            } else {
                gain[i] = mcdem_particle_gain(gain_sum_[i], radius[i]);
            }
            if (gain[i] > local_max) local_max = gain[i];
            local_total += gain[i];
        }
        // per atom, for decks that define it (dump f_mcdemGain, compute reduce)
        FixPropertyAtom *gain_fix = mcdem_liggghts::find_gain_fix(modify, caller());
        if (gain_fix)
            for (int i = 0; i < nlocal; ++i) gain_fix->vector_atom[i] = gain[i];
        double max = 0.0;
        MPI_Allreduce(&local_max, &max, 1, MPI_DOUBLE, MPI_MAX, world);
        int local_id = INT_MAX;
        if (max > 0.0)
            for (int i = 0; i < nlocal; ++i)
                if (mcdem_gain_ties(gain[i], max) && tag[i] < local_id) local_id = tag[i];
        int id = INT_MAX;
        MPI_Allreduce(&local_id, &id, 1, MPI_INT, MPI_MIN, world);
        if (!(max > 0.0)) id = 0;
        // the report line of mcdem run, at the steps that print thermo (and every set-up)
        if (update->setupflag || output->next_thermo == update->ntimestep) {
            double total = 0.0;
            MPI_Allreduce(&local_total, &total, 1, MPI_DOUBLE, MPI_SUM, world);
            const double mean = atom->natoms > 0 ? total / (double)atom->natoms : 0.0;
            char line[mcdem_liggghts::MESSAGE_LEN];
            line[0] = '\0';
            mcdem_gain_report(max, id, mean, line, sizeof line);
            if (comm->me == 0) {
                if (screen) std::fprintf(screen, "  %s\n", line);
                if (logfile) std::fprintf(logfile, "  %s\n", line);
            }
        }
        if (!(max > 0.0)) return;
        char message[mcdem_liggghts::MESSAGE_LEN];
        message[0] = '\0';
        const int verdict = mcdem_gain_check(max, id, update->ntimestep, message, sizeof message);
        act_on(verdict == MCDEM_GAIN_STOP, verdict == MCDEM_GAIN_WARN, gain_warned_, message);
    }

    /** The start check of mcdem run (docs/model.md §12), in the set-up pass of every run: a time
     *  step above the smallest Rayleigh time step of the particles (over all ranks) is refused
     *  with the law's message (collective, at endPass). */
    void check_rayleigh() {
        const int nlocal = atom->nlocal;
        const int *type = atom->type;
        double local_min = INFINITY;
        for (int i = 0; i < nlocal; ++i) {
            const double t = mcdem_rayleigh_timestep(atom->radius[i], atom->density[i],
                                                     youngs_modulus_[type[i]], poissons_ratio_[type[i]]);
            if (t < local_min) local_min = t;
        }
        double min = INFINITY;
        MPI_Allreduce(&local_min, &min, 1, MPI_DOUBLE, MPI_MIN, world);
        char message[mcdem_liggghts::MESSAGE_LEN];
        message[0] = '\0';
        if (std::isfinite(min) && mcdem_rayleigh_check(update->dt, min, message, sizeof message))
            error->all(FLERR, message);
    }

    void add_stiffness(int i, double k, int partner) {
        stiffness_sum_[i] += k;
        if (k > stiffest_[i]) {
            stiffest_[i] = k;
            stiffest_partner_[i] = partner;
        }
    }

    /** The stability watch of one pair pass (collective, at endPass): `gain` holds the owned
     *  atoms' gains of this pass (empty without a multi-contact term). */
    void check_stability(const std::vector<double> &gain) {
        const int nlocal = atom->nlocal;
        const double *rmass = atom->rmass;
        const int *tag = atom->tag;
        double local_max = 0.0;
        int local_i = -1;
        for (int i = 0; i < nlocal; ++i) {
            if (!(stiffness_sum_[i] > 0.0)) continue;
            const double k = mcdem_particle_stiffness(stiffness_sum_[i], gain.empty() ? 0.0 : gain[i]);
            const double omega_sq = k / rmass[i];
            if (omega_sq > local_max) {
                local_max = omega_sq;
                local_i = i;
            }
        }
        double max = 0.0;
        MPI_Allreduce(&local_max, &max, 1, MPI_DOUBLE, MPI_MAX, world);
        if (!(max > 0.0)) {
            if (update->setupflag) stability_start_ = 0.0;
            return;
        }
        int local_id = local_i >= 0 && local_max == max ? tag[local_i] : INT_MAX;
        int id = INT_MAX;
        MPI_Allreduce(&local_id, &id, 1, MPI_INT, MPI_MIN, world);
        int local_partner = local_i >= 0 && tag[local_i] == id ? stiffest_partner_[local_i] : INT_MIN;
        int partner = INT_MIN;
        MPI_Allreduce(&local_partner, &partner, 1, MPI_INT, MPI_MAX, world);
        const double ratio = mcdem_stability_ratio(update->dt, max);
        if (update->setupflag) stability_start_ = ratio;
        char message[2 * mcdem_liggghts::MESSAGE_LEN];
        message[0] = '\0';
        const int verdict = mcdem_stability_check(ratio, stability_start_, update->dt, update->ntimestep,
                                                  id, partner, message, sizeof message);
        act_on(verdict == MCDEM_STABILITY_STOP, verdict == MCDEM_STABILITY_WARN, stability_warned_,
               message);
    }

    /** What a verdict of the law's gain or stability check asks (collective): stop the run with
     *  its message, or warn once (`warned` remembers it; rank 0 writes the warning). */
    void act_on(bool stop, bool warn, bool &warned, const char *message) {
        if (stop) {
            error->all(FLERR, message);
        } else if (warn && !warned) {
            warned = true;
            if (comm->me == 0) error->warning(FLERR, message);
        }
    }

    void free_laws() {
        for (size_t k = 0; k < laws_.size(); ++k) mcdem_law_free(laws_[k]);
        laws_.clear();
    }

    /** Reads a peratomtypepair fix property/global into table[i*(n+1)+j] (types 1..n). Returns
     *  false if an optional property is absent (table filled with `fallback`). */
    bool read_pair_property(const char *name, const char *meaning, bool required, double fallback,
                            std::vector<double> &table) {
        const int n = ntypes_;
        table.assign((n + 1) * (n + 1), fallback);
        Fix *fix = modify->find_fix_property(name, "property/global", "peratomtypepair", n, n,
                                             caller(), false);
        char message[mcdem_liggghts::MESSAGE_LEN];
        if (!fix) {
            const bool other_size = modify->find_fix_property(name, "property/global", "peratomtypepair",
                                                              0, 0, caller(), false) != NULL;
            const bool other_style =
                modify->find_fix_property(name, "property/global", "peratomtype", 0, 0, caller(), false) ||
                modify->find_fix_property(name, "property/global", "scalar", 0, 0, caller(), false);
            if (other_size) {
                std::snprintf(message, sizeof message,
                              "%s: fix property/global %s (%s) must hold %d x %d values, one per pair "
                              "of atom types", caller(), name, meaning, n, n);
                error->all(FLERR, message);
            }
            if (other_style) {
                std::snprintf(message, sizeof message,
                              "%s: fix property/global %s (%s) must be 'peratomtypepair %d' with %d values",
                              caller(), name, meaning, n, n * n);
                error->all(FLERR, message);
            }
            if (required) {
                const int nbox = atom->ntypes > n ? atom->ntypes : n;
                std::snprintf(message, sizeof message,
                              "%s: missing property %s (%s); define it with "
                              "'fix ID all property/global %s peratomtypepair %d' followed by %d "
                              "values, one per pair of atom types",
                              caller(), name, meaning, name, nbox, nbox * nbox);
                error->all(FLERR, message);
            }
            return false;
        }
        FixPropertyGlobal *property = static_cast<FixPropertyGlobal *>(fix);
        for (int a = 1; a <= n; ++a)
            for (int b = 1; b <= n; ++b) table[a * (n + 1) + b] = property->compute_array(a - 1, b - 1);
        return true;
    }

    /** One validated law per type pair (walls: per particle type and wall type; a mesh wall
     *  takes the type of each mesh), for the types 1..max_type that LIGGGHTS' property
     *  registry uses (the largest type of any atom, wall or mesh), like LIGGGHTS' own models. */
    void build_laws(int max_type) {
        free_laws();
        multicontact_ = false;
        ntypes_ = max_type;
        const int n = ntypes_;
        const bool linear = options_.exponent == MCDEM_EXPONENT_LINEAR;
        const bool rolling = rolling_ != MCDEM_ROLLING_OFF;  // cdt or epsd2

        // the per-type-pair parameters of the law's table, each read when the model needs it
        const int count = mcdem_parameter_count();
        std::vector<const char *> names;
        std::vector<std::vector<double> > values;
        for (int k = 0; k < count; ++k) {
            mcdem_parameter_info info;
            mcdem_parameter_describe(k, &info);
            if (info.per_type) continue;
            const double fallback = info.has_default ? info.default_value : 0.0;
            names.push_back(info.name);
            values.push_back(std::vector<double>());
            const bool unused = (info.need == MCDEM_NEED_ROLLING && !rolling) ||
                                (info.need == MCDEM_NEED_LINEAR_EXPONENT && !linear);
            if (unused) {
                values.back().assign((n + 1) * (n + 1), fallback);
                continue;
            }
            const std::string meaning = std::string(info.symbol) + ": " + info.description;
            read_pair_property(info.name, meaning.c_str(), info.need != MCDEM_NEED_OPTIONAL, fallback,
                               values.back());
        }

        // LIGGGHTS' own tangential and rolling models act on what this model writes back;
        // the Rust law computes only the normal part here (kn, kt, gamman, gammat do not
        // depend on these two options).
        mcdem_options options = options_;
        options.tangential = MCDEM_TANGENTIAL_OFF;
        options.rolling = MCDEM_ROLLING_OFF;

        laws_.assign((n + 1) * (n + 1), (mcdem_law *)NULL);
        for (int a = 1; a <= n; ++a) {
            for (int b = 1; b <= n; ++b) {
                const int k = a * (n + 1) + b;
                mcdem_material material_a, material_b;
                material_a.youngs_modulus = youngs_modulus_[a];
                material_a.poissons_ratio = poissons_ratio_[a];
                material_b.youngs_modulus = youngs_modulus_[b];
                material_b.poissons_ratio = poissons_ratio_[b];
                mcdem_pair_coefficients c;
                std::memset(&c, 0, sizeof c);
                char reason[mcdem_liggghts::MESSAGE_LEN];
                reason[0] = '\0';
                for (size_t p = 0; p < names.size(); ++p)
                    if (mcdem_parameter_set(NULL, &c, names[p], values[p][k], reason, sizeof reason) != MCDEM_OK)
                        error->all(FLERR, reason);
                mcdem_law *law = NULL;
                const mcdem_status status = mcdem_law_new(&material_a, &material_b, &c, &options,
                                                          is_wall_ ? 1 : 0, &law, reason, sizeof reason);
                if (status != MCDEM_OK || !law) {
                    char message[2 * mcdem_liggghts::MESSAGE_LEN];
                    std::snprintf(message, sizeof message, "%s, %s %d and %d: %s (mcdem status %d)",
                                  caller(), is_wall_ ? "particle type / wall type" : "atom types", a, b,
                                  reason[0] ? reason : "invalid parameters", (int)status);
                    error->all(FLERR, message);
                }
                laws_[k] = law;
                if (c.multicontact_prefactor > 0.0) multicontact_ = true;
            }
        }
    }

    /** Prints the options of this model once, so that every run states the law it used: the
     *  law's option line (as mcdem run prints it; the tangential and rolling models LIGGGHTS
     *  combines with it, the stress volume in force), then the other settings. */
    void report() {
        if (reported_ || comm->me != 0) return;
        reported_ = true;
        using namespace mcdem_liggghts;
        mcdem_options shown = options_;
        shown.tangential = tangential_;
        shown.rolling = rolling_;
        shown.mc_volume = stress_volume_;
        char law[1024];
        law[0] = '\0';
        mcdem_options_describe(&shown, law, sizeof law);
        std::string others;
        for (int k = 0; k < mcdem_setting_count(); ++k) {
            const mcdem_setting_info info = setting_info(k);
            if (model_setting(info) && !info.option) others += std::string(" ") + info.name + "=" + setting_value(k, info);
        }
        char line[2048];
        std::snprintf(line, sizeof line, "mcdem: %s: %s%s, particle stress explicit_lagged (fix %s)\n", caller(),
                      law, others.c_str(), MCDEM_STRESS_FIX_NAME);
        if (screen) std::fputs(line, screen);
        if (logfile) std::fputs(line, logfile);
    }

    /** The deck's value of setting `k` (its default where the deck gives none). */
    std::string setting_value(int k, const mcdem_setting_info &info) const {
        if (info.kind == MCDEM_SETTING_ON_OFF) return setting_flag_[k] ? "on" : "off";
        return setting_text_[k];
    }

    /** The settings read from the deck into options_ (and one_sided_); a setting the plugin
     *  does not implement must keep its default. */
    void apply_settings() {
        using namespace mcdem_liggghts;
        mcdem_options_default(&options_);
        for (int k = 0; k < mcdem_setting_count(); ++k) {
            const mcdem_setting_info info = setting_info(k);
            if (!model_setting(info)) continue;
            const std::string value = setting_value(k, info);
            char message[2 * MESSAGE_LEN];
            if (info.option) {
                if (mcdem_option_set(&options_, info.name, value.c_str(), message, sizeof message) != MCDEM_OK)
                    error->all(FLERR, message);
            } else if (!info.plugin) {
                const bool same = info.kind == MCDEM_SETTING_NUMBER
                                      ? std::strtod(value.c_str(), NULL) == std::strtod(info.default_value, NULL)
                                      : value == info.default_value;
                if (!same) {
                    std::snprintf(message, sizeof message,
                                  "%s: '%s %s' (%s) is implemented in mcdem run only; the LIGGGHTS plugin "
                                  "implements the default: use '%s %s' or leave it out",
                                  caller(), info.name, value.c_str(), info.description, info.name,
                                  info.default_value);
                    error->all(FLERR, message);
                }
            } else if (info.kind == MCDEM_SETTING_ON_OFF) {
                // the one setting of the wall's geometry that the plugin implements itself
                one_sided_ = setting_flag_[k];
            }
        }
    }

    /** one_sided on: a contact whose normal en points to the back of the (flat) mesh is mirrored
     *  to its front, as mcdem's engine does (src/engine/walls.rs): en and delta reversed, overlap
     *  2R - deltan = R + distance, and LIGGGHTS' contact kinematics (surface_model_default: vn,
     *  the contact radius R - deltan/2 and the rolling part of the tangential velocity) redone
     *  for the mirrored contact, so that LIGGGHTS' tangential and rolling models see it too. */
    void mirror_to_front(SurfacesIntersectData &sidata) {
        LAMMPS_NS::TriMesh *mesh = sidata.mesh;
        if (!mesh)
            fail_here("fix wall/gran model mcdem: one_sided on: only a mesh wall can be one-sided (a "
                      "primitive wall has no front side)");
        if (mesh->size() == 0) return;
        double n[3], m[3];
        mesh->surfaceNorm(0, n);
        if (std::find(flat_meshes_.begin(), flat_meshes_.end(), mesh) == flat_meshes_.end()) {
            for (int t = 1; t < mesh->size(); ++t) {
                mesh->surfaceNorm(t, m);
                if (n[0] * m[0] + n[1] * m[1] + n[2] * m[2] < 1.0 - 1e-10)
                    fail_here("fix wall/gran model mcdem: one_sided on needs a flat mesh whose "
                              "triangles all face one direction (a plate); this mesh's triangles "
                              "face several");
            }
            flat_meshes_.push_back(mesh);
        }
        if (sidata.en[0] * n[0] + sidata.en[1] * n[1] + sidata.en[2] * n[2] >= 0.0) return;
        double *d = sidata.delta;
        const double rot_old[3] = {d[2] * sidata.wr2 - d[1] * sidata.wr3, d[0] * sidata.wr3 - d[2] * sidata.wr1,
                                   d[1] * sidata.wr1 - d[0] * sidata.wr2};
        for (int k = 0; k < 3; ++k) {
            sidata.en[k] = -sidata.en[k];
            d[k] = -d[k];
        }
        sidata.deltan = 2.0 * sidata.radi - sidata.deltan;
        sidata.vn = -sidata.vn;
        const double cr = sidata.radi - 0.5 * sidata.deltan;
        sidata.cri = cr;
        sidata.wr1 = cr * sidata.omega_i[0] * sidata.rinv;
        sidata.wr2 = cr * sidata.omega_i[1] * sidata.rinv;
        sidata.wr3 = cr * sidata.omega_i[2] * sidata.rinv;
        const double rot_new[3] = {d[2] * sidata.wr2 - d[1] * sidata.wr3, d[0] * sidata.wr3 - d[2] * sidata.wr1,
                                   d[1] * sidata.wr1 - d[0] * sidata.wr2};
        sidata.vtr1 += rot_old[0] - rot_new[0];
        sidata.vtr2 += rot_old[1] - rot_new[1];
        sidata.vtr3 += rot_old[2] - rot_new[2];
    }

    /** error->one() for a condition met on this rank only. LIGGGHTS prints the message to a
     *  buffered screen and aborts; print it to stderr first so that it is not lost. */
    void fail_here(const char *message) {
        std::fprintf(stderr, "ERROR on proc %d: %s\n", comm->me, message);
        std::fflush(stderr);
        if (screen) std::fflush(screen);
        if (logfile) std::fflush(logfile);
        error->one(FLERR, message);
    }

    void missing_law(const SurfacesIntersectData &sidata) {
        char message[mcdem_liggghts::MESSAGE_LEN];
        std::snprintf(message, sizeof message,
                      "%s: no law for types %d and %d (laws were built for types 1..%d at the start of "
                      "the run)", caller(), sidata.itype, sidata.jtype, ntypes_);
        fail_here(message);
    }

    void evaluation_failed(const SurfacesIntersectData &sidata, const char *reason) {
        char message[2 * mcdem_liggghts::MESSAGE_LEN];
        if (sidata.is_wall)
            std::snprintf(message, sizeof message, "%s: contact of atom %d with the wall (type %d) at step "
                          BIGINT_FORMAT ", overlap %g m: %s", caller(), atom->tag[sidata.i], sidata.jtype,
                          update->ntimestep, sidata.deltan, reason);
        else
            std::snprintf(message, sizeof message, "%s: contact of atoms %d and %d at step " BIGINT_FORMAT
                          ", overlap %g m: %s", caller(), atom->tag[sidata.i], atom->tag[sidata.j],
                          update->ntimestep, sidata.deltan, reason);
        fail_here(message);
    }

    ContactModelBase *cmb_;
    bool is_wall_;
    int history_offset_;  // first of the MCDEM_NORMAL_HISTORY_LEN values of mcdem_normal_history

    // the deck's settings, by their index in the law's table (mcdem_setting_describe)
    std::vector<std::string> setting_text_;               // choice and number settings
    bool setting_flag_[mcdem_liggghts::MAX_SETTINGS];     // on/off settings
    mcdem_options options_;                               // the law's options from them
    int stress_volume_;   // the stress volume in force (the pair style's mc_volume)
    bool stress_tensor_;  // the stress tensors are accumulated (the pair style's pressure lateral)
    bool one_sided_;                                // one_sided on (mesh walls only)
    std::vector<LAMMPS_NS::TriMesh *> flat_meshes_; // meshes checked flat for one_sided
    int tangential_, rolling_;  // the LIGGGHTS sub-models this model is combined with

    int ntypes_;
    double *youngs_modulus_;
    double *poissons_ratio_;
    std::vector<mcdem_law *> laws_;  // [itype * (ntypes + 1) + jtype]

    FixPropertyAtom *stress_fix_;
    FixPropertyAtom *extra_fix_;  // mcdemStressExtra, or NULL with the default variants
    bool stress_active_;   // accumulate S_i (pairs always; walls if the pair style is mcdem)
    bigint last_pass_step_;
    bool reported_;
    bool multicontact_;             // some law of this model has beta > 0 (gain check on)
    bool gain_warned_;              // the gain warning was given (once per simulation)
    std::vector<double> gain_sum_;  // sum of the gain numerators per atom, this pair pass, m^3
    bool stiffness_pass_;           // this pair pass sums the contact stiffnesses (stability watch)
    double stability_start_;        // C of the current run's set-up pass
    bool stability_warned_;         // the stability warning was given (once per simulation)
    std::vector<double> stiffness_sum_;  // sum of the contact stiffnesses per atom, N/m
    std::vector<double> stiffest_;       // the stiffest contact of each atom, N/m
    std::vector<int> stiffest_partner_;  // and the tag at its other side
};

}  // namespace ContactModels
}  // namespace LIGGGHTS

namespace mcdem_liggghts {

inline bool detect_submodels(LIGGGHTS::ContactModels::ContactModelBase *cmb, int &tangential, int &rolling) {
    using namespace LIGGGHTS::ContactModels;
#define MCDEM_DETECT(TANGENTIAL, ROLLING)                                                              \
    if (dynamic_cast<ContactModel<GranStyle<MCDEM, TANGENTIAL, COHESION_OFF, ROLLING, SURFACE_DEFAULT> > *>( \
            cmb)) {                                                                                    \
        tangential = (TANGENTIAL == TANGENTIAL_HISTORY) ? MCDEM_TANGENTIAL_HISTORY                    \
                                                        : MCDEM_TANGENTIAL_NO_HISTORY;                 \
        rolling = (ROLLING == ROLLING_CDT)     ? MCDEM_ROLLING_CDT                                     \
                  : (ROLLING == ROLLING_EPSD2) ? MCDEM_ROLLING_EPSD2                                   \
                                               : MCDEM_ROLLING_OFF;                                    \
        return true;                                                                                   \
    }
    MCDEM_FOR_EACH_COMBINATION(MCDEM_DETECT)
#undef MCDEM_DETECT
    return false;
}

}  // namespace mcdem_liggghts

#endif /* MCDEM_NORMAL_MODEL_MCDEM_H */
