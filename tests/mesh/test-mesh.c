/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests for the Delaunay triangulation, the mesh topology, elastic placement and folds. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-delaunay.h"
#include "crease-error.h"
#include "crease-mesh.h"
#include "crease-mesh-private.h"
#include "test-util.h"

/* ---- helpers (independent of the code under test) ---- */

/* Exact for the coordinates used below (multiples of 1/8 up to 1000): long double has a
 * 64-bit (x86) or 113-bit mantissa. */
static long double
orient_ld (const CreasePoint *a, const CreasePoint *b, const CreasePoint *c)
{
  return ((long double) b->x - a->x) * ((long double) c->y - a->y)
         - ((long double) b->y - a->y) * ((long double) c->x - a->x);
}

static long double
in_circle_ld (const CreasePoint *a, const CreasePoint *b, const CreasePoint *c,
              const CreasePoint *d)
{
  long double adx = a->x - d->x, ady = a->y - d->y;
  long double bdx = b->x - d->x, bdy = b->y - d->y;
  long double cdx = c->x - d->x, cdy = c->y - d->y;

  return (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy)
         + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy)
         + (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
}

/* The number of distinct undirected edges; asserts that no edge has more than two
 * triangles and that the two run in opposite directions (a consistent orientation). */
static int
count_edges (const int *tri, int n_triangles, int *n_boundary)
{
  GHashTable *directed = g_hash_table_new (g_int64_hash, g_int64_equal);
  GHashTable *undirected = g_hash_table_new (g_int64_hash, g_int64_equal);
  GPtrArray *keys = g_ptr_array_new_with_free_func (g_free);
  int n, boundary = 0;

  for (int t = 0; t < n_triangles; t++)
    for (int k = 0; k < 3; k++)
      {
        gint64 a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
        gint64 *dkey = g_new (gint64, 1), *ukey = g_new (gint64, 1);

        *dkey = (a << 32) | b;
        *ukey = (MIN (a, b) << 32) | MAX (a, b);
        g_ptr_array_add (keys, dkey);
        g_ptr_array_add (keys, ukey);
        g_assert_false (g_hash_table_contains (directed, dkey));
        g_hash_table_add (directed, dkey);
        g_hash_table_insert (undirected, ukey,
                             GINT_TO_POINTER (GPOINTER_TO_INT (g_hash_table_lookup (undirected, ukey)) + 1));
      }
  n = g_hash_table_size (undirected);
  {
    GHashTableIter iter;
    gpointer key, value;
    g_hash_table_iter_init (&iter, undirected);
    while (g_hash_table_iter_next (&iter, &key, &value))
      {
        g_assert_cmpint (GPOINTER_TO_INT (value), <=, 2);
        boundary += GPOINTER_TO_INT (value) == 1;
      }
  }
  g_hash_table_unref (directed);
  g_hash_table_unref (undirected);
  g_ptr_array_unref (keys);
  if (n_boundary)
    *n_boundary = boundary;
  return n;
}

/* 68 landmarks laid out like a face in a @w x @h image: 36 jittered points in a band
 * above the eyes, the eye rings (iBUG order: corner, two upper, corner, two lower) and
 * the outer and inner lip rings, all open. */
static void
ring (CreaseLandmarks *l, int first, int n, double cx, double cy, double rx, double ry)
{
  for (int k = 0; k < n; k++)
    {
      double a = G_PI + k * 2 * G_PI / n;
      l->points[first + k].x = cx + rx * cos (a);
      l->points[first + k].y = cy + ry * sin (a);
    }
}

static CreaseLandmarks *
synthetic_face (int w, int h, guint32 seed)
{
  CreaseLandmarks *l = crease_landmarks_new (CREASE_N_IBUG);
  GRand *rand = g_rand_new_with_seed (seed);

  for (int i = 0; i < 36; i++)
    {
      l->points[i].x = 0.15 * w + (i % 12) * 0.065 * w + g_rand_double_range (rand, -1, 1);
      l->points[i].y = 0.1 * h + (i / 12) * 0.09 * h + g_rand_double_range (rand, -1, 1);
    }
  ring (l, 36, 6, 0.3 * w, 0.45 * h, 0.06 * w, 0.03 * h);
  ring (l, 42, 6, 0.7 * w, 0.45 * h, 0.06 * w, 0.03 * h);
  ring (l, 48, 12, 0.5 * w, 0.72 * h, 0.15 * w, 0.07 * h);
  ring (l, 60, 8, 0.5 * w, 0.72 * h, 0.1 * w, 0.03 * h);
  g_rand_free (rand);
  return l;
}

