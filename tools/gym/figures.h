/*
 * figures.h - the paper's figures (Figs. 2-9) and an animation of a gym run,
 * as standalone SVG files drawn with svg.h.
 */
#ifndef SBIK_GYM_FIGURES_H
#define SBIK_GYM_FIGURES_H

#include "run.h"

/* Write into the existing folder dir: arm.svg (snapshots over the paths),
 * activation.svg, joints.svg, distance.svg, position.svg, anim.svg, speed.svg
 * and accel.svg (joint speeds and accelerations, with their limits).
 * Returns 0, or -1 when a file cannot be written. */
int gym_write_figures(const gym_trace *tr, const char *dir);

#endif /* SBIK_GYM_FIGURES_H */
