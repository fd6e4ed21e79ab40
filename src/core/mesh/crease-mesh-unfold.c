/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3: the least change of the landmarks that unfolds a mesh, and the
 * mesh quality figures of the report (§9). */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-mesh.h"
#include "crease-mesh-private.h"
#include "crease-topology-private.h"

/* A triangle under TRIGGER times its base area counts as folded; the change lifts the
 * ones it watches to TARGET times it, so that rounding and the curvature of the area
 * (a quadratic) leave them clear of the trigger. */
#define TRIGGER 1e-3
#define TARGET 0.02
#define MAX_ROUNDS 40
/* From this round on, a fold that the landmarks found so far cannot lift brings in
 * their neighbours on the mesh. */
#define GROW_ROUND 8
#define QP_SWEEPS 4000
/* The bounds of one unfolding, whatever the landmarks: multiply-adds of the least-change
 * solver over all rounds (the largest unfolding of the repair tests, test-repair-frames,
 * takes 7.1e6; a fuzzed tangle took minutes), and time (a backstop). Past either, the
 * fold is refused. */
#define WORK_BUDGET 2e8
#define TIME_BUDGET_US (2 * G_USEC_PER_SEC)

typedef struct {
  CreaseTopology *topology;
  int nv, nl;
  const gboolean *hand;   /* NULL, or per landmark: placed by hand, never moved */
  double *floor;          /* per triangle: TRIGGER x its base area */
  double *goal;           /* per triangle: TARGET x its base area */
  GArray *movable;        /* int: landmark indices free to move */
  int *slot;              /* per landmark: its place in movable, or -1 */
  double *g;              /* nv responses per movable landmark */
  gsize g_size;
  GArray *watch;          /* int: the triangles constrained */
  gboolean *watched;
  double *delta;          /* 2 per movable: the change so far */
  CreasePoint *p0, *p;    /* the mesh before the change, and with it */
  double work_left;       /* WORK_BUDGET, spent by least_change() */
  gint64 deadline;        /* monotonic time, TIME_BUDGET_US from the start */
  gboolean exhausted;     /* a bound was reached */
} Unfold;

static double
area_of (const CreaseTopology *topology, const CreasePoint *v, int t)
{
  return crease_triangle_area (topology, v, t);
}

static void
unfold_init (Unfold *u, CreaseTopology *topology, const CreaseMesh *mesh,
             const CreaseLandmarks *landmarks, CreaseMeshRest rest)
{
  CreasePoint *base = g_new (CreasePoint, topology->n_vertices);

  memset (u, 0, sizeof *u);
  u->topology = topology;
  u->nv = topology->n_vertices;
  u->nl = topology->n_landmarks;
  u->hand = landmarks->hand;
  crease_mesh_carry_rest (topology, landmarks, rest, base, NULL);
  u->floor = g_new (double, topology->n_triangles);
  u->goal = g_new (double, topology->n_triangles);
  for (int t = 0; t < topology->n_triangles; t++)
    {
      double a = fabs (area_of (topology, base, t));
      u->floor[t] = TRIGGER * a;
      u->goal[t] = TARGET * a;
    }
  g_free (base);
  u->movable = g_array_new (FALSE, FALSE, sizeof (int));
  u->slot = g_new (int, u->nl);
  for (int i = 0; i < u->nl; i++)
    u->slot[i] = -1;
  u->watch = g_array_new (FALSE, FALSE, sizeof (int));
  u->watched = g_new0 (gboolean, topology->n_triangles);
  u->p0 = g_memdup2 (mesh->vertices, sizeof (CreasePoint) * u->nv);
  u->p = g_memdup2 (mesh->vertices, sizeof (CreasePoint) * u->nv);
}

static void
unfold_clear (Unfold *u)
{
  g_free (u->floor);
  g_free (u->goal);
  g_array_unref (u->movable);
  g_free (u->slot);
  g_free (u->g);
  g_array_unref (u->watch);
  g_free (u->watched);
  g_free (u->delta);
  g_free (u->p0);
  g_free (u->p);
}

/* Whether landmark @l may move: the user did not place it by hand. */
static gboolean
movable (const Unfold *u, int l)
{
  return u->hand == NULL || !u->hand[l];
}

static gboolean
bad (const Unfold *u, int t)
{
  return !(area_of (u->topology, u->p, t) > u->floor[t]);
}

static void
want (GArray *wanted, int landmark)
{
  for (guint k = 0; k < wanted->len; k++)
    if (g_array_index (wanted, int, k) == landmark)
      return;
  g_array_append_val (wanted, landmark);
}

