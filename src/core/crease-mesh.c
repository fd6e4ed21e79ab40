/* SPDX-License-Identifier: GPL-3.0-or-later */
/* SPEC §3: the shared triangulation, elastic placement of each image's mesh, fold checks. */
#include "config.h"

#include <math.h>
#include <string.h>
#include <cholmod.h>

#include "crease-delaunay.h"
#include "crease-error.h"
#include "crease-mesh.h"
#include "crease-mesh-private.h"

/* Refinement spacing is capped so that a small face in a huge image cannot ask for
 * millions of vertices (the factorisation grows a little faster than linearly: 24 ms at
 * 6400 vertices, 1.3 s at 117000). SPEC is silent on this; the cap only bites when the
 * image is more than ~16 IOD across, and edges are then longer than IOD / 10. */
#define MAX_LATTICE_POINTS 40000
#define MAX_REFINE_ROUNDS 24
/* Lattice spacing as a fraction of the edge bound IOD / 10: at 0.9 the midpoint splits
 * near the lattice holes cascade (they make edges of 2/sqrt(3) spacing); at 0.8 they
 * stop after a round or two. */
#define LATTICE_SPACING 0.8
/* Cotangent weights are >= 0 on a Delaunay mesh; the floor only absorbs rounding on
 * co-circular quads, so that no vertex can lose all its springs. */
#define MIN_WEIGHT 1e-9
/* The least opening of a closed lid in the mesh, times IOD (see mesh_landmarks). */
#define LID_GAP 0.02

struct _CreaseTopologyPrivate {
  double max_edge_bound;
  int n_edges;
  int *edges;             /* 2 per edge, each interior and boundary edge once */
  double *weights;        /* cotangent weight of each edge on the rest mesh */
  double *diag;           /* per vertex: the sum of its edge weights */
  double *inv_mass;       /* per vertex: 1 / (a third of the area of its triangles) */
  int n_interior;
  int *interior_index;    /* per vertex: its row in the interior block, or -1 */
  gboolean started;
  cholmod_common common;
  cholmod_factor *factor;
};

double
crease_triangle_area (const CreaseTopology *topology, const CreasePoint *vertices, int t)
{
  const int *v = topology->triangles + 3 * t;
  const CreasePoint *a = &vertices[v[0]], *b = &vertices[v[1]], *c = &vertices[v[2]];

  return 0.5 * ((b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x));
}

static const char *
part_name (int index)
{
  return crease_part_name (crease_part_of (index));
}

/* Lid and inner-lip pairs (upper, lower), each with the corners that give its axis. */
static const struct {
  int left, right, upper, lower;
} lid_pairs[] = {
  { 60, 64, 61, 67 }, { 60, 64, 62, 66 }, { 60, 64, 63, 65 },
  { 36, 39, 37, 41 }, { 36, 39, 38, 40 },
  { 42, 45, 43, 47 }, { 42, 45, 44, 46 },
};

/* The landmark positions the mesh uses. A closed mouth or eye puts its upper and lower
 * lid points on top of each other, often crossed by a pixel or two (dlib): a mesh built
 * there folds as soon as another image opens them. So each (upper, lower) pair closer
 * than LID_GAP * IOD across the lid axis, or crossed by less than that, is pushed apart
 * symmetrically to LID_GAP * IOD; open lids, and lids crossed further (a landmark
 * dragged through the other lid, which the fold check must report), are left as they
 * are. Every image gets the same rule, so tn still gives back its rest mesh exactly.
 * SPEC is silent on this; measured on the 16 London faces (each neutral as tn, each of
 * the 32 photos placed on it) it takes folds from 181 of 416 placements (and 3 neutrals
 * that could not be meshed at all, for coincident lid points) to 2 of 512. */
static void
mesh_landmarks (const CreaseLandmarks *landmarks, CreasePoint *out)
{
  double gap = LID_GAP * crease_landmarks_iod (landmarks);

  memcpy (out, landmarks->points, sizeof (CreasePoint) * landmarks->n);
  for (guint k = 0; k < G_N_ELEMENTS (lid_pairs); k++)
    {
      const CreasePoint *l = &out[lid_pairs[k].left], *r = &out[lid_pairs[k].right];
      CreasePoint *up = &out[lid_pairs[k].upper], *down = &out[lid_pairs[k].lower];
      double ax = r->x - l->x, ay = r->y - l->y, len = hypot (ax, ay), nx, ny, sep;

      if (!(len > 0))
        continue;
      nx = -ay / len;   /* the axis turned a quarter towards +y: down the face */
      ny = ax / len;
      sep = (down->x - up->x) * nx + (down->y - up->y) * ny;
      if (sep >= gap || sep < -gap)
        continue;
      up->x -= nx * (gap - sep) / 2;
      up->y -= ny * (gap - sep) / 2;
      down->x += nx * (gap - sep) / 2;
      down->y += ny * (gap - sep) / 2;
    }
}

