/*
 * sbik-sizes - what the memory of this build's limits costs: the solver
 * struct (everything a step needs), the SVD scratch, and the limits
 * themselves. `make sizes` prints it for the default and the gym's limits.
 */
#include <stdio.h>
#include "sbik/sbik.h"

int main(void)
{
    printf("scalar %s (%zu bytes)\n", sizeof(sbik_real) == sizeof(float) ? "float" : "double",
           sizeof(sbik_real));
    printf("limits joints %d tasks %d rows/task %d K %d stack rows %d svd sweeps %d\n",
           SBIK_MAX_JOINTS, SBIK_MAX_TASKS, SBIK_MAX_TASK_ROWS, SBIK_MAX_ENUMERATED,
           SBIK_MAX_STACK_ROWS, SBIK_SVD_MAX_SWEEPS);
    printf("sizeof(sbik_solver) %zu bytes\n", sizeof(sbik_solver));
    printf("sizeof(sbik_svd_work) %zu bytes\n", sizeof(sbik_svd_work));
    printf("sizeof(sbik_report) %zu bytes\n", sizeof(sbik_report));
    printf("sizeof(sbik_chain) %zu bytes\n", sizeof(sbik_chain));
    return 0;
}
