/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The inner lip of a closed mouth that the detector drew open, put on the photo's line
 * between the lips (crease-lip-refine.h). */
#include "config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "crease-lip-refine.h"

/* The closed/open check (doc/algorithm.md §1), measured on the London set: closed mouths
 * have a non-lip share of 0-0.14 and height up to 0.024 IOD (136's line between the lips
 * inside an inner lip drawn round both lips), open ones 0.39 and 0.041 up. */
#define CLOSED_SHARE 0.25
#define CLOSED_HEIGHT 0.03    /* times IOD */
#define MIN_GAP 0.02          /* times IOD: a closer pair is closed already */
#define SEARCH 0.02           /* times IOD outside the detected pair */
#define NOT_RED 0.6           /* times the lips' red */
#define DARK 35.0             /* grey levels under the mouth's median */
#define BRIGHT 45.0           /* grey levels over it, and... */
#define SHINE 0.8             /* ...less red than this times the lips (not a lip's highlight) */
#define VALLEY 5.0            /* grey levels a valley is darker than the mouth's median, at least */

/* The outer lip against the lip's edge where hair lies beyond it (doc/algorithm.md §1):
 * on the London set only 140's smile has an outer lip on hair (its lower lip, 0.115 IOD
 * off); a colour threshold alone took the shadow under 038's lower lip for beard. */
#define SKIN_NEAR 0.04        /* times IOD: the skin's band beyond the detected outer lip... */
#define SKIN_FAR 0.12         /* ...to here */
#define EDGE_OFF 0.04         /* times IOD: a point nearer its edge than this is right */
#define BEARD 4.0             /* grey levels of V under the skin's: hair, not skin or lip */
#define THINNEST 0.02         /* times IOD: a lip stays this thick outside the inner lip */
#define EDGE_ROOM (SKIN_FAR + 0.02)

/* The expression's upper lip against the neutral's (doc/algorithm.md §1): over the London
 * set a smile's upper lip is 0.63-1.11 times as thick as the neutral's (+0.009 IOD at
 * most), except 140's, drawn on the pale skin under his moustache (1.99, +0.069 IOD). */
#define SWELL_RATIO 1.3
#define SWELL_MIN 0.02        /* times IOD */

/* The mouth in the frame of the inner corners: s along 60 -> 64 from 60, t across it
 * (down the face), both in pixels; Y and V = R - Y of the outer lip's box. */
typedef struct {
  CreasePoint o;
  double ux, uy;
  CreaseImage *yuv;
  CreaseRect box;
  CreasePoint st[20];   /* landmarks 48-67 in (s, t) */
  float med_y;          /* the median Y over the outer lip */
} Mouth;

static CreasePoint
to_image (const Mouth *m, double s, double t)
{
  return (CreasePoint) { m->o.x + s * m->ux - t * m->uy, m->o.y + s * m->uy + t * m->ux };
}

/* Y and V of the pixel nearest to (s, t); FALSE outside the box. */
static gboolean
sample (const Mouth *m, double s, double t, float *y, float *v)
{
  CreasePoint p = to_image (m, s, t);
  int x = (int) floor (p.x + 0.5) - m->box.x, row = (int) floor (p.y + 0.5) - m->box.y;
  gsize n = (gsize) m->box.width * m->box.height, at;

  if (x < 0 || row < 0 || x >= m->box.width || row >= m->box.height)
    return FALSE;
  at = (gsize) row * m->box.width + x;
  *y = m->yuv->data[at];
  *v = m->yuv->data[2 * n + at];
  return TRUE;
}

/* t of the polyline through the landmarks @idx (48-67) at @s, by straight pieces;
 * outside the polyline's span, its nearest end. */
static double
curve_at (const Mouth *m, const int *idx, int n, double s)
{
  for (int k = 0; k + 1 < n; k++)
    {
      CreasePoint a = m->st[idx[k] - 48], b = m->st[idx[k + 1] - 48];
      double lo = MIN (a.x, b.x), hi = MAX (a.x, b.x);

      if (s >= lo && s <= hi)
        return hi > lo ? a.y + (b.y - a.y) * (s - a.x) / (b.x - a.x) : (a.y + b.y) / 2;
    }
  return fabs (s - m->st[idx[0] - 48].x) < fabs (s - m->st[idx[n - 1] - 48].x)
    ? m->st[idx[0] - 48].y : m->st[idx[n - 1] - 48].y;
}

