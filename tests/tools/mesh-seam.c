/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Probes a mesh model with the face's outline as a seam: how local a landmark's response gets,
 * and how far from today's placement and whether it folds, on one pair's exact run. */
#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crease-mesh-private.h"
#include "crease-pipeline-private.h"
#include "crease-topology-private.h"
#include "test-util.h"

/* The outline: the jaw 0-16 and the brows 26-17, a ring. */
static gboolean
in_outline (const CreasePoint *v, CreasePoint q)
{
  CreasePoint ring[27];
  int n = 0;

  for (int i = 0; i <= 16; i++)
    ring[n++] = v[i];
  for (int i = 26; i >= 17; i--)
    ring[n++] = v[i];
  return crease_point_in_polygon (ring, n, q.x, q.y);
}

static double *
vec (int n)
{
  return g_new0 (double, MAX (n, 0));
}

static guint8 *
flags (int n)
{
  return g_new0 (guint8, MAX (n, 0));
}

/* out = L v, the rest mesh's cotangent Laplacian as crease-mesh-place.c has it. */
static void
apply_l (const CreaseTopology *t, const double *v, double *out)
{
  const CreaseTopologyPrivate *priv = t->priv;

  for (int i = 0; i < t->n_vertices; i++)
    out[i] = priv->diag[i] * v[i];
  for (int e = 0; e < priv->n_edges; e++)
    {
      int a = priv->edges[2 * e], b = priv->edges[2 * e + 1];

      out[a] -= priv->weights[e] * v[b];
      out[b] -= priv->weights[e] * v[a];
    }
}

/* y = (L_RF)' W L_RF x on the free vertices (R: every vertex off the frame). */
static void
normal_apply (const CreaseTopology *t, const guint8 *free_v, const double *x, double *y,
              double *tmp)
{
  int n = t->n_vertices;

  apply_l (t, x, tmp);
  for (int i = 0; i < n; i++)
    tmp[i] = t->kind[i] == CREASE_VERTEX_FRAME ? 0 : tmp[i] * t->priv->inv_mass[i];
  apply_l (t, tmp, y);
  for (int i = 0; i < n; i++)
    if (!free_v[i])
      y[i] = 0;
}

/* The energy's minimiser over the vertices @free_v given @d on the others; @d's free
 * entries are overwritten. Conjugate gradients on the normal equations. Returns the
 * relative residual reached. */
static double
solve (const CreaseTopology *t, const guint8 *free_v, double *d)
{
  int n = t->n_vertices, it;
  double *known = vec (n), *b = vec (n), *x = vec (n);
  double *r = vec (n), *pp = vec (n), *ap = vec (n);
  double *tmp = vec (n), rr = 0, bb = 0;

  for (int i = 0; i < n; i++)
    known[i] = free_v[i] ? 0 : d[i];
  normal_apply (t, free_v, known, b, tmp);
  for (int i = 0; i < n; i++)
    {
      b[i] = free_v[i] ? -b[i] : 0;
      r[i] = pp[i] = b[i];
      rr += r[i] * r[i];
    }
  bb = rr;
  for (it = 0; it < 50000 && rr > 1e-20 * bb && bb > 0; it++)
    {
      double pap = 0, alpha, rr_new = 0;

      normal_apply (t, free_v, pp, ap, tmp);
      for (int i = 0; i < n; i++)
        pap += pp[i] * ap[i];
      alpha = rr / pap;
      for (int i = 0; i < n; i++)
        {
          x[i] += alpha * pp[i];
          r[i] -= alpha * ap[i];
          rr_new += r[i] * r[i];
        }
      for (int i = 0; i < n; i++)
        pp[i] = r[i] + rr_new / rr * pp[i];
      rr = rr_new;
    }
  for (int i = 0; i < n; i++)
    if (free_v[i])
      d[i] = x[i];
  g_free (known);
  g_free (b);
  g_free (x);
  g_free (r);
  g_free (pp);
  g_free (ap);
  g_free (tmp);
  return bb > 0 ? sqrt (rr / bb) : 0;
}

/* The seam model for one coordinate @d (known on landmarks, curves and frame): the
 * outside of the outline from the outline's landmarks and the frame alone, then the
 * inside with everything outside it fixed. */
