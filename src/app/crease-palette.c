/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Colours of regions and parts, region overlays and heat maps as textures. */
#include "config.h"

#include <math.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "crease-palette.h"
#include "crease-tiles.h"

static guint8 region_rgb[8][3] = {
  { 0xe6, 0x19, 0x4b }, { 0x3c, 0xb4, 0x4b }, { 0x43, 0x63, 0xd8 }, { 0xff, 0xe1, 0x19 },
  { 0xf5, 0x82, 0x31 }, { 0x91, 0x1e, 0xb4 }, { 0x42, 0xd4, 0xf4 }, { 0xf0, 0x32, 0xe6 },
};

static const guint8 part_rgb[CREASE_N_PARTS][3] = {
  { 0xff, 0xff, 0xff }, { 0xff, 0xa5, 0x00 }, { 0xff, 0xa5, 0x00 }, { 0x00, 0xe0, 0xff },
  { 0x40, 0xff, 0x40 }, { 0x40, 0xff, 0x40 }, { 0xff, 0x50, 0xa0 }, { 0xff, 0xe0, 0x40 },
};

void
crease_region_color (int r, GdkRGBA *color)
{
  const guint8 *c = region_rgb[((r > 0 ? r : 1) - 1) % 8];

  *color = (GdkRGBA) { c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f };
}

void
crease_region_color_set (int r, const GdkRGBA *color)
{
  g_return_if_fail (r >= 1 && r <= 8);

  region_rgb[r - 1][0] = (guint8) CLAMP (color->red * 255 + 0.5, 0, 255);
  region_rgb[r - 1][1] = (guint8) CLAMP (color->green * 255 + 0.5, 0, 255);
  region_rgb[r - 1][2] = (guint8) CLAMP (color->blue * 255 + 0.5, 0, 255);
}

void
crease_mouth_color (GdkRGBA *color)
{
  *color = (GdkRGBA) { 0.f, 1.f, 0xa0 / 255.f, 1.f };
}

void
crease_part_color (CreasePart part, GdkRGBA *color)
{
  const guint8 *c = part_rgb[part < CREASE_N_PARTS ? part : 0];

  *color = (GdkRGBA) { c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f };
}

#define MAX_LEVELS CREASE_PYRAMID_MAX_LEVELS

/* Parts of a photo's level 0 kept, one per view that shows it zoomed in (the target's
 * and the result's), and their edges in steps of PART_STEP, so that a pan seldom makes
 * one again. */
#define N_PARTS 2
#define PART_STEP 128

/* The surfaces of one texture: level k is 2^k times smaller. A compact photo's level 0
 * is no surface: the texture is the photo's own 8-bit pixels, made ARGB only in parts
 * that a view shows (at 12 MP a whole level 0 was 48 MB a photo); its other levels are
 * made when first shown. */
typedef struct {
  int n_levels;
  int base;                 /* image pixels per level-0 pixel: 1, or a preview's factor */
  cairo_surface_t *level[MAX_LEVELS];
  GdkTexture *texture[MAX_LEVELS];   /* made on demand for GPU renderers; [0] unused */
  CreaseImage *photo;                /* level[0] made from it in parts; main thread */
  cairo_surface_t *part[N_PARTS];    /* the newest first */
  CreaseRect part_box[N_PARTS];
} Pyramid;

static void
pyramid_free (gpointer data)
{
  Pyramid *p = data;

  for (int k = 0; k < p->n_levels; k++)
    {
      cairo_surface_destroy (p->level[k]);
      g_clear_object (&p->texture[k]);
    }
  for (int i = 0; i < N_PARTS; i++)
    cairo_surface_destroy (p->part[i]);
  g_clear_pointer (&p->photo, crease_image_unref);
  g_free (p);
}

#ifdef __SSE2__
/* Output pixels [@x, @x1) of a row, two at a time, from source pixels 2x and 2x + 1 of
 * rows @r0 and @r1 (both inside the source): the same integer sums and rounding as
 * half_pixel(). Returns where it stopped. */
