/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests for the warp map (triangle rasterisation) and bilinear / nearest resampling. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-mesh-private.h"
#include "crease-warp.h"
#include "test-util.h"

/* ---- helpers ---- */

/* 68 landmarks at integer pixel centres on a grid (so that vertices and edges pass
 * through pixel centres), the eyes in one row. */
static CreaseLandmarks *
grid_face (int w, int h)
{
  CreaseLandmarks *l = crease_landmarks_new (CREASE_N_IBUG);

  for (int i = 0; i < CREASE_N_IBUG; i++)
    {
      l->points[i].x = round (0.15 * w + (i % 12) * 0.065 * w);
      l->points[i].y = round (0.2 * h + (i / 12) * 0.11 * h);
    }
  return l;
}

static CreaseTopology *
grid_topology (int w, int h, CreaseLandmarks **tn_out)
{
  CreaseLandmarks *tn = grid_face (w, h);
  g_autoptr (GError) error = NULL;
  CreaseTopology *topo = crease_topology_build (tn, w, h, &error);

  g_assert_no_error (error);
  if (tn_out)
    *tn_out = tn;
  else
    crease_landmarks_free (tn);
  return topo;
}

static CreaseMesh *
rest_mesh (const CreaseTopology *topo)
{
  CreaseMesh *m = g_new0 (CreaseMesh, 1);

  m->n_vertices = topo->n_vertices;
  m->vertices = g_memdup2 (topo->rest, sizeof (CreasePoint) * topo->n_vertices);
  return m;
}

static void
assert_covered_once (const CreaseTopology *topo, const CreaseMesh *dst, int w, int h)
{
  guint8 *count = crease_warp_coverage (topo, dst, w, h);

  for (int i = 0; i < w * h; i++)
    if (count[i] != 1)
      g_error ("pixel (%d, %d) covered %d times", i % w, i / w, count[i]);
  g_free (count);
}

/* ---- the map ---- */

static void
test_identity (void)
{
  int w = 97, h = 83;
  CreaseTopology *topo = grid_topology (w, h, NULL);
  CreaseMesh *mesh = rest_mesh (topo);
  CreaseWarpMap *map = crease_warp_map_new (topo, mesh, mesh, w, h);
  CreaseImage *image = crease_image_new (w, h, 3), *out;
  GRand *rand = g_rand_new_with_seed (5);

  g_assert_cmpint (map->width, ==, w);
  g_assert_cmpint (map->height, ==, h);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        g_assert_cmpfloat_with_epsilon (map->sx[y * w + x], x, 1e-4);
        g_assert_cmpfloat_with_epsilon (map->sy[y * w + x], y, 1e-4);
      }
  for (gsize i = 0; i < crease_image_n_pixels (image) * 3; i++)
    image->data[i] = (float) g_rand_double_range (rand, 0, 255);
  out = crease_warp_image (image, map);
  g_assert_cmpint (out->channels, ==, 3);
  for (gsize i = 0; i < crease_image_n_pixels (image) * 3; i++)
    g_assert_cmpfloat_with_epsilon (out->data[i], image->data[i], 1e-2);
  crease_image_unref (out);
  crease_image_unref (image);
  g_rand_free (rand);
  crease_warp_map_free (map);
  crease_mesh_free (mesh);
  crease_topology_free (topo);
}

/* src = A(dst) vertex by vertex: the map must be A itself at every pixel. */
static void
test_affine (void)
{
  const double m[6] = { 0.83, -0.27, 41.5, 0.19, 1.21, -7.25 };
  int w = 120, h = 90;
  CreaseTopology *topo = grid_topology (w, h, NULL);
  CreaseMesh *dst = rest_mesh (topo), *src = rest_mesh (topo);
  CreaseWarpMap *map;

  for (int v = 0; v < src->n_vertices; v++)
    {
      const CreasePoint *p = &dst->vertices[v];
      src->vertices[v].x = m[0] * p->x + m[1] * p->y + m[2];
      src->vertices[v].y = m[3] * p->x + m[4] * p->y + m[5];
    }
  map = crease_warp_map_new (topo, src, dst, w, h);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        g_assert_cmpfloat_with_epsilon (map->sx[y * w + x], m[0] * x + m[1] * y + m[2], 1e-3);
        g_assert_cmpfloat_with_epsilon (map->sy[y * w + x], m[3] * x + m[4] * y + m[5], 1e-3);
      }
  crease_warp_map_free (map);
  crease_mesh_free (src);
  crease_mesh_free (dst);
  crease_topology_free (topo);
}

