/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §9, the lip line: the target's lip arcs carried through the warp, and
 * how much more they turn in the result than in the target. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-lip-curve.h"
#include "crease-lip-line.h"

/* The inner arcs are the edge of the mouth's opening. Where the result fills an opened
 * mouth it draws them as the curve through their landmarks (crease_lip_inner_ring(),
 * doc/algorithm.md §10), measured on each image's curve. Where it does not, the
 * target's closed lips are only warped: the target's inner curve is carried through the
 * mesh as the outer ones are. (Carried through an opened mouth, a curve between two
 * landmarks of a closed target mouth would cross the pixel-wide gap between its lips,
 * which the opening stretches a hundredfold, and measure what no result draws.) */
static const struct {
  const int *index;
  int n;
  gboolean outer;
} arcs[] = {
  { crease_ibug_outer_upper_lip, G_N_ELEMENTS (crease_ibug_outer_upper_lip), TRUE },
  { crease_ibug_outer_lower_lip, G_N_ELEMENTS (crease_ibug_outer_lower_lip), TRUE },
  { crease_ibug_inner_upper_lip, G_N_ELEMENTS (crease_ibug_inner_upper_lip), FALSE },
  { crease_ibug_inner_lower_lip, G_N_ELEMENTS (crease_ibug_inner_lower_lip), FALSE },
};

/* Points sampled on each segment between two landmarks: well under a pixel apart on
 * any face Crease takes. */
#define PER_SEGMENT 48

static CreasePoint
lerp (CreasePoint a, CreasePoint b, double ta, double tb, double t)
{
  double span = tb - ta, u = span > 0 ? (t - ta) / span : 0.5;
  CreasePoint p = { a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * u };

  return p;
}

/* Samples one arc of @v's landmarks into @out (room for (n - 1) * PER_SEGMENT + 1): the
 * curve through them, its knots spaced by @knots. */
static int
sample_arc (const CreasePoint *knots, const CreasePoint *v, const int *index, int n,
            CreasePoint *out)
{
  int m = 0;

  for (int k = 0; k + 1 < n; k++)
    for (int j = 0; j < PER_SEGMENT; j++)
      {
        int which[4];
        double w[4];

        crease_lip_curve_blend (knots, index, n, k, (double) j / PER_SEGMENT, which, w);
        out[m++] = crease_lip_curve_apply (v, which, w);
      }
  out[m++] = v[index[n - 1]];
  return m;
}

/* Triangles of @from's mesh whose box meets the box of @points, grown by @margin. */
static GArray *
candidates (const CreaseTopology *topology, const CreasePoint *v, const CreasePoint *points,
            int n, double margin)
{
  GArray *out = g_array_new (FALSE, FALSE, sizeof (int));
  double x0, y0, x1, y1;

  crease_points_bounds (points, n, &x0, &y0, &x1, &y1);
  for (int t = 0; t < topology->n_triangles; t++)
    {
      const int *k = topology->triangles + 3 * t;
      double tx0 = MIN (MIN (v[k[0]].x, v[k[1]].x), v[k[2]].x);
      double tx1 = MAX (MAX (v[k[0]].x, v[k[1]].x), v[k[2]].x);
      double ty0 = MIN (MIN (v[k[0]].y, v[k[1]].y), v[k[2]].y);
      double ty1 = MAX (MAX (v[k[0]].y, v[k[1]].y), v[k[2]].y);

      if (tx1 >= x0 - margin && tx0 <= x1 + margin && ty1 >= y0 - margin
          && ty0 <= y1 + margin && crease_triangle_area (topology, v, t) > 0)
        g_array_append_val (out, t);
    }
  return out;
}

/* Barycentric coordinates of @q in triangle @k of @v. */
static void
barycentric (const CreasePoint *v, const int *k, CreasePoint q, double *b)
{
  CreasePoint a = v[k[0]], p = v[k[1]], c = v[k[2]];
  double det = (p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y);

  b[1] = ((q.x - a.x) * (c.y - a.y) - (c.x - a.x) * (q.y - a.y)) / det;
  b[2] = ((p.x - a.x) * (q.y - a.y) - (q.x - a.x) * (p.y - a.y)) / det;
  b[0] = 1 - b[1] - b[2];
}

