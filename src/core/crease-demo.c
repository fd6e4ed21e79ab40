/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The built-in demo: three faces rendered from one parametric height-field model, with the
 * landmarks and wrinkle regions taken from the same model. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-demo.h"
#include "crease-error.h"

#define DEMO_MIN_SIZE 256
#define DEMO_MAX_SIZE 4096
/* Each render holds 24 bytes per pixel of scratch: above this size one at a time. */
#define DEMO_PARALLEL_SIZE 2048
#define FOLD_POINTS 25
#define CROW_LINES 4
#define CROW_POINTS 9

/* Every length is in pixels, computed from fractions of the image size, so that the demo
 * looks the same at any size. Sides: -1 is the subject's right (image left), +1 the left. */
typedef struct {
  double s;                                   /* image size */
  double cx, cy, a, b, jaw;                   /* face outline: centre, half axes, jaw taper */
  double eye_y, eye_dx, eye_w, eye_up, eye_low, eye_tilt;
  double brow_dy, brow_w, brow_arch, brow_thick;
  double nose_top, nose_tip, nose_w, nose_h;
  double mouth_y, mouth_w, lip_up, lip_low, lip_gap, lip_lift;
  double cheek_dx, cheek_y, cheek_h;
  gboolean creases;
  float skin[3], lip[3], brow[3], iris[3], hair[3], cloth[3], bg_top[3], bg_bottom[3];
  double light[3];
  guint32 seed;
} Face;

typedef struct {
  int size;
  float *h;     /* height field, pixels */
  float *alb;   /* albedo, 3 planes in [0, 1] */
  float *fg;    /* coverage of the person over the backdrop */
  float *ks;    /* specular weight */
} Canvas;

static inline double
sq (double v)
{
  return v * v;
}

static inline double
clamp01 (double v)
{
  return v < 0 ? 0 : v > 1 ? 1 : v;
}

static inline double
smoothstep (double e0, double e1, double v)
{
  double t = clamp01 ((v - e0) / (e1 - e0));

  return t * t * (3 - 2 * t);
}

static inline double
hash01 (guint32 x, guint32 y, guint32 seed)
{
  guint32 h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;

  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return (h & 0xffffff) / (double) 0x1000000;
}

/* Smooth 1-D value noise in [0, 1]. */
static double
noise1 (double t, guint32 seed)
{
  double i = floor (t), f = t - i;
  double a = hash01 ((guint32) (gint32) i, 7, seed);
  double b = hash01 ((guint32) (gint32) i + 1, 7, seed);

  return a + (b - a) * f * f * (3 - 2 * f);
}

static void
set3 (float dest[3], double r, double g, double b)
{
  dest[0] = r;
  dest[1] = g;
  dest[2] = b;
}

/* The source face; @smile 0 is neutral, 1 the smile with its creases. */
static void
face_source (double s, double smile, Face *f)
{
  memset (f, 0, sizeof *f);
  f->s = s;
  f->cx = 0.5 * s;
  f->cy = 0.51 * s;
  f->a = 0.265 * s;
  f->b = 0.34 * s;
  f->jaw = 0.32;
  f->eye_y = 0.465 * s;
  f->eye_dx = 0.098 * s;
  f->eye_w = 0.044 * s;
  f->eye_up = 0.019 * s * (1 - 0.1 * smile);
  f->eye_low = 0.012 * s * (1 - 0.4 * smile);
  f->eye_tilt = 0.004 * s;
  f->brow_dy = 0.06 * s;
  f->brow_w = 0.056 * s;
  f->brow_arch = 0.016 * s;
  f->brow_thick = 0.016 * s;
  f->nose_top = 0.452 * s;
  f->nose_tip = 0.595 * s;
  f->nose_w = 0.031 * s * (1 + 0.08 * smile);
  f->nose_h = 0.042 * s;
  f->mouth_y = 0.69 * s;
  f->mouth_w = 0.076 * s * (1 + 0.08 * smile);
  f->lip_up = 0.016 * s * (1 - 0.3 * smile);
  f->lip_low = 0.02 * s * (1 - 0.15 * smile);
  f->lip_gap = (0.004 + 0.018 * smile) * s;
  f->lip_lift = 0.016 * s * smile;
  f->cheek_dx = 0.112 * s;
  f->cheek_y = (0.578 - 0.02 * smile) * s;
  f->cheek_h = 0.02 * s * (1 + 0.6 * smile);
  f->creases = smile > 0;
  set3 (f->skin, 0.88, 0.68, 0.56);
  set3 (f->lip, 0.72, 0.36, 0.36);
  set3 (f->brow, 0.28, 0.18, 0.12);
  set3 (f->iris, 0.30, 0.45, 0.55);
  set3 (f->hair, 0.36, 0.24, 0.15);
  set3 (f->cloth, 0.22, 0.30, 0.45);
  set3 (f->bg_top, 0.62, 0.66, 0.70);
  set3 (f->bg_bottom, 0.42, 0.45, 0.50);
  f->light[0] = -0.45;
  f->light[1] = -0.55;
  f->light[2] = 0.70;
  f->seed = 1;
}

/* The target: another person (wider face, wider-set eyes, longer nose, fuller lips),
 * another complexion, lit from the upper right. */