static const int inner_upper[] = { 60, 61, 62, 63, 64 };
static const int inner_lower[] = { 60, 67, 66, 65, 64 };
static const int outer_upper[] = { 48, 49, 50, 51, 52, 53, 54 };
static const int outer_lower[] = { 48, 59, 58, 57, 56, 55, 54 };
static const int pairs[3][2] = { { 61, 67 }, { 62, 66 }, { 63, 65 } };

static int
cmp_float (const void *a, const void *b)
{
  float x = *(const float *) a, y = *(const float *) b;

  return (x > y) - (x < y);
}

static int
cmp_double (const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;

  return (x > y) - (x < y);
}

static gboolean
inside_outer (const CreasePoint *p, double x, double y)
{
  gboolean in = FALSE;

  for (int i = 48, j = 59; i < 60; j = i++)
    if ((p[i].y > y) != (p[j].y > y)
        && x < (p[j].x - p[i].x) * (y - p[i].y) / (p[j].y - p[i].y) + p[i].x)
      in = !in;
  return in;
}

/* The lips' red (80th percentile of V) and median Y over the outer lip polygon. */
static gboolean
lip_colour (const Mouth *m, const CreasePoint *p, float *lip_v, float *med_y)
{
  gsize n = (gsize) m->box.width * m->box.height, count = 0;
  g_autofree float *ys = g_new (float, n), *vs = g_new (float, n);

  for (int r = 0; r < m->box.height; r++)
    for (int c = 0; c < m->box.width; c++)
      if (inside_outer (p, m->box.x + c, m->box.y + r))
        {
          ys[count] = m->yuv->data[(gsize) r * m->box.width + c];
          vs[count++] = m->yuv->data[2 * n + (gsize) r * m->box.width + c];
        }
  if (count == 0)
    return FALSE;
  qsort (ys, count, sizeof (float), cmp_float);
  qsort (vs, count, sizeof (float), cmp_float);
  *lip_v = vs[(gsize) (0.8 * count)];
  *med_y = ys[count / 2];
  return TRUE;
}

/* The closed/open check: TRUE when the median non-lip share and height over the columns
 * from 61 to 63 are both small. */
static gboolean
looks_closed (Mouth *m, const CreasePoint *p, double iod)
{
  float lip_v, med_y, y, v;
  int s0 = (int) floor (m->st[61 - 48].x), s1 = (int) floor (m->st[63 - 48].x), n = 0;
  g_autofree double *share = NULL, *height = NULL;

  if (!lip_colour (m, p, &lip_v, &med_y) || s1 < s0)
    return FALSE;
  m->med_y = med_y;
  share = g_new0 (double, s1 - s0 + 1);
  height = g_new0 (double, s1 - s0 + 1);
  for (int s = s0; s <= s1; s++, n++)
    {
      double tu = curve_at (m, inner_upper, 5, s), tl = curve_at (m, inner_lower, 5, s);
      double top = curve_at (m, outer_upper, 7, s), bottom = curve_at (m, outer_lower, 7, s);
      int in = 0, odd = 0;

      /* An inner lip drawn past the outer one does not make the skin there "inside". */
      for (int t = (int) ceil (MAX (tu, top) + 1); t < (int) floor (MIN (tl, bottom)); t++)
        if (sample (m, s, t, &y, &v))
          {
            in++;
            odd += v < NOT_RED * lip_v || y < med_y - DARK
                   || (y > med_y + BRIGHT && v < SHINE * lip_v);
          }
      share[n] = in > 0 ? (double) odd / in : 0;
      height[n] = in > 0 ? odd / iod : 0;
    }
  qsort (share, n, sizeof (double), cmp_double);
  qsort (height, n, sizeof (double), cmp_double);
  g_debug ("lip refine: non-lip share %.3f, height %.4f IOD, median Y %.1f", share[n / 2],
           height[n / 2], med_y);
  return share[n / 2] < CLOSED_SHARE && height[n / 2] < CLOSED_HEIGHT;
}

