/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of crease-image: load/save, size and truncation checks, doc/algorithm.md §4 colour maths,
 * labels. */
#include "config.h"

#include <errno.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <glib/gstdio.h>
#include <gio/gio.h>
#include <gdk-pixbuf/gdk-pixbuf.h>
#include <png.h>

#include "crease-error.h"
#include "crease-image.h"
#include "crease-labels.h"
#include "test-util.h"

static char *tmp_dir;

static char *
tmp_path (const char *name)
{
  return g_build_filename (tmp_dir, name, NULL);
}

static void
write_file (const char *path, const void *data, gsize len)
{
  g_autoptr (GError) error = NULL;

  g_file_set_contents (path, data, len, &error);
  g_assert_no_error (error);
}

static CreaseImage *
pattern_image (int width, int height, int channels)
{
  CreaseImage *image = crease_image_new (width, height, channels);
  gsize n = crease_image_n_pixels (image) * channels;

  for (gsize i = 0; i < n; i++)
    image->data[i] = (float) ((i * 7919 + i / 3) % 256);
  return image;
}

static void
test_new (void)
{
  g_autoptr (CreaseImage) image = crease_image_new (5, 3, 3);
  g_autoptr (CreaseImage) copy = NULL;

  g_assert_cmpint (crease_image_n_pixels (image), ==, 15);
  for (gsize i = 0; i < 45; i++)
    g_assert_cmpfloat (image->data[i], ==, 0.0f);
  /* Channel c, pixel (x, y) lies at c * w * h + y * w + x. */
  g_assert_true (crease_image_plane (image, 2) == image->data + 30);
  crease_image_plane (image, 1)[1 * 5 + 4] = 9.0f;
  g_assert_cmpfloat (image->data[15 + 9], ==, 9.0f);
  copy = crease_image_copy (image);
  g_assert_true (copy->data != image->data);
  g_assert_cmpmem (copy->data, 45 * sizeof (float), image->data, 45 * sizeof (float));
  crease_image_ref (image);
  crease_image_unref (image);
  g_assert_cmpfloat (image->data[24], ==, 9.0f);
}

static void
test_png_round_trip (void)
{
  for (int channels = 1; channels <= 3; channels += 2)
    {
      g_autoptr (CreaseImage) image = pattern_image (37, 23, channels);
      g_autoptr (CreaseImage) back = NULL;
      g_autoptr (GError) error = NULL;
      g_autofree char *path = tmp_path ("round.png");

      g_assert_true (crease_image_save (image, path, &error));
      g_assert_no_error (error);
      back = crease_image_load (path, &error);
      g_assert_no_error (error);
      g_assert_cmpint (back->width, ==, 37);
      g_assert_cmpint (back->height, ==, 23);
      g_assert_cmpint (back->channels, ==, 3);
      for (int c = 0; c < 3; c++)
        {
          const float *want = crease_image_plane (image, channels == 3 ? c : 0);

          g_assert_cmpmem (crease_image_plane (back, c), 37 * 23 * sizeof (float), want,
                           37 * 23 * sizeof (float));
        }
    }
}

static guint32
crc_bitwise (const guint8 *data, gsize len)
{
  guint32 crc = 0xFFFFFFFF;

  for (gsize i = 0; i < len; i++)
    {
      crc ^= data[i];
      for (int k = 0; k < 8; k++)
        crc = (crc >> 1) ^ (0xEDB88320 & -(crc & 1));
    }
  return crc ^ 0xFFFFFFFF;
}

static guint32
be32 (const guint8 *p)
{
  return ((guint32) p[0] << 24) | ((guint32) p[1] << 16) | ((guint32) p[2] << 8) | p[3];
}

