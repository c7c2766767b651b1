/*
 * svg.c - the gym's SVG writer (see svg.h).
 */
#include <math.h>
#include <stdarg.h>
#include <string.h>
#include "svg.h"

int svg_open(svg_doc *d, const char *path, double width, double height, const char *title)
{
    d->f = fopen(path, "w");
    d->failed = 0;
    d->next_id = 0;
    if (!d->f) return -1;
    svg_raw(d, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    svg_raw(d,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.0f\" "
            "height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" font-family=\"Helvetica, Arial, "
            "sans-serif\" font-size=\"12\">\n",
            width, height, width, height);
    svg_raw(d, "<title>");
    svg_escaped(d, title ? title : "");
    svg_raw(d, "</title>\n");
    svg_rect(d, 0, 0, width, height, "fill=\"#ffffff\"");
    return 0;
}

int svg_close(svg_doc *d)
{
    int rc;
    svg_raw(d, "</svg>\n");
    rc = d->failed || ferror(d->f) ? -1 : 0;
    if (fclose(d->f) != 0) rc = -1;
    d->f = NULL;
    return rc;
}

void svg_raw(svg_doc *d, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (vfprintf(d->f, fmt, ap) < 0) d->failed = 1;
    va_end(ap);
}

void svg_escaped(svg_doc *d, const char *text)
{
    const char *c;
    for (c = text; *c; c++) {
        switch (*c) {
        case '&': svg_raw(d, "&amp;"); break;
        case '<': svg_raw(d, "&lt;"); break;
        case '>': svg_raw(d, "&gt;"); break;
        case '"': svg_raw(d, "&quot;"); break;
        default:
            if (fputc(*c, d->f) == EOF) d->failed = 1;
        }
    }
}

static const char *or_empty(const char *s)
{
    return s ? s : "";
}

void svg_line(svg_doc *d, double x1, double y1, double x2, double y2, const char *attrs)
{
    svg_raw(d, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" %s/>\n", x1, y1, x2, y2,
            or_empty(attrs));
}

void svg_rect(svg_doc *d, double x, double y, double w, double h, const char *attrs)
{
    svg_raw(d, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" %s/>\n", x, y,
            w < 0 ? 0 : w, h < 0 ? 0 : h, or_empty(attrs));
}

void svg_circle(svg_doc *d, double cx, double cy, double r, const char *attrs)
{
    svg_raw(d, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" %s/>\n", cx, cy, r, or_empty(attrs));
}

void svg_polyline(svg_doc *d, const double *xy, long n, const char *attrs)
{
    long i;
    if (n < 1) return;
    svg_raw(d, "<polyline fill=\"none\" %s points=\"", or_empty(attrs));
    for (i = 0; i < n; i++) svg_raw(d, "%s%.2f,%.2f", i ? " " : "", xy[2 * i], xy[2 * i + 1]);
    svg_raw(d, "\"/>\n");
}

void svg_text(svg_doc *d, double x, double y, const char *attrs, const char *text)
{
    svg_raw(d, "<text x=\"%.2f\" y=\"%.2f\" %s>", x, y, or_empty(attrs));
    svg_escaped(d, text);
    svg_raw(d, "</text>\n");
}

void svg_group_begin(svg_doc *d, const char *attrs)
{
    svg_raw(d, "<g %s>\n", or_empty(attrs));
}

void svg_group_end(svg_doc *d)
{
    svg_raw(d, "</g>\n");
}

/* ---- plots ---- */

void svg_plot_init(svg_plot *p, svg_doc *d, double px, double py, double pw, double ph, double x0,
                   double x1, double y0, double y1, int ylog)
{
    p->doc = d;
    p->px = px;
    p->py = py;
    p->pw = pw;
    p->ph = ph;
    p->ylog = ylog;
    p->yticks = 1;
    if (ylog) {
        if (!(y0 > 0)) y0 = 1e-12;
        if (!(y1 > y0)) y1 = y0 * 10;
    } else if (!(y1 > y0)) {
        y0 -= 0.5;
        y1 += 0.5;
    }
    if (!(x1 > x0)) {
        x0 -= 0.5;
        x1 += 0.5;
    }
    p->x0 = x0;
    p->x1 = x1;
    p->y0 = y0;
    p->y1 = y1;
    p->clip_id = -1;
}

void svg_plot_equal_aspect(svg_plot *p)
{
    double sx = p->pw / (p->x1 - p->x0);
    double sy = p->ph / (p->y1 - p->y0);
    if (sx > sy) {
        double half = 0.5 * p->pw / sy, mid = 0.5 * (p->x0 + p->x1);
        p->x0 = mid - half;
        p->x1 = mid + half;
    } else {
        double half = 0.5 * p->ph / sx, mid = 0.5 * (p->y0 + p->y1);
        p->y0 = mid - half;
        p->y1 = mid + half;
    }
}

double svg_plot_x(const svg_plot *p, double x)
{
    return p->px + p->pw * (x - p->x0) / (p->x1 - p->x0);
}

double svg_plot_y(const svg_plot *p, double y)
{
    double u;
    if (p->ylog) {
        /* Zero or negative values sit just below the frame (clipped away). */
        double v = y > 0 ? log10(y) : log10(p->y0) - 1.0;
        u = (v - log10(p->y0)) / (log10(p->y1) - log10(p->y0));
    } else {
        u = (y - p->y0) / (p->y1 - p->y0);
    }
    return p->py + p->ph * (1.0 - u);
}

double svg_nice_step(double span, int target)
{
    double raw, mag, f;
    if (!(span > 0) || target < 1) return 1.0;
    raw = span / target;
    mag = pow(10.0, floor(log10(raw)));
    f = raw / mag;
    if (f < 1.5) return mag;
    if (f < 3.5) return 2 * mag;
    if (f < 7.5) return 5 * mag;
    return 10 * mag;
}

static int decimals_for(double step)
{
    int dec = 0;
    while (dec < 9 && step * pow(10.0, dec) < 0.999) dec++;
    return dec;
}

static void tick_label(char *buf, size_t size, double v, int dec)
{
    if (fabs(v) < 1e-12) v = 0.0; /* no "-0" */
    snprintf(buf, size, "%.*f", dec, v);
}

#define GRID "stroke=\"#e3e3e3\" stroke-width=\"1\""
#define AXIS "stroke=\"#333333\" stroke-width=\"1\""

void svg_plot_axes(svg_plot *p, const char *title, const char *xlabel, const char *ylabel)
{
    svg_doc *d = p->doc;
    double step, v, first;
    char buf[64];
    int dec, i;

    svg_group_begin(d, "class=\"axes\"");
    svg_rect(d, p->px, p->py, p->pw, p->ph, "fill=\"#fcfcfc\" stroke=\"none\"");
    /* x ticks */
    step = svg_nice_step(p->x1 - p->x0, (int)(p->pw / 70) > 2 ? (int)(p->pw / 70) : 2);
    dec = decimals_for(step);
    first = ceil(p->x0 / step - 1e-9) * step;
    for (i = 0, v = first; v <= p->x1 + 1e-9 * step && i < 100; i++, v = first + i * step) {
        double X = svg_plot_x(p, v);
        svg_line(d, X, p->py, X, p->py + p->ph, GRID);
        svg_line(d, X, p->py + p->ph, X, p->py + p->ph + 5, AXIS);
        tick_label(buf, sizeof buf, v, dec);
        svg_text(d, X, p->py + p->ph + 17, "text-anchor=\"middle\" font-size=\"11\"", buf);
    }
    /* y ticks */
    if (p->ylog) {
        int k0 = (int)ceil(log10(p->y0) - 1e-9), k1 = (int)floor(log10(p->y1) + 1e-9), k;
        for (k = k0; k <= k1 && k - k0 < 40; k++) {
            double Y = svg_plot_y(p, pow(10.0, k));
            svg_line(d, p->px, Y, p->px + p->pw, Y, GRID);
            svg_line(d, p->px - 5, Y, p->px, Y, AXIS);
            svg_raw(d,
                    "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\" font-size=\"11\">10"
                    "<tspan dy=\"-5\" font-size=\"8\">%d</tspan></text>\n",
                    p->px - 8, Y + 4, k);
        }
    } else if (p->yticks) {
        step = svg_nice_step(p->y1 - p->y0, (int)(p->ph / 45) > 2 ? (int)(p->ph / 45) : 2);
        dec = decimals_for(step);
        first = ceil(p->y0 / step - 1e-9) * step;
        for (i = 0, v = first; v <= p->y1 + 1e-9 * step && i < 100; i++, v = first + i * step) {
            double Y = svg_plot_y(p, v);
            svg_line(d, p->px, Y, p->px + p->pw, Y, GRID);
            svg_line(d, p->px - 5, Y, p->px, Y, AXIS);
            tick_label(buf, sizeof buf, v, dec);
            svg_text(d, p->px - 8, Y + 4, "text-anchor=\"end\" font-size=\"11\"", buf);
        }
    }
    svg_rect(d, p->px, p->py, p->pw, p->ph, "fill=\"none\" " AXIS);
    if (title)
        svg_text(d, p->px + p->pw / 2, p->py - 10,
                 "text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\"", title);
    if (xlabel)
        svg_text(d, p->px + p->pw / 2, p->py + p->ph + 34, "text-anchor=\"middle\"", xlabel);
    if (ylabel) {
        double X = p->px - 48, Y = p->py + p->ph / 2;
        svg_raw(d,
                "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" "
                "transform=\"rotate(-90 %.2f %.2f)\">",
                X, Y, X, Y);
        svg_escaped(d, ylabel);
        svg_raw(d, "</text>\n");
    }
    svg_group_end(d);
}

void svg_plot_clip_begin(svg_plot *p)
{
    svg_doc *d = p->doc;
    if (p->clip_id < 0) {
        p->clip_id = d->next_id++;
        svg_raw(d, "<clipPath id=\"clip%d\">", p->clip_id);
        svg_raw(d, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/>", p->px, p->py,
                p->pw, p->ph);
        svg_raw(d, "</clipPath>\n");
    }
    svg_raw(d, "<g clip-path=\"url(#clip%d)\">\n", p->clip_id);
}

void svg_plot_clip_end(svg_plot *p)
{
    svg_group_end(p->doc);
}

/* Points of one polyline being written. */
typedef struct {
    svg_doc *d;
    const char *attrs;
    long count;
} poly_out;

static void poly_point(poly_out *o, double X, double Y)
{
    if (o->count == 0) svg_raw(o->d, "<polyline fill=\"none\" %s points=\"", or_empty(o->attrs));
    svg_raw(o->d, "%s%.2f,%.2f", o->count ? " " : "", X, Y);
    o->count++;
}

static void poly_end(poly_out *o)
{
    if (o->count > 0) svg_raw(o->d, "\"/>\n");
    o->count = 0;
}

void svg_plot_series(svg_plot *p, const double *x, const double *y, long n, const char *id,
                     const char *attrs)
{
    poly_out o;
    long i, first = -1, lo = -1, hi = -1, last = -1;
    double bucket = 0;

    o.d = p->doc;
    o.attrs = attrs;
    o.count = 0;
    svg_plot_clip_begin(p);
    if (id) svg_raw(p->doc, "<g id=\"%s\">\n", id);
    for (i = 0; i <= n; i++) {
        int valid = i < n && isfinite(x[i]) && isfinite(y[i]);
        double X = valid ? svg_plot_x(p, x[i]) : 0, Y = valid ? svg_plot_y(p, y[i]) : 0;
        double b = floor(X * 2);
        if (first >= 0 && (!valid || b != bucket)) {
            /* Flush the bucket's points in time order, each once. */
            long pick[4];
            int k, m;
            pick[0] = first;
            pick[1] = lo < hi ? lo : hi;
            pick[2] = lo < hi ? hi : lo;
            pick[3] = last;
            for (k = 0; k < 4; k++) {
                int dup = 0;
                for (m = 0; m < k; m++)
                    if (pick[m] == pick[k]) dup = 1;
                if (!dup) poly_point(&o, svg_plot_x(p, x[pick[k]]), svg_plot_y(p, y[pick[k]]));
            }
            first = -1;
        }
        if (!valid) {
            poly_end(&o);
            continue;
        }
        if (first < 0) {
            first = lo = hi = last = i;
            bucket = b;
        } else {
            if (Y > svg_plot_y(p, y[lo])) lo = i;
            if (Y < svg_plot_y(p, y[hi])) hi = i;
            last = i;
        }
    }
    poly_end(&o);
    if (id) svg_raw(p->doc, "</g>\n");
    svg_plot_clip_end(p);
}

void svg_plot_path(svg_plot *p, const double *x, const double *y, long n, const char *id,
                   const char *attrs)
{
    poly_out o;
    double lastX = 0, lastY = 0;
    long i;

    o.d = p->doc;
    o.attrs = attrs;
    o.count = 0;
    svg_plot_clip_begin(p);
    if (id) svg_raw(p->doc, "<g id=\"%s\">\n", id);
    for (i = 0; i < n; i++) {
        double X, Y;
        if (!(isfinite(x[i]) && isfinite(y[i]))) {
            poly_end(&o);
            continue;
        }
        X = svg_plot_x(p, x[i]);
        Y = svg_plot_y(p, y[i]);
        if (o.count == 0 || i == n - 1 || hypot(X - lastX, Y - lastY) >= 0.7) {
            poly_point(&o, X, Y);
            lastX = X;
            lastY = Y;
        }
    }
    poly_end(&o);
    if (id) svg_raw(p->doc, "</g>\n");
    svg_plot_clip_end(p);
}

void svg_plot_hline(svg_plot *p, double y, const char *id, const char *attrs)
{
    double Y = svg_plot_y(p, y);
    if (!(Y >= p->py - 0.01 && Y <= p->py + p->ph + 0.01)) return;
    if (id) svg_raw(p->doc, "<g id=\"%s\">\n", id);
    svg_line(p->doc, p->px, Y, p->px + p->pw, Y, attrs);
    if (id) svg_raw(p->doc, "</g>\n");
}

void svg_plot_legend(svg_plot *p, int corner, int n, const char *const *labels,
                     const char *const *sample_attrs)
{
    svg_doc *d = p->doc;
    double w = 0, h = 8 + 16.0 * n, x, y;
    int i;
    for (i = 0; i < n; i++) {
        double lw = 6.3 * (double)strlen(labels[i]);
        if (lw > w) w = lw;
    }
    w += 44;
    x = (corner == 1 || corner == 3) ? p->px + 8 : p->px + p->pw - w - 8;
    y = (corner == 2 || corner == 3) ? p->py + p->ph - h - 8 : p->py + 8;
    svg_group_begin(d, "class=\"legend\"");
    svg_rect(d, x, y, w, h,
             "fill=\"#ffffff\" fill-opacity=\"0.9\" stroke=\"#999999\" stroke-width=\"0.8\"");
    for (i = 0; i < n; i++) {
        double cy = y + 12 + 16.0 * i;
        if (strncmp(sample_attrs[i], "fill", 4) == 0)
            svg_rect(d, x + 8, cy - 5, 22, 10, sample_attrs[i]);
        else
            svg_line(d, x + 8, cy, x + 30, cy, sample_attrs[i]);
        svg_text(d, x + 36, cy + 4, "font-size=\"11\"", labels[i]);
    }
    svg_group_end(d);
}
