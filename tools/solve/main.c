/* sbik-solve: one solver step from a text file (reference §9). See problem.h. */
#include "problem.h"

int main(int argc, char **argv)
{
    return sbik_solve_main(argc, argv, stdin, stdout, stderr);
}
