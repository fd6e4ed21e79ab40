/* SPDX-License-Identifier: GPL-3.0-or-later */
/* SPEC §7: numpy.gradient, CorD and CorD0 over BM and per region. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-metrics.h"
#include "crease-regions-private.h"

/* dst[x] = (a[x] - b[x]) * s, unrolled by four so that GCC's -O2 vectoriser takes it. */
static void
diff_row (float *restrict dst, const float *a, const float *b, float s, int n)
{
  int x = 0;

  for (; x + 4 <= n; x += 4)
    {
      dst[x] = (a[x] - b[x]) * s;
      dst[x + 1] = (a[x + 1] - b[x + 1]) * s;
      dst[x + 2] = (a[x + 2] - b[x + 2]) * s;
      dst[x + 3] = (a[x + 3] - b[x + 3]) * s;
    }
  for (; x < n; x++)
    dst[x] = (a[x] - b[x]) * s;
}

/* numpy refuses an axis of length 1; we give 0 along it (nothing varies along it). */
void
crease_gradient (const float *in, int width, int height, float *gx, float *gy)
{
  gsize w = (gsize) width;

  g_return_if_fail (in != NULL && gx != NULL && gy != NULL);
  g_return_if_fail (width > 0 && height > 0);

  for (int y = 0; y < height; y++)
    {
      const float *row = in + y * w;
      float *out = gx + y * w;

      if (width < 2)
        {
          out[0] = 0.0f;
          continue;
        }
      out[0] = row[1] - row[0];
      diff_row (out + 1, row + 2, row, 0.5f, width - 2);
      out[width - 1] = row[width - 1] - row[width - 2];
    }

  if (height < 2)
    {
      memset (gy, 0, w * sizeof (float));
      return;
    }
  diff_row (gy, in + w, in, 1.0f, width);
  for (int y = 1; y < height - 1; y++)
    diff_row (gy + y * w, in + (y + 1) * w, in + (y - 1) * w, 0.5f, width);
  diff_row (gy + (height - 1) * w, in + (height - 1) * w, in + (height - 2) * w, 1.0f, width);
}

/* Sums for one cosine: ⟨a, b⟩, ‖a‖², ‖b‖², in double. */
typedef struct {
  double ab, aa, bb;
  gsize n;
} Sums;

static inline void
sums_add (Sums *s, double a, double b)
{
  s->ab += a * b;
  s->aa += a * a;
  s->bb += b * b;
}

static double
sums_cosine (const Sums *s)
{
  double c;

  if (s->aa == 0.0 || s->bb == 0.0)
    return NAN;
  c = s->ab / (sqrt (s->aa) * sqrt (s->bb));
  /* Rounding can push a perfect match a hair past ±1. */
  return CLAMP (c, -1.0, 1.0);
}

static void
cord_fill (CreaseCord *cord, const Sums *overall, const Sums region[CREASE_MAX_REGIONS])
{
  cord->overall = sums_cosine (overall);
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    {
      cord->present[r] = r > 0 && region[r].n > 0;
      cord->region[r] = cord->present[r] ? sums_cosine (&region[r]) : NAN;
    }
}

/* D = a - b at a pixel, as a float like the planes crease_gradient would be fed. */
static inline float
diff_at (const float *a, const float *b, gsize i)
{
  return a[i] - b[i];
}

/* numpy.gradient of D = a - b at (x, y) along x and y. */
static inline void
diff_gradient (const float *a, const float *b, int width, int height, int x, int y,
               float *gx, float *gy)
{
  gsize i = (gsize) y * width + x;
  gsize w = (gsize) width;

  if (width < 2)
    *gx = 0.0f;
  else if (x == 0)
    *gx = diff_at (a, b, i + 1) - diff_at (a, b, i);
  else if (x == width - 1)
    *gx = diff_at (a, b, i) - diff_at (a, b, i - 1);
  else
    *gx = (diff_at (a, b, i + 1) - diff_at (a, b, i - 1)) * 0.5f;

  if (height < 2)
    *gy = 0.0f;
  else if (y == 0)
    *gy = diff_at (a, b, i + w) - diff_at (a, b, i);
  else if (y == height - 1)
    *gy = diff_at (a, b, i) - diff_at (a, b, i - w);
  else
    *gy = (diff_at (a, b, i + w) - diff_at (a, b, i - w)) * 0.5f;
}

void
crease_cord (const CreaseLabels *labels, const float *sn, const float *se,
             const float *tn, const float *yte, CreaseCord *cord, CreaseCord *cord0)
{
  Sums *g_region, *d_region, g_all = { 0 }, d_all = { 0 };
  int width, height;

  g_return_if_fail (labels != NULL && sn != NULL && se != NULL);
  g_return_if_fail (tn != NULL && yte != NULL && cord != NULL);

  width = labels->width;
  height = labels->height;
  g_region = g_new0 (Sums, CREASE_MAX_REGIONS);
  d_region = g_new0 (Sums, CREASE_MAX_REGIONS);

  /* Only BM pixels and their 4 neighbours are read: no full-size gradient planes. */
  for (int y = 0; y < height; y++)
    {
      const guint8 *row = labels->data + (gsize) y * width;

      for (int x = crease_next_nonzero (row, 0, width); x < width;
           x = crease_next_nonzero (row, x + 1, width))
        {
          guint8 r = row[x];
          float sx, sy, tx, ty;
          gsize i;

          diff_gradient (se, sn, width, height, x, y, &sx, &sy);
          diff_gradient (yte, tn, width, height, x, y, &tx, &ty);
          sums_add (&g_region[r], sx, tx);
          sums_add (&g_region[r], sy, ty);
          g_region[r].n++;

          i = (gsize) y * width + x;
          sums_add (&d_region[r], diff_at (se, sn, i), diff_at (yte, tn, i));
          d_region[r].n++;
        }
    }

  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      g_all.ab += g_region[r].ab;
      g_all.aa += g_region[r].aa;
      g_all.bb += g_region[r].bb;
      g_all.n += g_region[r].n;
      d_all.ab += d_region[r].ab;
      d_all.aa += d_region[r].aa;
      d_all.bb += d_region[r].bb;
      d_all.n += d_region[r].n;
    }

  cord_fill (cord, &g_all, g_region);
  if (cord0 != NULL)
    cord_fill (cord0, &d_all, d_region);

  g_free (g_region);
  g_free (d_region);
}
