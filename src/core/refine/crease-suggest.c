/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Suggested wrinkle regions: band-passed lighting change of a registered source pair. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include "crease-suggest.h"
#include "crease-eri.h"
#include "crease-error.h"
#include "crease-plane.h"
#include "crease-regions.h"

#include <math.h>
#include <string.h>

void
crease_suggest_params_init (CreaseSuggestParams *params)
{
  *params = (CreaseSuggestParams) {
    .sigma_fine = 0.01,
    .sigma_coarse = 0.05,
    .sigma_energy = 0.025,
    .fraction = 0.15,
    .open_radius = 0.005,
    .close_radius = 0.03,
    .min_area = 0.002,
    .eye_margin = 0.06,
    .mouth_margin = 0.05,
    .brow_half_width = 0.08,
    .nose_margin = 0.03,
    .border_margin = 0.06,
    .max_regions = CREASE_SUGGEST_MAX_REGIONS,
    .aligned = TRUE,
  };
}

void
crease_suggestion_free (CreaseSuggestion *suggestion)
{
  if (suggestion == NULL)
    return;
  crease_labels_free (suggestion->labels);
  g_free (suggestion);
}

CreaseAffine
crease_suggest_registration (const CreaseLandmarks *sn, const CreaseLandmarks *se)
{
  return crease_similarity_fit (se, sn, crease_stable_points, G_N_ELEMENTS (crease_stable_points));
}

/* ---- Difference and band-pass ---- */

/* doc/algorithm.md §4 luma of pixel @o, as crease_image_luma() computes it; 1-channel images are
 * Y. */
static float
luma_at (const CreaseImage *image, gsize o)
{
  const float *p = image->data;
  gsize n = crease_image_n_pixels (image);

  if (crease_image_is_compact (image))
    {
      const guint8 *q = crease_image_compact_row (image, (int) (o / image->width))
                        + 3 * (o % image->width);

      return (float) (0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2]);
    }
  if (image->channels == 1)
    return p[o];
  return (float) (0.299 * p[o] + 0.587 * p[n + o] + 0.114 * p[2 * n + o]);
}

float *
crease_suggest_difference (const CreaseImage *sn, const CreaseImage *se,
                           const CreaseAffine *se_to_sn, int x0, int y0, int x1, int y1)
{
  const CreaseAffine *a = se_to_sn;
  int w = x1 - x0, h = y1 - y0, sx0, sy0, sx1, sy1, sw, sh;
  double minx, miny, maxx, maxy;
  CreasePoint corner[4];
  g_autofree float *ysn = NULL;
  float *d;

  g_return_val_if_fail (sn != NULL && se != NULL && se_to_sn != NULL, NULL);
  g_return_val_if_fail (0 <= x0 && x0 < x1 && x1 <= se->width, NULL);
  g_return_val_if_fail (0 <= y0 && y0 < y1 && y1 <= se->height, NULL);

  /* Only the part of F_sn that the box maps onto needs its luma. */
  for (int c = 0; c < 4; c++)
    corner[c] = crease_affine_apply (a, (CreasePoint) { c % 2 ? x1 - 1 : x0,
                                                        c / 2 ? y1 - 1 : y0 });
  crease_points_bounds (corner, 4, &minx, &miny, &maxx, &maxy);
  sx0 = (int) CLAMP (floor (minx) - 1, 0, sn->width - 1);
  sy0 = (int) CLAMP (floor (miny) - 1, 0, sn->height - 1);
  sx1 = (int) CLAMP (ceil (maxx) + 2, sx0 + 1, sn->width);
  sy1 = (int) CLAMP (ceil (maxy) + 2, sy0 + 1, sn->height);
  sw = sx1 - sx0;
  sh = sy1 - sy0;
  ysn = g_new (float, (gsize) sw * sh);
  for (int y = 0; y < sh; y++)
    for (int x = 0; x < sw; x++)
      ysn[(gsize) y * sw + x] = luma_at (sn, (gsize) (sy0 + y) * sn->width + sx0 + x);

  d = g_new (float, (gsize) w * h);
  for (int y = 0; y < h; y++)
    {
      double qx = a->m[0] * x0 + a->m[1] * (y0 + y) + a->m[2] - sx0;
      double qy = a->m[3] * x0 + a->m[4] * (y0 + y) + a->m[5] - sy0;

      for (int x = 0; x < w; x++, qx += a->m[0], qy += a->m[3])
        d[(gsize) y * w + x] = luma_at (se, (gsize) (y0 + y) * se->width + x0 + x)
                               - (float) crease_plane_bilinear (ysn, sw, sh, qx, qy);
    }
  return d;
}