/* Mean Y (or V, when @red) of a box @hs columns either side and @ht rows either side of
 * (s, t). */
static double
smoothed (const Mouth *m, int s, int t, int hs, int ht, gboolean red)
{
  double sum = 0;
  int n = 0;
  float y, v;

  for (int ds = -hs; ds <= hs; ds++)
    for (int dt = -ht; dt <= ht; dt++)
      if (sample (m, s + ds, t + dt, &y, &v))
        {
          sum += red ? v : y;
          n++;
        }
  return n > 0 ? sum / n : G_MAXDOUBLE;
}

/* t of the darkest row under the pair @k, between the outer lips less a tenth of their
 * span at either end, and no further than SEARCH * IOD outside the pair; FALSE when it
 * is no darker than the mouth (no line between the lips in reach: the pair is left). */
static gboolean
valley (const Mouth *m, int k, double iod, double *at)
{
  CreasePoint up = m->st[pairs[k][0] - 48], down = m->st[pairs[k][1] - 48];
  int s = (int) floor ((up.x + down.x) / 2 + 0.5);
  int hs = (int) (0.025 * iod / 2), ht = (int) (0.015 * iod / 2);
  double top = curve_at (m, outer_upper, 7, s), bottom = curve_at (m, outer_lower, 7, s);
  int span = (int) floor (bottom) - (int) floor (top);
  int t0 = MAX ((int) floor (top) + 1 + span / 10, (int) floor (MIN (up.y, down.y) - SEARCH * iod));
  int t1 = MIN ((int) floor (bottom) - span / 10, (int) floor (MAX (up.y, down.y) + SEARCH * iod));
  double best = G_MAXDOUBLE;

  for (int t = t0; t <= t1; t++)
    {
      double y = smoothed (m, s, t, hs, ht, FALSE);

      if (y < best)
        {
          best = y;
          *at = t;
        }
    }
  g_debug ("lip refine: pair %d valley Y %.1f at t %.1f in [%d, %d]", k, best, *at, t0, t1);
  return best < m->med_y - VALLEY;
}

/* The landmarks 48-67 in the frame (s, t) of the inner corners 60 -> 64. */
static void
mouth_frame (Mouth *m, const CreasePoint *p)
{
  for (int i = 48; i < 68; i++)
    {
      double rx = p[i].x - m->o.x, ry = p[i].y - m->o.y;

      m->st[i - 48] = (CreasePoint) { rx * m->ux + ry * m->uy, -rx * m->uy + ry * m->ux };
    }
}

/* The frame, the landmarks in it and the box of YUV round the outer lip, with room for
 * the outer lip's edge and the skin beyond it; FALSE when unusable. */
static gboolean
mouth_init (Mouth *m, const CreaseLandmarks *landmarks, const CreaseImage *photo, double iod)
{
  const CreasePoint *p = landmarks->points;
  double dx = p[64].x - p[60].x, dy = p[64].y - p[60].y, len = hypot (dx, dy);
  double x0, y0, x1, y1;
  int room;

  if (!(len > 0) || !isfinite (len))
    return FALSE;
  m->o = p[60];
  m->ux = dx / len;
  m->uy = dy / len;
  for (int i = 48; i < 68; i++)
    if (!isfinite (p[i].x) || !isfinite (p[i].y))
      return FALSE;
  crease_points_bounds (p + 48, 20, &x0, &y0, &x1, &y1);
  /* A mouth far wider than the eyes are apart is not one (nor worth reading a photo for). */
  if (x1 - x0 > 4 * iod || y1 - y0 > 4 * iod)
    return FALSE;
  mouth_frame (m, p);
  room = (int) ceil (EDGE_ROOM * iod) + 2;
  m->box.x = MAX (0, (int) floor (x0) - room);
  m->box.y = MAX (0, (int) floor (y0) - room);
  m->box.width = MIN (photo->width, (int) ceil (x1) + room + 1) - m->box.x;
  m->box.height = MIN (photo->height, (int) ceil (y1) + room + 1) - m->box.y;
  if (m->box.width <= 0 || m->box.height <= 0)
    return FALSE;
  m->yuv = crease_image_crop_yuv (photo, &m->box, TRUE);
  return TRUE;
}