/* The landmarks a bad triangle brings in: its own landmark vertices, topped up with
 * the nearest ones to two; from GROW_ROUND on, also their landmark neighbours. */
static void
wanted_for (const Unfold *u, int t, gboolean grow, GArray *wanted)
{
  const CreaseTopology *topology = u->topology;
  const CreaseTopologyPrivate *priv = topology->priv;
  const int *v = topology->triangles + 3 * t;
  int mine[3], n_mine = 0;

  for (int k = 0; k < 3; k++)
    if (topology->kind[v[k]] == CREASE_VERTEX_LANDMARK && movable (u, v[k]))
      mine[n_mine++] = v[k];
  while (n_mine < 2)
    {
      int next = crease_topology_nearest_landmark (topology, v, mine, n_mine, u->hand);

      if (next < 0)
        break;
      mine[n_mine++] = next;
    }
  for (int k = 0; k < n_mine; k++)
    want (wanted, mine[k]);
  if (!grow)
    return;
  for (int e = 0; e < priv->n_edges; e++)
    for (int s = 0; s < 2; s++)
      {
        int a = priv->edges[2 * e + s], b = priv->edges[2 * e + 1 - s];

        for (int k = 0; k < n_mine; k++)
          if (a == mine[k] && b < u->nl && movable (u, b))
            want (wanted, b);
      }
}

/* Frees the @wanted landmarks not free yet: their response fields are solved for. */
static gboolean
free_landmarks (Unfold *u, GArray *wanted, GError **error)
{
  int *fresh = g_new (int, MAX (wanted->len, 1)), n = 0, before = u->movable->len;
  gboolean ok;

  for (guint k = 0; k < wanted->len; k++)
    {
      int l = g_array_index (wanted, int, k);
      if (u->slot[l] < 0)
        {
          u->slot[l] = u->movable->len;
          g_array_append_val (u->movable, l);
          fresh[n++] = l;
        }
    }
  if (n == 0)
    {
      g_free (fresh);
      return TRUE;
    }
  u->g = g_renew (double, u->g, (gsize) u->nv * u->movable->len);
  u->delta = g_renew (double, u->delta, 2 * u->movable->len);
  memset (u->delta + 2 * before, 0, sizeof (double) * 2 * n);
  ok = crease_mesh_responses (u->topology, fresh, n, u->g + (gsize) u->nv * before, error);
  g_free (fresh);
  return ok;
}

/* p = p0 + sum over the free landmarks of their response times their change. */
static void
apply_delta (Unfold *u)
{
  memcpy (u->p, u->p0, sizeof (CreasePoint) * u->nv);
  for (guint k = 0; k < u->movable->len; k++)
    {
      const double *g = u->g + (gsize) u->nv * k;
      double dx = u->delta[2 * k], dy = u->delta[2 * k + 1];

      if (dx == 0 && dy == 0)
        continue;
      for (int v = 0; v < u->nv; v++)
        if (g[v] != 0)
          {
            u->p[v].x += g[v] * dx;
            u->p[v].y += g[v] * dy;
          }
    }
}

/* The gradient of triangle @t's area with respect to the change of every free
 * landmark, into @row (2 per free landmark). */
static void
area_gradient (const Unfold *u, int t, double *row)
{
  const int *v = u->topology->triangles + 3 * t;
  int m = u->movable->len;

  memset (row, 0, sizeof (double) * 2 * m);
  for (int k = 0; k < 3; k++)
    {
      const CreasePoint *b = &u->p[v[(k + 1) % 3]], *c = &u->p[v[(k + 2) % 3]];
      double gx = 0.5 * (b->y - c->y), gy = 0.5 * (c->x - b->x);

      for (int j = 0; j < m; j++)
        {
          double w = u->g[(gsize) u->nv * j + v[k]];
          row[2 * j] += w * gx;
          row[2 * j + 1] += w * gy;
        }
    }
}

/* min |x|^2 subject to rows[i] . x >= rhs[i], by Hildreth's dual coordinate ascent
 * (x = sum lambda_i rows[i], lambda >= 0). */
