/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §1: landmarks as detectors give them, repaired (crossed or coincident
 * contours) or refused (not finite, outside, too small, mirrored), and the records. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-repair.h"

/* Points closer than this (times IOD) count as coincident (doc/algorithm.md §1 gives no
 * figure): well under a pixel for the faces Crease meets, and under the CREASE_CLOSED_GAP
 * the repair leaves, so a repaired set is left alone. */
#define COINCIDENT 0.002

static const char *const image_keys[CREASE_N_REPAIR_IMAGES] = {
  "source-neutral", "source-expression", "target-neutral", "result",
};
static const char *const image_names[CREASE_N_REPAIR_IMAGES] = {
  "source neutral", "source expression", "target neutral", "result",
};

const char *
crease_repair_image_key (CreaseRepairImage image)
{
  g_return_val_if_fail (image < CREASE_N_REPAIR_IMAGES, "?");
  return image_keys[image];
}

const char *
crease_repair_image_name (CreaseRepairImage image)
{
  g_return_val_if_fail (image < CREASE_N_REPAIR_IMAGES, "?");
  return image_names[image];
}

/* ---- refusals ---- */

/* Pairs (subject's right, subject's left) of one part: the first lies before the second
 * along the eye axis (right eye -> left eye) in any face that is not mirrored. This is
 * our reading of doc/algorithm.md §1's "inside-out point order", which it does not
 * define: a part whose ends are swapped (the forehead points, whose direction it leaves
 * open, are not checked). */
static const struct {
  int right, left;
} part_spans[] = {
  { 0, 16 }, { 17, 21 }, { 22, 26 }, { 31, 35 }, { 36, 39 }, { 42, 45 }, { 48, 54 },
  { 60, 64 },
};

static gboolean
refuse_mirrored (const CreaseLandmarks *landmarks, const char *what, GError **error)
{
  CreasePoint er = crease_landmarks_centroid (landmarks, crease_ibug_right_eye, 6);
  CreasePoint el = crease_landmarks_centroid (landmarks, crease_ibug_left_eye, 6);
  CreasePoint mouth = crease_landmarks_centroid (landmarks, crease_ibug_outer_lip, 12);
  double ux = el.x - er.x, uy = el.y - er.y;
  double vx = mouth.x - (er.x + el.x) / 2, vy = mouth.y - (er.y + el.y) / 2;

  /* With y down, a face seen from the front has its mouth on the +90° side of the
   * right-eye -> left-eye axis, whatever its roll. */
  if (!(ux * vy - uy * vx > 0))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The %s face is mirrored: its right eye (landmarks 36-41), left eye "
                   "(42-47) and mouth (48-59) are in the order of a mirror image. The "
                   "subject's right eye is the one on the left of a photo facing you: "
                   "place the landmarks again, or flip the .pts file."), what);
      return FALSE;
    }
  for (guint k = 0; k < G_N_ELEMENTS (part_spans); k++)
    {
      CreasePoint a = landmarks->points[part_spans[k].right];
      CreasePoint b = landmarks->points[part_spans[k].left];

      if ((b.x - a.x) * ux + (b.y - a.y) * uy < 0)
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       _("The %s of the %s face is inside out: landmark %d should lie on the "
                       "subject's right of landmark %d, but it lies on the left. Place "
                       "the %s again."),
                       _(crease_part_name (crease_part_of (part_spans[k].right))), what,
                       part_spans[k].right, part_spans[k].left,
                       _(crease_part_name (crease_part_of (part_spans[k].right))));
          return FALSE;
        }
    }
  return TRUE;
}

gboolean
crease_landmarks_refuse (const CreaseLandmarks *landmarks, int width, int height,
                         CreaseRepairImage image, GError **error)
{
  const char *what = crease_repair_image_name (image);
  double iod;

  g_return_val_if_fail (landmarks != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  if (!crease_landmarks_check (landmarks, width, height, what, error))
    return FALSE;
  iod = crease_landmarks_iod (landmarks);
  if (!(iod >= CREASE_MIN_IOD))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The eyes of the %s face are %.1f px apart (the centres of landmarks "
                   "36-41 and 42-47); Crease needs at least %.0f px. Use a larger photo "
                   "of the face, or place the eye landmarks again."), what, iod,
                   CREASE_MIN_IOD);
      return FALSE;
    }
  return refuse_mirrored (landmarks, what, error);
}

