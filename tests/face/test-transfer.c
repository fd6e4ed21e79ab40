/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of crease-transfer (doc/algorithm.md §2): similarity fit, unified frame, eq. 1, fallback. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-transfer.h"
#include "test-util.h"

#define assert_point(p, X, Y, eps)                         \
  G_STMT_START {                                           \
    g_assert_cmpfloat_with_epsilon ((p).x, (X), (eps));    \
    g_assert_cmpfloat_with_epsilon ((p).y, (Y), (eps));    \
  } G_STMT_END

static void
assert_same (const CreaseLandmarks *a, const CreaseLandmarks *b, double eps)
{
  g_assert_cmpint (a->n, ==, b->n);
  for (int i = 0; i < a->n; i++)
    assert_point (a->points[i], b->points[i].x, b->points[i].y, eps);
}

static CreaseAffine
similarity (double angle, double scale, double tx, double ty)
{
  double c = scale * cos (angle), s = scale * sin (angle);
  CreaseAffine a = { { c, -s, tx, s, c, ty } };

  return a;
}

static CreaseLandmarks *
mapped (const CreaseAffine *a, const CreaseLandmarks *l)
{
  CreaseLandmarks *out = crease_landmarks_copy (l);

  for (int i = 0; i < l->n; i++)
    out->points[i] = crease_affine_apply (a, l->points[i]);
  return out;
}

static CreaseLandmarks *
transfer_ok (const CreaseLandmarks *sn, const CreaseLandmarks *se, const CreaseLandmarks *tn,
             GPtrArray *warnings)
{
  g_autoptr (GError) error = NULL;
  CreaseLandmarks *te = crease_transfer (sn, se, tn, warnings, &error);

  g_assert_no_error (error);
  g_assert_nonnull (te);
  return te;
}

/* ---- hand-made faces ---- */

static void
set_eyes (CreaseLandmarks *l, const double *rx, const double *lx, const double *y)
{
  for (int k = 0; k < 6; k++)
    {
      l->points[36 + k] = (CreasePoint) { rx[k], y[k] };
      l->points[42 + k] = (CreasePoint) { lx[k], y[k] };
    }
}

/* Source neutral: nose tip (30) at (100, 100), eyes level, so its unified frame is the
 * translation by (-100, -100). Right eye 36..41: x 60 65 70 75 70 65, y 80 78 78 80 82 82
 * (centre (67.5, 80), W 15, H 4); left eye x 125..140, same y (centre (132.5, 80));
 * IOD 65. The other points are scattered, at least 3.25 (0.05 IOD) apart per part. */
static CreaseLandmarks *
hand_sn (void)
{
  static const double rx[] = { 60, 65, 70, 75, 70, 65 };
  static const double lx[] = { 125, 130, 135, 140, 135, 130 };
  static const double y[] = { 80, 78, 78, 80, 82, 82 };
  CreaseLandmarks *l = crease_landmarks_new (CREASE_N_IBUG);

  for (int i = 0; i < CREASE_N_IBUG; i++)
    l->points[i] = (CreasePoint) { 70 + (i * 37) % 61, 77 + (i * 53) % 47 };
  set_eyes (l, rx, lx, y);
  l->points[30] = (CreasePoint) { 100, 100 };
  return l;
}

/* Source expression: the right eye narrowed, its corners 36 and 39 (stable points) kept:
 * 36..41 at (60, 80) (66, 79) (71, 79) (75, 80) (71, 81) (66, 81). All the stable points
 * equal those of sn, so the head registration is the identity. */
static CreaseLandmarks *
hand_se (const CreaseLandmarks *sn)
{
  static const CreasePoint eye[] = { { 60, 80 }, { 66, 79 }, { 71, 79 }, { 75, 80 },
                                     { 71, 81 }, { 66, 81 } };
  CreaseLandmarks *l = crease_landmarks_copy (sn);

  memcpy (l->points + 36, eye, sizeof eye);
  return l;
}

/* Target neutral: nose tip at (300, 250), eyes level (frame: translation by (-300, -250)).
 * Right eye x 250 258 266 274 266 258, y 230 227 227 230 233 233: centre (262, 230),
 * W 24, H 6. Left eye x 326..350, centre (338, 230). */
static CreaseLandmarks *
hand_tn (void)
{
  static const double rx[] = { 250, 258, 266, 274, 266, 258 };
  static const double lx[] = { 326, 334, 342, 350, 342, 334 };
  static const double y[] = { 230, 227, 227, 230, 233, 233 };
  CreaseLandmarks *l = crease_landmarks_new (CREASE_N_IBUG);

  for (int i = 0; i < CREASE_N_IBUG; i++)
    l->points[i] = (CreasePoint) { 260 + (i * 41) % 83, 215 + (i * 29) % 71 };
  set_eyes (l, rx, lx, y);
  l->points[30] = (CreasePoint) { 300, 250 };
  return l;
}

