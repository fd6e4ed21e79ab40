/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5 region analysis: map checks, exact distance transform, percentiles, λ_r and
 * λ_r(d). */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-regions.h"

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

/* Whether the distance of label @r is to be made: every label without @set. */
static inline gboolean
wanted (const CreaseRegionSet *set, guint8 r)
{
  return set == NULL || set->in[r];
}

/* Squared distance from each BM pixel (of the labels in @set) in @box to the nearest pixel
 * of another label in its own column (the outside counting as another label): the lengths
 * of the vertical runs of equal labels, swept down and then up. A run of a label whose
 * pixels all lie in @box ends inside it. */
static void
column_pass (const CreaseLabels *labels, const CreaseRegionSet *set, const CreaseBox *box,
             float *dist)
{
  int w = labels->width, h = labels->height, end = box->x1 + 1;
  float *down = g_new (float, w);

  for (int y = box->y0; y <= box->y1; y++)
    {
      const guint8 *row = labels->data + (gsize) y * w;
      float *d = dist + (gsize) y * w;

      for (int x = crease_next_nonzero (row, box->x0, end); x < end;
           x = crease_next_nonzero (row, x + 1, end))
        if (wanted (set, row[x]))
          d[x] = y > 0 && row[x - w] == row[x] ? d[x - w] + 1.0f : 1.0f;
    }
  for (int y = box->y1; y >= box->y0; y--)
    {
      const guint8 *row = labels->data + (gsize) y * w;
      float *d = dist + (gsize) y * w;

      /* down[x] is read only where the pixel below has the same label, and so was just
       * written for the row below. */
      for (int x = crease_next_nonzero (row, box->x0, end); x < end;
           x = crease_next_nonzero (row, x + 1, end))
        {
          float dn;

          if (!wanted (set, row[x]))
            continue;
          dn = y < h - 1 && row[x + w] == row[x] ? down[x] + 1.0f : 1.0f;
          down[x] = dn;
          d[x] = MIN (d[x], dn);
          d[x] *= d[x];
        }
    }
  g_free (down);
}

/* doc/algorithm.md §5's d in O(width · height) whatever the number and shape of the regions. After
 * the column pass, d² at (x, y) is the minimum over columns x' of (x − x')² + g(x', y)²,
 * g the vertical distance above. A column beyond the end of the pixel's horizontal run
 * never wins (the pixel just past the run end is "not in", at g = 0, and nearer), so
 * the row pass is Felzenszwalb & Huttenlocher's 1-D transform of each run, padded with
 * one 0 at each end. This replaces the per-region bounding boxes suggested for the
 * task, whose cost grows with the number of regions spread over the image. A pixel's
 * distance reads only the pixels of its own label, so @set's labels are made alone. */
static void
transform (const CreaseLabels *labels, const CreaseRegionSet *set, const CreaseBox *box,
           float *dist)
{
  int w = labels->width, end = box->x1 + 1;
  float *f, *d1;
  int *v;
  double *z;

  column_pass (labels, set, box, dist);
  f = g_new (float, w + 2);
  d1 = g_new (float, w + 2);
  v = g_new (int, w + 2);
  z = g_new (double, w + 3);
  for (int y = box->y0; y <= box->y1; y++)
    {
      const guint8 *row = labels->data + (gsize) y * w;
      float *d = dist + (gsize) y * w;
      int x = crease_next_nonzero (row, box->x0, end);

      while (x < end)
        {
          int run_end = crease_run_end (row, x, w), m = run_end - x;

          if (wanted (set, row[x]))
            {
              f[0] = f[m + 1] = 0.0f;
              memcpy (f + 1, d + x, m * sizeof (float));
              edt_1d (f, m + 2, d1, v, z);
              for (int i = 0; i < m; i++)
                d[x + i] = sqrtf (d1[i + 1]);
            }
          x = crease_next_nonzero (row, run_end, end);
        }
    }
  g_free (f);
  g_free (d1);
  g_free (v);
  g_free (z);
}