/* Inside one triangle the map is that triangle's barycentric interpolation: checked at
 * each pixel against an independent barycentric computation for a non-affine pair. */
static void
test_barycentric (void)
{
  int w = 80, h = 60;
  CreaseTopology *topo = grid_topology (w, h, NULL);
  CreaseMesh *dst = rest_mesh (topo), *src = rest_mesh (topo);
  CreaseWarpMap *map;
  int checked = 0;

  for (int v = 0; v < src->n_vertices; v++)
    {
      src->vertices[v].x += 3 * sin (v * 0.7);
      src->vertices[v].y += 2 * cos (v * 1.3);
    }
  map = crease_warp_map_new (topo, src, dst, w, h);
  for (int t = 0; t < topo->n_triangles; t++)
    {
      const int *v = topo->triangles + 3 * t;
      const CreasePoint *a = &dst->vertices[v[0]], *b = &dst->vertices[v[1]], *c = &dst->vertices[v[2]];
      double det = (b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x);

      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          {
            double l1 = ((x - a->x) * (c->y - a->y) - (y - a->y) * (c->x - a->x)) / det;
            double l2 = ((b->x - a->x) * (y - a->y) - (b->y - a->y) * (x - a->x)) / det;
            double l0 = 1 - l1 - l2;
            double want_x, want_y;

            /* Strictly inside only: on an edge either neighbour may own the pixel. */
            if (l0 < 1e-6 || l1 < 1e-6 || l2 < 1e-6)
              continue;
            want_x = l0 * src->vertices[v[0]].x + l1 * src->vertices[v[1]].x + l2 * src->vertices[v[2]].x;
            want_y = l0 * src->vertices[v[0]].y + l1 * src->vertices[v[1]].y + l2 * src->vertices[v[2]].y;
            g_assert_cmpfloat_with_epsilon (map->sx[y * w + x], want_x, 1e-3);
            g_assert_cmpfloat_with_epsilon (map->sy[y * w + x], want_y, 1e-3);
            checked++;
          }
    }
  g_assert_cmpint (checked, >, w * h / 2);
  crease_warp_map_free (map);
  crease_mesh_free (src);
  crease_mesh_free (dst);
  crease_topology_free (topo);
}

/* Exactly once, with every vertex on a pixel centre (ties on every edge and vertex) and
 * on deformed placements of the same topology. */
static void
test_coverage (void)
{
  int w = 131, h = 101;
  CreaseLandmarks *tn, *moved;
  CreaseTopology *topo = grid_topology (w, h, &tn);
  CreaseMesh *mesh = rest_mesh (topo);
  g_autoptr (GError) error = NULL;
  int rounded_ok = 0;

  assert_covered_once (topo, mesh, w, h);
  /* Round every vertex to a pixel centre or a half pixel, keeping it only if nothing
   * folds: ties everywhere. */
  for (int step = 1; step <= 2; step++)
    {
      CreaseMesh *r = crease_mesh_copy (mesh);
      for (int v = 0; v < r->n_vertices; v++)
        {
          r->vertices[v].x = round (r->vertices[v].x * step) / step;
          r->vertices[v].y = round (r->vertices[v].y * step) / step;
        }
      if (crease_mesh_check (topo, r, "rounded", NULL, NULL))
        {
          assert_covered_once (topo, r, w, h);
          rounded_ok++;
        }
      crease_mesh_free (r);
    }
  g_assert_cmpint (rounded_ok, >=, 1);
  crease_mesh_free (mesh);

  /* Placed with moved landmarks (a result's mesh: the frame stays on the grid). */
  moved = crease_landmarks_copy (tn);
  for (int i = 0; i < moved->n; i++)
    {
      moved->points[i].x += 2 * sin (i);
      moved->points[i].y += 2 * cos (i);
    }
  mesh = crease_mesh_place (topo, moved, CREASE_MESH_TARGET_GRID, "test", &error);
  g_assert_no_error (error);
  assert_covered_once (topo, mesh, w, h);
  crease_mesh_free (mesh);
  crease_landmarks_free (moved);
  crease_landmarks_free (tn);
  crease_topology_free (topo);
}