/* ---- repairs ---- */

/* The (upper, lower) pairs of the closed contours, with the corners giving each axis. */
static const struct {
  int left, right, upper, lower;
} closed_pairs[] = {
  { 60, 64, 61, 67 }, { 60, 64, 62, 66 }, { 60, 64, 63, 65 },
  { 36, 39, 37, 41 }, { 36, 39, 38, 40 },
  { 42, 45, 43, 47 }, { 42, 45, 44, 46 },
};

/* How far the pair @k of @p lies apart across its contour's axis (negative when crossed);
 * @nx, @ny get the axis turned a quarter towards +y, down the face. FALSE when the axis
 * has no length. */
static gboolean
pair_separation (const CreasePoint *p, guint k, double *nx, double *ny, double *sep)
{
  CreasePoint l = p[closed_pairs[k].left], r = p[closed_pairs[k].right];
  const CreasePoint *up = &p[closed_pairs[k].upper], *down = &p[closed_pairs[k].lower];
  double ax = r.x - l.x, ay = r.y - l.y, len = hypot (ax, ay);

  if (!(len > 0))
    return FALSE;
  *nx = -ay / len;
  *ny = ax / len;
  *sep = (down->x - up->x) * *nx + (down->y - up->y) * *ny;
  return TRUE;
}

/* Moves pair @k of @p apart across its axis (@nx, @ny): the upper point by @up, the
 * lower by @down. */
static void
push_pair (CreasePoint *p, guint k, double nx, double ny, double up, double down)
{
  p[closed_pairs[k].upper].x -= nx * up;
  p[closed_pairs[k].upper].y -= ny * up;
  p[closed_pairs[k].lower].x += nx * down;
  p[closed_pairs[k].lower].y += ny * down;
}

static void
push_apart (CreasePoint *p, guint k, double nx, double ny, double shift)
{
  push_pair (p, k, nx, ny, shift, shift);
}

/* Each pair closer than the gap across its contour's axis, or crossed, goes to the
 * midline between its two points, half the gap on either side; each point moves only
 * across the axis. (A pair further apart than the gap is an open eye or mouth.) A point
 * placed by hand stays, and its partner moves the whole way; a pair placed by hand
 * stays (crossed_by_hand() refuses it when crossed). */
static void
repair_closed (CreaseLandmarks *landmarks, double gap)
{
  for (guint k = 0; k < G_N_ELEMENTS (closed_pairs); k++)
    {
      gboolean up_hand = crease_landmarks_is_hand (landmarks, closed_pairs[k].upper);
      gboolean down_hand = crease_landmarks_is_hand (landmarks, closed_pairs[k].lower);
      double nx, ny, sep, need;

      if (!pair_separation (landmarks->points, k, &nx, &ny, &sep) || !(sep < gap * (1 - 1e-9))
          || (up_hand && down_hand))
        continue;
      need = gap - sep;
      push_pair (landmarks->points, k, nx, ny, up_hand ? 0 : down_hand ? need : need / 2,
                 down_hand ? 0 : up_hand ? need : need / 2);
    }
}

void
crease_landmarks_hold_closed (CreaseLandmarks *te, const CreaseLandmarks *tn)
{
  double gap = CREASE_CLOSED_GAP * crease_landmarks_iod (tn);

  g_return_if_fail (te != NULL && tn != NULL && te->n == tn->n);

  if (te->n < CREASE_N_IBUG)
    return;
  for (guint k = 0; k < G_N_ELEMENTS (closed_pairs); k++)
    {
      double nx, ny, sep, tn_nx, tn_ny, tn_sep, least;

      if (!pair_separation (te->points, k, &nx, &ny, &sep)
          || !pair_separation (tn->points, k, &tn_nx, &tn_ny, &tn_sep))
        continue;
      least = MIN (tn_sep, gap);
      if (least > 0 && sep < least)
        push_apart (te->points, k, nx, ny, (least - sep) / 2);
    }
}

static gboolean across_at (const CreasePoint *p, const int *index, int n, CreasePoint o,
                           double ux, double uy, double u, double *v);

/* doc/algorithm.md §2 step 8: the share of the outer lip's thickness by which an inner
 * lip landmark must lie inside it. The London set's 32 photos keep every inner-lip point
 * at least 0.23 of the way across (140's 64), and the healthy cross-pair results at
 * least 0.10. */
#define LIP_CLEAR 0.05