/* Each pair on its valley, the gap apart, moving across the axis only. */
static gboolean
put_on_valleys (const Mouth *m, CreaseLandmarks *landmarks, double iod)
{
  double at[3], gap = CREASE_CLOSED_GAP * iod;

  for (int k = 0; k < 3; k++)
    if (!valley (m, k, iod, &at[k]))
      return FALSE;
  /* A pair with a point placed by hand is where the user put the line between the lips. */
  for (int k = 0; k < 3; k++)
    for (int side = 0; side < 2; side++)
      {
        int i = pairs[k][side];
        double s = m->st[i - 48].x, t = at[k] + (side == 0 ? -gap / 2 : gap / 2);

        if (!crease_landmarks_is_hand (landmarks, pairs[k][0])
            && !crease_landmarks_is_hand (landmarks, pairs[k][1]))
          landmarks->points[i] = to_image (m, s, t);
      }
  return TRUE;
}

/* The skin's redness beyond the outer lip. */
typedef struct {
  double v, ratio;
} Skin;

static const int outer_points[2][5] = { { 49, 50, 51, 52, 53 }, { 59, 58, 57, 56, 55 } };

/* t at outward distance @u from the inner lip at column @s: up for the upper lip (@side
 * 0), down for the lower one. */
static double
outward (const Mouth *m, int side, int s, double u)
{
  double t_in = curve_at (m, side == 0 ? inner_upper : inner_lower, 5, s);

  return side == 0 ? t_in - u : t_in + u;
}

/* Mean Y and V of the box @hs columns and @ht rows either side of (s, t); FALSE when none
 * of it is in the photo. */
static gboolean
mean_yv (const Mouth *m, int s, int t, int hs, int ht, double *y, double *v)
{
  *y = smoothed (m, s, t, hs, ht, FALSE);
  *v = smoothed (m, s, t, hs, ht, TRUE);
  return *y != G_MAXDOUBLE;
}

/* The skin beyond the detected outer lip of @side, from SKIN_NEAR to SKIN_FAR outside it
 * at its points' columns: the median V and the median V / Y (its redness with the light
 * divided out); FALSE when the band is off the photo. */
static gboolean
skin_red (const Mouth *m, int side, double iod, Skin *skin)
{
  int hs = (int) (0.025 * iod / 2), ht = (int) (0.005 * iod), n = 0;
  int near = (int) ceil (SKIN_NEAR * iod), far = (int) floor (SKIN_FAR * iod);
  g_autofree double *v = g_new (double, 5 * (far - near + 1));
  g_autofree double *ratio = g_new (double, 5 * (far - near + 1));

  for (int k = 0; k < 5; k++)
    {
      CreasePoint p = m->st[outer_points[side][k] - 48];
      int s = (int) floor (p.x + 0.5), t = (int) floor (p.y + 0.5);
      double y;

      for (int d = near; d <= far; d++)
        if (mean_yv (m, s, side == 0 ? t - d : t + d, hs, ht, &y, &v[n]))
          {
            ratio[n] = v[n] / MAX (y, 1.0);
            n++;
          }
    }
  if (n == 0)
    return FALSE;
  qsort (v, n, sizeof (double), cmp_double);
  qsort (ratio, n, sizeof (double), cmp_double);
  skin->v = v[n / 2];
  skin->ratio = ratio[n / 2];
  return TRUE;
}

/* Hair (a beard's or moustache's between the lip and the skin): less red than @skin by
 * BEARD, and less red for its light, unlike a shadow, which darkens V with Y. */
static gboolean
is_hair (const Skin *skin, double y, double v)
{
  return v < skin->v - BEARD && v < skin->ratio * y;
}

/* t of the vermilion edge inside the outer point @i of @side when the point lies on hair:
 * walking in from the point, where the photo stops being hair; FALSE when the point is on
 * lip or skin, or no lip is in reach. */
