/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5a: D_folds, the fold-shaped part of D_src: its band smoothed along the
 * stripes the structure tensor finds, kept where that smoothing keeps its energy. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-eri.h"
#include "crease-folds.h"
#include "crease-labels.h"
#include "crease-parallel.h"
#include "crease-plane.h"

/* Scales measured on the London photos (IOD about 250 px on their te grids) and chosen
 * with the probe of tests/method/test-folds.c; doc/algorithm.md §5a gives the sweep. */
void
crease_folds_params_init (CreaseFoldsParams *params)
{
  params->smooth_iod = 0.04;
  params->gradient_iod = 0.008;
  params->tensor_iod = 0.02;
  params->along_iod = 0.04;
  params->keep_lo = 0.15;
  params->keep_hi = 0.4;
}

static inline float
at_clamped (const float *p, int w, int h, int x, int y)
{
  x = CLAMP (x, 0, w - 1);
  y = CLAMP (y, 0, h - 1);
  return p[(gsize) y * w + x];
}

/* The structure tensor of @band (blurred by @sigma_g, then its outer products by @rho):
 * per pixel the unit direction (ax, ay) along the local stripes, across the mean
 * gradient. */
static void
orientation (const float *band, int w, int h, double sigma_g, double rho, float *ax, float *ay)
{
  gsize n = (gsize) w * h;
  g_autofree float *smooth = g_new (float, n);
  g_autofree float *jxx = g_new (float, n);
  g_autofree float *jxy = g_new (float, n);
  g_autofree float *jyy = g_new (float, n);

  crease_gaussian_blur (band, smooth, w, h, sigma_g);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gsize i = (gsize) y * w + x;
        float gx = 0.5f * (at_clamped (smooth, w, h, x + 1, y) - at_clamped (smooth, w, h, x - 1, y));
        float gy = 0.5f * (at_clamped (smooth, w, h, x, y + 1) - at_clamped (smooth, w, h, x, y - 1));

        jxx[i] = gx * gx;
        jxy[i] = gx * gy;
        jyy[i] = gy * gy;
      }
  crease_gaussian_blur (jxx, smooth, w, h, rho);
  memcpy (jxx, smooth, n * sizeof (float));
  crease_gaussian_blur (jxy, smooth, w, h, rho);
  memcpy (jxy, smooth, n * sizeof (float));
  crease_gaussian_blur (jyy, smooth, w, h, rho);
  for (gsize i = 0; i < n; i++)
    {
      /* the dominant gradient's direction; the stripes run across it */
      double theta = 0.5 * atan2 (2.0 * jxy[i], jxx[i] - smooth[i]);

      ax[i] = (float) -sin (theta);
      ay[i] = (float) cos (theta);
    }
}

/* crease_plane_bilinearf() at a point whose clamps change nothing (0 <= x <= w - 2, the
 * same for y): the same arithmetic, so the same value to the bit, without the clamps or
 * the call. */