static void
face_target (double s, Face *f)
{
  face_source (s, 0, f);
  f->cy = 0.515 * s;
  f->a = 0.285 * s;
  f->b = 0.325 * s;
  f->jaw = 0.22;
  f->eye_y = 0.47 * s;
  f->eye_dx = 0.107 * s;
  f->eye_w = 0.041 * s;
  f->eye_up = 0.016 * s;
  f->eye_low = 0.011 * s;
  f->eye_tilt = 0.002 * s;
  f->brow_dy = 0.055 * s;
  f->brow_w = 0.06 * s;
  f->brow_arch = 0.008 * s;
  f->brow_thick = 0.019 * s;
  f->nose_top = 0.458 * s;
  f->nose_tip = 0.603 * s;
  f->nose_w = 0.036 * s;
  f->nose_h = 0.038 * s;
  f->mouth_y = 0.694 * s;
  f->mouth_w = 0.089 * s;
  f->lip_up = 0.019 * s;
  f->lip_low = 0.024 * s;
  f->cheek_dx = 0.12 * s;
  f->cheek_y = 0.585 * s;
  set3 (f->skin, 0.66, 0.47, 0.35);
  set3 (f->lip, 0.60, 0.28, 0.27);
  set3 (f->brow, 0.10, 0.08, 0.07);
  set3 (f->iris, 0.30, 0.20, 0.12);
  set3 (f->hair, 0.09, 0.08, 0.08);
  set3 (f->cloth, 0.55, 0.25, 0.20);
  set3 (f->bg_top, 0.70, 0.68, 0.60);
  set3 (f->bg_bottom, 0.50, 0.48, 0.42);
  f->light[0] = 0.55;
  f->light[1] = -0.35;
  f->light[2] = 0.76;
  f->seed = 2;
}

/* The outline is (dx / A(dy))^2 + (dy / b)^2 = 1, with A narrowing towards the chin. */
static double
face_half_width (const Face *f, double dy)
{
  double t = MAX (0, dy) / f->b;

  return f->a * (1 - f->jaw * t * t);
}

static double
face_r2 (const Face *f, double x, double y)
{
  double dy = y - f->cy;

  return sq ((x - f->cx) / face_half_width (f, dy)) + sq (dy / f->b);
}

/* Eyes and brows are parametrised by t in [-1, 1] left to right in the image;
 * o = side * t is +1 at the outer end of either eye. */
static double
eye_centre_x (const Face *f, int side)
{
  return f->cx + side * f->eye_dx;
}

static double
eye_upper (const Face *f, int side, double t)
{
  double o = side * t;

  return f->eye_y - f->eye_tilt * o - f->eye_up * pow (1 - t * t, 0.7) * (1 - 0.12 * o);
}

static double
eye_lower (const Face *f, int side, double t)
{
  return f->eye_y - f->eye_tilt * side * t + f->eye_low * pow (1 - t * t, 0.9);
}

static double
brow_centre_x (const Face *f, int side)
{
  return eye_centre_x (f, side) + side * 0.008 * f->s;
}

static double
brow_y (const Face *f, int side, double t)
{
  double o = side * t, u = (o - 0.35) / (o > 0.35 ? 0.65 : 1.35);

  return f->eye_y - f->brow_dy - f->brow_arch * (1 - u * u);
}

static double
brow_thickness (const Face *f, int side, double t)
{
  return f->brow_thick * (1 - 0.25 * (side * t + 1));
}

/* The mouth: t in [-1, 1] across, the inner lip spanning |t| < MOUTH_INNER. */
#define MOUTH_INNER 0.82

static double
mouth_mid (const Face *f, double t)
{
  return f->mouth_y - f->lip_lift * t * t;
}

static double
mouth_open (const Face *f, double t)
{
  double u = t / MOUTH_INNER;

  return fabs (u) < 1 ? 0.5 * f->lip_gap * (1 - u * u) : 0;
}

static double
lip_upper_outer (const Face *f, double t)
{
  double bow = 1 - 0.28 * exp (-sq (t / 0.14));

  return mouth_mid (f, t) - mouth_open (f, t) - f->lip_up * pow (1 - t * t, 0.6) * bow;
}

static double
lip_lower_outer (const Face *f, double t)
{
  return mouth_mid (f, t) + mouth_open (f, t) + f->lip_low * pow (1 - t * t, 0.6);
}

static CreasePoint
pt (double x, double y)
{
  CreasePoint p = { x, y };

  return p;
}

typedef enum { UPPER_OUTER, LOWER_OUTER, UPPER_INNER, LOWER_INNER } LipEdge;

static CreasePoint
mouth_point (const Face *f, double t, LipEdge edge)
{
  double x = f->cx + f->mouth_w * t, m = mouth_mid (f, t), o = mouth_open (f, t);

  switch (edge)
    {
    case UPPER_OUTER: return pt (x, lip_upper_outer (f, t));
    case LOWER_OUTER: return pt (x, lip_lower_outer (f, t));
    case UPPER_INNER: return pt (x, m - o);
    default: return pt (x, m + o);
    }
}

