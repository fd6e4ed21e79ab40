/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The opened mouth filled from the source expression, blended in the gradient domain. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-facebox.h"
#include "crease-lip-curve.h"
#include "crease-mouth.h"
#include "crease-plane.h"
#include "crease-regions.h"

#define INNER_FIRST 60
#define INNER_N 8
/* Points of the drawn opening on each segment between two inner-lip landmarks. */
#define RING_PER_SEGMENT 8
#define RING_N (CREASE_LIP_INNER_SEGMENTS * RING_PER_SEGMENT)
#define MARGIN 2
/* The colour taken from the target's lips fades out over this share of the IOD inside
 * the mouth (doc/algorithm.md §10); below CHROMA_DARK grey levels of the source the
 * colour is added, not scaled (as keep-chroma does, §4). */
#define FADE_IOD 0.03
#define CHROMA_DARK 8.0
/* The fill's light follows the target's exposure (doc/algorithm.md §10, "Light"): the
 * white of the eyes is the reference, the mouth's teeth and the lips are measured at these
 * percentiles, teeth count as shown from TEETH_FROM to TEETH_TO grey levels over the
 * lips, and the gain is kept within these bounds. */
#define EYE_PERCENTILE 95.0
#define TEETH_PERCENTILE 90.0
#define TEETH_FROM 20.0
#define TEETH_TO 60.0
#define GAIN_MIN 0.4
#define GAIN_MAX 2.5
#define MIN_PIXELS 20
/* A photo keeps its own colour in the fill when the chromaticity (U/Y, V/Y) over its face
 * spreads by at least COLOUR_TO (a standard deviation; 0.060-0.112 on the London set's 32
 * photos), and takes the target's mean tone below COLOUR_FROM (greyscale 0, sepia
 * 0.003-0.008), a smoothstep between; pixels darker than COLOUR_DARK are left out, as
 * their chromaticity is noise. */
#define COLOUR_FROM 0.015
#define COLOUR_TO 0.045
#define COLOUR_DARK 30.0
/* A colour target's eyes give the colour a greyscale source lacks: their pixels from this
 * percentile of each lid polygon's light up, the sclera. */
#define WHITE_PERCENTILE 75.0

double
crease_mouth_inner_area (const CreaseLandmarks *lm)
{
  double a = 0;

  for (int i = 0; i < INNER_N; i++)
    {
      const CreasePoint *p = &lm->points[INNER_FIRST + i];
      const CreasePoint *q = &lm->points[INNER_FIRST + (i + 1) % INNER_N];
      a += p->x * q->y - q->x * p->y;
    }
  return fabs (a) / 2;
}

gboolean
crease_mouth_opens (const CreaseLandmarks *te, const CreaseLandmarks *tn)
{
  double iod = crease_landmarks_iod (tn);
  double a_te = crease_mouth_inner_area (te), a_tn = crease_mouth_inner_area (tn);

  g_return_val_if_fail (te->n >= CREASE_N_IBUG && tn->n >= CREASE_N_IBUG, FALSE);
  /* doc/algorithm.md §10 is ours here: "more than" is read with a margin, so
   * that the 0.01 IOD held between the lips of a repaired closed mouth fills nothing. */
  return a_te > 1.2 * a_tn && a_te - a_tn > 0.01 * iod * iod;
}

typedef struct {
  CreaseLabels *mask;
  gsize count;
} MaskFill;

static void
mask_pixel (int x, int y, gpointer data)
{
  MaskFill *fill = data;

  fill->mask->data[(gsize) y * fill->mask->width + x] = 1;
  fill->count++;
}

CreaseLabels *
crease_mouth_mask (const CreaseLandmarks *te, const CreaseLandmarks *tn, int width,
                   int height)
{
  CreasePoint ring[RING_N];
  g_autoptr (CreaseLabels) mask = NULL;
  MaskFill fill;

  if (!crease_mouth_opens (te, tn))
    return NULL;
  crease_lip_inner_ring (tn->points, te->points, RING_PER_SEGMENT, ring);
  mask = crease_labels_new (width, height);
  fill = (MaskFill) { mask, 0 };
  crease_polygon_foreach (ring, RING_N, NULL, 0, 0, 0, width, height, mask_pixel, &fill);
  return fill.count > 0 ? g_steal_pointer (&mask) : NULL;
}

/* The fan map: te's drawn opening onto se's (the same blends of their landmarks),
 * triangle (centroid, p_i, p_i+1) onto the same triangle of se. A pixel goes through the triangle where it lies, or (outside
 * the polygon, the boundary ring) through the one it lies nearest to. */