/* ---- Delaunay ---- */

static void
check_delaunay (GArray *points, double size)
{
  CreaseDelaunay *d = crease_delaunay_new (0, 0, size, size);
  GArray *all = g_array_new (FALSE, FALSE, sizeof (CreasePoint));
  CreasePoint corners[4] = { { 0, 0 }, { size, 0 }, { size, size }, { 0, size } };
  int n_triangles, n_edges, n_boundary, *tri;
  long double area = 0;

  g_array_append_vals (all, corners, 4);
  for (guint i = 0; i < points->len; i++)
    {
      CreasePoint *p = &g_array_index (points, CreasePoint, i);
      int existing = -2;
      int id = crease_delaunay_insert (d, p->x, p->y, &existing);

      if (id >= 0)
        {
          g_assert_cmpint (id, ==, (int) all->len);
          g_array_append_val (all, *p);
        }
      else
        {
          g_assert_cmpint (existing, >=, 0);
          g_assert_cmpint (existing, <, (int) all->len);
          g_assert_cmpfloat (g_array_index (all, CreasePoint, existing).x, ==, p->x);
          g_assert_cmpfloat (g_array_index (all, CreasePoint, existing).y, ==, p->y);
        }
    }
  g_assert_cmpint (crease_delaunay_n_vertices (d), ==, (int) all->len);
  tri = crease_delaunay_triangles (d, &n_triangles, NULL);
  const CreasePoint *pt = (const CreasePoint *) all->data;

  for (int t = 0; t < n_triangles; t++)
    {
      const CreasePoint *a = &pt[tri[3 * t]], *b = &pt[tri[3 * t + 1]], *c = &pt[tri[3 * t + 2]];
      long double o = orient_ld (a, b, c);

      g_assert_true (o > 0);
      area += o;
      /* Brute force: no vertex strictly inside the circumcircle. */
      for (guint v = 0; v < all->len; v++)
        g_assert_true (in_circle_ld (a, b, c, &pt[v]) <= 0);
    }
  g_assert_true (area == 2.0L * size * size);
  n_edges = count_edges (tri, n_triangles, &n_boundary);
  g_assert_cmpint ((int) all->len - n_edges + n_triangles, ==, 1);   /* Euler */
  g_assert_cmpint (3 * n_triangles, ==, 2 * n_edges - n_boundary);
  g_free (tri);
  g_array_unref (all);
  crease_delaunay_free (d);
}

static void
add_pt (GArray *a, double x, double y)
{
  CreasePoint p = { x, y };
  g_array_append_val (a, p);
}

static void
test_delaunay_random (void)
{
  for (guint32 seed = 1; seed <= 6; seed++)
    {
      GRand *rand = g_rand_new_with_seed (seed);
      GArray *p = g_array_new (FALSE, FALSE, sizeof (CreasePoint));

      for (int i = 0; i < 300; i++)
        {
          double x = g_rand_int_range (rand, 0, 8001) / 8.0, y = g_rand_int_range (rand, 0, 8001) / 8.0;

          add_pt (p, x, y);
        }
      check_delaunay (p, 1000);
      g_array_unref (p);
      g_rand_free (rand);
    }
}

static void
test_delaunay_degenerate (void)
{
  GRand *rand = g_rand_new_with_seed (42);
  GArray *p = g_array_new (FALSE, FALSE, sizeof (CreasePoint));

  /* Collinear runs: on the borders, along a row, a column and a diagonal. */
  for (int k = 1; k < 40; k++)
    {
      add_pt (p, k * 25, 0);
      add_pt (p, 0, k * 25);
      add_pt (p, 1000, 1000 - k * 25);
      add_pt (p, k * 25, 500);
      add_pt (p, 300, k * 25);
      add_pt (p, k * 20, k * 20);
    }
  /* A square grid: four co-circular points in every cell. */
  for (int i = 0; i < 15; i++)
    for (int j = 0; j < 15; j++)
      add_pt (p, 600 + i * 20, 600 + j * 20);
  /* Points on a circle (integer Pythagorean ones) and duplicates of earlier points. */
  add_pt (p, 700, 200 + 0);
  add_pt (p, 700 + 60, 200 + 80);
  add_pt (p, 700 - 60, 200 + 80);
  add_pt (p, 700 + 80, 200 + 60 + 100);
  add_pt (p, 700, 200 + 200);
  for (int i = 0; i < 30; i++)
    {
      CreasePoint q = g_array_index (p, CreasePoint, g_rand_int_range (rand, 0, p->len));
      g_array_append_val (p, q);
    }
  /* Corner duplicates. */
  add_pt (p, 0, 0);
  add_pt (p, 1000, 1000);
  check_delaunay (p, 1000);
  g_array_unref (p);
  g_rand_free (rand);
}

