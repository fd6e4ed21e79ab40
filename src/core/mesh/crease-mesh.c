/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3: the shared triangulation (Delaunay, refined to IOD / 10, edge weights). */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>
#include <cholmod.h>

#include "crease-delaunay.h"
#include "crease-error.h"
#include "crease-lip-curve.h"
#include "crease-lip-ring.h"
#include "crease-mesh.h"
#include "crease-mesh-private.h"
#include "crease-segments.h"
#include "crease-topology-private.h"

/* Refinement spacing is capped so that a small face in a huge image cannot ask for
 * millions of vertices (the factorisation grows a little faster than linearly: 24 ms at
 * 6400 vertices, 1.3 s at 117000). A choice of §3: the cap only bites when the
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
/* The outer lips' edges: vertices on the curve through their landmarks, about
 * LIP_CURVE_STEP · IOD (and at least LIP_CURVE_MIN_PX) apart, at most LIP_CURVE_MAX
 * between two landmarks, none nearer than a third of that to a landmark or another one. */
#define LIP_CURVE_STEP 0.02
#define LIP_CURVE_MIN_PX 3.0
#define LIP_CURVE_MAX 8

/* A lip-curve vertex being built: its Delaunay id and its blend of landmarks. */
typedef struct {
  int id;
  int which[4];
  double w[4];
} CurvePoint;

double
crease_triangle_area (const CreaseTopology *topology, const CreasePoint *vertices, int t)
{
  const int *v = topology->triangles + 3 * t;
  const CreasePoint *a = &vertices[v[0]], *b = &vertices[v[1]], *c = &vertices[v[2]];

  return 0.5 * ((b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x));
}

const char *
crease_mesh_part_name (int index)
{
  return _(crease_part_name (crease_part_of (index)));
}

gboolean
crease_mesh_check_landmarks (const CreaseLandmarks *landmarks, int n_expected, int width,
                             int height, const char *what, GError **error)
{
  if (landmarks->n != n_expected)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The %s has %d landmarks but the mesh was built on %d: give every "
                   "image the same landmark scheme."), what, landmarks->n, n_expected);
      return FALSE;
    }
  for (int i = 0; i < landmarks->n; i++)
    {
      const CreasePoint *p = &landmarks->points[i];

      if (!isfinite (p->x) || !isfinite (p->y))
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       _("Landmark %d of the %s has no valid position: place it."), i, what);
          return FALSE;
        }
      if (width > 0 && (p->x < 0 || p->y < 0 || p->x > width - 1 || p->y > height - 1))
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       _("Landmark %d (%s) of the %s lies outside the image, at (%.6g, %.6g) "
                       "in %d × %d: move it inside."), i, crease_mesh_part_name (i), what,
                       p->x, p->y, width, height);
          return FALSE;
        }
    }
  return TRUE;
}

gboolean
crease_mesh_check_size (int width, int height, GError **error)
{
  if (width < 2 || height < 2)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH,
                   _("An image of %d × %d pixels is too small for a mesh."), width, height);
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
 * an even number of segments per side so that the edge midpoints are among them. */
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
 * are not split to IOD / 10 (§3 asks it of all edges; this is a deliberate exception).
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

static gboolean
near_a_curve_point (const GArray *positions, const GArray *curve, double x, double y,
                    double radius)
{
  for (guint i = 0; i < curve->len; i++)
    {
      const CreasePoint *p = &g_array_index (positions, CreasePoint,
                                             g_array_index (curve, CurvePoint, i).id);
      if ((p->x - x) * (p->x - x) + (p->y - y) * (p->y - y) < radius * radius)
        return TRUE;
    }
  return FALSE;
}

/* A triangular lattice, kept half a spacing away from the borders, the landmarks and
 * the lip-curve points, and out of the closed features. */
static void
add_lattice_points (GArray *points, const CreaseLandmarks *tn, const GArray *positions,
                    const GArray *curve, double w1, double h1, double spacing)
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
            && !near_a_curve_point (positions, curve, x, y, spacing / 2)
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

double
crease_mesh_distance (const CreasePoint *a, const CreasePoint *b)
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