static gboolean
check_landmarks (const CreaseLandmarks *landmarks, int n_expected, int width, int height,
                 const char *what, GError **error)
{
  if (landmarks->n != n_expected)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   "The %s has %d landmarks but the mesh was built on %d: give every "
                   "image the same landmark scheme.", what, landmarks->n, n_expected);
      return FALSE;
    }
  for (int i = 0; i < landmarks->n; i++)
    {
      const CreasePoint *p = &landmarks->points[i];

      if (!isfinite (p->x) || !isfinite (p->y))
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       "Landmark %d of the %s has no valid position: place it.", i, what);
          return FALSE;
        }
      if (width > 0 && (p->x < 0 || p->y < 0 || p->x > width - 1 || p->y > height - 1))
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       "Landmark %d (%s) of the %s lies outside the image, at (%.1f, %.1f) "
                       "in %d × %d: move it inside.", i, part_name (i), what, p->x, p->y,
                       width, height);
          return FALSE;
        }
    }
  return TRUE;
}

static gboolean
check_size (int width, int height, GError **error)
{
  if (width < 2 || height < 2)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH,
                   "An image of %d × %d pixels is too small for a mesh.", width, height);
      return FALSE;
    }
  return TRUE;
}

static gboolean
near_a_landmark (const CreaseLandmarks *landmarks, double x, double y, double radius)
{
  for (int i = 0; i < landmarks->n; i++)
    {
      double dx = landmarks->points[i].x - x, dy = landmarks->points[i].y - y;
      if (dx * dx + dy * dy < radius * radius)
        return TRUE;
    }
  return FALSE;
}

static void
add_point (GArray *points, double x, double y)
{
  CreasePoint p = { x, y };

  g_array_append_val (points, p);
}

/* Points along the four borders (corners excluded: the triangulation starts with them),
 * an even number of segments per side so that SPEC's edge midpoints are among them. */
static void
add_border_points (GArray *points, const CreaseLandmarks *tn, double w1, double h1,
                   double spacing)
{
  int nx = MAX (2, (int) ceil (w1 / spacing));
  int ny = MAX (2, (int) ceil (h1 / spacing));

  nx += nx % 2;
  ny += ny % 2;
  for (int k = 1; k < nx; k++)
    {
      double x = k == nx / 2 ? w1 / 2 : w1 * k / nx;
      if (!near_a_landmark (tn, x, 0, spacing / 2))
        add_point (points, x, 0);
      if (!near_a_landmark (tn, x, h1, spacing / 2))
        add_point (points, x, h1);
    }
  for (int k = 1; k < ny; k++)
    {
      double y = k == ny / 2 ? h1 / 2 : h1 * k / ny;
      if (!near_a_landmark (tn, 0, y, spacing / 2))
        add_point (points, 0, y);
      if (!near_a_landmark (tn, w1, y, spacing / 2))
        add_point (points, w1, y);
    }
}

/* The closed features: outer-lip ring 48..59 (with the inner lip 60..67 inside it) and
 * the two eye rings. Their insides change shape more than anything else between faces
 * and expressions, and a vertex placed there by the elastic solve ends up outside its
 * lip in a wide smile: the mesh folds. So nothing but landmarks goes inside them, and
 * the edges inside them (between their landmarks, or skin edges crossing a narrow eye)
 * are not split to IOD / 10 (SPEC asks it of all edges; this is a deliberate exception).
 * Constraining the rings as edges (a constrained Delaunay) was tried and measured
 * worse: 133 folds in 512 placements against 2. */
static const struct {
  int first, n_ring, last;
} features[] = {
  { 48, 12, 67 }, { 36, 6, 41 }, { 42, 6, 47 },
};

static gboolean
inside_ring (const CreasePoint *points, int first, int n, double x, double y)
{
  gboolean inside = FALSE;

  for (int i = 0, j = n - 1; i < n; j = i++)
    {
      const CreasePoint *a = &points[first + i], *b = &points[first + j];
      if ((a->y > y) != (b->y > y)
          && x < (b->x - a->x) * (y - a->y) / (b->y - a->y) + a->x)
        inside = !inside;
    }
  return inside;
}

static gboolean
inside_a_feature (const CreasePoint *landmarks, double x, double y)
{
  for (guint k = 0; k < G_N_ELEMENTS (features); k++)
    if (inside_ring (landmarks, features[k].first, features[k].n_ring, x, y))
      return TRUE;
  return FALSE;
}

/* Whether landmarks @a and @b belong to the same closed feature. */
static gboolean
same_feature (int a, int b)
{
  for (guint k = 0; k < G_N_ELEMENTS (features); k++)
    if (a >= features[k].first && a <= features[k].last && b >= features[k].first
        && b <= features[k].last)
      return TRUE;
  return FALSE;
}

/* A triangular lattice, kept half a spacing away from the borders and the landmarks,
 * and out of the closed features. */
static void
add_lattice_points (GArray *points, const CreaseLandmarks *tn, double w1, double h1,
                    double spacing)
{
  double row = spacing * sqrt (3.0) / 2;
  int n_rows = (int) floor (h1 / row);
  double y0 = (h1 - n_rows * row) / 2;

  for (int j = 0; j <= n_rows; j++)
    {
      double y = y0 + j * row;
      double x0 = fmod ((w1 / 2) + (j % 2) * spacing / 2, spacing);

      if (y < spacing / 2 || y > h1 - spacing / 2)
        continue;
      for (double x = x0; x <= w1 - spacing / 2; x += spacing)
        if (x >= spacing / 2 && !near_a_landmark (tn, x, y, spacing / 2)
            && !inside_a_feature (tn->points, x, y))
          add_point (points, x, y);
    }
}