static void
test_delaunay_duplicate (void)
{
  CreaseDelaunay *d = crease_delaunay_new (0, 0, 10, 10);
  int existing = -1, a, b;

  a = crease_delaunay_insert (d, 3, 4, &existing);
  g_assert_cmpint (a, ==, 4);
  b = crease_delaunay_insert (d, 3, 4, &existing);
  g_assert_cmpint (b, ==, -1);
  g_assert_cmpint (existing, ==, 4);
  b = crease_delaunay_insert (d, 10, 0, &existing);
  g_assert_cmpint (b, ==, -1);
  g_assert_cmpint (existing, ==, 1);
  g_assert_cmpint (crease_delaunay_n_vertices (d), ==, 5);
  crease_delaunay_free (d);
}

/* ---- topology ---- */

/* The (upper, lower) lid pairs the mesh keeps open by 0.02 IOD; -1 for the others. */
static int
lid_partner (int i)
{
  static const int pairs[][2] = { { 61, 67 }, { 62, 66 }, { 63, 65 }, { 37, 41 },
                                  { 38, 40 }, { 43, 47 }, { 44, 46 } };
  for (guint k = 0; k < G_N_ELEMENTS (pairs); k++)
    {
      if (pairs[k][0] == i)
        return pairs[k][1];
      if (pairs[k][1] == i)
        return pairs[k][0];
    }
  return -1;
}

/* A lid point of the rest mesh: where its pair was open it is the landmark; otherwise
 * the pair kept its midpoint and each point moved by at most the gap. */
static void
check_lid (const CreaseTopology *topo, const CreaseLandmarks *tn, int v)
{
  int u = lid_partner (v);
  double gap = 0.02 * crease_landmarks_iod (tn);
  const CreasePoint *p = &topo->rest[v], *q = &topo->rest[u];
  const CreasePoint *op = &tn->points[v], *oq = &tn->points[u];

  g_assert_cmpfloat_with_epsilon ((p->x + q->x) / 2, (op->x + oq->x) / 2, 1e-9);
  g_assert_cmpfloat_with_epsilon ((p->y + q->y) / 2, (op->y + oq->y) / 2, 1e-9);
  g_assert_cmpfloat (hypot (p->x - op->x, p->y - op->y), <=, gap + 1e-9);
  g_assert_cmpfloat (hypot (p->x - q->x, p->y - q->y), >=, MIN (gap, hypot (op->x - oq->x, op->y - oq->y)) - 1e-9);
}

