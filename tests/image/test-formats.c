/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Which files are read as photos and region maps: PNG and JPEG only, other formats refused
 * by name, a file opened once, a JPEG's scans bounded, low-bit grey maps read as stored. */
#include "config.h"

#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <sys/stat.h>
#include <png.h>
#include <string.h>
#include <unistd.h>
#include <glib/gstdio.h>
#include <jpeglib.h>
#include <gdk-pixbuf/gdk-pixbuf.h>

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
expect_refused (const char *path, const char *const *needles)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (GError) labels_error = NULL;
  g_autoptr (CreaseImage) image = crease_image_load (path, &error);
  g_autofree char *base = g_path_get_basename (path);

  if (image != NULL)
    g_error ("%s was read as a %d × %d image", base, image->width, image->height);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
  g_test_message ("%s", error->message);
  g_assert_nonnull (strstr (error->message, base));
  for (int i = 0; needles[i] != NULL; i++)
    if (strstr (error->message, needles[i]) == NULL)
      g_error ("“%s” does not say “%s”", error->message, needles[i]);
  /* the region map's loader and the compact photo's go through the same door */
  g_assert_null (crease_labels_load (path, &labels_error));
  g_assert_error (labels_error, CREASE_ERROR, CREASE_ERROR_FORMAT);
  g_assert_cmpstr (labels_error->message, ==, error->message);
}

#define NEEDLES(...) ((const char *const []) { __VA_ARGS__, NULL })

static GdkPixbuf *
grey_pixbuf (int w, int h)
{
  GdkPixbuf *p = gdk_pixbuf_new (GDK_COLORSPACE_RGB, FALSE, 8, w, h);

  gdk_pixbuf_fill (p, 0x80808000);
  return p;
}

/* The probe's SVG: 1350 × 1350 by its header, a PNG inside as a data: URL. librsvg
 * decodes the embedded image whatever its size, past the pixel limit. */
static void
test_svg (void)
{
  g_autoptr (GdkPixbuf) inner = grey_pixbuf (64, 64);
  g_autofree char *png = NULL, *b64 = NULL, *svg = NULL;
  g_autofree char *path = tmp_path ("face.svg"), *plain = tmp_path ("prolog.png");
  gsize len = 0;

  g_assert_true (gdk_pixbuf_save_to_buffer (inner, &png, &len, "png", NULL, NULL));
  b64 = g_base64_encode ((const guchar *) png, len);
  svg = g_strdup_printf ("<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
                         "xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"1350\" "
                         "height=\"1350\"><image width=\"1350\" height=\"1350\" "
                         "xlink:href=\"data:image/png;base64,%s\"/></svg>\n", b64);
  g_assert_true (g_file_set_contents (path, svg, -1, NULL));
  expect_refused (path, NEEDLES ("is an SVG", "save it as PNG or JPEG"));
  /* the name's extension says nothing: the bytes do */
  g_assert_true (g_file_set_contents (plain, svg, -1, NULL));
  expect_refused (plain, NEEDLES ("is an SVG"));
  g_unlink (path);
  g_unlink (plain);
}

/* BMP and PPM: gdk-pixbuf fills what a cut file lacks with black and says nothing. */
static void
test_bmp_ppm_cut (void)
{
  g_autoptr (GdkPixbuf) p = grey_pixbuf (80, 60);
  g_autofree char *bmp = tmp_path ("cut.bmp"), *ppm = tmp_path ("cut.ppm");
  g_autofree char *tif = tmp_path ("t.tiff"), *data = NULL;
  GString *pnm = g_string_new ("P6\n80 60\n255\n");
  gsize len = 0;

  g_assert_true (gdk_pixbuf_save (p, bmp, "bmp", NULL, NULL));
  g_assert_true (g_file_get_contents (bmp, &data, &len, NULL));
  g_assert_true (g_file_set_contents (bmp, data, len / 2, NULL));
  expect_refused (bmp, NEEDLES ("is a BMP", "PNG or JPEG"));
  for (int i = 0; i < 80 * 30 * 3; i++)
    g_string_append_c (pnm, (char) 0x80);
  g_assert_true (g_file_set_contents (ppm, pnm->str, pnm->len, NULL));
  g_string_free (pnm, TRUE);
  expect_refused (ppm, NEEDLES ("is a PNM", "PNG or JPEG"));
  /* whole files of the other formats too */
  g_assert_true (gdk_pixbuf_save (p, tif, "tiff", NULL, NULL));
  expect_refused (tif, NEEDLES ("is a TIFF"));
  g_assert_true (gdk_pixbuf_save (p, bmp, "bmp", NULL, NULL));
  expect_refused (bmp, NEEDLES ("is a BMP"));
  g_unlink (bmp);
  g_unlink (ppm);
  g_unlink (tif);
}

