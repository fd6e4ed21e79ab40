/* SPDX-License-Identifier: GPL-3.0-or-later */
/* SPEC §6: separable Gaussian blur and the Expression Ratio Image baseline. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-eri.h"

/* Returns (transfer full) the normalised half kernel w[0..radius], w[k] for offsets ±k. */
static float *
gaussian_kernel (double sigma, int *radius)
{
  int r = (int) ceil (4.0 * sigma);
  double *w = g_new (double, r + 1);
  float *wf = g_new (float, r + 1);
  double sum = 0.0;

  for (int k = 0; k <= r; k++)
    {
      w[k] = exp (-(double) k * k / (2.0 * sigma * sigma));
      sum += k == 0 ? w[k] : 2.0 * w[k];
    }
  for (int k = 0; k <= r; k++)
    wf[k] = (float) (w[k] / sum);
  g_free (w);
  *radius = r;
  return wf;
}

static inline int
clamp_index (int i, int n)
{
  return i < 0 ? 0 : i >= n ? n - 1 : i;
}

/* The blur of @in at the pixels of the rectangle (@x0, @y0, @rw, @rh) only, into @out
 * (rw * rh, row stride rw). Every output value is computed exactly as a full-image blur
 * would compute it, so restricting the work to a rectangle changes no result. */
static void
blur_rect (const float *in, int width, int height, const float *w, int radius,
           int x0, int y0, int rw, int rh, float *out)
{
  int ty0 = MAX (0, y0 - radius), ty1 = MIN (height - 1, y0 + rh - 1 + radius);
  int th = ty1 - ty0 + 1;
  float *tmp = g_new (float, (gsize) th * rw);
  float *pad = g_new (float, (gsize) rw + 2 * radius);

  /* Horizontal pass over the rows the vertical pass will read. */
  for (int y = ty0; y <= ty1; y++)
    {
      const float *src = in + (gsize) y * width;
      float *dst = tmp + (gsize) (y - ty0) * rw;

      for (int i = 0; i < rw + 2 * radius; i++)
        pad[i] = src[clamp_index (x0 - radius + i, width)];
      for (int x = 0; x < rw; x++)
        dst[x] = w[0] * pad[x + radius];
      for (int k = 1; k <= radius; k++)
        {
          const float *left = pad + radius - k, *right = pad + radius + k;
          float wk = w[k];

          for (int x = 0; x < rw; x++)
            dst[x] += wk * (left[x] + right[x]);
        }
    }

  /* Vertical pass, a row at a time so that the inner loop runs along memory. */
  for (int y = y0; y < y0 + rh; y++)
    {
      float *dst = out + (gsize) (y - y0) * rw;
      const float *mid = tmp + (gsize) (y - ty0) * rw;

      for (int x = 0; x < rw; x++)
        dst[x] = w[0] * mid[x];
      for (int k = 1; k <= radius; k++)
        {
          const float *up = tmp + (gsize) (clamp_index (y - k, height) - ty0) * rw;
          const float *down = tmp + (gsize) (clamp_index (y + k, height) - ty0) * rw;
          float wk = w[k];

          for (int x = 0; x < rw; x++)
            dst[x] += wk * (up[x] + down[x]);
        }
    }

  g_free (pad);
  g_free (tmp);
}

void
crease_gaussian_blur (const float *in, float *out, int width, int height, double sigma)
{
  float *w;
  int radius;

  g_return_if_fail (in != NULL && out != NULL && in != out);
  g_return_if_fail (width > 0 && height > 0);
  g_return_if_fail (sigma >= 0.0);

  if (sigma == 0.0)
    {
      memcpy (out, in, (gsize) width * height * sizeof (float));
      return;
    }
  w = gaussian_kernel (sigma, &radius);
  blur_rect (in, width, height, w, radius, 0, 0, width, height, out);
  g_free (w);
}

/* Inclusive bounding box of BM; FALSE when BM is empty. */
static gboolean
bm_box (const CreaseLabels *labels, int *x0, int *y0, int *x1, int *y1)
{
  *x0 = labels->width;
  *y0 = labels->height;
  *x1 = *y1 = -1;
  for (int y = 0; y < labels->height; y++)
    {
      const guint8 *row = labels->data + (gsize) y * labels->width;

      for (int x = 0; x < labels->width; x++)
        if (row[x] != 0)
          {
            *x0 = MIN (*x0, x);
            *x1 = MAX (*x1, x);
            *y0 = MIN (*y0, y);
            *y1 = y;
          }
    }
  return *x1 >= 0;
}

void
crease_eri (const CreaseLabels *labels, const float *sn, const float *se, const float *tn,
            double sigma, double epsilon, float *y_out)
{
  int width, height, x0, y0, x1, y1, rw, rh, radius = 0;
  float *bsn, *bse, *w = NULL;

  g_return_if_fail (labels != NULL && sn != NULL && se != NULL && tn != NULL);
  g_return_if_fail (y_out != NULL && sigma >= 0.0);

  width = labels->width;
  height = labels->height;
  memcpy (y_out, tn, (gsize) width * height * sizeof (float));
  if (!bm_box (labels, &x0, &y0, &x1, &y1))
    return;

  /* Only BM needs the smoothed planes: blur just its bounding box. */
  rw = x1 - x0 + 1;
  rh = y1 - y0 + 1;
  bsn = g_new (float, (gsize) rw * rh);
  bse = g_new (float, (gsize) rw * rh);
  if (sigma > 0.0)
    {
      w = gaussian_kernel (sigma, &radius);
      blur_rect (sn, width, height, w, radius, x0, y0, rw, rh, bsn);
      blur_rect (se, width, height, w, radius, x0, y0, rw, rh, bse);
    }
  else
    for (int y = 0; y < rh; y++)
      {
        memcpy (bsn + (gsize) y * rw, sn + (gsize) (y0 + y) * width + x0, rw * sizeof (float));
        memcpy (bse + (gsize) y * rw, se + (gsize) (y0 + y) * width + x0, rw * sizeof (float));
      }

  for (int y = 0; y < rh; y++)
    for (int x = 0; x < rw; x++)
      {
        gsize i = (gsize) (y0 + y) * width + x0 + x, j = (gsize) y * rw + x;
        double den = bsn[j] + epsilon;

        /* SPEC is silent on a zero denominator (ε = 0 on black): we keep tn there. */
        if (labels->data[i] != 0 && den != 0.0)
          y_out[i] = (float) (tn[i] * ((bse[j] + epsilon) / den));
      }

  g_free (w);
  g_free (bsn);
  g_free (bse);
}