/* Whether the outer-lip ring 48..59 is a simple polygon of some area, as a mouth is:
 * on a tangled or flat ring (a test grid, a half-placed set) no curve is drawn. */
static gboolean
lip_ring_usable (const CreaseLandmarks *tn, double iod)
{
  const CreasePoint *p = tn->points + 48;
  double area = 0;

  for (int i = 0; i < 12; i++)
    area += crease_cross3 (&p[0], &p[i], &p[(i + 1) % 12]) / 2;
  if (!(fabs (area) > 0.01 * iod * iod))
    return FALSE;
  for (int i = 0; i < 12; i++)
    for (int j = i + 2; j < 12; j++)
      if ((j + 1) % 12 != i
          && crease_segments_cross (&p[i], &p[(i + 1) % 12], &p[j], &p[(j + 1) % 12],
                                    FALSE))
        return FALSE;
  return TRUE;
}

/* Whether the closed polygon @p (@n points) is simple and no segment of the closed
 * polygon @o (@m points) crosses it. The inner lip's ring can only be kept as mesh edges
 * so: a landmark dragged across the mouth (a corner past the inner corner) tangles the
 * two rings, and recovering the ring by flips there made long triangles across the face
 * that folded the source meshes. */
static gboolean
ring_simple_apart (const CreasePoint *p, int n, const CreasePoint *o, int m)
{
  for (int i = 0; i < n; i++)
    {
      for (int j = i + 2; j < n; j++)
        if ((j + 1) % n != i
            && crease_segments_cross (&p[i], &p[(i + 1) % n], &p[j], &p[(j + 1) % n],
                                      FALSE))
          return FALSE;
      for (int j = 0; j < m; j++)
        if (crease_segments_cross (&p[i], &p[(i + 1) % n], &o[j], &o[(j + 1) % m], FALSE))
          return FALSE;
    }
  return TRUE;
}

/* The distance from @q to the segment @a @b. */
static double
to_segment (const CreasePoint *q, const CreasePoint *a, const CreasePoint *b)
{
  double dx = b->x - a->x, dy = b->y - a->y, len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? CLAMP (((q->x - a->x) * dx + (q->y - a->y) * dy) / len2, 0, 1) : 0;
  CreasePoint f = { a->x + u * dx, a->y + u * dy };

  return crease_mesh_distance (q, &f);
}

/* Whether @q is nearer than @radius to a lip segment (of the outer ring, and of the
 * inner one unless @outer_only) other than the one from landmark @from to @to it was
 * drawn on. */
static gboolean
near_other_lip (const CreaseLandmarks *tn, const CreasePoint *q, int from, int to,
                double radius, gboolean outer_only)
{
  static const int rings[][2] = { { 48, 12 }, { 60, 8 } };

  for (guint r = 0; r < (outer_only ? 1 : G_N_ELEMENTS (rings)); r++)
    for (int i = 0; i < rings[r][1]; i++)
      {
        int a = rings[r][0] + i, b = rings[r][0] + (i + 1) % rings[r][1];

        if ((a == from && b == to) || (a == to && b == from))
          continue;
        if (to_segment (q, &tn->points[a], &tn->points[b]) < radius)
          return TRUE;
      }
  return FALSE;
}

/* The inner lips' chain between landmarks @index[k] and @index[k + 1] of the arc
 * @index (5 long), as insert_lip_curves() draws the outer ones but kept clear of the
 * outer lip only: across a closed mouth the two inner lips lie a pixel or two apart.
 * Appends the landmark and the chain's points to @pts and @cps (id -1: not inserted). */