/* The path under test: the first open of it swaps it (a symbolic link) to a FIFO, as a
 * hostile process could at any moment; a second open by its name fails the test, where
 * the old two-step check blocked forever on the FIFO. */
static char *watched, *watched_fifo_link;
static int watched_opens;

static void
watch_open (const char *path)
{
  if (watched == NULL || g_strcmp0 (path, watched) != 0)
    return;
  if (watched_opens++ > 0)
    g_error ("%s opened a second time by name: what was checked is not what is read", path);
}

static void
watch_opened (const char *path)
{
  if (watched != NULL && g_strcmp0 (path, watched) == 0 && watched_opens == 1)
    g_assert_cmpint (rename (watched_fifo_link, watched), ==, 0);
}

int wrap_open (const char *path, int flags, ...) __asm__ ("open");
int wrap_open64 (const char *path, int flags, ...) __asm__ ("open64");
FILE *wrap_fopen (const char *path, const char *mode) __asm__ ("fopen");
FILE *wrap_fopen64 (const char *path, const char *mode) __asm__ ("fopen64");

#define WRAP_OPEN(wrapper, name)                                                  \
int                                                                               \
wrapper (const char *path, int flags, ...)                                        \
{                                                                                 \
  static int (*real) (const char *, int, ...);                                    \
  va_list ap;                                                                     \
  int mode, fd;                                                                   \
                                                                                  \
  if (real == NULL)                                                               \
    real = (int (*) (const char *, int, ...)) dlsym (RTLD_NEXT, name);            \
  va_start (ap, flags);                                                           \
  mode = va_arg (ap, int);                                                        \
  va_end (ap);                                                                    \
  watch_open (path);                                                              \
  fd = real (path, flags, mode);                                                  \
  watch_opened (path);                                                            \
  return fd;                                                                      \
}
WRAP_OPEN (wrap_open, "open")
WRAP_OPEN (wrap_open64, "open64")

#define WRAP_FOPEN(wrapper, name)                                                 \
FILE *                                                                            \
wrapper (const char *path, const char *mode)                                      \
{                                                                                 \
  static FILE *(*real) (const char *, const char *);                              \
  FILE *f;                                                                        \
                                                                                  \
  if (real == NULL)                                                               \
    real = (FILE *(*) (const char *, const char *)) dlsym (RTLD_NEXT, name);      \
  watch_open (path);                                                              \
  f = real (path, mode);                                                          \
  watch_opened (path);                                                            \
  return f;                                                                       \
}
WRAP_FOPEN (wrap_fopen, "fopen")
WRAP_FOPEN (wrap_fopen64, "fopen64")

/* TOCTOU: a path swapped to a FIFO between the regular-file check and the read blocked
 * crease-cli forever. Opened once and read from that descriptor, the photo is read. */