/* Where inner-lip point @i of @p lies across the outer lip, at its place along the axis
 * 48 -> 54: 0 on the outer upper lip, 1 on the outer lower lip. FALSE where the outer
 * lips do not both reach that place or are crossed there. */
static gboolean
lip_share_at (const CreasePoint *p, int i, double *share)
{
  CreasePoint o = p[48];
  double ax = p[54].x - o.x, ay = p[54].y - o.y, len = hypot (ax, ay), ux, uy, u, v, vu, vl;

  if (!(len > 0))
    return FALSE;
  ux = ax / len;
  uy = ay / len;
  u = (p[i].x - o.x) * ux + (p[i].y - o.y) * uy;
  v = (p[i].y - o.y) * ux - (p[i].x - o.x) * uy;
  if (!across_at (p, crease_ibug_outer_upper_lip, 7, o, ux, uy, u, &vu)
      || !across_at (p, crease_ibug_outer_lower_lip, 7, o, ux, uy, u, &vl) || !(vl > vu))
    return FALSE;
  *share = (v - vu) / (vl - vu);
  return TRUE;
}

double
crease_landmarks_lip_clearance (const CreaseLandmarks *te, const CreaseLandmarks *tn)
{
  double least = G_MAXDOUBLE;

  g_return_val_if_fail (te != NULL && tn != NULL && te->n == tn->n, G_MAXDOUBLE);

  if (te->n < CREASE_N_IBUG)
    return least;
  for (int i = 60; i <= 67; i++)
    {
      double s_tn, s_te;
      gboolean upper = i <= 64, lower = i >= 64 || i == 60;

      if (!lip_share_at (tn->points, i, &s_tn))
        continue;
      if (!lip_share_at (te->points, i, &s_te))
        return -1.0;
      if (upper)
        least = MIN (least, s_te - MIN (LIP_CLEAR, s_tn));
      if (lower)
        least = MIN (least, (1 - s_te) - MIN (LIP_CLEAR, 1 - s_tn));
    }
  return least;
}

/* A closed mouth's inner lip crossed by more than this (times IOD) is not a detector's
 * usual slip (dlib's is 2-3 px, 0.01-0.015 IOD on the London set) but a lip it did not
 * find, as under a moustache: the midline of such a pair is half the crossing off. */
#define LIP_LOST 0.05

/* Where the line between closed lips lies, as a share of the way from the outer upper
 * lip to the outer lower lip, under 61/67, 62/66 and 63/65: the medians of the 17 closed
 * mouths of the London set (0.29-0.51 in all, so within about 0.02 IOD). */
static const double lip_share[3] = { 0.43, 0.40, 0.43 };

/* The distance across the mouth axis (unit @ux, @uy from @o) at which the polyline of
 * @index crosses the axis coordinate @u; FALSE when it does not reach @u. */
static gboolean
across_at (const CreasePoint *p, const int *index, int n, CreasePoint o, double ux,
           double uy, double u, double *v)
{
  for (int k = 0; k + 1 < n; k++)
    {
      CreasePoint a = p[index[k]], b = p[index[k + 1]];
      double ua = (a.x - o.x) * ux + (a.y - o.y) * uy, ub = (b.x - o.x) * ux + (b.y - o.y) * uy;
      double va = (a.y - o.y) * ux - (a.x - o.x) * uy, vb = (b.y - o.y) * ux - (b.x - o.x) * uy;

      if ((ua - u) * (ub - u) <= 0 && ua != ub)
        {
          *v = va + (u - ua) / (ub - ua) * (vb - va);
          return TRUE;
        }
    }
  return FALSE;
}

/* A closed mouth whose inner lip is crossed deeper than LIP_LOST has its line between
 * the lips drawn again from the outer lip, which follows the lips' own curve: each pair
 * goes to lip_share of the way across at its place along the mouth, @gap apart, where a
 * midline would leave a W (doc/algorithm.md §1). The corners 60 and 64 stay. */