static void
inner_chain (const CreaseLandmarks *tn, const int *index, int k, double step, double w1,
             double h1, const GArray *positions, const GArray *curve, CreasePoint *pts,
             CurvePoint *cps, int *n)
{
  double len = crease_mesh_distance (&tn->points[index[k]], &tn->points[index[k + 1]]);
  int m = CLAMP ((int) ceil (len / step) - 1, 0, LIP_CURVE_MAX);

  cps[*n].id = 4 + index[k];
  pts[(*n)++] = tn->points[index[k]];
  for (int j = 1; j <= m; j++)
    {
      CurvePoint c = { .id = -1 };
      CreasePoint p;

      crease_lip_curve_blend (tn->points, index, 5, k, (double) j / (m + 1), c.which, c.w);
      p = crease_lip_curve_apply (tn->points, c.which, c.w);
      if (!(p.x > 0 && p.y > 0 && p.x < w1 && p.y < h1)
          || near_a_landmark (tn, p.x, p.y, step / 3)
          || near_a_curve_point (positions, curve, p.x, p.y, step / 3)
          || near_other_lip (tn, &p, index[k], index[k + 1], step / 3, TRUE))
        continue;
      cps[*n] = c;
      pts[(*n)++] = p;
    }
}

/* The inner lip's ring (doc/algorithm.md §3): its landmarks 60..67, and between them
 * chains of vertices on the curve through them, as the outer lips' edges, so that a
 * closed mouth's line between the lips is drawn as that curve; the chains only while
 * the ring they make stays a simple polygon clear of the outer lips' chain @outer, else
 * the ring is its landmarks' polygon, and none at all unless that one is. @ring gets
 * the ring's Delaunay ids in order (empty when there is no ring to keep). */
static void
insert_inner_curves (CreaseDelaunay *d, const CreaseLandmarks *tn, double step, double w1,
                     double h1, GArray *positions, GArray *curve, const GArray *outer,
                     GArray *ring)
{
  const int *arcs[] = { crease_ibug_inner_upper_lip, crease_ibug_inner_lower_lip };
  CreasePoint pts[8 * (LIP_CURVE_MAX + 1)];
  CurvePoint cps[8 * (LIP_CURVE_MAX + 1)];
  int n = 0;
  gboolean chains;

  if (!ring_simple_apart (tn->points + 60, 8, tn->points + 48, 12))
    return;
  for (int a = 0; a < 2; a++)
    for (int k = 0; k < 4; k++)
      inner_chain (tn, arcs[a], k, step, w1, h1, positions, curve, pts, cps, &n);
  chains = ring_simple_apart (pts, n, (const CreasePoint *) outer->data, outer->len);
  for (int i = 0; i < n; i++)
    {
      if (cps[i].id < 0)
        {
          if (!chains || (cps[i].id = crease_delaunay_insert (d, pts[i].x, pts[i].y,
                                                              NULL)) < 0)
            continue;
          if ((guint) cps[i].id >= positions->len)
            g_array_set_size (positions, cps[i].id + 1);
          g_array_index (positions, CreasePoint, cps[i].id) = pts[i];
          g_array_append_val (curve, cps[i]);
        }
      g_array_append_val (ring, cps[i].id);
    }
}

/* The outer lips' edges as chains of vertices on the curve through their landmarks
 * (doc/algorithm.md §3): each one a fixed blend of its landmarks, so that on every image
 * it lies on the same smooth curve through that image's lip landmarks, and the warp
 * bends a lip's edge by a little at many vertices instead of sharply at its landmarks.
 * Returns (transfer full) the CurvePoints inserted, the inner lip's among them
 * (insert_inner_curves(), which fills @ring); @positions gets their places and
 * @outer_ids the outer ring's Delaunay ids in order. */