typedef struct {
  CreasePoint te[RING_N + 1], se[RING_N + 1];   /* [RING_N] is the centroid */
} Fan;

static void
fan_init (Fan *fan, const CreaseLandmarks *se, const CreaseLandmarks *te,
          const CreaseLandmarks *tn)
{
  crease_lip_inner_ring (tn->points, te->points, RING_PER_SEGMENT, fan->te);
  crease_lip_inner_ring (tn->points, se->points, RING_PER_SEGMENT, fan->se);
  fan->te[RING_N] = fan->se[RING_N] = (CreasePoint) { 0, 0 };
  for (int i = 0; i < RING_N; i++)
    {
      fan->te[RING_N].x += fan->te[i].x / RING_N;
      fan->te[RING_N].y += fan->te[i].y / RING_N;
      fan->se[RING_N].x += fan->se[i].x / RING_N;
      fan->se[RING_N].y += fan->se[i].y / RING_N;
    }
}

static CreasePoint
fan_map (const Fan *fan, double x, double y)
{
  const CreasePoint *c = &fan->te[RING_N];
  double best = -G_MAXDOUBLE, bw[3] = { 1, 0, 0 };
  int bi = 0;

  for (int i = 0; i < RING_N; i++)
    {
      const CreasePoint *a = &fan->te[i], *b = &fan->te[(i + 1) % RING_N];
      double det = (a->x - c->x) * (b->y - c->y) - (b->x - c->x) * (a->y - c->y);
      double wa, wb, wc, low;

      if (fabs (det) < 1e-9)
        continue;
      wa = ((x - c->x) * (b->y - c->y) - (b->x - c->x) * (y - c->y)) / det;
      wb = ((a->x - c->x) * (y - c->y) - (x - c->x) * (a->y - c->y)) / det;
      wc = 1 - wa - wb;
      low = MIN (wa, MIN (wb, wc));
      if (low > best)
        {
          best = low;
          bi = i;
          bw[0] = wc;
          bw[1] = wa;
          bw[2] = wb;
        }
    }
  {
    const CreasePoint *c2 = &fan->se[RING_N], *a2 = &fan->se[bi];
    const CreasePoint *b2 = &fan->se[(bi + 1) % RING_N];
    return (CreasePoint) { bw[0] * c2->x + bw[1] * a2->x + bw[2] * b2->x,
                           bw[0] * c2->y + bw[1] * a2->y + bw[2] * b2->y };
  }
}

static void
sample_rgb (const CreaseImage *img, double x, double y, double rgb[3])
{
  for (int c = 0; c < 3; c++)
    rgb[c] = crease_plane_bilinear (crease_image_plane (img, c), img->width, img->height, x, y);
}

/* The colour (U, V: planes 1, 2 of @guide and @out) of the Poisson fill, mended. A
 * Poisson fill adds to every pixel the smooth difference between the target's and the
 * source's lips along the boundary: in U and V that is the lips' red, which tinted the
 * teeth pink (and turned the dark of the mouth red: an offset added to a dark pixel is
 * a strong colour). The light (Y) keeps the fill; the colour keeps the source's
 * chromaticity at the filled light (U, V scaled by Y_fill / Y_source), and the fill's
 * colour only in a ring along the lips, fading to none at @fade pixels in, so that the
 * lips meet the target's without a seam. doc/algorithm.md §10. */
/* The factor that keeps a colour found at light @from at light @to (added below
 * CHROMA_DARK, as keep-chroma does). */
static double
at_light (double from, double to)
{
  double dark = from > 0 ? MIN (1.0, from / CHROMA_DARK) : 0.0;

  return dark * (from > 0 ? to / from : 1.0) + (1 - dark);
}

static void
keep_source_colour (const CreaseLabels *crop, const float *guide, const float *ring,
                    const float *poisson, float *out)
{
  gsize n = (gsize) crop->width * crop->height;

  for (gsize i = 0; i < n; i++)
    {
      double k, kp;

      if (!crop->data[i])
        continue;
      k = at_light (guide[i], out[i]);
      /* The Poisson colour was solved with the light from the lips as they are. */
      kp = at_light (poisson[i], out[i]);
      for (int c = 1; c < 3; c++)
        out[c * n + i] = (float) (ring[i] * kp * out[c * n + i]
                                  + (1 - ring[i]) * k * guide[c * n + i]);
    }
}

