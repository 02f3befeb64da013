/* MPI for `curvefold scan` across processes: the only file that touches MPI.  Without MPI at
 * build time (or when not started by mpirun) there is one process of rank 0. */
#include "mpi_glue.h"

#include <stdlib.h>

#ifdef CF_HAVE_MPI
#include <mpi.h>
static int started;

/* MPI is initialised only under a launcher: a plain `curvefold` never touches it. */
static int under_launcher(void)
{
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

void cf_mpi_start(int *argc, char ***argv, int *rank, int *size)
{
  *rank = 0;
  *size = 1;
  if (!under_launcher()) return;
  MPI_Init(argc, argv);
  started = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
}

int cf_mpi_worst(int code)
{
  if (!started) return code;
  int worst = code;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return worst;
}

void cf_mpi_stop(void)
{
  if (started) MPI_Finalize();
  started = 0;
}
int cf_mpi_available(void) { return 1; }
#else
void cf_mpi_start(int *argc, char ***argv, int *rank, int *size)
{
  (void)argc, (void)argv;
  *rank = 0;
  *size = 1;
}
int cf_mpi_worst(int code) { return code; }
void cf_mpi_stop(void) {}
int cf_mpi_available(void) { return 0; }
#endif
