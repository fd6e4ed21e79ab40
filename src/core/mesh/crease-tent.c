/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §13: the tent geometry, V_te by transferring each landmark's one-ring
 * deformation and solving one sparse least-squares system for the positions. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <cholmod.h>
#include <math.h>

#include "crease-delaunay.h"
#include "crease-error.h"
#include "crease-repair.h"
#include "crease-tent.h"
#include "crease-transfer.h"

/* As doc/algorithm.md §2.5: an edge shorter than this fraction of its face's IOD is not
 * measured (a closed mouth's inner lip). */
#define SHORT_FRACTION 0.05
/* The gauge: the system is solved with this landmark (the nose tip) held, then shifted. */
#define GAUGE 30

int *
crease_tent_edges (const CreaseLandmarks *tn, int *n_edges)
{
  double x0, y0, x1, y1, m;
  g_autofree int *ids = g_new (int, tn->n);
  g_autofree int *landmark = NULL;
  g_autofree int *tri = NULL;
  g_autoptr (GHashTable) seen = g_hash_table_new (NULL, NULL);
  GArray *edges = g_array_new (FALSE, FALSE, sizeof (int));
  CreaseDelaunay *dt;
  int n_tri, n_v;

  crease_points_bounds (tn->points, tn->n, &x0, &y0, &x1, &y1);
  /* Corners far out, so that the landmarks' own Delaunay edges are nearly all there. */
  m = 4 * MAX (MAX (x1 - x0, y1 - y0), 1.0);
  dt = crease_delaunay_new (x0 - m, y0 - m, x1 + m, y1 + m);
  crease_delaunay_insert_many (dt, tn->points, tn->n, ids);
  n_v = crease_delaunay_n_vertices (dt);
  landmark = g_new (int, n_v);
  for (int v = 0; v < n_v; v++)
    landmark[v] = -1;
  for (int i = 0; i < tn->n; i++)
    if (ids[i] >= 0)
      landmark[ids[i]] = i;
  tri = crease_delaunay_triangles (dt, &n_tri, NULL);
  crease_delaunay_free (dt);
  for (int t = 0; t < n_tri; t++)
    for (int k = 0; k < 3; k++)
      {
        int a = landmark[tri[3 * t + k]], b = landmark[tri[3 * t + (k + 1) % 3]];
        guint key;

        if (a < 0 || b < 0)
          continue;
        key = (guint) (MIN (a, b) * 1024 + MAX (a, b));
        if (!g_hash_table_add (seen, GUINT_TO_POINTER (key + 1)))
          continue;
        g_array_append_val (edges, (int) { MIN (a, b) });
        g_array_append_val (edges, (int) { MAX (a, b) });
      }
  /* A landmark on another's place (same snapped position) is tied to it by an edge. */
  for (int i = 0; i < tn->n; i++)
    if (ids[i] < 0)
      {
        int other = landmark[-1 - ids[i]];
        g_array_append_val (edges, (int) { MIN (i, other) });
        g_array_append_val (edges, (int) { MAX (i, other) });
      }
  *n_edges = edges->len / 2;
  return (int *) g_array_free (edges, FALSE);
}

typedef struct {
  double m[4];   /* row-major 2x2 */
} Mat2;

typedef struct {
  const CreaseLandmarks *s, *se, *t;
  int *edges, n_edges;
  double short_s, short_t, rho;
  Mat2 *a;          /* per landmark */
  int n_weak;       /* tents with a direction not measured */
  int first_weak;
} Tents;

static CreasePoint
diff (const CreaseLandmarks *l, int i, int j)
{
  return (CreasePoint) { l->points[j].x - l->points[i].x, l->points[j].y - l->points[i].y };
}

/* Directions of the symmetric 2x2 G with too small an eigenvalue get a pseudo-edge that
 * does not deform: G and P both gain tau n n'. */
