/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5: the target's own lighting range around each region, the share of a
 * result outside it, and the scale that brings an automatic lambda_r back inside. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-range.h"
#include "crease-labels.h"

void
crease_region_range_box (const CreaseBox *box, int width, int height, CreaseBox *out)
{
  int w = box->x1 - box->x0 + 1, h = box->y1 - box->y0 + 1;
  int m = MAX (w, h);

  out->x0 = MAX (box->x0 - m, 0);
  out->y0 = MAX (box->y0 - m, 0);
  out->x1 = MIN (box->x1 + m, width - 1);
  out->y1 = MIN (box->y1 + m, height - 1);
}

void
crease_region_ranges (const CreaseLabels *labels, const float *tn, CreaseRanges *ranges)
{
  crease_region_ranges_from (labels, tn, NULL, NULL, ranges);
}

/* The values of @tn over @box on @skin (nullable), or over all of it when the skin there
 * is under a fifth of it (a region off the face, or landmarks far off). */
static gsize
box_values (const float *tn, const guint8 *skin, int width, const CreaseBox *box, float *values)
{
  gsize n = 0;

  for (int y = box->y0; skin && y <= box->y1; y++)
    for (int x = box->x0; x <= box->x1; x++)
      if (skin[(gsize) y * width + x])
        values[n++] = tn[(gsize) y * width + x];
  if (n > 0 && n >= crease_box_area (box) / 5)
    return n;
  n = 0;
  for (int y = box->y0; y <= box->y1; y++)
    for (int x = box->x0; x <= box->x1; x++)
      values[n++] = tn[(gsize) y * width + x];
  return n;
}

static gboolean
same_box (const CreaseBox *a, const CreaseBox *b)
{
  return a->x0 == b->x0 && a->y0 == b->y0 && a->x1 == b->x1 && a->y1 == b->y1;
}

/* The percentiles are the cost (a selection over a box nine times the region's): a dab
 * that leaves a region's box alone keeps its range. */
void
crease_region_ranges_from (const CreaseLabels *labels, const float *tn, const guint8 *skin,
                           const CreaseRanges *last, CreaseRanges *ranges)
{
  CreaseBox boxes[CREASE_MAX_REGIONS];
  gsize counts[CREASE_MAX_REGIONS];
  CreaseRanges kept;
  float *values = NULL;
  gsize capacity = 0;

  g_return_if_fail (labels != NULL && tn != NULL);
  if (last != NULL)
    kept = *last;
  memset (ranges, 0, sizeof *ranges);
  crease_labels_boxes (labels, boxes, NULL);
  crease_labels_histogram (labels, counts);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      CreaseBox *around = &ranges->around[r];
      gsize n = 0;

      if (counts[r] == 0 || crease_box_empty (&boxes[r]))
        continue;
      crease_region_range_box (&boxes[r], labels->width, labels->height, around);
      ranges->present[r] = TRUE;
      ranges->count[r] = counts[r];
      if (last != NULL && kept.present[r] && same_box (&kept.around[r], around))
        {
          ranges->lo[r] = kept.lo[r];
          ranges->hi[r] = kept.hi[r];
          continue;
        }
      if (crease_box_area (around) > capacity)
        {
          capacity = crease_box_area (around);
          g_free (values);
          values = g_new (float, capacity);
        }
      n = box_values (tn, skin, labels->width, around, values);
      crease_percentile_pair (values, n, 1.0, 99.0, &ranges->lo[r], &ranges->hi[r]);
    }
  g_free (values);
}

/* The s at which pixel (tn, y) reaches the edge of its range: G_MAXDOUBLE when it never
 * does (it does not move, or moves inwards). */
static double
reach (double lo, double hi, double tn, double y)
{
  double dx = y - tn, tolerance = MAX (CREASE_RANGE_TOLERANCE * (hi - lo), 2.0);

  if (dx < 0)
    return (MIN (lo, tn) - tolerance - tn) / dx;
  if (dx > 0)
    return (MAX (hi, tn) + tolerance - tn) / dx;
  return G_MAXDOUBLE;
}

void
crease_region_outside (const CreaseLabels *labels, const float *tn, const float *y,
                       const CreaseRanges *ranges, double outside[CREASE_MAX_REGIONS])
{
  gsize out[CREASE_MAX_REGIONS] = { 0 };

  memset (outside, 0, CREASE_MAX_REGIONS * sizeof outside[0]);
  g_return_if_fail (labels != NULL && tn != NULL && y != NULL && ranges != NULL);
  for (int row = 0; row < labels->height; row++)
    {
      gsize base = (gsize) row * labels->width;
      const guint8 *l = labels->data + base;

      for (int x = crease_next_nonzero (l, 0, labels->width); x < labels->width;
           x = crease_next_nonzero (l, x + 1, labels->width))
        if (reach (ranges->lo[l[x]], ranges->hi[l[x]], tn[base + x], y[base + x]) < 1.0)
          out[l[x]]++;
    }
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (ranges->present[r])
      outside[r] = (double) out[r] / (double) ranges->count[r];
}

static int
compare_doubles (gconstpointer a, gconstpointer b)
{
  double x = *(const double *) a, y = *(const double *) b;

  return (x > y) - (x < y);
}

