/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Measures how far one landmark's drag reaches (transfer, meshes, warp maps, result) and
 * what a preview holding the vertices that moved less than a threshold would redo. */
#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crease-mesh-private.h"
#include "crease-pipeline-private.h"
#include "crease-transfer.h"
#include "test-util.h"

#define N_THR 6
/* In px for positions, in grey levels (0..255) for planes. */
static const double thr[N_THR] = { 1e-3, 1e-2, 0.05, 0.1, 0.5, 2 };
#define N_HOLD 3
static const double hold[N_HOLD] = { 0.01, 0.05, 0.1 };

typedef struct {
  double t;
  gboolean frozen;            /* F_se's rest similarity kept from the drag's start */
  guint8 *inside;             /* nullable: only these vertices may move (inside the outline) */
  CreaseMesh *te, *se;        /* what the held preview shows */
  CreaseWarpMap *map[3];
  double dirty_sum, te_dirty_sum, box_sum, err_max, updated_sum;
  int folds;
} Held;

static int
cmpd (const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;

  return x < y ? -1 : x > y;
}

/* Whether @q is inside the face's outline: the jaw 0-16 and the brows 26-17. */
static gboolean
in_outline (const CreaseMesh *te, CreasePoint q)
{
  CreasePoint ring[27];
  int n = 0;

  for (int i = 0; i <= 16; i++)
    ring[n++] = te->vertices[i];
  for (int i = 26; i >= 17; i--)
    ring[n++] = te->vertices[i];
  return crease_point_in_polygon (ring, n, q.x, q.y);
}

/* Counts of @n displacements over each threshold, the median and the largest. */
static void
print_hist (const char *what, const double *d, int n)
{
  double *s = g_memdup2 (d, sizeof (double) * n);
  int over[N_THR] = { 0 };

  for (int i = 0; i < n; i++)
    for (int t = 0; t < N_THR; t++)
      over[t] += d[i] > thr[t];
  qsort (s, n, sizeof (double), cmpd);
  printf ("  %-22s n %7d median %.2g max %.3g; over", what, n, s[n / 2], s[n - 1]);
  for (int t = 0; t < N_THR; t++)
    printf (" %g:%d", thr[t], over[t]);
  printf ("\n");
  g_free (s);
}

static double *
mesh_moves (const CreaseMesh *a, const CreaseMesh *b)
{
  double *d = g_new (double, a->n_vertices);

  for (int i = 0; i < a->n_vertices; i++)
    d[i] = hypot (a->vertices[i].x - b->vertices[i].x, a->vertices[i].y - b->vertices[i].y);
  return d;
}

/* Largest distance from @at of a vertex of @m that moved more than @t. */
static double
reach (const CreaseMesh *m, const double *d, CreasePoint at, double t)
{
  double r = 0;

  for (int i = 0; i < m->n_vertices; i++)
    if (d[i] > t)
      r = MAX (r, hypot (m->vertices[i].x - at.x, m->vertices[i].y - at.y));
  return r;
}

static double *
map_moves (const CreaseWarpMap *a, const CreaseWarpMap *b, int *n)
{
  gsize len = (gsize) a->width * a->height;
  double *d = g_new (double, len);

  *n = 0;
  for (gsize i = 0; i < len; i++)
    if (isfinite (a->sx[i]) && isfinite (b->sx[i]))
      d[(*n)++] = hypot (a->sx[i] - b->sx[i], a->sy[i] - b->sy[i]);
  return d;
}

static CreaseWarpMap *
map_copy (const CreaseWarpMap *m)
{
  CreaseWarpMap *c = crease_warp_map_alloc (m->width, m->height);
  gsize len = (gsize) m->width * m->height;

  memcpy (c->sx, m->sx, len * sizeof (float));
  memcpy (c->sy, m->sy, len * sizeof (float));
  return c;
}

static double *
plane_moves (const CreaseImage *a, const CreaseImage *b, int *n)
{
  gsize len = crease_image_n_pixels (a);
  const float *x = crease_image_plane (a, 0), *y = crease_image_plane (b, 0);
  double *d = g_new (double, len);

  for (gsize i = 0; i < len; i++)
    d[i] = fabs ((double) x[i] - y[i]);
  *n = (int) len;
  return d;
}