static void
check_topology (const CreaseTopology *topo, const CreaseLandmarks *tn, int w, int h)
{
  int n_frame = 0, n_curve = 0, n_edges, n_boundary, n_exempt = 0;
  double area = 0, longest, bound;
  double feature_box[4] = { INFINITY, INFINITY, -INFINITY, -INFINITY };
  gboolean corner[4] = { FALSE }, middle[4] = { FALSE };

  g_assert_cmpint (topo->n_landmarks, ==, tn->n);
  g_assert_cmpint (topo->rest_width, ==, w);
  g_assert_cmpint (topo->rest_height, ==, h);
  for (int v = 0; v < topo->n_vertices; v++)
    {
      const CreasePoint *p = &topo->rest[v];
      gboolean on_border = p->x == 0 || p->y == 0 || p->x == w - 1 || p->y == h - 1;

      if (v < tn->n)
        {
          g_assert_cmpint (topo->kind[v], ==, CREASE_VERTEX_LANDMARK);
          if (lid_partner (v) < 0)
            g_assert_true (memcmp (p, &tn->points[v], sizeof *p) == 0);
          else
            check_lid (topo, tn, v);
          continue;
        }
      /* Frame block first, then the lip curves, then the interior block. */
      if (topo->kind[v] == CREASE_VERTEX_FRAME)
        {
          g_assert_cmpint (v, ==, tn->n + n_frame);
          g_assert_true (on_border);
          n_frame++;
        }
      else if (topo->kind[v] == CREASE_VERTEX_CURVE)
        {
          g_assert_cmpint (v, ==, tn->n + n_frame + n_curve);
          g_assert_false (on_border);
          n_curve++;
        }
      else
        {
          g_assert_cmpint (topo->kind[v], ==, CREASE_VERTEX_INTERIOR);
          g_assert_false (on_border);
        }
      corner[0] |= p->x == 0 && p->y == 0;
      corner[1] |= p->x == w - 1 && p->y == 0;
      corner[2] |= p->x == w - 1 && p->y == h - 1;
      corner[3] |= p->x == 0 && p->y == h - 1;
      middle[0] |= p->x == (w - 1) / 2.0 && p->y == 0;
      middle[1] |= p->x == (w - 1) / 2.0 && p->y == h - 1;
      middle[2] |= p->y == (h - 1) / 2.0 && p->x == 0;
      middle[3] |= p->y == (h - 1) / 2.0 && p->x == w - 1;
    }
  for (int k = 0; k < 4; k++)
    g_assert_true (corner[k] && middle[k]);

  for (int t = 0; t < topo->n_triangles; t++)
    {
      double a = crease_triangle_area (topo, topo->rest, t);
      g_assert_cmpfloat (a, >, 0);
      area += a;
    }
  g_assert_cmpfloat_with_epsilon (area, (double) (w - 1) * (h - 1), 1e-6 * w * h);
  n_edges = count_edges (topo->triangles, topo->n_triangles, &n_boundary);
  g_assert_cmpint (topo->n_vertices - n_edges + topo->n_triangles, ==, 1);
  /* The hull is the frame: every boundary edge joins two border vertices. */
  g_assert_cmpint (n_boundary, ==, n_frame);

  for (int i = 36; i < 68; i++)
    {
      feature_box[0] = MIN (feature_box[0], topo->rest[i].x);
      feature_box[1] = MIN (feature_box[1], topo->rest[i].y);
      feature_box[2] = MAX (feature_box[2], topo->rest[i].x);
      feature_box[3] = MAX (feature_box[3], topo->rest[i].y);
    }
  longest = crease_topology_max_edge (topo, &bound);
  g_assert_cmpfloat (longest, <=, bound);
  /* Brute-force the longest edge independently of the topology's edge list. */
  for (int t = 0; t < topo->n_triangles; t++)
    for (int k = 0; k < 3; k++)
      {
        int ia = topo->triangles[3 * t + k], ib = topo->triangles[3 * t + (k + 1) % 3];
        const CreasePoint *a = &topo->rest[ia], *b = &topo->rest[ib];

        if (crease_topology_exempt_edge (topo, ia, ib))
          {
            /* Exempt only across the eyes and the mouth. */
            g_assert_cmpfloat ((a->x + b->x) / 2, >=, feature_box[0]);
            g_assert_cmpfloat ((a->y + b->y) / 2, >=, feature_box[1]);
            g_assert_cmpfloat ((a->x + b->x) / 2, <=, feature_box[2]);
            g_assert_cmpfloat ((a->y + b->y) / 2, <=, feature_box[3]);
            n_exempt++;
            continue;
          }
        g_assert_cmpfloat (hypot (a->x - b->x, a->y - b->y), <=, bound);
      }
  /* The exemption covers the features (with the lip curves' triangles), not the face. */
  g_assert_cmpint (n_exempt, <, 2 * 3 * (40 + n_curve));
  /* No vertex but landmarks (and the lip curves, drawn through the outer lip's
   * landmarks) inside the lips or the eyes. */
  for (int v = tn->n + n_frame + n_curve; v < topo->n_vertices; v++)
    for (int k = 0; k < 3; k++)
      {
        static const int first[] = { 48, 36, 42 }, n_ring[] = { 12, 6, 6 };
        gboolean inside = FALSE;
        for (int i = 0, j = n_ring[k] - 1; i < n_ring[k]; j = i++)
          {
            const CreasePoint *pa = &topo->rest[first[k] + i], *pb = &topo->rest[first[k] + j];
            const CreasePoint *p = &topo->rest[v];
            if ((pa->y > p->y) != (pb->y > p->y)
                && p->x < (pb->x - pa->x) * (p->y - pa->y) / (pb->y - pa->y) + pa->x)
              inside = !inside;
          }
        g_assert_false (inside);
      }
}