static int
half_pairs (const guint8 *r0, const guint8 *r1, guint8 *out, int x, int x1, int sx)
{
  __m128i zero = _mm_setzero_si128 (), two = _mm_set1_epi16 (2);

  for (; x + 2 <= x1; x += 2, out += 8)
    {
      __m128i a = _mm_loadu_si128 ((const __m128i *) (const void *) (r0 + 4 * (2 * x - sx)));
      __m128i b = _mm_loadu_si128 ((const __m128i *) (const void *) (r1 + 4 * (2 * x - sx)));
      __m128i lo = _mm_add_epi16 (_mm_unpacklo_epi8 (a, zero), _mm_unpacklo_epi8 (b, zero));
      __m128i hi = _mm_add_epi16 (_mm_unpackhi_epi8 (a, zero), _mm_unpackhi_epi8 (b, zero));
      __m128i sum;

      lo = _mm_add_epi16 (lo, _mm_srli_si128 (lo, 8));
      hi = _mm_add_epi16 (hi, _mm_srli_si128 (hi, 8));
      sum = _mm_srli_epi16 (_mm_add_epi16 (_mm_unpacklo_epi64 (lo, hi), two), 2);
      _mm_storel_epi64 ((__m128i *) (void *) out, _mm_packus_epi16 (sum, sum));
    }
  return x;
}
#endif

static inline void
half_pixel (const guint8 *r0, const guint8 *r1, guint8 *out, int a, int b)
{
  for (int c = 0; c < 4; c++)
    out[c] = (r0[a + c] + r0[b + c] + r1[a + c] + r1[b + c] + 2) / 4;
}

void
crease_surface_half_region (cairo_surface_t *src, int sx, int sy, int width, int height,
                            cairo_surface_t *dst, int dx, int dy, int x0, int y0, int x1, int y1)
{
  int ss = cairo_image_surface_get_stride (src), ds = cairo_image_surface_get_stride (dst);
  const guint8 *sd = cairo_image_surface_get_data (src);
  guint8 *dd = cairo_image_surface_get_data (dst);
  /* the output pixels whose two source pixels are both inside the width */
  int inner = MIN (x1, width / 2);

  cairo_surface_flush (dst);
  for (int y = y0; y < y1; y++)
    {
      const guint8 *r0 = sd + (gsize) (MIN (2 * y, height - 1) - sy) * ss;
      const guint8 *r1 = sd + (gsize) (MIN (2 * y + 1, height - 1) - sy) * ss;
      guint8 *out = dd + (gsize) (y - dy) * ds + 4 * (gsize) (x0 - dx);
      int x = x0;

#ifdef __SSE2__
      x = half_pairs (r0, r1, out, x0, inner, sx);
      out += 4 * (gsize) (x - x0);
#endif
      for (; x < x1; x++, out += 4)
        half_pixel (r0, r1, out, 4 * (MIN (2 * x, width - 1) - sx),
                    4 * (MIN (2 * x + 1, width - 1) - sx));
    }
  cairo_surface_mark_dirty (dst);
}

static cairo_surface_t *
half_size (cairo_surface_t *src)
{
  int hw = (cairo_image_surface_get_width (src) + 1) / 2;
  int hh = (cairo_image_surface_get_height (src) + 1) / 2;
  cairo_surface_t *dst = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, hw, hh);

  crease_surface_half_region (src, 0, 0, cairo_image_surface_get_width (src),
                              cairo_image_surface_get_height (src), dst, 0, 0, 0, 0, hw, hh);
  return dst;
}

int
crease_pyramid_levels (int width, int height)
{
  int n = 1;

  while (n < CREASE_PYRAMID_MAX_LEVELS && width > 128 && height > 128)
    {
      width = (width + 1) / 2;
      height = (height + 1) / 2;
      n++;
    }
  return n;
}

static Pyramid *
pyramid_new (cairo_surface_t *base)
{
  Pyramid *p = g_new0 (Pyramid, 1);
  int n = crease_pyramid_levels (cairo_image_surface_get_width (base),
                                 cairo_image_surface_get_height (base));

  p->level[0] = cairo_surface_reference (base);
  p->base = 1;
  for (p->n_levels = 1; p->n_levels < n; p->n_levels++)
    p->level[p->n_levels] = half_size (p->level[p->n_levels - 1]);
  return p;
}

static void
release_surface (gpointer data)
{
  cairo_surface_destroy (data);
}