static void
test_affine (void)
{
  CreaseAffine a = { { 2, 1, 5, -1, 3, 7 } }, inv;
  CreaseAffine singular = { { 1, 2, 0, 2, 4, 0 } };
  CreasePoint p = crease_affine_apply (&a, (CreasePoint) { 3, -2 });
  CreasePoint back;

  assert_point (p, 2 * 3 + 1 * -2 + 5, -1 * 3 + 3 * -2 + 7, 1e-15);   /* (9, -2) */
  g_assert_true (crease_affine_invert (&a, &inv));
  back = crease_affine_apply (&inv, p);
  assert_point (back, 3, -2, 1e-12);
  /* det = 7: the inverse's linear part is (3, -1; 1, 2) / 7. */
  g_assert_cmpfloat_with_epsilon (inv.m[0], 3.0 / 7, 1e-15);
  g_assert_cmpfloat_with_epsilon (inv.m[1], -1.0 / 7, 1e-15);
  g_assert_cmpfloat_with_epsilon (inv.m[3], 1.0 / 7, 1e-15);
  g_assert_cmpfloat_with_epsilon (inv.m[4], 2.0 / 7, 1e-15);
  g_assert_false (crease_affine_invert (&singular, &inv));
}

/* Two points (-1, 0), (1, 0) onto (0, -2), (0, 2): c = sum conj(p) q / sum |p|^2
 * = ((-1)(-2i) + (1)(2i)) / 2 = 2i, a quarter turn with scale 2, no translation. */
static void
test_similarity_fit_hand (void)
{
  g_autoptr (CreaseLandmarks) moving = crease_landmarks_new (CREASE_N_IBUG);
  g_autoptr (CreaseLandmarks) fixed = crease_landmarks_new (CREASE_N_IBUG);
  static const int idx[] = { 3, 7 };
  CreaseAffine a;

  moving->points[3] = (CreasePoint) { -1, 0 };
  moving->points[7] = (CreasePoint) { 1, 0 };
  fixed->points[3] = (CreasePoint) { 0, -2 };
  fixed->points[7] = (CreasePoint) { 0, 2 };
  a = crease_similarity_fit (moving, fixed, idx, 2);
  g_assert_cmpfloat_with_epsilon (a.m[0], 0, 1e-15);
  g_assert_cmpfloat_with_epsilon (a.m[1], -2, 1e-15);
  g_assert_cmpfloat_with_epsilon (a.m[2], 0, 1e-15);
  g_assert_cmpfloat_with_epsilon (a.m[3], 2, 1e-15);
  g_assert_cmpfloat_with_epsilon (a.m[4], 0, 1e-15);
  g_assert_cmpfloat_with_epsilon (a.m[5], 0, 1e-15);
}

static double
fit_cost (const CreaseLandmarks *moving, const CreaseLandmarks *fixed, const int *idx, int n,
          const double q[4])
{
  CreaseAffine a = { { q[0], -q[1], q[2], q[1], q[0], q[3] } };
  double cost = 0;

  for (int k = 0; k < n; k++)
    {
      CreasePoint p = crease_affine_apply (&a, moving->points[idx[k]]);

      cost += pow (p.x - fixed->points[idx[k]].x, 2) + pow (p.y - fixed->points[idx[k]].y, 2);
    }
  return cost;
}

/* An exact similarity is recovered; with noise, the fit is a minimum of the squared
 * error in each of its 4 parameters. */
static void
test_similarity_fit_least_squares (void)
{
  g_autoptr (CreaseLandmarks) fixed = crease_landmarks_new (CREASE_N_IBUG);
  g_autoptr (CreaseLandmarks) moving = NULL;
  CreaseAffine s = similarity (0.3, 1.7, 40, -25), inv, fit;
  const int *idx = crease_stable_points;
  GRand *rand = g_rand_new_with_seed (11);

  for (int i = 0; i < CREASE_N_IBUG; i++)
    fixed->points[i] = (CreasePoint) { g_rand_double_range (rand, 0, 500),
                                       g_rand_double_range (rand, 0, 500) };
  g_assert_true (crease_affine_invert (&s, &inv));
  moving = mapped (&inv, fixed);
  fit = crease_similarity_fit (moving, fixed, idx, 8);
  for (int k = 0; k < 6; k++)
    g_assert_cmpfloat_with_epsilon (fit.m[k], s.m[k], 1e-9);

  for (int i = 0; i < CREASE_N_IBUG; i++)
    {
      moving->points[i].x += g_rand_double_range (rand, -5, 5);
      moving->points[i].y += g_rand_double_range (rand, -5, 5);
    }
  g_rand_free (rand);
  fit = crease_similarity_fit (moving, fixed, idx, 8);
  g_assert_cmpfloat_with_epsilon (fit.m[0], fit.m[4], 1e-15);
  g_assert_cmpfloat_with_epsilon (fit.m[1], -fit.m[3], 1e-15);
  {
    double q[4] = { fit.m[0], fit.m[3], fit.m[2], fit.m[5] };
    double best = fit_cost (moving, fixed, idx, 8, q);

    for (int k = 0; k < 4; k++)
      for (int sign = -1; sign <= 1; sign += 2)
        {
          double r[4] = { q[0], q[1], q[2], q[3] };

          r[k] += sign * (k < 2 ? 1e-4 : 1e-2);
          g_assert_cmpfloat (fit_cost (moving, fixed, idx, 8, r), >, best);
        }
  }
}