/* The Gaussian of doc/algorithm.md §6 (truncated at 4 sigma, replicated borders), in
 * place; @tmp has w * h floats. */
static void
blur (float *data, float *tmp, int w, int h, double sigma)
{
  if (sigma <= 0)
    return;
  crease_gaussian_blur (data, tmp, w, h, sigma);
  memcpy (data, tmp, (gsize) w * h * sizeof (float));
}

void
crease_suggest_band_pass (float *d, int w, int h, double sigma_fine, double sigma_coarse)
{
  gsize n = (gsize) w * h;
  g_autofree float *coarse = g_memdup2 (d, n * sizeof (float));
  g_autofree float *tmp = g_new (float, n);

  blur (d, tmp, w, h, sigma_fine);
  blur (coarse, tmp, w, h, sigma_coarse);
  for (gsize i = 0; i < n; i++)
    d[i] -= coarse[i];
}

/* ---- Masks from landmarks ---- */

static double
cross (CreasePoint o, CreasePoint a, CreasePoint b)
{
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

static int
compare_points (const void *pa, const void *pb)
{
  const CreasePoint *a = pa, *b = pb;

  if (a->x != b->x)
    return a->x < b->x ? -1 : 1;
  return (a->y > b->y) - (a->y < b->y);
}

/* Andrew's monotone chain; @hull has room for 2 * n points. Returns its size. */
static int
convex_hull (CreasePoint *pts, int n, CreasePoint *hull)
{
  int k = 0;

  qsort (pts, n, sizeof *pts, compare_points);
  for (int i = 0; i < n; i++)
    {
      while (k >= 2 && cross (hull[k - 2], hull[k - 1], pts[i]) <= 0)
        k--;
      hull[k++] = pts[i];
    }
  for (int i = n - 2, lower = k + 1; i >= 0; i--)
    {
      while (k >= lower && cross (hull[k - 2], hull[k - 1], pts[i]) <= 0)
        k--;
      hull[k++] = pts[i];
    }
  return MAX (k - 1, 0);
}

/* Even-odd rule on the pixel centre. */
static gboolean
inside_polygon (const CreasePoint *poly, int n, double x, double y)
{
  gboolean in = FALSE;

  for (int i = 0, j = n - 1; i < n; j = i++)
    if ((poly[i].y > y) != (poly[j].y > y)
        && x < poly[j].x + (y - poly[j].y) * (poly[i].x - poly[j].x) / (poly[i].y - poly[j].y))
      in = !in;
  return in;
}

static double
segment_distance2 (CreasePoint a, CreasePoint b, double x, double y)
{
  double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((x - a.x) * dx + (y - a.y) * dy) / len2 : 0;

  t = CLAMP (t, 0, 1);
  dx = a.x + t * dx - x;
  dy = a.y + t * dy - y;
  return dx * dx + dy * dy;
}

/* Marks the pixels within @margin of segment ab. */
static void
mark_capsule (CreasePoint a, CreasePoint b, double margin, int width, int height,
              guint8 *mask)
{
  int x0 = (int) MAX (0, floor (MIN (a.x, b.x) - margin));
  int y0 = (int) MAX (0, floor (MIN (a.y, b.y) - margin));
  int x1 = (int) MIN (width - 1, ceil (MAX (a.x, b.x) + margin));
  int y1 = (int) MIN (height - 1, ceil (MAX (a.y, b.y) + margin));

  for (int y = y0; y <= y1; y++)
    for (int x = x0; x <= x1; x++)
      if (segment_distance2 (a, b, x, y) <= margin * margin)
        mask[(gsize) y * width + x] = 1;
}

/* Marks the pixels inside @poly (when @closed) or within @margin of its edges. */
static void
mark_polygon (const CreasePoint *poly, int n, gboolean closed, double margin, int width,
              int height, guint8 *mask)
{
  double miny, maxy, minx, maxx;

  for (int i = 0; i < n - (closed ? 0 : 1); i++)
    mark_capsule (poly[i], poly[(i + 1) % n], margin, width, height, mask);
  if (!closed)
    return;
  crease_points_bounds (poly, n, &minx, &miny, &maxx, &maxy);
  for (int y = (int) MAX (0, ceil (miny)); y <= (int) MIN (height - 1, floor (maxy)); y++)
    for (int x = (int) MAX (0, ceil (minx)); x <= (int) MIN (width - 1, floor (maxx)); x++)
      if (inside_polygon (poly, n, x, y))
        mask[(gsize) y * width + x] = 1;
}

/* The convex hull of the jaw and brow points; @hull has room for 54. */
static int
face_hull (const CreaseLandmarks *landmarks, CreasePoint *hull)
{
  CreasePoint pts[27];

  memcpy (pts, landmarks->points, sizeof pts);
  return convex_hull (pts, 27, hull);
}

/* Inside a counter-clockwise convex polygon, its outline included. */
static gboolean
inside_convex (const CreasePoint *hull, int n, double x, double y)
{
  for (int i = 0; i < n; i++)
    if (cross (hull[i], hull[(i + 1) % n], (CreasePoint) { x, y }) < 0)
      return FALSE;
  return TRUE;
}

void
crease_suggest_face_mask (const CreaseLandmarks *landmarks, int width, int height,
                          guint8 *mask)
{
  CreasePoint hull[54];
  double miny, maxy, minx, maxx;
  int n;

  g_return_if_fail (landmarks != NULL && landmarks->n >= CREASE_N_IBUG && mask != NULL);

  n = face_hull (landmarks, hull);
  memset (mask, 0, (gsize) width * height);
  if (n < 3)
    return;
  crease_points_bounds (hull, n, &minx, &miny, &maxx, &maxy);
  for (int y = (int) MAX (0, ceil (miny)); y <= (int) MIN (height - 1, floor (maxy)); y++)
    for (int x = (int) MAX (0, ceil (minx)); x <= (int) MIN (width - 1, floor (maxx)); x++)
      if (inside_convex (hull, n, x, y))
        mask[(gsize) y * width + x] = 1;
}

static void
mark_range (const CreaseLandmarks *lm, int first, int last, gboolean closed, double margin,
            int width, int height, guint8 *mask)
{
  mark_polygon (lm->points + first, last - first + 1, closed, margin, width, height, mask);
}

void
crease_suggest_exclusion_mask (const CreaseLandmarks *landmarks, double iod,
                               const CreaseSuggestParams *params, int width, int height,
                               guint8 *mask)
{
  g_return_if_fail (landmarks != NULL && landmarks->n >= CREASE_N_IBUG);
  g_return_if_fail (params != NULL && mask != NULL);

  mark_range (landmarks, 36, 41, TRUE, params->eye_margin * iod, width, height, mask);
  mark_range (landmarks, 42, 47, TRUE, params->eye_margin * iod, width, height, mask);
  mark_range (landmarks, 48, 59, TRUE, params->mouth_margin * iod, width, height, mask);
  mark_range (landmarks, 30, 35, TRUE, params->nose_margin * iod, width, height, mask);
  mark_range (landmarks, 17, 21, FALSE, params->brow_half_width * iod, width, height, mask);
  mark_range (landmarks, 22, 26, FALSE, params->brow_half_width * iod, width, height, mask);
  if (params->border_margin > 0)
    {
      CreasePoint hull[54];
      int n = face_hull (landmarks, hull);

      for (int i = 0; i < n; i++)
        mark_capsule (hull[i], hull[(i + 1) % n], params->border_margin * iod, width, height,
                      mask);
    }
}

/* ---- Binary morphology on a box, by integral images ---- */

/* Square erosion (@erode) or dilation of @m (w x h, 0/1) by radius @r; outside the box
 * counts as 0. */
static void
morph (guint8 *m, int w, int h, int r, gboolean erode)
{
  g_autofree gint32 *s = g_new0 (gint32, (gsize) (w + 1) * (h + 1));

  if (r <= 0)
    return;
  for (int y = 0; y < h; y++)
    {
      gint32 row = 0;
      for (int x = 0; x < w; x++)
        {
          row += m[(gsize) y * w + x];
          s[(gsize) (y + 1) * (w + 1) + x + 1] = s[(gsize) y * (w + 1) + x + 1] + row;
        }
    }
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        int xa = MAX (0, x - r), xb = MIN (w, x + r + 1);
        int ya = MAX (0, y - r), yb = MIN (h, y + r + 1);
        gint32 count = s[(gsize) yb * (w + 1) + xb] - s[(gsize) ya * (w + 1) + xb]
                       - s[(gsize) yb * (w + 1) + xa] + s[(gsize) ya * (w + 1) + xa];

        if (erode)
          /* a window cut by the box border holds outside pixels, which are 0 */
          m[(gsize) y * w + x] = count == (2 * r + 1) * (2 * r + 1);
        else
          m[(gsize) y * w + x] = count > 0;
      }
}