/* Folded dst triangles cover nothing; pixels no triangle covers get NAN. */
static void
test_uncovered (void)
{
  int w = 90, h = 70;
  CreaseTopology *topo = grid_topology (w, h, NULL);
  CreaseMesh *mesh = rest_mesh (topo);
  CreaseWarpMap *map;
  int nan = 0;

  /* Shrink the mesh to half size: the outer part of the grid is not covered. */
  for (int v = 0; v < mesh->n_vertices; v++)
    {
      mesh->vertices[v].x *= 0.5;
      mesh->vertices[v].y *= 0.5;
    }
  map = crease_warp_map_new (topo, mesh, mesh, w, h);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gboolean inside = x <= (w - 1) * 0.5 && y <= (h - 1) * 0.5;
        gboolean is_nan = isnan (map->sx[y * w + x]);
        g_assert_cmpint (inside, ==, !is_nan);
        g_assert_cmpint (is_nan, ==, isnan (map->sy[y * w + x]));
        nan += is_nan;
      }
  g_assert_cmpint (nan, >, 0);
  crease_warp_map_free (map);
  crease_mesh_free (mesh);
  crease_topology_free (topo);
}

/* Updating a map and resampling into a used image give what fresh ones give, uncovered
 * pixels included (0 in the image, NAN in the map), whatever the buffers held before. */
static void
test_in_place (void)
{
  int w = 90, h = 70;
  CreaseTopology *topo = grid_topology (w, h, NULL);
  CreaseMesh *rest = rest_mesh (topo), *half = rest_mesh (topo);
  CreaseImage *src = crease_image_new (w, h, 3), *fresh, *used = crease_image_new (w, h, 3);
  CreaseWarpMap *map = crease_warp_map_new (topo, rest, rest, w, h), *expected;
  gsize n = (gsize) w * h;

  for (int v = 0; v < half->n_vertices; v++)
    {
      half->vertices[v].x *= 0.5;
      half->vertices[v].y *= 0.5;
    }
  for (gsize i = 0; i < 3 * n; i++)
    {
      src->data[i] = (float) (i % 251);
      used->data[i] = -7.0f;
    }
  crease_warp_map_update (map, topo, half, half);
  expected = crease_warp_map_new (topo, half, half, w, h);
  for (gsize i = 0; i < n; i++)
    {
      g_assert_cmpint (isnan (map->sx[i]), ==, isnan (expected->sx[i]));
      if (!isnan (expected->sx[i]))
        {
          g_assert_cmpfloat (map->sx[i], ==, expected->sx[i]);
          g_assert_cmpfloat (map->sy[i], ==, expected->sy[i]);
        }
    }
  fresh = crease_warp_image (src, expected);
  crease_warp_image_into (src, map, used);
  g_assert_cmpmem (used->data, 3 * n * sizeof (float), fresh->data, 3 * n * sizeof (float));
  g_assert_cmpfloat (used->data[n - 1], ==, 0.0f);
  crease_image_unref (fresh);
  crease_image_unref (used);
  crease_image_unref (src);
  crease_warp_map_free (expected);
  crease_warp_map_free (map);
  crease_mesh_free (half);
  crease_mesh_free (rest);
  crease_topology_free (topo);
}

/* Three maps filled in one rasterisation equal three filled one by one. */
static void
test_maps_together (void)
{
  int w = 90, h = 70;
  CreaseTopology *topo = grid_topology (w, h, NULL);
  CreaseMesh *dst = rest_mesh (topo), *src[3];
  CreaseWarpMap *together[3], *alone;
  gsize n = (gsize) w * h;

  for (int k = 0; k < 3; k++)
    {
      src[k] = rest_mesh (topo);
      for (int v = 0; v < src[k]->n_vertices; v++)
        {
          src[k]->vertices[v].x = src[k]->vertices[v].x * (0.9 + 0.05 * k) + 3 * k;
          src[k]->vertices[v].y += 0.02 * k * src[k]->vertices[v].x;
        }
      together[k] = crease_warp_map_alloc (w, h);
    }
  for (int v = 0; v < dst->n_vertices; v++)
    dst->vertices[v].x *= 0.8;
  crease_warp_maps_update (together, (const CreaseMesh *const *) src, 3, topo, dst);
  for (int k = 0; k < 3; k++)
    {
      alone = crease_warp_map_new (topo, src[k], dst, w, h);
      for (gsize i = 0; i < n; i++)
        {
          g_assert_cmpint (isnan (alone->sx[i]), ==, isnan (together[k]->sx[i]));
          if (!isnan (alone->sx[i]))
            {
              g_assert_cmpfloat (alone->sx[i], ==, together[k]->sx[i]);
              g_assert_cmpfloat (alone->sy[i], ==, together[k]->sy[i]);
            }
        }
      crease_warp_map_free (alone);
      crease_warp_map_free (together[k]);
      crease_mesh_free (src[k]);
    }
  crease_mesh_free (dst);
  crease_topology_free (topo);
}