/* The held preview after one move: a vertex takes its exact position (of @ex_te,
 * @ex_se) only when that is more than h->t from what is shown; then its maps, the pixels
 * they changed (those of map[SN] changed only by te's vertices), the box of those, their
 * largest distance from the exact maps and whether the shown meshes fold. */
static void
held_step (Held *h, CreasePipeline *p, const CreaseMesh *ex_te, const CreaseMesh *ex_se)
{
  const CreaseMesh *ex[2] = { ex_te, ex_se };
  CreaseMesh *sh[2] = { h->te, h->se };
  const CreaseMesh *srcs[3];
  CreaseWarpMap *maps[3], *old[3];
  int w = p->map[0]->width, hh = p->map[0]->height;
  gsize len = (gsize) w * hh, dirty = 0, te_dirty = 0;
  int updated = 0, x0 = w, y0 = hh, x1 = -1, y1 = -1;

  for (int m = 0; m < 2; m++)
    for (int i = 0; i < ex[m]->n_vertices; i++)
      if ((h->inside == NULL || h->inside[i])
          && hypot (ex[m]->vertices[i].x - sh[m]->vertices[i].x,
                    ex[m]->vertices[i].y - sh[m]->vertices[i].y) > h->t)
        {
          sh[m]->vertices[i] = ex[m]->vertices[i];
          updated++;
        }
  for (int i = 0; i < 3; i++)
    {
      old[i] = map_copy (h->map[i]);
      maps[i] = h->map[i];
      srcs[i] = i == CREASE_ROLE_SE ? h->se : p->mesh[i];
    }
  crease_warp_maps_update (maps, srcs, 3, p->topology, h->te);
  for (gsize k = 0; k < len; k++)
    {
      gboolean changed = FALSE;

      for (int i = 0; i < 3; i++)
        {
          gboolean c;

          if (!isfinite (maps[i]->sx[k]) || !isfinite (old[i]->sx[k]))
            continue;
          c = maps[i]->sx[k] != old[i]->sx[k] || maps[i]->sy[k] != old[i]->sy[k];
          changed |= c;
          te_dirty += c && i == CREASE_ROLE_SN;
          h->err_max = MAX (h->err_max, hypot (maps[i]->sx[k] - p->map[i]->sx[k],
                                                 maps[i]->sy[k] - p->map[i]->sy[k]));
        }
      dirty += changed;
      if (changed)
        {
          x0 = MIN (x0, (int) (k % w));
          x1 = MAX (x1, (int) (k % w));
          y0 = MIN (y0, (int) (k / w));
          y1 = MAX (y1, (int) (k / w));
        }
    }
  for (int i = 0; i < 3; i++)
    crease_warp_map_free (old[i]);
  h->dirty_sum += (double) dirty / len;
  h->te_dirty_sum += (double) te_dirty / len;
  h->box_sum += x1 < 0 ? 0 : (double) (x1 - x0 + 1) * (y1 - y0 + 1) / len;
  h->updated_sum += updated;
  if (!crease_mesh_check (p->topology, h->te, "held te", NULL, NULL)
      || !crease_mesh_check (p->topology, h->se, "held se", NULL, NULL))
    h->folds++;
}

/* F_se's mesh on its landmarks around the rest @base of the drag's start (its similarity
 * frozen). */
static CreaseMesh *
se_frozen (CreasePipeline *p, const CreasePoint *base)
{
  CreaseMesh *m = crease_mesh_copy (p->mesh[CREASE_ROLE_SE]);
  g_autoptr (GError) error = NULL;

  memcpy (m->vertices, base, sizeof (CreasePoint) * m->n_vertices);
  memcpy (m->vertices, p->mesh_landmarks[CREASE_ROLE_SE]->points,
          sizeof (CreasePoint) * p->topology->n_landmarks);
  crease_topology_place_curves (p->topology, m->vertices);
  if (!crease_mesh_solve_around (p->topology, base, m->vertices, &error))
    g_error ("%s", error->message);
  return m;
}

/* A preview held per tile of the te grid in image terms: a tile takes the exact maps only
 * where holding them would change a warped plane by more than eps grey levels (the map's
 * move times the plane's steepest slope near the tile, from the drag's start). */