static void
test_topology_real_face (void)
{
  CreaseLandmarks *tn = load_face ("neutral/002.pts");
  g_autoptr (GError) error = NULL;
  CreaseTopology *topo;

  topo = crease_topology_build (tn, 1350, 1350, &error);
  g_assert_no_error (error);
  check_topology (topo, tn, 1350, 1350);
  /* doc/algorithm.md §3: edges of about IOD / 10, no longer. */
  {
    double bound;
    crease_topology_max_edge (topo, &bound);
    g_assert_cmpfloat_with_epsilon (bound, crease_landmarks_iod (tn) / 10, 1e-9);
  }
  g_test_message ("002 neutral: %d vertices, %d triangles", topo->n_vertices,
                  topo->n_triangles);
  crease_topology_free (topo);
  crease_landmarks_free (tn);
}

static void
test_topology_synthetic (void)
{
  for (guint32 seed = 1; seed <= 4; seed++)
    {
      int w = 120 + 37 * seed, h = 100 + 23 * seed;
      CreaseLandmarks *tn = synthetic_face (w, h, seed);
      g_autoptr (GError) error = NULL;
      CreaseTopology *topo = crease_topology_build (tn, w, h, &error);

      g_assert_no_error (error);
      check_topology (topo, tn, w, h);
      crease_topology_free (topo);
      crease_landmarks_free (tn);
    }
}

static void
test_topology_errors (void)
{
  CreaseLandmarks *tn = synthetic_face (300, 200, 7);
  g_autoptr (GError) error = NULL;
  CreaseTopology *topo;

  /* Two landmarks on top of each other (dlib does this at mouth corners). */
  tn->points[60] = tn->points[48];
  topo = crease_topology_build (tn, 300, 200, &error);
  g_assert_null (topo);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "48"));
  g_assert_nonnull (strstr (error->message, "60"));
  g_clear_error (&error);

  /* Near-coincident (0.01 px apart) is fine. */
  tn->points[60].x += 0.01;
  topo = crease_topology_build (tn, 300, 200, &error);
  g_assert_no_error (error);
  check_topology (topo, tn, 300, 200);
  crease_topology_free (topo);

  /* A closed mouth with two inner-lip points on top of each other: refused here (the
   * landmark repair, doc/algorithm.md §1, separates them before); 0.01 IOD apart, as
   * the repair leaves them, the mesh is built on them as they are. */
  tn->points[66] = tn->points[62];
  topo = crease_topology_build (tn, 300, 200, &error);
  g_assert_null (topo);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_clear_error (&error);
  tn->points[66].y += 0.01 * crease_landmarks_iod (tn);
  tn->points[65] = tn->points[63];
  tn->points[65].y += 0.01 * crease_landmarks_iod (tn);
  topo = crease_topology_build (tn, 300, 200, &error);
  g_assert_no_error (error);
  check_topology (topo, tn, 300, 200);
  for (int i = 0; i < tn->n; i++)
    {
      g_assert_cmpfloat (topo->rest[i].x, ==, tn->points[i].x);
      g_assert_cmpfloat (topo->rest[i].y, ==, tn->points[i].y);
    }
  crease_topology_free (topo);

  tn->points[10].x = 300;
  topo = crease_topology_build (tn, 300, 200, &error);
  g_assert_null (topo);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "10"));
  g_clear_error (&error);

  tn->points[10].x = NAN;
  topo = crease_topology_build (tn, 300, 200, &error);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_clear_error (&error);
  crease_landmarks_free (tn);
}

/* ---- placement ---- */

static CreaseTopology *
synthetic_topology (int w, int h, CreaseLandmarks **tn_out)
{
  CreaseLandmarks *tn = synthetic_face (w, h, 3);
  g_autoptr (GError) error = NULL;
  CreaseTopology *topo = crease_topology_build (tn, w, h, &error);

  g_assert_no_error (error);
  *tn_out = tn;
  return topo;
}

static void
test_place_rest (void)
{
  CreaseLandmarks *tn;
  CreaseTopology *topo = synthetic_topology (240, 180, &tn);
  g_autoptr (GError) error = NULL;
  CreaseMesh *mesh = crease_mesh_place (topo, tn, CREASE_MESH_TARGET_GRID, "target neutral", &error);
  CreaseMesh *copy;

  g_assert_no_error (error);
  g_assert_cmpint (mesh->n_vertices, ==, topo->n_vertices);
  g_assert_true (memcmp (mesh->vertices, topo->rest,
                         sizeof (CreasePoint) * topo->n_vertices) == 0);
  copy = crease_mesh_copy (mesh);
  g_assert_true (memcmp (copy->vertices, mesh->vertices,
                         sizeof (CreasePoint) * mesh->n_vertices) == 0);
  g_assert_true (crease_mesh_check (topo, copy, "copy", NULL, &error));
  crease_mesh_free (copy);
  crease_mesh_free (mesh);
  crease_topology_free (topo);
  crease_landmarks_free (tn);
}

