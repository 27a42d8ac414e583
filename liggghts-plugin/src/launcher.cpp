/*
 * launcher.cpp — liggghts-mcdem: LIGGGHTS' usual main (MPI_Init, new LAMMPS, read the input)
 * linked with the mcdem plugin, so `model mcdem` works without LD_PRELOAD and the short form
 * `pair_style mcdem ...` is available. Command line as for liggghts: -in, -var, -log, -echo,
 * -screen, ...
 */
#include <mpi.h>

#include "input.h"
#include "lammps.h"

#include "mcdem_plugin.h"

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    LAMMPS_NS::LAMMPS *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
    mcdem_liggghts_install(lmp);
    lmp->input->file();
    delete lmp;
    MPI_Finalize();
    return 0;
}