static gboolean
fill_weak (double g[4], double p[4], double tau)
{
  double tr = g[0] + g[3], det = g[0] * g[3] - g[1] * g[1];
  double disc = sqrt (MAX (tr * tr / 4 - det, 0.0));
  double lambda[2] = { tr / 2 - disc, tr / 2 + disc };
  gboolean weak = FALSE;

  for (int k = 0; k < 2; k++)
    {
      double nx, ny, len;

      if (lambda[k] >= tau)
        continue;
      /* Eigenvector of lambda: (g01, lambda - g00) or (lambda - g11, g01). */
      nx = g[1];
      ny = lambda[k] - g[0];
      if (hypot (nx, ny) < 1e-12 * MAX (tr, 1.0))
        {
          nx = lambda[k] - g[3];
          ny = g[1];
        }
      len = hypot (nx, ny);
      if (len < 1e-12 * MAX (tr, 1.0))
        {
          nx = k == 0;
          ny = k == 1;
          len = 1.0;
        }
      nx /= len;
      ny /= len;
      g[0] += tau * nx * nx, g[1] += tau * nx * ny, g[2] += tau * nx * ny, g[3] += tau * ny * ny;
      p[0] += tau * nx * nx, p[1] += tau * nx * ny, p[2] += tau * nx * ny, p[3] += tau * ny * ny;
      weak = TRUE;
    }
  return weak;
}

/* A_i = (sum ê e')(sum e e')^-1 over the measurable source edges of i's one-ring. */
static void
fit_tents (Tents *tt)
{
  int n = tt->s->n;
  g_autofree Mat2 *gm = g_new0 (Mat2, n);
  g_autofree Mat2 *pm = g_new0 (Mat2, n);

  for (int e = 0; e < tt->n_edges; e++)
    for (int k = 0; k < 2; k++)
      {
        int i = tt->edges[2 * e + k], j = tt->edges[2 * e + 1 - k];
        CreasePoint es = diff (tt->s, i, j), ee = diff (tt->se, i, j);

        if (!(hypot (es.x, es.y) >= tt->short_s))
          continue;
        gm[i].m[0] += es.x * es.x, gm[i].m[1] += es.x * es.y, gm[i].m[3] += es.y * es.y;
        pm[i].m[0] += ee.x * es.x, pm[i].m[1] += ee.x * es.y;
        pm[i].m[2] += ee.y * es.x, pm[i].m[3] += ee.y * es.y;
      }
  for (int i = 0; i < n; i++)
    {
      double det;

      gm[i].m[2] = gm[i].m[1];
      if (fill_weak (gm[i].m, pm[i].m, tt->short_s * tt->short_s / 4))
        {
          if (tt->n_weak++ == 0)
            tt->first_weak = i;
        }
      det = gm[i].m[0] * gm[i].m[3] - gm[i].m[1] * gm[i].m[2];
      /* P G^-1, G^-1 = [g3 -g1; -g2 g0] / det */
      tt->a[i].m[0] = (pm[i].m[0] * gm[i].m[3] - pm[i].m[1] * gm[i].m[2]) / det;
      tt->a[i].m[1] = (-pm[i].m[0] * gm[i].m[1] + pm[i].m[1] * gm[i].m[0]) / det;
      tt->a[i].m[2] = (pm[i].m[2] * gm[i].m[3] - pm[i].m[3] * gm[i].m[2]) / det;
      tt->a[i].m[3] = (-pm[i].m[2] * gm[i].m[1] + pm[i].m[3] * gm[i].m[0]) / det;
    }
}

/* The target vector of edge i -> j in i's tent: A_i (t_j - t_i), and where either
 * neutral's edge is too short to carry a shape, also the source's change that A_i does
 * not explain, scaled to the target: rho (ê - A_i e). */
static CreasePoint
edge_target (const Tents *tt, int i, int j)
{
  const double *a = tt->a[i].m;
  CreasePoint et = diff (tt->t, i, j), es = diff (tt->s, i, j), ee = diff (tt->se, i, j);
  CreasePoint d = { a[0] * et.x + a[1] * et.y, a[2] * et.x + a[3] * et.y };

  if (!(hypot (es.x, es.y) >= tt->short_s) || !(hypot (et.x, et.y) >= tt->short_t))
    {
      d.x += tt->rho * (ee.x - (a[0] * es.x + a[1] * es.y));
      d.y += tt->rho * (ee.y - (a[2] * es.x + a[3] * es.y));
    }
  return d;
}

