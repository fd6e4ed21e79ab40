/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Figures of result quality beyond CorD: skin detail, colour and the mouth. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-facebox.h"
#include "crease-eri.h"
#include "crease-quality.h"

#define MARGIN 32   /* > 4 σ of the coarse blur, so the crop's border does not reach BM */

static void
luma_crop (const CreaseImage *rgb, int x0, int y0, int w, int h, float *out)
{
  const float *r = crease_image_plane (rgb, 0), *g = crease_image_plane (rgb, 1);
  const float *b = crease_image_plane (rgb, 2);

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gsize i = (gsize) (y0 + y) * rgb->width + x0 + x;
        out[(gsize) y * w + x] = 0.299f * r[i] + 0.587f * g[i] + 0.114f * b[i];
      }
}

/* Fine (Y - G1.5 Y) and band (G1.5 Y - G6 Y) parts of a crop, into @fine and @band. */
static void
split_scales (const float *y, int w, int h, float *fine, float *band)
{
  gsize n = (gsize) w * h;
  g_autofree float *g15 = g_new (float, n), *g6 = g_new (float, n);

  crease_gaussian_blur (y, g15, w, h, 1.5);
  crease_gaussian_blur (y, g6, w, h, 6.0);
  for (gsize i = 0; i < n; i++)
    {
      fine[i] = y[i] - g15[i];
      band[i] = g15[i] - g6[i];
    }
}

static void
chromaticity (const CreaseImage *rgb, gsize i, double *cr, double *cg)
{
  double r = crease_image_plane (rgb, 0)[i], g = crease_image_plane (rgb, 1)[i];
  double b = crease_image_plane (rgb, 2)[i], s = r + g + b;

  *cr = s > 0 ? r / s : 1.0 / 3;
  *cg = s > 0 ? g / s : 1.0 / 3;
}

void
crease_quality_skin (const CreaseImage *result, const CreaseImage *warp,
                     const CreaseLabels *labels, CreaseSkinFigures *f)
{
  int W = labels->width, x0, y0, w, h;
  CreaseRect box;
  g_autofree float *yr = NULL, *yw = NULL, *fr = NULL, *br = NULL, *fw = NULL, *bw = NULL;

  memset (f, 0, sizeof *f);
  if (!crease_labels_bounds_grown (labels, MARGIN, &box))
    return;
  x0 = box.x;
  y0 = box.y;
  w = box.width;
  h = box.height;
  yr = g_new (float, (gsize) w * h);
  yw = g_new (float, (gsize) w * h);
  fr = g_new (float, (gsize) w * h);
  br = g_new (float, (gsize) w * h);
  fw = g_new (float, (gsize) w * h);
  bw = g_new (float, (gsize) w * h);
  luma_crop (result, x0, y0, w, h, yr);
  luma_crop (warp, x0, y0, w, h, yw);
  split_scales (yr, w, h, fr, br);
  split_scales (yw, w, h, fw, bw);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gsize i = (gsize) (y0 + y) * W + x0 + x, j = (gsize) y * w + x;
        double cr, cg, wr, wg;

        if (!labels->data[i])
          continue;
        f->fine += (double) (fr[j] - fw[j]) * (fr[j] - fw[j]);
        f->band += (double) (br[j] - bw[j]) * (br[j] - bw[j]);
        chromaticity (result, i, &cr, &cg);
        chromaticity (warp, i, &wr, &wg);
        f->chroma += hypot (cr - wr, cg - wg);
        f->n++;
      }
  f->chroma /= MAX (f->n, 1);
}

static double
dist (const CreaseLandmarks *l, int a, int b)
{
  return hypot (l->points[a].x - l->points[b].x, l->points[a].y - l->points[b].y);
}

static double
gap_ratio (const CreaseLandmarks *l)
{
  return (dist (l, 61, 67) + dist (l, 62, 66) + dist (l, 63, 65)) / 3 / dist (l, 48, 54);
}

static double
luma_at (const CreaseImage *rgb, int x, int y)
{
  gsize i;

  x = CLAMP (x, 0, rgb->width - 1);
  y = CLAMP (y, 0, rgb->height - 1);
  i = (gsize) y * rgb->width + x;
  return 0.299 * crease_image_plane (rgb, 0)[i] + 0.587 * crease_image_plane (rgb, 1)[i]
         + 0.114 * crease_image_plane (rgb, 2)[i];
}

/* Sums over a polygon's pixels of one image: of Y and Y² (inner_std), or of R, G, B. */
typedef struct {
  const CreaseImage *rgb;
  double sum[3];
  gsize n;
} PixelSums;