static int
paeth (int a, int b, int c)
{
  int p = a + b - c, pa = abs (p - a), pb = abs (p - b), pc = abs (p - c);

  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/* Decodes an 8-bit PNG of @channels (3: RGB, 1: grey) by the book, independently of
 * gdk-pixbuf: every chunk's CRC, the zlib stream's Adler-32 (checked by the
 * decompressor), the five filters; every row must use the Up filter that Crease writes. */
static guint8 *
decode_png_channels (const char *path, int channels, int *width, int *height)
{
  g_autofree guint8 *d = NULL;
  g_autoptr (GByteArray) idat = g_byte_array_new ();
  g_autoptr (GConverter) z = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree guint8 *raw = NULL;
  guint8 *rgb;
  gsize len, i = 8, raw_len, rd, wr, stride;
  gboolean iend = FALSE;

  g_file_get_contents (path, (char **) &d, &len, &error);
  g_assert_no_error (error);
  g_assert_cmpmem (d, 8, "\x89PNG\r\n\x1a\n", 8);
  g_assert_cmpmem (d + 12, 4, "IHDR", 4);
  *width = be32 (d + 16);
  *height = be32 (d + 20);
  g_assert_cmpint (d[24], ==, 8);
  g_assert_cmpint (d[25], ==, channels == 3 ? 2 : 0);             /* RGB or grey */
  g_assert_cmpmem (d + 26, 3, "\x00\x00\x00", 3);               /* no interlace */
  while (i + 12 <= len && !iend)
    {
      guint32 n = be32 (d + i);

      g_assert_cmpuint (i + 12 + n, <=, len);
      g_assert_cmphex (be32 (d + i + 8 + n), ==, crc_bitwise (d + i + 4, n + 4));
      if (memcmp (d + i + 4, "IDAT", 4) == 0)
        g_byte_array_append (idat, d + i + 8, n);
      iend = memcmp (d + i + 4, "IEND", 4) == 0;
      i += 12 + n;
    }
  g_assert_true (iend);
  g_assert_cmpuint (i, ==, len);

  stride = (gsize) *width * channels;
  raw_len = (stride + 1) * *height;
  raw = g_malloc (raw_len + 1);
  z = G_CONVERTER (g_zlib_decompressor_new (G_ZLIB_COMPRESSOR_FORMAT_ZLIB));
  g_assert_cmpint (g_converter_convert (z, idat->data, idat->len, raw, raw_len + 1,
                                        G_CONVERTER_INPUT_AT_END, &rd, &wr, &error),
                   ==, G_CONVERTER_FINISHED);
  g_assert_no_error (error);
  g_assert_cmpuint (rd, ==, idat->len);
  g_assert_cmpuint (wr, ==, raw_len);

  rgb = g_malloc (stride * *height);
  for (int y = 0; y < *height; y++)
    {
      const guint8 *line = raw + y * (stride + 1);
      guint8 *out = rgb + y * stride;
      const guint8 *up = y > 0 ? out - stride : NULL;

      g_assert_cmpuint (line[0], ==, 2);
      for (gsize x = 0; x < stride; x++)
        {
          gsize k = channels;
          int a = x >= k ? out[x - k] : 0, b = up ? up[x] : 0, c = up && x >= k ? up[x - k] : 0;
          int pred[5] = { 0, a, b, (a + b) / 2, paeth (a, b, c) };

          out[x] = line[1 + x] + pred[line[0]];
        }
    }
  return rgb;
}

static guint8 *
decode_png_strictly (const char *path, int *width, int *height)
{
  return decode_png_channels (path, 3, width, height);
}

/* Images of noise up to photo size, one row and one column among them,
 * read back by the strict decoder above. */
static void
test_png_encoding (void)
{
  int sizes[][2] = { { 1, 1 }, { 3, 1 }, { 1, 5 }, { 257, 3 }, { 6000, 2 }, { 1000, 700 } };

  for (guint k = 0; k < G_N_ELEMENTS (sizes); k++)
    {
      g_autoptr (CreaseImage) image = crease_image_new (sizes[k][0], sizes[k][1], 3);
      g_autofree char *path = tmp_path ("noise.png");
      g_autoptr (GError) error = NULL;
      g_autofree guint8 *rgb = NULL;
      GRand *rand = g_rand_new_with_seed (k);
      gsize n = crease_image_n_pixels (image);
      int w, h;

      for (gsize i = 0; i < 3 * n; i++)
        image->data[i] = g_rand_int_range (rand, 0, 256);
      g_rand_free (rand);
      g_assert_true (crease_image_save (image, path, &error));
      g_assert_no_error (error);
      rgb = decode_png_strictly (path, &w, &h);
      g_assert_cmpint (w, ==, sizes[k][0]);
      g_assert_cmpint (h, ==, sizes[k][1]);
      for (gsize i = 0; i < n; i++)
        for (int c = 0; c < 3; c++)
          if (rgb[3 * i + c] != image->data[c * n + i])
            g_error ("%d × %d: pixel %" G_GSIZE_FORMAT " channel %d is %u, not %g",
                     w, h, i, c, rgb[3 * i + c], image->data[c * n + i]);
    }
}

static void
test_save_rounds_and_clamps (void)
{
  static const float in[] = { 1.4f, 1.6f, 2.5f, -3.0f, 300.0f, 254.6f, 0.49f, 127.5f };
  static const float want[] = { 1, 2, 3, 0, 255, 255, 0, 128 };
  g_autoptr (CreaseImage) image = crease_image_new (8, 1, 1);
  g_autoptr (CreaseImage) back = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *path = tmp_path ("rounding.png");
  g_autoptr (GBytes) bytes = NULL;
  const guint8 *rgb;
  gsize len;

  memcpy (image->data, in, sizeof in);
  g_assert_true (crease_image_save (image, path, &error));
  back = crease_image_load (path, &error);
  g_assert_no_error (error);
  for (int i = 0; i < 8; i++)
    for (int c = 0; c < 3; c++)
      g_assert_cmpfloat (crease_image_plane (back, c)[i], ==, want[i]);

  bytes = crease_image_to_rgb8 (image);
  rgb = g_bytes_get_data (bytes, &len);
  g_assert_cmpuint (len, ==, 8 * 3);
  for (int i = 0; i < 8; i++)
    for (int c = 0; c < 3; c++)
      g_assert_cmpuint (rgb[3 * i + c], ==, (guint) want[i]);
}

static void
test_to_rgb8_interleaves (void)
{
  g_autoptr (CreaseImage) image = pattern_image (4, 3, 3);
  g_autoptr (GBytes) bytes = crease_image_to_rgb8 (image);
  const guint8 *rgb = g_bytes_get_data (bytes, NULL);

  for (int y = 0; y < 3; y++)
    for (int x = 0; x < 4; x++)
      for (int c = 0; c < 3; c++)
        g_assert_cmpuint (rgb[(y * 4 + x) * 3 + c], ==,
                          (guint) image->data[c * 12 + y * 4 + x]);
}

static void
test_jpeg_save (void)
{
  g_autoptr (CreaseImage) image = crease_image_new (64, 48, 3);
  g_autoptr (CreaseImage) back = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *path = tmp_path ("flat.JPG");
  g_autofree char *format = NULL;
  int w, h;

  for (int c = 0; c < 3; c++)
    for (int i = 0; i < 64 * 48; i++)
      crease_image_plane (image, c)[i] = 40.0f + 60.0f * c;
  g_assert_true (crease_image_save (image, path, &error));
  g_assert_no_error (error);
  format = gdk_pixbuf_format_get_name (gdk_pixbuf_get_file_info (path, &w, &h));
  g_assert_cmpstr (format, ==, "jpeg");
  back = crease_image_load (path, &error);
  g_assert_no_error (error);
  /* A flat colour survives JPEG at quality 95 within a grey level or two. */
  for (int c = 0; c < 3; c++)
    for (int i = 0; i < 64 * 48; i++)
      g_assert_cmpfloat_with_epsilon (crease_image_plane (back, c)[i], 40.0f + 60.0f * c, 2.5);

  g_assert_false (crease_image_save (image, "/tmp/whatever.tiff", &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
  g_assert_nonnull (strstr (error->message, ".png"));
}

static void
test_luma_of_pure_colours (void)
{
  static const struct { float r, g, b, y; } cases[] = {
    { 0, 0, 0, 0.0f },
    { 255, 255, 255, 255.0f },
    { 255, 0, 0, 76.245f },     /* 0.299 * 255 */
    { 0, 255, 0, 149.685f },    /* 0.587 * 255 */
    { 0, 0, 255, 29.07f },      /* 0.114 * 255 */
    { 100, 100, 100, 100.0f },
    { 10, 20, 30, 18.15f },     /* 2.99 + 11.74 + 3.42 */
  };
  int n = G_N_ELEMENTS (cases);
  g_autoptr (CreaseImage) rgb = crease_image_new (n, 1, 3);
  g_autoptr (CreaseImage) yuv = NULL;
  g_autoptr (CreaseImage) luma = NULL;

  for (int i = 0; i < n; i++)
    {
      crease_image_plane (rgb, 0)[i] = cases[i].r;
      crease_image_plane (rgb, 1)[i] = cases[i].g;
      crease_image_plane (rgb, 2)[i] = cases[i].b;
    }
  yuv = crease_image_rgb_to_yuv (rgb);
  luma = crease_image_luma (rgb);
  g_assert_cmpint (luma->channels, ==, 1);
  for (int i = 0; i < n; i++)
    {
      g_assert_cmpfloat_with_epsilon (crease_image_plane (yuv, 0)[i], cases[i].y, 1e-4);
      g_assert_cmpfloat_with_epsilon (crease_image_plane (luma, 0)[i], cases[i].y, 1e-4);
      g_assert_cmpfloat_with_epsilon (crease_image_plane (yuv, 1)[i], cases[i].b - cases[i].y,
                                      1e-4);
      g_assert_cmpfloat_with_epsilon (crease_image_plane (yuv, 2)[i], cases[i].r - cases[i].y,
                                      1e-4);
    }
}

/* Every 3rd value of each channel: 86^3 colours, each must come back exactly. */
static void
test_yuv_round_trip (void)
{
  int n = 86 * 86 * 86;
  g_autoptr (CreaseImage) rgb = crease_image_new (86 * 86, 86, 3);
  g_autoptr (CreaseImage) yuv = NULL;
  g_autoptr (CreaseImage) luma = NULL;
  g_autoptr (CreaseImage) back = NULL;

  for (int i = 0; i < n; i++)
    {
      crease_image_plane (rgb, 0)[i] = MIN (255, 3 * (i % 86));
      crease_image_plane (rgb, 1)[i] = MIN (255, 3 * (i / 86 % 86));
      crease_image_plane (rgb, 2)[i] = MIN (255, 3 * (i / 86 / 86));
    }
  yuv = crease_image_rgb_to_yuv (rgb);
  luma = crease_image_luma (rgb);
  back = crease_image_yuv_to_rgb (luma, yuv);
  g_assert_cmpmem (back->data, 3 * n * sizeof (float), rgb->data, 3 * n * sizeof (float));
}

/* A changed Y with the old U, V: R = Y + V, B = Y + U, G from Y's definition; rounded
 * and clamped. */
static void
test_yuv_to_rgb_rebuild (void)
{
  static const struct { float y, u, v, r, g, b; } cases[] = {
    { 100.4f, 0, 0, 100, 100, 100 },
    { 100.6f, 0, 0, 101, 101, 101 },
    /* R = 270 -> 255; B = 240; G = (250 - 0.299*270 - 0.114*240)/0.587 = 241.77 -> 242 */
    { 250, -10, 20, 255, 242, 240 },
    /* R = -10 -> 0; B = 25; G = (5 + 2.99 - 2.85)/0.587 = 8.756 -> 9 */
    { 5, 20, -15, 0, 9, 25 },
    /* G = (200 - 0.299*260 - 0.114*140)/0.587 = 106.30/0.587 = 181.09 -> 181 */
    { 200, -60, 60, 255, 181, 140 },
  };
  int n = G_N_ELEMENTS (cases);
  g_autoptr (CreaseImage) y = crease_image_new (n, 1, 1);
  g_autoptr (CreaseImage) yuv = crease_image_new (n, 1, 3);
  g_autoptr (CreaseImage) rgb = NULL;

  for (int i = 0; i < n; i++)
    {
      y->data[i] = cases[i].y;
      crease_image_plane (yuv, 0)[i] = -1000;   /* must not be used */
      crease_image_plane (yuv, 1)[i] = cases[i].u;
      crease_image_plane (yuv, 2)[i] = cases[i].v;
    }
  rgb = crease_image_yuv_to_rgb (y, yuv);
  for (int i = 0; i < n; i++)
    {
      g_assert_cmpfloat (crease_image_plane (rgb, 0)[i], ==, cases[i].r);
      g_assert_cmpfloat (crease_image_plane (rgb, 1)[i], ==, cases[i].g);
      g_assert_cmpfloat (crease_image_plane (rgb, 2)[i], ==, cases[i].b);
    }
}

/* The conversion's lanes (four pixels at a time where the processor has AVX2) against its
 * scalar loop (CREASE_FOLDS_LANES=4), to the bit: halves, the clamps' edges, -0, NaN and
 * infinities, random values, and a tail beside the lanes. */
static void
test_yuv_to_rgb_lanes (void)
{
  static const float special[] = { 0.0f, -0.0f, 0.5f, -0.5f, 100.5f, 254.5f, 255.0f, 255.5f,
                                   254.49999f, 1e-30f, -1e-30f, NAN, INFINITY, -INFINITY };
  const int n = 4 * 250 + 3;
  g_autoptr (GRand) rand = g_rand_new_with_seed (11);
  g_autoptr (CreaseImage) y = crease_image_new (n, 1, 1);
  g_autoptr (CreaseImage) yuv = crease_image_new (n, 1, 3);
  g_autoptr (CreaseImage) lanes = NULL;
  g_autoptr (CreaseImage) plain = NULL;

  for (int i = 0; i < n; i++)
    {
      float *at[3] = { &y->data[i], &crease_image_plane (yuv, 1)[i], &crease_image_plane (yuv, 2)[i] };

      for (int c = 0; c < 3; c++)
        *at[c] = g_rand_int_range (rand, 0, 3) == 0
                   ? special[g_rand_int_range (rand, 0, G_N_ELEMENTS (special))]
                   : (float) g_rand_double_range (rand, c ? -130.0 : -20.0, c ? 130.0 : 280.0);
      /* exact halves after the sum */
      if (i % 7 == 0)
        {
          y->data[i] = (float) g_rand_int_range (rand, 0, 256) + 0.25f;
          crease_image_plane (yuv, 2)[i] = 0.25f;
        }
    }
  lanes = crease_image_yuv_to_rgb (y, yuv);
  g_setenv ("CREASE_FOLDS_LANES", "4", TRUE);
  plain = crease_image_yuv_to_rgb (y, yuv);
  g_unsetenv ("CREASE_FOLDS_LANES");
  g_assert_cmpmem (lanes->data, 3 * n * sizeof (float), plain->data, 3 * n * sizeof (float));
}

/* The planes must hold exactly what gdk-pixbuf decodes, channel by channel. */
static void
test_load_real_jpeg (void)
{
  g_autofree char *path = test_face_file ("neutral/002.jpg");
  g_autoptr (CreaseImage) image = NULL;
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  g_autoptr (GError) error = NULL;
  const guint8 *px;
  int stride, nc;

  image = crease_image_load (path, &error);
  g_assert_no_error (error);
  g_assert_cmpint (image->width, ==, 1350);
  g_assert_cmpint (image->height, ==, 1350);
  pixbuf = gdk_pixbuf_new_from_file (path, &error);
  g_assert_no_error (error);
  px = gdk_pixbuf_read_pixels (pixbuf);
  stride = gdk_pixbuf_get_rowstride (pixbuf);
  nc = gdk_pixbuf_get_n_channels (pixbuf);
  for (int y = 0; y < 1350; y += 7)
    for (int x = 0; x < 1350; x += 5)
      for (int c = 0; c < 3; c++)
        g_assert_cmpfloat (crease_image_plane (image, c)[y * 1350 + x], ==,
                           px[y * stride + x * nc + c]);
}

static void
test_truncated_jpeg (void)
{
  g_autofree char *path = test_face_file ("neutral/002.jpg");
  g_autofree char *cut = tmp_path ("002.jpg");
  g_autofree char *padded = tmp_path ("padded.jpg");
  g_autofree char *contents = NULL;
  g_autoptr (GError) error = NULL;
  gsize len;
  /* Where to cut: in the scan data, and just before the end-of-image marker. */
  double fractions[] = { 0.5, 0.9, -1 };

  g_file_get_contents (path, &contents, &len, &error);
  g_assert_no_error (error);
  for (guint k = 0; k < G_N_ELEMENTS (fractions); k++)
    {
      g_autoptr (CreaseImage) image = NULL;
      gsize cut_len = fractions[k] > 0 ? (gsize) (len * fractions[k]) : len - 2;

      write_file (cut, contents, cut_len);
      image = crease_image_load (cut, &error);
      g_assert_null (image);
      g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
      g_assert_nonnull (strstr (error->message, "002.jpg"));
      g_assert_nonnull (strstr (error->message, "cut short"));
      g_clear_error (&error);
    }

  /* Cut anywhere (a fixed seed, so that a failure can be reproduced). */
  {
    GRand *rand = g_rand_new_with_seed (2017);

    for (int k = 0; k < 24; k++)
      {
        gsize at = g_rand_int_range (rand, 2, len - 2);

        write_file (cut, contents, at);
        g_assert_null (crease_image_load (cut, &error));
        if (!g_error_matches (error, CREASE_ERROR, CREASE_ERROR_FORMAT))
          g_error ("cut at %" G_GSIZE_FORMAT ": %s", at, error->message);
        g_clear_error (&error);
      }
    g_rand_free (rand);
  }

  /* Bytes after the end-of-image marker (some cameras append them) are harmless. */
  {
    g_autofree char *more = g_malloc (len + 100);
    g_autoptr (CreaseImage) image = NULL;

    memcpy (more, contents, len);
    memset (more + len, 0, 100);
    write_file (padded, more, len + 100);
    image = crease_image_load (padded, &error);
    g_assert_no_error (error);
    g_assert_cmpint (image->width, ==, 1350);
  }
}

/* The same without the face photos: a JPEG written here, cut in its scan data. */
static void
test_truncated_own_jpeg (void)
{
  g_autoptr (CreaseImage) image = pattern_image (320, 240, 3);
  g_autofree char *path = tmp_path ("own.jpg");
  g_autofree char *contents = NULL;
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseImage) whole = NULL;
  gsize len;

  g_assert_true (crease_image_save (image, path, &error));
  whole = crease_image_load (path, &error);
  g_assert_no_error (error);
  g_file_get_contents (path, &contents, &len, &error);
  write_file (path, contents, len * 3 / 4);
  g_assert_null (crease_image_load (path, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
  g_assert_nonnull (strstr (error->message, "own.jpg is cut short"));
}

static void
test_truncated_png (void)
{
  g_autoptr (CreaseImage) image = pattern_image (300, 200, 3);
  g_autoptr (CreaseImage) back = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *path = tmp_path ("whole.png");
  g_autofree char *cut = tmp_path ("cut.png");
  g_autofree char *contents = NULL;
  gsize len;

  g_assert_true (crease_image_save (image, path, &error));
  g_file_get_contents (path, &contents, &len, &error);
  g_assert_no_error (error);
  write_file (cut, contents, len * 2 / 3);
  back = crease_image_load (cut, &error);
  g_assert_null (back);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
  g_assert_nonnull (strstr (error->message, "cut.png"));
  g_clear_error (&error);

  /* Whole, but with damaged pixel data (the IDAT checksum no longer matches). */
  {
    char *idat = memmem (contents, len, "IDAT", 4);

    g_assert_nonnull (idat);
    for (int i = 0; i < 64; i++)
      idat[40 + i] ^= 0x5A;
    write_file (cut, contents, len);
    g_assert_null (crease_image_load (cut, &error));
    g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
    g_assert_nonnull (strstr (error->message, "cut.png"));
  }
}

static void
test_missing_and_garbage (void)
{
  g_autofree char *missing = tmp_path ("no-such-photo.jpg");
  g_autofree char *garbage = tmp_path ("garbage.png");
  g_autoptr (GError) error = NULL;

  g_assert_null (crease_image_load (missing, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (error->message, "no-such-photo.jpg"));
  g_clear_error (&error);

  g_assert_null (crease_image_load (tmp_dir, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_clear_error (&error);

  write_file (garbage, "this is not a picture\n", 22);
  g_assert_null (crease_image_load (garbage, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
  g_assert_nonnull (strstr (error->message, "garbage.png"));
  g_clear_error (&error);

  g_assert_null (crease_labels_load (missing, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
}

static void
put_be32 (GByteArray *out, guint32 v)
{
  guint8 b[4] = { v >> 24, v >> 16, v >> 8, v };

  g_byte_array_append (out, b, 4);
}

static void
put_chunk (GByteArray *out, const char *type, const guint8 *data, guint32 len)
{
  GByteArray *span = g_byte_array_new ();
  guint32 crc;

  g_byte_array_append (span, (const guint8 *) type, 4);
  g_byte_array_append (span, data, len);
  crc = crc_bitwise (span->data, span->len);
  put_be32 (out, len);
  g_byte_array_append (out, span->data, span->len);
  put_be32 (out, crc);
  g_byte_array_unref (span);
}

/* A 200-byte PNG whose header claims 20000 × 20000 pixels (400 MP). */
static void
test_too_large (void)
{
  static const guint8 sig[] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n' };
  /* width, height, depth 8, colour type 2 (RGB), compression, filter, interlace */
  static const guint8 ihdr[] = { 0, 0, 0x4E, 0x20, 0, 0, 0x4E, 0x20, 8, 2, 0, 0, 0 };
  /* zlib stream of a few zero bytes */
  static const guint8 idat[] = { 0x78, 0x9C, 0x63, 0x60, 0x80, 0x00, 0x00, 0x00, 0x0A, 0x00, 0x01 };
  g_autoptr (GByteArray) png = g_byte_array_new ();
  g_autofree char *path = tmp_path ("huge.png");
  g_autoptr (GError) error = NULL;

  g_byte_array_append (png, sig, sizeof sig);
  put_chunk (png, "IHDR", ihdr, sizeof ihdr);
  put_chunk (png, "IDAT", idat, sizeof idat);
  put_chunk (png, "IEND", NULL, 0);
  write_file (path, png->data, png->len);

  g_assert_null (crease_image_load (path, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_TOO_LARGE);
  g_assert_nonnull (strstr (error->message, "huge.png"));
  g_assert_nonnull (strstr (error->message, "20000"));
  g_assert_nonnull (strstr (error->message, "100"));   /* the limit, in megapixels */
  g_clear_error (&error);

  g_assert_null (crease_labels_load (path, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_TOO_LARGE);
}

static void
test_labels_real (void)
{
  g_autofree char *path = test_face_file ("smiling/136.labels.png");
  g_autofree char *copy_path = tmp_path ("copy.labels.png");
  g_autoptr (CreaseLabels) labels = NULL;
  g_autoptr (CreaseLabels) back = NULL;
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  g_autoptr (GError) error = NULL;
  gsize counts[256] = { 0 };

  labels = crease_labels_load (path, &error);
  g_assert_no_error (error);
  g_assert_cmpint (labels->width, ==, 1350);
  g_assert_cmpint (labels->height, ==, 1350);
  for (gsize i = 0; i < 1350 * 1350; i++)
    counts[labels->data[i]]++;
  for (int v = 0; v <= 5; v++)
    g_assert_cmpuint (counts[v], >, 0);
  for (int v = 6; v < 256; v++)
    g_assert_cmpuint (counts[v], ==, 0);

  /* The same value as the grey channel gdk-pixbuf decodes. */
  pixbuf = gdk_pixbuf_new_from_file (path, &error);
  g_assert_no_error (error);
  for (int y = 0; y < 1350; y += 3)
    for (int x = 0; x < 1350; x += 3)
      g_assert_cmpuint (labels->data[y * 1350 + x], ==,
                        gdk_pixbuf_read_pixels (pixbuf)[y * gdk_pixbuf_get_rowstride (pixbuf) +
                                                        x * gdk_pixbuf_get_n_channels (pixbuf)]);

  g_assert_true (crease_labels_save (labels, copy_path, &error));
  g_assert_no_error (error);
  back = crease_labels_load (copy_path, &error);
  g_assert_no_error (error);
  g_assert_true (crease_labels_equal (labels, back));
}

static void
test_labels_round_trip_and_colour (void)
{
  g_autoptr (CreaseLabels) labels = crease_labels_new (17, 9);
  g_autoptr (CreaseLabels) back = NULL;
  g_autoptr (CreaseLabels) copy = NULL;
  g_autoptr (CreaseImage) colour = crease_image_new (17, 9, 3);
  g_autoptr (GError) error = NULL;
  g_autofree char *path = tmp_path ("labels.png");
  g_autofree char *colour_path = tmp_path ("colour.png");

  for (int i = 0; i < 17 * 9; i++)
    labels->data[i] = (i * 37) % 256;
  g_assert_true (crease_labels_save (labels, path, &error));
  g_assert_no_error (error);
  {
    /* written as 8-bit grey, the grey value the region number */
    int w, h;
    g_autofree guint8 *grey = decode_png_channels (path, 1, &w, &h);

    g_assert_cmpint (w, ==, 17);
    g_assert_cmpint (h, ==, 9);
    g_assert_cmpmem (grey, 17 * 9, labels->data, 17 * 9);
  }
  back = crease_labels_load (path, &error);
  g_assert_no_error (error);
  g_assert_true (crease_labels_equal (labels, back));
  copy = crease_labels_copy (labels);
  copy->data[100]++;
  g_assert_false (crease_labels_equal (labels, copy));

  /* One pixel (3, 2) not grey. */
  crease_image_plane (colour, 0)[2 * 17 + 3] = 1;
  g_assert_true (crease_image_save (colour, colour_path, &error));
  g_assert_null (crease_labels_load (colour_path, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
  g_assert_nonnull (strstr (error->message, "colour.png"));
  g_assert_nonnull (strstr (error->message, "3, 2"));
}

static char *
atomic_dir (GPid parent)
{
  g_autofree char *name = g_strdup_printf ("crease-test-atomic-%d", (int) parent);

  return g_build_filename (g_get_tmp_dir (), name, NULL);
}

/* The old file is world-writable but its directory is not: writing in place would
 * succeed (and destroy the old file), a temporary file beside it cannot be created. */
static void
test_atomic_save (void)
{
  static const char old[] = "the old file";

  if (g_test_subprocess ())
    {
      g_autofree char *dir = atomic_dir (getppid ());
      g_autofree char *path = g_build_filename (dir, "result.png", NULL);
      g_autoptr (CreaseImage) image = pattern_image (8, 8, 3);
      g_autoptr (GError) error = NULL;
      g_autofree char *contents = NULL;
      g_autoptr (GDir) listing = NULL;
      int n = 0;

      /* root writes into read-only directories (CI runs as root): run as nobody */
      if (geteuid () == 0)
        {
          g_assert_cmpint (setgid (65534), ==, 0);
          g_assert_cmpint (setuid (65534), ==, 0);
        }
      g_assert_false (crease_image_save (image, path, &error));
      g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
      g_assert_nonnull (strstr (error->message, "result.png"));
      g_file_get_contents (path, &contents, NULL, NULL);
      g_assert_cmpstr (contents, ==, old);
      listing = g_dir_open (dir, 0, NULL);
      while (g_dir_read_name (listing) != NULL)
        n++;
      g_assert_cmpint (n, ==, 1);
      return;
    }
  else
    {
      g_autofree char *dir = atomic_dir (getpid ());
      g_autofree char *path = g_build_filename (dir, "result.png", NULL);

      g_assert_cmpint (g_mkdir_with_parents (dir, 0755), ==, 0);
      write_file (path, old, strlen (old));
      g_assert_cmpint (g_chmod (path, 0666), ==, 0);
      g_assert_cmpint (g_chmod (dir, 0555), ==, 0);
      g_test_trap_subprocess (NULL, 0, G_TEST_SUBPROCESS_DEFAULT);
      g_chmod (dir, 0755);
      g_unlink (path);
      g_rmdir (dir);
      g_test_trap_assert_passed ();
    }
}

static void
test_save_missing_parent (void)
{
  g_autofree char *path = tmp_path ("no-such-dir/out.png");
  g_autofree char *labels_path = tmp_path ("no-such-dir/out.labels.png");
  g_autoptr (CreaseImage) image = pattern_image (4, 4, 1);
  g_autoptr (CreaseLabels) labels = crease_labels_new (4, 4);
  g_autoptr (GError) error = NULL;

  g_assert_false (crease_image_save (image, path, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (error->message, "out.png"));
  g_clear_error (&error);
  g_assert_false (crease_labels_save (labels, labels_path, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_false (g_file_test (path, G_FILE_TEST_EXISTS));
}

static void
remove_tree (const char *dir)
{
  g_autoptr (GDir) d = g_dir_open (dir, 0, NULL);
  const char *name;

  while (d != NULL && (name = g_dir_read_name (d)) != NULL)
    {
      g_autofree char *path = g_build_filename (dir, name, NULL);

      if (g_file_test (path, G_FILE_TEST_IS_DIR))
        remove_tree (path);
      else
        g_unlink (path);
    }
  g_rmdir (dir);
}

int
main (int argc, char **argv)
{
  g_autoptr (GError) error = NULL;
  int status;

  g_test_init (&argc, &argv, NULL);
  /* Not in the atomic-save child, which drops root and could not remove it. */
  if (!g_test_subprocess ())
    {
      tmp_dir = g_dir_make_tmp ("crease-test-image-XXXXXX", &error);
      g_assert_no_error (error);
    }

  g_test_add_func ("/image/new", test_new);
  g_test_add_func ("/image/png-round-trip", test_png_round_trip);
  g_test_add_func ("/image/png-encoding", test_png_encoding);
  g_test_add_func ("/image/save-rounds-and-clamps", test_save_rounds_and_clamps);
  g_test_add_func ("/image/to-rgb8", test_to_rgb8_interleaves);
  g_test_add_func ("/image/jpeg-save", test_jpeg_save);
  g_test_add_func ("/image/luma-of-pure-colours", test_luma_of_pure_colours);
  g_test_add_func ("/image/yuv-round-trip", test_yuv_round_trip);
  g_test_add_func ("/image/yuv-to-rgb-rebuild", test_yuv_to_rgb_rebuild);
  g_test_add_func ("/image/yuv-to-rgb-lanes", test_yuv_to_rgb_lanes);
  g_test_add_func ("/image/load-real-jpeg", test_load_real_jpeg);
  g_test_add_func ("/image/truncated-jpeg", test_truncated_jpeg);
  g_test_add_func ("/image/truncated-own-jpeg", test_truncated_own_jpeg);
  g_test_add_func ("/image/truncated-png", test_truncated_png);
  g_test_add_func ("/image/missing-and-garbage", test_missing_and_garbage);
  g_test_add_func ("/image/too-large", test_too_large);
  g_test_add_func ("/image/labels-real", test_labels_real);
  g_test_add_func ("/image/labels-round-trip-and-colour", test_labels_round_trip_and_colour);
  g_test_add_func ("/image/atomic-save", test_atomic_save);
  g_test_add_func ("/image/save-missing-parent", test_save_missing_parent);
  status = g_test_run ();
  if (tmp_dir != NULL)
    remove_tree (tmp_dir);
  g_free (tmp_dir);
  return status;
}
