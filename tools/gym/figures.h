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

/* One figure of n joints' speeds (derivative 0) or their accelerations
 * between consecutive rows (derivative 1, the difference over dt): rows
 * samples at times t of qd (rows x n, row-major), with +-limit[j] where
 * finite; scratch holds rows values. Series ids qdJ / qddJ, lines
 * qdJ-limit-max/-min. Shared by the planar and the Panda figures.
 * Returns 0, or -1 when the file cannot be written. */
int gym_write_rate_figure(const char *path, int n, long rows, const double *t, const double *qd,
                          const double *limit, double dt, int derivative, double *scratch);

#endif /* SBIK_GYM_FIGURES_H */