static void
redraw_lost_lip (CreaseLandmarks *landmarks, double iod, double gap)
{
  CreasePoint *p = landmarks->points, o = p[60];
  double ax = p[64].x - o.x, ay = p[64].y - o.y, len = hypot (ax, ay), ux, uy;
  double deepest = 0, u[3], v[3];

  if (!(len > 0))
    return;
  ux = ax / len;
  uy = ay / len;
  for (int k = 0; k < 3; k++)
    {
      CreasePoint *up = &p[61 + k], *down = &p[67 - k];
      double vu, vl;

      deepest = MIN (deepest, ((down->y - up->y) * ux - (down->x - up->x) * uy));
      u[k] = ((up->x + down->x) / 2 - o.x) * ux + ((up->y + down->y) / 2 - o.y) * uy;
      if (!across_at (p, crease_ibug_outer_upper_lip, 7, o, ux, uy, u[k], &vu)
          || !across_at (p, crease_ibug_outer_lower_lip, 7, o, ux, uy, u[k], &vl)
          || !(vl > vu))
        return;
      v[k] = vu + lip_share[k] * (vl - vu);
    }
  if (!(deepest < -LIP_LOST * iod))
    return;
  for (int k = 0; k < 3; k++)
    {
      double vu = v[k] - gap / 2, vl = v[k] + gap / 2;

      if (!crease_landmarks_is_hand (landmarks, 61 + k))
        p[61 + k] = (CreasePoint) { o.x + u[k] * ux - vu * uy, o.y + u[k] * uy + vu * ux };
      if (!crease_landmarks_is_hand (landmarks, 67 - k))
        p[67 - k] = (CreasePoint) { o.x + u[k] * ux - vl * uy, o.y + u[k] * uy + vl * ux };
    }
}

/* The contours of the iBUG scheme and the forehead, in point order. */
static const struct {
  int first, last;
  gboolean closed;
} contours[] = {
  { 0, 16, FALSE }, { 17, 21, FALSE }, { 22, 26, FALSE }, { 27, 30, FALSE },
  { 31, 35, FALSE }, { 36, 41, TRUE }, { 42, 47, TRUE }, { 48, 59, TRUE },
  { 60, 67, TRUE }, { 68, 78, FALSE },
};

/* The neighbours of @index along its contour (-1 past an open end). */
static void
contour_neighbours (int index, int *prev, int *next)
{
  for (guint k = 0; k < G_N_ELEMENTS (contours); k++)
    {
      int first = contours[k].first, last = contours[k].last;

      if (index < first || index > last)
        continue;
      *prev = index > first ? index - 1 : contours[k].closed ? last : -1;
      *next = index < last ? index + 1 : contours[k].closed ? first : -1;
      return;
    }
  *prev = *next = -1;
}

/* Moves @j, which lies on @i, towards whichever of its contour neighbours is further
 * from @i, by @gap or half the way there. */
static void
separate (CreaseLandmarks *landmarks, int i, int j, double gap)
{
  CreasePoint *p = landmarks->points, *pj = &p[j];
  int prev, next, to = -1;
  double best = 0;

  contour_neighbours (j, &prev, &next);
  for (int k = 0; k < 2; k++)
    {
      int nb = k == 0 ? prev : next;
      double d;

      if (nb < 0 || nb >= landmarks->n)
        continue;
      d = hypot (p[nb].x - p[i].x, p[nb].y - p[i].y);
      if (d > best)
        {
          best = d;
          to = nb;
        }
    }
  if (to < 0 && crease_landmarks_is_hand (landmarks, i))
    {
      /* @j's only neighbour is @i, placed by hand: @j goes on past it, away from @i's
       * other neighbour. */
      contour_neighbours (i, &prev, &next);
      for (int k = 0; k < 2; k++)
        {
          int nb = k == 0 ? prev : next;

          if (nb >= 0 && nb < landmarks->n && nb != j)
            {
              double dx = p[i].x - p[nb].x, dy = p[i].y - p[nb].y, len = hypot (dx, dy);

              if (len > 0)
                {
                  pj->x += dx / len * gap;
                  pj->y += dy / len * gap;
                  return;
                }
            }
        }
    }
  if (to < 0)
    return;
  {
    double dx = p[to].x - pj->x, dy = p[to].y - pj->y, len = hypot (dx, dy);
    double step = MIN (gap, len / 2);

    if (len > 0)
      {
        pj->x += dx / len * step;
        pj->y += dy / len * step;
      }
  }
}