static void
test_swapped_to_fifo (void)
{
  g_autoptr (GdkPixbuf) p = grey_pixbuf (32, 32);
  g_autofree char *photo = tmp_path ("photo.png"), *fifo = tmp_path ("fifo");
  g_autofree char *path = tmp_path ("swapped.png"), *link = tmp_path ("l-fifo");
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseImage) image = NULL;
  GStatBuf st;

  g_assert_true (gdk_pixbuf_save (p, photo, "png", NULL, NULL));
  g_assert_cmpint (mkfifo (fifo, 0600), ==, 0);
  g_assert_cmpint (symlink ("photo.png", path), ==, 0);
  g_assert_cmpint (symlink ("fifo", link), ==, 0);
  watched = path;
  watched_fifo_link = link;
  watched_opens = 0;
  image = crease_image_load (path, &error);
  watched = NULL;
  g_assert_no_error (error);
  g_assert_cmpint (image->width, ==, 32);
  g_assert_cmpint (watched_opens, ==, 1);
  /* the swap did happen: the path is the FIFO now, and is refused as one */
  g_assert_cmpint (g_stat (path, &st), ==, 0);
  g_assert_true (S_ISFIFO (st.st_mode));
  g_clear_pointer (&image, crease_image_unref);
  image = crease_image_load (path, &error);
  g_assert_null (image);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (error->message, "FIFO"));
  g_unlink (path);
  g_unlink (fifo);
  g_unlink (photo);
}

/* A progressive JPEG of @repeats extra scans: its first scan (DC, which sets the
 * coefficients rather than refining them) repeated, so the pixels stay the same. */
static GByteArray *
many_scans_jpeg (int repeats)
{
  g_autoptr (GdkPixbuf) p = grey_pixbuf (64, 64);
  struct jpeg_compress_struct c;
  struct jpeg_error_mgr err;
  unsigned char *buf = NULL;
  unsigned long size = 0;
  GByteArray *out = g_byte_array_new ();
  gsize sos[2] = { 0, 0 };
  int found = 0;

  memset (&c, 0, sizeof c);
  c.err = jpeg_std_error (&err);
  jpeg_create_compress (&c);
  jpeg_mem_dest (&c, &buf, &size);
  c.image_width = 64;
  c.image_height = 64;
  c.input_components = 3;
  c.in_color_space = JCS_RGB;
  jpeg_set_defaults (&c);
  jpeg_simple_progression (&c);
  jpeg_start_compress (&c, TRUE);
  while (c.next_scanline < c.image_height)
    {
      JSAMPROW row = gdk_pixbuf_get_pixels (p)
                     + (gsize) c.next_scanline * gdk_pixbuf_get_rowstride (p);

      jpeg_write_scanlines (&c, &row, 1);
    }
  jpeg_finish_compress (&c);
  jpeg_destroy_compress (&c);
  for (gsize i = 2; i + 1 < size && found < 2; i++)
    if (buf[i] == 0xFF && buf[i + 1] == 0xDA)
      sos[found++] = i;
  g_assert_cmpint (found, ==, 2);
  g_byte_array_append (out, buf, sos[1]);
  for (int k = 0; k < repeats; k++)
    g_byte_array_append (out, buf + sos[0], sos[1] - sos[0]);
  g_byte_array_append (out, buf + sos[1], size - sos[1]);
  free (buf);
  return out;
}

/* A 133 KB progressive JPEG of 10 000 scans once took 33 s: every scan is a pass. */
static void
test_jpeg_scans (void)
{
  g_autofree char *ok_path = tmp_path ("scans-ok.jpg"), *bad = tmp_path ("scans.jpg");
  g_autoptr (GByteArray) few = many_scans_jpeg (100);
  g_autoptr (GByteArray) many = many_scans_jpeg (10000);
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseImage) image = NULL;
  gint64 t0;

  g_assert_true (g_file_set_contents (ok_path, (const char *) few->data, few->len, NULL));
  image = crease_image_load (ok_path, &error);
  g_assert_no_error (error);
  g_assert_cmpint (image->width, ==, 64);
  g_assert_true (g_file_set_contents (bad, (const char *) many->data, many->len, NULL));
  t0 = g_get_monotonic_time ();
  expect_refused (bad, NEEDLES ("more than 500 scans"));
  g_test_message ("refused in %.3f s", (g_get_monotonic_time () - t0) / 1e6);
  g_unlink (ok_path);
  g_unlink (bad);
}