static void
insert_points (CreaseDelaunay *d, GArray *points, GArray *positions)
{
  int *ids = g_new (int, MAX (points->len, 1));

  crease_delaunay_insert_many (d, (CreasePoint *) points->data, points->len, ids);
  g_array_set_size (positions, crease_delaunay_n_vertices (d));
  for (guint i = 0; i < points->len; i++)
    if (ids[i] >= 0)
      g_array_index (positions, CreasePoint, ids[i]) = g_array_index (points, CreasePoint, i);
  g_free (ids);
}

static double
distance (const CreasePoint *a, const CreasePoint *b)
{
  return hypot (a->x - b->x, a->y - b->y);
}

/* The edges the IOD / 10 bound does not apply to: inside a closed feature, that is
 * between two of its landmarks or with the midpoint inside its ring. */
static gboolean
exempt_edge (const CreasePoint *landmarks, int n_landmarks, int a, int b,
             const CreasePoint *pa, const CreasePoint *pb)
{
  if (a >= 0 && b >= 0 && a < n_landmarks && b < n_landmarks
      && same_feature (a, b))
    return TRUE;
  return inside_a_feature (landmarks, (pa->x + pb->x) / 2, (pa->y + pb->y) / 2);
}

gboolean
crease_topology_exempt_edge (const CreaseTopology *topology, int a, int b)
{
  return exempt_edge (topology->rest, topology->n_landmarks, a, b, &topology->rest[a],
                      &topology->rest[b]);
}

/* Splits every edge longer than @bound at its midpoint until none is left, but for the
 * edges inside a closed feature. (Delaunay ids: landmark i is vertex 4 + i.) */
static void
refine (CreaseDelaunay *d, GArray *positions, double bound, int n_landmarks)
{
  for (int round = 0; round < MAX_REFINE_ROUNDS; round++)
    {
      int n_triangles, *neighbours;
      int *triangles = crease_delaunay_triangles (d, &n_triangles, &neighbours);
      GArray *midpoints = g_array_new (FALSE, FALSE, sizeof (CreasePoint));
      const CreasePoint *pos = (const CreasePoint *) positions->data;

      for (int t = 0; t < n_triangles; t++)
        for (int k = 0; k < 3; k++)
          {
            int a = triangles[3 * t + (k + 1) % 3], b = triangles[3 * t + (k + 2) % 3];
            int other = neighbours[3 * t + k];

            if ((other < 0 || t < other) && distance (&pos[a], &pos[b]) > bound
                && !exempt_edge (pos + 4, n_landmarks, a - 4, b - 4, &pos[a], &pos[b]))
              add_point (midpoints, (pos[a].x + pos[b].x) / 2, (pos[a].y + pos[b].y) / 2);
          }
      g_free (triangles);
      g_free (neighbours);
      if (midpoints->len == 0)
        {
          g_array_unref (midpoints);
          return;
        }
      insert_points (d, midpoints, positions);
      g_array_unref (midpoints);
    }
}

static CreaseVertexKind
kind_of (int id, int n_landmarks, const CreasePoint *p, double w1, double h1)
{
  if (id >= 4 && id < 4 + n_landmarks)
    return CREASE_VERTEX_LANDMARK;
  if (p->x == 0 || p->y == 0 || p->x == w1 || p->y == h1)
    return CREASE_VERTEX_FRAME;
  return CREASE_VERTEX_INTERIOR;
}

static double
cotangent_at (const CreasePoint *c, const CreasePoint *a, const CreasePoint *b)
{
  double ux = a->x - c->x, uy = a->y - c->y, vx = b->x - c->x, vy = b->y - c->y;
  double cross = ux * vy - uy * vx;

  return cross != 0 ? (ux * vx + uy * vy) / fabs (cross) : 0;
}

/* The edges of the mesh, each once, with the cotangent weight of the rest mesh:
 * (cot α + cot β) / 2 over the angles facing the edge. */
static void
build_edges (CreaseTopology *topology, const int *neighbours)
{
  CreaseTopologyPrivate *priv = topology->priv;
  const int *tri = topology->triangles;
  const CreasePoint *rest = topology->rest;
  int n = 0;

  priv->edges = g_new (int, 2 * 3 * (gsize) topology->n_triangles);
  priv->weights = g_new (double, 3 * (gsize) topology->n_triangles);
  for (int t = 0; t < topology->n_triangles; t++)
    for (int k = 0; k < 3; k++)
      {
        int c = tri[3 * t + k], a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
        int other = neighbours[3 * t + k];
        double w;

        if (other >= 0 && other < t)
          continue;
        w = cotangent_at (&rest[c], &rest[a], &rest[b]) / 2;
        if (other >= 0)
          for (int j = 0; j < 3; j++)
            if (neighbours[3 * other + j] == t)
              w += cotangent_at (&rest[tri[3 * other + j]], &rest[a], &rest[b]) / 2;
        priv->edges[2 * n] = a;
        priv->edges[2 * n + 1] = b;
        priv->weights[n] = MAX (w, MIN_WEIGHT);
        n++;
      }
  priv->n_edges = n;

  priv->diag = g_new0 (double, topology->n_vertices);
  for (int e = 0; e < n; e++)
    {
      priv->diag[priv->edges[2 * e]] += priv->weights[e];
      priv->diag[priv->edges[2 * e + 1]] += priv->weights[e];
    }
  priv->inv_mass = g_new0 (double, topology->n_vertices);
  for (int t = 0; t < topology->n_triangles; t++)
    for (int k = 0; k < 3; k++)
      priv->inv_mass[tri[3 * t + k]] += crease_triangle_area (topology, rest, t) / 3;
  for (int v = 0; v < topology->n_vertices; v++)
    priv->inv_mass[v] = 1 / priv->inv_mass[v];

  priv->interior_index = g_new (int, topology->n_vertices);
  for (int v = 0; v < topology->n_vertices; v++)
    priv->interior_index[v] = topology->kind[v] == CREASE_VERTEX_INTERIOR
                              ? priv->n_interior++ : -1;
}