/* The weight of the lips' own values at each pixel of @crop's mask: 1 next to the lips,
 * fading (a half cosine) to 0 at @fade pixels in. */
static float *
lips_ring (const CreaseLabels *crop, double fade)
{
  gsize n = (gsize) crop->width * crop->height;
  float *d = g_new (float, n);

  fade = MAX (fade, 2.0);
  crease_distance_transform (crop, d);
  for (gsize i = 0; i < n; i++)
    d[i] = d[i] <= 1 ? 1.0f : d[i] >= fade ? 0.0f
           : (float) (0.5 * (1 + cos (G_PI * (d[i] - 1) / (fade - 1))));
  return d;
}

/* The median of @known (the target's light) on the pixels next to @crop's mask: the
 * lips the fill starts from. */
static double
lips_median (const CreaseLabels *crop, const float *known)
{
  int w = crop->width, h = crop->height;
  g_autoptr (GArray) v = g_array_new (FALSE, FALSE, sizeof (float));

  for (int y = 1; y < h - 1; y++)
    for (int x = 1; x < w - 1; x++)
      {
        gsize i = (gsize) y * w + x;

        if (!crop->data[i] && (crop->data[i - 1] || crop->data[i + 1] || crop->data[i - w]
                               || crop->data[i + w]))
          g_array_append_val (v, known[i]);
      }
  return v->len ? crease_percentile ((float *) v->data, v->len, 50.0) : NAN;
}

/* The fill's light starts inside from the target's lips as the gain measured them
 * (@lips, the median of F_tn's lips' ring; NaN: the median of the pixels around the
 * mask), and from the lips' own values only in the ring along them (@ring). A Poisson
 * fill carries every step of its boundary inwards: the opening's edge lies on the warped
 * lips next to a closed target's dark seam, and 2 px of landmark noise that moved it onto
 * the seam took the boundary's median from 119 to 97 and darkened 030 -> 136's teeth by
 * 21 grey levels. @out holds the fill from the lips as they are; @solver solves again
 * from the flat lips. */
static gboolean
light_from_lips (CreaseDawfSolver *solver, const CreaseLabels *crop, double lips, float *known,
                 const float *guide, const float *lambda, const float *ring, float *out,
                 GError **error)
{
  gsize n = (gsize) crop->width * crop->height;
  double median = isnan (lips) ? lips_median (crop, known) : lips;
  g_autofree float *flat = NULL;

  if (isnan (median))
    return TRUE;
  flat = g_new (float, n);
  for (gsize i = 0; i < n; i++)
    known[i] = (float) median;
  if (!crease_dawf_solve (solver, known, guide, known, lambda, flat, error))
    return FALSE;
  for (gsize i = 0; i < n; i++)
    if (crop->data[i])
      out[i] = ring[i] * out[i] + (1 - ring[i]) * flat[i];
  return TRUE;
}

/* A photo's 8-bit RGB read a row at a time, at coordinates of its face box (@dx, @dy). */
typedef struct {
  const CreaseImage *image;
  int dx, dy, row_y;
  guint8 *row;
} PhotoRows;

static void
photo_rows_init (PhotoRows *rows, const CreaseMouthPhoto *photo)
{
  rows->image = photo->image;
  rows->dx = photo->box ? photo->box->x : 0;
  rows->dy = photo->box ? photo->box->y : 0;
  rows->row_y = G_MININT;
  rows->row = g_malloc ((gsize) 3 * photo->image->width);
}

/* Pixel (@x, @y) of the box; the rows are visited in order. */
static const guint8 *
photo_rows_pixel (PhotoRows *rows, int x, int y)
{
  if (y != rows->row_y)
    {
      crease_image_get_row (rows->image, y + rows->dy, rows->row);
      rows->row_y = y;
    }
  return rows->row + 3 * (x + rows->dx);
}

/* crease_polygon_foreach() over the pixels of @photo in its box's coordinates. */
static void
photo_polygon_foreach (PhotoRows *rows, const CreasePoint *in, int n_in, const CreasePoint *out,
                       int n_out, CreasePixelFunc func, gpointer data)
{
  int W = rows->image->width, H = rows->image->height;

  crease_polygon_foreach (in, n_in, out, n_out, -rows->dx, -rows->dy, W - rows->dx,
                          H - rows->dy, func, data);
}

typedef struct {
  PhotoRows rows;
  GArray *values;
} LightScan;