void
crease_region_bound_scales (const CreaseLabels *labels, const float *tn, const float *y,
                            const CreaseRanges *ranges, double scale[CREASE_MAX_REGIONS])
{
  GArray *reaches[CREASE_MAX_REGIONS] = { NULL };

  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    scale[r] = 1.0;
  g_return_if_fail (labels != NULL && tn != NULL && y != NULL && ranges != NULL);
  /* Only the pixels that leave the range at s <= 1 matter; the others reach it past 1. */
  for (int row = 0; row < labels->height; row++)
    {
      gsize base = (gsize) row * labels->width;
      const guint8 *l = labels->data + base;

      for (int x = crease_next_nonzero (l, 0, labels->width); x < labels->width;
           x = crease_next_nonzero (l, x + 1, labels->width))
        {
          double s = reach (ranges->lo[l[x]], ranges->hi[l[x]], tn[base + x], y[base + x]);

          if (s >= 1.0)
            continue;
          if (reaches[l[x]] == NULL)
            reaches[l[x]] = g_array_new (FALSE, FALSE, sizeof (double));
          g_array_append_val (reaches[l[x]], s);
        }
    }
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      gsize allowed;

      if (reaches[r] == NULL)
        continue;
      allowed = (gsize) floor (CREASE_RANGE_ALLOWED * (double) ranges->count[r]);
      if (reaches[r]->len > allowed)
        {
          allowed /= 2;
          /* The (allowed + 1)-th pixel to leave sets s: at most `allowed` are out below it. */
          g_array_sort (reaches[r], compare_doubles);
          scale[r] = CLAMP (g_array_index (reaches[r], double, allowed), 0.0, 1.0);
        }
      g_array_unref (reaches[r]);
    }
}

/* The min-plus transform of @t over @w x @h: t(q) = min over p of t(p) + |q - p| / rho,
 * with chamfer distances (1 axial, sqrt 2 diagonal), so that the dip rises to 1 at most
 * 1/rho a pixel. */
static void
spread_dip (float *t, int w, int h, double rho)
{
  float a = (float) (1.0 / rho), d = (float) (G_SQRT2 / rho);

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        float *v = t + (gsize) y * w + x;

        if (x > 0)
          *v = MIN (*v, v[-1] + a);
        if (y > 0)
          {
            *v = MIN (*v, v[-w] + a);
            if (x > 0)
              *v = MIN (*v, v[-w - 1] + d);
            if (x < w - 1)
              *v = MIN (*v, v[-w + 1] + d);
          }
      }
  for (int y = h - 1; y >= 0; y--)
    for (int x = w - 1; x >= 0; x--)
      {
        float *v = t + (gsize) y * w + x;

        if (x < w - 1)
          *v = MIN (*v, v[1] + a);
        if (y < h - 1)
          {
            *v = MIN (*v, v[w] + a);
            if (x < w - 1)
              *v = MIN (*v, v[w + 1] + d);
            if (x > 0)
              *v = MIN (*v, v[w - 1] + d);
          }
      }
}

/* Region @r's dip, over its box: the scale each of its outside pixels would need, spread. */
static gboolean
region_dip (const CreaseLabels *labels, const float *tn, const float *y, const float *dist,
            const CreaseRanges *ranges, int r, const CreaseBox *box, float *field)
{
  int w = box->x1 - box->x0 + 1, h = box->y1 - box->y0 + 1;
  g_autofree float *t = g_new (float, (gsize) w * h);
  double rho = 2.0;
  gboolean any = FALSE;

  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++)
      {
        gsize k = (gsize) (box->y0 + j) * labels->width + box->x0 + i;
        double s = 1.0;

        if (labels->data[k] == r)
          {
            s = reach (ranges->lo[r], ranges->hi[r], tn[k], y[k]);
            rho = MAX (rho, 2.0 * dist[k]);
          }
        any |= s < 1.0;
        t[(gsize) j * w + i] = (float) MIN (1.0, CREASE_RANGE_DIP_AIM * MAX (s, 0.0));
      }
  if (!any)
    return FALSE;
  spread_dip (t, w, h, rho);
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++)
      {
        gsize k = (gsize) (box->y0 + j) * labels->width + box->x0 + i;

        if (labels->data[k] == r)
          field[k] *= MIN (t[(gsize) j * w + i], 1.0f);
      }
  return TRUE;
}

gboolean
crease_region_dip (const CreaseLabels *labels, const float *tn, const float *y,
                   const float *dist, const CreaseRanges *ranges,
                   const gboolean wanted[CREASE_MAX_REGIONS], float *field)
{
  CreaseBox boxes[CREASE_MAX_REGIONS];
  gboolean lowered = FALSE;

  g_return_val_if_fail (labels != NULL && tn != NULL && y != NULL && dist != NULL, FALSE);
  crease_labels_boxes (labels, boxes, NULL);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (wanted[r] && ranges->present[r] && !crease_box_empty (&boxes[r]))
      lowered |= region_dip (labels, tn, y, dist, ranges, r, &boxes[r], field);
  return lowered;
}
