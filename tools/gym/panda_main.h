/* panda_main.h - the Panda scenario's command-line run (panda_main.c). */
#ifndef SBIK_GYM_PANDA_MAIN_H
#define SBIK_GYM_PANDA_MAIN_H

#include "../fixtures/gym_arm.h"

/* Run the Panda in mode; csv ("-": standard output), summary (NULL:
 * standard error), svg (folder) as sbik-gym's options. Exit status. */
int panda_main(gym_mode mode, const sbik_method_settings *method, const char *csv,
               const char *summary, const char *svg);

/* The same for the clutter scenario (clutter_main.c, docs/clutter.md):
 * modes safe and smooth; any other mode exits 2. */
int clutter_main(gym_mode mode, const sbik_method_settings *method, const char *csv,
                 const char *summary, const char *svg);

#endif /* SBIK_GYM_PANDA_MAIN_H */
