/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests for the lip-line measure (doc/algorithm.md §9): the turning of a curve, and the
 * target's lip arcs carried through a warp that keeps them, shifts them or bends them. */
#include "config.h"

#include <math.h>

#include "crease-lip-line.h"
#include "crease-mesh.h"
#include "test-util.h"

/* Two straight runs meeting at a known angle turn by that angle at the corner and by
 * nothing further than the scale from it. */
static void
test_turning (void)
{
  CreasePoint curve[201];
  double turn[201], angle = 30 * G_PI / 180;

  for (int i = 0; i <= 200; i++)
    {
      double s = (i - 100) * 0.1;

      curve[i].x = s <= 0 ? s : s * cos (angle);
      curve[i].y = s <= 0 ? 0 : s * sin (angle);
    }
  crease_lip_line_turning (curve, 201, 2.0, turn);
  g_assert_true (isnan (turn[0]) && isnan (turn[200]));
  g_assert_cmpfloat_with_epsilon (turn[100], 30.0, 1e-9);
  g_assert_cmpfloat_with_epsilon (turn[70], 0.0, 1e-9);
  g_assert_cmpfloat_with_epsilon (turn[130], 0.0, 1e-9);
  for (int i = 80; i <= 120; i++)
    g_assert_cmpfloat (turn[i], <=, 30.0 + 1e-9);
}

static CreaseLipLine
measure (CreaseTopology *topo, const CreaseLandmarks *tn, const CreaseLandmarks *te)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseMesh) from = crease_mesh_place (topo, tn, CREASE_MESH_TARGET_GRID, "tn",
                                                   &error);
  g_autoptr (CreaseMesh) to = NULL;
  CreaseLipLine line;

  g_assert_no_error (error);
  to = crease_mesh_place (topo, te, CREASE_MESH_TARGET_GRID, "te", &error);
  g_assert_no_error (error);
  g_assert_true (crease_lip_line_measure (topo, from, to, crease_landmarks_iod (tn), FALSE,
                                          &line));
  return line;
}

/* 002's neutral: onto itself the lips keep their shape (kink 0), and moved as a whole
 * nearly so (the frame stays, so the skin round the lips is not moved rigidly); with the
 * middle of the upper inner lip (62) raised by 0.05 IOD the warp bends the line there,
 * and the measure names it. */
static void
test_warps (void)
{
  g_autoptr (CreaseLandmarks) tn = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) te = crease_landmarks_copy (tn);
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseTopology) topo = crease_topology_build (tn, 1350, 1350, &error);
  double iod = crease_landmarks_iod (tn);
  CreaseLipLine line;

  g_assert_no_error (error);
  line = measure (topo, tn, te);
  g_assert_cmpfloat (line.kink_deg, <, 1e-6);
  g_assert_cmpfloat (line.turn_deg, >, 5);
  for (int i = 0; i < te->n; i++)
    {
      te->points[i].x += 3.25;
      te->points[i].y -= 1.5;
    }
  line = measure (topo, tn, te);
  g_assert_cmpfloat (line.kink_deg, <, 0.1);

  crease_landmarks_free (g_steal_pointer (&te));
  te = crease_landmarks_copy (tn);
  te->points[62].y -= 0.05 * iod;
  line = measure (topo, tn, te);
  g_test_message ("62 raised by 0.05 IOD: kink %.1f deg near %d", line.kink_deg, line.kink_near);
  g_assert_cmpfloat (line.kink_deg, >, 20);
  g_assert_cmpint (line.kink_near, ==, 62);
}

/* Each point is carried by the triangle it is deepest inside, found first among those
 * whose box holds it: the same bytes as over every candidate (CREASE_LIP_LINE_ALL), with
 * the arcs' knots on vertices (ties between the triangles round each), the lips moved
 * as a whole, bent, and jittered point by point. */
static void
test_boxes (void)
{
  g_autoptr (CreaseLandmarks) tn = load_face ("neutral/002.pts");
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseTopology) topo = crease_topology_build (tn, 1350, 1350, &error);
  g_autoptr (GRand) rand = g_rand_new_with_seed (5);
  double iod = crease_landmarks_iod (tn);

  g_assert_no_error (error);
  for (int k = 0; k < 4; k++)
    {
      g_autoptr (CreaseLandmarks) te = crease_landmarks_copy (tn);
      CreaseLipLine boxed, all;

      for (int i = 48; i < 68; i++)
        {
          te->points[i].x += k == 1 ? 3.25 : k == 3 ? g_rand_double_range (rand, -0.004, 0.004) * iod : 0;
          te->points[i].y += k == 1 ? -1.5 : k == 3 ? g_rand_double_range (rand, -0.004, 0.004) * iod : 0;
        }
      if (k == 2)
        te->points[62].y -= 0.05 * iod;
      boxed = measure (topo, tn, te);
      g_setenv ("CREASE_LIP_LINE_ALL", "1", TRUE);
      all = measure (topo, tn, te);
      g_unsetenv ("CREASE_LIP_LINE_ALL");
      g_assert_cmpmem (&boxed.kink_deg, sizeof (double), &all.kink_deg, sizeof (double));
      g_assert_cmpmem (&boxed.turn_deg, sizeof (double), &all.turn_deg, sizeof (double));
      g_assert_cmpint (boxed.kink_near, ==, all.kink_near);
    }
}