GdkTexture *
crease_texture_wrap_surface (cairo_surface_t *surface)
{
  int h = cairo_image_surface_get_height (surface);
  int stride = cairo_image_surface_get_stride (surface);
  g_autoptr (GBytes) bytes = NULL;

  cairo_surface_flush (surface);
  bytes = g_bytes_new_with_free_func (cairo_image_surface_get_data (surface), (gsize) stride * h,
                                      release_surface, cairo_surface_reference (surface));
  return gdk_memory_texture_new (cairo_image_surface_get_width (surface), h, GDK_MEMORY_DEFAULT,
                                 bytes, stride);
}

/* Takes @surface; returns (transfer full) its texture carrying the pyramid. */
static GdkTexture *
texture_for_surface (cairo_surface_t *surface)
{
  GdkTexture *texture = crease_texture_wrap_surface (surface);

  g_object_set_data_full (G_OBJECT (texture), "crease-pyramid", pyramid_new (surface), pyramid_free);
  cairo_surface_destroy (surface);
  return texture;
}

static inline guint8
to_byte (float v)
{
  return v <= 0 ? 0 : v >= 255 ? 255 : (guint8) (v + 0.5f);
}

#ifdef __SSE2__
static inline __m128i
to_bytes4 (__m128 v)
{
  /* max first: a NaN lane gives 0, as the scalar conversion does on x86 */
  v = _mm_min_ps (_mm_max_ps (v, _mm_setzero_ps ()), _mm_set1_ps (255.0f));
  return _mm_cvttps_epi32 (_mm_add_ps (v, _mm_set1_ps (0.5f)));
}
#endif

/* to_byte() of @n pixels of the planes, four at a time: clamped, then the same float sum
 * and truncation. Returns where it stopped. */
static int
argb_quads (const float *r, const float *g, const float *b, int n, guint32 *out)
{
  int i = 0;

#ifdef __SSE2__
  __m128i alpha = _mm_set1_epi32 ((int) 0xff000000u);

  for (; i + 4 <= n; i += 4)
    {
      __m128i pr = _mm_slli_epi32 (to_bytes4 (_mm_loadu_ps (r + i)), 16);
      __m128i pg = _mm_slli_epi32 (to_bytes4 (_mm_loadu_ps (g + i)), 8);
      __m128i pb = to_bytes4 (_mm_loadu_ps (b + i));

      _mm_storeu_si128 ((__m128i *) (void *) (out + i),
                        _mm_or_si128 (_mm_or_si128 (alpha, pr), _mm_or_si128 (pg, pb)));
    }
#else
  (void) r;
  (void) g;
  (void) b;
  (void) out;
#endif
  return i;
}

void
crease_image_row_argb (const CreaseImage *image, int x, int y, int n, guint32 *out)
{
  gsize plane = (gsize) image->width * image->height;
  const float *r, *g, *b;

  if (crease_image_is_compact (image))
    {
      const guint8 *p = crease_image_compact_row (image, y) + 3 * (gsize) x;

      for (int i = 0; i < n; i++, p += 3)
        out[i] = 0xff000000u | (guint32) p[0] << 16 | (guint32) p[1] << 8 | p[2];
      return;
    }
  r = image->data + (gsize) y * image->width + x;
  g = image->channels == 3 ? r + plane : r;
  b = image->channels == 3 ? r + 2 * plane : r;

  for (int i = argb_quads (r, g, b, n, out); i < n; i++)
    out[i] = 0xff000000u | (guint32) to_byte (r[i]) << 16 | (guint32) to_byte (g[i]) << 8
             | to_byte (b[i]);
}

static cairo_surface_t *
surface_from_image (const CreaseImage *image)
{
  cairo_surface_t *surface;
  int stride;
  guint8 *data;

  surface = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, image->width, image->height);
  stride = cairo_image_surface_get_stride (surface);
  data = cairo_image_surface_get_data (surface);
  for (int y = 0; y < image->height; y++)
    crease_image_row_argb (image, 0, y, image->width, (guint32 *) (data + (gsize) y * stride));
  cairo_surface_mark_dirty (surface);
  return surface;
}

GdkTexture *
crease_texture_from_image (const CreaseImage *image)
{
  g_return_val_if_fail (image != NULL, NULL);
  return texture_for_surface (surface_from_image (image));
}

/* Rows [@y0, @y1) of level 1 of a compact photo, as half_size() makes them of the
 * photo's ARGB rows, into @dst whose row 0 is level row @dy. */
