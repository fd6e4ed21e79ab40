/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the result views' tile grids: only the tiles whose pixels changed are made
 * again, every level shows the picture's own pyramid, and drawn at any zoom the grid is
 * the picture drawn whole. No display needed. */
#include "config.h"

#include <math.h>

#include "crease-palette.h"
#include "crease-tiles.h"

#define W 1100
#define H 600
#define FRAME_W 1300
#define FRAME_H 800
#define AT_X 131
#define AT_Y 77

static CreaseImage *
random_image (GRand *rand, int channels)
{
  CreaseImage *image = crease_image_new (W, H, channels);

  for (gsize i = 0; i < crease_image_n_pixels (image) * channels; i++)
    image->data[i] = (float) g_rand_double_range (rand, -10, 265);
  return image;
}

static CreaseImage *
image_copy (const CreaseImage *image)
{
  CreaseImage *copy = crease_image_new (image->width, image->height, image->channels);

  memcpy (copy->data, image->data, crease_image_n_pixels (image) * image->channels * sizeof (float));
  return copy;
}

static void
assert_surfaces_equal (cairo_surface_t *a, cairo_surface_t *b)
{
  int w = cairo_image_surface_get_width (a), h = cairo_image_surface_get_height (a);

  g_assert_cmpint (w, ==, cairo_image_surface_get_width (b));
  g_assert_cmpint (h, ==, cairo_image_surface_get_height (b));
  cairo_surface_flush (a);
  cairo_surface_flush (b);
  for (int y = 0; y < h; y++)
    g_assert_cmpmem (cairo_image_surface_get_data (a) + (gsize) y * cairo_image_surface_get_stride (a),
                     w * 4,
                     cairo_image_surface_get_data (b) + (gsize) y * cairo_image_surface_get_stride (b),
                     w * 4);
}

/* A compact photo's texture is its own pixels: every level above 0 is the one a texture
 * made afresh of it has (made when first asked, the coarsest first: none below it was
 * made whole), and a part of level 0 that the view shows is its pixels there. */
static void
test_photo_levels (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (11);
  g_autoptr (CreaseImage) whole = crease_image_new (517, 389, 3);
  g_autoptr (CreaseImage) photo = NULL;
  g_autoptr (GdkTexture) texture = NULL, fresh = NULL;
  cairo_surface_t *part, *flat;
  int level, x, y;

  for (gsize i = 0; i < crease_image_n_pixels (whole) * 3; i++)
    whole->data[i] = (float) g_rand_int_range (rand, 0, 256);
  photo = crease_image_crop_compact (whole, &(CreaseRect) { 0, 0, 517, 389 });
  texture = crease_texture_from_photo (photo);
  fresh = crease_texture_from_image (whole);
  for (int k = crease_pyramid_levels (517, 389) - 1; k >= 1; k--)
    assert_surfaces_equal (crease_texture_get_surface (texture, 1.0 / (1 << k), &level),
                           crease_texture_get_surface (fresh, 1.0 / (1 << k), &level));
  part = crease_texture_get_part (texture, 1.0, 200.5, 131.2, 301.7, 170.0, &x, &y);
  flat = crease_texture_get_surface (fresh, 1.0, &level);
  g_assert_true (x <= 198 && y <= 129);
  g_assert_true (x + cairo_image_surface_get_width (part) >= 304);
  g_assert_true (y + cairo_image_surface_get_height (part) >= 172);
  g_assert_cmpint (cairo_image_surface_get_width (part), <, 517);
  for (int j = 0; j < cairo_image_surface_get_height (part); j++)
    g_assert_cmpmem (cairo_image_surface_get_data (part) + (gsize) j * cairo_image_surface_get_stride (part),
                     4 * cairo_image_surface_get_width (part),
                     cairo_image_surface_get_data (flat) + (gsize) (y + j) * cairo_image_surface_get_stride (flat) + 4 * x,
                     4 * cairo_image_surface_get_width (part));
  /* Asked again inside it: the same part, not made again. */
  g_assert_true (crease_texture_get_part (texture, 1.0, 210, 140, 290, 160, &x, &y) == part);
}