/* The centripetal Catmull-Rom curve of one outer arc of @p, densely sampled, written
 * here independently of the mesh's blends. */
static int
sample_outer (const CreasePoint *p, const int *index, int n, CreasePoint *out)
{
  int m = 0;

  for (int k = 0; k + 1 < n; k++)
    {
      CreasePoint q[4];
      double t[4] = { 0 };

      q[1] = p[index[k]];
      q[2] = p[index[k + 1]];
      q[0] = k > 0 ? p[index[k - 1]] : (CreasePoint) { 2 * q[1].x - q[2].x, 2 * q[1].y - q[2].y };
      q[3] = k + 2 < n ? p[index[k + 2]]
                       : (CreasePoint) { 2 * q[2].x - q[1].x, 2 * q[2].y - q[1].y };
      for (int j = 1; j < 4; j++)
        t[j] = t[j - 1] + sqrt (hypot (q[j].x - q[j - 1].x, q[j].y - q[j - 1].y));
      for (int s = 0; s < 400; s++)
        {
          double u = t[1] + (t[2] - t[1]) * s / 400.0;
          CreasePoint a[3], b[2];

          for (int j = 0; j < 3; j++)
            {
              double f = (u - t[j]) / (t[j + 1] - t[j]);
              a[j] = (CreasePoint) { q[j].x + f * (q[j + 1].x - q[j].x),
                                     q[j].y + f * (q[j + 1].y - q[j].y) };
            }
          for (int j = 0; j < 2; j++)
            {
              double f = (u - t[j]) / (t[j + 2] - t[j]);
              b[j] = (CreasePoint) { a[j].x + f * (a[j + 1].x - a[j].x),
                                     a[j].y + f * (a[j + 1].y - a[j].y) };
            }
          {
            double f = (u - t[1]) / (t[2] - t[1]);
            out[m++] = (CreasePoint) { b[0].x + f * (b[1].x - b[0].x),
                                       b[0].y + f * (b[1].y - b[0].y) };
          }
        }
    }
  return m;
}

/* The distance from @q to the polyline @curve. */
static double
distance_to (const CreasePoint *curve, int n, CreasePoint q)
{
  double best = INFINITY;

  for (int i = 0; i + 1 < n; i++)
    {
      double dx = curve[i + 1].x - curve[i].x, dy = curve[i + 1].y - curve[i].y;
      double len2 = dx * dx + dy * dy;
      double f = len2 > 0 ? CLAMP (((q.x - curve[i].x) * dx + (q.y - curve[i].y) * dy) / len2,
                                   0, 1) : 0;

      best = MIN (best, hypot (curve[i].x + f * dx - q.x, curve[i].y + f * dy - q.y));
    }
  return best;
}

/* The lip arcs, outer upper and lower, inner upper and lower. */
static const int arc_upper[] = { 48, 49, 50, 51, 52, 53, 54 };
static const int arc_lower[] = { 54, 55, 56, 57, 58, 59, 48 };
static const int arc_inner_upper[] = { 60, 61, 62, 63, 64 };
static const int arc_inner_lower[] = { 64, 65, 66, 67, 60 };
static const struct {
  const int *index;
  int n;
} lip_arcs[] = {
  { arc_upper, 7 }, { arc_lower, 7 }, { arc_inner_upper, 5 }, { arc_inner_lower, 5 },
};
#define N_ARC_SAMPLES (6 * 400)

/* The four arcs of @l sampled by sample_outer() into @curve, their counts into @n. */
static void
sample_lips (const CreaseLandmarks *l, CreasePoint curve[4][N_ARC_SAMPLES], int n[4])
{
  for (int a = 0; a < 4; a++)
    n[a] = sample_outer (l->points, lip_arcs[a].index, lip_arcs[a].n, curve[a]);
}

/* The mesh's lip-curve vertices (doc/algorithm.md §3): on 002's neutral they lie on
 * the lip lines the measure draws, about 0.02 IOD apart; placed on 002's smile they lie
 * on the smile's own curves through its landmarks (within half a pixel: the blend keeps
 * the neutral's knot spacing), so that the warp carries one lip edge onto the other. */