/* Which landmarks a set of folded (or degenerate) triangles is blamed on. */
typedef struct {
  int n_bad;
  int *votes;        /* per landmark: bad triangles it is a vertex of, or nearest to */
  double *score;     /* per landmark: how it ranks as a cause */
} Blame;

static int
nearest_landmark (const CreaseTopology *topology, const int *v, const int *taken,
                  int n_taken)
{
  CreasePoint centre = { 0, 0 };
  int best = -1;
  double best_d = INFINITY;

  for (int k = 0; k < 3; k++)
    {
      centre.x += topology->rest[v[k]].x / 3;
      centre.y += topology->rest[v[k]].y / 3;
    }
  for (int i = 0; i < topology->n_landmarks; i++)
    {
      gboolean is_taken = FALSE;
      double dist = distance (&centre, &topology->rest[i]);

      for (int k = 0; k < n_taken; k++)
        is_taken |= taken[k] == i;
      if (!is_taken && dist < best_d)
        {
          best = i;
          best_d = dist;
        }
    }
  return best;
}

/* How far each landmark of @vertices is from where the best affine map of the rest
 * landmarks onto them (least squares) would put it. */
static void
affine_residuals (const CreaseTopology *topology, const CreasePoint *vertices, double *out)
{
  int n = topology->n_landmarks;
  const CreasePoint *p = topology->rest, *q = vertices;
  double px = 0, py = 0, qx = 0, qy = 0, sxx = 0, sxy = 0, syy = 0;
  double tx[2] = { 0, 0 }, ty[2] = { 0, 0 }, det, m[4] = { 1, 0, 0, 1 };

  for (int i = 0; i < n; i++)
    {
      px += p[i].x / n;
      py += p[i].y / n;
      qx += q[i].x / n;
      qy += q[i].y / n;
    }
  for (int i = 0; i < n; i++)
    {
      double x = p[i].x - px, y = p[i].y - py, u = q[i].x - qx, v = q[i].y - qy;
      sxx += x * x;
      sxy += x * y;
      syy += y * y;
      tx[0] += x * u;
      tx[1] += y * u;
      ty[0] += x * v;
      ty[1] += y * v;
    }
  det = sxx * syy - sxy * sxy;
  if (det > 1e-12 * (sxx * syy))
    {
      m[0] = (syy * tx[0] - sxy * tx[1]) / det;
      m[1] = (sxx * tx[1] - sxy * tx[0]) / det;
      m[2] = (syy * ty[0] - sxy * ty[1]) / det;
      m[3] = (sxx * ty[1] - sxy * ty[0]) / det;
    }
  for (int i = 0; i < n; i++)
    {
      double x = p[i].x - px, y = p[i].y - py;
      out[i] = hypot (qx + m[0] * x + m[1] * y - q[i].x, qy + m[2] * x + m[3] * y - q[i].y);
    }
}

/* Every bad triangle votes for its landmark vertices, topped up with the landmarks
 * nearest to it on the rest mesh so that it names two. Of those, the two named in the
 * message are the most out of place: furthest from the best affine fit of all the
 * landmarks. (A swapped pair is; its neighbours, whose triangles fold too, are not.) */
static Blame
blame (const CreaseTopology *topology, const CreasePoint *vertices)
{
  int n = topology->n_landmarks;
  Blame b = { 0, g_new0 (int, n), g_new0 (double, n) };
  double *residual = g_new (double, n);

  for (int t = 0; t < topology->n_triangles; t++)
    {
      const int *v = topology->triangles + 3 * t;
      int mine[3], n_mine = 0;

      if (crease_triangle_area (topology, vertices, t) > 0)
        continue;
      b.n_bad++;
      for (int k = 0; k < 3; k++)
        if (topology->kind[v[k]] == CREASE_VERTEX_LANDMARK)
          mine[n_mine++] = v[k];
      while (n_mine < MIN (2, n))
        {
          mine[n_mine] = nearest_landmark (topology, v, mine, n_mine);
          n_mine++;
        }
      for (int k = 0; k < n_mine; k++)
        b.votes[mine[k]]++;
    }
  affine_residuals (topology, vertices, residual);
  for (int i = 0; i < n; i++)
    if (b.votes[i] > 0)
      b.score[i] = residual[i] + 1e-9 * b.votes[i];
  g_free (residual);
  return b;
}