/* Eyes at 45°: e_r = (100, 100), e_l = (200, 200); nose tip (150, 180). The frame is
 * p -> R(-45°) (p - nose): e_l - e_r = (100, 100) becomes (100 √2, 0); nose + (10, 0)
 * becomes (10 cos 45°, -10 sin 45°) = (7.0711, -7.0711). */
static void
test_unified_frame (void)
{
  g_autoptr (CreaseLandmarks) l = crease_landmarks_new (CREASE_N_IBUG);
  CreaseAffine f;
  CreasePoint er, el, p;

  for (int k = 0; k < 6; k++)
    {
      double dx = (k % 3) - 1.0, dy = k < 3 ? -1.0 : 1.0;   /* sums to zero */

      l->points[36 + k] = (CreasePoint) { 100 + dx, 100 + dy };
      l->points[42 + k] = (CreasePoint) { 200 + dx, 200 + dy };
    }
  l->points[30] = (CreasePoint) { 150, 180 };
  f = crease_unified_frame (l);
  er = crease_affine_apply (&f, (CreasePoint) { 100, 100 });
  el = crease_affine_apply (&f, (CreasePoint) { 200, 200 });
  assert_point (el, er.x + 100 * G_SQRT2, er.y, 1e-12);
  p = crease_affine_apply (&f, l->points[30]);
  assert_point (p, 0, 0, 1e-12);
  p = crease_affine_apply (&f, (CreasePoint) { 160, 180 });
  assert_point (p, 10 * cos (G_PI / 4), -10 * sin (G_PI / 4), 1e-12);
  /* No scaling. */
  g_assert_cmpfloat_with_epsilon (f.m[0] * f.m[4] - f.m[1] * f.m[3], 1.0, 1e-15);
}

/* Eq. 1 on the right eye of the hand-made faces, in the frames (sn - (100, 100),
 * tn - (300, 250)):
 *   CP_sn = (67.5, 80) - (100, 100) = (-32.5, -20), W_sn = 15, H_sn = 4
 *   CP_tn = (262, 230) - (300, 250) = (-38, -20),   W_tn = 24, H_tn = 6
 *   ratios 24 / 15 = 1.6 and 6 / 4 = 1.5
 *   37: se_f = (66, 79) - (100, 100) = (-34, -21)
 *       te_f = (-38 + (-34 + 32.5) 1.6, -20 + (-21 + 20) 1.5) = (-40.4, -21.5)
 *       te = te_f + (300, 250) = (259.6, 228.5)
 *   36: se_f = (-40, -20): te_f = (-38 - 7.5 * 1.6, -20) = (-50, -20) -> (250, 230)
 *   40: se_f = (-29, -19): te_f = (-38 + 3.5 * 1.6, -20 + 1.5) = (-32.4, -18.5)
 *       -> (267.6, 231.5) */
static void
test_eq1_hand (void)
{
  g_autoptr (CreaseLandmarks) sn = hand_sn ();
  g_autoptr (CreaseLandmarks) se = hand_se (sn);
  g_autoptr (CreaseLandmarks) tn = hand_tn ();
  g_autoptr (CreaseLandmarks) te = NULL;
  g_autoptr (GPtrArray) warnings = g_ptr_array_new_with_free_func (g_free);

  te = transfer_ok (sn, se, tn, warnings);
  assert_point (te->points[36], 250, 230, 1e-9);
  assert_point (te->points[37], 259.6, 228.5, 1e-9);
  assert_point (te->points[40], 267.6, 231.5, 1e-9);
  /* 38: se_f = (-29, -21): (-38 + 3.5 * 1.6, -20 - 1.5) -> (267.6, 228.5) */
  assert_point (te->points[38], 267.6, 228.5, 1e-9);
  /* 39: se_f = (-25, -20): (-38 + 7.5 * 1.6, -20) = (-26, -20) -> (274, 230) */
  assert_point (te->points[39], 274, 230, 1e-9);
  g_assert_cmpuint (warnings->len, ==, 0);
}

/* The same target turned a quarter (x, y) -> (-y + 900, x - 100) about the origin:
 * the result turns with it. 37 goes to (-228.5 + 900, 259.6 - 100) = (671.5, 159.6). */