static void
half_photo_rows (const CreaseImage *image, cairo_surface_t *dst, int dy, int y0, int y1)
{
  int w = image->width, h = image->height, hw = (w + 1) / 2;
  int ds = cairo_image_surface_get_stride (dst);
  guint8 *dd = cairo_image_surface_get_data (dst);
  g_autofree guint32 *rows = g_new (guint32, 2 * (gsize) w);
  const guint8 *r0 = (const guint8 *) rows, *r1 = (const guint8 *) (rows + w);

  cairo_surface_flush (dst);
  for (int y = y0; y < y1; y++)
    {
      guint8 *out = dd + (gsize) (y - dy) * ds;

      crease_image_row_argb (image, 0, MIN (2 * y, h - 1), w, rows);
      crease_image_row_argb (image, 0, MIN (2 * y + 1, h - 1), w, rows + w);
      for (int x = 0; x < hw; x++, out += 4)
        {
          int a = 4 * MIN (2 * x, w - 1), b = 4 * MIN (2 * x + 1, w - 1);

          for (int c = 0; c < 4; c++)
            out[c] = (r0[a + c] + r0[b + c] + r1[a + c] + r1[b + c] + 2) / 4;
        }
    }
  cairo_surface_mark_dirty (dst);
}

static int
level_size (int size, int k)
{
  for (; k > 0; k--)
    size = (size + 1) / 2;
  return size;
}

/* Rows [@y0, @y1) of level @k >= 1 of a compact photo into @dst (row 0 is level row @dy),
 * each level halving the one below as half_size() does, through bands of the levels
 * between: the levels below are never whole. */
static void
photo_level_rows (const CreaseImage *image, int k, cairo_surface_t *dst, int dy, int y0, int y1)
{
  int w = level_size (image->width, k - 1), h = level_size (image->height, k - 1);
  int b0 = 2 * y0, b1 = MIN (2 * y1, h);
  cairo_surface_t *band;

  if (k == 1)
    {
      half_photo_rows (image, dst, dy, y0, y1);
      return;
    }
  band = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, w, b1 - b0);
  photo_level_rows (image, k - 1, band, b0, b0, b1);
  crease_surface_half_region (band, 0, b0, w, h, dst, 0, dy, 0, y0, level_size (w, 1), y1);
  cairo_surface_destroy (band);
}

/* Level @k >= 1 of a compact photo, made when a view first shows it: a fitted view of a
 * 12 MP photo shows level 3 (0.7 MB); levels 1 and 2 whole were 15 MB a photo. */
static cairo_surface_t *
photo_level (const CreaseImage *image, int k)
{
  int h = level_size (image->height, k), band = MAX (32 >> (k - 1), 1);
  cairo_surface_t *dst = cairo_image_surface_create (CAIRO_FORMAT_ARGB32,
                                                     level_size (image->width, k), h);

  for (int y = 0; y < h; y += band)
    photo_level_rows (image, k, dst, 0, y, MIN (y + band, h));
  return dst;
}

static void release_image (gpointer data);

/* A compact photo's texture: its own pixels (no copy); the levels are made as shown. */
static GdkTexture *
texture_of_compact (CreaseImage *image)
{
  int w = image->width, h = image->height;
  g_autoptr (GBytes) bytes = g_bytes_new_with_free_func (image->bytes,
                                                         image->stride * (h - 1) + 3 * (gsize) w,
                                                         release_image, crease_image_ref (image));
  GdkTexture *texture = gdk_memory_texture_new (w, h, GDK_MEMORY_R8G8B8, bytes, image->stride);
  Pyramid *p = g_new0 (Pyramid, 1);

  p->base = 1;
  p->photo = crease_image_ref (image);
  p->n_levels = crease_pyramid_levels (w, h);
  g_object_set_data_full (G_OBJECT (texture), "crease-pyramid", p, pyramid_free);
  return texture;
}

static cairo_surface_t *
surface_of_part (const CreaseImage *image, const CreaseRect *box)
{
  cairo_surface_t *surface = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, box->width,
                                                         box->height);
  int stride = cairo_image_surface_get_stride (surface);
  guint8 *data = cairo_image_surface_get_data (surface);

  for (int y = 0; y < box->height; y++)
    crease_image_row_argb (image, box->x, box->y + y, box->width,
                           (guint32 *) (data + (gsize) y * stride));
  cairo_surface_mark_dirty (surface);
  return surface;
}