/* ---- Connected components ---- */

typedef struct {
  int label;
  gsize area;
} Component;

static int
compare_components (const void *pa, const void *pb)
{
  const Component *a = pa, *b = pb;

  if (a->area != b->area)
    return a->area > b->area ? -1 : 1;
  return a->label - b->label;
}

/* Labels the 8-connected components of @m (w x h) in @comp (1.., 0 = background);
 * returns their count and their areas in @out (transfer full). */
static int
components (const guint8 *m, int w, int h, int *comp, Component **out)
{
  gsize n = (gsize) w * h, count = 0;
  g_autofree int *pixels = g_new (int, n);
  Component *list;
  int n_comp;

  for (gsize i = 0; i < n; i++)
    if (m[i])
      pixels[count++] = (int) i;
  memset (comp, 0, n * sizeof (int));
  n_comp = crease_mask_components (m, w, pixels, count, comp);
  list = g_new0 (Component, MAX (n_comp, 1));
  for (int c = 0; c < n_comp; c++)
    list[c].label = c + 1;
  /* crease_mask_components() numbers from 0; here 0 is the background. */
  for (gsize k = 0; k < count; k++)
    {
      int *c = &comp[pixels[k]];

      list[*c].area++;
      *c += 1;
    }
  *out = list;
  return n_comp;
}

