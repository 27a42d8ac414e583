/*
 * fix_wall_reflect.cpp — `fix ID group wall/reflect face arg ... [units box|lattice]` for
 * Debian's LIGGGHTS 3.8, which documents the LAMMPS fix but no longer builds it (the source
 * left LIGGGHTS-PUBLIC in 3.2.0; `fix wall/reflect` is an "Invalid fix style" there). The
 * launcher registers it (mcdem_liggghts_install); under LD_PRELOAD it is not available.
 *
 * Semantics as documented for LAMMPS/LIGGGHTS and as mcdem's engine does it
 * (src/engine/fixes.rs): in post_integrate, after `nve/sphere` and `move/mesh` moved particles
 * and meshes, every centre of the group beyond a face by d is put back inside by d and that
 * velocity component changes sign. Faces: xlo xhi ylo yhi zlo zhi, each at EDGE (the box face
 * when the fix is created), a constant, or v_name, an equal-style variable evaluated at every
 * step. `units` applies to constants and variables (default box, as LIGGGHTS' page says).
 * `inelastic yes` (mcdem's keyword, not LAMMPS'): a centre beyond a face is put back the same
 * way, but an outward velocity component is removed (impulse m·|v|) instead of reversed.
 *
 * Output (an mcdem extension, the same in mcdem's fix): a global vector, f_ID[k] for face k in
 * the order given, the load the face carried — the reflections' momentum 2·m·|v| of each step
 * over that step's dt, along +axis (positive at a high face, negative at a low face), averaged
 * over the last N steps of `average N` [1] (fewer before N steps have run, 0 before any);
 * summed over the ranks. docs/compaction.md "Plate stress".
 */
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <string>

#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "input.h"
#include "lattice.h"
#include "modify.h"
#include "update.h"
#include "variable.h"
#include "atom.h"
#include "comm.h"

#include "mcdem_plugin.h"