/* Maps filled each on its own rectangle (one the whole grid) hold the whole maps' values
 * there, to the bit, and outside it what they held before. */
static void
test_maps_in_areas (void)
{
  int w = 90, h = 70;
  CreaseTopology *topo = grid_topology (w, h, NULL);
  CreaseMesh *dst = rest_mesh (topo), *src[3];
  CreaseWarpMap *part[3], *whole[3];
  const CreaseRect boxes[] = { { 0, 0, 90, 70 }, { 11, 7, 40, 33 }, { 50, 30, 40, 40 } };
  const CreaseRect *areas[] = { NULL, &boxes[1], &boxes[2] };

  for (int k = 0; k < 3; k++)
    {
      src[k] = rest_mesh (topo);
      for (int v = 0; v < src[k]->n_vertices; v++)
        {
          src[k]->vertices[v].x = src[k]->vertices[v].x * (0.9 + 0.05 * k) + 3 * k;
          src[k]->vertices[v].y += 0.02 * k * src[k]->vertices[v].x;
        }
      part[k] = crease_warp_map_alloc (w, h);
      for (gsize i = 0; i < (gsize) w * h; i++)
        part[k]->sx[i] = part[k]->sy[i] = -7.0f;
      whole[k] = crease_warp_map_alloc (w, h);
    }
  for (int v = 0; v < dst->n_vertices; v++)
    dst->vertices[v].x *= 0.8;
  crease_warp_maps_update_in (part, (const CreaseMesh *const *) src, 3, topo, dst, areas);
  crease_warp_maps_update (whole, (const CreaseMesh *const *) src, 3, topo, dst);
  for (int k = 0; k < 3; k++)
    {
      const CreaseRect *b = &boxes[k];

      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          {
            gsize i = (gsize) y * w + x;
            gboolean in = x >= b->x && x < b->x + b->width && y >= b->y && y < b->y + b->height;

            if (in)
              {
                g_assert_cmpmem (&part[k]->sx[i], sizeof (float), &whole[k]->sx[i], sizeof (float));
                g_assert_cmpmem (&part[k]->sy[i], sizeof (float), &whole[k]->sy[i], sizeof (float));
              }
            else
              {
                g_assert_cmpfloat (part[k]->sx[i], ==, -7.0f);
                g_assert_cmpfloat (part[k]->sy[i], ==, -7.0f);
              }
          }
      crease_warp_map_free (part[k]);
      crease_warp_map_free (whole[k]);
      crease_mesh_free (src[k]);
    }
  crease_mesh_free (dst);
  crease_topology_free (topo);
}

/* ---- resampling, on hand-made maps ---- */

static CreaseWarpMap *
manual_map (int w, int h)
{
  CreaseWarpMap *map = g_new0 (CreaseWarpMap, 1);

  map->width = w;
  map->height = h;
  map->sx = g_new0 (float, w * h);
  map->sy = g_new0 (float, w * h);
  return map;
}