static void
test_eq1_rotated_target (void)
{
  CreaseAffine quarter = { { 0, -1, 900, 1, 0, -100 } };
  g_autoptr (CreaseLandmarks) sn = hand_sn ();
  g_autoptr (CreaseLandmarks) se = hand_se (sn);
  g_autoptr (CreaseLandmarks) tn = hand_tn ();
  g_autoptr (CreaseLandmarks) tn_turned = mapped (&quarter, tn);
  g_autoptr (CreaseLandmarks) te = transfer_ok (sn, se, tn, NULL);
  g_autoptr (CreaseLandmarks) te_turned = transfer_ok (sn, se, tn_turned, NULL);
  g_autoptr (CreaseLandmarks) want = mapped (&quarter, te);

  assert_point (te_turned->points[37], 671.5, 159.6, 1e-9);
  assert_same (te_turned, want, 1e-9);
}

/* se = sn and tn a similarity of sn (frames remove rotation and translation, every
 * ratio is the scale): V_te = V_tn. */
static void
test_identity (void)
{
  g_autoptr (CreaseLandmarks) sn = hand_sn ();
  CreaseAffine s = similarity (-0.4, 2.5, 700, 320);
  g_autoptr (CreaseLandmarks) tn = mapped (&s, sn);
  g_autoptr (CreaseLandmarks) te = transfer_ok (sn, sn, tn, NULL);
  g_autoptr (CreaseLandmarks) te_self = transfer_ok (sn, sn, sn, NULL);

  assert_same (te, tn, 1e-9);
  assert_same (te_self, sn, 1e-9);
}

/* se = a rotated, scaled, shifted copy of sn: the head motion is registered away. */
static void
test_head_motion (void)
{
  g_autoptr (CreaseLandmarks) sn = hand_sn ();
  g_autoptr (CreaseLandmarks) expr = hand_se (sn);
  g_autoptr (CreaseLandmarks) tn = hand_tn ();
  CreaseAffine head = similarity (0.2, 1.3, 55, -30);
  g_autoptr (CreaseLandmarks) se = mapped (&head, sn);
  g_autoptr (CreaseLandmarks) expr_moved = mapped (&head, expr);
  g_autoptr (CreaseLandmarks) te = transfer_ok (sn, se, sn, NULL);
  g_autoptr (CreaseLandmarks) te_still = transfer_ok (sn, expr, tn, NULL);
  g_autoptr (CreaseLandmarks) te_moved = transfer_ok (sn, expr_moved, tn, NULL);

  assert_same (te, sn, 1e-9);
  /* An expression seen through a head motion transfers as the same expression. */
  assert_same (te_moved, te_still, 1e-9);
}

static void
bounds (const CreaseLandmarks *l, int first, int last, double *w, double *h)
{
  double x0 = G_MAXDOUBLE, x1 = -G_MAXDOUBLE, y0 = G_MAXDOUBLE, y1 = -G_MAXDOUBLE;

  for (int i = first; i <= last; i++)
    {
      x0 = MIN (x0, l->points[i].x);
      x1 = MAX (x1, l->points[i].x);
      y0 = MIN (y0, l->points[i].y);
      y1 = MAX (y1, l->points[i].y);
    }
  *w = x1 - x0;
  *h = y1 - y0;
}

static CreasePoint
centre (const CreaseLandmarks *l, int first, int last)
{
  CreasePoint c = { 0, 0 };

  for (int i = first; i <= last; i++)
    {
      c.x += l->points[i].x;
      c.y += l->points[i].y;
    }
  c.x /= last - first + 1;
  c.y /= last - first + 1;
  return c;
}

/* A closed neutral inner lip (60..67 on one line) has H_sn = 0: the lip's height takes
 * the mouth's (48..59) ratio, its width keeps its own (doc/algorithm.md §2.5, revised:
 * the degenerate axis only). All frames are translations here, so the check can be
 * made in image coordinates. */