static CreaseBox
whole (const CreaseLabels *labels)
{
  return (CreaseBox) { 0, 0, labels->width - 1, labels->height - 1 };
}

void
crease_distance_transform (const CreaseLabels *labels, float *dist)
{
  CreaseBox box;

  g_return_if_fail (labels != NULL && dist != NULL);

  box = whole (labels);
  memset (dist, 0, (gsize) labels->width * labels->height * sizeof (float));
  transform (labels, NULL, &box, dist);
}

/* 0 at the unpainted pixels of @box. */
static void
clear_unpainted (const CreaseLabels *labels, const CreaseBox *box, float *out)
{
  for (int y = box->y0; y <= box->y1; y++)
    {
      gsize base = (gsize) y * labels->width;

      for (int x = box->x0; x <= box->x1; x++)
        if (labels->data[base + x] == 0)
          out[base + x] = 0.0f;
    }
}

void
crease_distance_transform_some (const CreaseLabels *labels, const CreaseRegionSet *set,
                                float *dist)
{
  g_return_if_fail (labels != NULL && set != NULL && dist != NULL);

  if (crease_box_empty (&set->box))
    return;
  clear_unpainted (labels, &set->box, dist);
  transform (labels, set, &set->box, dist);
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

  g_return_val_if_fail (values != NULL && n > 0 && !isnan (p), NAN);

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

/* A key whose unsigned order is the order of the floats (-0 before +0). */
static inline guint32
order_key (float v)
{
  guint32 u;

  memcpy (&u, &v, sizeof u);
  return (u & 0x80000000u) ? ~u : u | 0x80000000u;
}

#define KEY_BUCKETS 65536

/* The @ranks[k]-th smallest of @values (each < @n) into @out[k]: the values are counted
 * by the top 16 bits of their key, and only the buckets holding a rank are gathered
 * (in one more pass) and selected in. */
static void
order_statistics (const float *values, gsize n, const gsize *ranks, int n_ranks, float *out)
{
  g_autofree guint32 *counts = g_new0 (guint32, KEY_BUCKETS);
  guint32 bucket[4];
  gsize below[4], fill[4] = { 0 };
  float *in[4] = { NULL };
  int slot[4], n_buckets = 0;

  g_assert (n_ranks <= 4);
  for (gsize i = 0; i < n; i++)
    counts[order_key (values[i]) >> 16]++;
  for (int k = 0; k < n_ranks; k++)
    {
      gsize seen = 0;
      guint32 b = 0;

      while (seen + counts[b] <= ranks[k])
        seen += counts[b++];
      below[k] = seen;
      for (slot[k] = 0; slot[k] < n_buckets && bucket[slot[k]] != b; slot[k]++)
        ;
      if (slot[k] == n_buckets)
        {
          bucket[n_buckets] = b;
          in[n_buckets++] = g_new (float, counts[b]);
        }
    }
  for (gsize i = 0; i < n; i++)
    {
      guint32 b = order_key (values[i]) >> 16;

      for (int j = 0; j < n_buckets; j++)
        if (bucket[j] == b)
          in[j][fill[j]++] = values[i];
    }
  for (int k = 0; k < n_ranks; k++)
    {
      select_kth (in[slot[k]], fill[slot[k]], ranks[k] - below[k]);
      out[k] = in[slot[k]][ranks[k] - below[k]];
    }
  for (int j = 0; j < n_buckets; j++)
    g_free (in[j]);
}

/* numpy's linear rank of @p among @n: the rank below and the share of the next. */
static gsize
rank_of (gsize n, double p, double *t)
{
  double rank;
  gsize lo;

  p = CLAMP (p, 0.0, 100.0);
  rank = p / 100.0 * (double) (n - 1);
  lo = (gsize) floor (rank);
  if (lo > n - 1)
    lo = n - 1;
  *t = rank - (double) lo;
  return lo;
}

static double
lerp (double a, double b, double t)
{
  /* numpy's _lerp, which is exact at both ends. */
  return t >= 0.5 ? b - (b - a) * (1.0 - t) : a + (b - a) * t;
}

void
crease_percentile_pair (const float *values, gsize n, double p_lo, double p_hi, double *lo,
                        double *hi)
{
  double t[2];
  gsize ranks[4];
  float got[4];

  g_return_if_fail (values != NULL && n > 0 && !isnan (p_lo) && !isnan (p_hi));
  ranks[0] = rank_of (n, p_lo, &t[0]);
  ranks[1] = MIN (ranks[0] + 1, n - 1);
  ranks[2] = rank_of (n, p_hi, &t[1]);
  ranks[3] = MIN (ranks[2] + 1, n - 1);
  order_statistics (values, n, ranks, 4, got);
  *lo = t[0] == 0.0 || ranks[0] + 1 >= n ? got[0] : lerp (got[0], got[1], t[0]);
  *hi = t[1] == 0.0 || ranks[2] + 1 >= n ? got[2] : lerp (got[2], got[3], t[1]);
}

double
crease_percentile_of (const double *values, gsize n, double p)
{
  g_autofree float *copy = NULL;

  if (n == 0)
    return NAN;
  g_return_val_if_fail (values != NULL, NAN);
  copy = g_new (float, n);
  for (gsize i = 0; i < n; i++)
    copy[i] = (float) values[i];
  return crease_percentile (copy, n, p);
}

/* Copies the values of @sn and @tn grouped by label (the labels of @set, within @box):
 * region r occupies [start[r], start[r] + counts[r]) of @sn_out and @tn_out. */
static void
group_by_label (const CreaseLabels *labels, const float *sn, const float *tn,
                const CreaseRegionSet *set, const CreaseBox *box,
                const gsize start[CREASE_MAX_REGIONS], float *sn_out, float *tn_out)
{
  gsize fill[CREASE_MAX_REGIONS];
  int end = box->x1 + 1;

  memcpy (fill, start, sizeof fill);
  for (int y = box->y0; y <= box->y1; y++)
    {
      gsize base = (gsize) y * labels->width;
      const guint8 *row = labels->data + base;

      for (int x = crease_next_nonzero (row, box->x0, end); x < end;
           x = crease_next_nonzero (row, x + 1, end))
        if (wanted (set, row[x]))
          {
            gsize k = fill[row[x]]++;

            sn_out[k] = sn[base + x];
            tn_out[k] = tn[base + x];
          }
    }
}

static void
count_labels (const CreaseLabels *labels, const CreaseBox *box, gsize counts[CREASE_MAX_REGIONS])
{
  int end = box->x1 + 1;

  memset (counts, 0, CREASE_MAX_REGIONS * sizeof (gsize));
  for (int y = box->y0; y <= box->y1; y++)
    {
      const guint8 *row = labels->data + (gsize) y * labels->width;

      for (int x = crease_next_nonzero (row, box->x0, end); x < end;
           x = crease_next_nonzero (row, x + 1, end))
        counts[row[x]]++;
    }
}

static double
contrast (float *values, gsize n)
{
  double p5 = crease_percentile (values, n, 5.0);
  double p95 = crease_percentile (values, n, 95.0);

  return p95 - p5;
}

/* λ_r of the regions of @set (all without it) found in @box. */
static void
lambdas_within (const CreaseLabels *labels, const float *sn, const float *tn,
                const CreaseRegionSet *set, const CreaseBox *box,
                double lambda[CREASE_MAX_REGIONS], char *warnings[CREASE_MAX_REGIONS])
{
  gsize counts[CREASE_MAX_REGIONS], start[CREASE_MAX_REGIONS];
  gsize total = 0;
  float *sn_values, *tn_values;

  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (wanted (set, (guint8) r))
      {
        lambda[r] = 1.0;
        g_clear_pointer (&warnings[r], g_free);
      }
  count_labels (labels, box, counts);
  start[0] = 0;
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      if (!wanted (set, (guint8) r))
        counts[r] = 0;
      start[r] = total;
      total += counts[r];
    }
  if (total == 0)
    return;

  sn_values = g_new (float, total);
  tn_values = g_new (float, total);
  group_by_label (labels, sn, tn, set, box, start, sn_values, tn_values);

  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      double ce_s, ce_t;

      if (counts[r] == 0)
        continue;
      ce_s = contrast (sn_values + start[r], counts[r]);
      ce_t = contrast (tn_values + start[r], counts[r]);
      if (ce_s < 1.0)
        warnings[r] = g_strdup_printf (_("region %d has no contrast in the source neutral "
                                         "(P95−P5 = %.3g < 1 grey level): λ = 1"), r, ce_s);
      else
        lambda[r] = ce_t / ce_s;
    }

  g_free (sn_values);
  g_free (tn_values);
}