/* The 68 iBUG points of the model (SPEC §1 order). */
static void
face_landmarks (const Face *f, CreasePoint *p)
{
  static const double eye_t[6] = { -1, -1.0 / 3, 1.0 / 3, 1, 1.0 / 3, -1.0 / 3 };
  double u0 = acos ((f->eye_y + 0.03 * f->s - f->cy) / f->b);
  double tip = f->nose_tip, s = f->s;

  for (int k = 0; k <= 16; k++)
    {
      double u = -u0 + u0 * k / 8, dy = f->b * cos (u);

      p[k] = pt (f->cx + 0.985 * face_half_width (f, dy) * sin (u), f->cy + 0.985 * dy);
    }
  for (int side = -1; side <= 1; side += 2)
    {
      int brow0 = side < 0 ? 17 : 22, eye0 = side < 0 ? 36 : 42;
      double bx = brow_centre_x (f, side), ex = eye_centre_x (f, side);

      for (int k = 0; k < 5; k++)
        {
          double t = -0.92 + 0.46 * k;

          p[brow0 + k] = pt (bx + f->brow_w * t,
                             brow_y (f, side, t) - 0.2 * brow_thickness (f, side, t));
        }
      for (int k = 0; k < 6; k++)
        p[eye0 + k] = pt (ex + f->eye_w * eye_t[k], k < 4 ? eye_upper (f, side, eye_t[k])
                                                           : eye_lower (f, side, eye_t[k]));
    }
  for (int k = 0; k < 4; k++)
    p[27 + k] = pt (f->cx, f->nose_top + (tip - f->nose_top) * k / 3);
  p[31] = pt (f->cx - 0.78 * f->nose_w, tip + 0.016 * s);
  p[32] = pt (f->cx - 0.4 * f->nose_w, tip + 0.023 * s);
  p[33] = pt (f->cx, tip + 0.026 * s);
  p[34] = pt (f->cx + 0.4 * f->nose_w, tip + 0.023 * s);
  p[35] = pt (f->cx + 0.78 * f->nose_w, tip + 0.016 * s);
  for (int k = 0; k <= 6; k++)
    p[48 + k] = mouth_point (f, -1 + k / 3.0, UPPER_OUTER);
  for (int k = 1; k <= 5; k++)
    p[54 + k] = mouth_point (f, 1 - k / 3.0, LOWER_OUTER);
  p[60] = mouth_point (f, -MOUTH_INNER, UPPER_INNER);
  for (int k = 1; k <= 3; k++)
    p[60 + k] = mouth_point (f, MOUTH_INNER * (k - 2) / 2.0, UPPER_INNER);
  p[64] = mouth_point (f, MOUTH_INNER, UPPER_INNER);
  for (int k = 1; k <= 3; k++)
    p[64 + k] = mouth_point (f, MOUTH_INNER * (2 - k) / 2.0, LOWER_INNER);
}

/* The creases, as polylines. Nasolabial fold: from beside the nose wing, bowing outwards,
 * to below and outside the mouth corner (a quadratic Bezier). */
static void
nasolabial_curve (const Face *f, int side, CreasePoint *c)
{
  double s = f->s, corner_x = f->cx + side * f->mouth_w, corner_y = mouth_mid (f, 1);
  CreasePoint p0 = pt (f->cx + side * (f->nose_w + 0.012 * s), f->nose_tip + 0.004 * s);
  CreasePoint p2 = pt (corner_x + side * 0.028 * s, corner_y + 0.03 * s);
  CreasePoint p1 = pt (corner_x + side * 0.05 * s, f->nose_tip + 0.045 * s);

  for (int k = 0; k < FOLD_POINTS; k++)
    {
      double t = k / (double) (FOLD_POINTS - 1), u = 1 - t;

      c[k] = pt (u * u * p0.x + 2 * u * t * p1.x + t * t * p2.x,
                 u * u * p0.y + 2 * u * t * p1.y + t * t * p2.y);
    }
}

/* Crow's feet: fine lines fanning out from the outer eye corner, each slightly bent. */
static void
crow_lines (const Face *f, int side, CreasePoint lines[CROW_LINES][CROW_POINTS])
{
  static const double angle[CROW_LINES] = { -0.55, -0.2, 0.14, 0.48 };
  static const double length[CROW_LINES] = { 0.042, 0.052, 0.05, 0.038 };
  double s = f->s, ox = eye_centre_x (f, side) + side * (f->eye_w + 0.008 * s);
  double oy = eye_upper (f, side, side) + 0.002 * s;

  for (int l = 0; l < CROW_LINES; l++)
    for (int k = 0; k < CROW_POINTS; k++)
      {
        double r = (0.004 + length[l] * k / (CROW_POINTS - 1)) * s;
        double a = angle[l] + 0.25 * angle[l] * k / (CROW_POINTS - 1);

        lines[l][k] = pt (ox + side * r * cos (a), oy + r * sin (a));
      }
}

/* Distance from (x, y) to a polyline; @frac is the arc-length fraction of the nearest
 * point, @nearest that point. */
static double
polyline_distance (const CreasePoint *c, int n, double x, double y, double *frac,
                   CreasePoint *nearest)
{
  double best = G_MAXDOUBLE, along = 0, best_along = 0;

  for (int k = 0; k + 1 < n; k++)
    {
      double ux = c[k + 1].x - c[k].x, uy = c[k + 1].y - c[k].y;
      double len2 = ux * ux + uy * uy, len = sqrt (len2);
      double t = clamp01 (((x - c[k].x) * ux + (y - c[k].y) * uy) / len2);
      double qx = c[k].x + t * ux, qy = c[k].y + t * uy, d2 = sq (x - qx) + sq (y - qy);

      if (d2 < best)
        {
          best = d2;
          best_along = along + t * len;
          *nearest = pt (qx, qy);
        }
      along += len;
    }
  *frac = best_along / along;
  return sqrt (best);
}

typedef struct {
  int x0, y0, x1, y1;
} Box;