static void
repair_coincident (CreaseLandmarks *landmarks, double iod)
{
  CreasePoint *p = landmarks->points;

  for (int pass = 0; pass < 3; pass++)
    for (int i = 0; i < landmarks->n; i++)
      for (int j = i + 1; j < landmarks->n; j++)
        if (hypot (p[j].x - p[i].x, p[j].y - p[i].y) < COINCIDENT * iod)
          {
            /* The one placed by hand stays; two placed by hand are refused. */
            if (!crease_landmarks_is_hand (landmarks, j))
              separate (landmarks, i, j, CREASE_CLOSED_GAP * iod);
            else if (!crease_landmarks_is_hand (landmarks, i))
              separate (landmarks, j, i, CREASE_CLOSED_GAP * iod);
          }
}

static void
clamp_into (CreaseLandmarks *landmarks, int width, int height)
{
  for (int i = 0; i < landmarks->n; i++)
    {
      landmarks->points[i].x = CLAMP (landmarks->points[i].x, 0.0, width - 1.0);
      landmarks->points[i].y = CLAMP (landmarks->points[i].y, 0.0, height - 1.0);
    }
}

/* Passes of the repairs until one changes nothing: a separation can bring a closed
 * contour's points together again, clamping can undo a gap, and the eye distance (the
 * repairs' unit) moves with the points. */
#define MAX_REPAIR_PASSES 8

/* The first landmark that differs between @a and @b, or -1. */
static int
first_moved (const CreaseLandmarks *a, const CreaseLandmarks *b)
{
  for (int i = 0; i < a->n; i++)
    if (a->points[i].x != b->points[i].x || a->points[i].y != b->points[i].y)
      return i;
  return -1;
}

/* Two points placed by hand that no repair may move but that cannot stay: a closed
 * contour's pair crossed (the mesh would fold between them), or two points on one spot. */
static gboolean
crossed_by_hand (const CreaseLandmarks *landmarks, CreaseRepairImage image, GError **error)
{
  const CreasePoint *p = landmarks->points;
  double iod = crease_landmarks_iod (landmarks);
  int a = -1, b = -1;

  for (guint k = 0; k < G_N_ELEMENTS (closed_pairs) && a < 0; k++)
    {
      double nx, ny, sep;

      if (crease_landmarks_is_hand (landmarks, closed_pairs[k].upper)
          && crease_landmarks_is_hand (landmarks, closed_pairs[k].lower)
          && pair_separation (p, k, &nx, &ny, &sep) && sep < 0)
        {
          a = closed_pairs[k].upper;
          b = closed_pairs[k].lower;
        }
    }
  for (int i = 0; i < landmarks->n && a < 0; i++)
    for (int j = i + 1; j < landmarks->n && a < 0; j++)
      if (crease_landmarks_is_hand (landmarks, i) && crease_landmarks_is_hand (landmarks, j)
          && hypot (p[j].x - p[i].x, p[j].y - p[i].y) < COINCIDENT * iod)
        {
          a = i;
          b = j;
        }
  if (a < 0)
    return FALSE;
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
               _("Landmarks %d and %d (%s) of the %s photo, both placed by hand, cross or lie "
               "on one spot, which would fold the mesh, and Crease does not move points "
               "placed by hand: drag one of them back, or select it in the editor and "
               "press R to let Crease repair it."),
               a, b, _(crease_part_name (crease_part_of (a))), crease_repair_image_name (image));
  return TRUE;
}

gboolean
crease_landmarks_repair (CreaseLandmarks *landmarks, int width, int height,
                         CreaseRepairImage image, GArray *repairs, GError **error)
{
  g_autoptr (CreaseLandmarks) before = NULL;
  g_autoptr (CreaseLandmarks) pass_start = NULL;
  int moved = -1;

  if (!crease_landmarks_refuse (landmarks, width, height, image, error)
      || crossed_by_hand (landmarks, image, error))
    return FALSE;
  before = crease_landmarks_copy (landmarks);
  /* Repeated to a fixed point, so that repairing a repaired set changes nothing. */
  for (int pass = 0; pass < MAX_REPAIR_PASSES; pass++)
    {
      double iod = crease_landmarks_iod (landmarks);

      g_clear_pointer (&pass_start, crease_landmarks_free);
      pass_start = crease_landmarks_copy (landmarks);
      redraw_lost_lip (landmarks, iod, CREASE_CLOSED_GAP * iod);
      repair_closed (landmarks, CREASE_CLOSED_GAP * iod);
      repair_coincident (landmarks, iod);
      clamp_into (landmarks, width, height);
      moved = first_moved (pass_start, landmarks);
      if (moved < 0)
        break;
    }
  if (moved >= 0)
    {
      memcpy (landmarks->points, before->points, sizeof (CreasePoint) * landmarks->n);
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The landmarks of the %s photo do not settle: repairing them moves "
                   "landmark %d (%s) again after %d passes (points on top of each other "
                   "near a closed eye or mouth): place them again."),
                   crease_repair_image_name (image), moved, crease_part_name (crease_part_of (moved)),
                   MAX_REPAIR_PASSES);
      return FALSE;
    }
  if (repairs)
    crease_repairs_add_moved (repairs, image, before, landmarks,
                              crease_landmarks_iod (before));
  return TRUE;
}