/* ---- The suggestion ---- */

static gboolean
check_landmarks (const CreaseLandmarks *lm, const CreaseImage *image, const char *what,
                 GError **error)
{
  if (lm == NULL || lm->n < CREASE_N_IBUG)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The %s photo has no landmarks: suggestions need its 68 points"), what);
      return FALSE;
    }
  if (!crease_landmarks_check (lm, image->width, image->height, what, error))
    return FALSE;
  if (!(crease_landmarks_iod (lm) >= 1))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The eyes of the %s photo's landmarks (36..41, 42..47) coincide: "
                   "correct them first"), what);
      return FALSE;
    }
  return TRUE;
}

static gboolean
check_params (const CreaseSuggestParams *p, GError **error)
{
  if (p->sigma_fine >= 0 && p->sigma_coarse > p->sigma_fine && p->sigma_energy >= 0
      && p->fraction > 0 && p->fraction < 1 && p->open_radius >= 0 && p->close_radius >= 0
      && p->min_area >= 0 && p->eye_margin >= 0 && p->mouth_margin >= 0
      && p->brow_half_width >= 0 && p->nose_margin >= 0 && p->border_margin >= 0
      && p->max_regions >= 1
      && p->max_regions <= CREASE_SUGGEST_MAX_REGIONS)
    return TRUE;
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
               _("Bad suggestion parameters: need 0 ≤ sigma_fine < sigma_coarse, 0 < fraction "
               "< 1, margins ≥ 0 and 1 ≤ max_regions ≤ %d"), CREASE_SUGGEST_MAX_REGIONS);
  return FALSE;
}

