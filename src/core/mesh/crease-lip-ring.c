/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3: the inner lip's ring made a ring of mesh edges (edge recovery by
 * flips, then Lawson's flips round the lips). */
#include "config.h"

#include "crease-lip-ring.h"
#include "crease-segments.h"

int
crease_triangles_opposite (const int *nb, int t1, int i, int *j)
{
  int t2 = nb[3 * t1 + i];

  if (t2 < 0)
    return -1;
  for (*j = 0; *j < 3; (*j)++)
    if (nb[3 * t2 + *j] == t1)
      return t2;
  return -1;
}

void
crease_triangles_flip (int *tri, int *nb, int t1, int i)
{
  int j, t2 = crease_triangles_opposite (nb, t1, i, &j);
  int p, u, v, q, n1u, n1v, n2u, n2v;

  g_return_if_fail (t2 >= 0);
  p = tri[3 * t1 + i];
  u = tri[3 * t1 + (i + 1) % 3];
  v = tri[3 * t1 + (i + 2) % 3];
  q = tri[3 * t2 + j];
  n1u = nb[3 * t1 + (i + 1) % 3];   /* across (v, p) */
  n1v = nb[3 * t1 + (i + 2) % 3];   /* across (p, u) */
  n2v = nb[3 * t2 + (j + 1) % 3];   /* across (u, q) */
  n2u = nb[3 * t2 + (j + 2) % 3];   /* across (q, v) */
  tri[3 * t1] = p, tri[3 * t1 + 1] = u, tri[3 * t1 + 2] = q;
  nb[3 * t1] = n2v, nb[3 * t1 + 1] = t2, nb[3 * t1 + 2] = n1v;
  tri[3 * t2] = q, tri[3 * t2 + 1] = v, tri[3 * t2 + 2] = p;
  nb[3 * t2] = n1u, nb[3 * t2 + 1] = t1, nb[3 * t2 + 2] = n2u;
  for (int k = 0; k < 3; k++)
    {
      if (n2v >= 0 && nb[3 * n2v + k] == t2)
        nb[3 * n2v + k] = t1;
      if (n1u >= 0 && nb[3 * n1u + k] == t1)
        nb[3 * n1u + k] = t2;
    }
}

/* Flips the edge opposite corner @i of triangle @t1 when its quad is convex. */
static gboolean
flip_edge (int *tri, int *nb, const CreasePoint *pos, int t1, int i)
{
  int j, t2 = crease_triangles_opposite (nb, t1, i, &j);
  int p, u, v, q;

  if (t2 < 0)
    return FALSE;
  p = tri[3 * t1 + i];
  u = tri[3 * t1 + (i + 1) % 3];
  v = tri[3 * t1 + (i + 2) % 3];
  q = tri[3 * t2 + j];
  if (!(crease_cross3 (&pos[p], &pos[u], &pos[q]) > 0
        && crease_cross3 (&pos[q], &pos[v], &pos[p]) > 0))
    return FALSE;
  crease_triangles_flip (tri, nb, t1, i);
  return TRUE;
}

/* Makes @a @b an edge of the triangulation by flipping the edges that cross it
 * (Sloan's edge recovery); FALSE when it cannot (a vertex on the segment). */
static gboolean
recover_edge (int *tri, int *nb, int n_tri, const CreasePoint *pos, int a, int b)
{
  for (int round = 0; round < 64; round++)
    {
      gboolean crossed = FALSE, flipped = FALSE;

      for (int t = 0; t < n_tri; t++)
        for (int i = 0; i < 3; i++)
          {
            int u = tri[3 * t + (i + 1) % 3], v = tri[3 * t + (i + 2) % 3];

            if ((u == a && v == b) || (u == b && v == a))
              return TRUE;
            if (u == a || u == b || v == a || v == b
                || !crease_segments_cross (&pos[a], &pos[b], &pos[u], &pos[v], TRUE))
              continue;
            crossed = TRUE;
            flipped |= flip_edge (tri, nb, pos, t, i);
          }
      if (!crossed || !flipped)
        return FALSE;
    }
  return FALSE;
}

/* Whether @d lies strictly inside the circle through @a, @b, @c (counter-clockwise in
 * crease_triangle_area()'s sense), by more than rounding. */
static gboolean
in_circle (const CreasePoint *a, const CreasePoint *b, const CreasePoint *c,
           const CreasePoint *d)
{
  double ax = a->x - d->x, ay = a->y - d->y, bx = b->x - d->x, by = b->y - d->y;
  double cx = c->x - d->x, cy = c->y - d->y;
  double la = ax * ax + ay * ay, lb = bx * bx + by * by, lc = cx * cx + cy * cy;
  double det = la * (bx * cy - by * cx) - lb * (ax * cy - ay * cx) + lc * (ax * by - ay * bx);

  return det > 1e-9 * (la + lb + lc) * (la + lb + lc);
}

/* Whether @u @v is an edge of the ring @ring (@n Delaunay ids, closed). */
static gboolean
is_ring_edge (const int *ring, int n, int u, int v)
{
  for (int e = 0; e < n; e++)
    {
      int a = ring[e], b = ring[(e + 1) % n];

      if ((u == a && v == b) || (u == b && v == a))
        return TRUE;
    }
  return FALSE;
}

/* Lawson's flips of every edge between two of the lips' vertices (@on_lips), but the
 * kept ones, that is not locally Delaunay: there the constrained Delaunay triangulation,
 * the best smallest angle the kept edges allow. The rest of the mesh is left as the
 * exact predicates made it. */
static void
restore_delaunay (int *tri, int *nb, int n_tri, const CreasePoint *pos,
                  const gboolean *on_lips, const int *ring, int n_ring)
{
  for (int round = 0; round < 256; round++)
    {
      gboolean flipped = FALSE;

      for (int t = 0; t < n_tri; t++)
        for (int i = 0; i < 3; i++)
          {
            int u = tri[3 * t + (i + 1) % 3], v = tri[3 * t + (i + 2) % 3];
            int o = nb[3 * t + i], q = -1;

            if (o < 0 || !on_lips[u] || !on_lips[v] || is_ring_edge (ring, n_ring, u, v))
              continue;
            for (int j = 0; j < 3; j++)
              if (nb[3 * o + j] == t)
                q = tri[3 * o + j];
            if (q >= 0
                && in_circle (&pos[tri[3 * t]], &pos[tri[3 * t + 1]], &pos[tri[3 * t + 2]],
                              &pos[q])
                && flip_edge (tri, nb, pos, t, i))
              flipped = TRUE;
          }
      if (!flipped)
        return;
    }
}

void
crease_lip_ring_separate (int *tri, int *nb, int n_tri, const CreasePoint *pos,
                          int n_vertices, const gboolean *on_curve, const int *ring,
                          int n_ring)
{
  g_autofree gboolean *on_lips = g_new (gboolean, n_vertices);

  for (int v = 0; v < n_vertices; v++)
    on_lips[v] = on_curve[v] || (v >= 4 + 48 && v < 4 + CREASE_N_IBUG);
  for (int e = 0; e < n_ring; e++)
    recover_edge (tri, nb, n_tri, pos, ring[e], ring[(e + 1) % n_ring]);
  restore_delaunay (tri, nb, n_tri, pos, on_lips, ring, n_ring);
}