/* doc/algorithm.md §3: each image's rest mesh is its own. Landmarks moved by a
 * similarity (another image: rolled, scaled, shifted off the frame) carry every vertex
 * by that similarity, whatever the image's size: the energy is zero on it. */
static void
test_place_similar (void)
{
  int w = 240, h = 180;
  double c = 1.7 * cos (0.35), s = 1.7 * sin (0.35);
  CreaseLandmarks *tn, *moved;
  CreaseTopology *topo = synthetic_topology (w, h, &tn);
  g_autoptr (GError) error = NULL;
  CreaseMesh *mesh;

  moved = crease_landmarks_copy (tn);
  for (int i = 0; i < moved->n; i++)
    {
      CreasePoint p = tn->points[i];
      moved->points[i].x = c * p.x - s * p.y + 900;
      moved->points[i].y = s * p.x + c * p.y - 35;
    }
  mesh = crease_mesh_place (topo, moved, CREASE_MESH_OWN_REST, "test", &error);
  g_assert_no_error (error);
  for (int v = 0; v < topo->n_vertices; v++)
    {
      CreasePoint p = topo->rest[v];
      g_assert_cmpfloat_with_epsilon (mesh->vertices[v].x, c * p.x - s * p.y + 900, 1e-6);
      g_assert_cmpfloat_with_epsilon (mesh->vertices[v].y, s * p.x + c * p.y - 35, 1e-6);
    }
  crease_mesh_free (mesh);
  crease_landmarks_free (moved);
  crease_topology_free (topo);
  crease_landmarks_free (tn);
}

static void
affine (const double m[6], const CreasePoint *p, CreasePoint *out)
{
  out->x = m[0] * p->x + m[1] * p->y + m[2];
  out->y = m[3] * p->x + m[4] * p->y + m[5];
}

/* A general affine map on every known vertex (landmarks and frame): the interior one
 * must land on the same map. */
static void
test_place_affine (void)
{
  const double m[6] = { 1.13, 0.21, -17.5, -0.17, 0.94, 31.25 };
  CreaseLandmarks *tn;
  CreaseTopology *topo = synthetic_topology (260, 200, &tn);
  g_autoptr (GError) error = NULL;
  CreasePoint *v = g_new (CreasePoint, topo->n_vertices);
  int n_interior = 0;

  for (int i = 0; i < topo->n_vertices; i++)
    {
      if (topo->kind[i] == CREASE_VERTEX_INTERIOR)
        v[i].x = v[i].y = 12345;   /* must be overwritten */
      else
        affine (m, &topo->rest[i], &v[i]);
    }
  g_assert_true (crease_mesh_solve_interior (topo, v, &error));
  g_assert_no_error (error);
  for (int i = 0; i < topo->n_vertices; i++)
    {
      CreasePoint want;
      affine (m, &topo->rest[i], &want);
      g_assert_cmpfloat_with_epsilon (v[i].x, want.x, 1e-6);
      g_assert_cmpfloat_with_epsilon (v[i].y, want.y, 1e-6);
      n_interior += topo->kind[i] == CREASE_VERTEX_INTERIOR;
    }
  g_assert_cmpint (n_interior, >, 50);
  g_free (v);
  crease_topology_free (topo);
  crease_landmarks_free (tn);
}

static double
cot (const CreasePoint *c, const CreasePoint *a, const CreasePoint *b)
{
  double ux = a->x - c->x, uy = a->y - c->y, vx = b->x - c->x, vy = b->y - c->y;
  return (ux * vx + uy * vy) / fabs (ux * vy - uy * vx);
}

/* out = L in, L the cotangent Laplacian of the rest mesh (L d)_i = sum w_ij (d_i - d_j);
 * abs_out = |L| |in| for a tolerance. */