static Box
box_of (const Canvas *c, double x0, double y0, double x1, double y1)
{
  Box b;

  b.x0 = CLAMP ((int) floor (x0), 0, c->size - 1);
  b.y0 = CLAMP ((int) floor (y0), 0, c->size - 1);
  b.x1 = CLAMP ((int) ceil (x1), 0, c->size - 1);
  b.y1 = CLAMP ((int) ceil (y1), 0, c->size - 1);
  return b;
}

static Box
box_of_points (const Canvas *c, const CreasePoint *p, int n, double margin)
{
  double x0 = G_MAXDOUBLE, y0 = G_MAXDOUBLE, x1 = -G_MAXDOUBLE, y1 = -G_MAXDOUBLE;

  for (int k = 0; k < n; k++)
    {
      x0 = MIN (x0, p[k].x);
      y0 = MIN (y0, p[k].y);
      x1 = MAX (x1, p[k].x);
      y1 = MAX (y1, p[k].y);
    }
  return box_of (c, x0 - margin, y0 - margin, x1 + margin, y1 + margin);
}

static void
blend (Canvas *c, gsize i, const float col[3], double k)
{
  gsize n = (gsize) c->size * c->size;

  for (int ch = 0; ch < 3; ch++)
    c->alb[ch * n + i] += k * (col[ch] - c->alb[ch * n + i]);
}

static void
darken (Canvas *c, gsize i, double k)
{
  gsize n = (gsize) c->size * c->size;

  for (int ch = 0; ch < 3; ch++)
    c->alb[ch * n + i] *= 1 - k;
}

/* Paints one layer of the silhouette over what is behind it. */
static void
layer (Canvas *c, gsize i, double cov, double h, const float col[3], double ks)
{
  if (cov <= 0)
    return;
  c->h[i] += cov * (h - c->h[i]);
  blend (c, i, col, cov);
  c->fg[i] += cov * (1 - c->fg[i]);
  c->ks[i] += cov * (ks - c->ks[i]);
}

/* Coverage of an ellipse edge from its normalised radius^2 and smaller half axis. */
static double
ellipse_cover (double r2, double half_axis)
{
  return clamp01 (0.5 + (1 - sqrt (r2)) * half_axis);
}

static void
hair_colour (const Face *f, double x, double y, float col[3])
{
  double crown_y = f->cy - f->b - 0.05 * f->s;
  double theta = atan2 (x - f->cx, y - crown_y);
  double streak = 0.6 * noise1 (theta * 160, f->seed) + 0.4 * noise1 (theta * 420, f->seed + 9);

  for (int ch = 0; ch < 3; ch++)
    col[ch] = f->hair[ch] * (0.65 + 0.7 * streak);
}

/* Height of the hair mass: an ellipsoid a little larger than the head. */
static double
hair_height (const Face *f, double x, double y, double *r2)
{
  double ha = f->a + 0.03 * f->s, hb = f->b + 0.045 * f->s;

  *r2 = sq ((x - f->cx) / ha) + sq ((y - f->cy + 0.035 * f->s) / hb);
  return 0.22 * f->s + 0.7 * ha * sqrt (MAX (0, 1 - *r2));
}

static void
paint_neck (Canvas *c, const Face *f, gsize i, double dx, double face_r2_)
{
  double nw = 0.58 * f->a, u = dx / nw, s = f->s;
  double jaw_shadow = face_r2_ > 1 ? 0.45 * exp (-(sqrt (face_r2_) - 1) * 6) : 0.45;
  float col[3];

  for (int ch = 0; ch < 3; ch++)
    col[ch] = f->skin[ch] * 0.92 * (1 - jaw_shadow);
  layer (c, i, clamp01 (0.5 + (1 - fabs (u)) * nw),
         0.16 * s + 0.1 * s * sqrt (MAX (0, 1 - u * u)), col, 0.04);
}

static void
paint_ears (Canvas *c, const Face *f, gsize i, double x, double y)
{
  double s = f->s, ear_y = f->eye_y + 0.05 * s;
  float ear[3];

  for (int ch = 0; ch < 3; ch++)
    ear[ch] = f->skin[ch] * 0.95;
  for (int side = -1; side <= 1; side += 2)
    {
      double ex = f->cx + side * (face_half_width (f, ear_y - f->cy) + 0.004 * s);
      double r2 = sq ((x - ex) / (0.022 * s)) + sq ((y - ear_y) / (0.05 * s));

      if (r2 < 1.2)
        layer (c, i, ellipse_cover (r2, 0.022 * s), 0.2 * s + 0.025 * s * sqrt (MAX (0, 1 - r2)),
               ear, 0.05);
    }
}

/* The hair behind the face down to above the ears, then the face, then the hair in
 * front of it above the hairline. */
static void
paint_head (Canvas *c, const Face *f, gsize i, double x, double y, double face_r2_,
            double hairline)
{
  double s = f->s, dx = x - f->cx, ear_y = f->eye_y + 0.05 * s, r2, hh, cov;
  gboolean have_colour = FALSE;
  float col[3];

  hh = hair_height (f, x, y, &r2);
  if (r2 < 1.2 && y < ear_y)
    {
      double end = ear_y - 0.03 * s - 0.04 * s * sq (dx / f->a - (dx < 0 ? -1 : 1));

      cov = ellipse_cover (r2, f->a) * clamp01 (0.5 + (end - y) / (0.004 * s));
      if (cov > 0)
        {
          hair_colour (f, x, y, col);
          have_colour = TRUE;
          layer (c, i, cov, hh, col, 0.1);
        }
    }
  if (face_r2_ < 1.2)
    layer (c, i, ellipse_cover (face_r2_, 0.6 * f->a),
           0.2 * s + 0.8 * f->a * sqrt (MAX (0, 1 - face_r2_)), f->skin, 0.06);
  cov = r2 < 1 ? ellipse_cover (r2, f->a) * clamp01 (0.5 + (hairline - y) / (0.004 * s)) : 0;
  if (cov > 0)
    {
      if (!have_colour)
        hair_colour (f, x, y, col);
      layer (c, i, cov, hh, col, 0.1);
    }
}