static void
test_closed_lip_fallback (void)
{
  g_autoptr (CreaseLandmarks) sn = hand_sn ();
  g_autoptr (CreaseLandmarks) se = NULL;
  g_autoptr (CreaseLandmarks) tn = hand_tn ();
  g_autoptr (CreaseLandmarks) te = NULL;
  g_autoptr (GPtrArray) warnings = g_ptr_array_new_with_free_func (g_free);
  double w_sn, h_sn, w_tn, h_tn, mw_sn, mh_sn, mw_tn, mh_tn;
  CreasePoint c_sn, c_tn;

  for (int i = 60; i < 68; i++)
    sn->points[i] = (CreasePoint) { 85 + 4 * (i - 60), 130 };
  se = crease_landmarks_copy (sn);
  for (int i = 60; i < 68; i++)     /* the mouth opens */
    se->points[i].y += (i < 65 ? -6 : 6) + 0.5 * i;

  te = transfer_ok (sn, se, tn, warnings);
  g_assert_cmpuint (warnings->len, ==, 1);
  g_assert_nonnull (strstr (g_ptr_array_index (warnings, 0), "inner lip"));
  g_assert_nonnull (strstr (g_ptr_array_index (warnings, 0), "mouth"));

  bounds (sn, 60, 67, &w_sn, &h_sn);
  bounds (tn, 60, 67, &w_tn, &h_tn);
  bounds (sn, 48, 59, &mw_sn, &mh_sn);
  bounds (tn, 48, 59, &mw_tn, &mh_tn);
  g_assert_cmpfloat (h_sn, ==, 0);
  g_assert_cmpfloat (w_sn, >, 3.25);
  g_assert_cmpfloat (mh_sn, >, 3.25);
  g_assert_cmpfloat (mw_sn, >, 3.25);
  c_sn = centre (sn, 60, 67);
  c_tn = centre (tn, 60, 67);
  for (int i = 60; i < 68; i++)
    {
      /* Both frames are translations: te - CP_tn = (se - CP_sn) * ratio. */
      double ex = c_tn.x + (se->points[i].x - c_sn.x) * (w_tn / w_sn);
      double ey = c_tn.y + (se->points[i].y - c_sn.y) * (mh_tn / mh_sn);

      g_assert_true (isfinite (te->points[i].y));
      assert_point (te->points[i], ex, ey, 1e-9);
    }

  /* With the whole mouth flat as well, both heights fall back to the face ratio
   * IOD_tn / IOD_sn = 76 / 65; the widths keep their own. */
  for (int i = 48; i < 60; i++)
    sn->points[i].y = se->points[i].y = 135;
  g_ptr_array_set_size (warnings, 0);
  g_clear_pointer (&te, crease_landmarks_free);
  te = transfer_ok (sn, se, tn, warnings);
  g_assert_cmpuint (warnings->len, ==, 2);
  g_assert_nonnull (strstr (g_ptr_array_index (warnings, 0), "mouth"));
  g_assert_nonnull (strstr (g_ptr_array_index (warnings, 1), "inner lip"));
  for (int i = 60; i < 68; i++)
    {
      double ex = c_tn.x + (se->points[i].x - c_sn.x) * (w_tn / w_sn);
      double ey = c_tn.y + (se->points[i].y - c_sn.y) * (76.0 / 65.0);

      assert_point (te->points[i], ex, ey, 1e-9);
    }
  /* A NULL warnings list is allowed. */
  crease_landmarks_free (transfer_ok (sn, se, tn, NULL));
}

static void
test_errors (void)
{
  g_autoptr (CreaseLandmarks) sn = hand_sn ();
  g_autoptr (CreaseLandmarks) tn = hand_tn ();
  g_autoptr (CreaseLandmarks) full = crease_landmarks_new (CREASE_N_FULL);
  g_autoptr (CreaseLandmarks) blind = crease_landmarks_copy (sn);
  g_autoptr (CreaseLandmarks) nan_set = crease_landmarks_copy (sn);
  g_autoptr (GError) error = NULL;

  g_assert_null (crease_transfer (sn, sn, full, NULL, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "79"));
  g_clear_error (&error);

  for (int i = 36; i < 48; i++)
    blind->points[i] = (CreasePoint) { 100, 80 };
  g_assert_null (crease_transfer (blind, sn, tn, NULL, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "source neutral"));
  g_clear_error (&error);

  nan_set->points[50].x = NAN;
  g_assert_null (crease_transfer (sn, nan_set, tn, NULL, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "50"));
  g_assert_nonnull (strstr (error->message, "source expression"));
}

/* With the 11 forehead points, the profile part is 0..16 + 68..78: one centroid and one
 * box over all 28. Both frames are translations, so eq. 1 holds in image coordinates. */
