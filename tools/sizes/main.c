/*
 * sbik-sizes - what the memory of this build's limits costs: the solver
 * struct (everything a step needs), the SVD scratch, and the limits
 * themselves. `make sizes` prints it for the default and the gym's limits.
 */
#include <stdio.h>
#include <string.h>
#include "sbik/sbik.h"
#include "solver_internal.h"
#include "chain_internal.h"
#include "rate_internal.h"
#include "controller_internal.h"

/* One object: its public size (SBIK_X_SIZE rounded up to whole sbik_align
 * units), the formula, and the private layout it holds; the difference is
 * the slack the formula leaves. */
static void object(const char *type, const char *macro, size_t public_size, size_t formula,
                   size_t layout)
{
    printf("sizeof(%s) %zu bytes (%s %zu), private layout %zu, slack %zu (%.1f %%)\n", type,
           public_size, macro, formula, layout, public_size - layout,
           100.0 * (double)(public_size - layout) / (double)layout);
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        int help = strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0;
        if (!help) fprintf(stderr, "sbik-sizes: unknown option '%s'\n", argv[1]);
        fprintf(help ? stdout : stderr,
                "usage: sbik-sizes [--help]\n"
                "Prints the scalar type, the limits and the bytes of the solver\n"
                "(SBIK_SOLVER_SIZE), chain, controller and runner with the private\n"
                "layouts they hold, the SVD scratch and the report of this build.\n");
        return help ? 0 : 2;
    }
    printf("scalar %s (%zu bytes)\n", sizeof(sbik_real) == sizeof(float) ? "float" : "double",
           sizeof(sbik_real));
    printf("limits joints %d tasks %d rows/task %d K %d stack rows %d svd sweeps %d\n",
           SBIK_MAX_JOINTS, SBIK_MAX_TASKS, SBIK_MAX_TASK_ROWS, SBIK_MAX_ENUMERATED,
           SBIK_MAX_STACK_ROWS, SBIK_SVD_MAX_SWEEPS);
#define OBJECT(type, macro, layout) \
    object(#type, #macro, sizeof(type), (size_t)(macro), sizeof(layout))
    OBJECT(sbik_solver, SBIK_SOLVER_SIZE, sbik_solver_impl);
    OBJECT(sbik_chain, SBIK_CHAIN_SIZE, sbik_chain_state);
    OBJECT(sbik_controller, SBIK_CONTROLLER_SIZE, sbik_controller_impl);
    OBJECT(sbik_rate, SBIK_RATE_SIZE, sbik_rate_impl);
    printf("sizeof(sbik_svd_work) %zu bytes\n", sizeof(sbik_svd_work));
    printf("sizeof(sbik_report) %zu bytes\n", sizeof(sbik_report));
    return 0;
}