static int
row_of (int v)
{
  return v < GAUGE ? v : v == GAUGE ? -1 : v - 1;
}

/* min sum over the directed edges |(x_j - x_i) - d_ij|^2 with x_GAUGE = t_GAUGE: the
 * normal equations D D' u = D c of the unknowns' incidence D, by CHOLMOD's factorisation
 * of D D' from D. Writes every position into @x. */
static gboolean
solve_positions (const Tents *tt, CreasePoint *x, GError **error)
{
  int n = tt->t->n, m = 2 * tt->n_edges;
  cholmod_common common;
  cholmod_triplet *trip;
  cholmod_sparse *d = NULL;
  cholmod_factor *f = NULL;
  cholmod_dense *c = NULL, *b = NULL, *u = NULL;
  CreasePoint fixed = tt->t->points[GAUGE];
  double alpha[2] = { 1, 0 }, beta[2] = { 0, 0 };
  gboolean ok = FALSE;

  cholmod_start (&common);
  common.print = 0;
  trip = cholmod_allocate_triplet (n - 1, m, 2 * m, 0, CHOLMOD_REAL, &common);
  c = cholmod_zeros (m, 2, CHOLMOD_REAL, &common);
  if (trip == NULL || c == NULL)
    goto out;
  for (int e = 0, col = 0; e < tt->n_edges; e++)
    for (int k = 0; k < 2; k++, col++)
      {
        int i = tt->edges[2 * e + k], j = tt->edges[2 * e + 1 - k];
        CreasePoint dij = edge_target (tt, i, j);
        double *cx = (double *) c->x, *cy = cx + c->d;

        cx[col] = dij.x;
        cy[col] = dij.y;
        if (row_of (j) >= 0)
          {
            ((int *) trip->i)[trip->nnz] = row_of (j);
            ((int *) trip->j)[trip->nnz] = col;
            ((double *) trip->x)[trip->nnz++] = 1.0;
          }
        else
          cx[col] -= fixed.x, cy[col] -= fixed.y;
        if (row_of (i) >= 0)
          {
            ((int *) trip->i)[trip->nnz] = row_of (i);
            ((int *) trip->j)[trip->nnz] = col;
            ((double *) trip->x)[trip->nnz++] = -1.0;
          }
        else
          cx[col] += fixed.x, cy[col] += fixed.y;
      }
  d = cholmod_triplet_to_sparse (trip, trip->nnz, &common);
  b = cholmod_zeros (n - 1, 2, CHOLMOD_REAL, &common);
  if (d == NULL || b == NULL || !cholmod_sdmult (d, 0, alpha, beta, c, b, &common))
    goto out;
  f = cholmod_analyze (d, &common);
  if (f == NULL || !cholmod_factorize (d, f, &common) || common.status != CHOLMOD_OK)
    goto out;
  u = cholmod_solve (CHOLMOD_A, f, b, &common);
  if (u == NULL)
    goto out;
  for (int v = 0; v < n; v++)
    {
      int r = row_of (v);
      x[v] = r < 0 ? fixed : (CreasePoint) { ((double *) u->x)[r], ((double *) u->x)[r + u->d] };
    }
  ok = TRUE;
out:
  if (!ok)
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                 _("The tent geometry's system could not be solved (CHOLMOD status %d): "
                   "choose the DaWF geometry"), common.status);
  cholmod_free_triplet (&trip, &common);
  cholmod_free_sparse (&d, &common);
  cholmod_free_factor (&f, &common);
  cholmod_free_dense (&c, &common);
  cholmod_free_dense (&b, &common);
  cholmod_free_dense (&u, &common);
  cholmod_finish (&common);
  return ok;
}

static double
signed_area (const CreasePoint *p, int a, int b, int c)
{
  return (p[b].x - p[a].x) * (p[c].y - p[a].y) - (p[b].y - p[a].y) * (p[c].x - p[a].x);
}

/* Triangles of the landmark triangulation that the solution folds (doc/algorithm.md §3's
 * rule: under 10^-3 of the neutral's signed area); @first gets one landmark of the first. */