static inline float
bilinear_inside (const float *p, int w, float x, float y)
{
  int x0 = (int) x, y0 = (int) y;
  float fx = x - x0, fy = y - y0;
  const float *r0 = p + (gsize) y0 * w + x0, *r1 = r0 + w;

  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

static inline gboolean
inside (float x, float y, int w, int h)
{
  return x >= 0 && y >= 0 && x <= w - 2 && y <= h - 2;
}

typedef struct {
  const float *band, *ax, *ay;
  int w, h, radius;
  const double *kernel;
  double sum;
  float *out;
} Along;

/* The rows of band @index out of @n. */
static void
along_rows (guint index, guint n, gpointer data)
{
  const Along *a = data;
  const float *band = a->band;
  const double *kernel = a->kernel;
  int w = a->w, h = a->h, radius = a->radius;
  int y0 = (int) ((gint64) h * index / n), y1 = (int) ((gint64) h * (index + 1) / n);

  for (int y = y0; y < y1; y++)
    for (int x = 0; x < w; x++)
      {
        gsize i = (gsize) y * w + x;
        float dx = a->ax[i], dy = a->ay[i];
        double s = 0.0;

        /* k · d is monotonic in k, so the line's ends bound all of its points. */
        if (inside (x - radius * dx, y - radius * dy, w, h)
            && inside (x + radius * dx, y + radius * dy, w, h))
          for (int k = -radius; k <= radius; k++)
            s += kernel[k + radius] * bilinear_inside (band, w, x + k * dx, y + k * dy);
        else
          for (int k = -radius; k <= radius; k++)
            s += kernel[k + radius] * crease_plane_bilinearf (band, w, h, x + k * dx, y + k * dy);
        a->out[i] = (float) (s / a->sum);
      }
}

/* S: @band smoothed along (ax, ay) by @sigma_a; each pixel on its own, so the rows are
 * shared among the pool's threads with no change to any value. */
static void
along (const float *band, const float *ax, const float *ay, int w, int h, double sigma_a,
       float *out)
{
  int radius = (int) ceil (3.0 * sigma_a);
  g_autofree double *kernel = g_new (double, 2 * radius + 1);
  Along a = { band, ax, ay, w, h, radius, kernel, 0.0, out };

  for (int k = -radius; k <= radius; k++)
    a.sum += kernel[k + radius] = sigma_a > 0.0 ? exp (-0.5 * k * k / (sigma_a * sigma_a))
                                                : (k == 0);
  /* More bands than threads, so that a thread slowed by other work takes fewer. */
  crease_parallel_for (4 * crease_parallel_chunks ((gsize) w * h), along_rows, &a);
}

/* The gate: the share of the band's local energy that the smoothing along the stripes
 * keeps (near 1 on a fold, the length of a texture's grain over the smoothing's on
 * texture), both energies averaged by @rho, through a smoothstep from lo to hi. */
static void
keep_gate (const float *band, const float *s, int w, int h, double rho,
           const CreaseFoldsParams *params, float *gate)
{
  gsize n = (gsize) w * h;
  g_autofree float *eb = g_new (float, n);
  g_autofree float *es = g_new (float, n);
  g_autofree float *tmp = g_new (float, n);
  double span = MAX (params->keep_hi - params->keep_lo, 1e-6);

  for (gsize i = 0; i < n; i++)
    {
      tmp[i] = band[i] * band[i];
      gate[i] = s[i] * s[i];
    }
  crease_gaussian_blur (tmp, eb, w, h, rho);
  crease_gaussian_blur (gate, es, w, h, rho);
  for (gsize i = 0; i < n; i++)
    {
      /* A floor of 0.25 grey level²: flat skin keeps nothing. */
      double t = CLAMP ((es[i] / (eb[i] + 0.25) - params->keep_lo) / span, 0.0, 1.0);

      gate[i] = (float) (t * t * (3.0 - 2.0 * t));
    }
}

/* How far the filter reads around a pixel it writes. */
static int
reach (double iod, const CreaseFoldsParams *params)
{
  double sigma_l = params->smooth_iod * iod, sigma_g = params->gradient_iod * iod;
  double rho = params->tensor_iod * iod, sigma_a = params->along_iod * iod;

  return (int) ceil (4.0 * MAX (sigma_l, rho + sigma_g) + 3.0 * sigma_a) + 2;
}

/* The box's edges lie on a grid of cells of a quarter IOD, so that a stroke that grows a
 * region moves the box only when the painted bounds cross into a new cell; a cold run
 * rounds the same way, so a D_folds kept for an unmoved box stays exact. */
static int
cell (double iod)
{
  return MAX (1, (int) ceil (0.25 * iod));
}

gboolean
crease_folds_box (const CreaseLabels *labels, double iod, const CreaseFoldsParams *params,
                  CreaseRect *box)
{
  int margin = reach (iod, params), c = cell (iod), x0, y0, x1, y1;
  CreaseRect painted;

  g_return_val_if_fail (labels != NULL && box != NULL, FALSE);
  if (!crease_labels_bounds (labels, &painted))
    return FALSE;
  x0 = MAX (0, (painted.x - margin) / c * c);
  y0 = MAX (0, (painted.y - margin) / c * c);
  x1 = MIN (labels->width, (painted.x + painted.width + margin + c - 1) / c * c);
  y1 = MIN (labels->height, (painted.y + painted.height + margin + c - 1) / c * c);
  *box = (CreaseRect) { x0, y0, x1 - x0, y1 - y0 };
  return TRUE;
}

void
crease_folds_filter (const float *d, int width, int height, const CreaseLabels *labels,
                     double iod, const CreaseFoldsParams *params, float *out)
{
  CreaseRect box;

  g_return_if_fail (labels != NULL);
  g_return_if_fail (labels->width == width && labels->height == height);
  crease_folds_filter_box (d, width, height,
                           crease_folds_box (labels, iod, params, &box) ? &box : NULL, iod,
                           params, out);
}

void
crease_folds_filter_box (const float *d, int width, int height, const CreaseRect *area,
                         double iod, const CreaseFoldsParams *params, float *out)
{
  double sigma_l = params->smooth_iod * iod, sigma_g = params->gradient_iod * iod;
  double rho = params->tensor_iod * iod, sigma_a = params->along_iod * iod;
  int x0, y0, bw, bh;
  gsize n;

  g_return_if_fail (d != NULL && out != NULL);

  memcpy (out, d, (gsize) width * height * sizeof (float));
  if (area == NULL)
    return;
  g_return_if_fail (area->x >= 0 && area->y >= 0 && area->x + area->width <= width
                    && area->y + area->height <= height);
  x0 = area->x;
  y0 = area->y;
  bw = area->width;
  bh = area->height;
  n = (gsize) bw * bh;
  {
    g_autofree float *box = g_new (float, n);
    g_autofree float *smooth = g_new (float, n);
    g_autofree float *band = g_new (float, n);
    g_autofree float *gate = g_new (float, n);
    g_autofree float *ax = g_new (float, n);
    g_autofree float *ay = g_new (float, n);

    for (int y = 0; y < bh; y++)
      memcpy (box + (gsize) y * bw, d + (gsize) (y0 + y) * width + x0, bw * sizeof (float));
    crease_gaussian_blur (box, smooth, bw, bh, sigma_l);
    for (gsize i = 0; i < n; i++)
      band[i] = box[i] - smooth[i];
    orientation (band, bw, bh, sigma_g, rho, ax, ay);
    along (band, ax, ay, bw, bh, sigma_a, box);
    keep_gate (band, box, bw, bh, rho, params, gate);
    for (gsize i = 0; i < n; i++)
      box[i] = smooth[i] + gate[i] * box[i];
    for (int y = 0; y < bh; y++)
      memcpy (out + (gsize) (y0 + y) * width + x0, box + (gsize) y * bw, bw * sizeof (float));
  }
}