static GArray *
insert_lip_curves (CreaseDelaunay *d, const CreaseLandmarks *tn, double iod, double w1,
                   double h1, GArray *positions, GArray *ring, GArray *outer_ids)
{
  GArray *curve = g_array_new (FALSE, FALSE, sizeof (CurvePoint));
  g_autoptr (GArray) outer = g_array_new (FALSE, FALSE, sizeof (CreasePoint));
  double step = MAX (LIP_CURVE_STEP * iod, LIP_CURVE_MIN_PX);

  if (tn->n < CREASE_N_IBUG || !lip_ring_usable (tn, iod))
    return curve;
  for (int a = 0; a < CREASE_LIP_N_OUTER_ARCS; a++)
    {
      int n;
      const int *index = crease_lip_outer_arc (a, &n);

      for (int k = 0; k + 1 < n; k++)
        {
          double len = crease_mesh_distance (&tn->points[index[k]], &tn->points[index[k + 1]]);
          int m = CLAMP ((int) ceil (len / step) - 1, 0, LIP_CURVE_MAX);

          g_array_append_val (outer, tn->points[index[k]]);
          g_array_append_vals (outer_ids, &(int) { 4 + index[k] }, 1);
          for (int j = 1; j <= m; j++)
            {
              CurvePoint c;
              CreasePoint p;

              crease_lip_curve_blend (tn->points, index, n, k, (double) j / (m + 1), c.which,
                                      c.w);
              p = crease_lip_curve_apply (tn->points, c.which, c.w);
              if (!(p.x > 0 && p.y > 0 && p.x < w1 && p.y < h1)
                  || near_a_landmark (tn, p.x, p.y, step / 3)
                  || near_a_curve_point (positions, curve, p.x, p.y, step / 3)
                  || near_other_lip (tn, &p, index[k], index[k + 1], step / 3, FALSE)
                  || (c.id = crease_delaunay_insert (d, p.x, p.y, NULL)) < 0)
                continue;
              if ((guint) c.id >= positions->len)
                g_array_set_size (positions, c.id + 1);
              g_array_index (positions, CreasePoint, c.id) = p;
              g_array_append_val (curve, c);
              g_array_append_val (outer, p);
              g_array_append_val (outer_ids, c.id);
            }
        }
    }
  insert_inner_curves (d, tn, step, w1, h1, positions, curve, outer, ring);
  return curve;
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

            if ((other < 0 || t < other) && crease_mesh_distance (&pos[a], &pos[b]) > bound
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
kind_of (int id, int n_landmarks, const gboolean *on_curve, const CreasePoint *p, double w1,
         double h1)
{
  if (id >= 4 && id < 4 + n_landmarks)
    return CREASE_VERTEX_LANDMARK;
  if (on_curve[id])
    return CREASE_VERTEX_CURVE;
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
                     _("Landmark %d (%s) of the target neutral lies on a corner of the "
                     "image: move it inside."), i, crease_mesh_part_name (i));
      else
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                     _("Landmarks %d (%s) and %d (%s) of the target neutral coincide, at "
                     "(%.6g, %.6g): move one of them."), existing - 4,
                     crease_mesh_part_name (existing - 4), i, crease_mesh_part_name (i),
                     tn->points[i].x, tn->points[i].y);
      return FALSE;
    }
  return TRUE;
}

/* Renumbers the Delaunay vertices: landmarks first (vertex i = landmark i), then the
 * frame, then the lip curves, then the interior (the order crease-mesh.h promises). */
static void
fill_vertices (CreaseTopology *topology, const GArray *positions, const gboolean *on_curve,
               int **new_of_old)
{
  int n = positions->len, n_frame = 0, n_curve = 0, next[4];
  double w1 = topology->rest_width - 1, h1 = topology->rest_height - 1;
  CreaseVertexKind *kinds = g_new (CreaseVertexKind, n);
  const CreasePoint *pos = (const CreasePoint *) positions->data;

  for (int id = 0; id < n; id++)
    {
      kinds[id] = kind_of (id, topology->n_landmarks, on_curve, &pos[id], w1, h1);
      n_frame += kinds[id] == CREASE_VERTEX_FRAME;
      n_curve += kinds[id] == CREASE_VERTEX_CURVE;
    }
  topology->n_vertices = n;
  topology->kind = g_new (CreaseVertexKind, n);
  topology->rest = g_new (CreasePoint, n);
  *new_of_old = g_new (int, n);
  next[CREASE_VERTEX_FRAME] = topology->n_landmarks;
  next[CREASE_VERTEX_CURVE] = topology->n_landmarks + n_frame;
  next[CREASE_VERTEX_INTERIOR] = topology->n_landmarks + n_frame + n_curve;
  for (int id = 0; id < n; id++)
    {
      int v = kinds[id] == CREASE_VERTEX_LANDMARK ? id - 4 : next[kinds[id]]++;
      (*new_of_old)[id] = v;
      topology->kind[v] = kinds[id];
      topology->rest[v] = pos[id];
    }
  g_free (kinds);
}