/* The photos' textures, one per photo whoever asks (its view, the worker's result base):
 * a photo's pixels are the same for all, and at 12 MP each copy is 64 MB with its
 * pyramid. Weak: a texture lives as long as someone shows it. */
static GMutex photo_lock;
static GHashTable *photo_textures;  /* CreaseImage * -> GWeakRef * */

static void
weak_free (gpointer data)
{
  g_weak_ref_clear (data);
  g_free (data);
}

static gboolean
weak_dead (gpointer key, gpointer value, gpointer data)
{
  GObject *object = g_weak_ref_get (value);

  g_clear_object (&object);
  return object == NULL;
}

static void
release_image (gpointer data)
{
  crease_image_unref (data);
}

GdkTexture *
crease_texture_from_photo (CreaseImage *image)
{
  GWeakRef *ref;
  GdkTexture *texture;

  g_return_val_if_fail (image != NULL, NULL);

  g_mutex_lock (&photo_lock);
  if (photo_textures == NULL)
    photo_textures = g_hash_table_new_full (NULL, NULL, NULL, weak_free);
  ref = g_hash_table_lookup (photo_textures, image);
  texture = ref ? g_weak_ref_get (ref) : NULL;
  if (texture == NULL)
    {
      g_hash_table_foreach_remove (photo_textures, weak_dead, NULL);
      texture = crease_image_is_compact (image) ? texture_of_compact (image)
                                                : crease_texture_from_image (image);
      /* Held so that no other image takes its address while the entry stands. */
      g_object_set_data_full (G_OBJECT (texture), "crease-photo", crease_image_ref (image),
                              release_image);
      ref = g_new (GWeakRef, 1);
      g_weak_ref_init (ref, texture);
      g_hash_table_replace (photo_textures, image, ref);
    }
  g_mutex_unlock (&photo_lock);
  return texture;
}

/* A texture of the te grid only, drawn over @base (a whole frame, made once) at (@x, @y):
 * no frame-sized work per result. */
static GdkTexture *
texture_layered (GdkTexture *base, cairo_surface_t *patch, int x, int y)
{
  GdkTexture *texture = texture_for_surface (patch);

  g_object_set_data_full (G_OBJECT (texture), "crease-base", g_object_ref (base), g_object_unref);
  g_object_set_data (G_OBJECT (texture), "crease-x", GINT_TO_POINTER (x));
  g_object_set_data (G_OBJECT (texture), "crease-y", GINT_TO_POINTER (y));
  return texture;
}

GdkTexture *
crease_texture_from_image_at (GdkTexture *base, const CreaseImage *image, int x, int y)
{
  g_return_val_if_fail (base != NULL && image != NULL, NULL);
  g_return_val_if_fail (x >= 0 && y >= 0 && x + image->width <= gdk_texture_get_width (base)
                        && y + image->height <= gdk_texture_get_height (base), NULL);
  return texture_layered (base, surface_from_image (image), x, y);
}

GdkTexture *
crease_texture_heat_at (GdkTexture *base, const CreaseImage *plane, double scale, int x, int y)
{
  g_return_val_if_fail (base != NULL && plane != NULL, NULL);
  g_return_val_if_fail (x >= 0 && y >= 0 && x + plane->width <= gdk_texture_get_width (base)
                        && y + plane->height <= gdk_texture_get_height (base), NULL);
  return texture_layered (base, crease_surface_heat (plane, scale), x, y);
}

GdkTexture *
crease_texture_get_base (GdkTexture *texture, int *x, int *y)
{
  GdkTexture *base = g_object_get_data (G_OBJECT (texture), "crease-base");

  *x = base ? GPOINTER_TO_INT (g_object_get_data (G_OBJECT (texture), "crease-x")) : 0;
  *y = base ? GPOINTER_TO_INT (g_object_get_data (G_OBJECT (texture), "crease-y")) : 0;
  return base;
}

int
crease_texture_get_frame_width (GdkTexture *texture)
{
  GdkTexture *base = g_object_get_data (G_OBJECT (texture), "crease-base");
  int w, h;

  if (crease_texture_is_tiled (texture))
    {
      crease_tiles_get_frame (texture, &w, &h);
      return w;
    }

  return gdk_texture_get_width (base ? base : texture);
}

