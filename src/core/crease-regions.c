/* SPDX-License-Identifier: GPL-3.0-or-later */
/* SPEC §5 region analysis: map checks, exact distance transform, percentiles, λ_r and λ_r(d). */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-regions-private.h"

void
crease_labels_histogram (const CreaseLabels *labels, gsize counts[CREASE_MAX_REGIONS])
{
  gsize bm = 0;

  memset (counts, 0, CREASE_MAX_REGIONS * sizeof counts[0]);
  g_return_if_fail (labels != NULL);

  for (int y = 0; y < labels->height; y++)
    {
      const guint8 *row = labels->data + (gsize) y * labels->width;

      for (int x = crease_next_nonzero (row, 0, labels->width); x < labels->width;
           x = crease_next_nonzero (row, x + 1, labels->width))
        {
          counts[row[x]]++;
          bm++;
        }
    }
  counts[0] = (gsize) labels->width * labels->height - bm;
}

gboolean
crease_labels_check (const CreaseLabels *labels, int width, int height,
                     const char *what, GError **error)
{
  g_return_val_if_fail (labels != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  if (what == NULL)
    what = "the region map";

  if (labels->width != width || labels->height != height)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH,
                   "%s is %d×%d but the source expression is %d×%d: repaint or resize it",
                   what, labels->width, labels->height, width, height);
      return FALSE;
    }

  for (int y = 0; y < height; y++)
    if (crease_next_nonzero (labels->data + (gsize) y * width, 0, width) < width)
      return TRUE;

  g_set_error (error, CREASE_ERROR, CREASE_ERROR_REGIONS,
               "in %s no region is painted: paint at least one wrinkle region", what);
  return FALSE;
}

void
crease_labels_boxes (const CreaseLabels *labels, CreaseBox boxes[CREASE_MAX_REGIONS],
                     CreaseBox *all)
{
  CreaseBox bm = { labels->width, labels->height, -1, -1 };

  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    boxes[r] = bm;

  for (int y = 0; y < labels->height; y++)
    {
      const guint8 *row = labels->data + (gsize) y * labels->width;

      for (int x = crease_next_nonzero (row, 0, labels->width); x < labels->width;
           x = crease_next_nonzero (row, x + 1, labels->width))
        {
          CreaseBox *b = &boxes[row[x]];

          b->x0 = MIN (b->x0, x);
          b->x1 = MAX (b->x1, x);
          b->y0 = MIN (b->y0, y);
          b->y1 = y;
          bm.x0 = MIN (bm.x0, x);
          bm.x1 = MAX (bm.x1, x);
          bm.y0 = MIN (bm.y0, y);
          bm.y1 = y;
        }
    }
  if (all != NULL)
    *all = bm;
}

/* Felzenszwalb & Huttenlocher's 1-D squared-distance transform of the sampled function
 * @f (n finite values) into @d: the lower envelope of the parabolas (q - p)² + f[p].
 * Scratch: @v (n ints), @z (n + 1 doubles). */
static void
edt_1d (const float *f, int n, float *d, int *v, double *z)
{
  int k = 0;

  v[0] = 0;
  z[0] = -INFINITY;
  z[1] = INFINITY;
  for (int q = 1; q < n; q++)
    {
      double fq = f[q] + (double) q * q;
      double s;

      for (;;)
        {
          int p = v[k];

          s = (fq - (f[p] + (double) p * p)) / (2.0 * (q - p));
          if (s > z[k])
            break;
          k--;   /* stops at k = 0, as z[0] = -inf */
        }
      k++;
      v[k] = q;
      z[k] = s;
      z[k + 1] = INFINITY;
    }

  k = 0;
  for (int q = 0; q < n; q++)
    {
      double dq;

      while (z[k + 1] < q)
        k++;
      dq = q - v[k];
      d[q] = (float) (dq * dq + f[v[k]]);
    }
}

/* Scratch space for one region's padded box. */
typedef struct {
  float *grid;   /* column pass result, pw * ph */
  float *row;    /* row pass result, pw */
  int *v;
  double *z;
} EdtScratch;

/* Exact EDT of one label @r on its box @b padded by one pixel: the padding (and so every
 * pixel beyond the image border) counts as "not r", and a nearest "not r" pixel of any
 * pixel of the box always lies inside the padded box, so the result is exact. */