/* Every level of the grid is the pyramid of a texture made afresh of @image. */
static void
assert_grid_shows (GdkTexture *grid, const CreaseImage *image)
{
  g_autoptr (GdkTexture) fresh = crease_texture_from_image (image);
  int level, x, y;

  for (int k = 0; k < 3; k++)
    {
      cairo_surface_t *flat = crease_tiles_flatten (grid, k, &x, &y);

      assert_surfaces_equal (flat, crease_texture_get_surface (fresh, 1.0 / (1 << k), &level));
      g_assert_cmpint (level, ==, 1 << k);
      g_assert_cmpint (x, ==, AT_X);
      g_assert_cmpint (y, ==, AT_Y);
      cairo_surface_destroy (flat);
    }
}

/* The region map of the te grid stands for the pasted frame's: the same pyramid; tiles
 * the map does not reach are transparent and not made. */
static void
test_labels_tiles (void)
{
  g_autoptr (CreaseLabels) te = crease_labels_new (W / 2, H / 3);
  g_autoptr (CreaseLabels) pasted = crease_labels_new (2 * FRAME_W, 2 * FRAME_H);
  g_autoptr (GdkTexture) grid = NULL, fresh = NULL;
  CreaseTiler *tiler = crease_tiler_new ();
  int level, x, y, empty = 0;

  for (int j = 0; j < te->height; j++)
    for (int i = 0; i < te->width; i++)
      te->data[j * te->width + i] = (guint8) ((i / 7 + j / 5) % 4);
  for (int j = 0; j < te->height; j++)
    memcpy (pasted->data + (gsize) (AT_Y + j) * pasted->width + AT_X, te->data + j * te->width,
            te->width);
  grid = crease_tiler_labels (tiler, te, AT_X, AT_Y, pasted->width, pasted->height);
  fresh = crease_texture_from_labels (pasted);
  g_assert_cmpint (crease_texture_get_frame_width (grid), ==, pasted->width);
  g_assert_cmpint (crease_texture_get_frame_height (grid), ==, pasted->height);
  for (int k = 0; k < 4; k++)
    {
      cairo_surface_t *flat = crease_tiles_flatten (grid, k, &x, &y);

      assert_surfaces_equal (flat, crease_texture_get_surface (fresh, 1.0 / (1 << k), &level));
      cairo_surface_destroy (flat);
    }
  for (int i = 0; i < crease_tiles_get_n (grid); i++)
    empty += crease_tiles_get_surface (grid, i, 0) == NULL;
  g_assert_cmpint (empty, >, 0);
  g_assert_cmpuint (crease_tiler_get_made (tiler), ==, crease_tiles_get_n (grid) - empty);
  crease_tiler_free (tiler);
}

/* @grid drawn as the canvas draws it, and the picture drawn whole, differ by at most
 * @most in any channel. */
static void
compare_drawn (GdkTexture *grid, GdkTexture *whole, double scale, double ox, double oy,
               double alpha, int most)
{
  const int vw = 640, vh = 480;
  CreaseViewTransform vt = { .scale = scale, .offset_x = ox, .offset_y = oy };
  cairo_surface_t *s[2];
  int level, worst = 0, off = 0;

  for (int k = 0; k < 2; k++)
    {
      cairo_t *cr;
      cairo_surface_t *src;

      s[k] = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, vw, vh);
      cr = cairo_create (s[k]);
      cairo_set_source_rgb (cr, 0.12, 0.12, 0.13);
      cairo_paint (cr);
      if (k == 0)
        crease_tiles_draw (grid, cr, &vt, alpha);
      else
        {
          /* The canvas's draw_picture of a picture of the te grid at (AT_X, AT_Y). */
          src = crease_texture_get_surface (whole, scale, &level);
          cairo_translate (cr, ox, oy);
          cairo_scale (cr, scale, scale);
          cairo_translate (cr, AT_X - 0.5, AT_Y - 0.5);
          cairo_scale (cr, level, level);
          cairo_set_source_surface (cr, src, 0, 0);
          cairo_pattern_set_filter (cairo_get_source (cr), scale * level >= 4 ? CAIRO_FILTER_NEAREST
                                                                              : CAIRO_FILTER_BILINEAR);
          cairo_paint_with_alpha (cr, alpha);
        }
      cairo_destroy (cr);
      cairo_surface_flush (s[k]);
    }
  for (int y = 0; y < vh; y++)
    for (int x = 0; x < vw * 4; x++)
      {
        int d = abs (cairo_image_surface_get_data (s[0])[y * cairo_image_surface_get_stride (s[0]) + x]
                     - cairo_image_surface_get_data (s[1])[y * cairo_image_surface_get_stride (s[1]) + x]);

        worst = MAX (worst, d);
        off += d > 0;
      }
  g_test_message ("scale %g offset (%g, %g): %d bytes differ, by at most %d", scale, ox, oy, off,
                  worst);
  g_assert_cmpint (worst, <=, most);
  cairo_surface_destroy (s[0]);
  cairo_surface_destroy (s[1]);
}

