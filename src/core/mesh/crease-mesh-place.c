/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3: elastic placement of the shared topology on each image, fold check. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>
#include <cholmod.h>

#include "crease-error.h"
#include "crease-mesh.h"
#include "crease-mesh-private.h"
#include "crease-topology-private.h"
#include "crease-transfer.h"

/* Which landmarks a set of folded (or degenerate) triangles is blamed on. */
typedef struct {
  int n_bad;
  int *votes;        /* per landmark: bad triangles it is a vertex of, or nearest to */
  double *score;     /* per landmark: how it ranks as a cause */
} Blame;

int
crease_topology_nearest_landmark (const CreaseTopology *topology, const int *v,
                                  const int *skip, int n_skip, const gboolean *held)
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
      gboolean skipped = held != NULL && held[i];
      double dist = crease_mesh_distance (&centre, &topology->rest[i]);

      for (int k = 0; k < n_skip; k++)
        skipped |= skip[k] == i;
      if (!skipped && dist < best_d)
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
          mine[n_mine] = crease_topology_nearest_landmark (topology, v, mine, n_mine, NULL);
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
    return g_strdup_printf (_("landmark %d (%s)"), a, crease_mesh_part_name (a));
  if (g_str_equal (crease_mesh_part_name (a), crease_mesh_part_name (b)))
    return g_strdup_printf (_("landmarks %d and %d (%s)"), a, b, crease_mesh_part_name (a));
  return g_strdup_printf (_("landmarks %d and %d (%s, %s)"), a, b, crease_mesh_part_name (a),
                          crease_mesh_part_name (b));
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
               _("In the %s, %s cross over: the mesh folds between them. Move them apart."),
               what ? what : "mesh", who);
  g_free (who);
  blame_clear (&b);
  return FALSE;
}

/* The rest mesh must be positive in floating point too, not only on the snapped grid
 * the triangulation ran on: only landmarks closer than the grid step can break that. */
gboolean
crease_topology_check_rest (CreaseTopology *topology, GError **error)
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
               _("In the target neutral, %s lie almost on top of each other: move them "
               "apart."), who);
  g_free (who);
  blame_clear (&b);
  return FALSE;
}

/* The elastic model: the displacement d from the rest mesh minimises the discrete
 * bi-Laplacian energy  E(d) = sum over vertices i off the frame of |(L d)_i|^2 / M_i,
 * L the cotangent Laplacian and M the lumped (third of the triangle areas) mass of the
 * rest mesh, with the landmark and frame displacements fixed. Its normal equations
 * L_If' W L_If d_f = -L_If' W L_Ik d_k are one sparse SPD system with two right-hand
 * sides. Like the harmonic energy (L d = 0) it is linear, smooth and gives back affine
 * fields exactly (L d = 0 off the frame), but it does not pile a landmark's motion onto
 * its one-ring, where the harmonic one folds: on the London faces harmonic placement
 * folded 300 of 512, this 2. (The brief suggested harmonic; §3 allows any smooth,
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
                   _("The mesh's elastic system could not be factorised (CHOLMOD status %d)."),
                   priv->common.status);
    }
  return ok;
}

/* -L_If' W L_Ik d_k for one coordinate: r = L_Ik d_k on the rows off the frame, then
 * -L_If' W r into @b (n_interior). @d holds the displacement of every known (landmark
 * and frame) vertex; the interior entries are not read. Returns whether r is not 0. */