static void
region_edt (const CreaseLabels *labels, guint8 r, const CreaseBox *b, EdtScratch *s, float *dist)
{
  int bw = b->x1 - b->x0 + 1, bh = b->y1 - b->y0 + 1;
  int pw = bw + 2, ph = bh + 2;
  float *g = s->grid;

  /* Column pass as two row sweeps (cache friendly): squared vertical distance to the
   * nearest "not r" pixel above, then below. Rows 0 and ph - 1 are padding. */
  for (int x = 0; x < pw; x++)
    g[x] = 0.0f;
  for (int y = 1; y < ph - 1; y++)
    {
      const guint8 *lrow = labels->data + (gsize) (b->y0 + y - 1) * labels->width + b->x0 - 1;
      float *grow = g + (gsize) y * pw;
      const float *gprev = grow - pw;

      grow[0] = grow[pw - 1] = 0.0f;
      for (int x = 1; x < pw - 1; x++)
        grow[x] = lrow[x] == r ? gprev[x] + 1.0f : 0.0f;
    }
  for (int x = 0; x < pw; x++)
    g[(gsize) (ph - 1) * pw + x] = 0.0f;
  for (int y = ph - 2; y >= 1; y--)
    {
      float *grow = g + (gsize) y * pw;
      const float *gnext = grow + pw;

      for (int x = 1; x < pw - 1; x++)
        if (gnext[x] + 1.0f < grow[x])
          grow[x] = gnext[x] + 1.0f;
    }
  for (gsize i = 0; i < (gsize) pw * ph; i++)
    g[i] *= g[i];

  for (int y = 1; y < ph - 1; y++)
    {
      const float *grow = g + (gsize) y * pw;
      gsize base = (gsize) (b->y0 + y - 1) * labels->width + b->x0 - 1;
      gboolean any = FALSE;

      for (int x = 1; x < pw - 1 && !any; x++)
        any = grow[x] > 0.0f;
      if (!any)
        continue;

      edt_1d (grow, pw, s->row, s->v, s->z);
      for (int x = 1; x < pw - 1; x++)
        if (labels->data[base + x] == r)
          dist[base + x] = sqrtf (s->row[x]);
    }
}

void
crease_distance_transform (const CreaseLabels *labels, float *dist)
{
  CreaseBox boxes[CREASE_MAX_REGIONS];
  gsize max_area = 0;
  int max_w = 0;
  EdtScratch s;

  g_return_if_fail (labels != NULL && dist != NULL);

  memset (dist, 0, (gsize) labels->width * labels->height * sizeof (float));
  crease_labels_boxes (labels, boxes, NULL);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (!crease_box_empty (&boxes[r]))
      {
        int pw = boxes[r].x1 - boxes[r].x0 + 3, ph = boxes[r].y1 - boxes[r].y0 + 3;

        max_area = MAX (max_area, (gsize) pw * ph);
        max_w = MAX (max_w, pw);
      }
  if (max_area == 0)
    return;

  s.grid = g_new (float, max_area);
  s.row = g_new (float, max_w);
  s.v = g_new (int, max_w);
  s.z = g_new (double, max_w + 1);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (!crease_box_empty (&boxes[r]))
      region_edt (labels, (guint8) r, &boxes[r], &s, dist);
  g_free (s.grid);
  g_free (s.row);
  g_free (s.v);
  g_free (s.z);
}

/* Rearranges @v so that v[k] is the k-th smallest, with nothing larger before it and
 * nothing smaller after it (Hoare partition, median-of-three pivot). */
static void
select_kth (float *v, gsize n, gsize k)
{
  gssize lo = 0, hi = (gssize) n - 1, kk = (gssize) k;

  while (hi > lo)
    {
      gssize mid = lo + (hi - lo) / 2, i = lo, j = hi;
      float pivot, t;

      if (v[mid] < v[lo])
        t = v[mid], v[mid] = v[lo], v[lo] = t;
      if (v[hi] < v[lo])
        t = v[hi], v[hi] = v[lo], v[lo] = t;
      if (v[hi] < v[mid])
        t = v[hi], v[hi] = v[mid], v[mid] = t;
      pivot = v[mid];

      while (i <= j)
        {
          while (v[i] < pivot)
            i++;
          while (v[j] > pivot)
            j--;
          if (i <= j)
            {
              t = v[i], v[i] = v[j], v[j] = t;
              i++;
              j--;
            }
        }
      /* Now v[lo..j] <= pivot <= v[i..hi], and v[j+1..i-1] equal the pivot. */
      if (kk <= j)
        hi = j;
      else if (kk >= i)
        lo = i;
      else
        return;
    }
}