/* The lip-curve vertices' blends, by their new numbers. */
static void
fill_curves (CreaseTopology *topology, const GArray *curve, const int *new_of_old)
{
  CreaseTopologyPrivate *priv = topology->priv;

  priv->n_curve = curve->len;
  priv->curve_vertex = g_new (int, MAX (curve->len, 1));
  priv->curve_which = g_new (int, 4 * MAX (curve->len, 1));
  priv->curve_weight = g_new (double, 4 * MAX (curve->len, 1));
  for (guint i = 0; i < curve->len; i++)
    {
      const CurvePoint *c = &g_array_index (curve, CurvePoint, i);

      priv->curve_vertex[i] = new_of_old[c->id];
      memcpy (priv->curve_which + 4 * i, c->which, sizeof c->which);
      memcpy (priv->curve_weight + 4 * i, c->w, sizeof c->w);
    }
}

void
crease_topology_place_curves (const CreaseTopology *topology, CreasePoint *vertices)
{
  const CreaseTopologyPrivate *priv = topology->priv;

  for (int i = 0; i < priv->n_curve; i++)
    vertices[priv->curve_vertex[i]] = crease_lip_curve_apply (vertices,
                                                              priv->curve_which + 4 * i,
                                                              priv->curve_weight + 4 * i);
}

/* Each lip ring (Delaunay ids in order, closed) into priv->lip_next by the new numbers. */
static void
fill_lip_rings (CreaseTopology *topology, const GArray *const *rings, const int *new_of_old)
{
  int *next = topology->priv->lip_next = g_new (int, topology->n_vertices);

  for (int v = 0; v < topology->n_vertices; v++)
    next[v] = -1;
  for (int r = 0; r < 2; r++)
    for (guint i = 0; i < rings[r]->len; i++)
      next[new_of_old[g_array_index (rings[r], int, i)]]
        = new_of_old[g_array_index (rings[r], int, (i + 1) % rings[r]->len)];
}

static CreaseTopology *
topology_from (CreaseDelaunay *d, const GArray *positions, const GArray *curve,
               const GArray *ring, const GArray *outer_ids, const CreaseLandmarks *tn,
               int width, int height, double bound)
{
  CreaseTopology *topology = g_new0 (CreaseTopology, 1);
  gboolean *on_curve = g_new0 (gboolean, MAX (positions->len, 1));
  int *new_of_old, *neighbours;

  topology->priv = g_new0 (CreaseTopologyPrivate, 1);
  topology->priv->max_edge_bound = bound;
  topology->n_landmarks = tn->n;
  topology->rest_width = width;
  topology->rest_height = height;
  for (guint i = 0; i < curve->len; i++)
    on_curve[g_array_index (curve, CurvePoint, i).id] = TRUE;
  /* The landmark vertices' rest positions are the unsnapped tn points exactly. */
  fill_vertices (topology, positions, on_curve, &new_of_old);
  fill_curves (topology, curve, new_of_old);
  fill_lip_rings (topology, (const GArray *const[]) { outer_ids, ring }, new_of_old);
  topology->triangles = crease_delaunay_triangles (d, &topology->n_triangles, &neighbours);
  if (ring->len > 0)
    crease_lip_ring_separate (topology->triangles, neighbours, topology->n_triangles,
                              (const CreasePoint *) positions->data, positions->len,
                              on_curve, (const int *) ring->data, ring->len);
  for (int k = 0; k < 3 * topology->n_triangles; k++)
    topology->triangles[k] = new_of_old[topology->triangles[k]];
  build_edges (topology, neighbours);
  topology->priv->neighbours = neighbours;
  g_free (new_of_old);
  g_free (on_curve);
  return topology;
}

/* Vertex order deviates from the paper's "8 frame points": every border vertex, the border
 * refinement points included, is a frame vertex, so that the border stays on the border
 * in every image and the te grid is covered to its edges. */
