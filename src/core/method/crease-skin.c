/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5: the target's skin on the te grid, where its range is measured: inside
 * the face, outside the eyes, brows, nostrils and lips. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-skin.h"

/* Sets @mask to @value inside @poly (even-odd rule, pixel centres). */
static void
fill_polygon (guint8 *mask, int width, int height, const CreasePoint *poly, int n, guint8 value)
{
  double xs[64];

  g_return_if_fail (n <= 64);
  for (int y = 0; y < height; y++)
    {
      int k = 0;

      for (int i = 0, j = n - 1; i < n; j = i++)
        {
          const CreasePoint *a = &poly[i], *b = &poly[j];

          if ((a->y > y) != (b->y > y))
            xs[k++] = a->x + (y - a->y) * (b->x - a->x) / (b->y - a->y);
        }
      for (int i = 1; i < k; i++)
        for (int j = i; j > 0 && xs[j - 1] > xs[j]; j--)
          {
            double t = xs[j];

            xs[j] = xs[j - 1];
            xs[j - 1] = t;
          }
      for (int i = 0; i + 1 < k; i += 2)
        {
          int x0 = MAX ((int) ceil (xs[i]), 0), x1 = MIN ((int) floor (xs[i + 1]), width - 1);

          if (x0 <= x1)
            memset (mask + (gsize) y * width + x0, value, (gsize) (x1 - x0 + 1));
        }
    }
}

/* Points @first..@last of @l, grown from their centroid by @grow. */
static int
part (const CreaseLandmarks *l, int first, int last, double grow, CreasePoint *out)
{
  CreasePoint c = { 0, 0 };
  int n = last - first + 1;

  for (int i = first; i <= last; i++)
    {
      c.x += l->points[i].x / n;
      c.y += l->points[i].y / n;
    }
  for (int i = 0; i < n; i++)
    {
      out[i].x = c.x + grow * (l->points[first + i].x - c.x);
      out[i].y = c.y + grow * (l->points[first + i].y - c.y);
    }
  return n;
}

/* A brow (or the nose's base, @first..@last) as a band from @below under it to @above over
 * it, along @up. */
static int
band (const CreaseLandmarks *l, int first, int last, CreasePoint up, double below,
      double above, CreasePoint *out)
{
  int n = 0;

  for (int i = first; i <= last; i++, n++)
    out[n] = (CreasePoint) { l->points[i].x - below * up.x, l->points[i].y - below * up.y };
  for (int i = last; i >= first; i--, n++)
    out[n] = (CreasePoint) { l->points[i].x + above * up.x, l->points[i].y + above * up.y };
  return n;
}

void
crease_skin_mask (const CreaseLandmarks *l, int width, int height, guint8 *mask)
{
  CreasePoint poly[64], eyes, mouth = { 0, 0 }, up;
  double iod = crease_landmarks_iod (l), norm;
  int n = 0;

  g_return_if_fail (l != NULL && l->n >= CREASE_N_IBUG && mask != NULL);
  memset (mask, 0, (gsize) width * height);
  eyes = (CreasePoint) { 0, 0 };
  for (int i = 36; i <= 47; i++)
    eyes = (CreasePoint) { eyes.x + l->points[i].x / 12, eyes.y + l->points[i].y / 12 };
  for (int i = 48; i <= 59; i++)
    mouth = (CreasePoint) { mouth.x + l->points[i].x / 12, mouth.y + l->points[i].y / 12 };
  norm = hypot (eyes.x - mouth.x, eyes.y - mouth.y);
  if (!(iod > 0) || !(norm > 0))
    return;
  up = (CreasePoint) { (eyes.x - mouth.x) / norm, (eyes.y - mouth.y) / norm };
  /* The face: the profile, then the forehead (its points, or the brows raised 0.6 IOD). */
  for (int i = 0; i <= 16; i++)
    poly[n++] = l->points[i];
  if (l->n == CREASE_N_FULL)
    for (int i = CREASE_N_IBUG; i < CREASE_N_FULL; i++)
      poly[n++] = l->points[i];
  else
    for (int i = 26; i >= 17; i--)
      poly[n++] = (CreasePoint) { l->points[i].x + 0.6 * iod * up.x,
                                  l->points[i].y + 0.6 * iod * up.y };
  fill_polygon (mask, width, height, poly, n, 1);
  /* What is not skin: the eyes with their lashes, the brows, the nostrils, the lips. */
  fill_polygon (mask, width, height, poly, part (l, 36, 41, 1.5, poly), 0);
  fill_polygon (mask, width, height, poly, part (l, 42, 47, 1.5, poly), 0);
  fill_polygon (mask, width, height, poly, band (l, 17, 21, up, 0.08 * iod, 0.08 * iod, poly), 0);
  fill_polygon (mask, width, height, poly, band (l, 22, 26, up, 0.08 * iod, 0.08 * iod, poly), 0);
  fill_polygon (mask, width, height, poly, band (l, 31, 35, up, 0.03 * iod, 0.15 * iod, poly), 0);
  fill_polygon (mask, width, height, poly, part (l, 48, 59, 1.1, poly), 0);
}