#define TILE 16
typedef struct {
  double eps;
  int tx, ty;
  float *slope[3];            /* per tile and role: max |grad| over the tile and 1 px round */
  CreaseWarpMap *map[3];      /* shown */
  CreaseImage *warped[3];
  double dirty_sum, reach_sum, err_max, err_over;
} TileHeld;

static void
tile_held_init (TileHeld *h, CreasePipeline *p, double eps)
{
  int w = p->map[0]->width, hh = p->map[0]->height;

  h->eps = eps;
  h->tx = (w + TILE - 1) / TILE;
  h->ty = (hh + TILE - 1) / TILE;
  for (int r = 0; r < 3; r++)
    {
      const float *y = crease_image_plane (p->warped[r], 0);

      h->slope[r] = g_new0 (float, h->tx * h->ty);
      h->map[r] = map_copy (p->map[r]);
      h->warped[r] = crease_image_copy (p->warped[r]);
      for (int py = 0; py < hh; py++)
        for (int px = 0; px < w; px++)
          {
            int xl = MAX (px - 1, 0), xr = MIN (px + 1, w - 1);
            int yu = MAX (py - 1, 0), yd = MIN (py + 1, hh - 1);
            float g = hypotf ((y[(gsize) py * w + xr] - y[(gsize) py * w + xl]) / MAX (xr - xl, 1),
                              (y[(gsize) yd * w + px] - y[(gsize) yu * w + px]) / MAX (yd - yu, 1));

            /* the pixel counts for its own tile and those it is next to */
            for (int dy = -1; dy <= 1; dy++)
              for (int dx = -1; dx <= 1; dx++)
                {
                  int qx = (px + dx) / TILE, qy = (py + dy) / TILE;

                  if (px + dx < 0 || py + dy < 0 || qx >= h->tx || qy >= h->ty)
                    continue;
                  h->slope[r][qy * h->tx + qx] = MAX (h->slope[r][qy * h->tx + qx], g);
                }
          }
    }
}

static void
tile_held_step (TileHeld *h, CreasePipeline *p, CreaseWarpMap *const *ex_map,
                CreaseImage *const *ex_warped)
{
  int w = p->map[0]->width, hh = p->map[0]->height, n_dirty = 0;
  guint8 *dirty = g_new0 (guint8, h->tx * h->ty);
  double reach = (double) 85 / TILE;   /* the folds filter's chain of reads, in tiles */
  int n_reach = 0;

  for (int q = 0; q < h->tx * h->ty; q++)
    {
      int x0 = q % h->tx * TILE, y0 = q / h->tx * TILE;
      double e = 0;

      for (int r = 0; r < 3; r++)
        {
          double mv = 0;

          for (int y = y0; y < MIN (y0 + TILE, hh); y++)
            for (int x = x0; x < MIN (x0 + TILE, w); x++)
              {
                gsize i = (gsize) y * w + x;

                if (isfinite (ex_map[r]->sx[i]) && isfinite (h->map[r]->sx[i]))
                  mv = MAX (mv, hypot (ex_map[r]->sx[i] - h->map[r]->sx[i],
                                       ex_map[r]->sy[i] - h->map[r]->sy[i]));
              }
          e = MAX (e, mv * h->slope[r][q]);
        }
      if (e <= h->eps)
        continue;
      dirty[q] = 1;
      n_dirty++;
      for (int r = 0; r < 3; r++)
        for (int y = y0; y < MIN (y0 + TILE, hh); y++)
          for (int x = x0; x < MIN (x0 + TILE, w); x++)
            {
              gsize i = (gsize) y * w + x;

              h->map[r]->sx[i] = ex_map[r]->sx[i];
              h->map[r]->sy[i] = ex_map[r]->sy[i];
            }
    }
  for (int q = 0; q < h->tx * h->ty; q++)
    {
      gboolean near = FALSE;

      for (int o = 0; o < h->tx * h->ty && !near; o++)
        near = dirty[o] && fabs ((double) (o % h->tx - q % h->tx)) <= reach + 1
               && fabs ((double) (o / h->tx - q / h->tx)) <= reach + 1;
      n_reach += near;
    }
  h->dirty_sum += (double) n_dirty / (h->tx * h->ty);
  h->reach_sum += (double) n_reach / (h->tx * h->ty);
  for (int r = 0; r < 3; r++)
    {
      const float *a, *b;

      crease_warp_image_into (p->yuv[r], h->map[r], h->warped[r]);
      a = crease_image_plane (h->warped[r], 0);
      b = crease_image_plane (ex_warped[r], 0);
      for (gsize i = 0; i < (gsize) w * hh; i++)
        {
          h->err_max = MAX (h->err_max, fabs (a[i] - b[i]));
          h->err_over += fabs (a[i] - b[i]) > h->eps;
        }
    }
  g_free (dirty);
}