/* A triangulation of the frame's corners and @tn's landmarks, and their places. */
static CreaseDelaunay *
start_delaunay (const CreaseLandmarks *tn, double w1, double h1, GArray **positions,
                GError **error)
{
  CreaseDelaunay *d = crease_delaunay_new (0, 0, w1, h1);

  *positions = g_array_new (FALSE, FALSE, sizeof (CreasePoint));
  add_point (*positions, 0, 0);
  add_point (*positions, w1, 0);
  add_point (*positions, w1, h1);
  add_point (*positions, 0, h1);
  g_array_append_vals (*positions, tn->points, tn->n);
  if (!insert_landmarks (d, tn, error))
    {
      crease_delaunay_free (d);
      g_clear_pointer (positions, g_array_unref);
      return NULL;
    }
  return d;
}

CreaseTopology *
crease_topology_build (const CreaseLandmarks *tn, int width, int height, GError **error)
{
  return crease_topology_build_full (tn, width, height, CREASE_TOPOLOGY_LIP_CURVES, error);
}

CreaseTopology *
crease_topology_build_full (const CreaseLandmarks *tn, int width, int height,
                            CreaseTopologyFlags flags, GError **error)
{
  CreaseTopology *topology;
  CreaseDelaunay *d;
  GArray *points, *positions, *curve, *ring, *outer_ids;
  double iod, bound, spacing, w1 = width - 1, h1 = height - 1;

  g_return_val_if_fail (tn != NULL && tn->points != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  if (tn->n != CREASE_N_IBUG && tn->n != CREASE_N_FULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The target neutral has %d landmarks; the mesh needs %d or %d."), tn->n,
                   CREASE_N_IBUG, CREASE_N_FULL);
      return NULL;
    }
  if (!crease_mesh_check_size (width, height, error)
      || !crease_mesh_check_landmarks (tn, tn->n, width, height, "target neutral", error))
    return NULL;
  if (!((iod = crease_landmarks_iod (tn)) >= 2.0))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The eye centres of the target neutral (landmarks 36-47) coincide: "
                   "place the eyes before building the mesh."));
      return NULL;
    }
  /* Closed lids and lips are held apart by the landmark repair (doc/algorithm.md §1)
   * before this; the mesh uses the landmarks as they come. */
  spacing = MAX (LATTICE_SPACING * iod / 10, sqrt (w1 * h1 / MAX_LATTICE_POINTS));
  bound = spacing / LATTICE_SPACING;

  d = start_delaunay (tn, w1, h1, &positions, error);
  if (d == NULL)
    return NULL;
  ring = g_array_new (FALSE, FALSE, sizeof (int));
  outer_ids = g_array_new (FALSE, FALSE, sizeof (int));
  curve = (flags & CREASE_TOPOLOGY_LIP_CURVES)
          ? insert_lip_curves (d, tn, iod, w1, h1, positions, ring, outer_ids)
          : g_array_new (FALSE, FALSE, sizeof (CurvePoint));
  points = g_array_new (FALSE, FALSE, sizeof (CreasePoint));
  add_border_points (points, tn, w1, h1, spacing);
  add_lattice_points (points, tn, positions, curve, w1, h1, spacing);
  insert_points (d, points, positions);
  g_array_unref (points);
  refine (d, positions, bound, tn->n);

  topology = topology_from (d, positions, curve, ring, outer_ids, tn, width, height, bound);
  crease_delaunay_free (d);
  g_array_unref (positions);
  g_array_unref (curve);
  g_array_unref (ring);
  g_array_unref (outer_ids);
  if (!crease_topology_check_rest (topology, error))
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
  g_free (priv->neighbours);
  g_free (priv->lip_next);
  g_free (priv->edges);
  g_free (priv->weights);
  g_free (priv->interior_index);
  g_free (priv->curve_vertex);
  g_free (priv->curve_which);
  g_free (priv->curve_weight);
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
      longest = MAX (longest, crease_mesh_distance (&topology->rest[priv->edges[2 * e]],
                                                    &topology->rest[priv->edges[2 * e + 1]]));
  if (bound)
    *bound = priv->max_edge_bound;
  return longest;
}
