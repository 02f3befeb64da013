/* MPI glue for the CLI (mpi.c): no-ops without MPI. */
#ifndef CF_MPI_GLUE_H
#define CF_MPI_GLUE_H
void cf_mpi_start(int *argc, char ***argv, int *rank, int *size);
/* The largest of every process's code (a barrier: all processes wait for each other). */
int cf_mpi_worst(int code);
void cf_mpi_stop(void);
int cf_mpi_available(void);
#endif