/* A change of a few pixels makes again their tile, and the neighbours whose borders
 * reach them; a change below a grey level's rounding makes nothing. Drawn, the grid is
 * the new picture, borders included. */
static void
test_changed_tiles (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (7);
  g_autoptr (CreaseImage) frame = crease_image_new (FRAME_W, FRAME_H, 3);
  g_autoptr (CreaseImage) a = random_image (rand, 3);
  g_autoptr (CreaseImage) b = image_copy (a);
  g_autoptr (CreaseImage) c = NULL;
  g_autoptr (GdkTexture) base = crease_texture_from_image (frame);
  g_autoptr (GdkTexture) ta = NULL, tb = NULL, tc = NULL, whole = NULL;
  CreaseTiler *tiler = crease_tiler_new ();
  int n, cols = (W + CREASE_TILE_SIZE - 1) / CREASE_TILE_SIZE;

  ta = crease_tiler_image (tiler, base, a, AT_X, AT_Y);
  n = crease_tiles_get_n (ta);
  g_assert_cmpint (n, ==, cols * ((H + CREASE_TILE_SIZE - 1) / CREASE_TILE_SIZE));
  g_assert_cmpuint (crease_tiler_get_made (tiler), ==, n);
  assert_grid_shows (ta, a);

  /* Inside tile (1, 1), farther from its edges than any neighbour's border reaches. */
  b->data[(gsize) 300 * W + 400] = 10;                                   /* red */
  b->data[2 * crease_image_n_pixels (b) + (gsize) 310 * W + 390] = 250;  /* blue */
  tb = crease_tiler_image (tiler, base, b, AT_X, AT_Y);
  g_assert_true (tb != ta);
  assert_grid_shows (tb, b);
  g_assert_cmpuint (crease_tiler_get_made (tiler), ==, 1);
  for (int i = 0; i < n; i++)
    if (i == cols + 1)
      g_assert_true (crease_tiles_get_surface (tb, i, 0) != crease_tiles_get_surface (ta, i, 0));
    else
      g_assert_true (crease_tiles_get_surface (tb, i, 0) == crease_tiles_get_surface (ta, i, 0));

  /* By the corner of tile (2, 2): the three tiles around the corner hold it in their
   * borders and are made again too. */
  c = image_copy (b);
  c->data[crease_image_n_pixels (c) + (gsize) 514 * W + 513] += 120;     /* green */
  tc = crease_tiler_image (tiler, base, c, AT_X, AT_Y);
  assert_grid_shows (tc, c);
  g_assert_cmpuint (crease_tiler_get_made (tiler), ==, 4);
  for (int i = 0; i < n; i++)
    {
      int dc = i % cols, dr = i / cols;
      gboolean near = (dc == 1 || dc == 2) && (dr == 1 || dr == 2);

      g_assert_true ((crease_tiles_get_surface (tc, i, 0) != crease_tiles_get_surface (tb, i, 0))
                     == near);
    }
  whole = crease_texture_from_image (c);
  for (double s = 0.25; s < 3; s *= 2)
    compare_drawn (tc, whole, s, 320.3 - s * (AT_X + 512 - 0.5), 240.6 - s * (AT_Y + 512 - 0.5),
                   1.0, 0);

  /* Floats that round to the same bytes: the same texture. */
  g_clear_pointer (&b, crease_image_unref);
  b = image_copy (c);
  b->data[(gsize) 20 * W + 20] = roundf (b->data[(gsize) 20 * W + 20]) + 0.25f;
  g_clear_object (&tb);
  tb = crease_tiler_image (tiler, base, b, AT_X, AT_Y);
  g_assert_cmpuint (crease_tiler_get_made (tiler), ==, 0);
  g_assert_true (tb == tc);
  crease_tiler_free (tiler);
}

/* Told where the pixels changed, the tiler makes again only the tiles of that box (and
 * the neighbours its border reaches), looks at no other, and leaves no tile of an older
 * picture: after random changes, each with its box, the grid is the last picture. */