static gboolean
vermilion_edge (const Mouth *m, int side, int i, double iod, const Skin *skin, double *edge)
{
  CreasePoint p = m->st[i - 48];
  int s = (int) floor (p.x + 0.5), hs = (int) (0.025 * iod / 2), ht = (int) (0.005 * iod);
  double u_det = side == 0 ? outward (m, side, s, 0) - p.y : p.y - outward (m, side, s, 0);
  double y, v;

  if (!(u_det > THINNEST * iod) || !mean_yv (m, s, (int) floor (p.y + 0.5), hs, ht, &y, &v)
      || !is_hair (skin, y, v))
    return FALSE;
  for (int u = (int) floor (u_det); u >= (int) ceil (THINNEST * iod); u--)
    {
      if (!mean_yv (m, s, (int) floor (outward (m, side, s, u) + 0.5), hs, ht, &y, &v))
        return FALSE;
      if (!is_hair (skin, y, v))
        {
          *edge = outward (m, side, s, u + 0.5);
          return TRUE;
        }
    }
  return FALSE;
}

/* The outer lip of @side onto the photo's vermilion edge when most of its points are off
 * it by more than EDGE_OFF the same way: each point moves across the axis by its own
 * offset smoothed with its neighbours', staying THINNEST outside the inner lip. */
static void
refine_outer (const Mouth *m, CreaseLandmarks *landmarks, int side, double iod)
{
  double d[5], moved[5], edge = 0, mean = 0;
  Skin skin;
  gboolean found[5];
  int off = 0, sign = 0;

  if (!skin_red (m, side, iod, &skin))
    return;
  for (int k = 0; k < 5; k++)
    {
      int i = outer_points[side][k];

      /* A point placed by hand is on the edge: it stays and holds its neighbours. */
      found[k] = crease_landmarks_is_hand (landmarks, i)
                 || vermilion_edge (m, side, i, iod, &skin, &edge);
      d[k] = found[k] && !crease_landmarks_is_hand (landmarks, i) ? edge - m->st[i - 48].y : 0;
      g_debug ("lip refine: outer %d skin V %.1f V/Y %.3f, edge %s %.1f px", i, skin.v,
               skin.ratio, found[k] ? "off by" : "not found", d[k]);
      if (found[k] && fabs (d[k]) > EDGE_OFF * iod)
        {
          off++;
          sign += d[k] > 0 ? 1 : -1;
          mean += d[k];
        }
    }
  if (off < 3 || abs (sign) != off)
    return;
  for (int k = 0; k < 5; k++)
    if (!found[k])
      d[k] = mean / off;
  for (int k = 0; k < 5; k++)
    moved[k] = (d[MAX (k - 1, 0)] + 2 * d[k] + d[MIN (k + 1, 4)]) / 4;
  for (int k = 0; k < 5; k++)
    {
      int i = outer_points[side][k], s = (int) floor (m->st[i - 48].x + 0.5);
      double t0 = m->st[i - 48].y, t = t0 + moved[k];
      double thin = outward (m, side, s, THINNEST * iod);

      /* Moving in, no nearer the inner lip than THINNEST (nor than the point was). */
      if (side == 0 && t > thin)
        t = MAX (t0, thin);
      else if (side == 1 && t < thin)
        t = MIN (t0, thin);
      if (!crease_landmarks_is_hand (landmarks, i))
        landmarks->points[i] = to_image (m, m->st[i - 48].x, t);
    }
}

gboolean
crease_lips_refine (CreaseLandmarks *landmarks, const CreaseImage *photo,
                    CreaseRepairImage image, GArray *repairs)
{
  g_autoptr (CreaseLandmarks) before = NULL;
  Mouth m = { { 0, 0 }, 0, 0, NULL, { 0, 0, 0, 0 }, { { 0, 0 } }, 0 };
  double iod, gap = 0;
  gboolean moved;

  g_return_val_if_fail (landmarks != NULL && photo != NULL, FALSE);
  iod = crease_landmarks_iod (landmarks);
  if (!(iod >= CREASE_MIN_IOD) || !isfinite (iod) || !mouth_init (&m, landmarks, photo, iod))
    return FALSE;
  for (int k = 0; k < 3; k++)
    gap += (m.st[pairs[k][1] - 48].y - m.st[pairs[k][0] - 48].y) / 3;
  before = crease_landmarks_copy (landmarks);
  if (gap > MIN_GAP * iod && looks_closed (&m, landmarks->points, iod)
      && !put_on_valleys (&m, landmarks, iod))
    memcpy (landmarks->points, before->points, sizeof (CreasePoint) * landmarks->n);
  mouth_frame (&m, landmarks->points);
  for (int side = 0; side < 2; side++)
    refine_outer (&m, landmarks, side, iod);
  moved = crease_repairs_add_moved (repairs, image, before, landmarks, iod) > 0;
  crease_image_unref (m.yuv);
  return moved;
}