double
crease_percentile (float *values, gsize n, double p)
{
  double rank, t, a, b;
  gsize lo;

  g_return_val_if_fail (values != NULL && n > 0, NAN);

  p = CLAMP (p, 0.0, 100.0);
  rank = p / 100.0 * (double) (n - 1);
  lo = (gsize) floor (rank);
  if (lo > n - 1)
    lo = n - 1;
  t = rank - (double) lo;

  select_kth (values, n, lo);
  a = values[lo];
  if (t == 0.0 || lo + 1 >= n)
    return a;

  /* After selection everything past lo is >= a: the next rank is their minimum. */
  b = values[lo + 1];
  for (gsize i = lo + 2; i < n; i++)
    if (values[i] < b)
      b = values[i];

  /* numpy's _lerp, which is exact at both ends. */
  return t >= 0.5 ? b - (b - a) * (1.0 - t) : a + (b - a) * t;
}

/* Copies the values of @sn and @tn grouped by label: region r occupies
 * [start[r], start[r] + counts[r]) of @sn_out and @tn_out. */
static void
group_by_label (const CreaseLabels *labels, const float *sn, const float *tn,
                const gsize start[CREASE_MAX_REGIONS], float *sn_out, float *tn_out)
{
  gsize fill[CREASE_MAX_REGIONS];

  memcpy (fill, start, sizeof fill);
  for (int y = 0; y < labels->height; y++)
    {
      gsize base = (gsize) y * labels->width;
      const guint8 *row = labels->data + base;

      for (int x = crease_next_nonzero (row, 0, labels->width); x < labels->width;
           x = crease_next_nonzero (row, x + 1, labels->width))
        {
          gsize k = fill[row[x]]++;

          sn_out[k] = sn[base + x];
          tn_out[k] = tn[base + x];
        }
    }
}

static double
contrast (float *values, gsize n)
{
  double p5 = crease_percentile (values, n, 5.0);
  double p95 = crease_percentile (values, n, 95.0);

  return p95 - p5;
}

void
crease_region_lambdas (const CreaseLabels *labels, const float *sn, const float *tn,
                       double lambda[CREASE_MAX_REGIONS], GPtrArray *warnings)
{
  gsize counts[CREASE_MAX_REGIONS], start[CREASE_MAX_REGIONS];
  gsize total = 0;
  float *sn_values, *tn_values;

  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    lambda[r] = 1.0;
  g_return_if_fail (labels != NULL && sn != NULL && tn != NULL);

  crease_labels_histogram (labels, counts);
  start[0] = 0;
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      start[r] = total;
      total += counts[r];
    }
  if (total == 0)
    return;

  sn_values = g_new (float, total);
  tn_values = g_new (float, total);
  group_by_label (labels, sn, tn, start, sn_values, tn_values);

  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      double ce_s, ce_t;

      if (counts[r] == 0)
        continue;
      ce_s = contrast (sn_values + start[r], counts[r]);
      ce_t = contrast (tn_values + start[r], counts[r]);
      if (ce_s < 1.0)
        crease_warn (warnings,
                     "region %d has no contrast in the source neutral "
                     "(P95−P5 = %.3g < 1 grey level): λ = 1", r, ce_s);
      else
        lambda[r] = ce_t / ce_s;
    }

  g_free (sn_values);
  g_free (tn_values);
}

void
crease_lambda_map (const CreaseLabels *labels, const float *dist,
                   const double lambda[CREASE_MAX_REGIONS], double d0, float *out)
{
  g_return_if_fail (labels != NULL && dist != NULL && lambda != NULL && out != NULL);

  memset (out, 0, (gsize) labels->width * labels->height * sizeof (float));
  for (int y = 0; y < labels->height; y++)
    {
      gsize base = (gsize) y * labels->width;
      const guint8 *row = labels->data + base;

      for (int x = crease_next_nonzero (row, 0, labels->width); x < labels->width;
           x = crease_next_nonzero (row, x + 1, labels->width))
        {
          double l = lambda[row[x]], d = dist[base + x];

          /* SPEC says d0 = 0 turns attenuation off; we treat any d0 <= 0 so. */
          if (d0 <= 0.0 || d > d0)
            out[base + x] = (float) l;
          else
            out[base + x] = (float) (l * sin (G_PI / 2.0 * d / d0));
        }
    }
}