static void
test_changed_box (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (3);
  g_autoptr (CreaseImage) frame = crease_image_new (FRAME_W, FRAME_H, 3);
  g_autoptr (CreaseImage) image = random_image (rand, 3);
  g_autoptr (GdkTexture) base = crease_texture_from_image (frame);
  g_autoptr (GdkTexture) last = NULL;
  CreaseTiler *tiler = crease_tiler_new ();
  CreaseRect none = { 0, 0, 0, 0 };

  last = crease_tiler_image_in (tiler, base, image, AT_X, AT_Y, NULL);
  g_assert_cmpuint (crease_tiler_get_made (tiler), ==, crease_tiles_get_n (last));
  for (int k = 0; k < 12; k++)
    {
      g_autoptr (CreaseImage) next = image_copy (image);
      g_autoptr (GdkTexture) texture = NULL;
      CreaseRect box = { g_rand_int_range (rand, 0, W - 40), g_rand_int_range (rand, 0, H - 40),
                         g_rand_int_range (rand, 1, 40), g_rand_int_range (rand, 1, 40) };

      for (int c = 0; c < 3; c++)
        for (int y = box.y; y < box.y + box.height; y++)
          for (int x = box.x; x < box.x + box.width; x++)
            next->data[(gsize) c * W * H + (gsize) y * W + x] = (float) g_rand_double_range (rand, 0, 255);
      texture = crease_tiler_image_in (tiler, base, next, AT_X, AT_Y, &box);
      g_assert_cmpuint (crease_tiler_get_made (tiler), >=, 1);
      g_assert_cmpuint (crease_tiler_get_made (tiler), <=, 4);
      assert_grid_shows (texture, next);
      g_set_object (&last, texture);
      g_clear_pointer (&image, crease_image_unref);
      image = g_steal_pointer (&next);
    }
  /* Nothing changed: nothing looked at, the same texture. */
  {
    g_autoptr (GdkTexture) same = crease_tiler_image_in (tiler, base, image, AT_X, AT_Y, &none);

    g_assert_cmpuint (crease_tiler_get_made (tiler), ==, 0);
    g_assert_true (same == last);
  }
  crease_tiler_free (tiler);
}

/* No seam at the tiles' edges: at zooms from 3 % to 800 % and fractional offsets, the
 * grid draws what the whole picture draws, to the bit at a power of two. Elsewhere
 * pixman steps its sample position from where each paint starts, in 16.16 fixed point,
 * so a tile's samples and the whole picture's differ by a weight step (1/128) here and
 * there: a level or two at most on this picture's contrast, wherever they fall. A seam
 * (a tile's edge blended with the background, or a neighbour's pixel missing) differs
 * by tens of levels. */
static void
test_no_seams (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (11);
  g_autoptr (CreaseImage) frame = crease_image_new (FRAME_W, FRAME_H, 3);
  g_autoptr (CreaseImage) image = crease_image_new (W, H, 3);
  g_autoptr (GdkTexture) base = crease_texture_from_image (frame);
  g_autoptr (GdkTexture) grid = NULL, whole = NULL;
  CreaseTiler *tiler = crease_tiler_new ();
  const double scales[] = { 1 / 32.0, 0.1, 0.26, 0.37, 0.5, 0.71, 1.0, 1.3, 2.0, 3.7, 8.0 };

  for (gsize i = 0; i < crease_image_n_pixels (image) * 3; i++)
    image->data[i] = (float) g_rand_double_range (rand, 100, 160);

  grid = crease_tiler_image (tiler, base, image, AT_X, AT_Y);
  whole = crease_texture_from_image (image);
  for (guint i = 0; i < G_N_ELEMENTS (scales); i++)
    {
      double s = scales[i];
      /* The view centred on the tile corner (256, 256) of the grid. */
      double ox = 320 - s * (AT_X + 256 - 0.5) + 0.37, oy = 240 - s * (AT_Y + 256 - 0.5) + 0.61;

      int most = s == exp2 (round (log2 (s))) ? 0 : 2;

      compare_drawn (grid, whole, s, ox, oy, 1.0, most);
      compare_drawn (grid, whole, s, ox, oy, 0.35, most);
    }
  crease_tiler_free (tiler);
}