static void
paint_clothes (Canvas *c, const Face *f, gsize i, double dx, double y)
{
  double s = f->s, r2 = sq (dx / (0.5 * s)) + sq ((y - 1.16 * s) / (0.27 * s));
  double neckline = 0.9 * s + 0.06 * s * clamp01 (1 - sq (dx / (0.15 * s)));

  if (r2 < 1.2)
    layer (c, i, ellipse_cover (r2, 0.27 * s) * clamp01 (0.5 + (y - neckline) / 1.5),
           0.3 * s + 0.12 * s * sqrt (MAX (0, 1 - r2)), f->cloth, 0.03);
}

/* Neck, ears, hair, the face ellipsoid and the clothes over the neck, back to front. */
static void
paint_body (Canvas *c, const Face *f)
{
  double s = f->s, top = f->cy - f->b - 0.09 * s;
  double *hairline = g_new (double, c->size);

  for (int x = 0; x < c->size; x++)
    hairline[x] = f->cy - f->b + 0.095 * s + 0.085 * s * sq ((x - f->cx) / f->a)
                  + 0.004 * s * noise1 (x * 96.0 / s, f->seed + 3);
  for (int y = MAX (0, (int) top); y < c->size; y++)
    for (int x = 0; x < c->size; x++)
      {
        gsize i = (gsize) y * c->size + x;
        double dx = x - f->cx, face_r2_ = face_r2 (f, x, y);

        if (y > f->cy && fabs (dx) < 0.58 * f->a + 1)
          paint_neck (c, f, i, dx, face_r2_);
        if (fabs (dx) > 0.8 * f->a)
          paint_ears (c, f, i, x, y);
        paint_head (c, f, i, x, y, face_r2_, hairline[x]);
        if (y > 0.85 * s)
          paint_clothes (c, f, i, dx, y);
      }
  g_free (hairline);
}

static void
add_gauss (Canvas *c, double x0, double y0, double sx, double sy, double amp)
{
  Box b = box_of (c, x0 - 3 * sx, y0 - 3 * sy, x0 + 3 * sx, y0 + 3 * sy);

  for (int y = b.y0; y <= b.y1; y++)
    for (int x = b.x0; x <= b.x1; x++)
      c->h[(gsize) y * c->size + x] += amp * exp (-0.5 * (sq ((x - x0) / sx) + sq ((y - y0) / sy)));
}

static void
paint_relief (Canvas *c, const Face *f)
{
  double s = f->s;

  add_gauss (c, f->cx, f->cy - 0.2 * s, 0.13 * s, 0.07 * s, 0.012 * s);
  for (int side = -1; side <= 1; side += 2)
    {
      double ex = eye_centre_x (f, side);

      add_gauss (c, ex, f->eye_y - 0.004 * s, 0.045 * s, 0.028 * s, -0.03 * s);
      add_gauss (c, brow_centre_x (f, side), f->eye_y - f->brow_dy + 0.004 * s,
                 0.05 * s, 0.014 * s, 0.012 * s);
      add_gauss (c, f->cx + side * f->cheek_dx, f->cheek_y, 0.045 * s, 0.035 * s, f->cheek_h);
      add_gauss (c, f->cx + side * 0.8 * f->nose_w, f->nose_tip + 0.01 * s,
                 0.011 * s, 0.009 * s, 0.3 * f->nose_h);
    }
  add_gauss (c, f->cx, f->nose_tip - 0.004 * s, 0.014 * s, 0.013 * s, 0.35 * f->nose_h);
  add_gauss (c, f->cx, f->mouth_y - 0.004 * s, 0.085 * s, 0.04 * s, 0.018 * s);
  add_gauss (c, f->cx, f->mouth_y + 0.048 * s, 0.03 * s, 0.007 * s, -0.005 * s);
  add_gauss (c, f->cx, f->mouth_y + 0.1 * s, 0.042 * s, 0.028 * s, 0.016 * s);
}

static void
paint_nose (Canvas *c, const Face *f)
{
  double s = f->s, top = f->nose_top, len = f->nose_tip - top;
  Box b = box_of (c, f->cx - 0.07 * s, top - 0.04 * s, f->cx + 0.07 * s, f->nose_tip + 0.05 * s);

  for (int y = b.y0; y <= b.y1; y++)
    for (int x = b.x0; x <= b.x1; x++)
      {
        gsize i = (gsize) y * c->size + x;
        double u = (y - top) / len, w = (0.017 + 0.012 * clamp01 (u)) * s, along;

        if (u < 0)
          along = 0.12 * exp (-sq (u / 0.2));
        else if (u <= 1)
          along = 0.12 + 0.88 * pow (u, 1.6);
        else
          along = exp (-sq ((u - 1) / 0.1));
        c->h[i] += f->nose_h * along * exp (-sq ((x - f->cx) / w));
        for (int side = -1; side <= 1; side += 2)
          {
            double r2 = sq ((x - f->cx - side * 0.45 * f->nose_w) / (0.009 * s))
                        + sq ((y - f->nose_tip - 0.019 * s) / (0.0035 * s));

            if (r2 < 1.5)
              {
                double k = smoothstep (1.5, 0.3, r2);

                darken (c, i, 0.5 * k);
                c->h[i] -= 0.004 * s * k;
              }
          }
      }
}