static void
blame_clear (Blame *b)
{
  g_free (b->votes);
  g_free (b->score);
}

/* The two best-scoring landmarks, in index order (second is -1 if there is one). */
static void
top_two (const Blame *b, int n, int *first, int *second)
{
  *first = *second = -1;
  for (int i = 0; i < n; i++)
    {
      if (b->score[i] <= 0)
        continue;
      if (*first < 0 || b->score[i] > b->score[*first])
        {
          *second = *first;
          *first = i;
        }
      else if (*second < 0 || b->score[i] > b->score[*second])
        *second = i;
    }
  if (*second >= 0 && *second < *first)
    {
      int swap = *first;
      *first = *second;
      *second = swap;
    }
}

static char *
describe_pair (int a, int b)
{
  if (b < 0)
    return g_strdup_printf ("landmark %d (%s)", a, part_name (a));
  if (g_str_equal (part_name (a), part_name (b)))
    return g_strdup_printf ("landmarks %d and %d (%s)", a, b, part_name (a));
  return g_strdup_printf ("landmarks %d and %d (%s, %s)", a, b, part_name (a),
                          part_name (b));
}

gboolean
crease_mesh_check (const CreaseTopology *topology, const CreaseMesh *mesh,
                   const char *what, GArray *folded_landmarks, GError **error)
{
  Blame b;
  int first, second;
  char *who;

  g_return_val_if_fail (topology != NULL && mesh != NULL, FALSE);
  g_return_val_if_fail (mesh->n_vertices == topology->n_vertices, FALSE);

  b = blame (topology, mesh->vertices);
  if (b.n_bad == 0)
    {
      blame_clear (&b);
      return TRUE;
    }
  if (folded_landmarks)
    for (int i = 0; i < topology->n_landmarks; i++)
      if (b.votes[i] > 0)
        g_array_append_val (folded_landmarks, i);
  top_two (&b, topology->n_landmarks, &first, &second);
  who = describe_pair (first, second);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FOLD,
               "In the %s, %s cross over: the mesh folds between them. Move them apart.",
               what ? what : "mesh", who);
  g_free (who);
  blame_clear (&b);
  return FALSE;
}

/* The rest mesh must be positive in floating point too, not only on the snapped grid
 * the triangulation ran on: only landmarks closer than the grid step can break that. */
static gboolean
check_rest (CreaseTopology *topology, GError **error)
{
  Blame b = blame (topology, topology->rest);
  int first, second;
  char *who;

  if (b.n_bad == 0)
    {
      blame_clear (&b);
      return TRUE;
    }
  top_two (&b, topology->n_landmarks, &first, &second);
  who = describe_pair (first, second);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
               "In the target neutral, %s lie almost on top of each other: move them "
               "apart.", who);
  g_free (who);
  blame_clear (&b);
  return FALSE;
}

static gboolean
insert_landmarks (CreaseDelaunay *d, const CreaseLandmarks *tn, GError **error)
{
  for (int i = 0; i < tn->n; i++)
    {
      int existing = -1;

      if (crease_delaunay_insert (d, tn->points[i].x, tn->points[i].y, &existing) >= 0)
        continue;
      if (existing < 4)
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                     "Landmark %d (%s) of the target neutral lies on a corner of the "
                     "image: move it inside.", i, part_name (i));
      else
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                     "Landmarks %d (%s) and %d (%s) of the target neutral coincide, at "
                     "(%.2f, %.2f): move one of them.", existing - 4,
                     part_name (existing - 4), i, part_name (i), tn->points[i].x,
                     tn->points[i].y);
      return FALSE;
    }
  return TRUE;
}

/* Renumbers the Delaunay vertices: landmarks first (vertex i = landmark i), then the
 * frame, then the interior (the order crease-mesh.h promises). */
static void
fill_vertices (CreaseTopology *topology, const GArray *positions, int **new_of_old)
{
  int n = positions->len, n_frame = 0, next_frame, next_interior;
  double w1 = topology->rest_width - 1, h1 = topology->rest_height - 1;
  CreaseVertexKind *kinds = g_new (CreaseVertexKind, n);
  const CreasePoint *pos = (const CreasePoint *) positions->data;

  for (int id = 0; id < n; id++)
    {
      kinds[id] = kind_of (id, topology->n_landmarks, &pos[id], w1, h1);
      n_frame += kinds[id] == CREASE_VERTEX_FRAME;
    }
  topology->n_vertices = n;
  topology->kind = g_new (CreaseVertexKind, n);
  topology->rest = g_new (CreasePoint, n);
  *new_of_old = g_new (int, n);
  next_frame = topology->n_landmarks;
  next_interior = topology->n_landmarks + n_frame;
  for (int id = 0; id < n; id++)
    {
      int v = kinds[id] == CREASE_VERTEX_LANDMARK ? id - 4
              : kinds[id] == CREASE_VERTEX_FRAME ? next_frame++ : next_interior++;
      (*new_of_old)[id] = v;
      topology->kind[v] = kinds[id];
      topology->rest[v] = pos[id];
    }
  g_free (kinds);
}