/* A real photo made progressive (10 scans), then cut exactly between two scans with
 * its end marker appended: valid, and libjpeg decodes it without a word, only coarser
 * (6 scans: the luma's last refinement and the chroma's AC are missing; 9: only the
 * luma's last bit). The photo is used, with a warning naming it; the whole file has none. */
static void
test_progressive_cut (void)
{
  g_autofree char *real = test_face_file ("neutral/002.jpg"), *data = NULL;
  g_autofree char *whole_path = tmp_path ("whole-progressive.jpg");
  g_autofree char *cut_path = tmp_path ("cut-progressive.jpg");
  gsize len = 0;
  static const int cut_after[] = { 1, 6, 9 };

  g_assert_true (g_file_get_contents (real, &data, &len, NULL));
  {
    g_autoptr (GBytes) whole = test_jpeg_progressive ((const guint8 *) data, len, 0);
    g_autoptr (GError) error = NULL;
    g_autoptr (CreaseImage) image = NULL;

    g_assert_true (g_file_set_contents (whole_path, g_bytes_get_data (whole, NULL),
                                        g_bytes_get_size (whole), NULL));
    image = crease_image_load (whole_path, &error);
    g_assert_no_error (error);
    g_assert_null (image->warning);
  }
  for (guint k = 0; k < G_N_ELEMENTS (cut_after); k++)
    {
      g_autoptr (GBytes) cut = test_jpeg_progressive ((const guint8 *) data, len,
                                                      cut_after[k]);
      g_autoptr (GError) error = NULL;
      g_autoptr (CreaseImage) image = NULL, compact = NULL, crop = NULL, box = NULL, rgb8 = NULL;
      g_autoptr (CreasePhoto) photo = NULL;
      CreaseRect r = { 10, 20, 30, 40 };

      g_assert_true (g_file_set_contents (cut_path, g_bytes_get_data (cut, NULL),
                                          g_bytes_get_size (cut), NULL));
      image = crease_image_load (cut_path, &error);
      g_assert_no_error (error);
      g_assert_nonnull (image->warning);
      g_test_message ("%d scans: %s", cut_after[k], image->warning);
      g_assert_nonnull (strstr (image->warning, "cut-progressive.jpg"));
      g_assert_nonnull (strstr (image->warning, "progressive JPEG"));
      /* every way a photo is read keeps the warning: compact, a crop, a box of it */
      compact = crease_image_load_compact (cut_path, &error);
      g_assert_no_error (error);
      g_assert_cmpstr (compact->warning, ==, image->warning);
      crop = crease_image_crop_compact (image, &r);
      g_assert_cmpstr (crop->warning, ==, image->warning);
      photo = crease_photo_open (cut_path, &error);
      g_assert_no_error (error);
      box = crease_photo_decode (photo, &r, &error);
      g_assert_no_error (error);
      g_assert_cmpstr (box->warning, ==, image->warning);
      /* the editor's compact load: gdk-pixbuf's very pixels and warning */
      rgb8 = crease_image_load_rgb8 (cut_path, &error);
      g_assert_no_error (error);
      g_assert_true (crease_image_is_compact (rgb8));
      g_assert_cmpstr (rgb8->warning, ==, image->warning);
      assert_images_same_bytes (rgb8, image, "the cut photo, compact");
    }
  g_unlink (whole_path);
  g_unlink (cut_path);
}

