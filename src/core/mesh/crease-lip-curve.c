/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3 and §9: the lips' edges as curves through their landmarks, as
 * linear blends of them. */
#include "config.h"

#include <math.h>

#include "crease-lip-curve.h"

const int *
crease_lip_outer_arc (int arc, int *n)
{
  g_return_val_if_fail (arc >= 0 && arc < CREASE_LIP_N_OUTER_ARCS, NULL);
  *n = arc == 0 ? G_N_ELEMENTS (crease_ibug_outer_upper_lip)
                : G_N_ELEMENTS (crease_ibug_outer_lower_lip);
  return arc == 0 ? crease_ibug_outer_upper_lip : crease_ibug_outer_lower_lip;
}

/* Weights of the four control points p0..p3. */
typedef struct {
  double w[4];
} Blend;

static Blend
lerp (Blend a, Blend b, double ta, double tb, double t)
{
  double span = tb - ta, u = span > 0 ? (t - ta) / span : 0.5;
  Blend r;

  for (int j = 0; j < 4; j++)
    r.w[j] = a.w[j] + (b.w[j] - a.w[j]) * u;
  return r;
}

static double
knot (CreasePoint a, CreasePoint b)
{
  return MAX (sqrt (hypot (b.x - a.x, b.y - a.y)), 1e-6);
}

static CreasePoint
reflect (CreasePoint about, CreasePoint p)
{
  CreasePoint q = { 2 * about.x - p.x, 2 * about.y - p.y };

  return q;
}

/* Barry and Goldman's pyramid, on weights: no cusp or loop between landmarks,
 * whatever their spacing. */
void
crease_lip_curve_blend (const CreasePoint *knots, const int *index, int n, int k, double u,
                        int which[4], double w[4])
{
  CreasePoint p1 = knots[index[k]], p2 = knots[index[k + 1]];
  CreasePoint p0 = k > 0 ? knots[index[k - 1]] : reflect (p1, p2);
  CreasePoint p3 = k + 2 < n ? knots[index[k + 2]] : reflect (p2, p1);
  double t0 = 0, t1 = t0 + knot (p0, p1), t2 = t1 + knot (p1, p2), t3 = t2 + knot (p2, p3);
  double t = t1 + (t2 - t1) * u;
  Blend b0 = { { 1, 0, 0, 0 } }, b1 = { { 0, 1, 0, 0 } }, b2 = { { 0, 0, 1, 0 } };
  Blend b3 = { { 0, 0, 0, 1 } };
  Blend a1 = lerp (b0, b1, t0, t1, t), a2 = lerp (b1, b2, t1, t2, t);
  Blend a3 = lerp (b2, b3, t2, t3, t);
  Blend r = lerp (lerp (a1, a2, t0, t2, t), lerp (a2, a3, t1, t3, t), t1, t2, t);

  which[1] = index[k];
  which[2] = index[k + 1];
  /* A reflected end point is 2 p1 - p2 (or 2 p2 - p1): folded into p1 and p2. */
  if (k > 0)
    which[0] = index[k - 1];
  else
    {
      r.w[1] += 2 * r.w[0];
      r.w[2] -= r.w[0];
      r.w[0] = 0;
      which[0] = index[k];
    }
  if (k + 2 < n)
    which[3] = index[k + 2];
  else
    {
      r.w[2] += 2 * r.w[3];
      r.w[1] -= r.w[3];
      r.w[3] = 0;
      which[3] = index[k + 1];
    }
  for (int j = 0; j < 4; j++)
    w[j] = r.w[j];
}

CreasePoint
crease_lip_curve_apply (const CreasePoint *points, const int which[4], const double w[4])
{
  CreasePoint p = { 0, 0 };

  for (int j = 0; j < 4; j++)
    {
      p.x += w[j] * points[which[j]].x;
      p.y += w[j] * points[which[j]].y;
    }
  return p;
}

int
crease_lip_inner_ring (const CreasePoint *knots, const CreasePoint *points, int per_segment,
                       CreasePoint *out)
{
  const int *arcs[] = { crease_ibug_inner_upper_lip, crease_ibug_inner_lower_lip };
  int m = 0;

  for (int a = 0; a < 2; a++)
    for (int k = 0; k < 4; k++)
      for (int j = 0; j < per_segment; j++)
        {
          int which[4];
          double w[4];

          crease_lip_curve_blend (knots, arcs[a], 5, k, (double) j / per_segment, which, w);
          out[m++] = crease_lip_curve_apply (points, which, w);
        }
  return m;
}