static void
least_change (Unfold *u, const double *rows, const double *rhs, int n_rows, int n, double *x)
{
  double *lambda = g_new0 (double, MAX (n_rows, 1));
  double *norm = g_new (double, MAX (n_rows, 1));

  memset (x, 0, sizeof (double) * n);
  for (int i = 0; i < n_rows; i++)
    {
      norm[i] = 0;
      for (int j = 0; j < n; j++)
        norm[i] += rows[(gsize) i * n + j] * rows[(gsize) i * n + j];
    }
  for (int sweep = 0; sweep < QP_SWEEPS; sweep++)
    {
      double moved = 0, scale = 0;

      u->work_left -= (double) n_rows * n;
      if (u->work_left < 0 || ((sweep & 63) == 0 && g_get_monotonic_time () > u->deadline))
        {
          u->exhausted = TRUE;
          break;
        }

      for (int i = 0; i < n_rows; i++)
        {
          const double *a = rows + (gsize) i * n;
          double dot = 0, next, step;

          if (!(norm[i] > 0))
            continue;
          for (int j = 0; j < n; j++)
            dot += a[j] * x[j];
          next = MAX (0, lambda[i] + (rhs[i] - dot) / norm[i]);
          step = next - lambda[i];
          if (step == 0)
            continue;
          for (int j = 0; j < n; j++)
            x[j] += step * a[j];
          lambda[i] = next;
          moved = MAX (moved, fabs (step) * sqrt (norm[i]));
        }
      for (int j = 0; j < n; j++)
        scale = MAX (scale, fabs (x[j]));
      if (moved <= 1e-9 * MAX (scale, 1e-3))
        break;
    }
  g_free (lambda);
  g_free (norm);
}

/* One Gauss-Newton round: the watched areas linearised at the current change, and the
 * least total change that lifts them all to their goal. */
static void
round_of_change (Unfold *u)
{
  int m = u->movable->len, n = 2 * m, n_rows = u->watch->len;
  double *rows = g_new (double, (gsize) n_rows * n), *rhs = g_new (double, n_rows);
  double *x = g_new (double, n);

  for (int i = 0; i < n_rows; i++)
    {
      int t = g_array_index (u->watch, int, i);
      double *row = rows + (gsize) i * n, dot = 0;

      area_gradient (u, t, row);
      for (int j = 0; j < n; j++)
        dot += row[j] * u->delta[j];
      rhs[i] = u->goal[t] - area_of (u->topology, u->p, t) + dot;
    }
  least_change (u, rows, rhs, n_rows, n, x);
  memcpy (u->delta, x, sizeof (double) * n);
  apply_delta (u);
  g_free (rows);
  g_free (rhs);
  g_free (x);
}

/* Rounds until no triangle is folded: returns the number still folded. */
static int
unfold_rounds (Unfold *u, GError **error)
{
  const CreaseTopology *topology = u->topology;
  GArray *wanted = g_array_new (FALSE, FALSE, sizeof (int));
  int n_bad = 0;

  for (int round = 0; round < MAX_ROUNDS; round++)
    {
      g_array_set_size (wanted, 0);
      n_bad = 0;
      for (int t = 0; t < topology->n_triangles; t++)
        if (bad (u, t))
          {
            n_bad++;
            wanted_for (u, t, round >= GROW_ROUND, wanted);
            if (!u->watched[t])
              {
                u->watched[t] = TRUE;
                g_array_append_val (u->watch, t);
              }
          }
      if (n_bad == 0)
        break;
      if (!free_landmarks (u, wanted, error))
        {
          n_bad = -1;
          break;
        }
      round_of_change (u);
      if (u->exhausted)
        {
          n_bad = -2;
          break;
        }
    }
  g_array_unref (wanted);
  return n_bad;
}

/* The free landmark moved furthest, and the next, for messages. */
static void
furthest_two (const Unfold *u, int *first, int *second, double *largest)
{
  double d1 = -1, d2 = -1;

  *first = *second = -1;
  for (guint k = 0; k < u->movable->len; k++)
    {
      double d = hypot (u->delta[2 * k], u->delta[2 * k + 1]);
      int l = g_array_index (u->movable, int, k);

      if (d > d1)
        {
          d2 = d1;
          *second = *first;
          d1 = d;
          *first = l;
        }
      else if (d > d2)
        {
          d2 = d;
          *second = l;
        }
    }
  *largest = MAX (d1, 0);
}

/* The landmarks to blame for a fold left: the two moved furthest, for the message, and
 * every one it was moving, into @folded (nullable). */
static void
blame (const Unfold *u, GArray *folded, int *first, int *second, double *largest)
{
  furthest_two (u, first, second, largest);
  if (folded)
    for (guint k = 0; k < u->movable->len; k++)
      g_array_append_val (folded, g_array_index (u->movable, int, k));
}

static void
refuse_large (const Unfold *u, double limit_px, const char *what, GArray *folded,
              GError **error)
{
  int first, second;
  double largest;

  blame (u, folded, &first, &second, &largest);
  if (second >= 0)
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FOLD,
                 _("In the %s, landmarks %d (%s) and %d (%s) fold the mesh, and unfolding "
                 "it would move them %.1f px, more than the %.1f px (0.15 × the eye "
                 "distance) Crease may change: move them apart, or use a milder "
                 "expression."), what, first, crease_mesh_part_name (first), second,
                 crease_mesh_part_name (second), largest, limit_px);
  else
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FOLD,
                 _("In the %s, landmark %d (%s) folds the mesh, and unfolding it would move "
                 "it %.1f px, more than the %.1f px (0.15 × the eye distance) Crease may "
                 "change: place it again."), what, first, crease_mesh_part_name (first),
                 largest, limit_px);
}