static void
luma_pixel (int x, int y, gpointer data)
{
  PixelSums *s = data;
  double v = luma_at (s->rgb, x, y);

  s->sum[0] += v;
  s->sum[1] += v * v;
  s->n++;
}

static void
colour_pixel (int x, int y, gpointer data)
{
  PixelSums *s = data;

  for (int c = 0; c < 3; c++)
    s->sum[c] += crease_image_plane (s->rgb, c)[(gsize) y * s->rgb->width + x];
}

/* Standard deviation of Y over the pixels inside the inner-lip polygon of @l. */
static double
inner_std (const CreaseImage *rgb, const CreaseLandmarks *l, gsize *count)
{
  PixelSums p = { rgb, { 0, 0, 0 }, 0 };
  double s, s2;
  gsize n;

  crease_polygon_foreach (&l->points[60], 8, NULL, 0, 0, 0, rgb->width, rgb->height,
                          luma_pixel, &p);
  s = p.sum[0];
  s2 = p.sum[1];
  n = p.n;
  if (count)
    *count = n;
  return n > 1 ? sqrt (MAX (0.0, s2 / n - (s / n) * (s / n))) : 0.0;
}

/* The chromaticity of the summed colour of the pixels inside polygon @in (@n_in points)
 * and, when @out is not NULL, outside polygon @out (@n_out points). */
static void
polygon_chroma (const CreaseImage *rgb, const CreasePoint *in, int n_in, const CreasePoint *out,
                int n_out, double chroma[2])
{
  PixelSums p = { rgb, { 0, 0, 0 }, 0 };
  const double *sum = p.sum;
  double s;

  crease_polygon_foreach (in, n_in, out, n_out, 0, 0, rgb->width, rgb->height, colour_pixel, &p);
  s = sum[0] + sum[1] + sum[2];
  chroma[0] = s > 0 ? sum[0] / s : 1.0 / 3;
  chroma[1] = s > 0 ? sum[1] / s : 1.0 / 3;
}

/* Mean |∇Y| (central differences) at the pixels under the edges of a closed polygon. */
static double
contour_gradient (const CreaseImage *rgb, const CreasePoint *poly, int n)
{
  double sum = 0;
  gsize count = 0;

  for (int i = 0; i < n; i++)
    {
      const CreasePoint *a = &poly[i], *b = &poly[(i + 1) % n];
      int steps = MAX (1, (int) ceil (hypot (b->x - a->x, b->y - a->y)));

      for (int k = 0; k < steps; k++)
        {
          double t = (double) k / steps;
          int x = (int) lround (a->x + t * (b->x - a->x)), y = (int) lround (a->y + t * (b->y - a->y));
          double gx = (luma_at (rgb, x + 1, y) - luma_at (rgb, x - 1, y)) / 2;
          double gy = (luma_at (rgb, x, y + 1) - luma_at (rgb, x, y - 1)) / 2;
          sum += hypot (gx, gy);
          count++;
        }
    }
  return count ? sum / count : 0.0;
}

void
crease_quality_mouth (const CreaseImage *result, const CreaseLandmarks *te,
                      const CreaseImage *se_rgb, const CreaseLandmarks *se,
                      CreaseMouthFigures *f)
{
  memset (f, 0, sizeof *f);
  f->gap = gap_ratio (te);
  f->gap_source = gap_ratio (se);
  f->std_inside = inner_std (result, te, &f->inside);
  f->std_source = inner_std (se_rgb, se, NULL);
  f->grad_inner = contour_gradient (result, &te->points[60], 8);
  f->grad_outer = contour_gradient (result, &te->points[48], 12);
  f->grad_inner_source = contour_gradient (se_rgb, &se->points[60], 8);
  f->grad_outer_source = contour_gradient (se_rgb, &se->points[48], 12);
  polygon_chroma (result, &te->points[60], 8, NULL, 0, f->chroma_inside);
  polygon_chroma (se_rgb, &se->points[60], 8, NULL, 0, f->chroma_source);
  polygon_chroma (result, &te->points[48], 12, &te->points[60], 8, f->chroma_lips);
  {
    double lx = f->chroma_lips[0] - f->chroma_source[0], ly = f->chroma_lips[1] - f->chroma_source[1];
    double ix = f->chroma_inside[0] - f->chroma_source[0];
    double iy = f->chroma_inside[1] - f->chroma_source[1];
    double d2 = lx * lx + ly * ly;

    f->tint = d2 > 0 ? (ix * lx + iy * ly) / d2 : 0.0;
  }
}