static void
test_bilinear (void)
{
  CreaseImage *src = crease_image_new (4, 3, 3), *out;
  CreaseWarpMap *map = manual_map (5, 1);
  const float xs[5] = { 1.25f, 2.5f, -3.0f, 9.0f, NAN };
  const float ys[5] = { 0.5f, 1.75f, 1.0f, 2.0f, 0.0f };

  /* Channel c, pixel (x, y) = 100 c + 10 y + x: bilinear reproduces it exactly inside;
   * outside, the position is clamped to the border first. */
  for (int c = 0; c < 3; c++)
    for (int y = 0; y < 3; y++)
      for (int x = 0; x < 4; x++)
        src->data[c * 12 + y * 4 + x] = 100 * c + 10 * y + x;
  for (int i = 0; i < 5; i++)
    {
      map->sx[i] = xs[i];
      map->sy[i] = ys[i];
    }
  out = crease_warp_image (src, map);
  for (int c = 0; c < 3; c++)
    {
      g_assert_cmpfloat_with_epsilon (out->data[c * 5 + 0], 100 * c + 5 + 1.25, 1e-4);
      g_assert_cmpfloat_with_epsilon (out->data[c * 5 + 1], 100 * c + 17.5 + 2.5, 1e-4);
      g_assert_cmpfloat_with_epsilon (out->data[c * 5 + 2], 100 * c + 10 + 0, 1e-4);
      g_assert_cmpfloat_with_epsilon (out->data[c * 5 + 3], 100 * c + 20 + 3, 1e-4);
      g_assert_cmpfloat (out->data[c * 5 + 4], ==, 0);
    }
  /* A non-linear image: the four-neighbour formula by hand. */
  src->data[1 * 4 + 1] = 50;   /* channel 0, (1, 1) */
  crease_image_unref (out);
  map->sx[0] = 0.25f;
  map->sy[0] = 0.5f;
  out = crease_warp_image (src, map);
  {
    double top = 0 * 0.75 + 1 * 0.25, bottom = 10 * 0.75 + 50 * 0.25;
    g_assert_cmpfloat_with_epsilon (out->data[0], top * 0.5 + bottom * 0.5, 1e-4);
  }
  crease_image_unref (out);
  crease_image_unref (src);
  crease_warp_map_free (map);
}

static void
test_labels_nearest (void)
{
  CreaseLabels *src = crease_labels_new (3, 2), *out;
  CreaseWarpMap *map = manual_map (6, 1);
  const float xs[6] = { 0.4f, 0.6f, 1.49f, 2.2f, -7.0f, NAN };
  const float ys[6] = { 0.4f, 0.4f, 0.6f, 0.1f, 5.0f, 0.0f };
  const guint8 want[6] = { 1, 2, 5, 3, 4, 0 };

  for (int i = 0; i < 6; i++)
    src->data[i] = i + 1;    /* row 0: 1 2 3, row 1: 4 5 6 */
  for (int i = 0; i < 6; i++)
    {
      map->sx[i] = xs[i];
      map->sy[i] = ys[i];
    }
  out = crease_warp_labels (src, map);
  g_assert_cmpint (out->width, ==, 6);
  for (int i = 0; i < 6; i++)
    g_assert_cmpint (out->data[i], ==, want[i]);
  crease_labels_free (out);
  crease_labels_free (src);
  crease_warp_map_free (map);
}

/* Labels through a real deformation: only values of the label set come out. */
static void
test_labels_values (void)
{
  int w = 120, h = 90;
  CreaseTopology *topo = grid_topology (w, h, NULL);
  CreaseMesh *dst = rest_mesh (topo), *src = rest_mesh (topo);
  CreaseLabels *labels = crease_labels_new (w, h), *out;
  CreaseWarpMap *map;
  int seen[256] = { 0 };

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      labels->data[y * w + x] = ((x / 10 + y / 7) % 3) * 7 + (x > 60 ? 2 : 0);
  for (int v = 0; v < src->n_vertices; v++)
    {
      src->vertices[v].x = src->vertices[v].x * 0.97 + 1.3 * sin (v);
      src->vertices[v].y = src->vertices[v].y * 1.02 + 1.1 * cos (v);
    }
  map = crease_warp_map_new (topo, src, dst, w, h);
  out = crease_warp_labels (labels, map);
  for (int i = 0; i < w * h; i++)
    seen[out->data[i]]++;
  for (int v = 0; v < 256; v++)
    if (seen[v])
      g_assert_true (v == 0 || v == 2 || v == 7 || v == 9 || v == 14 || v == 16);
  g_assert_cmpint (seen[7] + seen[9], >, 0);
  crease_labels_free (out);
  crease_labels_free (labels);
  crease_warp_map_free (map);
  crease_mesh_free (src);
  crease_mesh_free (dst);
  crease_topology_free (topo);
}

/* ---- real faces ---- */

static double
ms_since (gint64 start)
{
  return (g_get_monotonic_time () - start) / 1000.0;
}