/* Pairs closer than COINCIDENT * IOD but not on top of each other go apart along the
 * line through them, to twice that distance, each half the way; TRUE when one moved. */
static gboolean
spread_close (CreaseLandmarks *landmarks, double iod)
{
  CreasePoint *p = landmarks->points;
  gboolean moved = FALSE;

  for (int i = 0; i < landmarks->n; i++)
    for (int j = i + 1; j < landmarks->n; j++)
      {
        double dx = p[j].x - p[i].x, dy = p[j].y - p[i].y, d = hypot (dx, dy), shift;

        gboolean hi = crease_landmarks_is_hand (landmarks, i);
        gboolean hj = crease_landmarks_is_hand (landmarks, j);

        if (!(d > 0) || d >= COINCIDENT * iod || (hi && hj))
          continue;
        /* The one placed by hand stays, the other goes the whole way. */
        shift = (2 * COINCIDENT * iod - d) / (hi || hj ? 1 : 2);
        if (!hi)
          {
            p[i].x -= dx / d * shift;
            p[i].y -= dy / d * shift;
          }
        if (!hj)
          {
            p[j].x += dx / d * shift;
            p[j].y += dy / d * shift;
          }
        moved = TRUE;
      }
  return moved;
}

gboolean
crease_landmarks_spread (CreaseLandmarks *landmarks)
{
  double iod = crease_landmarks_iod (landmarks);
  g_autoptr (CreaseLandmarks) before = crease_landmarks_copy (landmarks);

  if (spread_close (landmarks, iod))
    return TRUE;
  repair_closed (landmarks, CREASE_CLOSED_GAP * iod);
  repair_coincident (landmarks, iod);
  return !crease_landmarks_equal (before, landmarks);
}

double
crease_repairs_add_moved (GArray *repairs, CreaseRepairImage image,
                          const CreaseLandmarks *before, const CreaseLandmarks *after,
                          double iod)
{
  double largest = 0;

  g_return_val_if_fail (before != NULL && after != NULL && before->n == after->n, 0);

  for (int part = 0; part < CREASE_N_PARTS; part++)
    {
      CreaseRepair r = { image, part, 0, { 0 }, 0, 0 };

      for (int i = 0; i < before->n; i++)
        {
          double d = hypot (after->points[i].x - before->points[i].x,
                            after->points[i].y - before->points[i].y);

          if (crease_part_of (i) != (CreasePart) part || d == 0)
            continue;
          r.landmarks[r.n_landmarks++] = i;
          r.moved_px = MAX (r.moved_px, d);
        }
      if (r.n_landmarks == 0)
        continue;
      r.moved_iod = iod > 0 ? r.moved_px / iod : 0;
      largest = MAX (largest, r.moved_px);
      if (repairs)
        g_array_append_val (repairs, r);
    }
  return largest;
}

char *
crease_repair_describe (const CreaseRepair *repair)
{
  GString *s = g_string_new (NULL);

  g_string_append_printf (s, "%s %s ", crease_repair_image_key (repair->image),
                          crease_part_name (repair->part));
  for (int k = 0; k < repair->n_landmarks; k++)
    g_string_append_printf (s, k ? ",%d" : "%d", repair->landmarks[k]);
  g_string_append_printf (s, " (%.1f px)", repair->moved_px);
  return g_string_free (s, FALSE);
}

char *
crease_repairs_summary (const GArray *repairs)
{
  GString *s;

  if (repairs == NULL || repairs->len == 0)
    return g_strdup ("no repairs");
  s = g_string_new ("repaired: ");
  for (guint k = 0; k < repairs->len; k++)
    {
      g_autofree char *one = crease_repair_describe (&g_array_index (repairs, CreaseRepair, k));

      if (k > 0)
        g_string_append (s, "; ");
      g_string_append (s, one);
    }
  return g_string_free (s, FALSE);
}