static CreaseTopology *
topology_from (CreaseDelaunay *d, const GArray *positions, const CreaseLandmarks *tn,
               int width, int height, double bound)
{
  CreaseTopology *topology = g_new0 (CreaseTopology, 1);
  int *new_of_old, *neighbours;

  topology->priv = g_new0 (CreaseTopologyPrivate, 1);
  topology->priv->max_edge_bound = bound;
  topology->n_landmarks = tn->n;
  topology->rest_width = width;
  topology->rest_height = height;
  /* The landmark vertices' rest positions are the unsnapped tn points exactly. */
  fill_vertices (topology, positions, &new_of_old);
  topology->triangles = crease_delaunay_triangles (d, &topology->n_triangles, &neighbours);
  for (int k = 0; k < 3 * topology->n_triangles; k++)
    topology->triangles[k] = new_of_old[topology->triangles[k]];
  build_edges (topology, neighbours);
  g_free (neighbours);
  g_free (new_of_old);
  return topology;
}

/* Vertex order deviates from SPEC's "8 frame points": every border vertex, the border
 * refinement points included, is a frame vertex, so that the border stays on the border
 * in every image and the te grid is covered to its edges. */
CreaseTopology *
crease_topology_build (const CreaseLandmarks *tn, int width, int height, GError **error)
{
  CreaseTopology *topology;
  CreaseDelaunay *d;
  GArray *points, *positions;
  CreaseLandmarks mesh_tn;
  double iod, bound, spacing, w1 = width - 1, h1 = height - 1;

  g_return_val_if_fail (tn != NULL && tn->points != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  if (tn->n != CREASE_N_IBUG && tn->n != CREASE_N_FULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   "The target neutral has %d landmarks; the mesh needs %d or %d.", tn->n,
                   CREASE_N_IBUG, CREASE_N_FULL);
      return NULL;
    }
  if (!check_size (width, height, error)
      || !check_landmarks (tn, tn->n, width, height, "target neutral", error))
    return NULL;
  if (!((iod = crease_landmarks_iod (tn)) >= 2.0))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   "The eye centres of the target neutral (landmarks 36-47) coincide: "
                   "place the eyes before building the mesh.");
      return NULL;
    }
  mesh_tn.n = tn->n;
  mesh_tn.points = g_new (CreasePoint, tn->n);
  mesh_landmarks (tn, mesh_tn.points);
  tn = &mesh_tn;
  spacing = MAX (LATTICE_SPACING * iod / 10, sqrt (w1 * h1 / MAX_LATTICE_POINTS));
  bound = spacing / LATTICE_SPACING;

  d = crease_delaunay_new (0, 0, w1, h1);
  positions = g_array_new (FALSE, FALSE, sizeof (CreasePoint));
  add_point (positions, 0, 0);
  add_point (positions, w1, 0);
  add_point (positions, w1, h1);
  add_point (positions, 0, h1);
  g_array_append_vals (positions, tn->points, tn->n);
  if (!insert_landmarks (d, tn, error))
    {
      crease_delaunay_free (d);
      g_array_unref (positions);
      g_free (mesh_tn.points);
      return NULL;
    }
  points = g_array_new (FALSE, FALSE, sizeof (CreasePoint));
  add_border_points (points, tn, w1, h1, spacing);
  add_lattice_points (points, tn, w1, h1, spacing);
  insert_points (d, points, positions);
  g_array_unref (points);
  refine (d, positions, bound, tn->n);

  topology = topology_from (d, positions, tn, width, height, bound);
  crease_delaunay_free (d);
  g_array_unref (positions);
  g_free (mesh_tn.points);
  if (!check_rest (topology, error))
    g_clear_pointer (&topology, crease_topology_free);
  return topology;
}

void
crease_topology_free (CreaseTopology *topology)
{
  CreaseTopologyPrivate *priv;

  if (topology == NULL)
    return;
  priv = topology->priv;
  if (priv->started)
    {
      if (priv->factor)
        cholmod_free_factor (&priv->factor, &priv->common);
      cholmod_finish (&priv->common);
    }
  g_free (priv->edges);
  g_free (priv->weights);
  g_free (priv->interior_index);
  g_free (priv->diag);
  g_free (priv->inv_mass);
  g_free (priv);
  g_free (topology->kind);
  g_free (topology->rest);
  g_free (topology->triangles);
  g_free (topology);
}

double
crease_topology_max_edge (const CreaseTopology *topology, double *bound)
{
  const CreaseTopologyPrivate *priv = topology->priv;
  double longest = 0;

  for (int e = 0; e < priv->n_edges; e++)
    if (!crease_topology_exempt_edge (topology, priv->edges[2 * e], priv->edges[2 * e + 1]))
      longest = MAX (longest, distance (&topology->rest[priv->edges[2 * e]],
                                        &topology->rest[priv->edges[2 * e + 1]]));
  if (bound)
    *bound = priv->max_edge_bound;
  return longest;
}

