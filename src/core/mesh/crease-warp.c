/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3 resampling: a per-pixel source position from the te mesh, then
 * bilinear/nearest. */
#include "config.h"

#include <math.h>
#include <string.h>

/* Eight pixels at a time where the processor has AVX2, chosen at run time; the build's
 * own target stays the baseline. */
#if defined(__x86_64__) && defined(__GNUC__)
#define WARP_AVX2 1
#include <immintrin.h>
#endif

#include "crease-mesh-private.h"
#include "crease-parallel.h"
#include "crease-warp.h"

/* Fixed-point vertices, at most 2^29 in magnitude so that every edge function below
 * fits a gint64 exactly. */
#define FIXED_LIMIT ((double) (1 << 29))
#define MAX_SUBPIXEL (1 << 16)

typedef struct {
  gint64 x[3], y[3];
  gint64 scale;
  int width, height;
  int row_lo, row_hi;     /* the rows this pass fills */
  int col_lo, col_hi;     /* and its columns */
} Raster;

typedef struct Sink Sink;
struct Sink {
  float *sx, *sy;       /* the map being filled, or NULL */
  guint8 *count;        /* the coverage being counted, or NULL */
  /* source position = s0 + m (p - d0) over the triangle */
  double d0x, d0y, s0x, s0y, mxx, mxy, myx, myy;
  int x0, y0, x1, y1;   /* the part of the grid this map is filled on, inclusive */
  Sink *next;           /* the next map filled from the same dst triangle */
};

