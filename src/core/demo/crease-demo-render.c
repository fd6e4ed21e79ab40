/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The demo renderer: paints a face model into a height field and albedo, then shades it. */
#include "config.h"

#include <math.h>

#include "crease-demo-private.h"

typedef struct {
  int size;
  float *h;     /* height field, pixels */
  float *alb;   /* albedo, 3 planes in [0, 1] */
  float *fg;    /* coverage of the person over the backdrop */
  float *ks;    /* specular weight */
} Canvas;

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
  double x0, y0, x1, y1;

  crease_points_bounds (p, n, &x0, &y0, &x1, &y1);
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
      double ex = f->cx + side * (crease_demo_face_half_width (f, ear_y - f->cy) + 0.004 * s);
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
        double dx = x - f->cx, face_r2_ = crease_demo_face_r2 (f, x, y);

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
      double ex = crease_demo_eye_centre_x (f, side);

      add_gauss (c, ex, f->eye_y - 0.004 * s, 0.045 * s, 0.028 * s, -0.03 * s);
      add_gauss (c, crease_demo_brow_centre_x (f, side), f->eye_y - f->brow_dy + 0.004 * s,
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
  double s = f->s, ex = crease_demo_eye_centre_x (f, side), w = f->eye_w, ri = 0.48 * w;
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
        yu = crease_demo_eye_upper (f, side, t);
        yl = crease_demo_eye_lower (f, side, t);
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
  double s = f->s, bx = crease_demo_brow_centre_x (f, side), by = f->eye_y - f->brow_dy;
  Box b = box_of (c, bx - 1.05 * f->brow_w, by - f->brow_arch - f->brow_thick,
                  bx + 1.05 * f->brow_w, by + f->brow_thick);

  for (int y = b.y0; y <= b.y1; y++)
    for (int x = b.x0; x <= b.x1; x++)
      {
        gsize i = (gsize) y * c->size + x;
        double t = (x - bx) / f->brow_w, cov, stroke;

        if (fabs (t) >= 1)
          continue;
        cov = clamp01 (0.5 + 0.5 * crease_demo_brow_thickness (f, side, t)
                       - fabs (y - crease_demo_brow_y (f, side, t)));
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
  Box b = box_of (c, f->cx - w - 2,
                  crease_demo_mouth_mid (f, 1) - f->lip_up - f->lip_gap - 0.01 * s,
                  f->cx + w + 2, f->mouth_y + f->lip_gap + f->lip_low + 0.01 * s);
  float col[3];

  for (int y = b.y0; y <= b.y1; y++)
    for (int x = b.x0; x <= b.x1; x++)
      {
        gsize i = (gsize) y * c->size + x;
        double t = (x - f->cx) / w, m, o, yuo, ylo, cu, cl, ci, v, across;

        if (fabs (t) >= 1)
          continue;
        m = crease_demo_mouth_mid (f, t);
        o = crease_demo_mouth_open (f, t);
        yuo = crease_demo_lip_upper_outer (f, t);
        ylo = crease_demo_lip_lower_outer (f, t);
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
        double frac, d = crease_demo_polyline_distance (line, n, x, y, &frac, &q), along, groove;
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
      crease_demo_nasolabial_curve (f, side, fold);
      carve (c, f, fold, FOLD_POINTS, 0.012 * s, 0.006 * s, 0.7, side, TRUE);
      crease_demo_crow_lines (f, side, crow);
      for (int l = 0; l < CROW_LINES; l++)
        carve (c, f, crow[l], CROW_POINTS, 0.004 * s, 0.0022 * s, 0, side, FALSE);
    }
}

/* Regions 1/2: right/left nasolabial fold; 3/4: right/left crow's feet (subject's sides). */
void
crease_demo_paint_labels (CreaseLabels *labels, const Face *f)
{
  Canvas c = { .size = labels->width };
  double s = f->s;
  CreasePoint fold[FOLD_POINTS], crow[CROW_LINES][CROW_POINTS], q;

  for (int side = -1; side <= 1; side += 2)
    {
      guint8 fold_id = side < 0 ? 1 : 2, crow_id = side < 0 ? 3 : 4;
      double band = 0.022 * s, frac;
      Box b;

      crease_demo_nasolabial_curve (f, side, fold);
      b = box_of_points (&c, fold, FOLD_POINTS, band + 1);
      for (int y = b.y0; y <= b.y1; y++)
        for (int x = b.x0; x <= b.x1; x++)
          if (crease_demo_polyline_distance (fold, FOLD_POINTS, x, y, &frac, &q) < band)
            labels->data[y * labels->width + x] = fold_id;
      crease_demo_crow_lines (f, side, crow);
      band = 0.013 * s;
      for (int l = 0; l < CROW_LINES; l++)
        {
          b = box_of_points (&c, crow[l], CROW_POINTS, band + 1);
          for (int y = b.y0; y <= b.y1; y++)
            for (int x = b.x0; x <= b.x1; x++)
              if (crease_demo_polyline_distance (crow[l], CROW_POINTS, x, y, &frac, &q) < band)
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

CreaseImage *
crease_demo_render (int size, const Face *f)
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