static void
tile_held_free (TileHeld *h)
{
  for (int r = 0; r < 3; r++)
    {
      g_free (h->slope[r]);
      crease_warp_map_free (h->map[r]);
      crease_image_unref (h->warped[r]);
    }
}

/* The te pixels where the unit response @g (interpolated) is over @t, inside the face's
 * outline and outside it. */
static void
count_response (CreasePipeline *p, const double *g, double t, gsize *in, gsize *out)
{
  const CreaseMesh *te = p->mesh[CREASE_ROLE_TE];
  CreaseMesh *field = crease_mesh_copy (te);
  CreaseWarpMap *m;

  for (int v = 0; v < te->n_vertices; v++)
    field->vertices[v] = (CreasePoint) { fabs (g[v]), 0 };
  m = crease_warp_map_new (p->topology, field, te, p->map[0]->width, p->map[0]->height);
  *in = *out = 0;
  for (int y = 0; y < m->height; y++)
    for (int x = 0; x < m->width; x++)
      if (m->sx[(gsize) y * m->width + x] > t)
        {
          if (in_outline (te, (CreasePoint) { x, y }))
            (*in)++;
          else
            (*out)++;
        }
  crease_warp_map_free (m);
  crease_mesh_free (field);
}

/* Saves @path: the target's warped Y, tinted where the field @g / @scale on the te
 * mesh's vertices (interpolated over its triangles) is over 0.1 (red), over 0.0125
 * (yellow: for a unit response, a 4 px move moves it over 0.05 px) or over 0.001 (blue);
 * the landmarks in white. */
static void
save_response (CreasePipeline *p, const double *g, double scale, const char *path)
{
  const CreaseMesh *te = p->mesh[CREASE_ROLE_TE];
  CreaseMesh *field = crease_mesh_copy (te);
  CreaseWarpMap *m;
  g_autoptr (CreaseImage) out = NULL;
  g_autoptr (GError) error = NULL;
  const float *y = crease_image_plane (p->warped[CREASE_ROLE_TN], 0);
  gsize n;

  for (int v = 0; v < te->n_vertices; v++)
    field->vertices[v] = (CreasePoint) { fabs (g[v]) / scale, 0 };
  m = crease_warp_map_new (p->topology, field, te, p->map[0]->width, p->map[0]->height);
  out = crease_image_new (m->width, m->height, 3);
  n = (gsize) m->width * m->height;
  for (gsize i = 0; i < n; i++)
    {
      double a = m->sx[i], grey = 0.6 * y[i];
      double rgb[3] = { grey, grey, grey };

      if (a > 0.1)
        rgb[0] = 255, rgb[1] *= 0.4, rgb[2] *= 0.4;
      else if (a > 0.0125)
        rgb[0] = 0.5 * grey + 127, rgb[1] = 0.5 * grey + 127, rgb[2] *= 0.4;
      else if (a > 0.001)
        rgb[2] = 0.5 * grey + 127;
      for (int c = 0; c < 3; c++)
        out->data[c * n + i] = (float) rgb[c];
    }
  for (int l = 0; l < p->topology->n_landmarks; l++)
    for (int dy = -2; dy <= 2; dy++)
      for (int dx = -2; dx <= 2; dx++)
        {
          int x = (int) lround (te->vertices[l].x) + dx, yy = (int) lround (te->vertices[l].y) + dy;

          if (x >= 0 && yy >= 0 && x < m->width && yy < m->height)
            for (int c = 0; c < 3; c++)
              out->data[c * n + (gsize) yy * m->width + x] = 255;
        }
  if (!crease_image_save (out, path, &error))
    g_error ("%s", error->message);
  crease_warp_map_free (m);
  crease_mesh_free (field);
}