static void
seam_solve (const CreaseTopology *t, const guint8 *inside, double *d)
{
  int n = t->n_vertices;
  guint8 *free_v = flags (n);
  double *d1 = g_memdup2 (d, sizeof (double) * MAX (n, 0));

  for (int i = 0; i < n; i++)
    free_v[i] = t->kind[i] != CREASE_VERTEX_FRAME && !(i <= 26 && i < t->n_landmarks);
  solve (t, free_v, d1);
  for (int i = 0; i < n; i++)
    {
      free_v[i] = t->kind[i] == CREASE_VERTEX_INTERIOR && inside[i];
      if (t->kind[i] == CREASE_VERTEX_INTERIOR && !inside[i])
        d[i] = d1[i];
    }
  solve (t, free_v, d);
  g_free (free_v);
  g_free (d1);
}

/* The te pixels where the field @g (interpolated over @mesh's triangles) is over @t. */
static double
share_over (CreasePipeline *p, const CreaseMesh *mesh, const double *g, double t)
{
  CreaseMesh *field = crease_mesh_copy (mesh);
  CreaseWarpMap *m;
  gsize over = 0, n;

  for (int v = 0; v < mesh->n_vertices; v++)
    field->vertices[v] = (CreasePoint) { fabs (g[v]), 0 };
  m = crease_warp_map_new (p->topology, field, mesh, p->map[0]->width, p->map[0]->height);
  n = (gsize) m->width * m->height;
  for (gsize i = 0; i < n; i++)
    over += m->sx[i] > t;
  crease_warp_map_free (m);
  crease_mesh_free (field);
  return (double) over / n;
}

static void
responses (CreasePipeline *p, const guint8 *inside, int lm)
{
  const CreaseTopology *t = p->topology;
  int n = t->n_vertices;
  double *g = vec (n), *h = vec (n), *c = vec (n), diff = 0;
  guint8 *free_v = flags (n);
  g_autoptr (GError) error = NULL;
  double res;

  if (!crease_mesh_responses (p->topology, &lm, 1, g, &error))
    g_error ("%s", error->message);
  for (int i = 0; i < n; i++)
    {
      free_v[i] = t->kind[i] == CREASE_VERTEX_INTERIOR;
      h[i] = c[i] = free_v[i] ? 0 : g[i];
    }
  res = solve (t, free_v, c);
  for (int i = 0; i < n; i++)
    diff = MAX (diff, fabs (c[i] - g[i]));
  printf ("check: this solver against CHOLMOD's response of landmark %d: largest difference "
          "%.2g (relative residual %.1g)\n", lm, diff, res);
  seam_solve (t, inside, h);
  for (int k = 0; k < 3; k++)
    {
      double th = (double[]) { 0.0125, 0.05, 0.25 }[k];

      printf ("unit response of landmark %d over %.4g: today %.1f %% of the te grid, seam %.1f %%\n",
              lm, th, 100 * share_over (p, p->mesh[CREASE_ROLE_TE], g, th),
              100 * share_over (p, p->mesh[CREASE_ROLE_TE], h, th));
    }
  g_free (g);
  g_free (h);
  g_free (c);
  g_free (free_v);
}

/* Places @role's mesh by the seam model from the same known vertices as today's, and
 * compares. Returns (transfer full) it. */
