/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5a: D_folds, the fold-shaped part of D_src: its band smoothed along the
 * stripes the structure tensor finds, kept where that smoothing keeps its energy. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-eri.h"
#include "crease-folds.h"
#include "crease-labels.h"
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

/* S: @band smoothed along (ax, ay) by @sigma_a. */
static void
along (const float *band, const float *ax, const float *ay, int w, int h, double sigma_a,
       float *out)
{
  int radius = (int) ceil (3.0 * sigma_a);
  g_autofree double *kernel = g_new (double, 2 * radius + 1);
  double sum = 0.0;

  for (int k = -radius; k <= radius; k++)
    sum += kernel[k + radius] = sigma_a > 0.0 ? exp (-0.5 * k * k / (sigma_a * sigma_a))
                                              : (k == 0);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gsize i = (gsize) y * w + x;
        double s = 0.0;

        for (int k = -radius; k <= radius; k++)
          s += kernel[k + radius]
               * crease_plane_bilinearf (band, w, h, x + k * ax[i], y + k * ay[i]);
        out[i] = (float) (s / sum);
      }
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