static guint8
byte_of (float v)
{
  return v <= 0 ? 0 : v >= 255 ? 255 : (guint8) (v + 0.5f);
}

/* A row's ARGB, four pixels at a time where it can, is the one pixel at a time formula's:
 * from any column and of any length, clamped, halves rounded up, -0 and the bounds. */
static void
test_row_argb (void)
{
  static const float edges[] = { -0.0f, 0.0f, 0.49999997f, 0.5f, 1.5f, 127.5f, 254.49998f,
                                 254.5f, 255.0f, 255.5f, 300.0f, -1.0f, -1e30f, 1e30f };
  g_autoptr (GRand) rand = g_rand_new_with_seed (5);

  for (int channels = 1; channels <= 3; channels += 2)
    {
      g_autoptr (CreaseImage) image = crease_image_new (37, 3, channels);
      guint32 out[37];

      for (gsize i = 0; i < crease_image_n_pixels (image) * channels; i++)
        image->data[i] = i % 3 ? edges[g_rand_int_range (rand, 0, G_N_ELEMENTS (edges))]
                               : (float) g_rand_double_range (rand, -20, 280);
      for (int y = 0; y < 3; y++)
        for (int x = 0; x < 9; x++)
          for (int n = 0; x + n <= 37; n += 1 + n / 4)
            {
              crease_image_row_argb (image, x, y, n, out);
              for (int i = 0; i < n; i++)
                {
                  gsize at = (gsize) y * 37 + x + i, plane = 37 * 3;
                  guint8 r = byte_of (image->data[at]);
                  guint8 g = byte_of (image->data[channels == 3 ? at + plane : at]);
                  guint8 b = byte_of (image->data[channels == 3 ? at + 2 * plane : at]);

                  g_assert_cmphex (out[i], ==, 0xff000000u | (guint32) r << 16 | (guint32) g << 8 | b);
                }
            }
    }
}

/* Half of a region of a surface, two pixels at a time where it can, is the mean of each
 * 2 x 2 block rounded as one pixel at a time, its last column and row repeated past the
 * picture's odd edge; from any place in a part of the picture. */
static void
test_half_region (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (9);

  for (int width = 1; width <= 19; width += 3)
    for (int sx = 0; sx <= 2; sx += 2)
      {
        int height = 7, sw = width - sx, hw = (width + 1) / 2, hh = (height + 1) / 2;
        cairo_surface_t *src = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, MAX (sw, 1), height);
        cairo_surface_t *dst = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, hw, hh);
        guint8 *sd = cairo_image_surface_get_data (src), *dd;
        int ss = cairo_image_surface_get_stride (src), x0 = sx / 2;

        if (sw <= 0)
          {
            cairo_surface_destroy (src);
            cairo_surface_destroy (dst);
            continue;
          }
        for (int i = 0; i < ss * height; i++)
          sd[i] = (guint8) g_rand_int_range (rand, 0, 256);
        cairo_surface_mark_dirty (src);
        crease_surface_half_region (src, sx, 0, width, height, dst, 0, 0, x0, 0, hw, hh);
        dd = cairo_image_surface_get_data (dst);
        for (int y = 0; y < hh; y++)
          for (int x = x0; x < hw; x++)
            for (int c = 0; c < 4; c++)
              {
                int a = 4 * (MIN (2 * x, width - 1) - sx) + c, b = 4 * (MIN (2 * x + 1, width - 1) - sx) + c;
                const guint8 *r0 = sd + MIN (2 * y, height - 1) * ss, *r1 = sd + MIN (2 * y + 1, height - 1) * ss;

                g_assert_cmpint (dd[y * cairo_image_surface_get_stride (dst) + 4 * x + c], ==,
                                 (r0[a] + r0[b] + r1[a] + r1[b] + 2) / 4);
              }
        cairo_surface_destroy (src);
        cairo_surface_destroy (dst);
      }
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/tiles/changed-tiles", test_changed_tiles);
  g_test_add_func ("/tiles/labels", test_labels_tiles);
  g_test_add_func ("/tiles/changed-box", test_changed_box);
  g_test_add_func ("/tiles/no-seams", test_no_seams);
  g_test_add_func ("/tiles/photo-levels", test_photo_levels);
  g_test_add_func ("/tiles/row-argb", test_row_argb);
  g_test_add_func ("/tiles/half-region", test_half_region);
  return g_test_run ();
}