static CreaseMesh *
place (CreasePipeline *p, const guint8 *inside, CreaseRole role)
{
  const CreaseTopology *t = p->topology;
  const CreaseMesh *used = p->mesh[role];
  int n = t->n_vertices, inverted;
  CreasePoint *base = g_new (CreasePoint, MAX (n, 0));
  CreaseMesh *m = crease_mesh_copy (used);
  double *d[2] = { vec (n), vec (n) }, in_max = 0, out_max = 0, angle;
  gboolean target = role == CREASE_ROLE_TN || role == CREASE_ROLE_TE;

  if (target)
    for (int v = 0; v < n; v++)
      base[v] = (CreasePoint) { t->rest[v].x - p->topology_dx, t->rest[v].y - p->topology_dy };
  else
    crease_mesh_carry_rest (t, p->mesh_landmarks[role], CREASE_MESH_OWN_REST, base, NULL);
  for (int v = 0; v < n; v++)
    {
      d[0][v] = used->vertices[v].x - base[v].x;
      d[1][v] = used->vertices[v].y - base[v].y;
    }
  for (int c = 0; c < 2; c++)
    seam_solve (t, inside, d[c]);
  for (int v = 0; v < n; v++)
    {
      double e;

      m->vertices[v] = (CreasePoint) { base[v].x + d[0][v], base[v].y + d[1][v] };
      e = hypot (m->vertices[v].x - used->vertices[v].x, m->vertices[v].y - used->vertices[v].y);
      if (inside[v])
        in_max = MAX (in_max, e);
      else
        out_max = MAX (out_max, e);
    }
  crease_mesh_quality (t, m, &inverted, &angle);
  printf ("%s mesh by the seam model: %d folded triangles, smallest angle %.2f deg (today %.2f); "
          "vertices moved from today's by at most %.2f px inside the outline, %.2f outside\n",
          crease_role_names[role], inverted, angle, p->min_angle[role], in_max, out_max);
  g_free (base);
  g_free (d[0]);
  g_free (d[1]);
  return m;
}

/* Saves @path: F_tn's Y warped through today's te mesh (left) and the seam's (right);
 * below, F_tn's own Y and where the two differ by over 2 grey levels. */
static void
save_warps (CreasePipeline *p, const CreaseMesh *seam, const char *path)
{
  const CreaseMesh *tn = p->mesh[CREASE_ROLE_TN];
  CreaseWarpMap *a = crease_warp_map_new (p->topology, tn, p->mesh[CREASE_ROLE_TE],
                                          p->map[0]->width, p->map[0]->height);
  CreaseWarpMap *b = crease_warp_map_new (p->topology, tn, seam, a->width, a->height);
  g_autoptr (CreaseImage) wa = crease_warp_image (p->yuv[CREASE_ROLE_TN], a);
  g_autoptr (CreaseImage) wb = crease_warp_image (p->yuv[CREASE_ROLE_TN], b);
  g_autoptr (CreaseImage) out = crease_image_new (2 * a->width, 2 * a->height, 1);
  g_autoptr (GError) error = NULL;
  const float *ya = crease_image_plane (wa, 0), *yb = crease_image_plane (wb, 0);
  int w = a->width;

  for (int y = 0; y < a->height; y++)
    for (int x = 0; x < w; x++)
      {
        float u = ya[(gsize) y * w + x], v = yb[(gsize) y * w + x];

        out->data[(gsize) y * 2 * w + x] = u;
        out->data[(gsize) y * 2 * w + w + x] = v;
        out->data[(gsize) (a->height + y) * 2 * w + x] =
          crease_image_plane (p->yuv[CREASE_ROLE_TN], 0)[(gsize) y * w + x];
        out->data[(gsize) (a->height + y) * 2 * w + w + x] = fabsf (v - u) > 2 ? 255 : 0;
      }
  if (!crease_image_save (out, path, &error))
    g_error ("%s", error->message);
  crease_warp_map_free (a);
  crease_warp_map_free (b);
}

int
main (int argc, char **argv)
{
  const char *src = argc > 1 ? argv[1] : "136", *dst = argc > 2 ? argv[2] : "002";
  CreaseInputs in;
  g_autoptr (GError) error = NULL;
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (CreaseResult) r = NULL;
  guint8 *inside;

  test_load_pair (src, dst, FALSE, &in);
  r = crease_pipeline_run (p, &in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, NULL, &error);
  if (r == NULL)
    g_error ("%s", error->message);
  printf ("%s -> %s: %d vertices\n", src, dst, p->topology->n_vertices);
  inside = flags (p->topology->n_vertices);
  for (int v = 0; v < p->topology->n_vertices; v++)
    inside[v] = in_outline (p->topology->rest, p->topology->rest[v]);
  responses (p, inside, 48);
  for (int role = 0; role < CREASE_N_ROLES; role++)
    {
      CreaseMesh *m = place (p, inside, role);

      if (role == CREASE_ROLE_TE && g_getenv ("MESH_SEAM_PNG"))
        save_warps (p, m, g_getenv ("MESH_SEAM_PNG"));
      crease_mesh_free (m);
    }
  g_free (inside);
  crease_inputs_clear (&in);
  return 0;
}