static void
test_forehead (void)
{
  g_autoptr (CreaseLandmarks) sn68 = hand_sn ();
  g_autoptr (CreaseLandmarks) tn68 = hand_tn ();
  g_autoptr (CreaseLandmarks) sn = crease_landmarks_new (CREASE_N_FULL);
  g_autoptr (CreaseLandmarks) tn = crease_landmarks_new (CREASE_N_FULL);
  g_autoptr (CreaseLandmarks) se = NULL;
  g_autoptr (CreaseLandmarks) te = NULL;
  double x0[2] = { G_MAXDOUBLE, G_MAXDOUBLE }, x1[2] = { -G_MAXDOUBLE, -G_MAXDOUBLE };
  double y0[2] = { G_MAXDOUBLE, G_MAXDOUBLE }, y1[2] = { -G_MAXDOUBLE, -G_MAXDOUBLE };
  CreasePoint c[2] = { { 0, 0 }, { 0, 0 } };

  memcpy (sn->points, sn68->points, sizeof (CreasePoint) * CREASE_N_IBUG);
  memcpy (tn->points, tn68->points, sizeof (CreasePoint) * CREASE_N_IBUG);
  for (int i = CREASE_N_IBUG; i < CREASE_N_FULL; i++)
    {
      /* Above everything else: the forehead sets the top of the box. */
      sn->points[i] = (CreasePoint) { 60 + 8 * (i - 68), 30 - (i % 3) };
      tn->points[i] = (CreasePoint) { 240 + 12 * (i - 68), 150 - 2 * (i % 4) };
    }
  se = crease_landmarks_copy (sn);
  se->points[73].y -= 5;
  se->points[3].x += 2;
  te = transfer_ok (sn, se, tn, NULL);

  for (int i = 0; i < CREASE_N_FULL; i++)
    if (crease_part_of (i) == CREASE_PART_PROFILE)
      for (int k = 0; k < 2; k++)
        {
          CreasePoint p = (k == 0 ? sn : tn)->points[i];

          x0[k] = MIN (x0[k], p.x);
          x1[k] = MAX (x1[k], p.x);
          y0[k] = MIN (y0[k], p.y);
          y1[k] = MAX (y1[k], p.y);
          c[k].x += p.x / 28;
          c[k].y += p.y / 28;
        }
  for (int i = 0; i < CREASE_N_FULL; i++)
    if (crease_part_of (i) == CREASE_PART_PROFILE)
      {
        double ex = c[1].x + (se->points[i].x - c[0].x) * (x1[1] - x0[1]) / (x1[0] - x0[0]);
        double ey = c[1].y + (se->points[i].y - c[0].y) * (y1[1] - y0[1]) / (y1[0] - y0[0]);

        assert_point (te->points[i], ex, ey, 1e-9);
      }
}

/* Real data: the smile of 136 (54, deep smile lines) onto 002 (24). */
static void
test_real_136_to_002 (void)
{
  g_autofree char *p_sn = test_face_file ("neutral/136.pts");
  g_autofree char *p_se = test_face_file ("smiling/136.pts");
  g_autofree char *p_tn = test_face_file ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) sn = NULL;
  g_autoptr (CreaseLandmarks) se = NULL;
  g_autoptr (CreaseLandmarks) tn = NULL;
  g_autoptr (CreaseLandmarks) te = NULL;
  g_autoptr (GPtrArray) warnings = g_ptr_array_new_with_free_func (g_free);
  g_autoptr (GError) error = NULL;
  double w_tn, h_tn, w_te, h_te, iod = 0;
  CreasePoint a, b;

  sn = crease_landmarks_load (p_sn, &error);
  g_assert_no_error (error);
  se = crease_landmarks_load (p_se, &error);
  g_assert_no_error (error);
  tn = crease_landmarks_load (p_tn, &error);
  g_assert_no_error (error);
  te = transfer_ok (sn, se, tn, warnings);
  g_assert_true (crease_landmarks_check (te, 1350, 1350, "transferred", &error));
  g_assert_no_error (error);

  /* A smile widens the mouth; the eyes stay roughly where the target's are. */
  bounds (tn, 48, 59, &w_tn, &h_tn);
  bounds (te, 48, 59, &w_te, &h_te);
  g_assert_cmpfloat (w_te, >, 1.05 * w_tn);
  iod = crease_landmarks_iod (tn);
  a = centre (te, 36, 41);
  b = centre (tn, 36, 41);
  g_assert_cmpfloat (hypot (a.x - b.x, a.y - b.y), <, 0.1 * iod);
  a = centre (te, 42, 47);
  b = centre (tn, 42, 47);
  g_assert_cmpfloat (hypot (a.x - b.x, a.y - b.y), <, 0.1 * iod);
}

/* ---- the motion form (doc/algorithm.md §2.4) ---- */

typedef CreaseLandmarks *(*TransferFunc) (const CreaseLandmarks *, const CreaseLandmarks *,
                                          const CreaseLandmarks *, GPtrArray *, GError **);

static CreaseLandmarks *
run_ok (TransferFunc transfer, const CreaseLandmarks *sn, const CreaseLandmarks *se,
        const CreaseLandmarks *tn, GPtrArray *warnings)
{
  g_autoptr (GError) error = NULL;
  CreaseLandmarks *te = transfer (sn, se, tn, warnings, &error);

  g_assert_no_error (error);
  g_assert_nonnull (te);
  return te;
}

static double
mean_move (const CreaseLandmarks *a, const CreaseLandmarks *b, double *max)
{
  double sum = 0;

  *max = 0;
  for (int i = 0; i < a->n; i++)
    {
      double d = hypot (a->points[i].x - b->points[i].x, a->points[i].y - b->points[i].y);

      sum += d;
      *max = MAX (*max, d);
    }
  return sum / a->n;
}

/* No motion leaves V_tn to the bit: with a source whose expression is its neutral, on
 * real landmarks (136's onto 002's, and onto 002 rolled 20°). The paper's form puts 136's
 * part shapes into 002's part boxes instead (4.1 px mean, 13.6 px at the jaw). */