/* A grey PNG of @depth bits holding @value at every pixel, one row of 0 first. */
static void
write_low_bit_grey (const char *path, int depth, int interlace, guint8 value)
{
  FILE *f = fopen (path, "wb");
  png_structp png = png_create_write_struct (PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
  png_infop info = png_create_info_struct (png);
  guint8 row[40];
  int passes;

  g_assert_nonnull (f);
  png_init_io (png, f);
  png_set_IHDR (png, info, 40, 8, depth, PNG_COLOR_TYPE_GRAY, interlace,
                PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info (png, info);
  png_set_packing (png);
  passes = png_set_interlace_handling (png);
  for (int pass = 0; pass < passes; pass++)
    for (int y = 0; y < 8; y++)
      {
        for (int x = 0; x < 40; x++)
          row[x] = y == 0 ? 0 : (guint8) ((x / 8) % 2 == 0 ? value : 1);
        png_write_row (png, row);
      }
  png_write_end (png, info);
  png_destroy_write_struct (&png, &info);
  fclose (f);
}

/* A 4-bit grey map's region 5 was read as 85 (gdk-pixbuf stretches to 8 bits). */
static void
test_low_bit_labels (void)
{
  static const int depth[] = { 4, 2, 4, 1 }, value[] = { 5, 3, 15, 1 };
  static const int interlace[] = { PNG_INTERLACE_NONE, PNG_INTERLACE_NONE,
                                   PNG_INTERLACE_ADAM7, PNG_INTERLACE_NONE };

  for (guint k = 0; k < G_N_ELEMENTS (depth); k++)
    {
      g_autofree char *path = tmp_path ("low.png");
      g_autoptr (GError) error = NULL;
      CreaseLabels *labels;

      write_low_bit_grey (path, depth[k], interlace[k], value[k]);
      labels = crease_labels_load (path, &error);
      g_assert_no_error (error);
      g_assert_cmpint (labels->width, ==, 40);
      g_assert_cmpint (labels->height, ==, 8);
      for (int x = 0; x < 40; x++)
        g_assert_cmpint (labels->data[x], ==, 0);
      for (int y = 1; y < 8; y++)
        for (int x = 0; x < 40; x++)
          g_assert_cmpint (labels->data[y * 40 + x], ==, (x / 8) % 2 == 0 ? value[k] : 1);
      crease_labels_free (labels);
      g_unlink (path);
    }
}

/* A 16-bit grey map of values 0 to 3 read as 0 everywhere: "no region painted". */
static void
test_sixteen_bit_labels (void)
{
  g_autofree char *path = tmp_path ("sixteen.png");
  g_autoptr (GError) error = NULL;
  FILE *f = fopen (path, "wb");
  png_structp png = png_create_write_struct (PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
  png_infop info = png_create_info_struct (png);
  guint8 row[2 * 40];

  g_assert_nonnull (f);
  png_init_io (png, f);
  png_set_IHDR (png, info, 40, 8, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info (png, info);
  for (int y = 0; y < 8; y++)
    {
      for (int x = 0; x < 40; x++)
        {
          row[2 * x] = 0;
          row[2 * x + 1] = (guint8) (x / 10);
        }
      png_write_row (png, row);
    }
  png_write_end (png, info);
  png_destroy_write_struct (&png, &info);
  fclose (f);

  g_assert_null (crease_labels_load (path, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT);
  g_assert_nonnull (strstr (error->message, "sixteen.png is a 16-bit PNG"));
  g_unlink (path);
}

int
main (int argc, char **argv)
{
  int status;

  g_test_init (&argc, &argv, NULL);
  tmp_dir = g_dir_make_tmp ("crease-formats-XXXXXX", NULL);
  g_test_add_func ("/formats/svg", test_svg);
  g_test_add_func ("/formats/bmp-ppm-cut", test_bmp_ppm_cut);
  g_test_add_func ("/formats/swapped-to-fifo", test_swapped_to_fifo);
  g_test_add_func ("/formats/jpeg-scans", test_jpeg_scans);
  g_test_add_func ("/formats/progressive-cut", test_progressive_cut);
  g_test_add_func ("/formats/low-bit-labels", test_low_bit_labels);
  g_test_add_func ("/formats/sixteen-bit-labels", test_sixteen_bit_labels);
  status = g_test_run ();
  g_rmdir (tmp_dir);
  return status;
}
