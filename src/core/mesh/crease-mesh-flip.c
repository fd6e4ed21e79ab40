/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3, "Slivers of the result": the triangulation the warp uses, with the
 * edges flipped under the placed meshes' sliver triangles. */
#include "config.h"

#include <math.h>

#include "crease-lip-ring.h"
#include "crease-mesh.h"
#include "crease-topology-private.h"

/* Each flip raises the smallest angle of its pair, so the flips end; this only bounds
 * the work on a pathological mesh. */
#define MAX_ROUNDS 16

/* The sine of the smallest angle of (@a, @b, @c), or 0 unless the triangle is positive
 * in crease_triangle_area()'s sense. The smallest angle lies opposite the shortest side,
 * between the other two. */
static double
least_sine (const CreasePoint *a, const CreasePoint *b, const CreasePoint *c)
{
  double cross = (b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x);
  double ab = (b->x - a->x) * (b->x - a->x) + (b->y - a->y) * (b->y - a->y);
  double bc = (c->x - b->x) * (c->x - b->x) + (c->y - b->y) * (c->y - b->y);
  double ca = (a->x - c->x) * (a->x - c->x) + (a->y - c->y) * (a->y - c->y);
  double shortest = MIN (ab, MIN (bc, ca));

  if (!(cross > 0) || !(shortest > 0))
    return 0;
  return cross / sqrt (ab * bc * ca / shortest);
}

/* The triangle (@a, @b, @c)'s smallest angle's sine over every mesh. */
static double
quality (const CreaseMesh *const *meshes, int n_meshes, int a, int b, int c)
{
  double q = 1;

  for (int m = 0; m < n_meshes; m++)
    {
      const CreasePoint *v = meshes[m]->vertices;

      q = MIN (q, least_sine (&v[a], &v[b], &v[c]));
    }
  return q;
}

/* Whether @u @v is an edge of a lip ring (doc/algorithm.md §3), which stays: the warp draws
 * the lips' edges and the line between them along those edges. */
static gboolean
lip_edge (const CreaseTopology *topology, int u, int v)
{
  const int *next = topology->priv->lip_next;

  return next[u] == v || next[v] == u;
}

/* The edge of triangle @t to flip (the corner opposite it), or -1: the one whose other
 * diagonal gives its pair the largest smallest angle over every mesh, when that is
 * larger than the pair's own. */
static int
best_flip (const CreaseTopology *topology, const int *tri, const int *nb,
           const CreaseMesh *const *meshes, int n_meshes, int t, double q_t)
{
  double best = 0;
  int best_i = -1;

  for (int i = 0; i < 3; i++)
    {
      int j, o = crease_triangles_opposite (nb, t, i, &j);
      int p = tri[3 * t + i], u = tri[3 * t + (i + 1) % 3], v = tri[3 * t + (i + 2) % 3];
      double before, after;

      if (o < 0 || lip_edge (topology, u, v))
        continue;
      before = MIN (q_t, quality (meshes, n_meshes, tri[3 * o], tri[3 * o + 1], tri[3 * o + 2]));
      after = MIN (quality (meshes, n_meshes, p, u, tri[3 * o + j]),
                   quality (meshes, n_meshes, tri[3 * o + j], v, p));
      if (after > before && after > best)
        {
          best = after;
          best_i = i;
        }
    }
  return best_i;
}

/* A copy of @topology with the triangles @tri and neighbours @nb (taken). */
static CreaseTopology *
copy_with (const CreaseTopology *topology, int *tri, int *nb)
{
  const CreaseTopologyPrivate *from = topology->priv;
  CreaseTopology *copy = g_memdup2 (topology, sizeof *topology);
  CreaseTopologyPrivate *priv = g_new0 (CreaseTopologyPrivate, 1);
  gsize nv = topology->n_vertices, n_curve = MAX (from->n_curve, 1);

  copy->priv = priv;
  copy->kind = g_memdup2 (topology->kind, sizeof (CreaseVertexKind) * nv);
  copy->rest = g_memdup2 (topology->rest, sizeof (CreasePoint) * nv);
  copy->triangles = tri;
  priv->neighbours = nb;
  priv->lip_next = g_memdup2 (from->lip_next, sizeof (int) * nv);
  priv->max_edge_bound = from->max_edge_bound;
  priv->n_edges = from->n_edges;
  priv->edges = g_memdup2 (from->edges, sizeof (int) * 2 * from->n_edges);
  priv->weights = g_memdup2 (from->weights, sizeof (double) * from->n_edges);
  priv->diag = g_memdup2 (from->diag, sizeof (double) * nv);
  priv->inv_mass = g_memdup2 (from->inv_mass, sizeof (double) * nv);
  priv->n_curve = from->n_curve;
  priv->curve_vertex = g_memdup2 (from->curve_vertex, sizeof (int) * n_curve);
  priv->curve_which = g_memdup2 (from->curve_which, sizeof (int) * 4 * n_curve);
  priv->curve_weight = g_memdup2 (from->curve_weight, sizeof (double) * 4 * n_curve);
  priv->n_interior = from->n_interior;
  priv->interior_index = g_memdup2 (from->interior_index, sizeof (int) * nv);
  return copy;
}

CreaseTopology *
crease_topology_flip_slivers (const CreaseTopology *topology,
                              const CreaseMesh *const *meshes, int n_meshes, int *n_flipped)
{
  double below = sin (CREASE_FLIP_BELOW_DEG * G_PI / 180);
  gsize size = sizeof (int) * 3 * topology->n_triangles;
  int *tri = NULL, *nb = NULL, flips = 0;

  g_return_val_if_fail (topology != NULL && meshes != NULL && n_meshes > 0, NULL);
  for (int m = 0; m < n_meshes; m++)
    g_return_val_if_fail (meshes[m]->n_vertices == topology->n_vertices, NULL);

  for (int round = 0; round < MAX_ROUNDS; round++)
    {
      int flips_before = flips;

      for (int t = 0; t < topology->n_triangles; t++)
        {
          const int *v = (tri ? tri : topology->triangles) + 3 * t;
          double q = quality (meshes, n_meshes, v[0], v[1], v[2]);
          int i;

          if (q >= below)
            continue;
          if (tri == NULL)
            {
              tri = g_memdup2 (topology->triangles, size);
              nb = g_memdup2 (topology->priv->neighbours, size);
            }
          if ((i = best_flip (topology, tri, nb, meshes, n_meshes, t, q)) >= 0)
            {
              crease_triangles_flip (tri, nb, t, i);
              flips++;
            }
        }
      if (flips == flips_before)
        break;
    }
  if (n_flipped)
    *n_flipped = flips;
  if (flips == 0)
    {
      g_free (tri);
      g_free (nb);
      return NULL;
    }
  return copy_with (topology, tri, nb);
}