static void
paint_eye (Canvas *c, const Face *f, int side)
{
  static const float sclera[3] = { 0.93, 0.90, 0.86 };
  static const float black[3] = { 0.04, 0.03, 0.03 };
  static const float white[3] = { 1, 1, 1 };
  double s = f->s, ex = eye_centre_x (f, side), w = f->eye_w, ri = 0.48 * w;
  double iy = f->eye_y - 0.15 * f->eye_up;
  Box b = box_of (c, ex - 1.1 * w, f->eye_y - f->eye_up - 0.025 * s, ex + 1.1 * w,
                  f->eye_y + f->eye_low + 0.015 * s);
  float col[3];

  for (int y = b.y0; y <= b.y1; y++)
    for (int x = b.x0; x <= b.x1; x++)
      {
        gsize i = (gsize) y * c->size + x;
        double t = (x - ex) / w, yu, yl, open, lid, rr;

        if (fabs (t) >= 1)
          continue;
        yu = eye_upper (f, side, t);
        yl = eye_lower (f, side, t);
        /* the upper lid fold and a little puff under the eye */
        c->h[i] -= 0.004 * s * exp (-sq ((y - yu + 0.4 * f->eye_up + 0.006 * s) / (0.003 * s)))
                   * (1 - t * t);
        c->h[i] += 0.003 * s * exp (-sq ((y - yl - 0.008 * s) / (0.004 * s))) * (1 - t * t);
        open = clamp01 (0.5 + MIN (y - yu, yl - y));
        if (open > 0)
          {
            double d2 = sq ((x - ex) / (1.15 * w)) + sq ((y - f->eye_y) / (1.15 * w));
            double corner = 1 - 0.35 * pow (fabs (t), 4);

            c->h[i] += open * 0.3 * w * sqrt (MAX (0, 1 - d2));
            for (int ch = 0; ch < 3; ch++)
              col[ch] = sclera[ch] * corner;
            blend (c, i, col, open);
            rr = hypot (x - ex, y - iy);
            if (rr < ri + 1)
              {
                double ring = 1 - 0.55 * smoothstep (0.7 * ri, ri, rr);
                double fleck = 0.85 + 0.3 * hash01 (x, y, f->seed + 5);

                for (int ch = 0; ch < 3; ch++)
                  col[ch] = f->iris[ch] * ring * fleck;
                blend (c, i, col, open * clamp01 (0.5 + ri - rr));
                blend (c, i, black, open * clamp01 (0.5 + 0.4 * ri - rr));
              }
            c->ks[i] += open * (0.1 - c->ks[i]);
            /* a catchlight on the cornea, towards the light */
            blend (c, i, white, open * 0.9
                   * clamp01 (0.5 + 0.16 * ri - hypot (x - ex - 0.5 * ri * f->light[0],
                                                       y - iy - 0.5 * ri * f->light[1])));
          }
        /* lashes along the upper lid, a faint line along the lower */
        lid = exp (-sq ((y - yu + 0.0012 * s) / (0.0022 * s))) * (1 - pow (t, 6));
        blend (c, i, black, 0.85 * lid);
        blend (c, i, black, 0.25 * exp (-sq ((y - yl) / (0.0015 * s))) * (1 - t * t));
      }
}

static void
paint_brow (Canvas *c, const Face *f, int side)
{
  double s = f->s, bx = brow_centre_x (f, side), by = f->eye_y - f->brow_dy;
  Box b = box_of (c, bx - 1.05 * f->brow_w, by - f->brow_arch - f->brow_thick,
                  bx + 1.05 * f->brow_w, by + f->brow_thick);

  for (int y = b.y0; y <= b.y1; y++)
    for (int x = b.x0; x <= b.x1; x++)
      {
        gsize i = (gsize) y * c->size + x;
        double t = (x - bx) / f->brow_w, cov, stroke;

        if (fabs (t) >= 1)
          continue;
        cov = clamp01 (0.5 + 0.5 * brow_thickness (f, side, t) - fabs (y - brow_y (f, side, t)));
        cov *= smoothstep (1.0, 0.8, fabs (t));
        stroke = 0.6 * noise1 ((x + side * 0.8 * (y - by)) * 220.0 / s, f->seed + 11)
                 + 0.4 * hash01 (x, y, f->seed + 12);
        cov *= 0.5 + 0.5 * stroke;
        blend (c, i, f->brow, 0.92 * cov);
        c->h[i] += 0.002 * s * cov;
      }
}