static gint64
floor_div (gint64 a, gint64 b)
{
  gint64 q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

static gint64
ceil_div (gint64 a, gint64 b)
{
  gint64 q = a / b;
  return (a % b != 0 && ((a < 0) == (b < 0))) ? q + 1 : q;
}

/* A pixel centre exactly on an edge is decided as if moved by (sx t, sy t²), t -> 0+,
 * with (sx, sy) pointing into the image (+1, or -1 on the last column / row). The same
 * point goes to exactly one of the triangles sharing the edge or vertex, and the image
 * border, on the hull of every mesh, is covered on all four sides. */
static gboolean
tie_inside (gint64 dx, gint64 dy, int sx, int sy)
{
  return dy != 0 ? -dy * sx > 0 : dx * sy > 0;
}

/* Narrows [*lo, *hi] to the x with E(x) = e0 - dy * scale * x > 0 (>= 0 on a tie that
 * counts as inside). */
static void
clip_span (gint64 e0, gint64 dx, gint64 dy, gint64 scale, int sy, gint64 *lo, gint64 *hi)
{
  gboolean ties = tie_inside (dx, dy, 1, sy);
  gint64 k = -dy * scale;

  if (k == 0)
    {
      if (!(e0 > 0 || (e0 == 0 && ties)))
        *hi = *lo - 1;
    }
  else if (k > 0)
    *lo = MAX (*lo, ties ? ceil_div (-e0, k) : floor_div (-e0, k) + 1);
  else
    *hi = MIN (*hi, ties ? floor_div (e0, -k) : ceil_div (e0, -k) - 1);
}

static gboolean
inside_last_column (const Raster *r, gint64 py, int sy)
{
  gint64 px = (gint64) (r->width - 1) * r->scale;

  for (int k = 0; k < 3; k++)
    {
      int a = k, b = (k + 1) % 3;
      gint64 dx = r->x[b] - r->x[a], dy = r->y[b] - r->y[a];
      gint64 e = dx * (py - r->y[a]) - dy * (px - r->x[a]);

      if (!(e > 0 || (e == 0 && tie_inside (dx, dy, -1, sy))))
        return FALSE;
    }
  return TRUE;
}

static void
emit_one (const Sink *sink, gsize row, int x0, int x1, int y)
{
  if (sink->count)
    for (int x = x0; x <= x1; x++)
      sink->count[row + x]++;
  if (sink->sx)
    {
      double ry = y - sink->d0y;
      double bx = sink->s0x + sink->mxy * ry, by = sink->s0y + sink->myy * ry;

      for (int x = x0; x <= x1; x++)
        {
          double rx = x - sink->d0x;
          sink->sx[row + x] = (float) (bx + sink->mxx * rx);
          sink->sy[row + x] = (float) (by + sink->myx * rx);
        }
    }
}

static void
emit (const Raster *r, const Sink *sink, int x0, int x1, int y)
{
  x0 = MAX (x0, r->col_lo);
  x1 = MIN (x1, r->col_hi);
  if (x0 > x1)
    return;
  for (; sink; sink = sink->next)
    if (y >= sink->y0 && y <= sink->y1 && MAX (x0, sink->x0) <= MIN (x1, sink->x1))
      emit_one (sink, (gsize) y * r->width, MAX (x0, sink->x0), MIN (x1, sink->x1), y);
}

/* One edge's bound on the x of a row, stepped from row to row without a division:
 * floor ((n + c) / m) + d kept as quotient q and remainder rem. A horizontal edge bounds
 * no x; it only decides whole rows, by the sign of e0. */
typedef struct {
  int side;                /* +1 lower bound, -1 upper bound, 0 horizontal */
  gboolean ties;
  /* q and rem kept apart: side by side, GCC pairs their updates into one vector op
   * whose load stalls on the two scalar stores of the previous row. */
  gint64 q, m, rem, step_q, step_rem;
  int d;
  gint64 e0, e0_step;      /* horizontal edges */
} EdgeStepper;

static void
edge_init (EdgeStepper *e, const Raster *r, int k, gint64 y)
{
  int a = k, b = (k + 1) % 3;
  gint64 dx = r->x[b] - r->x[a], dy = r->y[b] - r->y[a];
  gint64 e0 = dx * (y * r->scale - r->y[a]) + dy * r->x[a];
  gint64 kx = -dy * r->scale, n, step, c;

  e->ties = tie_inside (dx, dy, 1, 1);
  if (kx == 0)
    {
      e->side = 0;
      e->e0 = e0;
      e->e0_step = dx * r->scale;
      return;
    }
  if (kx > 0)
    {
      e->side = 1;
      e->m = kx;
      n = -e0;
      step = -dx * r->scale;
      c = e->ties ? e->m - 1 : 0;
      e->d = e->ties ? 0 : 1;
    }
  else
    {
      e->side = -1;
      e->m = -kx;
      n = e0;
      step = dx * r->scale;
      c = e->ties ? 0 : e->m - 1;
      e->d = e->ties ? 0 : -1;
    }
  e->q = floor_div (n + c, e->m);
  e->rem = n + c - e->q * e->m;
  e->step_q = floor_div (step, e->m);
  e->step_rem = step - e->step_q * e->m;
}

static void
edge_clip (const EdgeStepper *e, gint64 *lo, gint64 *hi)
{
  if (e->side > 0)
    *lo = MAX (*lo, e->q + e->d);
  else if (e->side < 0)
    *hi = MIN (*hi, e->q + e->d);
  else if (!(e->e0 > 0 || (e->e0 == 0 && e->ties)))
    *hi = *lo - 1;
}

static void
edge_next_row (EdgeStepper *e)
{
  if (e->side == 0)
    {
      e->e0 += e->e0_step;
      return;
    }
  e->q += e->step_q;
  e->rem += e->step_rem;
  if (e->rem >= e->m)
    {
      e->q++;
      e->rem -= e->m;
    }
}

/* The last row, where ties are decided pointing up: by direct division. */
static void
raster_last_row (const Raster *r, const Sink *sink, gint64 x_lo, gint64 x_hi)
{
  gint64 y = r->height - 1, py = y * r->scale, lo = x_lo, hi = MIN (x_hi, r->width - 2);

  for (int k = 0; k < 3 && lo <= hi; k++)
    {
      int a = k, b = (k + 1) % 3;
      gint64 dx = r->x[b] - r->x[a], dy = r->y[b] - r->y[a];
      gint64 e0 = dx * (py - r->y[a]) + dy * r->x[a];

      clip_span (e0, dx, dy, r->scale, -1, &lo, &hi);
    }
  if (lo <= hi)
    emit (r, sink, (int) lo, (int) hi, (int) y);
  if (x_hi == r->width - 1 && inside_last_column (r, py, -1))
    emit (r, sink, r->width - 1, r->width - 1, (int) y);
}

/* Every pixel centre (x, y) of the grid inside the (positive) fixed-point triangle, row
 * by row: each row's span is where all three edge functions are positive (or zero on an
 * edge whose ties count as inside), from exact integer bounds. */
static void
raster_triangle (const Raster *r, const Sink *sink)
{
  gint64 min_x = MIN (r->x[0], MIN (r->x[1], r->x[2]));
  gint64 max_x = MAX (r->x[0], MAX (r->x[1], r->x[2]));
  gint64 min_y = MIN (r->y[0], MIN (r->y[1], r->y[2]));
  gint64 max_y = MAX (r->y[0], MAX (r->y[1], r->y[2]));
  gint64 y_lo = MAX (r->row_lo, ceil_div (min_y, r->scale));
  gint64 y_hi = MIN (r->row_hi, floor_div (max_y, r->scale));
  gint64 x_lo = MAX (0, ceil_div (min_x, r->scale));
  gint64 x_hi = MIN (r->width - 1, floor_div (max_x, r->scale));
  gint64 y_end = MIN (y_hi, r->height - 2);
  EdgeStepper edges[3];

  if (x_lo > x_hi || x_hi < r->col_lo || x_lo > r->col_hi || y_lo > y_hi)
    return;
  if (y_lo <= y_end)
    for (int k = 0; k < 3; k++)
      edge_init (&edges[k], r, k, y_lo);
  for (gint64 y = y_lo; y <= y_end; y++)
    {
      gint64 lo = x_lo, hi = MIN (x_hi, r->width - 2);

      for (int k = 0; k < 3; k++)
        {
          edge_clip (&edges[k], &lo, &hi);
          edge_next_row (&edges[k]);
        }
      if (lo <= hi)
        emit (r, sink, (int) lo, (int) hi, (int) y);
      if (x_hi == r->width - 1 && inside_last_column (r, y * r->scale, 1))
        emit (r, sink, r->width - 1, r->width - 1, (int) y);
    }
  if (y_hi == r->height - 1 && y_lo <= y_hi)
    raster_last_row (r, sink, x_lo, x_hi);
}

static gint64
subpixel_scale (const CreaseMesh *dst, int width, int height)
{
  double extent = MAX (width, height);
  gint64 scale = MAX_SUBPIXEL;

  for (int v = 0; v < dst->n_vertices; v++)
    if (isfinite (dst->vertices[v].x) && isfinite (dst->vertices[v].y))
      extent = MAX (extent, MAX (fabs (dst->vertices[v].x), fabs (dst->vertices[v].y)));
  while (scale > 1 && (extent + 1) * scale > FIXED_LIMIT)
    scale /= 2;
  return scale;
}

/* The affine map of triangle t from its dst to its src position; FALSE where the dst
 * triangle is folded or degenerate (it then covers nothing). */
static gboolean
triangle_map (const CreasePoint *d[3], const CreasePoint *s[3], Sink *sink)
{
  double e1x = d[1]->x - d[0]->x, e1y = d[1]->y - d[0]->y;
  double e2x = d[2]->x - d[0]->x, e2y = d[2]->y - d[0]->y;
  double f1x = s[1]->x - s[0]->x, f1y = s[1]->y - s[0]->y;
  double f2x = s[2]->x - s[0]->x, f2y = s[2]->y - s[0]->y;
  double det = e1x * e2y - e1y * e2x;

  if (!(det > 0) || !isfinite (det))
    return FALSE;
  sink->d0x = d[0]->x;
  sink->d0y = d[0]->y;
  sink->s0x = s[0]->x;
  sink->s0y = s[0]->y;
  sink->mxx = (e2y * f1x - e1y * f2x) / det;
  sink->mxy = (e1x * f2x - e2x * f1x) / det;
  sink->myx = (e2y * f1y - e1y * f2y) / det;
  sink->myy = (e1x * f2y - e2x * f1y) / det;
  return TRUE;
}

static gboolean
to_fixed (const CreasePoint *d[3], Raster *r)
{
  for (int k = 0; k < 3; k++)
    {
      double x = d[k]->x * r->scale, y = d[k]->y * r->scale;

      if (!(fabs (x) < FIXED_LIMIT) || !(fabs (y) < FIXED_LIMIT))
        return FALSE;
      r->x[k] = llround (x);
      r->y[k] = llround (y);
    }
  /* Positive on the grid too, or the triangle is left out. */
  return (r->x[1] - r->x[0]) * (r->y[2] - r->y[0])
         - (r->y[1] - r->y[0]) * (r->x[2] - r->x[0]) > 0;
}

/* Rasterises every dst triangle once, filling one map per source mesh (@srcs[i] into
 * @sinks[i], chained by next): the three photos share the te mesh, so they share
 * its rasterisation. */
static void
rasterise (const CreaseTopology *topology, const CreaseMesh *const *srcs, int n_src,
           const CreaseMesh *dst, int width, int height, const CreaseRect *part,
           Sink *sinks)
{
  Raster r = { .scale = subpixel_scale (dst, width, height), .width = width,
               .height = height, .row_lo = part->y, .row_hi = part->y + part->height - 1,
               .col_lo = part->x, .col_hi = part->x + part->width - 1 };

  for (int t = 0; t < topology->n_triangles; t++)
    {
      const int *v = topology->triangles + 3 * t;
      const CreasePoint *d[3] = { &dst->vertices[v[0]], &dst->vertices[v[1]],
                                  &dst->vertices[v[2]] };
      gboolean covers = TRUE;

      if (!to_fixed (d, &r))
        continue;
      for (int i = 0; i < n_src && covers; i++)
        {
          const CreasePoint *sv[3] = { &srcs[i]->vertices[v[0]], &srcs[i]->vertices[v[1]],
                                       &srcs[i]->vertices[v[2]] };
          covers = triangle_map (d, sv, &sinks[i]);
        }
      if (covers)
        raster_triangle (&r, sinks);
    }
}

/* More threads pay on large grids: on 1350 x 1350, six alternating runs on a shared
 * 2-core machine, best of 7 each, map 21-33 ms on one thread against 13-17 on two, and
 * 3-channel warp 15-23 against 13-15. (Labels are cheap enough on one.) The rows are cut
 * into crease_parallel_chunks() bands. */

#define MAX_MAPS 3

typedef struct {
  const CreaseTopology *topology;
  const CreaseMesh *const *srcs;
  const CreaseMesh *dst;
  CreaseWarpMap *const *maps;
  int n_maps;
  CreaseRect part;
  CreaseRect areas[MAX_MAPS];
  Sink sinks[MAX_MAPS];
} MapJob;

/* The pixels of job->part (whole rows, or a rectangle) of the maps: NAN, then every
 * triangle's pixels there. Each job writes only its rows, so the bands run side by side
 * without sharing a pixel. */
static void
map_rows (guint index, guint n, gpointer data)
{
  MapJob *job = (MapJob *) data + index;
  const CreaseWarpMap *first = job->maps[0];
  const CreaseRect *part = &job->part;

  for (int m = 0; m < job->n_maps; m++)
    {
      const CreaseRect *a = &job->areas[m];
      int x0 = MAX (part->x, a->x), x1 = MIN (part->x + part->width, a->x + a->width);
      int y0 = MAX (part->y, a->y), y1 = MIN (part->y + part->height, a->y + a->height);

      for (int y = y0; y < y1; y++)
        for (gsize i = (gsize) y * first->width + x0; i < (gsize) y * first->width + x1; i++)
          job->maps[m]->sx[i] = job->maps[m]->sy[i] = NAN;
      job->sinks[m].x0 = a->x;
      job->sinks[m].y0 = a->y;
      job->sinks[m].x1 = a->x + a->width - 1;
      job->sinks[m].y1 = a->y + a->height - 1;
      job->sinks[m].sx = job->maps[m]->sx;
      job->sinks[m].sy = job->maps[m]->sy;
      job->sinks[m].next = m + 1 < job->n_maps ? &job->sinks[m + 1] : NULL;
    }
  rasterise (job->topology, job->srcs, job->n_maps, job->dst, first->width, first->height,
             part, job->sinks);
}

/* Rewrites @box of the maps, in bands of rows. */
static void
update_part (CreaseWarpMap *const *maps, const CreaseMesh *const *srcs, int n_maps,
             const CreaseTopology *topology, const CreaseMesh *dst, const CreaseRect *box,
             const CreaseRect *const *areas)
{
  g_autofree MapJob *jobs = NULL;
  guint n = MIN (crease_parallel_chunks ((gsize) box->width * box->height), (guint) box->height);

  jobs = g_new0 (MapJob, n);
  for (guint k = 0; k < n; k++)
    {
      int y0 = box->y + (int) ((gint64) box->height * k / n);
      int y1 = box->y + (int) ((gint64) box->height * (k + 1) / n);

      jobs[k].topology = topology;
      jobs[k].srcs = srcs;
      jobs[k].dst = dst;
      jobs[k].maps = maps;
      jobs[k].n_maps = n_maps;
      jobs[k].part = (CreaseRect) { box->x, y0, box->width, y1 - y0 };
      for (int m = 0; m < n_maps; m++)
        jobs[k].areas[m] = areas && areas[m] ? *areas[m]
                                             : (CreaseRect) { 0, 0, maps[0]->width, maps[0]->height };
    }
  crease_parallel_for (n, map_rows, jobs);
}

void
crease_warp_maps_update (CreaseWarpMap *const *maps, const CreaseMesh *const *srcs,
                         int n_maps, const CreaseTopology *topology, const CreaseMesh *dst)
{
  crease_warp_maps_update_in (maps, srcs, n_maps, topology, dst, NULL);
}

void
crease_warp_maps_update_in (CreaseWarpMap *const *maps, const CreaseMesh *const *srcs,
                            int n_maps, const CreaseTopology *topology, const CreaseMesh *dst,
                            const CreaseRect *const *areas)
{
  int height;

  g_return_if_fail (maps != NULL && srcs != NULL && n_maps >= 1 && n_maps <= MAX_MAPS);
  g_return_if_fail (topology != NULL && dst != NULL);
  g_return_if_fail (dst->n_vertices == topology->n_vertices);
  for (int m = 0; m < n_maps; m++)
    {
      g_return_if_fail (srcs[m] != NULL && srcs[m]->n_vertices == topology->n_vertices);
      g_return_if_fail (maps[m]->width == maps[0]->width);
      g_return_if_fail (maps[m]->height == maps[0]->height);
    }

  height = maps[0]->height;
  update_part (maps, srcs, n_maps, topology, dst,
               &(CreaseRect) { 0, 0, maps[0]->width, height }, areas);
}

void
crease_warp_map_update (CreaseWarpMap *map, const CreaseTopology *topology,
                        const CreaseMesh *src, const CreaseMesh *dst)
{
  g_return_if_fail (map != NULL && src != NULL);
  crease_warp_maps_update (&map, &src, 1, topology, dst);
}

CreaseWarpMap *
crease_warp_map_alloc (int width, int height)
{
  CreaseWarpMap *map;
  gsize n = (gsize) width * height;

  g_return_val_if_fail (width > 0 && height > 0, NULL);

  map = g_new0 (CreaseWarpMap, 1);
  map->width = width;
  map->height = height;
  map->sx = crease_alloc_floats (n);
  map->sy = crease_alloc_floats (n);
  return map;
}

CreaseWarpMap *
crease_warp_map_new (const CreaseTopology *topology, const CreaseMesh *src,
                     const CreaseMesh *dst, int width, int height)
{
  CreaseWarpMap *map;

  g_return_val_if_fail (topology != NULL && src != NULL && dst != NULL, NULL);
  g_return_val_if_fail (width > 0 && height > 0, NULL);

  map = crease_warp_map_alloc (width, height);
  crease_warp_map_update (map, topology, src, dst);
  return map;
}

CreaseWarpMap *
crease_warp_map_unfolded (CreaseTopology *topology, const CreaseLandmarks *grid,
                          const char *grid_what, const CreaseLandmarks *moved,
                          const char *moved_what, int width, int height, GError **error)
{
  g_autoptr (CreaseLandmarks) unfolded = crease_landmarks_copy (moved);
  g_autoptr (CreaseMesh) grid_mesh = NULL, moved_mesh = NULL;
  double limit = CREASE_MESH_UNFOLD_LIMIT_IOD * crease_landmarks_iod (moved);

  grid_mesh = crease_mesh_place (topology, grid, CREASE_MESH_TARGET_GRID, grid_what, error);
  if (grid_mesh)
    moved_mesh = crease_mesh_place_unchecked (topology, unfolded, CREASE_MESH_OWN_REST, error);
  if (moved_mesh == NULL
      || !crease_mesh_unfold (topology, moved_mesh, unfolded, CREASE_MESH_OWN_REST, limit,
                              moved_what, NULL, error))
    return NULL;
  return crease_warp_map_new (topology, moved_mesh, grid_mesh, width, height);
}

guint8 *
crease_warp_coverage (const CreaseTopology *topology, const CreaseMesh *dst, int width,
                      int height)
{
  Sink sink = { .x1 = width - 1, .y1 = height - 1 };

  sink.count = g_new0 (guint8, (gsize) width * height);
  rasterise (topology, NULL, 0, dst, width, height, &(CreaseRect) { 0, 0, width, height },
             &sink);
  return sink.count;
}

void
crease_warp_map_free (CreaseWarpMap *map)
{
  if (map == NULL)
    return;
  g_free (map->sx);
  g_free (map->sy);
  g_free (map);
}

typedef struct {
  const CreaseImage *src;
  const CreaseWarpMap *map;
  CreaseImage *out;
  CreaseRect part;      /* the pixels to write */
  gboolean avx2;
} WarpJob;

/* The pixels [@i, @end) of the map into the planes @res of @channels planes @in of a
 * @w × @h source. Pointers are passed as locals: the float stores would otherwise make
 * the compiler reload every field of the job per pixel. */
static void
warp_span (const float *mx, const float *my, const float *const *in, float *const *res,
           int channels, int w, int h, gsize i, gsize end)
{
  float x_max = (float) (w - 1), y_max = (float) (h - 1);

  for (; i < end; i++)
    {
      float x = mx[i], y = my[i], fx, fy;
      int x0, y0, dx, dy;
      gsize o;

      if (isnan (x) || isnan (y))
        {
          for (int c = 0; c < channels; c++)
            res[c][i] = 0.0f;
          continue;
        }
      x = CLAMP (x, 0.0f, x_max);
      y = CLAMP (y, 0.0f, y_max);
      x0 = (int) x;
      y0 = (int) y;
      fx = x - x0;
      fy = y - y0;
      dx = x0 < w - 1 ? 1 : 0;
      dy = y0 < h - 1 ? w : 0;
      o = (gsize) y0 * w + x0;
      for (int c = 0; c < channels; c++)
        {
          const float *p = in[c] + o;
          float top = p[0] + fx * (p[dx] - p[0]);
          float bottom = p[dy] + fx * (p[dy + dx] - p[dy]);

          res[c][i] = top + fy * (bottom - top);
        }
    }
}

#ifdef WARP_AVX2
/* The pairs (p[o], p[o + 1]) of eight pixels, two in each of @a … @d, split into the
 * eight first and the eight second elements. */
__attribute__ ((target ("avx2"))) static inline void
split_pairs (__m128 a, __m128 b, __m128 c, __m128 d, __m256 *first, __m256 *second)
{
  *first = _mm256_insertf128_ps (_mm256_castps128_ps256 (_mm_shuffle_ps (a, b, 0x88)),
                                 _mm_shuffle_ps (c, d, 0x88), 1);
  *second = _mm256_insertf128_ps (_mm256_castps128_ps256 (_mm_shuffle_ps (a, b, 0xdd)),
                                  _mm_shuffle_ps (c, d, 0xdd), 1);
}

__attribute__ ((target ("avx2"))) static inline __m128
load_pairs (const float *p0, const float *p1)
{
  return _mm_loadh_pi (_mm_loadl_pi (_mm_setzero_ps (), (const __m64 *) p0), (const __m64 *) p1);
}

/* warp_span() on eight pixels at a time: the same clamps (a compare and a select each,
 * as CLAMP() takes them), the same products and sums in the same order, AVX2 without
 * FMA, so every value is the same to the bit. Each pixel's two neighbours on a row are
 * read as one pair, so only where all eight have both inside the source (x0 < w - 1,
 * y0 < h - 1); elsewhere warp_span() takes the eight. A pixel outside the map (NaN) is
 * read at 0, 0 and written 0. Returns where it stopped. */
__attribute__ ((target ("avx2"))) static gsize
warp_span_avx2 (const float *mx, const float *my, const float *const *in, float *const *res,
                int channels, int w, int h, gsize i, gsize end)
{
  __m256 x_max = _mm256_set1_ps ((float) (w - 1)), y_max = _mm256_set1_ps ((float) (h - 1));
  __m256 zero = _mm256_setzero_ps ();
  __m256i last_x = _mm256_set1_epi32 (w - 1), last_y = _mm256_set1_epi32 (h - 1);
  __m256i stride = _mm256_set1_epi32 (w);

  for (; i + 8 <= end; i += 8)
    {
      __m256 x = _mm256_loadu_ps (mx + i), y = _mm256_loadu_ps (my + i);
      __m256 nan = _mm256_or_ps (_mm256_cmp_ps (x, x, _CMP_UNORD_Q), _mm256_cmp_ps (y, y, _CMP_UNORD_Q));
      __m256i x0, y0, inner;
      __m256 fx, fy;
      int o[8];

      x = _mm256_blendv_ps (x, x_max, _mm256_cmp_ps (x, x_max, _CMP_GT_OQ));
      x = _mm256_blendv_ps (x, zero, _mm256_cmp_ps (x, zero, _CMP_LT_OQ));
      y = _mm256_blendv_ps (y, y_max, _mm256_cmp_ps (y, y_max, _CMP_GT_OQ));
      y = _mm256_blendv_ps (y, zero, _mm256_cmp_ps (y, zero, _CMP_LT_OQ));
      x = _mm256_blendv_ps (x, zero, nan);
      y = _mm256_blendv_ps (y, zero, nan);
      x0 = _mm256_cvttps_epi32 (x);
      y0 = _mm256_cvttps_epi32 (y);
      inner = _mm256_and_si256 (_mm256_cmpgt_epi32 (last_x, x0), _mm256_cmpgt_epi32 (last_y, y0));
      if (_mm256_movemask_ps (_mm256_castsi256_ps (inner)) != 0xff)
        {
          warp_span (mx, my, in, res, channels, w, h, i, i + 8);
          continue;
        }
      fx = _mm256_sub_ps (x, _mm256_cvtepi32_ps (x0));
      fy = _mm256_sub_ps (y, _mm256_cvtepi32_ps (y0));
      _mm256_storeu_si256 ((__m256i *) o, _mm256_add_epi32 (_mm256_mullo_epi32 (y0, stride), x0));
      for (int c = 0; c < channels; c++)
        {
          const float *p = in[c];
          __m256 p00, p01, p10, p11, top, bottom;

          split_pairs (load_pairs (p + o[0], p + o[1]), load_pairs (p + o[2], p + o[3]),
                       load_pairs (p + o[4], p + o[5]), load_pairs (p + o[6], p + o[7]), &p00, &p01);
          split_pairs (load_pairs (p + o[0] + w, p + o[1] + w), load_pairs (p + o[2] + w, p + o[3] + w),
                       load_pairs (p + o[4] + w, p + o[5] + w), load_pairs (p + o[6] + w, p + o[7] + w),
                       &p10, &p11);
          top = _mm256_add_ps (p00, _mm256_mul_ps (fx, _mm256_sub_ps (p01, p00)));
          bottom = _mm256_add_ps (p10, _mm256_mul_ps (fx, _mm256_sub_ps (p11, p10)));
          _mm256_storeu_ps (res[c] + i,
                            _mm256_blendv_ps (_mm256_add_ps (top, _mm256_mul_ps (fy, _mm256_sub_ps (bottom, top))),
                                              zero, nan));
        }
    }
  return i;
}
#endif

static void
warp_pixels (guint index, guint n_jobs, gpointer data)
{
  const WarpJob *job = data;
  const CreaseRect *part = &job->part;
  int row0 = part->y + (int) ((gint64) part->height * index / n_jobs);
  int row1 = part->y + (int) ((gint64) part->height * (index + 1) / n_jobs);
  const CreaseImage *src = job->src;
  const float *in[3];
  float *res[3];

  for (int c = 0; c < src->channels; c++)
    {
      in[c] = crease_image_plane (src, c);
      res[c] = crease_image_plane (job->out, c);
    }
  for (int row = row0; row < row1; row++)
    {
      gsize end = (gsize) row * job->map->width + part->x + part->width, i = end - part->width;

#ifdef WARP_AVX2
      if (job->avx2)
        i = warp_span_avx2 (job->map->sx, job->map->sy, in, res, src->channels, src->width,
                            src->height, i, end);
#endif
      warp_span (job->map->sx, job->map->sy, in, res, src->channels, src->width, src->height,
                 i, end);
    }
}

void
crease_warp_image_rect (const CreaseImage *src, const CreaseWarpMap *map, CreaseImage *out,
                        const CreaseRect *box)
{
  WarpJob job;

  g_return_if_fail (src != NULL && map != NULL && out != NULL);
  g_return_if_fail (src->channels == 1 || src->channels == 3);
  g_return_if_fail (out->channels == src->channels);
  g_return_if_fail (out->width == map->width && out->height == map->height);

  if (box->width <= 0 || box->height <= 0)
    return;
  job = (WarpJob) { src, map, out, *box, FALSE };
#ifdef WARP_AVX2
  /* The lanes gather at 32-bit offsets. CREASE_FOLDS_LANES=4 keeps the scalar loop, so
   * that tests/mesh/test-warp.c checks both on a processor with AVX2. */
  job.avx2 = (gsize) src->width * src->height < G_MAXINT32 / 2
             && __builtin_cpu_supports ("avx2")
             && g_strcmp0 (g_getenv ("CREASE_FOLDS_LANES"), "4") != 0;
#endif
  crease_parallel_for (MIN (crease_parallel_chunks ((gsize) box->width * box->height),
                            (guint) box->height), warp_pixels, &job);
}

void
crease_warp_image_into (const CreaseImage *src, const CreaseWarpMap *map, CreaseImage *out)
{
  crease_warp_image_rect (src, map, out, &(CreaseRect) { 0, 0, map->width, map->height });
}

CreaseImage *
crease_warp_image (const CreaseImage *src, const CreaseWarpMap *map)
{
  CreaseImage *out;

  g_return_val_if_fail (src != NULL && map != NULL, NULL);
  g_return_val_if_fail (src->channels == 1 || src->channels == 3, NULL);

  out = crease_image_new (map->width, map->height, src->channels);
  crease_warp_image_into (src, map, out);
  return out;
}

/* The source pixel crease_warp_labels() reads for the map position (@x, @y), not NaN:
 * the nearest, after a clamp into the source (non-negative, so truncation rounds). */
static inline int
nearest_index (float x, float max)
{
  return (int) (CLAMP (x, 0.0f, max) + 0.5f);
}

CreaseLabels *
crease_warp_labels (const CreaseLabels *src, const CreaseWarpMap *map)
{
  CreaseLabels *out;

  g_return_val_if_fail (src != NULL && map != NULL, NULL);

  out = crease_labels_new (map->width, map->height);
  crease_warp_labels_rect (src, map, out, &(CreaseRect) { 0, 0, map->width, map->height });
  return out;
}

gsize
crease_warp_labels_rect (const CreaseLabels *src, const CreaseWarpMap *map, CreaseLabels *out,
                         const CreaseRect *box)
{
  float x_max = (float) (src->width - 1), y_max = (float) (src->height - 1);
  gsize changed = 0;

  g_return_val_if_fail (src != NULL && map != NULL && out != NULL && box != NULL, 0);
  g_return_val_if_fail (out->width == map->width && out->height == map->height, 0);

  for (int y = box->y; y < box->y + box->height; y++)
    for (int x = box->x; x < box->x + box->width; x++)
      {
        gsize i = (gsize) y * map->width + x;
        float sx = map->sx[i], sy = map->sy[i];
        guint8 v = 0;

        if (!isnan (sx) && !isnan (sy))
          v = src->data[(gsize) nearest_index (sy, y_max) * src->width
                        + nearest_index (sx, x_max)];
        changed += out->data[i] != v;
        out->data[i] = v;
      }
  return changed;
}

CreaseBox *
crease_warp_labels_reach (const CreaseWarpMap *map, int src_width, int src_height,
                          int *tiles_x, int *tiles_y)
{
  float x_max = (float) (src_width - 1), y_max = (float) (src_height - 1);
  int tx = (map->width + CREASE_WARP_TILE - 1) / CREASE_WARP_TILE;
  int ty = (map->height + CREASE_WARP_TILE - 1) / CREASE_WARP_TILE;
  CreaseBox *reach = g_new (CreaseBox, (gsize) tx * ty);

  for (int t = 0; t < tx * ty; t++)
    reach[t] = (CreaseBox) { G_MAXINT, G_MAXINT, -1, -1 };
  for (int y = 0; y < map->height; y++)
    for (int x = 0; x < map->width; x++)
      {
        gsize i = (gsize) y * map->width + x;
        CreaseBox *b = &reach[(y / CREASE_WARP_TILE) * tx + x / CREASE_WARP_TILE];
        int ix, iy;

        if (isnan (map->sx[i]) || isnan (map->sy[i]))
          continue;
        ix = nearest_index (map->sx[i], x_max);
        iy = nearest_index (map->sy[i], y_max);
        b->x0 = MIN (b->x0, ix);
        b->y0 = MIN (b->y0, iy);
        b->x1 = MAX (b->x1, ix);
        b->y1 = MAX (b->y1, iy);
      }
  *tiles_x = tx;
  *tiles_y = ty;
  return reach;
}
