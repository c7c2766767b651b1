/*
 * svg.h - a small SVG writer for the gym's figures: a document, a few
 * primitives, and a plot (a data-to-pixel frame with axes, ticks, labels,
 * legend and clipped, decimated series). Host side (stdio); no dependency.
 *
 * Coordinates are pixels, y downward, unless a function takes data values
 * (the svg_plot_* ones). attrs arguments are raw attribute text put inside
 * the element (e.g. "stroke=\"#c00\" stroke-width=\"2\""), NULL for none;
 * text arguments are escaped.
 */
#ifndef SBIK_GYM_SVG_H
#define SBIK_GYM_SVG_H

#include <stdio.h>

typedef struct {
    FILE *f;
    int failed;  /* a write failed */
    int next_id; /* for clip paths */
} svg_doc;

/* Create path with a width x height page, a <title> and a white background.
 * Returns 0 or -1 (cannot open). */
int svg_open(svg_doc *d, const char *path, double width, double height, const char *title);
/* Close the root element and the file. Returns 0, or -1 if any write failed. */
int svg_close(svg_doc *d);

void svg_raw(svg_doc *d, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Escaped text content (no element). */
void svg_escaped(svg_doc *d, const char *text);
void svg_line(svg_doc *d, double x1, double y1, double x2, double y2, const char *attrs);
void svg_rect(svg_doc *d, double x, double y, double w, double h, const char *attrs);
void svg_circle(svg_doc *d, double cx, double cy, double r, const char *attrs);
/* n points, xy interleaved (x0, y0, x1, y1, ...). */
void svg_polyline(svg_doc *d, const double *xy, long n, const char *attrs);
void svg_text(svg_doc *d, double x, double y, const char *attrs, const char *text);
void svg_group_begin(svg_doc *d, const char *attrs);
void svg_group_end(svg_doc *d);

/* A plot frame: pixels [px, px + pw] x [py, py + ph] show data
 * [x0, x1] x [y0, y1] (y up). ylog: y axis in decades (y0, y1 > 0). */
typedef struct {
    svg_doc *doc;
    double px, py, pw, ph;
    double x0, x1, y0, y1;
    int ylog;
    int yticks; /* 1 (the default): numbered y ticks; 0: none (custom labels) */
    int clip_id;
} svg_plot;

void svg_plot_init(svg_plot *p, svg_doc *d, double px, double py, double pw, double ph, double x0,
                   double x1, double y0, double y1, int ylog);
/* Shrink one data range so that a data unit is as long on both axes
 * (for drawing the arm), keeping the given ranges visible and centred. */
void svg_plot_equal_aspect(svg_plot *p);
double svg_plot_x(const svg_plot *p, double x);
double svg_plot_y(const svg_plot *p, double y);
/* Frame, grid, ticks with labels, axis labels (with their units) and a title
 * above the frame. Any text may be NULL. */
void svg_plot_axes(svg_plot *p, const char *title, const char *xlabel, const char *ylabel);
/* Start/end drawing clipped to the frame. */
void svg_plot_clip_begin(svg_plot *p);
void svg_plot_clip_end(svg_plot *p);
/* A data series as one or more polylines (NaN breaks it), decimated to what
 * the pixels can show (per half-pixel column: first, lowest, highest, last),
 * drawn clipped; id (may be NULL) names the group that holds it. */
void svg_plot_series(svg_plot *p, const double *x, const double *y, long n, const char *id,
                     const char *attrs);
/* A curve in the plane (x not monotonic, e.g. a path), decimated to points
 * at least 0.7 px apart, drawn clipped; NaN breaks it. */
void svg_plot_path(svg_plot *p, const double *x, const double *y, long n, const char *id,
                   const char *attrs);
/* A horizontal line across the frame at data y. */
void svg_plot_hline(svg_plot *p, double y, const char *id, const char *attrs);
/* A legend box in the frame's top-right (corner 0), top-left (1),
 * bottom-right (2) or bottom-left (3): n samples, each drawn with
 * sample_attrs[i] as a short line (or, when it starts with "fill", a
 * square), labelled labels[i]. */
void svg_plot_legend(svg_plot *p, int corner, int n, const char *const *labels,
                     const char *const *sample_attrs);

/* A "nice" tick step (1, 2 or 5 times a power of ten) giving about
 * target ticks over span. */
double svg_nice_step(double span, int target);

#endif /* SBIK_GYM_SVG_H */