static gboolean
rhs_column (const CreaseTopology *topology, const double *d, double *b)
{
  const CreaseTopologyPrivate *priv = topology->priv;
  int n = topology->n_vertices;
  double *r = g_new0 (double, n);
  gboolean any = FALSE;

  for (int v = 0; v < n; v++)
    if (topology->kind[v] != CREASE_VERTEX_FRAME && priv->interior_index[v] < 0)
      r[v] = priv->diag[v] * d[v];
  for (int e = 0; e < priv->n_edges; e++)
    for (int k = 0; k < 2; k++)
      {
        int i = priv->edges[2 * e + k], j = priv->edges[2 * e + 1 - k];

        if (topology->kind[i] == CREASE_VERTEX_FRAME || priv->interior_index[j] >= 0)
          continue;
        r[i] -= priv->weights[e] * d[j];
      }
  for (int v = 0; v < n; v++)
    {
      int f = priv->interior_index[v];
      if (f >= 0)
        b[f] -= priv->diag[v] * priv->inv_mass[v] * r[v];
    }
  for (int e = 0; e < priv->n_edges; e++)
    for (int k = 0; k < 2; k++)
      {
        int f = priv->interior_index[priv->edges[2 * e + k]], i = priv->edges[2 * e + 1 - k];

        if (f < 0 || topology->kind[i] == CREASE_VERTEX_FRAME)
          continue;
        b[f] += priv->weights[e] * priv->inv_mass[i] * r[i];
      }
  for (int v = 0; v < n && !any; v++)
    any = r[v] != 0;
  g_free (r);
  return any;
}

/* Solves for @n_cols displacement fields at once: column c of @known (n_vertices each)
 * gives the known vertices' displacements, and its interior entries are overwritten
 * with the solution. */
static gboolean
solve_columns (CreaseTopology *topology, double *const *known, int n_cols, GError **error)
{
  CreaseTopologyPrivate *priv = topology->priv;
  cholmod_dense *b, *x;
  gboolean any = FALSE;

  if (priv->n_interior == 0)
    return TRUE;
  if (!ensure_factor (topology, priv, error))
    return FALSE;
  b = cholmod_zeros (priv->n_interior, n_cols, CHOLMOD_REAL, &priv->common);
  if (b == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, _("Out of memory for the mesh."));
      return FALSE;
    }
  for (int c = 0; c < n_cols; c++)
    any |= rhs_column (topology, known[c], (double *) b->x + c * b->d);
  /* The rest mesh comes back exactly when nothing moved. */
  if (!any)
    {
      for (int c = 0; c < n_cols; c++)
        for (int v = 0; v < topology->n_vertices; v++)
          if (priv->interior_index[v] >= 0)
            known[c][v] = 0;
      cholmod_free_dense (&b, &priv->common);
      return TRUE;
    }
  x = cholmod_solve (CHOLMOD_A, priv->factor, b, &priv->common);
  cholmod_free_dense (&b, &priv->common);
  if (x == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("The mesh's elastic system could not be solved (CHOLMOD status %d)."),
                   priv->common.status);
      return FALSE;
    }
  for (int c = 0; c < n_cols; c++)
    for (int v = 0; v < topology->n_vertices; v++)
      {
        int row = priv->interior_index[v];
        if (row >= 0)
          known[c][v] = ((double *) x->x)[row + c * x->d];
      }
  cholmod_free_dense (&x, &priv->common);
  return TRUE;
}

gboolean
crease_mesh_solve_around (CreaseTopology *topology, const CreasePoint *base,
                          CreasePoint *vertices, GError **error)
{
  int n = topology->n_vertices;
  double *d[2] = { g_new (double, n), g_new (double, n) };
  gboolean ok;

  for (int v = 0; v < n; v++)
    {
      d[0][v] = vertices[v].x - base[v].x;
      d[1][v] = vertices[v].y - base[v].y;
    }
  ok = solve_columns (topology, d, 2, error);
  for (int v = 0; ok && v < n; v++)
    if (topology->kind[v] == CREASE_VERTEX_INTERIOR)
      {
        vertices[v].x = base[v].x + d[0][v];
        vertices[v].y = base[v].y + d[1][v];
      }
  g_free (d[0]);
  g_free (d[1]);
  return ok;
}

gboolean
crease_mesh_solve_interior (CreaseTopology *topology, CreasePoint *vertices, GError **error)
{
  return crease_mesh_solve_around (topology, topology->rest, vertices, error);
}