/* The neutral landmarks carried onto F_se's grid by the inverse registration. */
static CreaseLandmarks *
neutral_on_se (const CreaseLandmarks *sn, const CreaseAffine *se_to_sn)
{
  CreaseLandmarks *out = crease_landmarks_copy (sn);
  CreaseAffine inv;

  if (!crease_affine_invert (se_to_sn, &inv))
    return out;
  for (int i = 0; i < out->n; i++)
    out->points[i] = crease_affine_apply (&inv, sn->points[i]);
  return out;
}

/* Selects the candidate pixels (face minus exclusions) of the box whose smoothed
 * band-pass energy is in the top @fraction; returns how many candidates there are. */
static gsize
select_energy (float *energy, const guint8 *candidate, gsize n, double fraction, guint8 *sel)
{
  g_autofree float *values = g_new (float, n);
  gsize count = 0;
  float threshold;

  for (gsize i = 0; i < n; i++)
    if (candidate[i])
      values[count++] = energy[i];
  memset (sel, 0, n);
  if (count == 0)
    return 0;
  threshold = (float) crease_percentile (values, count, 100.0 * (1.0 - fraction));
  for (gsize i = 0; i < n; i++)
    sel[i] = candidate[i] && energy[i] > threshold;
  return count;
}

CreaseSuggestion *
crease_suggest_regions (const CreaseImage *sn, const CreaseLandmarks *sn_landmarks,
                        const CreaseImage *se, const CreaseLandmarks *se_landmarks,
                        const CreaseSuggestParams *params, GError **error)
{
  CreaseSuggestParams defaults;
  g_autoptr (CreaseLandmarks) sn_here = NULL;
  g_autofree guint8 *face = NULL, *excluded = NULL, *cand = NULL, *sel = NULL;
  g_autofree float *d = NULL, *tmp = NULL;
  g_autofree int *comp = NULL;
  g_autofree Component *list = NULL;
  CreaseSuggestion *s;
  CreaseAffine reg;
  int W, H, x0 = G_MAXINT, y0 = G_MAXINT, x1 = -1, y1 = -1, w, h, n_comp;
  gsize n, face_area = 0, min_area;
  double iod;

  g_return_val_if_fail (sn != NULL && se != NULL, NULL);

  if (params == NULL)
    {
      crease_suggest_params_init (&defaults);
      params = &defaults;
    }
  if (!check_params (params, error)
      || !check_landmarks (sn_landmarks, sn, "source neutral", error)
      || !check_landmarks (se_landmarks, se, "source expression", error))
    return NULL;

  W = se->width;
  H = se->height;
  iod = crease_landmarks_iod (se_landmarks);
  reg = crease_suggest_registration (sn_landmarks, se_landmarks);
  sn_here = neutral_on_se (sn_landmarks, &reg);

  face = g_new (guint8, (gsize) W * H);
  excluded = g_new0 (guint8, (gsize) W * H);
  crease_suggest_face_mask (se_landmarks, W, H, face);
  crease_suggest_exclusion_mask (se_landmarks, iod, params, W, H, excluded);
  crease_suggest_exclusion_mask (sn_here, iod, params, W, H, excluded);

  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++)
      if (face[(gsize) y * W + x])
        {
          face_area++;
          x0 = MIN (x0, x);
          x1 = MAX (x1, x);
          y0 = MIN (y0, y);
          y1 = MAX (y1, y);
        }
  if (face_area == 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The jaw and brow landmarks (0..26) of the source expression photo "
                   "enclose no pixel: correct them first"));
      return NULL;
    }

  /* The face's box grown by the band-pass's reach, so that on the face the band-pass is
   * that of the whole image: only its replicated border differs, and it is outside. */
  {
    int reach = (int) ceil (4 * params->sigma_coarse * iod);

    x0 = MAX (0, x0 - reach);
    y0 = MAX (0, y0 - reach);
    x1 = MIN (W - 1, x1 + reach);
    y1 = MIN (H - 1, y1 + reach);
  }
  w = x1 + 1 - x0;
  h = y1 + 1 - y0;
  n = (gsize) w * h;
  /* On the aligned pair a moustache that moved with the smile cancels, as in the mapping's
   * D_src; by the similarity alone it was often the largest suggestion (doc/algorithm.md
   * §11). */
  if (params->aligned)
    d = crease_suggest_aligned_difference (sn, sn_landmarks, se, se_landmarks, x0, y0,
                                           x1 + 1, y1 + 1);
  if (d == NULL)
    d = crease_suggest_difference (sn, se, &reg, x0, y0, x1 + 1, y1 + 1);
  crease_suggest_band_pass (d, w, h, params->sigma_fine * iod, params->sigma_coarse * iod);
  for (gsize i = 0; i < n; i++)
    d[i] = fabsf (d[i]);
  tmp = g_new (float, n);
  blur (d, tmp, w, h, params->sigma_energy * iod);

  cand = g_new (guint8, n);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gsize o = (gsize) (y0 + y) * W + x0 + x;
        cand[(gsize) y * w + x] = face[o] && !excluded[o];
      }
  sel = g_new (guint8, n);
  if (select_energy (d, cand, n, params->fraction, sel) == 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_REGIONS,
                   _("The eyes, brows, nose and mouth cover the whole face of the source "
                   "expression photo: no room for a wrinkle region"));
      return NULL;
    }
  morph (sel, w, h, (int) round (params->open_radius * iod), TRUE);
  morph (sel, w, h, (int) round (params->open_radius * iod), FALSE);
  morph (sel, w, h, (int) round (params->close_radius * iod), FALSE);
  morph (sel, w, h, (int) round (params->close_radius * iod), TRUE);
  for (gsize i = 0; i < n; i++)
    sel[i] = sel[i] && cand[i];

  comp = g_new (int, n);
  n_comp = components (sel, w, h, comp, &list);
  if (n_comp > 1)
    qsort (list, n_comp, sizeof *list, compare_components);

  s = g_new0 (CreaseSuggestion, 1);
  s->labels = crease_labels_new (W, H);
  s->face_area = face_area;
  min_area = (gsize) ceil (params->min_area * face_area);
  {
    g_autofree guint8 *map = g_new0 (guint8, n_comp + 1);

    for (int i = 0; i < n_comp && s->n_regions < params->max_regions; i++)
      if (list[i].area >= MAX (min_area, 1))
        {
          map[list[i].label] = (guint8) (s->n_regions + 1);
          s->area[s->n_regions++] = list[i].area;
        }
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++)
        s->labels->data[(gsize) (y0 + y) * W + x0 + x] = map[comp[(gsize) y * w + x]];
  }
  if (s->n_regions == 0)
    {
      crease_suggestion_free (s);
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_REGIONS,
                   _("No change at wrinkle scale between the source photos large enough for "
                   "a region: are they the same expression?"));
      return NULL;
    }
  return s;
}