/* The elastic placement alone: how a unit move of landmark @lm spreads over the te
 * mesh's vertices, by distance from it in IOD. */
static void
print_responses (CreasePipeline *p, int lm)
{
  const CreaseMesh *te = p->mesh[CREASE_ROLE_TE];
  double iod = crease_landmarks_iod (p->mesh_landmarks[CREASE_ROLE_TE]);
  double *g = g_new (double, te->n_vertices);
  g_autoptr (GError) error = NULL;
  CreasePoint at = te->vertices[lm];

  if (!crease_mesh_responses (p->topology, &lm, 1, g, &error))
    g_error ("responses: %s", error->message);
  {
    const CreaseMesh *tn = p->mesh[CREASE_ROLE_TN];
    double outline = 0, outside = 0, inside = 0;

    for (int v = 0; v < te->n_vertices; v++)
      {
        double d = hypot (te->vertices[v].x - tn->vertices[v].x,
                          te->vertices[v].y - tn->vertices[v].y);

        if (v <= 26)
          outline = MAX (outline, d);
        else if (v >= p->topology->n_landmarks)
          {
            if (in_outline (tn, tn->vertices[v]))
              inside = MAX (inside, d);
            else
              outside = MAX (outside, d);
          }
      }
    printf ("the exact result's te mesh against tn's: the outline's landmarks (jaw, brows) move at "
            "most %.2f px, the vertices inside it %.2f px, those outside it %.2f px\n", outline,
            inside, outside);
  }
  for (int k = 0; k < 3; k++)
    {
      double t = (double[]) { 0.0125, 0.05, 0.25 }[k];
      gsize in, out, n = (gsize) p->map[0]->width * p->map[0]->height;

      count_response (p, g, t, &in, &out);
      printf ("te pixels where a unit move of landmark %d alone moves the mesh over %.4g px: "
              "%.1f %% of the grid inside the face's outline (jaw, brows), %.1f %% outside it\n",
              lm, t, 100.0 * in / n, 100.0 * out / n);
    }
  if (g_getenv ("DRAG_REACH_PNG"))
    save_response (p, g, 1, g_getenv ("DRAG_REACH_PNG"));
  if (g_getenv ("DRAG_REACH_MOTION_PNG"))
    {
      /* the result's own motion: red over 5 px, yellow over 0.625, blue over 0.05 */
      double *d = mesh_moves (p->mesh[CREASE_ROLE_TE], p->mesh[CREASE_ROLE_TN]);

      save_response (p, d, 50, g_getenv ("DRAG_REACH_MOTION_PNG"));
      g_free (d);
    }
  printf ("elastic response of te to a unit move of landmark %d alone (IOD %.1f px):\n", lm, iod);
  for (double r0 = 0; r0 < 3; r0 += 0.5)
    {
      double mx = 0;
      int n = 0, over = 0, arg = lm;

      for (int v = 0; v < te->n_vertices; v++)
        {
          double r = hypot (te->vertices[v].x - at.x, te->vertices[v].y - at.y) / iod;

          if (v == lm || r < r0 || r >= r0 + 0.5)
            continue;
          n++;
          if (fabs (g[v]) > mx)
            {
              mx = fabs (g[v]);
              arg = v;
            }
          over += fabs (g[v]) > 0.0125;
        }
      printf ("  %.1f-%.1f IOD: %4d vertices, |g| max %.3g (at %+.2f, %+.2f IOD), over 0.0125 "
              "(0.05 px of a 4 px move): %d\n", r0, r0 + 0.5, n, mx,
              (te->vertices[arg].x - at.x) / iod, (te->vertices[arg].y - at.y) / iod, over);
    }
  g_free (g);
}

/* The mesh of @role with its rest similarity fitted on the stable points only (those of
 * eq. 1's head registration) against the one used: how far the vertices differ, and
 * whether it folds. */