namespace {

using namespace LAMMPS_NS;

const char *const FACE_NAMES[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};

class FixWallReflectMcdem : public Fix {
public:
    FixWallReflectMcdem(LAMMPS *lmp, int narg, char **arg)
        : Fix(lmp, narg, arg), nface_(0), any_variable_(false), window_(1), inelastic_(false) {
        bool lattice_units = false;
        int k = 3;
        while (k < narg) {
            int which = -1;
            for (int f = 0; f < 6; ++f)
                if (std::strcmp(arg[k], FACE_NAMES[f]) == 0) which = f;
            if (which >= 0) {
                if (k + 1 >= narg) error_face("needs a position (EDGE, a number or v_name)", which);
                for (int m = 0; m < nface_; ++m)
                    if (face_[m] == which) error_face("given twice (LAMMPS: Wall defined twice)", which);
                const char *where = arg[k + 1];
                style_[nface_] = CONSTANT;
                coord_[nface_] = 0.0;
                if (std::strcmp(where, "EDGE") == 0) {
                    style_[nface_] = EDGE;
                    coord_[nface_] = which % 2 ? domain->boxhi[which / 2] : domain->boxlo[which / 2];
                } else if (std::strncmp(where, "v_", 2) == 0) {
                    if (where[2] == '\0') error_face("'v_' needs a variable name", which);
                    style_[nface_] = VARIABLE;
                    variable_[nface_] = where + 2;
                    any_variable_ = true;
                } else {
                    coord_[nface_] = force->numeric(FLERR, where);
                }
                face_[nface_++] = which;
                k += 2;
            } else if (std::strcmp(arg[k], "average") == 0) {
                /* The same range and messages as mcdem's parser (src/deck/parse.rs). */
                if (k + 1 >= narg) error->all(FLERR, "fix wall/reflect: 'average' needs a number of steps");
                char *end = 0;
                const long n = std::strtol(arg[k + 1], &end, 10);
                if (end == arg[k + 1] || *end != '\0' || n < 1 || n > MAX_AVERAGE) {
                    std::string m = std::string("fix wall/reflect average '") + arg[k + 1] +
                                    "': expected a number of steps in 1..=1000000";
                    error->all(FLERR, m.c_str());
                }
                window_ = static_cast<int>(n);
                k += 2;
            } else if (std::strcmp(arg[k], "inelastic") == 0) {
                /* mcdem's keyword (src/deck/parse/fixes.rs), the same words and message */
                const char *w = k + 1 < narg ? arg[k + 1] : "";
                if (!std::strcmp(w, "yes") || !std::strcmp(w, "on")) inelastic_ = true;
                else if (!std::strcmp(w, "no") || !std::strcmp(w, "off")) inelastic_ = false;
                else {
                    std::string m = std::string("wall/reflect inelastic: expected yes or no, got '") + w + "'";
                    error->all(FLERR, m.c_str());
                }
                k += 2;
            } else if (std::strcmp(arg[k], "units") == 0) {
                if (k + 1 >= narg) error->all(FLERR, "fix wall/reflect: 'units' needs box or lattice");
                if (std::strcmp(arg[k + 1], "box") == 0) lattice_units = false;
                else if (std::strcmp(arg[k + 1], "lattice") == 0) lattice_units = true;
                else error->all(FLERR, "fix wall/reflect: units must be box or lattice");
                k += 2;
            } else {
                std::string m = std::string("fix wall/reflect: '") + arg[k] +
                                "' is not a face (xlo, xhi, ylo, yhi, zlo, zhi), 'units', 'average' or 'inelastic'";
                error->all(FLERR, m.c_str());
            }
        }
        if (nface_ == 0)
            error->all(FLERR, "fix wall/reflect needs at least one face: xlo|xhi|ylo|yhi|zlo|zhi followed by "
                              "EDGE, a number or v_name");
        const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
        for (int m = 0; m < nface_; ++m)
            if (periodic[face_[m] / 2])
                error_face("is on a periodic boundary (LAMMPS: Cannot use fix wall/reflect in periodic dimension)",
                           face_[m]);
        const double scale[3] = {lattice_units ? domain->lattice->xlattice : 1.0,
                                 lattice_units ? domain->lattice->ylattice : 1.0,
                                 lattice_units ? domain->lattice->zlattice : 1.0};
        for (int m = 0; m < nface_; ++m) {
            scale_[m] = scale[face_[m] / 2];
            if (style_[m] == CONSTANT) coord_[m] *= scale_[m];
        }
        vector_flag = 1;
        size_vector = nface_;
        global_freq = 1;
        extvector = 1;
    }

    int setmask() { return FixConst::POST_INTEGRATE; }

    /* The variables exist and are equal-style (checked at every run, as LAMMPS does). */
    void init() {
        for (int m = 0; m < nface_; ++m) {
            if (style_[m] != VARIABLE) continue;
            index_[m] = input->variable->find(const_cast<char *>(variable_[m].c_str()));
            if (index_[m] < 0) {
                std::string e = "fix wall/reflect " + std::string(id) + ": no variable '" + variable_[m] + "'";
                error->all(FLERR, e.c_str());
            }
            if (!input->variable->equalstyle(index_[m])) {
                std::string e = "fix wall/reflect " + std::string(id) + ": v_" + variable_[m] +
                                " is not an equal-style variable";
                error->all(FLERR, e.c_str());
            }
        }
    }