static int
count_folds (const CreaseLandmarks *tn, const CreasePoint *x, const int *edges, int n_edges,
             int *first)
{
  g_autofree char *adj = g_new0 (char, tn->n * tn->n);
  int folds = 0;

  for (int e = 0; e < n_edges; e++)
    {
      adj[edges[2 * e] * tn->n + edges[2 * e + 1]] = 1;
      adj[edges[2 * e + 1] * tn->n + edges[2 * e]] = 1;
    }
  for (int a = 0; a < tn->n; a++)
    for (int b = a + 1; b < tn->n; b++)
      for (int c = b + 1; c < tn->n && adj[a * tn->n + b]; c++)
        {
          double base;

          if (!adj[b * tn->n + c] || !adj[a * tn->n + c])
            continue;
          base = signed_area (tn->points, a, b, c);
          if (base == 0.0 || signed_area (x, a, b, c) / base >= 1e-3)
            continue;
          if (folds++ == 0)
            *first = a;
        }
  return folds;
}

static void
warn (GPtrArray *warnings, const char *format, ...) G_GNUC_PRINTF (2, 3);

static void
warn (GPtrArray *warnings, const char *format, ...)
{
  va_list ap;

  if (warnings == NULL)
    return;
  va_start (ap, format);
  g_ptr_array_add (warnings, g_strdup_vprintf (format, ap));
  va_end (ap);
}

CreaseLandmarks *
crease_tent_transfer (const CreaseLandmarks *sn, const CreaseLandmarks *se,
                      const CreaseLandmarks *tn, GPtrArray *warnings, GError **error)
{
  g_auto (CreaseTransferFrames) fr = { 0 };
  g_autofree CreasePoint *x = NULL;
  g_autofree Mat2 *a = NULL;
  CreasePoint cx, ct;
  Tents tt = { 0 };
  CreaseLandmarks *te;
  int folds, first = 0;

  g_return_val_if_fail (sn != NULL && se != NULL && tn != NULL, NULL);
  if (!crease_transfer_frames (sn, se, tn, &fr, error))
    return NULL;
  tt.s = fr.sn;
  tt.se = fr.se;
  tt.t = fr.tn;
  tt.short_s = SHORT_FRACTION * crease_landmarks_iod (sn);
  tt.short_t = SHORT_FRACTION * crease_landmarks_iod (tn);
  tt.rho = crease_landmarks_iod (tn) / crease_landmarks_iod (sn);
  tt.edges = crease_tent_edges (fr.tn, &tt.n_edges);
  a = g_new0 (Mat2, tn->n);
  tt.a = a;
  x = g_new (CreasePoint, tn->n);
  fit_tents (&tt);
  if (!solve_positions (&tt, x, error))
    {
      g_free (tt.edges);
      return NULL;
    }
  /* The energy does not see a translation: the stable points' centroid stays put. */
  cx = (CreasePoint) { 0, 0 };
  for (int k = 0; k < 8; k++)
    cx.x += x[crease_stable_points[k]].x / 8, cx.y += x[crease_stable_points[k]].y / 8;
  ct = crease_landmarks_centroid (fr.tn, crease_stable_points, 8);
  for (int v = 0; v < tn->n; v++)
    x[v].x += ct.x - cx.x, x[v].y += ct.y - cx.y;
  folds = count_folds (fr.tn, x, tt.edges, tt.n_edges, &first);
  g_free (tt.edges);
  if (tt.n_weak > 0)
    warn (warnings,
          _("The tent geometry could not measure how %d landmark(s) deform (first %d): "
            "too few of their edges in the source neutral are longer than %.0f%% of the "
            "eye distance, so they keep their shape across"),
          tt.n_weak, tt.first_weak, 100 * SHORT_FRACTION);
  if (folds > 0)
    {
      warn (warnings,
            _("The tent geometry folded %d landmark triangle(s) (first at landmark %d): "
              "the DaWF geometry (eq. 1) is used instead"),
            folds, first);
      return crease_transfer (sn, se, tn, warnings, error);
    }
  te = crease_landmarks_new (tn->n);
  for (int v = 0; v < tn->n; v++)
    te->points[v] = crease_affine_apply (&fr.back, x[v]);
  crease_landmarks_hold_closed (te, tn);
  return te;
}