static void
light_pixel (int x, int y, gpointer data)
{
  LightScan *scan = data;
  const guint8 *q = photo_rows_pixel (&scan->rows, x, y);
  float v = (float) (0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2]);

  g_array_append_val (scan->values, v);
}

/* Percentile @p of the light (Y) of @photo inside its landmarks' polygon @outer and
 * outside @inner (nullable); -1 under MIN_PIXELS pixels. */
static double
polygon_light (const CreaseMouthPhoto *photo, const int *outer, int n_outer, const int *inner,
               int n_inner, double p)
{
  const CreasePoint *pts = photo->landmarks->points;
  CreasePoint a[12], b[12];
  g_autoptr (GArray) values = g_array_new (FALSE, FALSE, sizeof (float));
  LightScan scan = { .values = values };
  double light = -1;

  for (int k = 0; k < n_outer; k++)
    a[k] = pts[outer[k]];
  for (int k = 0; k < n_inner; k++)
    b[k] = pts[inner[k]];
  photo_rows_init (&scan.rows, photo);
  photo_polygon_foreach (&scan.rows, a, n_outer, n_inner ? b : NULL, n_inner, light_pixel,
                         &scan);
  g_free (scan.rows.row);
  if (values->len >= MIN_PIXELS)
    light = crease_percentile ((float *) values->data, values->len, p);
  return light;
}

/* The white of both eyes: the brightest of the lids' polygons, the sclera. */
static double
eye_white (const CreaseMouthPhoto *photo)
{
  static const int left[] = { 36, 37, 38, 39, 40, 41 }, right[] = { 42, 43, 44, 45, 46, 47 };
  double l = polygon_light (photo, left, 6, NULL, 0, EYE_PERCENTILE);
  double r = polygon_light (photo, right, 6, NULL, 0, EYE_PERCENTILE);

  return l < 0 || r < 0 ? -1 : (l + r) / 2;
}

/* The light of the nose (its bridge to its base): what a smile leaves as it was, to tell
 * F_se's exposure from F_sn's. */
static double
nose_light (const CreaseMouthPhoto *photo)
{
  static const int nose[] = { 27, 35, 33, 31 };

  return polygon_light (photo, nose, 4, NULL, 0, 50.0);
}

static const int outer_lip[] = { 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59 };
static const int inner_lip[] = { 60, 61, 62, 63, 64, 65, 66, 67 };

double
crease_mouth_measure (const CreaseMouthPhoto *photo, CreaseMouthMeasure measure)
{
  switch (measure)
    {
    case CREASE_MOUTH_WHITE:
      return eye_white (photo);
    case CREASE_MOUTH_NOSE:
      return nose_light (photo);
    case CREASE_MOUTH_TEETH:
      return polygon_light (photo, inner_lip, 8, NULL, 0, TEETH_PERCENTILE);
    case CREASE_MOUTH_LIPS:
      return polygon_light (photo, outer_lip, 12, inner_lip, 8, 50.0);
    default:
      g_return_val_if_reached (-1);
    }
}

void
crease_mouth_measure_points (CreaseMouthMeasure measure, int *first, int *last)
{
  static const int points[][2] = { [CREASE_MOUTH_WHITE] = { 36, 47 },
                                   [CREASE_MOUTH_NOSE] = { 27, 35 },
                                   [CREASE_MOUTH_TEETH] = { 60, 67 },
                                   [CREASE_MOUTH_LIPS] = { 48, 67 } };

  *first = points[measure][0];
  *last = points[measure][1];
}

double
crease_mouth_fill_gain (const CreaseMouthGainFigures *f, double *lips)
{
  double e, g, w;

  *lips = f->lips_tn < 0 ? NAN : f->lips_tn;
  if (f->white_sn <= 0 || f->white_tn <= 0 || f->teeth_se < 0 || f->lips_se < 0
      || f->lips_tn < 0 || f->teeth_se - f->lips_se <= TEETH_FROM)
    return 1.0;
  /* F_se's eyes narrow in a smile, so its exposure is F_sn's times their noses' ratio. */
  e = f->white_tn / f->white_sn;
  if (f->nose_sn > 0 && f->nose_se > 0)
    e /= f->nose_se / f->nose_sn;
  /* The fill is the target's lips plus g times F_se's differences from its lips: g puts
   * the source's teeth at e times their light. A sliver of a mouth shows no teeth against
   * its lips, and the ratio's small denominator would only amplify noise: there g goes
   * to 1, the plain fill. */
  g = (e * f->teeth_se - f->lips_tn) / (f->teeth_se - f->lips_se);
  w = (f->teeth_se - f->lips_se - TEETH_FROM) / (TEETH_TO - TEETH_FROM);
  w = w >= 1 ? 1 : w * w * (3 - 2 * w);
  g = 1 + w * (g - 1);
  return CLAMP (g, GAIN_MIN, GAIN_MAX);
}