/* The elastic model: the displacement d from the rest mesh minimises the discrete
 * bi-Laplacian energy  E(d) = sum over vertices i off the frame of |(L d)_i|^2 / M_i,
 * L the cotangent Laplacian and M the lumped (third of the triangle areas) mass of the
 * rest mesh, with the landmark and frame displacements fixed. Its normal equations
 * L_If' W L_If d_f = -L_If' W L_Ik d_k are one sparse SPD system with two right-hand
 * sides. Like the harmonic energy (L d = 0) it is linear, smooth and gives back affine
 * fields exactly (L d = 0 off the frame), but it does not pile a landmark's motion onto
 * its one-ring, where the harmonic one folds: on the London faces harmonic placement
 * folded 300 of 512, this 2. (The brief suggested harmonic; SPEC allows any smooth,
 * non-folding elastic model.) */

/* A with A A' = L_If' W L_If: L_If the Laplacian's rows of every vertex off the frame
 * and its columns of the interior ones, W = M^-1. Column i of A is row i of L scaled by
 * sqrt (W_i); CHOLMOD factorises A A' of an unsymmetric A directly. */
static cholmod_sparse *
biharmonic_matrix (const CreaseTopology *topology)
{
  CreaseTopologyPrivate *priv = topology->priv;
  cholmod_triplet *t;
  cholmod_sparse *a;
  int *ti, *tj;
  double *tx;

  t = cholmod_allocate_triplet (priv->n_interior, topology->n_vertices,
                                priv->n_interior + 2 * priv->n_edges, 0, CHOLMOD_REAL,
                                &priv->common);
  if (t == NULL)
    return NULL;
  ti = t->i;
  tj = t->j;
  tx = t->x;
  for (int v = 0; v < topology->n_vertices; v++)
    if (priv->interior_index[v] >= 0)
      {
        ti[t->nnz] = priv->interior_index[v];
        tj[t->nnz] = v;
        tx[t->nnz++] = priv->diag[v] * sqrt (priv->inv_mass[v]);
      }
  for (int e = 0; e < priv->n_edges; e++)
    for (int k = 0; k < 2; k++)
      {
        int f = priv->edges[2 * e + k], i = priv->edges[2 * e + 1 - k];

        if (priv->interior_index[f] < 0 || topology->kind[i] == CREASE_VERTEX_FRAME)
          continue;
        ti[t->nnz] = priv->interior_index[f];
        tj[t->nnz] = i;
        tx[t->nnz++] = -priv->weights[e] * sqrt (priv->inv_mass[i]);
      }
  a = cholmod_triplet_to_sparse (t, t->nnz, &priv->common);
  cholmod_free_triplet (&t, &priv->common);
  return a;
}

/* The system depends on the topology alone: factorised once. */
static gboolean
ensure_factor (const CreaseTopology *topology, CreaseTopologyPrivate *priv, GError **error)
{
  cholmod_sparse *a;
  gboolean ok;

  if (priv->factor)
    return TRUE;
  if (!priv->started)
    {
      cholmod_start (&priv->common);
      priv->common.print = 0;
      priv->common.nmethods = 1;
      priv->common.method[0].ordering = CHOLMOD_AMD;
      priv->started = TRUE;
    }
  a = biharmonic_matrix (topology);
  if (a != NULL)
    priv->factor = cholmod_analyze (a, &priv->common);
  ok = priv->factor != NULL && cholmod_factorize (a, priv->factor, &priv->common)
       && priv->common.status == CHOLMOD_OK;
  cholmod_free_sparse (&a, &priv->common);
  if (!ok)
    {
      if (priv->factor)
        cholmod_free_factor (&priv->factor, &priv->common);
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "The mesh's elastic system could not be factorised (CHOLMOD status %d).",
                   priv->common.status);
    }
  return ok;
}

/* -L_If' W L_Ik d_k: r = L_Ik d_k on the rows off the frame, then -L_If' W r. */
static gboolean
biharmonic_rhs (const CreaseTopology *topology, const CreasePoint *vertices, double *bx,
                gsize ld)
{
  const CreaseTopologyPrivate *priv = topology->priv;
  int n = topology->n_vertices;
  double *r = g_new0 (double, 2 * (gsize) n);
  gboolean any = FALSE;

  for (int v = 0; v < n; v++)
    if (topology->kind[v] == CREASE_VERTEX_LANDMARK)
      {
        r[2 * v] = priv->diag[v] * (vertices[v].x - topology->rest[v].x);
        r[2 * v + 1] = priv->diag[v] * (vertices[v].y - topology->rest[v].y);
      }
  for (int e = 0; e < priv->n_edges; e++)
    for (int k = 0; k < 2; k++)
      {
        int i = priv->edges[2 * e + k], j = priv->edges[2 * e + 1 - k];
        double dx, dy;

        if (topology->kind[i] == CREASE_VERTEX_FRAME || priv->interior_index[j] >= 0)
          continue;
        dx = vertices[j].x - topology->rest[j].x;
        dy = vertices[j].y - topology->rest[j].y;
        r[2 * i] -= priv->weights[e] * dx;
        r[2 * i + 1] -= priv->weights[e] * dy;
      }
  for (int v = 0; v < n; v++)
    {
      int f = priv->interior_index[v];
      if (f < 0)
        continue;
      bx[f] -= priv->diag[v] * priv->inv_mass[v] * r[2 * v];
      bx[f + ld] -= priv->diag[v] * priv->inv_mass[v] * r[2 * v + 1];
    }
  for (int e = 0; e < priv->n_edges; e++)
    for (int k = 0; k < 2; k++)
      {
        int f = priv->interior_index[priv->edges[2 * e + k]], i = priv->edges[2 * e + 1 - k];

        if (f < 0 || topology->kind[i] == CREASE_VERTEX_FRAME)
          continue;
        bx[f] += priv->weights[e] * priv->inv_mass[i] * r[2 * i];
        bx[f + ld] += priv->weights[e] * priv->inv_mass[i] * r[2 * i + 1];
      }
  for (int v = 0; v < 2 * n && !any; v++)
    any = r[v] != 0;
  g_free (r);
  return any;
}