/* The upper lip's mean thickness at 50-52 across the axis 60 -> 64, in pixels, with @m's
 * frame set from @l; FALSE when the inner corners coincide. */
static gboolean
upper_thickness (const CreaseLandmarks *l, Mouth *m, double *thickness)
{
  const CreasePoint *p = l->points;
  double dx = p[64].x - p[60].x, dy = p[64].y - p[60].y, len = hypot (dx, dy);

  if (!(len > 0) || !isfinite (len))
    return FALSE;
  m->o = p[60];
  m->ux = dx / len;
  m->uy = dy / len;
  mouth_frame (m, p);
  *thickness = 0;
  for (int i = 50; i <= 52; i++)
    *thickness += (curve_at (m, inner_upper, 5, m->st[i - 48].x) - m->st[i - 48].y) / 3;
  return TRUE;
}

/* A point of the outer upper lip 49-53 placed by hand: the user drew the lip's
 * thickness (a pout), so the hold does not apply. */
static gboolean
upper_by_hand (const CreaseLandmarks *l)
{
  for (int i = 49; i <= 53; i++)
    if (crease_landmarks_is_hand (l, i))
      return TRUE;
  return FALSE;
}

gboolean
crease_lips_hold_upper (const CreaseLandmarks *neutral, CreaseLandmarks *expression,
                        CreaseRepairImage image, GArray *repairs)
{
  g_autoptr (CreaseLandmarks) before = NULL;
  Mouth mn = { { 0, 0 } }, me = { { 0, 0 } };
  double iod_n, iod_e, tn, te, keep;

  g_return_val_if_fail (neutral != NULL && expression != NULL, FALSE);
  iod_n = crease_landmarks_iod (neutral);
  iod_e = crease_landmarks_iod (expression);
  if (!(iod_n >= CREASE_MIN_IOD) || !isfinite (iod_n) || !(iod_e >= CREASE_MIN_IOD)
      || !isfinite (iod_e) || !upper_thickness (neutral, &mn, &tn)
      || !upper_thickness (expression, &me, &te))
    return FALSE;
  tn /= iod_n;
  te /= iod_e;
  g_debug ("lip hold: upper lip %.3f IOD in the neutral, %.3f in the expression", tn, te);
  if (!(tn > 0) || !(te > SWELL_RATIO * tn) || !(te - tn > SWELL_MIN)
      || upper_by_hand (expression))
    return FALSE;
  keep = tn / te;
  before = crease_landmarks_copy (expression);
  for (int i = 49; i <= 53; i++)
    {
      CreasePoint q = me.st[i - 48];
      double t_in = curve_at (&me, inner_upper, 5, q.x);

      if (t_in > q.y)
        expression->points[i] = to_image (&me, q.x, t_in - (t_in - q.y) * keep);
    }
  return crease_repairs_add_moved (repairs, image, before, expression, iod_e) > 0;
}

gboolean
crease_lips_repair_all (CreaseLandmarks *landmarks, const CreaseImage *photo,
                        const CreaseLandmarks *neutral, int width, int height,
                        CreaseRepairImage image, GArray *repairs, GError **error)
{
  if (photo != NULL)
    crease_lips_refine (landmarks, photo, image, repairs);
  if (image == CREASE_REPAIR_SOURCE_EXPRESSION && neutral != NULL)
    crease_lips_hold_upper (neutral, landmarks, image, repairs);
  return crease_landmarks_repair (landmarks, width, height, image, repairs, error);
}