static void
test_curve_vertices (void)
{
  g_autoptr (CreaseLandmarks) tn = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) se = load_face ("smiling/002.pts");
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseTopology) topo = crease_topology_build (tn, 1350, 1350, &error);
  g_autoptr (CreaseMesh) mesh = NULL;
  static CreasePoint curve[2][4][N_ARC_SAMPLES];
  int n[2][4], n_curve = 0;
  double iod = crease_landmarks_iod (tn), worst[2] = { 0, 0 };

  g_assert_no_error (error);
  mesh = crease_mesh_place (topo, se, CREASE_MESH_OWN_REST, "se", &error);
  g_assert_no_error (error);
  sample_lips (tn, curve[0], n[0]);
  sample_lips (se, curve[1], n[1]);
  for (int v = 0; v < topo->n_vertices; v++)
    {
      if (topo->kind[v] != CREASE_VERTEX_CURVE)
        continue;
      n_curve++;
      for (int i = 0; i < 2; i++)
        {
          CreasePoint q = i == 0 ? topo->rest[v] : mesh->vertices[v];
          double d = INFINITY;

          for (int a = 0; a < 4; a++)
            d = MIN (d, distance_to (curve[i][a], n[i][a], q));
          worst[i] = MAX (worst[i], d);
        }
    }
  g_test_message ("%d lip-curve vertices, off the neutral's curve %.3f px, off the "
                  "smile's %.3f px (IOD %.0f px)", n_curve, worst[0], worst[1], iod);
  g_assert_cmpint (n_curve, >=, 40);
  g_assert_cmpfloat (worst[0], <, 0.01);
  g_assert_cmpfloat (worst[1], <, 0.5);
}

/* Whether @a @b is an edge of @topo. */
static gboolean
is_edge (const CreaseTopology *topo, int a, int b)
{
  for (int t = 0; t < topo->n_triangles; t++)
    for (int k = 0; k < 3; k++)
      {
        int u = topo->triangles[3 * t + k], v = topo->triangles[3 * t + (k + 1) % 3];

        if ((u == a && v == b) || (u == b && v == a))
          return TRUE;
      }
  return FALSE;
}

typedef struct {
  int vertex;
  double along;   /* the index of its nearest sample along the ring */
} RingVertex;

static int
by_along (gconstpointer a, gconstpointer b)
{
  double d = ((const RingVertex *) a)->along - ((const RingVertex *) b)->along;

  return (d > 0) - (d < 0);
}

/* The inner lip's ring is a ring of mesh edges (doc/algorithm.md §3), on 002's and on
 * 092's closed mouth, whose plain Delaunay triangulation has triangles from the lips'
 * edges across the gap between the inner lips: its landmarks 60..67 and, between them,
 * vertices on the curve through them (found here on an independent sampling of that
 * curve), each joined to the next along the ring by an edge. */
static void
test_inner_ring (void)
{
  const char *faces[] = { "neutral/002.pts", "neutral/092.pts" };

  for (guint f = 0; f < G_N_ELEMENTS (faces); f++)
    {
      g_autoptr (CreaseLandmarks) tn = load_face (faces[f]);
      g_autoptr (GError) error = NULL;
      g_autoptr (CreaseTopology) topo = crease_topology_build (tn, 1350, 1350, &error);
      g_autoptr (GArray) ring = g_array_new (FALSE, FALSE, sizeof (RingVertex));
      static CreasePoint curve[4][N_ARC_SAMPLES];
      int n[4], missing = 0, n_chain = 0;

      g_assert_no_error (error);
      sample_lips (tn, curve, n);
      for (int v = 0; v < topo->n_vertices; v++)
        {
          RingVertex r = { v, 0 };
          double best = INFINITY;

          if (!(v >= 60 && v < 68) && topo->kind[v] != CREASE_VERTEX_CURVE)
            continue;
          for (int a = 2; a < 4; a++)
            for (int i = 0; i < n[a]; i++)
              {
                double d = hypot (curve[a][i].x - topo->rest[v].x,
                                  curve[a][i].y - topo->rest[v].y);

                if (d < best)
                  best = d, r.along = (a - 2) * N_ARC_SAMPLES + i;
              }
          if (v >= 60 && v < 68)
            r.along = v < 64 ? (v - 60) * 400 : N_ARC_SAMPLES + (v - 64) * 400;
          else if (distance_to (curve[2], n[2], topo->rest[v]) > 0.01
                   && distance_to (curve[3], n[3], topo->rest[v]) > 0.01)
            continue;
          else
            n_chain++;
          g_array_append_val (ring, r);
        }
      g_array_sort (ring, by_along);
      for (guint i = 0; i < ring->len; i++)
        missing += !is_edge (topo, g_array_index (ring, RingVertex, i).vertex,
                             g_array_index (ring, RingVertex, (i + 1) % ring->len).vertex);
      g_test_message ("%s: %d vertices on the inner lips' curves between the landmarks, "
                      "%d of the ring's %u edges missing", faces[f], n_chain, missing,
                      ring->len);
      g_assert_cmpint (n_chain, >=, 16);
      g_assert_cmpint (missing, ==, 0);
    }
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/lip-line/turning", test_turning);
  g_test_add_func ("/lip-line/warps", test_warps);
  g_test_add_func ("/lip-line/boxes", test_boxes);
  g_test_add_func ("/lip-line/curve-vertices", test_curve_vertices);
  g_test_add_func ("/lip-line/inner-ring", test_inner_ring);
  return g_test_run ();
}