gboolean
crease_mesh_solve_interior (CreaseTopology *topology, CreasePoint *vertices, GError **error)
{
  CreaseTopologyPrivate *priv = topology->priv;
  cholmod_dense *b, *x;
  double *bx, *xx;
  gboolean any;

  if (priv->n_interior == 0)
    return TRUE;
  if (!ensure_factor (topology, priv, error))
    return FALSE;

  b = cholmod_zeros (priv->n_interior, 2, CHOLMOD_REAL, &priv->common);
  if (b == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, "Out of memory for the mesh.");
      return FALSE;
    }
  bx = b->x;
  any = biharmonic_rhs (topology, vertices, bx, b->d);
  /* The rest mesh comes back exactly when nothing moved. */
  if (!any)
    {
      for (int v = 0; v < topology->n_vertices; v++)
        if (priv->interior_index[v] >= 0)
          vertices[v] = topology->rest[v];
      cholmod_free_dense (&b, &priv->common);
      return TRUE;
    }
  x = cholmod_solve (CHOLMOD_A, priv->factor, b, &priv->common);
  cholmod_free_dense (&b, &priv->common);
  if (x == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "The mesh's elastic system could not be solved (CHOLMOD status %d).",
                   priv->common.status);
      return FALSE;
    }
  xx = x->x;
  for (int v = 0; v < topology->n_vertices; v++)
    {
      int row = priv->interior_index[v];
      if (row < 0)
        continue;
      vertices[v].x = topology->rest[v].x + xx[row];
      vertices[v].y = topology->rest[v].y + xx[row + x->d];
    }
  cholmod_free_dense (&x, &priv->common);
  return TRUE;
}

/* Same relative place on the other frame; exact when the sizes agree, and the far
 * border lands exactly on w' - 1 (the product is formed before the division). */
static double
frame_coordinate (double v, int size, int new_size)
{
  if (size == new_size)
    return v;
  return v * (new_size - 1) / (size - 1);
}

/* Landmarks outside the image are not refused here: they fold the mesh against its
 * frame, and the fold check names them. */
static CreaseMesh *
place (CreaseTopology *topology, const CreaseLandmarks *landmarks, int width, int height,
       const char *what, GError **error)
{
  CreaseMesh *mesh;

  g_return_val_if_fail (topology != NULL && landmarks != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  if (!check_size (width, height, error)
      || !check_landmarks (landmarks, topology->n_landmarks, 0, 0, what, error))
    return NULL;

  mesh = g_new0 (CreaseMesh, 1);
  mesh->n_vertices = topology->n_vertices;
  mesh->vertices = g_new (CreasePoint, topology->n_vertices);
  mesh_landmarks (landmarks, mesh->vertices);
  for (int v = 0; v < topology->n_vertices; v++)
    {
      const CreasePoint *r = &topology->rest[v];

      if (topology->kind[v] == CREASE_VERTEX_LANDMARK)
        continue;
      else if (topology->kind[v] == CREASE_VERTEX_FRAME)
        {
          mesh->vertices[v].x = frame_coordinate (r->x, topology->rest_width, width);
          mesh->vertices[v].y = frame_coordinate (r->y, topology->rest_height, height);
        }
      else
        mesh->vertices[v] = *r;
    }
  if (!crease_mesh_solve_interior (topology, mesh->vertices, error))
    g_clear_pointer (&mesh, crease_mesh_free);
  return mesh;
}

CreaseMesh *
crease_mesh_place_unchecked (CreaseTopology *topology, const CreaseLandmarks *landmarks,
                             int width, int height, GError **error)
{
  return place (topology, landmarks, width, height, "image", error);
}

CreaseMesh *
crease_mesh_place (CreaseTopology *topology, const CreaseLandmarks *landmarks, int width,
                   int height, const char *what, GError **error)
{
  CreaseMesh *mesh = place (topology, landmarks, width, height, what ? what : "image",
                            error);

  if (mesh && !crease_mesh_check (topology, mesh, what, NULL, error))
    g_clear_pointer (&mesh, crease_mesh_free);
  return mesh;
}

CreaseMesh *
crease_mesh_copy (const CreaseMesh *mesh)
{
  CreaseMesh *copy = g_new0 (CreaseMesh, 1);

  copy->n_vertices = mesh->n_vertices;
  copy->vertices = g_memdup2 (mesh->vertices, sizeof (CreasePoint) * mesh->n_vertices);
  return copy;
}

void
crease_mesh_free (CreaseMesh *mesh)
{
  if (mesh == NULL)
    return;
  g_free (mesh->vertices);
  g_free (mesh);
}