int
crease_texture_get_frame_height (GdkTexture *texture)
{
  GdkTexture *base = g_object_get_data (G_OBJECT (texture), "crease-base");
  int w, h;

  if (crease_texture_is_tiled (texture))
    {
      crease_tiles_get_frame (texture, &w, &h);
      return h;
    }

  return gdk_texture_get_height (base ? base : texture);
}

void
crease_labels_row_argb (const CreaseLabels *labels, int x, int y, int n, guint32 *out)
{
  const guint8 *in = labels->data + (gsize) y * labels->width + x;

  for (int i = 0; i < n; i++)
    {
      const guint8 *c = region_rgb[(in[i] + 7) % 8];

      out[i] = in[i] == 0 ? 0 : 0xff000000u | (guint32) c[0] << 16 | (guint32) c[1] << 8 | c[2];
    }
}

void
crease_labels_paint_surface (const CreaseLabels *labels, cairo_surface_t *surface, int x, int y,
                             int width, int height)
{
  int stride = cairo_image_surface_get_stride (surface);
  double dx, dy;
  guint8 *data;

  /* A surface over part of the map (the brush's) is placed by its device offset. */
  cairo_surface_get_device_offset (surface, &dx, &dy);
  cairo_surface_flush (surface);
  data = cairo_image_surface_get_data (surface);
  for (int j = y; j < y + height; j++)
    crease_labels_row_argb (labels, x, j, width,
                            (guint32 *) (data + (gsize) (j + (int) dy) * stride) + x + (int) dx);
  cairo_surface_mark_dirty_rectangle (surface, x, y, width, height);
}

GdkTexture *
crease_texture_from_labels (const CreaseLabels *labels)
{
  cairo_surface_t *surface;

  g_return_val_if_fail (labels != NULL, NULL);

  surface = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, labels->width, labels->height);
  crease_labels_paint_surface (labels, surface, 0, 0, labels->width, labels->height);
  return texture_for_surface (surface);
}

void
crease_heat_row_argb (const CreaseImage *plane, double scale, int x, int y, int n, guint32 *out)
{
  const float *in = plane->data + (gsize) y * plane->width + x;

  for (int i = 0; i < n; i++)
    {
      double t = CLAMP (in[i] / scale, -1.0, 1.0);
      guint32 fade = (guint32) lround (255 * (1 - fabs (t)));
      guint32 r = t > 0 ? 255 : fade, b = t < 0 ? 255 : fade;

      out[i] = 0xff000000u | r << 16 | fade << 8 | b;
    }
}

cairo_surface_t *
crease_surface_heat (const CreaseImage *plane, double scale)
{
  cairo_surface_t *surface = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, plane->width,
                                                         plane->height);
  int stride = cairo_image_surface_get_stride (surface);
  guint8 *data = cairo_image_surface_get_data (surface);

  cairo_surface_flush (surface);
  for (int y = 0; y < plane->height; y++)
    crease_heat_row_argb (plane, scale, 0, y, plane->width, (guint32 *) (data + (gsize) y * stride));
  cairo_surface_mark_dirty (surface);
  return surface;
}

GdkTexture *
crease_texture_heat (const CreaseImage *plane, double scale)
{
  return texture_for_surface (crease_surface_heat (plane, scale));
}

GdkTexture *
crease_texture_white (int width, int height)
{
  static const guint8 white[3] = { 255, 255, 255 };
  g_autoptr (CreaseImage) image = crease_image_new_compact (width, height, white);

  return texture_of_compact (image);
}

static Pyramid *
get_pyramid (GdkTexture *texture)
{
  Pyramid *p = g_object_get_data (G_OBJECT (texture), "crease-pyramid");

  if (p == NULL)
    {
      cairo_surface_t *base = cairo_image_surface_create (CAIRO_FORMAT_ARGB32,
                                                          gdk_texture_get_width (texture),
                                                          gdk_texture_get_height (texture));

      gdk_texture_download (texture, cairo_image_surface_get_data (base),
                            cairo_image_surface_get_stride (base));
      cairo_surface_mark_dirty (base);
      p = pyramid_new (base);
      cairo_surface_destroy (base);
      g_object_set_data_full (G_OBJECT (texture), "crease-pyramid", p, pyramid_free);
    }
  return p;
}