static void
paint_mouth (Canvas *c, const Face *f)
{
  static const float dark[3] = { 0.22, 0.06, 0.06 };
  static const float teeth[3] = { 0.92, 0.89, 0.82 };
  double s = f->s, w = f->mouth_w;
  Box b = box_of (c, f->cx - w - 2, mouth_mid (f, 1) - f->lip_up - f->lip_gap - 0.01 * s,
                  f->cx + w + 2, f->mouth_y + f->lip_gap + f->lip_low + 0.01 * s);
  float col[3];

  for (int y = b.y0; y <= b.y1; y++)
    for (int x = b.x0; x <= b.x1; x++)
      {
        gsize i = (gsize) y * c->size + x;
        double t = (x - f->cx) / w, m, o, yuo, ylo, cu, cl, ci, v, across;

        if (fabs (t) >= 1)
          continue;
        m = mouth_mid (f, t);
        o = mouth_open (f, t);
        yuo = lip_upper_outer (f, t);
        ylo = lip_lower_outer (f, t);
        across = pow (1 - t * t, 0.3);
        cu = clamp01 (0.5 + MIN (y - yuo, m - o - y));
        cl = clamp01 (0.5 + MIN (y - m - o, ylo - y));
        if (cu > 0)
          {
            v = clamp01 ((y - yuo) / (m - o - yuo));
            c->h[i] += cu * 0.01 * s * across * pow (sin (G_PI * v), 0.5);
            for (int ch = 0; ch < 3; ch++)
              col[ch] = f->lip[ch] * (0.92 + 0.08 * v);
            blend (c, i, col, cu);
            c->ks[i] += cu * (0.25 - c->ks[i]);
          }
        if (cl > 0)
          {
            v = clamp01 ((y - m - o) / (ylo - m - o));
            c->h[i] += cl * 0.014 * s * across * pow (sin (G_PI * v), 0.6);
            for (int ch = 0; ch < 3; ch++)
              col[ch] = f->lip[ch] * (1.04 - 0.1 * v);
            blend (c, i, col, cl);
            c->ks[i] += cl * (0.3 - c->ks[i]);
          }
        ci = o > 0 ? clamp01 (0.5 + MIN (y - m + o, m + o - y)) : 0;
        if (ci > 0)
          {
            double depth = clamp01 ((y - m + o) / (2 * o)), fade = 1 - 0.7 * sq (t / MOUTH_INNER);

            for (int ch = 0; ch < 3; ch++)
              col[ch] = (depth < 0.6 ? teeth[ch] * fade : dark[ch]);
            blend (c, i, col, ci);
            c->h[i] -= 0.006 * s * ci;
            c->ks[i] += ci * (0.2 - c->ks[i]);
          }
        blend (c, i, dark, 0.8 * exp (-sq ((y - m) / (0.0018 * s))) * (1 - pow (t, 6)));
      }
}

/* Depth along a crease: a fold fades in and out at both ends, a fine line runs out from
 * its root. */
static double
crease_profile (double frac, gboolean fold)
{
  if (fold)
    return smoothstep (0, 0.2, frac) * smoothstep (1, 0.7, frac);
  return pow (1 - frac, 0.8) * smoothstep (0, 0.2, frac);
}

/* Carves a crease along @line: a groove of @depth, with the skin on the @side away from
 * the face's centre bulging by @bulge of that. */
static void
carve (Canvas *c, const Face *f, const CreasePoint *line, int n, double depth, double width,
       double bulge, int side, gboolean fold)
{
  Box b = box_of_points (c, line, n, 5 * width);
  float shadow[3];

  for (int ch = 0; ch < 3; ch++)
    shadow[ch] = f->skin[ch] * 0.8;
  for (int y = b.y0; y <= b.y1; y++)
    for (int x = b.x0; x <= b.x1; x++)
      {
        gsize i = (gsize) y * c->size + x;
        CreasePoint q;
        double frac, d = polyline_distance (line, n, x, y, &frac, &q), along, groove;
        double lateral = side * (x - q.x) >= 0 ? d : -d;

        along = crease_profile (frac, fold);
        groove = exp (-sq (d / width));
        c->h[i] += depth * along * (bulge * exp (-sq ((lateral - 2 * width) / (1.5 * width)))
                                    - groove);
        blend (c, i, shadow, 0.35 * along * groove);
      }
}

static void
paint_creases (Canvas *c, const Face *f)
{
  double s = f->s;
  CreasePoint fold[FOLD_POINTS], crow[CROW_LINES][CROW_POINTS];

  for (int side = -1; side <= 1; side += 2)
    {
      nasolabial_curve (f, side, fold);
      carve (c, f, fold, FOLD_POINTS, 0.012 * s, 0.006 * s, 0.7, side, TRUE);
      crow_lines (f, side, crow);
      for (int l = 0; l < CROW_LINES; l++)
        carve (c, f, crow[l], CROW_POINTS, 0.004 * s, 0.0022 * s, 0, side, FALSE);
    }
}

/* Regions 1/2: right/left nasolabial fold; 3/4: right/left crow's feet (subject's sides). */
static void
paint_labels (CreaseLabels *labels, const Face *f)
{
  Canvas c = { .size = labels->width };
  double s = f->s;
  CreasePoint fold[FOLD_POINTS], crow[CROW_LINES][CROW_POINTS], q;

  for (int side = -1; side <= 1; side += 2)
    {
      guint8 fold_id = side < 0 ? 1 : 2, crow_id = side < 0 ? 3 : 4;
      double band = 0.022 * s, frac;
      Box b;

      nasolabial_curve (f, side, fold);
      b = box_of_points (&c, fold, FOLD_POINTS, band + 1);
      for (int y = b.y0; y <= b.y1; y++)
        for (int x = b.x0; x <= b.x1; x++)
          if (polyline_distance (fold, FOLD_POINTS, x, y, &frac, &q) < band)
            labels->data[y * labels->width + x] = fold_id;
      crow_lines (f, side, crow);
      band = 0.013 * s;
      for (int l = 0; l < CROW_LINES; l++)
        {
          b = box_of_points (&c, crow[l], CROW_POINTS, band + 1);
          for (int y = b.y0; y <= b.y1; y++)
            for (int x = b.x0; x <= b.x1; x++)
              if (polyline_distance (crow[l], CROW_POINTS, x, y, &frac, &q) < band)
                labels->data[y * labels->width + x] = crow_id;
        }
    }
}