/* The solver's bound was reached: the landmarks it was moving are to blame. */
static void
refuse_tangled (const Unfold *u, const char *what, GArray *folded, GError **error)
{
  int first, second;
  double largest;

  blame (u, folded, &first, &second, &largest);
  if (second >= 0)
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FOLD,
                 _("In the %s, landmarks %d (%s) and %d (%s) fold the mesh in a tangle that "
                 "no small change undoes (Crease gave up after its bound on work): place them "
                 "again."), what, first, crease_mesh_part_name (first), second,
                 crease_mesh_part_name (second));
  else
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FOLD,
                 _("In the %s, the landmarks fold the mesh in a tangle that no small change "
                 "undoes (Crease gave up after its bound on work): place them again."), what);
}

gboolean
crease_mesh_unfold (CreaseTopology *topology, CreaseMesh *mesh, CreaseLandmarks *landmarks,
                    CreaseMeshRest rest, double limit_px, const char *what, GArray *folded,
                    GError **error)
{
  Unfold u;
  int n_bad;
  double largest;
  int first, second;
  gboolean any = FALSE;

  g_return_val_if_fail (topology != NULL && mesh != NULL && landmarks != NULL, FALSE);
  g_return_val_if_fail (landmarks->n == topology->n_landmarks, FALSE);

  what = what ? what : "mesh";
  unfold_init (&u, topology, mesh, landmarks, rest);
  for (int t = 0; t < topology->n_triangles && !any; t++)
    any = bad (&u, t);
  if (!any)
    {
      unfold_clear (&u);
      return TRUE;
    }
  u.work_left = WORK_BUDGET;
  u.deadline = g_get_monotonic_time () + TIME_BUDGET_US;
  n_bad = unfold_rounds (&u, error);
  if (n_bad == -2)
    {
      refuse_tangled (&u, what, folded, error);
      unfold_clear (&u);
      return FALSE;
    }
  if (n_bad < 0)
    {
      unfold_clear (&u);
      return FALSE;
    }
  if (n_bad > 0)
    {
      /* No change found: the message blames the landmarks of the original fold. */
      if (crease_mesh_check (topology, mesh, what, folded, error))
        g_assert_not_reached ();
      unfold_clear (&u);
      return FALSE;
    }
  furthest_two (&u, &first, &second, &largest);
  if (largest > limit_px)
    {
      refuse_large (&u, limit_px, what, folded, error);
      unfold_clear (&u);
      return FALSE;
    }
  for (guint k = 0; k < u.movable->len; k++)
    {
      int l = g_array_index (u.movable, int, k);
      landmarks->points[l].x += u.delta[2 * k];
      landmarks->points[l].y += u.delta[2 * k + 1];
    }
  memcpy (mesh->vertices, u.p, sizeof (CreasePoint) * u.nv);
  memcpy (mesh->vertices, landmarks->points, sizeof (CreasePoint) * u.nl);
  crease_topology_place_curves (topology, mesh->vertices);
  unfold_clear (&u);
  return TRUE;
}

static double
angle_at (const CreasePoint *c, const CreasePoint *a, const CreasePoint *b)
{
  double ux = a->x - c->x, uy = a->y - c->y, vx = b->x - c->x, vy = b->y - c->y;

  return atan2 (fabs (ux * vy - uy * vx), ux * vx + uy * vy);
}

void
crease_mesh_quality (const CreaseTopology *topology, const CreaseMesh *mesh, int *inverted,
                     double *min_angle_deg)
{
  int n_inverted = 0;
  double least = G_PI;

  g_return_if_fail (topology != NULL && mesh != NULL);

  for (int t = 0; t < topology->n_triangles; t++)
    {
      const int *v = topology->triangles + 3 * t;
      const CreasePoint *p = mesh->vertices;

      if (!(crease_triangle_area (topology, p, t) > 0))
        {
          n_inverted++;
          least = 0;
          continue;
        }
      for (int k = 0; k < 3; k++)
        least = MIN (least, angle_at (&p[v[k]], &p[v[(k + 1) % 3]], &p[v[(k + 2) % 3]]));
    }
  if (inverted)
    *inverted = n_inverted;
  if (min_angle_deg)
    *min_angle_deg = least * 180 / G_PI;
}