static gboolean
keeps_target (TransferFunc transfer, const char *src, const char *dst, double roll)
{
  g_autofree char *p_sn = g_strdup_printf ("neutral/%s.pts", src);
  g_autofree char *p_tn = g_strdup_printf ("neutral/%s.pts", dst);
  g_autoptr (CreaseLandmarks) sn = load_face (p_sn);
  g_autoptr (CreaseLandmarks) tn0 = load_face (p_tn);
  CreaseAffine turn = similarity (roll, 1.0, 0, 0);
  g_autoptr (CreaseLandmarks) tn = mapped (&turn, tn0);
  g_autoptr (CreaseLandmarks) te = run_ok (transfer, sn, sn, tn, NULL);
  double max, mean = mean_move (te, tn, &max);

  g_test_message ("%s onto %s rolled %.2f rad, no motion: moved %.3f px mean, %.3f max",
                  src, dst, roll, mean, max);
  return crease_landmarks_equal (te, tn);
}

static void
test_motion_no_motion (void)
{
  static const char *const pairs[][2] = {
    { "136", "002" }, { "092", "030" }, { "119", "136" }, { "030", "119" }, { "002", "092" },
  };

  for (guint i = 0; i < G_N_ELEMENTS (pairs); i++)
    {
      g_assert_true (keeps_target (crease_transfer_motion, pairs[i][0], pairs[i][1], 0.0));
      g_assert_true (keeps_target (crease_transfer_motion, pairs[i][0], pairs[i][1], 0.35));
      /* The paper's form does not: it is what the motion form is for. */
      g_assert_false (keeps_target (crease_transfer, pairs[i][0], pairs[i][1], 0.0));
    }
}

/* The motion form is eq. 1's scaling of the motion: V_te - V_tn equals eq. 1 (sn, se, tn)
 * minus eq. 1 (sn, sn, tn) for a real smile, the same ratios and fallbacks (136's inner lip
 * is closed, so the lip's height takes the mouth's) and the same warnings. */
static void
test_motion_is_eq1_of_motion (void)
{
  g_autoptr (CreaseLandmarks) sn = load_face ("neutral/136.pts");
  g_autoptr (CreaseLandmarks) se = load_face ("smiling/136.pts");
  g_autoptr (CreaseLandmarks) tn0 = load_face ("neutral/002.pts");
  CreaseAffine turn = similarity (-0.3, 1.0, 400, -150);
  g_autoptr (CreaseLandmarks) tn = mapped (&turn, tn0);
  g_autoptr (GPtrArray) w_motion = g_ptr_array_new_with_free_func (g_free);
  g_autoptr (GPtrArray) w_eq1 = g_ptr_array_new_with_free_func (g_free);
  g_autoptr (CreaseLandmarks) motion = run_ok (crease_transfer_motion, sn, se, tn, w_motion);
  g_autoptr (CreaseLandmarks) eq1 = run_ok (crease_transfer, sn, se, tn, w_eq1);
  g_autoptr (CreaseLandmarks) still = run_ok (crease_transfer, sn, sn, tn, NULL);
  double max;

  for (int i = 0; i < tn->n; i++)
    assert_point (motion->points[i],
                  tn->points[i].x + eq1->points[i].x - still->points[i].x,
                  tn->points[i].y + eq1->points[i].y - still->points[i].y, 1e-9);
  g_assert_cmpuint (w_motion->len, ==, w_eq1->len);
  for (guint i = 0; i < w_eq1->len; i++)
    g_assert_cmpstr (g_ptr_array_index (w_motion, i), ==, g_ptr_array_index (w_eq1, i));
  /* A real smile: the two forms differ by the target's own part shapes. */
  mean_move (motion, eq1, &max);
  g_assert_cmpfloat (max, >, 2.0);
}

/* Pure motions of one part, on the hand-made faces (all frames translations, so image
 * coordinates serve): a translation t of the mouth (48..67) moves the target's mouth as a
 * whole by t · diag(W_tn/W_sn, H_tn/H_sn), which is where eq. 1 puts its centroid too; a
 * scaling s of the right eye about its centre keeps the target's eye centre (as eq. 1) and
 * moves each point by (s - 1)(V_sn - CP_sn) · diag(...). Where the target's part is an
 * axis-scaled copy of the source's, the two forms agree for any motion. */
