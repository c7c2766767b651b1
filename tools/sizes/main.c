/*
 * sbik-sizes - what the memory of this build's limits costs: the solver
 * struct (everything a step needs), the SVD scratch, and the limits
 * themselves. `make sizes` prints it for the default and the gym's limits.
 */
#include <stdio.h>
#include <string.h>
#include "sbik/sbik.h"

int main(int argc, char **argv)
{
    if (argc > 1) {
        int help = strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0;
        if (!help) fprintf(stderr, "sbik-sizes: unknown option '%s'\n", argv[1]);
        fprintf(help ? stdout : stderr,
                "usage: sbik-sizes [--help]\n"
                "Prints the scalar type, the limits and the bytes of the solver\n"
                "(SBIK_SOLVER_SIZE), the SVD scratch and the report of this build.\n");
        return help ? 0 : 2;
    }
    printf("scalar %s (%zu bytes)\n", sizeof(sbik_real) == sizeof(float) ? "float" : "double",
           sizeof(sbik_real));
    printf("limits joints %d tasks %d rows/task %d K %d stack rows %d svd sweeps %d\n",
           SBIK_MAX_JOINTS, SBIK_MAX_TASKS, SBIK_MAX_TASK_ROWS, SBIK_MAX_ENUMERATED,
           SBIK_MAX_STACK_ROWS, SBIK_SVD_MAX_SWEEPS);
    printf("sizeof(sbik_solver) %zu bytes (SBIK_SOLVER_SIZE %zu)\n", sizeof(sbik_solver),
           (size_t)SBIK_SOLVER_SIZE);
    printf("sizeof(sbik_controller) %zu bytes\n", sizeof(sbik_controller));
    printf("sizeof(sbik_svd_work) %zu bytes\n", sizeof(sbik_svd_work));
    printf("sizeof(sbik_report) %zu bytes\n", sizeof(sbik_report));
    printf("sizeof(sbik_chain) %zu bytes\n", sizeof(sbik_chain));
    return 0;
}