static CreaseLandmarks *
transferred_like (const CreaseLandmarks *tn, const CreaseLandmarks *sn,
                  const CreaseLandmarks *se)
{
  CreaseLandmarks *te = crease_landmarks_copy (tn);
  double s = 1.0;   /* similar face sizes: the expression's motion as it is */

  for (int i = 0; i < te->n; i++)
    {
      te->points[i].x += s * (se->points[i].x - sn->points[i].x);
      te->points[i].y += s * (se->points[i].y - sn->points[i].y);
    }
  return te;
}

static void
test_real_faces (void)
{
  CreaseLandmarks *tn = load_face ("neutral/002.pts");
  CreaseLandmarks *sn = load_face ("neutral/136.pts");
  CreaseLandmarks *se = load_face ("smiling/136.pts");
  CreaseLandmarks *te;
  g_autoptr (GError) error = NULL;
  CreaseTopology *topo;
  CreaseMesh *m_sn, *m_se, *m_te;
  CreaseWarpMap *map;
  CreaseImage *image, *out;
  gint64 start;
  double t_build, t_place, t_map, t_warp;
  const int w = 1350, h = 1350;

  start = g_get_monotonic_time ();
  topo = crease_topology_build (tn, w, h, &error);
  t_build = ms_since (start);
  g_assert_no_error (error);

  m_sn = crease_mesh_place (topo, sn, CREASE_MESH_TARGET_GRID, "source neutral", &error);
  g_assert_no_error (error);
  start = g_get_monotonic_time ();
  m_se = crease_mesh_place (topo, se, CREASE_MESH_TARGET_GRID, "source expression", &error);
  t_place = ms_since (start);
  g_assert_no_error (error);
  te = transferred_like (tn, sn, se);
  m_te = crease_mesh_place (topo, te, CREASE_MESH_TARGET_GRID, "target expression", &error);
  g_assert_no_error (error);

  assert_covered_once (topo, m_te, w, h);
  start = g_get_monotonic_time ();
  map = crease_warp_map_new (topo, m_se, m_te, w, h);
  t_map = ms_since (start);
  for (int i = 0; i < w * h; i++)
    {
      g_assert_false (isnan (map->sx[i]));
      g_assert_cmpfloat (map->sx[i], >=, -1e-3);
      g_assert_cmpfloat (map->sx[i], <=, w - 1 + 1e-3);
    }
  image = crease_image_new (w, h, 3);
  for (gsize i = 0; i < crease_image_n_pixels (image) * 3; i++)
    image->data[i] = (float) (i % 251);
  start = g_get_monotonic_time ();
  out = crease_warp_image (image, map);
  t_warp = ms_since (start);

  /* At this size map and warp run on two threads (split at the middle row / pixel):
   * the identity through the te mesh must still be exact everywhere. */
  {
    CreaseWarpMap *id = crease_warp_map_new (topo, m_te, m_te, w, h);
    CreaseImage *same = crease_warp_image (image, id);

    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++)
        {
          g_assert_cmpfloat_with_epsilon (id->sx[y * w + x], x, 1e-3);
          g_assert_cmpfloat_with_epsilon (id->sy[y * w + x], y, 1e-3);
        }
    for (gsize i = 0; i < crease_image_n_pixels (image) * 3; i++)
      g_assert_cmpfloat_with_epsilon (same->data[i], image->data[i], 0.5);
    crease_image_unref (same);
    crease_warp_map_free (id);
  }
  g_test_message ("1350 x 1350: topology %.1f ms (%d vertices, %d triangles), placement %.2f ms, "
                  "warp map %.1f ms, 3-channel warp %.1f ms", t_build, topo->n_vertices,
                  topo->n_triangles, t_place, t_map, t_warp);
  crease_image_unref (out);
  crease_image_unref (image);
  crease_warp_map_free (map);
  crease_mesh_free (m_sn);
  crease_mesh_free (m_se);
  crease_mesh_free (m_te);
  crease_topology_free (topo);
  crease_landmarks_free (te);
  crease_landmarks_free (tn);
  crease_landmarks_free (sn);
  crease_landmarks_free (se);
}

/* The bilinear warp as written before its lanes: the clamp, the two neighbours and their
 * weights, one pixel and one channel at a time. */