static void
apply_laplacian (const CreaseTopology *topo, const double *in, double *out, double *abs_out)
{
  memset (out, 0, sizeof (double) * topo->n_vertices);
  memset (abs_out, 0, sizeof (double) * topo->n_vertices);
  for (int t = 0; t < topo->n_triangles; t++)
    for (int k = 0; k < 3; k++)
      {
        int c = topo->triangles[3 * t + k];
        int a = topo->triangles[3 * t + (k + 1) % 3], b = topo->triangles[3 * t + (k + 2) % 3];
        double w = cot (&topo->rest[c], &topo->rest[a], &topo->rest[b]) / 2;

        out[a] += w * (in[a] - in[b]);
        out[b] += w * (in[b] - in[a]);
        abs_out[a] += fabs (w) * (fabs (in[a]) + fabs (in[b]));
        abs_out[b] += fabs (w) * (fabs (in[a]) + fabs (in[b]));
      }
}

/* A non-affine landmark motion: the interior must satisfy the normal equations of the
 * bi-Laplacian energy sum_i |(L d)_i|^2 / M_i over the vertices off the frame, i.e.
 * (L W (L d) masked) = 0 at every interior vertex; L, M and W recomputed here. */
static void
test_place_biharmonic (void)
{
  int w = 240, h = 180, n;
  CreaseLandmarks *tn, *moved;
  CreaseTopology *topo = synthetic_topology (w, h, &tn);
  g_autoptr (GError) error = NULL;
  CreaseMesh *mesh;
  double *d, *ld, *u, *g, *abs1, *abs2, *mass;
  double moved_most = 0;

  moved = crease_landmarks_copy (tn);
  for (int i = 0; i < moved->n; i++)
    {
      moved->points[i].x += 4 * sin (moved->points[i].y / 17.0);
      moved->points[i].y += 3 * cos (moved->points[i].x / 23.0);
    }
  mesh = crease_mesh_place (topo, moved, CREASE_MESH_TARGET_GRID, "test", &error);
  g_assert_no_error (error);
  n = topo->n_vertices;
  d = g_new (double, n);
  ld = g_new (double, n);
  u = g_new (double, n);
  g = g_new (double, n);
  abs1 = g_new (double, n);
  abs2 = g_new (double, n);
  mass = g_new0 (double, n);
  for (int t = 0; t < topo->n_triangles; t++)
    for (int k = 0; k < 3; k++)
      mass[topo->triangles[3 * t + k]] += crease_triangle_area (topo, topo->rest, t) / 3;
  for (int axis = 0; axis < 2; axis++)
    {
      for (int v = 0; v < n; v++)
        d[v] = axis ? mesh->vertices[v].y - topo->rest[v].y : mesh->vertices[v].x - topo->rest[v].x;
      apply_laplacian (topo, d, ld, abs1);
      for (int v = 0; v < n; v++)
        u[v] = topo->kind[v] == CREASE_VERTEX_FRAME ? 0 : ld[v] / mass[v];
      apply_laplacian (topo, u, g, abs2);
      for (int v = 0; v < n; v++)
        if (topo->kind[v] == CREASE_VERTEX_INTERIOR)
          g_assert_cmpfloat (fabs (g[v]), <, 1e-7 * abs2[v] + 1e-12);
    }
  for (int v = 0; v < n; v++)
    if (topo->kind[v] == CREASE_VERTEX_INTERIOR)
      moved_most = MAX (moved_most, hypot (mesh->vertices[v].x - topo->rest[v].x,
                                           mesh->vertices[v].y - topo->rest[v].y));
  g_assert_cmpfloat (moved_most, >, 0.5);
  g_free (d);
  g_free (ld);
  g_free (u);
  g_free (g);
  g_free (abs1);
  g_free (abs2);
  g_free (mass);
  crease_mesh_free (mesh);
  crease_landmarks_free (moved);
  crease_topology_free (topo);
  crease_landmarks_free (tn);
}

static gboolean
array_has (GArray *a, int value)
{
  for (guint i = 0; i < a->len; i++)
    if (g_array_index (a, int, i) == value)
      return TRUE;
  return FALSE;
}

static void
check_swap_folds (CreaseTopology *topo, const CreaseLandmarks *base, int w, int h, int i,
                  int j)
{
  CreaseLandmarks *swapped = crease_landmarks_copy (base);
  g_autoptr (GError) error = NULL;
  g_autoptr (GArray) folded = g_array_new (FALSE, FALSE, sizeof (int));
  CreaseMesh *mesh;
  char *a = g_strdup_printf ("%d", i), *b = g_strdup_printf ("%d", j);

  swapped->points[i] = base->points[j];
  swapped->points[j] = base->points[i];
  mesh = crease_mesh_place (topo, swapped, CREASE_MESH_TARGET_GRID, "source expression", &error);
  g_assert_null (mesh);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FOLD);
  g_test_message ("%s", error->message);
  g_assert_true (g_str_has_prefix (error->message, "In the source expression, "));
  g_assert_nonnull (strstr (error->message, a));
  g_assert_nonnull (strstr (error->message, b));
  g_clear_error (&error);

  mesh = crease_mesh_place_unchecked (topo, swapped, CREASE_MESH_TARGET_GRID, &error);
  g_assert_no_error (error);
  g_assert_false (crease_mesh_check (topo, mesh, "source expression", folded, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FOLD);
  g_assert_true (array_has (folded, i));
  g_assert_true (array_has (folded, j));
  crease_mesh_free (mesh);
  crease_landmarks_free (swapped);
  g_free (a);
  g_free (b);
}