void
crease_texture_set_reduction (GdkTexture *texture, int factor)
{
  get_pyramid (texture)->base = MAX (factor, 1);
}

int
crease_texture_get_reduction (GdkTexture *texture)
{
  return get_pyramid (texture)->base;
}

/* The finest level no larger than twice the view: bilinear from there aliases little. */
static int
pick_level (Pyramid *p, double scale)
{
  int k = 0;

  scale *= p->base;
  while (k + 1 < p->n_levels && scale * (1 << (k + 1)) <= 1.0)
    k++;
  return k;
}

/* Level @k, made now if it is a compact photo's not shown before (but its level 0
 * whole: NULL). Main thread. */
static cairo_surface_t *
level_of (Pyramid *p, int k)
{
  if (p->level[k] == NULL && k > 0)
    p->level[k] = photo_level (p->photo, k);
  return p->level[k];
}

cairo_surface_t *
crease_texture_get_surface (GdkTexture *texture, double scale, int *level_scale)
{
  Pyramid *p = get_pyramid (texture);
  int k = pick_level (p, scale);

  *level_scale = p->base << k;
  if (level_of (p, k) == NULL)
    p->level[k] = surface_from_image (p->photo);
  return p->level[k];
}

int
crease_texture_get_level_scale (GdkTexture *texture, double scale)
{
  Pyramid *p = get_pyramid (texture);

  return p->base << pick_level (p, scale);
}

static int
step_down (double v, int size)
{
  return CLAMP ((int) floor (v) / PART_STEP * PART_STEP, 0, size - 1);
}

static int
step_up (double v, int from, int size)
{
  return CLAMP (((int) ceil (v) + PART_STEP - 1) / PART_STEP * PART_STEP, from + 1, size);
}

static gboolean
box_covers (const CreaseRect *a, const CreaseRect *b)
{
  return b->x >= a->x && b->y >= a->y && b->x + b->width <= a->x + a->width
         && b->y + b->height <= a->y + a->height;
}

/* A part of the photo's level 0 covering [@x0, @x1) × [@y0, @y1) (with a margin for the
 * filter's neighbours), kept or made. */
static cairo_surface_t *
photo_part (Pyramid *p, double x0, double y0, double x1, double y1, int *x, int *y)
{
  int w = p->photo->width, h = p->photo->height, i;
  CreaseRect want;
  cairo_surface_t *surface;

  want.x = step_down (MAX (x0 - 2, 0), w);
  want.y = step_down (MAX (y0 - 2, 0), h);
  want.width = step_up (MIN (x1 + 2, w), want.x, w) - want.x;
  want.height = step_up (MIN (y1 + 2, h), want.y, h) - want.y;
  for (i = 0; i < N_PARTS && !(p->part[i] && box_covers (&p->part_box[i], &want)); i++)
    ;
  if (i == N_PARTS)
    {
      i = N_PARTS - 1;
      cairo_surface_destroy (p->part[i]);
      p->part[i] = surface_of_part (p->photo, &want);
      p->part_box[i] = want;
    }
  surface = p->part[i];
  want = p->part_box[i];
  memmove (p->part + 1, p->part, i * sizeof p->part[0]);
  memmove (p->part_box + 1, p->part_box, i * sizeof p->part_box[0]);
  p->part[0] = surface;
  p->part_box[0] = want;
  *x = want.x;
  *y = want.y;
  return surface;
}

cairo_surface_t *
crease_texture_get_part (GdkTexture *texture, double scale, double x0, double y0, double x1,
                         double y1, int *x, int *y)
{
  Pyramid *p = get_pyramid (texture);
  int k = pick_level (p, scale);

  if (level_of (p, k) == NULL)
    return photo_part (p, x0, y0, x1, y1, x, y);
  *x = *y = 0;
  return p->level[k];
}

GdkTexture *
crease_texture_get_level (GdkTexture *texture, double scale, int *level_scale)
{
  Pyramid *p = get_pyramid (texture);
  int k = pick_level (p, scale);

  *level_scale = p->base << k;
  if (k == 0)
    return texture;
  if (p->texture[k] == NULL)
    p->texture[k] = crease_texture_wrap_surface (level_of (p, k));
  return p->texture[k];
}