gboolean
crease_mesh_responses (CreaseTopology *topology, const int *landmarks, int n, double *g,
                       GError **error)
{
  int nv = topology->n_vertices;
  double **cols = g_new (double *, MAX (n, 1));
  gboolean ok;

  memset (g, 0, sizeof (double) * nv * n);
  for (int k = 0; k < n; k++)
    {
      cols[k] = g + (gsize) k * nv;
      cols[k][landmarks[k]] = 1;
      /* A lip-curve vertex follows its landmarks by its blend's weights. */
      for (int c = 0; c < topology->priv->n_curve; c++)
        for (int j = 0; j < 4; j++)
          if (topology->priv->curve_which[4 * c + j] == landmarks[k])
            cols[k][topology->priv->curve_vertex[c]] += topology->priv->curve_weight[4 * c + j];
    }
  ok = n == 0 || solve_columns (topology, cols, n, error);
  g_free (cols);
  return ok;
}

/* doc/algorithm.md §3 (revised): each image's rest mesh is its own. The base mesh is
 * carried onto an image by the least-squares similarity of its landmarks onto that
 * image's (identity on F_tn's own grid), and only the difference from that is solved
 * for: a face in any frame, of any size, rolled or off-centre, moves only the mesh around
 * it, since the energy is zero on a similarity. The frame vertices stay where the
 * similarity puts them, which may be off that image's frame: the resampling clamps at the
 * image's border. (The first "frame vertices on that image's frame" would stretch the
 * background between the face and a frame of another shape; we keep them on F_tn's frame
 * for tn and te only, where the result's grid must be covered.) */
void
crease_mesh_carry_rest (const CreaseTopology *topology, const CreaseLandmarks *landmarks,
                        CreaseMeshRest rest, CreasePoint *base, double *scale)
{
  CreaseLandmarks from = { topology->n_landmarks, topology->rest, NULL };
  int *all = g_new (int, topology->n_landmarks);
  CreaseAffine s;

  if (rest == CREASE_MESH_TARGET_GRID)
    {
      memcpy (base, topology->rest, sizeof (CreasePoint) * topology->n_vertices);
      if (scale)
        *scale = 1;
      g_free (all);
      return;
    }
  for (int i = 0; i < topology->n_landmarks; i++)
    all[i] = i;
  s = crease_similarity_fit (&from, landmarks, all, topology->n_landmarks);
  for (int v = 0; v < topology->n_vertices; v++)
    base[v] = crease_affine_apply (&s, topology->rest[v]);
  if (scale)
    *scale = hypot (s.m[0], s.m[3]);
  g_free (all);
}

/* Landmarks outside the image are not refused here: they fold the mesh against its
 * frame, and the fold check names them. */
static CreaseMesh *
place (CreaseTopology *topology, const CreaseLandmarks *landmarks, CreaseMeshRest rest,
       const char *what, GError **error)
{
  CreaseMesh *mesh;
  CreasePoint *base;

  g_return_val_if_fail (topology != NULL && landmarks != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  if (!crease_mesh_check_landmarks (landmarks, topology->n_landmarks, 0, 0, what, error))
    return NULL;

  mesh = g_new0 (CreaseMesh, 1);
  mesh->n_vertices = topology->n_vertices;
  mesh->vertices = g_new (CreasePoint, topology->n_vertices);
  base = g_new (CreasePoint, topology->n_vertices);
  crease_mesh_carry_rest (topology, landmarks, rest, base, NULL);
  memcpy (mesh->vertices, base, sizeof (CreasePoint) * topology->n_vertices);
  memcpy (mesh->vertices, landmarks->points, sizeof (CreasePoint) * landmarks->n);
  crease_topology_place_curves (topology, mesh->vertices);
  if (!crease_mesh_solve_around (topology, base, mesh->vertices, error))
    g_clear_pointer (&mesh, crease_mesh_free);
  g_free (base);
  return mesh;
}

CreaseMesh *
crease_mesh_place_unchecked (CreaseTopology *topology, const CreaseLandmarks *landmarks,
                             CreaseMeshRest rest, GError **error)
{
  return place (topology, landmarks, rest, "image", error);
}

CreaseMesh *
crease_mesh_place (CreaseTopology *topology, const CreaseLandmarks *landmarks,
                   CreaseMeshRest rest, const char *what, GError **error)
{
  CreaseMesh *mesh = place (topology, landmarks, rest, what ? what : "image", error);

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