static void
test_place_fold (void)
{
  CreaseLandmarks *tn = load_face ("neutral/002.pts");
  g_autoptr (GError) error = NULL;
  CreaseTopology *topo;

  topo = crease_topology_build (tn, 1350, 1350, &error);
  g_assert_no_error (error);
  check_swap_folds (topo, tn, 1350, 1350, 48, 54);
  check_swap_folds (topo, tn, 1350, 1350, 37, 41);
  check_swap_folds (topo, tn, 1350, 1350, 61, 65);
  check_swap_folds (topo, tn, 1350, 1350, 8, 57);

  /* One inner-lip point dragged through the closed mouth. */
  {
    CreaseLandmarks *moved = crease_landmarks_copy (tn);
    g_autoptr (GArray) folded = g_array_new (FALSE, FALSE, sizeof (int));
    CreaseMesh *mesh;

    moved->points[61].y = tn->points[67].y + 12;
    mesh = crease_mesh_place_unchecked (topo, moved, CREASE_MESH_TARGET_GRID, &error);
    g_assert_no_error (error);
    g_assert_false (crease_mesh_check (topo, mesh, "target expression", folded, &error));
    g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FOLD);
    g_test_message ("%s", error->message);
    g_assert_nonnull (strstr (error->message, "61"));
    g_assert_true (array_has (folded, 61));
    g_assert_true (array_has (folded, 67));
    g_clear_error (&error);
    crease_mesh_free (mesh);
    crease_landmarks_free (moved);
  }
  crease_topology_free (topo);
  crease_landmarks_free (tn);
}

static void
test_place_errors (void)
{
  CreaseLandmarks *tn, *bad;
  CreaseTopology *topo = synthetic_topology (200, 150, &tn);
  g_autoptr (GError) error = NULL;
  CreaseMesh *mesh;

  bad = crease_landmarks_copy (tn);
  bad->points[5].y = NAN;
  mesh = crease_mesh_place (topo, bad, CREASE_MESH_TARGET_GRID, "source neutral", &error);
  g_assert_null (mesh);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "source neutral"));
  g_clear_error (&error);
  crease_landmarks_free (bad);

  /* A landmark dragged out of the image folds the mesh against its frame. */
  bad = crease_landmarks_copy (tn);
  bad->points[0].x = -40;
  mesh = crease_mesh_place (topo, bad, CREASE_MESH_TARGET_GRID, "source neutral", &error);
  g_assert_null (mesh);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FOLD);
  g_assert_nonnull (strstr (error->message, "landmark"));
  g_clear_error (&error);
  crease_landmarks_free (bad);

  bad = crease_landmarks_new (CREASE_N_FULL);
  mesh = crease_mesh_place (topo, bad, CREASE_MESH_TARGET_GRID, "source neutral", &error);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_clear_error (&error);
  crease_landmarks_free (bad);
  crease_topology_free (topo);
  crease_landmarks_free (tn);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/delaunay/random", test_delaunay_random);
  g_test_add_func ("/delaunay/degenerate", test_delaunay_degenerate);
  g_test_add_func ("/delaunay/duplicate", test_delaunay_duplicate);
  g_test_add_func ("/topology/real-face", test_topology_real_face);
  g_test_add_func ("/topology/synthetic", test_topology_synthetic);
  g_test_add_func ("/topology/errors", test_topology_errors);
  g_test_add_func ("/place/rest", test_place_rest);
  g_test_add_func ("/place/similar", test_place_similar);
  g_test_add_func ("/place/affine", test_place_affine);
  g_test_add_func ("/place/biharmonic", test_place_biharmonic);
  g_test_add_func ("/place/fold", test_place_fold);
  g_test_add_func ("/place/errors", test_place_errors);
  return g_test_run ();
}