    void post_integrate() {
        double **x = atom->x;
        double **v = atom->v;
        const int *mask = atom->mask;
        const int nlocal = atom->nlocal;
        const double *rmass = atom->rmass;
        if (any_variable_) modify->clearstep_compute();
        for (int m = 0; m < nface_; ++m) {
            double c = coord_[m];
            if (style_[m] == VARIABLE) c = input->variable->compute_equal(index_[m]) * scale_[m];
            const int d = face_[m] / 2;
            const bool hi = face_[m] % 2;
            double impulse = 0.0;
            for (int i = 0; i < nlocal; ++i) {
                if (!(mask[i] & groupbit)) continue;
                if ((hi ? x[i][d] > c : x[i][d] < c) && inelastic_) {
                    x[i][d] = hi ? c - (x[i][d] - c) : c + (c - x[i][d]);
                    const double vd = v[i][d];
                    if (hi ? vd > 0.0 : vd < 0.0) {
                        v[i][d] = 0.0;
                        impulse += rmass[i] * std::fabs(vd);
                    }
                } else if (hi ? x[i][d] > c : x[i][d] < c) {
                    x[i][d] = hi ? c - (x[i][d] - c) : c + (c - x[i][d]);
                    const double vd = v[i][d];
                    v[i][d] = -vd;
                    impulse += 2.0 * rmass[i] * std::fabs(vd);
                }
            }
            recent_[m].push_back((hi ? impulse : -impulse) / update->dt);
            while (static_cast<int>(recent_[m].size()) > window_) recent_[m].pop_front();
        }
        if (any_variable_) modify->addstep_compute(update->ntimestep + 1);
    }

    /* Face n's load: this rank's recent forces summed oldest first (as mcdem's
     * WallReflect::mean_force), summed over the ranks, over the number of steps kept. */
    double compute_vector(int n) {
        double local = 0.0;
        for (std::deque<double>::const_iterator f = recent_[n].begin(); f != recent_[n].end(); ++f) local += *f;
        double total = 0.0;
        MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
        return recent_[n].empty() ? 0.0 : total / static_cast<double>(recent_[n].size());
    }

private:
    enum Style { EDGE, CONSTANT, VARIABLE };
    static const long MAX_AVERAGE = 1000000;

    void error_face(const char *what, int which) {
        std::string m = std::string("fix wall/reflect: face ") + FACE_NAMES[which] + " " + what;
        error->all(FLERR, m.c_str());
    }

    int nface_;
    bool any_variable_;
    int face_[6];
    Style style_[6];
    double coord_[6];
    double scale_[6];
    std::string variable_[6];
    int index_[6];
    int window_;
    bool inelastic_;  // inelastic yes: put on the face, outward velocity removed
    std::deque<double> recent_[6];
};

Fix *create_fix_wall_reflect(LAMMPS *lmp, int narg, char **arg) { return new FixWallReflectMcdem(lmp, narg, arg); }

/* Modify::fix_map is private and LIGGGHTS has no public call to add a fix style. Access checks do
 * not apply to the names in an explicit instantiation (C++11 §14.7.2/12), so one can hand a
 * pointer to the member Modify::fix_map to a friend function; the map itself is used as LIGGGHTS uses it. */
typedef std::map<std::string, Fix *(*)(LAMMPS *, int, char **)> FixMap;
struct FixMapTag {
    typedef FixMap *Modify::*type;
    friend type fix_map_member(FixMapTag);
};
template <typename Tag, typename Tag::type Member>
struct ExposeMember {
    friend typename Tag::type fix_map_member(Tag) { return Member; }
};
template struct ExposeMember<FixMapTag, &Modify::fix_map>;

/* `fix ID group dt/adapt/mcdem ...` is mcdem's adaptive time step (docs/model.md §12); LIGGGHTS
 * keeps a fixed time step. The launcher knows the name only to refuse it with the reason, where
 * stock LIGGGHTS says "Invalid fix style". */
Fix *refuse_fix_dt_adapt(LAMMPS *lmp, int narg, char **arg) {
    lmp->error->all(FLERR, "fix dt/adapt/mcdem: the adaptive time step is mcdem's (mcdem run); LIGGGHTS "
                           "with the plugin keeps a fixed time step: run the deck with a fixed one "
                           "(inputs/decks/compaction.in: adapt 0; docs/model.md section 12)");
    return nullptr;
}

}  // namespace

void mcdem_liggghts_install_fixes(LAMMPS *lmp) {
    FixMap *map = lmp->modify->*fix_map_member(FixMapTag());
    if (map->find("wall/reflect") == map->end()) (*map)["wall/reflect"] = &create_fix_wall_reflect;
    if (map->find("dt/adapt/mcdem") == map->end()) (*map)["dt/adapt/mcdem"] = &refuse_fix_dt_adapt;
}