/* Lambert plus ambient, a little Blinn-Phong, over a backdrop gradient; rounded to whole
 * grey levels like a decoded photo. */
static CreaseImage *
shade (const Canvas *c, const Face *f)
{
  int n = c->size;
  gsize np = (gsize) n * n;
  CreaseImage *image = crease_image_new (n, n, 3);
  double l = sqrt (sq (f->light[0]) + sq (f->light[1]) + sq (f->light[2]));
  double lx = f->light[0] / l, ly = f->light[1] / l, lz = f->light[2] / l;
  double hl = sqrt (sq (lx) + sq (ly) + sq (lz + 1));
  double hx = lx / hl, hy = ly / hl, hz = (lz + 1) / hl;
  float *out[3] = { crease_image_plane (image, 0), crease_image_plane (image, 1),
                    crease_image_plane (image, 2) };

  for (int y = 0; y < n; y++)
    for (int x = 0; x < n; x++)
      {
        gsize i = (gsize) y * n + x;
        int xm = MAX (x - 1, 0), xp = MIN (x + 1, n - 1), ym = MAX (y - 1, 0), yp = MIN (y + 1, n - 1);
        double gx = (c->h[i - x + xp] - c->h[i - x + xm]) / (xp - xm);
        double gy = (c->h[(gsize) yp * n + x] - c->h[(gsize) ym * n + x]) / (yp - ym);
        double norm = sqrt (gx * gx + gy * gy + 1), diff, spec, grain, v;

        diff = MAX (0, (-gx * lx - gy * ly + lz) / norm);
        spec = MAX (0, (-gx * hx - gy * hy + hz) / norm);
        for (int k = 0; k < 5; k++)
          spec *= spec;
        grain = 1 + 0.05 * (hash01 (x, y, f->seed) - 0.5);
        for (int ch = 0; ch < 3; ch++)
          {
            double back = f->bg_top[ch] + (f->bg_bottom[ch] - f->bg_top[ch]) * y / n;

            v = c->alb[ch * np + i] * grain * (0.32 + 0.78 * diff) + c->ks[i] * spec;
            v = c->fg[i] * v + (1 - c->fg[i]) * back;
            out[ch][i] = rint (CLAMP (v, 0, 1) * 255);
          }
      }
  return image;
}

static CreaseImage *
render (int size, const Face *f)
{
  gsize n = (gsize) size * size;
  Canvas c = { size, g_new0 (float, n), g_new0 (float, 3 * n), g_new0 (float, n),
               g_new0 (float, n) };
  CreaseImage *image;

  paint_body (&c, f);
  paint_relief (&c, f);
  paint_nose (&c, f);
  for (int side = -1; side <= 1; side += 2)
    {
      paint_eye (&c, f, side);
      paint_brow (&c, f, side);
    }
  paint_mouth (&c, f);
  if (f->creases)
    paint_creases (&c, f);
  image = shade (&c, f);
  g_free (c.h);
  g_free (c.alb);
  g_free (c.fg);
  g_free (c.ks);
  return image;
}

typedef struct {
  int size;
  const Face *face;
  CreaseImage *image;
} RenderJob;

static gpointer
render_thread (gpointer data)
{
  RenderJob *job = data;

  job->image = render (job->size, job->face);
  return NULL;
}

static CreaseLandmarks *
landmarks_of (const Face *f)
{
  CreaseLandmarks *landmarks = crease_landmarks_new (CREASE_N_IBUG);

  face_landmarks (f, landmarks->points);
  return landmarks;
}

gboolean
crease_demo_generate (int size, CreaseInputs *inputs, GError **error)
{
  Face faces[3];
  RenderJob jobs[3];
  GThread *threads[3];

  g_return_val_if_fail (inputs != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  if (size < DEMO_MIN_SIZE || size > DEMO_MAX_SIZE)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Demo size %d is not supported: choose between %d and %d pixels",
                   size, DEMO_MIN_SIZE, DEMO_MAX_SIZE);
      return FALSE;
    }
  face_source (size, 0, &faces[CREASE_ROLE_SN]);
  face_source (size, 1, &faces[CREASE_ROLE_SE]);
  face_target (size, &faces[CREASE_ROLE_TN]);
  /* The three renders are independent; in parallel the editor starts sooner. */
  for (int role = 0; role < 3; role++)
    {
      jobs[role] = (RenderJob) { size, &faces[role], NULL };
      threads[role] = NULL;
      if (size <= DEMO_PARALLEL_SIZE)
        threads[role] = g_thread_new ("crease-demo", render_thread, &jobs[role]);
      else
        render_thread (&jobs[role]);
    }
  crease_inputs_clear (inputs);
  for (int role = 0; role < 3; role++)
    {
      if (threads[role] != NULL)
        g_thread_join (threads[role]);
      inputs->image[role] = jobs[role].image;
      inputs->landmarks[role] = landmarks_of (&faces[role]);
    }
  inputs->labels = crease_labels_new (size, size);
  paint_labels (inputs->labels, &faces[CREASE_ROLE_SE]);
  crease_params_init (&inputs->params);
  return TRUE;
}