static void
print_stable_rest (CreasePipeline *p, CreaseRole role)
{
  static const int stable[] = { 27, 28, 29, 30, 36, 39, 42, 45 };
  const CreaseMesh *used = p->mesh[role];
  CreaseLandmarks from = { p->topology->n_landmarks, p->topology->rest, NULL };
  CreaseAffine s = crease_similarity_fit (&from, p->mesh_landmarks[role], stable,
                                          G_N_ELEMENTS (stable));
  CreaseMesh *m = crease_mesh_copy (used);
  CreasePoint *base = g_new (CreasePoint, used->n_vertices);
  g_autoptr (GError) error = NULL;
  double *d;

  for (int v = 0; v < used->n_vertices; v++)
    base[v] = crease_affine_apply (&s, p->topology->rest[v]);
  memcpy (m->vertices, base, sizeof (CreasePoint) * used->n_vertices);
  memcpy (m->vertices, p->mesh_landmarks[role]->points,
          sizeof (CreasePoint) * p->topology->n_landmarks);
  crease_topology_place_curves (p->topology, m->vertices);
  if (!crease_mesh_solve_around (p->topology, base, m->vertices, &error))
    g_error ("%s", error->message);
  d = mesh_moves (m, used);
  printf ("%s mesh with its rest similarity fitted on the stable points, against the one used "
          "(%s):\n", crease_role_names[role],
          crease_mesh_check (p->topology, m, "stable", NULL, NULL) ? "no fold" : "FOLDS");
  print_hist ("vertices (px)", d, used->n_vertices);
  g_free (d);
  g_free (base);
  crease_mesh_free (m);
}