/* A candidate's box in @from, grown by BOX_MARGIN px. Outside it a point lies at least
 * that far outside the triangle, so that its least barycentric coordinate is below
 * -BOX_MARGIN / (the triangle's extent), far below 0 beside any rounding. */
#define BOX_MARGIN 0.01

typedef struct {
  double x0, y0, x1, y1;
} Bounds;

static Bounds *
bounds_of (const CreaseTopology *topology, const GArray *tris, const CreasePoint *v)
{
  Bounds *out = g_new (Bounds, MAX (tris->len, 1));

  for (guint i = 0; i < tris->len; i++)
    {
      const int *k = topology->triangles + 3 * g_array_index (tris, int, i);

      out[i] = (Bounds) { MIN (MIN (v[k[0]].x, v[k[1]].x), v[k[2]].x) - BOX_MARGIN,
                          MIN (MIN (v[k[0]].y, v[k[1]].y), v[k[2]].y) - BOX_MARGIN,
                          MAX (MAX (v[k[0]].x, v[k[1]].x), v[k[2]].x) + BOX_MARGIN,
                          MAX (MAX (v[k[0]].y, v[k[1]].y), v[k[2]].y) + BOX_MARGIN };
    }
  return out;
}

/* The first of @tris (only those whose box in @bounds holds @q, with @bounds) that @q is
 * deepest inside: its least barycentric coordinate, or -INFINITY when none. */
static double
deepest (const CreaseTopology *topology, const GArray *tris, const Bounds *bounds,
         const CreasePoint *from, CreasePoint q, const int **bk, double bb[3])
{
  double best = -INFINITY;

  *bk = NULL;
  for (guint i = 0; i < tris->len; i++)
    {
      const int *k = topology->triangles + 3 * g_array_index (tris, int, i);
      double b[3], least;

      if (bounds && (q.x < bounds[i].x0 || q.x > bounds[i].x1 || q.y < bounds[i].y0
                     || q.y > bounds[i].y1))
        continue;
      barycentric (from, k, q, b);
      least = MIN (MIN (b[0], b[1]), b[2]);
      if (least > best)
        {
          best = least;
          *bk = k;
          memcpy (bb, b, 3 * sizeof (double));
        }
    }
  return best;
}

/* @q carried from @from's mesh onto @to's by the triangle holding it (the one it is
 * deepest inside, so that a point on an edge is mapped once); FALSE when none holds it.
 * First among the triangles whose box holds @q: when one of them holds it, every other
 * has a negative coordinate, so the choice is the one over all of them. */
static gboolean
carry (const CreaseTopology *topology, const GArray *tris, const Bounds *bounds,
       const CreasePoint *from, const CreasePoint *to, CreasePoint q, CreasePoint *out)
{
  double best = -INFINITY, bb[3] = { 0 };
  const int *bk = NULL;

  if (bounds)
    best = deepest (topology, tris, bounds, from, q, &bk, bb);
  if (!(best >= 0))
    best = deepest (topology, tris, NULL, from, q, &bk, bb);
  if (bk == NULL || best < -1e-6)
    return FALSE;
  out->x = bb[0] * to[bk[0]].x + bb[1] * to[bk[1]].x + bb[2] * to[bk[2]].x;
  out->y = bb[0] * to[bk[0]].y + bb[1] * to[bk[1]].y + bb[2] * to[bk[2]].y;
  return TRUE;
}

/* The point at arc length @s of @curve (@len its cumulative arc lengths). */
static CreasePoint
at_length (const CreasePoint *curve, const double *len, int n, double s)
{
  int lo = 0, hi = n - 1;

  while (hi - lo > 1)
    {
      int mid = (lo + hi) / 2;

      if (len[mid] <= s)
        lo = mid;
      else
        hi = mid;
    }
  return lerp (curve[lo], curve[hi], len[lo], len[hi], s);
}