static void
test_motion_pure (void)
{
  g_autoptr (CreaseLandmarks) sn = hand_sn ();
  g_autoptr (CreaseLandmarks) tn = hand_tn ();
  g_autoptr (CreaseLandmarks) se = crease_landmarks_copy (sn);
  g_autoptr (CreaseLandmarks) te = NULL, eq1 = NULL, copy = NULL, smile = NULL;
  g_autoptr (GPtrArray) warnings = g_ptr_array_new_with_free_func (g_free);
  double w_sn, h_sn, w_tn, h_tn, rx, ry, s = 1.3;
  CreasePoint c_sn, c_tn, c_eq1;

  for (int i = 48; i < 60; i++)
    se->points[i].x += 3, se->points[i].y += 5;
  te = run_ok (crease_transfer_motion, sn, se, tn, NULL);
  eq1 = run_ok (crease_transfer, sn, se, tn, NULL);
  bounds (sn, 48, 59, &w_sn, &h_sn);
  bounds (tn, 48, 59, &w_tn, &h_tn);
  rx = w_tn / w_sn;
  ry = h_tn / h_sn;
  c_tn = centre (tn, 48, 59);
  c_eq1 = centre (eq1, 48, 59);
  for (int i = 0; i < tn->n; i++)
    if (i >= 48 && i < 60)
      assert_point (te->points[i], tn->points[i].x + 3 * rx, tn->points[i].y + 5 * ry, 1e-9);
    else
      g_assert_true (te->points[i].x == tn->points[i].x && te->points[i].y == tn->points[i].y);
  assert_point (centre (te, 48, 59), c_eq1.x, c_eq1.y, 1e-9);
  assert_point (c_eq1, c_tn.x + 3 * rx, c_tn.y + 5 * ry, 1e-9);

  /* The left eye's lids (43, 44, 46, 47) opened by s about the eye's centre line; its
   * corners 42 and 45 are stable points and stay, so the head registration is the
   * identity. Both forms keep the target's eye centre. */
  g_clear_pointer (&se, crease_landmarks_free);
  g_clear_pointer (&te, crease_landmarks_free);
  g_clear_pointer (&eq1, crease_landmarks_free);
  se = crease_landmarks_copy (sn);
  c_sn = centre (sn, 42, 47);
  for (int i = 43; i < 48; i++)
    if (i != 45)
      se->points[i].y = c_sn.y + s * (sn->points[i].y - c_sn.y);
  te = run_ok (crease_transfer_motion, sn, se, tn, NULL);
  eq1 = run_ok (crease_transfer, sn, se, tn, NULL);
  bounds (sn, 42, 47, &w_sn, &h_sn);
  bounds (tn, 42, 47, &w_tn, &h_tn);
  for (int i = 42; i < 48; i++)
    assert_point (te->points[i], tn->points[i].x,
                  tn->points[i].y + (s - 1) * (sn->points[i].y - c_sn.y) * h_tn / h_sn, 1e-9);
  c_tn = centre (tn, 42, 47);
  assert_point (centre (te, 42, 47), c_tn.x, c_tn.y, 1e-9);
  assert_point (centre (eq1, 42, 47), c_tn.x, c_tn.y, 1e-9);

  /* tn = sn scaled by (1.2, 1.5) about its nose tip and moved: every part a copy. */
  copy = crease_landmarks_copy (sn);
  for (int i = 0; i < copy->n; i++)
    copy->points[i] = (CreasePoint) { 500 + 1.2 * (sn->points[i].x - 100),
                                      40 + 1.5 * (sn->points[i].y - 100) };
  smile = hand_se (sn);
  for (int i = 48; i < 68; i++)
    smile->points[i].x += (i % 3) - 1.0, smile->points[i].y += (i % 4) * 0.7;
  g_clear_pointer (&te, crease_landmarks_free);
  g_clear_pointer (&eq1, crease_landmarks_free);
  te = run_ok (crease_transfer_motion, sn, smile, copy, warnings);
  eq1 = run_ok (crease_transfer, sn, smile, copy, NULL);
  g_assert_cmpuint (warnings->len, ==, 0);
  assert_same (te, eq1, 1e-9);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);

  g_test_add_func ("/transfer/affine", test_affine);
  g_test_add_func ("/transfer/similarity-fit-hand", test_similarity_fit_hand);
  g_test_add_func ("/transfer/similarity-fit-least-squares", test_similarity_fit_least_squares);
  g_test_add_func ("/transfer/unified-frame", test_unified_frame);
  g_test_add_func ("/transfer/eq1-hand", test_eq1_hand);
  g_test_add_func ("/transfer/eq1-rotated-target", test_eq1_rotated_target);
  g_test_add_func ("/transfer/identity", test_identity);
  g_test_add_func ("/transfer/head-motion", test_head_motion);
  g_test_add_func ("/transfer/closed-lip-fallback", test_closed_lip_fallback);
  g_test_add_func ("/transfer/errors", test_errors);
  g_test_add_func ("/transfer/forehead", test_forehead);
  g_test_add_func ("/transfer/real-136-to-002", test_real_136_to_002);
  g_test_add_func ("/transfer/motion-no-motion", test_motion_no_motion);
  g_test_add_func ("/transfer/motion-is-eq1-of-motion", test_motion_is_eq1_of_motion);
  g_test_add_func ("/transfer/motion-pure", test_motion_pure);
  return g_test_run ();
}