typedef struct {
  PhotoRows rows;
  double n, sum[2], sum2[2], min_y;
} ColourScan;

static void
colour_pixel (int x, int y, gpointer data)
{
  ColourScan *scan = data;
  const guint8 *q = photo_rows_pixel (&scan->rows, x, y);
  double Y, c[2];

  Y = 0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2];
  if (Y < COLOUR_DARK || Y < scan->min_y)
    return;
  c[0] = (q[2] - Y) / Y;
  c[1] = (q[0] - Y) / Y;
  scan->n++;
  for (int k = 0; k < 2; k++)
    {
      scan->sum[k] += c[k];
      scan->sum2[k] += c[k] * c[k];
    }
}

/* The chromaticity (U/Y, V/Y) of @photo's pixels inside the polygon of its landmarks
 * @outer (@n), at least @min_y light, summed into @scan. */
static void
scan_colour (const CreaseMouthPhoto *photo, const int *outer, int n, double min_y,
             ColourScan *scan)
{
  CreasePoint a[27];

  for (int k = 0; k < n; k++)
    a[k] = photo->landmarks->points[outer[k]];
  scan->min_y = min_y;
  photo_rows_init (&scan->rows, photo);
  photo_polygon_foreach (&scan->rows, a, n, NULL, 0, colour_pixel, scan);
  g_free (scan->rows.row);
}

/* The share of @photo's colours a fill keeps: a smoothstep of the spread (a standard
 * deviation) of the chromaticity over its face, the jaw 0..16 and the brows back 26..17,
 * from COLOUR_FROM to COLOUR_TO; 1 when too few pixels are seen. Sets @tone to its mean. */
static double
face_colour (const CreaseMouthPhoto *photo, double tone[2])
{
  static const int face[27] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                                26, 25, 24, 23, 22, 21, 20, 19, 18, 17 };
  ColourScan scan = { .n = 0 };
  double var = 0, w;

  tone[0] = tone[1] = 0.0;
  scan_colour (photo, face, 27, 0, &scan);
  if (scan.n < MIN_PIXELS)
    return 1.0;
  for (int k = 0; k < 2; k++)
    {
      tone[k] = scan.sum[k] / scan.n;
      var += MAX (0.0, scan.sum2[k] / scan.n - tone[k] * tone[k]);
    }
  w = (sqrt (var) - COLOUR_FROM) / (COLOUR_TO - COLOUR_FROM);
  return w >= 1 ? 1.0 : w <= 0 ? 0.0 : w * w * (3 - 2 * w);
}

/* The chromaticity of the white of @photo's eyes: the pixels of both lids' polygons at
 * or above each eye's WHITE_PERCENTILE of light (the sclera, not the iris or the lashes);
 * (0, 0), grey, when too few are seen. */
static void
eye_white_colour (const CreaseMouthPhoto *photo, double tone[2])
{
  static const int lids[2][6] = { { 36, 37, 38, 39, 40, 41 }, { 42, 43, 44, 45, 46, 47 } };
  ColourScan scan = { .n = 0 };

  tone[0] = tone[1] = 0.0;
  for (int e = 0; e < 2; e++)
    {
      double from = polygon_light (photo, lids[e], 6, NULL, 0, WHITE_PERCENTILE);

      if (from >= 0)
        scan_colour (photo, lids[e], 6, from, &scan);
    }
  if (scan.n < MIN_PIXELS)
    return;
  for (int k = 0; k < 2; k++)
    tone[k] = scan.sum[k] / scan.n;
}

void
crease_mouth_target_colour (const CreaseMouthPhoto *tn, CreaseMouthLight *light)
{
  light->keep_colour = face_colour (tn, light->tone);
  eye_white_colour (tn, light->white);
}

double
crease_mouth_source_colour (const CreaseMouthPhoto *se)
{
  double tone[2];

  return face_colour (se, tone);
}