void
crease_region_lambdas (const CreaseLabels *labels, const float *sn, const float *tn,
                       double lambda[CREASE_MAX_REGIONS], GPtrArray *warnings)
{
  char *each[CREASE_MAX_REGIONS] = { NULL };
  CreaseBox box;

  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    lambda[r] = 1.0;
  g_return_if_fail (labels != NULL && sn != NULL && tn != NULL);

  box = whole (labels);
  lambdas_within (labels, sn, tn, NULL, &box, lambda, each);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (each[r] != NULL)
      {
        if (warnings != NULL)
          g_ptr_array_add (warnings, g_steal_pointer (&each[r]));
        g_free (each[r]);
      }
}

void
crease_region_lambdas_some (const CreaseLabels *labels, const float *sn, const float *tn,
                            const CreaseRegionSet *set, double lambda[CREASE_MAX_REGIONS],
                            char *warnings[CREASE_MAX_REGIONS])
{
  CreaseBox box;

  g_return_if_fail (labels != NULL && sn != NULL && tn != NULL && warnings != NULL);

  box = set != NULL ? set->box : whole (labels);
  if (set == NULL)
    for (int r = 0; r < CREASE_MAX_REGIONS; r++)
      lambda[r] = 1.0;
  lambdas_within (labels, sn, tn, set, &box, lambda, warnings);
}