static float
plain_bilinear (const float *in, int w, int h, float x, float y)
{
  int x0, y0, dx, dy;
  float fx, fy, top, bottom;
  const float *p;

  if (isnan (x) || isnan (y))
    return 0.0f;
  x = CLAMP (x, 0.0f, (float) (w - 1));
  y = CLAMP (y, 0.0f, (float) (h - 1));
  x0 = (int) x;
  y0 = (int) y;
  fx = x - x0;
  fy = y - y0;
  dx = x0 < w - 1 ? 1 : 0;
  dy = y0 < h - 1 ? w : 0;
  p = in + (gsize) y0 * w + x0;
  top = p[0] + fx * (p[dx] - p[0]);
  bottom = p[dy] + fx * (p[dy + dx] - p[dy]);
  return top + fy * (bottom - top);
}

/* The warp's lanes (eight pixels at a time where the processor has AVX2, @lanes "8") and
 * its scalar loop ("4") against plain_bilinear(), to the bit: positions inside, on the
 * last row and column (whose right or lower neighbour is the pixel itself), clamped from
 * outside, -0, NaN next to valid ones, on a map whose width leaves a tail. */
static void
warp_lanes (const char *lanes)
{
  const int w = 29, h = 17, mw = 61, mh = 13;
  const float special[] = { 0.0f, -0.0f, w - 1, w - 1.5f, w - 1 - 1e-5f, -2.5f, 1e30f,
                            -INFINITY, INFINITY, NAN, h - 1, h - 1 - 1e-5f, 3.999999f };
  g_autoptr (GRand) rand = g_rand_new_with_seed (7);
  CreaseWarpMap *map = crease_warp_map_alloc (mw, mh);

  g_setenv ("CREASE_FOLDS_LANES", lanes, TRUE);
  for (int channels = 1; channels <= 3; channels += 2)
    {
      g_autoptr (CreaseImage) src = crease_image_new (w, h, channels);
      g_autoptr (CreaseImage) out = crease_image_new (mw, mh, channels);

      for (gsize i = 0; i < (gsize) w * h * channels; i++)
        src->data[i] = (float) g_rand_double_range (rand, -50.0, 300.0);
      for (int i = 0; i < mw * mh; i++)
        {
          int kind = g_rand_int_range (rand, 0, 4);

          map->sx[i] = kind == 0 ? special[g_rand_int_range (rand, 0, G_N_ELEMENTS (special))]
                                 : (float) g_rand_double_range (rand, -1.0, w + 1.0);
          map->sy[i] = kind == 1 ? special[g_rand_int_range (rand, 0, G_N_ELEMENTS (special))]
                                 : (float) g_rand_double_range (rand, -1.0, h + 1.0);
          /* Whole rows of eight inside, so that the lanes run. */
          if (i / mw % 3 == 0)
            {
              map->sx[i] = (float) g_rand_double_range (rand, 0.0, w - 1.01);
              map->sy[i] = (float) g_rand_double_range (rand, 0.0, h - 1.01);
            }
        }
      crease_warp_image_into (src, map, out);
      for (int c = 0; c < channels; c++)
        for (int i = 0; i < mw * mh; i++)
          {
            float want = plain_bilinear (crease_image_plane (src, c), w, h, map->sx[i], map->sy[i]);
            float got = crease_image_plane (out, c)[i];

            g_assert_true (memcmp (&got, &want, sizeof got) == 0);
          }
    }
  g_unsetenv ("CREASE_FOLDS_LANES");
  crease_warp_map_free (map);
}

static void
test_lanes (void)
{
  warp_lanes ("8");
}

static void
test_lanes_scalar (void)
{
  warp_lanes ("4");
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/warp/identity", test_identity);
  g_test_add_func ("/warp/affine", test_affine);
  g_test_add_func ("/warp/barycentric", test_barycentric);
  g_test_add_func ("/warp/coverage", test_coverage);
  g_test_add_func ("/warp/uncovered", test_uncovered);
  g_test_add_func ("/warp/in-place", test_in_place);
  g_test_add_func ("/warp/maps-together", test_maps_together);
  g_test_add_func ("/warp/maps-in-areas", test_maps_in_areas);
  g_test_add_func ("/warp/bilinear", test_bilinear);
  g_test_add_func ("/warp/lanes", test_lanes);
  g_test_add_func ("/warp/lanes-scalar", test_lanes_scalar);
  g_test_add_func ("/warp/labels-nearest", test_labels_nearest);
  g_test_add_func ("/warp/labels-values", test_labels_values);
  g_test_add_func ("/warp/real-faces", test_real_faces);
  return g_test_run ();
}