int
main (int argc, char **argv)
{
  const char *src = argc > 1 ? argv[1] : "136", *dst = argc > 2 ? argv[2] : "002";
  int lm = argc > 3 ? atoi (argv[3]) : 48, moves = argc > 4 ? atoi (argv[4]) : 12;
  CreaseInputs in;
  g_autoptr (GError) error = NULL;
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (CreaseResult) first = NULL;
  CreasePoint origin;
  Held held[2 * N_HOLD + 1];
  CreasePoint *base0;
  TileHeld tiles[3];
  CreaseMesh *prev_te, *prev_se;
  CreaseLandmarks *prev_lte, *prev_lse;
  CreaseWarpMap *prev_map[3];
  CreaseImage *prev_warped[3], *prev_y;

  test_load_pair (src, dst, FALSE, &in);
  first = crease_pipeline_run (p, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, NULL, &error);
  if (first == NULL)
    g_error ("%s", error->message);
  printf ("%s -> %s, landmark %d of F_se in the bench's 4 px circle, %d moves; te grid %dx%d, "
          "%d vertices, %d landmarks\n", src, dst, lm, moves, p->map[0]->width,
          p->map[0]->height, p->topology->n_vertices, p->topology->n_landmarks);
  print_responses (p, lm);
  print_stable_rest (p, CREASE_ROLE_SN);
  print_stable_rest (p, CREASE_ROLE_SE);
  origin = in.landmarks[CREASE_ROLE_SE]->points[lm];
  base0 = g_new (CreasePoint, p->topology->n_vertices);
  crease_mesh_carry_rest (p->topology, p->mesh_landmarks[CREASE_ROLE_SE], CREASE_MESH_OWN_REST,
                          base0, NULL);
  for (int h = 0; h <= 2 * N_HOLD; h++)
    {
      memset (&held[h], 0, sizeof held[h]);
      held[h].t = hold[h % N_HOLD];
      held[h].frozen = h >= N_HOLD;
      if (h == 2 * N_HOLD)
        {
          held[h].t = 0.05;
          held[h].inside = g_new (guint8, p->topology->n_vertices);
          for (int v = 0; v < p->topology->n_vertices; v++)
            held[h].inside[v] = in_outline (p->mesh[CREASE_ROLE_TN],
                                            p->mesh[CREASE_ROLE_TN]->vertices[v]);
        }
      held[h].te = crease_mesh_copy (p->mesh[CREASE_ROLE_TE]);
      held[h].se = crease_mesh_copy (p->mesh[CREASE_ROLE_SE]);
      for (int i = 0; i < 3; i++)
        held[h].map[i] = map_copy (p->map[i]);
    }
  tile_held_init (&tiles[0], p, 0.5);
  tile_held_init (&tiles[1], p, 0.25);
  tile_held_init (&tiles[2], p, 0.5);
  for (int k = 1; k <= moves; k++)
    {
      double angle = k * 2 * G_PI / 12, *d;
      CreasePoint base_a[8192], base_b[8192];
      int n, moved_lte = 0;
      double other_lte = 0;
      g_autoptr (CreaseResult) r = NULL;

      prev_te = crease_mesh_copy (p->mesh[CREASE_ROLE_TE]);
      prev_se = crease_mesh_copy (p->mesh[CREASE_ROLE_SE]);
      prev_lte = crease_landmarks_copy (p->landmarks_te);
      prev_lse = crease_landmarks_copy (p->mesh_landmarks[CREASE_ROLE_SE]);
      for (int i = 0; i < 3; i++)
        {
          prev_map[i] = map_copy (p->map[i]);
          prev_warped[i] = crease_image_copy (p->warped[i]);
        }
      prev_y = crease_image_copy (p->y_dawf);
      in.landmarks[CREASE_ROLE_SE]->points[lm] =
        (CreasePoint) { origin.x + 4 * cos (angle), origin.y + 4 * sin (angle) };
      r = crease_pipeline_run (p, &in, CREASE_METHOD_DAWF, CREASE_RUN_PREVIEW, NULL, &error);
      if (r == NULL)
        g_error ("%s", error->message);

      printf ("move %d:\n", k);
      for (int i = 0; i < p->landmarks_te->n; i++)
        {
          double dd = hypot (p->landmarks_te->points[i].x - prev_lte->points[i].x,
                             p->landmarks_te->points[i].y - prev_lte->points[i].y);

          moved_lte += dd > 0;
          if (i != lm)
            other_lte = MAX (other_lte, dd);
        }
      printf ("  transfer: V_te landmarks moved %d, landmark %d by %.3g px, the others at most %.3g px\n",
              moved_lte, lm,
              hypot (p->landmarks_te->points[lm].x - prev_lte->points[lm].x,
                     p->landmarks_te->points[lm].y - prev_lte->points[lm].y), other_lte);
      d = mesh_moves (p->mesh[CREASE_ROLE_TE], prev_te);
      print_hist ("te mesh vertices", d, p->mesh[CREASE_ROLE_TE]->n_vertices);
      printf ("  te reach (px from the landmark) of moves over 0.01 / 0.05 / 0.1: %.0f / %.0f / %.0f\n",
              reach (p->mesh[CREASE_ROLE_TE], d, p->mesh[CREASE_ROLE_TE]->vertices[lm], 0.01),
              reach (p->mesh[CREASE_ROLE_TE], d, p->mesh[CREASE_ROLE_TE]->vertices[lm], 0.05),
              reach (p->mesh[CREASE_ROLE_TE], d, p->mesh[CREASE_ROLE_TE]->vertices[lm], 0.1));
      g_free (d);
      d = mesh_moves (p->mesh[CREASE_ROLE_SE], prev_se);
      print_hist ("se mesh vertices", d, p->mesh[CREASE_ROLE_SE]->n_vertices);
      printf ("  se reach (px from the landmark) of moves over 0.01 / 0.05 / 0.1: %.0f / %.0f / %.0f\n",
              reach (p->mesh[CREASE_ROLE_SE], d, p->mesh[CREASE_ROLE_SE]->vertices[lm], 0.01),
              reach (p->mesh[CREASE_ROLE_SE], d, p->mesh[CREASE_ROLE_SE]->vertices[lm], 0.05),
              reach (p->mesh[CREASE_ROLE_SE], d, p->mesh[CREASE_ROLE_SE]->vertices[lm], 0.1));
      g_free (d);
      g_assert (p->topology->n_vertices <= 8192);
      crease_mesh_carry_rest (p->topology, prev_lse, CREASE_MESH_OWN_REST, base_a, NULL);
      crease_mesh_carry_rest (p->topology, p->mesh_landmarks[CREASE_ROLE_SE],
                              CREASE_MESH_OWN_REST, base_b, NULL);
      {
        CreaseMesh a = { p->topology->n_vertices, base_a }, b = { p->topology->n_vertices, base_b };

        d = mesh_moves (&a, &b);
        print_hist ("se rest (similarity)", d, a.n_vertices);
        g_free (d);
      }
      for (int i = 0; i < 3; i++)
        {
          char what[64];

          d = map_moves (p->map[i], prev_map[i], &n);
          g_snprintf (what, sizeof what, "map %s pixels (px)", crease_role_names[i]);
          print_hist (what, d, n);
          g_free (d);
          d = plane_moves (p->warped[i], prev_warped[i], &n);
          g_snprintf (what, sizeof what, "warped %s Y (grey)", crease_role_names[i]);
          print_hist (what, d, n);
          g_free (d);
          crease_warp_map_free (prev_map[i]);
          crease_image_unref (prev_warped[i]);
        }
      d = plane_moves (p->y_dawf, prev_y, &n);
      print_hist ("y_dawf (grey)", d, n);
      g_free (d);
      crease_image_unref (prev_y);
      {
        CreaseMesh *frozen = se_frozen (p, base0);

        for (int h = 0; h <= 2 * N_HOLD; h++)
          held_step (&held[h], p, p->mesh[CREASE_ROLE_TE],
                     held[h].frozen ? frozen : p->mesh[CREASE_ROLE_SE]);
        {
          CreaseWarpMap *fm[3];
          CreaseImage *fw[3];

          for (int i = 0; i < 3; i++)
            {
              fm[i] = crease_warp_map_new (p->topology, i == CREASE_ROLE_SE ? frozen : p->mesh[i],
                                           p->mesh[CREASE_ROLE_TE], p->map[0]->width,
                                           p->map[0]->height);
              fw[i] = crease_warp_image (p->yuv[i], fm[i]);
            }
          tile_held_step (&tiles[2], p, fm, fw);
          for (int i = 0; i < 3; i++)
            {
              crease_warp_map_free (fm[i]);
              crease_image_unref (fw[i]);
            }
        }
        crease_mesh_free (frozen);
      }
      for (int h = 0; h < 2; h++)
        tile_held_step (&tiles[h], p, p->map, p->warped);
      crease_mesh_free (prev_te);
      crease_mesh_free (prev_se);
      crease_landmarks_free (prev_lte);
      crease_landmarks_free (prev_lse);
    }
  printf ("held preview (vertices hold until the exact one is more than t away), over %d moves:\n",
          moves);
  for (int h = 0; h <= 2 * N_HOLD; h++)
    {
      printf ("  t %.2f px%s%s: vertices updated per move %.0f; te pixels whose maps changed "
              "%.1f %% (by te's vertices %.1f %%), their box %.1f %% of the grid; ",
              held[h].t, held[h].frozen ? ", se similarity frozen" : "",
              held[h].inside ? ", outside the face's outline held" : "",
              held[h].updated_sum / moves, 100 * held[h].dirty_sum / moves,
              100 * held[h].te_dirty_sum / moves, 100 * held[h].box_sum / moves);
      g_free (held[h].inside);
      printf ("largest map error %.3f px, moves with a fold %d\n", held[h].err_max,
              held[h].folds);
      crease_mesh_free (held[h].te);
      crease_mesh_free (held[h].se);
      for (int i = 0; i < 3; i++)
        crease_warp_map_free (held[h].map[i]);
    }
  printf ("held per %d px tile where holding would move a warped plane by more than eps:\n", TILE);
  for (int h = 0; h < 3; h++)
    {
      printf ("  eps %.2f grey%s: tiles updated per move %.1f %%, within the folds filter's 85 px of "
              "them %.1f %%; warped planes off the exact by at most %.2f grey, over eps at %.0f "
              "pixels a move\n", tiles[h].eps, h == 2 ? ", se similarity frozen" : "", 100 * tiles[h].dirty_sum / moves,
              100 * tiles[h].reach_sum / moves, tiles[h].err_max, tiles[h].err_over / moves);
      tile_held_free (&tiles[h]);
    }
  g_free (base0);
  crease_inputs_clear (&in);
  return 0;
}