/* doc/algorithm.md §5 λ(i,j) of the pixels of @set's labels in @box. */
static void
lambda_map_within (const CreaseLabels *labels, const float *dist,
                   const double lambda[CREASE_MAX_REGIONS], double d0,
                   const CreaseRegionSet *set, const CreaseBox *box, float *out)
{
  int end = box->x1 + 1;

  for (int y = box->y0; y <= box->y1; y++)
    {
      gsize base = (gsize) y * labels->width;
      const guint8 *row = labels->data + base;

      for (int x = crease_next_nonzero (row, box->x0, end); x < end;
           x = crease_next_nonzero (row, x + 1, end))
        {
          double l = lambda[row[x]], d = dist[base + x];

          if (!wanted (set, row[x]))
            continue;
          /* §5 says d0 = 0 turns attenuation off; we treat any d0 <= 0 (or NaN) so. */
          if (!(d0 > 0.0) || d > d0)
            out[base + x] = (float) l;
          else
            out[base + x] = (float) (l * sin (G_PI / 2.0 * d / d0));
        }
    }
}

void
crease_lambda_map (const CreaseLabels *labels, const float *dist,
                   const double lambda[CREASE_MAX_REGIONS], double d0, float *out)
{
  CreaseBox box;

  g_return_if_fail (labels != NULL && dist != NULL && lambda != NULL && out != NULL);

  box = whole (labels);
  memset (out, 0, (gsize) labels->width * labels->height * sizeof (float));
  lambda_map_within (labels, dist, lambda, d0, NULL, &box, out);
}

void
crease_lambda_map_some (const CreaseLabels *labels, const float *dist,
                        const double lambda[CREASE_MAX_REGIONS], double d0,
                        const CreaseRegionSet *set, float *out)
{
  g_return_if_fail (labels != NULL && dist != NULL && lambda != NULL && set != NULL
                    && out != NULL);

  if (crease_box_empty (&set->box))
    return;
  clear_unpainted (labels, &set->box, out);
  lambda_map_within (labels, dist, lambda, d0, set, &set->box, out);
}
