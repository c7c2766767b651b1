/* panda_figures.c - the Panda run's SVG figures (panda_run.h). */
#include "panda_run.h"

int panda_write_figures(const panda_trace *tr, const char *dir)
{
    (void)tr;
    (void)dir;
    return -1;
}