void
crease_lip_line_turning (const CreasePoint *curve, int n, double h, double *turn)
{
  double *len = g_new (double, MAX (n, 1));

  len[0] = 0;
  for (int i = 1; i < n; i++)
    len[i] = len[i - 1] + hypot (curve[i].x - curve[i - 1].x, curve[i].y - curve[i - 1].y);
  for (int i = 0; i < n; i++)
    {
      CreasePoint a, b, c = curve[i];
      double ux, uy, vx, vy;

      if (len[i] < h || len[n - 1] - len[i] < h)
        {
          turn[i] = NAN;
          continue;
        }
      a = at_length (curve, len, n, len[i] - h);
      b = at_length (curve, len, n, len[i] + h);
      ux = c.x - a.x;
      uy = c.y - a.y;
      vx = b.x - c.x;
      vy = b.y - c.y;
      turn[i] = atan2 (fabs (ux * vy - uy * vx), ux * vx + uy * vy) * 180 / G_PI;
    }
  g_free (len);
}

/* Folds one arc into @line; FALSE when a point of it is in no triangle. */
static gboolean
measure_arc (const CreaseTopology *topology, const CreaseMesh *from, const CreaseMesh *to,
             double iod, int a, gboolean opening_drawn, CreaseLipLine *line)
{
  const CreasePoint *knots = from->vertices;
  gboolean carried = arcs[a].outer || !opening_drawn;
  int cap = (arcs[a].n - 1) * PER_SEGMENT + 1, n;
  CreasePoint *target = g_new (CreasePoint, cap), *result = g_new (CreasePoint, cap);
  double *turn_t = g_new (double, cap), *turn_r = g_new (double, cap);
  g_autoptr (GArray) tris = NULL;
  g_autofree Bounds *bounds = NULL;
  gboolean ok = TRUE;

  n = sample_arc (knots, from->vertices, arcs[a].index, arcs[a].n, target);
  if (carried)
    {
      tris = candidates (topology, from->vertices, target, n, 1.0);
      bounds = g_getenv ("CREASE_LIP_LINE_ALL") ? NULL : bounds_of (topology, tris, from->vertices);
      for (int i = 0; i < n && ok; i++)
        ok = carry (topology, tris, bounds, from->vertices, to->vertices, target[i], &result[i]);
    }
  else
    sample_arc (knots, to->vertices, arcs[a].index, arcs[a].n, result);
  if (ok)
    {
      crease_lip_line_turning (target, n, CREASE_LIP_LINE_SCALE * iod, turn_t);
      crease_lip_line_turning (result, n, CREASE_LIP_LINE_SCALE * iod, turn_r);
      for (int i = 0; i < n; i++)
        {
          if (isnan (turn_t[i]) || isnan (turn_r[i]))
            continue;
          line->turn_deg = MAX (line->turn_deg, turn_r[i]);
          if (turn_r[i] - turn_t[i] > line->kink_deg)
            {
              int seg = MIN (i / PER_SEGMENT, arcs[a].n - 2);

              line->kink_deg = turn_r[i] - turn_t[i];
              line->kink_near = arcs[a].index[seg + (i % PER_SEGMENT >= PER_SEGMENT / 2)];
            }
        }
    }
  g_free (target);
  g_free (result);
  g_free (turn_t);
  g_free (turn_r);
  return ok;
}

gboolean
crease_lip_line_measure (const CreaseTopology *topology, const CreaseMesh *from,
                         const CreaseMesh *to, double iod, gboolean opening_drawn,
                         CreaseLipLine *line)
{
  g_return_val_if_fail (topology != NULL && from != NULL && to != NULL && line != NULL,
                        FALSE);
  g_return_val_if_fail (topology->n_landmarks >= CREASE_N_IBUG, FALSE);

  line->kink_deg = 0;
  line->kink_near = -1;
  line->turn_deg = 0;
  for (guint a = 0; a < G_N_ELEMENTS (arcs); a++)
    if (!measure_arc (topology, from, to, iod, a, opening_drawn, line))
      {
        line->kink_deg = line->turn_deg = NAN;
        line->kink_near = -1;
        return FALSE;
      }
  return TRUE;
}