/* F_se's colour at a pixel of light @Y (@u, @v: B - Y, R - Y) where the fill cannot keep
 * all of it: a greyscale or toned target keeps only @light's keep_colour of it, the rest
 * its own tone at that light, so that it is not given the source's red lips and cream
 * teeth; a colour target under a greyscale source takes, for what the source lacks, the
 * colour of its eyes' white at that light, the one white thing it shows as teeth are. */
static void
target_colour (const CreaseMouthLight *light, double Y, float *u, float *v)
{
  double k = light->keep_colour, ks = light->source_colour;

  if (ks < 1)
    {
      *u = (float) (ks * *u + (1 - ks) * light->white[0] * Y);
      *v = (float) (ks * *v + (1 - ks) * light->white[1] * Y);
    }
  *u = (float) (k * *u + (1 - k) * light->tone[0] * Y);
  *v = (float) (k * *v + (1 - k) * light->tone[1] * Y);
}

gboolean
crease_mouth_fill (const CreaseLabels *mask, const CreaseImage *se_rgb,
                   const CreaseLandmarks *se, const CreaseLandmarks *te,
                   const CreaseLandmarks *tn, const CreaseMouthLight *light,
                   CreaseImage *tn_yuv, CreaseDawfSolver **solver, GError **error)
{
  int W = mask->width, H = mask->height, x0, y0, w, h;
  CreaseRect box;
  g_autoptr (CreaseLabels) crop = NULL;
  g_autofree float *guide = NULL, *known = NULL, *lambda = NULL, *out = NULL, *ring = NULL;
  g_autofree float *poisson = NULL;
  Fan fan;

  g_return_val_if_fail (tn_yuv->channels == 3 && tn_yuv->width == W && tn_yuv->height == H,
                        FALSE);
  if (!crease_labels_bounds_grown (mask, MARGIN, &box))
    return TRUE;
  x0 = box.x;
  y0 = box.y;
  w = box.width;
  h = box.height;
  crop = crease_labels_crop (mask, &box);
  if (*solver == NULL || !crease_dawf_solver_matches (*solver, crop))
    {
      g_clear_pointer (solver, crease_dawf_solver_free);
      *solver = crease_dawf_solver_new (crop, error);
      if (*solver == NULL)
        return FALSE;
    }

  fan_init (&fan, se, te, tn);
  guide = g_new (float, (gsize) 3 * w * h);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        CreasePoint s = fan_map (&fan, x0 + x, y0 + y);
        double rgb[3], Y;
        gsize i = (gsize) y * w + x, n = (gsize) w * h;

        sample_rgb (se_rgb, s.x, s.y, rgb);
        for (int c = 0; c < 3; c++)
          rgb[c] *= light->gain;
        Y = 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2];
        guide[i] = (float) Y;
        guide[n + i] = (float) (rgb[2] - Y);
        guide[2 * n + i] = (float) (rgb[0] - Y);
        if (light->keep_colour < 1 || light->source_colour < 1)
          target_colour (light, Y, &guide[n + i], &guide[2 * n + i]);
      }
  known = g_new (float, (gsize) w * h);
  out = g_new (float, (gsize) 3 * w * h);
  lambda = g_new (float, (gsize) w * h);
  for (gsize i = 0; i < (gsize) w * h; i++)
    lambda[i] = 1.0f;
  for (int c = 0; c < 3; c++)
    {
      const float *plane = crease_image_plane (tn_yuv, c);

      for (int y = 0; y < h; y++)
        memcpy (known + (gsize) y * w, plane + (gsize) (y0 + y) * W + x0, w * sizeof (float));
      /* sn = tn makes the right-hand side of doc/algorithm.md §5 the guidance's differences alone,
       * with the target's pixels as the known boundary: Poisson blending. */
      if (!crease_dawf_solve (*solver, known, guide + (gsize) c * w * h, known, lambda,
                              out + (gsize) c * w * h, error))
        return FALSE;
      if (c == 0)
        {
          poisson = g_memdup2 (out, (gsize) w * h * sizeof (float));
          ring = lips_ring (crop, FADE_IOD * crease_landmarks_iod (te));
          if (!light_from_lips (*solver, crop, light->lips, known, guide, lambda, ring, out,
                                error))
            return FALSE;
        }
    }
  keep_source_colour (crop, guide, ring, poisson, out);
  for (int c = 0; c < 3; c++)
    {
      float *plane = crease_image_plane (tn_yuv, c);

      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          if (crop->data[(gsize) y * w + x])
            plane[(gsize) (y0 + y) * W + x0 + x] = out[(gsize) c * w * h + (gsize) y * w + x];
    }
  return TRUE;
}
