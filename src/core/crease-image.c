/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Planar float images and label maps: gdk-pixbuf load/save, sRGB <-> Y,U,V (SPEC §4). */
#include "config.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <glib/gstdio.h>
#include <gio/gio.h>
#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-error.h"
#include "crease-image.h"
#include "crease-parallel.h"

#define KR 0.299
#define KG 0.587
#define KB 0.114

static CreaseImage *
image_try_new (int width, int height, int channels)
{
  CreaseImage *image;
  gsize n = (gsize) width * height * channels;
  float *data = g_try_new0 (float, n);

  if (data == NULL)
    return NULL;
  image = g_new0 (CreaseImage, 1);
  image->width = width;
  image->height = height;
  image->channels = channels;
  image->data = data;
  g_atomic_ref_count_init (&image->ref_count);
  return image;
}

CreaseImage *
crease_image_new (int width, int height, int channels)
{
  CreaseImage *image;

  g_return_val_if_fail (width > 0 && height > 0, NULL);
  g_return_val_if_fail (channels == 1 || channels == 3, NULL);

  image = g_new0 (CreaseImage, 1);
  image->width = width;
  image->height = height;
  image->channels = channels;
  image->data = g_new0 (float, (gsize) width * height * channels);
  g_atomic_ref_count_init (&image->ref_count);
  return image;
}

CreaseImage *
crease_image_copy (const CreaseImage *image)
{
  CreaseImage *copy;

  g_return_val_if_fail (image != NULL, NULL);

  copy = crease_image_new (image->width, image->height, image->channels);
  memcpy (copy->data, image->data,
          crease_image_n_pixels (image) * image->channels * sizeof (float));
  return copy;
}

CreaseImage *
crease_image_ref (CreaseImage *image)
{
  g_return_val_if_fail (image != NULL, NULL);

  g_atomic_ref_count_inc (&image->ref_count);
  return image;
}

void
crease_image_unref (CreaseImage *image)
{
  g_return_if_fail (image != NULL);

  if (g_atomic_ref_count_dec (&image->ref_count))
    {
      g_free (image->data);
      g_free (image);
    }
}

float *
crease_image_plane (const CreaseImage *image, int channel)
{
  g_return_val_if_fail (image != NULL, NULL);
  g_return_val_if_fail (channel >= 0 && channel < image->channels, NULL);

  return image->data + (gsize) channel * image->width * image->height;
}

gsize
crease_image_n_pixels (const CreaseImage *image)
{
  g_return_val_if_fail (image != NULL, 0);

  return (gsize) image->width * image->height;
}

static inline guint8
to_byte (double v)
{
  if (!(v > 0.0))     /* also NaN */
    return 0;
  if (v >= 255.0)
    return 255;
  return (guint8) (v + 0.5);
}

/* ---- file structure checks: the loaders of gdk-pixbuf accept some cut files ---- */

static gsize
be16 (const guint8 *p)
{
  return ((gsize) p[0] << 8) | p[1];
}

static gsize
be32 (const guint8 *p)
{
  return ((gsize) p[0] << 24) | ((gsize) p[1] << 16) | ((gsize) p[2] << 8) | p[3];
}

/* Walks the JPEG markers and entropy-coded segments up to EOI. gdk-pixbuf fills a cut
 * JPEG with grey and only warns, so the end-of-image marker is the reliable test. */
static gboolean
jpeg_is_complete (const guint8 *d, gsize len)
{
  gsize i = 2;

  if (len < 4 || d[0] != 0xFF || d[1] != 0xD8)
    return FALSE;
  while (i + 1 < len)
    {
      guint8 m;

      if (d[i] != 0xFF)
        return FALSE;
      while (i < len && d[i] == 0xFF)     /* fill bytes */
        i++;
      if (i >= len)
        return FALSE;
      m = d[i++];
      if (m == 0xD9)
        return TRUE;
      if (m == 0x01 || (m >= 0xD0 && m <= 0xD7))
        continue;
      if (i + 2 > len || be16 (d + i) < 2)
        return FALSE;
      i += be16 (d + i);
      if (i > len)
        return FALSE;
      if (m != 0xDA)
        continue;
      /* Entropy-coded data runs to the next marker that is not a stuffed zero or RSTn. */
      for (;;)
        {
          const guint8 *ff = memchr (d + i, 0xFF, len - i);

          if (ff == NULL)
            return FALSE;
          i = ff - d;
          if (i + 1 >= len)
            return FALSE;
          if (d[i + 1] == 0x00 || (d[i + 1] >= 0xD0 && d[i + 1] <= 0xD7))
            i += 2;
          else if (d[i + 1] == 0xFF)
            i++;
          else
            break;
        }
    }
  return FALSE;
}

/* The incremental PNG loader also accepts a cut file: require the chunks up to IEND. */
static gboolean
png_is_complete (const guint8 *d, gsize len)
{
  gsize i = 8;

  while (i + 12 <= len)
    {
      gsize n = be32 (d + i);

      if (n > len - i - 12)
        return FALSE;
      if (memcmp (d + i + 4, "IEND", 4) == 0)
        return TRUE;
      i += 12 + n;
    }
  return FALSE;
}

/* Tells a missing or unreadable file (CREASE_ERROR_IO) from one that is no image. */
static gboolean
check_readable (const char *path, const char *name, GError **error)
{
  GStatBuf st;
  int fd = g_open (path, O_RDONLY, 0);
  int saved = errno;

  if (fd >= 0 && fstat (fd, &st) == 0 && S_ISDIR (st.st_mode))
    saved = EISDIR;
  else if (fd >= 0)
    saved = 0;
  if (fd >= 0)
    g_close (fd, NULL);
  if (saved == 0)
    return TRUE;
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, "Cannot read image %s: %s", name,
               g_strerror (saved));
  return FALSE;
}

static GdkPixbuf *
load_pixbuf (const char *path, gboolean *is_png, GError **error)
{
  g_autoptr (GdkPixbufLoader) loader = NULL;
  g_autofree char *contents = NULL;
  g_autofree char *name = g_filename_display_name (path);
  g_autoptr (GError) local = NULL;
  GdkPixbufFormat *format;
  g_autofree char *fmt = NULL;
  GdkPixbuf *pixbuf;
  gsize len;
  int width = 0, height = 0;

  if (!check_readable (path, name, error))
    return NULL;
  format = gdk_pixbuf_get_file_info (path, &width, &height);
  if (format == NULL || width <= 0 || height <= 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s is not an image this program can read (or its header is damaged): "
                   "save it as PNG or JPEG", name);
      return NULL;
    }
  if ((gint64) width * height > CREASE_MAX_PIXELS)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_TOO_LARGE,
                   "%s is %d × %d pixels (%.1f megapixels), over the limit of %.0f "
                   "megapixels: scale it down first", name, width, height,
                   (double) width * height / 1e6, CREASE_MAX_PIXELS / 1e6);
      return NULL;
    }
  /* Read only now, so that a huge file that is no image is never read whole. */
  if (!g_file_get_contents (path, &contents, &len, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, "Cannot read image %s: %s",
                   name, local->message);
      return NULL;
    }

  fmt = gdk_pixbuf_format_get_name (format);
  if ((g_strcmp0 (fmt, "jpeg") == 0 && !jpeg_is_complete ((guint8 *) contents, len)) ||
      (g_strcmp0 (fmt, "png") == 0 && !png_is_complete ((guint8 *) contents, len)))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s is cut short or corrupt (its end-of-image marker is missing): "
                   "re-export or re-download it", name);
      return NULL;
    }

  loader = gdk_pixbuf_loader_new_with_type (fmt, NULL);
  if (loader == NULL ||
      !gdk_pixbuf_loader_write (loader, (const guchar *) contents, len, &local) ||
      !gdk_pixbuf_loader_close (loader, &local) ||
      gdk_pixbuf_loader_get_pixbuf (loader) == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s is corrupt (%s): re-export or re-download it", name,
                   local ? local->message : "the decoder gave no image");
      return NULL;
    }
  pixbuf = gdk_pixbuf_loader_get_pixbuf (loader);
  if (gdk_pixbuf_get_bits_per_sample (pixbuf) != 8 ||
      gdk_pixbuf_get_colorspace (pixbuf) != GDK_COLORSPACE_RGB)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s decodes to an unsupported pixel layout: save it as 8-bit RGB", name);
      return NULL;
    }
  if (is_png != NULL)
    *is_png = g_strcmp0 (fmt, "png") == 0;
  /* SPEC is silent on EXIF orientation; we apply it, as every viewer does, so that the
   * landmarks a user places are on the upright face. */
  return gdk_pixbuf_apply_embedded_orientation (pixbuf);
}

CreaseImage *
crease_image_load (const char *path, GError **error)
{
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  CreaseImage *image;
  const guint8 *pixels;
  float *r, *g, *b;
  int width, height, stride, nc;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  pixbuf = load_pixbuf (path, NULL, error);
  if (pixbuf == NULL)
    return NULL;

  width = gdk_pixbuf_get_width (pixbuf);
  height = gdk_pixbuf_get_height (pixbuf);
  stride = gdk_pixbuf_get_rowstride (pixbuf);
  nc = gdk_pixbuf_get_n_channels (pixbuf);
  pixels = gdk_pixbuf_read_pixels (pixbuf);
  image = image_try_new (width, height, 3);
  if (image == NULL)
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Not enough memory to hold %s (%d × %d pixels)", name, width, height);
      return NULL;
    }
  r = crease_image_plane (image, 0);
  g = crease_image_plane (image, 1);
  b = crease_image_plane (image, 2);
  for (int y = 0; y < height; y++)
    {
      const guint8 *row = pixels + (gsize) y * stride;
      gsize o = (gsize) y * width;

      for (int x = 0; x < width; x++, row += nc)
        {
          r[o + x] = row[0];
          g[o + x] = row[1];
          b[o + x] = row[2];
        }
    }
  return image;
}

/* Rows of 8-bit RGB to be written out, produced one at a time from an image or labels. */
typedef struct {
  int width;
  int height;
  const void *src;
  void (*pack) (const void *src, int y, guint8 *out);   /* 3 * width bytes of row y */
} RowSource;

/* Row @y of an image (1 or 3 channels) as 8-bit RGB, rounded and clamped. */
static void
pack_image_row (const void *src, int y, guint8 *out)
{
  const CreaseImage *image = src;
  gsize o = (gsize) y * image->width;
  const float *c0 = crease_image_plane (image, 0) + o;
  const float *c1 = image->channels == 3 ? crease_image_plane (image, 1) + o : c0;
  const float *c2 = image->channels == 3 ? crease_image_plane (image, 2) + o : c0;

  for (int x = 0; x < image->width; x++, out += 3)
    {
      out[0] = to_byte (c0[x]);
      out[1] = to_byte (c1[x]);
      out[2] = to_byte (c2[x]);
    }
}

static void
pack_labels_row (const void *src, int y, guint8 *out)
{
  const CreaseLabels *labels = src;
  const guint8 *row = labels->data + (gsize) y * labels->width;

  for (int x = 0; x < labels->width; x++, out += 3)
    out[0] = out[1] = out[2] = row[x];
}

static void
pack_all (const RowSource *rows, guint8 *out, gsize stride)
{
  for (int y = 0; y < rows->height; y++)
    rows->pack (rows->src, y, out + (gsize) y * stride);
}

GBytes *
crease_image_to_rgb8 (const CreaseImage *image)
{
  RowSource rows = { 0 };
  gsize size;
  guint8 *out;

  g_return_val_if_fail (image != NULL, NULL);

  rows = (RowSource) { image->width, image->height, image, pack_image_row };
  size = crease_image_n_pixels (image) * 3;
  out = g_malloc (size);
  pack_all (&rows, out, (gsize) image->width * 3);
  return g_bytes_new_take (out, size);
}

/* ---- PNG writing. gdk-pixbuf's encoder (libpng's adaptive filters, one zlib stream)
 * takes ~65 ms on a 1350² photo even at zlib level 1. The Up filter with level 1 takes
 * half that and gives a slightly smaller file, and bands of rows, each deflated on its
 * own thread into an IDAT chunk of its own, divide it again by the cores. ---- */

static guint32 crc_table[256];

static gpointer
crc_table_init (gpointer data)
{
  for (guint32 n = 0; n < 256; n++)
    {
      guint32 c = n;

      for (int k = 0; k < 8; k++)
        c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      crc_table[n] = c;
    }
  return NULL;
}

/* The CRC-32 of ISO 3309 that PNG chunks end with. */
static guint32
crc32_of (const guint8 *data, gsize len)
{
  static GOnce once = G_ONCE_INIT;
  guint32 c = 0xFFFFFFFFu;

  g_once (&once, crc_table_init, NULL);
  for (gsize i = 0; i < len; i++)
    c = crc_table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

static void
append_be32 (GByteArray *out, guint32 v)
{
  guint8 b[4] = { v >> 24, v >> 16, v >> 8, v };

  g_byte_array_append (out, b, 4);
}

/* Starts a chunk: its length is patched in by chunk_end. */
static gsize
chunk_begin (GByteArray *out, const char *type)
{
  gsize start = out->len;

  append_be32 (out, 0);
  g_byte_array_append (out, (const guint8 *) type, 4);
  return start;
}

static void
chunk_end (GByteArray *out, gsize start)
{
  guint32 len = out->len - start - 8;

  out->data[start] = len >> 24;
  out->data[start + 1] = len >> 16;
  out->data[start + 2] = len >> 8;
  out->data[start + 3] = len;
  append_be32 (out, crc32_of (out->data + start + 4, len + 4));
}

#define ADLER_BASE 65521u

typedef struct {
  const RowSource *rows;
  int y0, y1;          /* the band's rows */
  gboolean last;       /* ends the deflate stream */
  GByteArray *chunk;   /* out: a whole IDAT chunk of raw deflate data */
  guint32 s1, s2;      /* out: the Adler-32 sums of the band's filtered bytes */
  GError *error;
} PngBand;

/* Feeds @n bytes to @z, appending all its output to @out. */
static gboolean
deflate_into (GConverter *z, const guint8 *in, gsize n, GConverterFlags flags,
              GByteArray *out, GError **error)
{
  for (;;)
    {
      gsize old = out->len, room = n + 65536, rd = 0, wr = 0;
      g_autoptr (GError) local = NULL;
      GConverterResult r;

      g_byte_array_set_size (out, old + room);
      r = g_converter_convert (z, in, n, out->data + old, room, flags, &rd, &wr, &local);
      g_byte_array_set_size (out, old + wr);
      if (r == G_CONVERTER_ERROR && !g_error_matches (local, G_IO_ERROR, G_IO_ERROR_NO_SPACE))
        {
          g_propagate_error (error, g_steal_pointer (&local));
          return FALSE;
        }
      in += rd;
      n -= rd;
      if (r == G_CONVERTER_FINISHED || r == G_CONVERTER_FLUSHED ||
          (n == 0 && flags == G_CONVERTER_NO_FLAGS))
        return TRUE;
    }
}

/* Filters the band's rows (filter type 2, Up: each byte minus the one above), and
 * deflates them as raw blocks; all but the last band end on a sync flush, so that the
 * bands concatenate into one stream. */
static gpointer
png_band_encode (gpointer data)
{
  PngBand *band = data;
  const RowSource *rows = band->rows;
  gsize row_len = (gsize) rows->width * 3;
  g_autoptr (GConverter) z = NULL;
  g_autofree guint8 *prev = g_malloc0 (row_len);
  g_autofree guint8 *cur = g_malloc (row_len);
  g_autofree guint8 *line = g_malloc (row_len + 1);
  guint32 s1 = 1, s2 = 0;
  gsize start;

  z = G_CONVERTER (g_zlib_compressor_new (G_ZLIB_COMPRESSOR_FORMAT_RAW, 1));
  band->chunk = g_byte_array_sized_new (row_len * (band->y1 - band->y0) / 3 + 64);
  start = chunk_begin (band->chunk, "IDAT");
  if (band->y0 > 0)
    rows->pack (rows->src, band->y0 - 1, prev);
  for (int y = band->y0; y < band->y1; y++)
    {
      guint8 *swap;

      rows->pack (rows->src, y, cur);
      line[0] = 2;
      for (gsize i = 0; i < row_len; i++)
        line[i + 1] = cur[i] - prev[i];
      /* Adler-32, reduced every 4096 bytes: inside zlib's 5552, s2 stays below 2^32. */
      for (gsize i = 0; i <= row_len; i++)
        {
          s1 += line[i];
          s2 += s1;
          if ((i & 4095) == 4095)
            {
              s1 %= ADLER_BASE;
              s2 %= ADLER_BASE;
            }
        }
      s1 %= ADLER_BASE;
      s2 %= ADLER_BASE;
      if (!deflate_into (z, line, row_len + 1, G_CONVERTER_NO_FLAGS, band->chunk,
                         &band->error))
        return NULL;
      swap = prev;
      prev = cur;
      cur = swap;
    }
  if (!deflate_into (z, NULL, 0, band->last ? G_CONVERTER_INPUT_AT_END : G_CONVERTER_FLUSH,
                     band->chunk, &band->error))
    return NULL;
  chunk_end (band->chunk, start);
  band->s1 = s1;
  band->s2 = s2;
  return NULL;
}

/* Encodes @rows as an 8-bit RGB PNG. */
static GByteArray *
png_encode (const RowSource *rows, GError **error)
{
  static const guint8 signature[] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n' };
  static const guint8 zlib_header[] = { 0x78, 0x01 };   /* deflate, 32 KiB window */
  gsize row_len = (gsize) rows->width * 3 + 1;
  int n_bands = (gsize) rows->width * rows->height < 500000 ? 1
                : CLAMP (g_get_num_processors (), 1, 4);
  PngBand bands[4] = { { 0 } };
  GThread *threads[4] = { NULL };
  GByteArray *out = g_byte_array_new ();
  guint32 s1 = 1, s2 = 0;
  gsize start;
  gboolean ok = TRUE;

  g_byte_array_append (out, signature, sizeof signature);
  start = chunk_begin (out, "IHDR");
  append_be32 (out, rows->width);
  append_be32 (out, rows->height);
  g_byte_array_append (out, (const guint8 []) { 8, 2, 0, 0, 0 }, 5);  /* 8-bit RGB */
  chunk_end (out, start);
  start = chunk_begin (out, "IDAT");
  g_byte_array_append (out, zlib_header, 2);
  chunk_end (out, start);

  for (int k = 0; k < n_bands; k++)
    {
      bands[k].rows = rows;
      bands[k].y0 = (gint64) rows->height * k / n_bands;
      bands[k].y1 = (gint64) rows->height * (k + 1) / n_bands;
      bands[k].last = k == n_bands - 1;
      if (k > 0)
        threads[k] = g_thread_try_new ("crease-png", png_band_encode, &bands[k], NULL);
    }
  png_band_encode (&bands[0]);
  for (int k = 1; k < n_bands; k++)
    if (threads[k] != NULL)
      g_thread_join (threads[k]);
    else
      png_band_encode (&bands[k]);

  for (int k = 0; k < n_bands; k++)
    {
      /* Adler-32 of a concatenation A B, with n = |B|: s1 = s1A + s1B - 1,
       * s2 = s2A + s2B + n (s1A - 1), all modulo 65521. */
      guint64 n = (guint64) row_len * (bands[k].y1 - bands[k].y0) % ADLER_BASE;

      if (ok && bands[k].error != NULL)
        {
          g_propagate_error (error, bands[k].error);
          bands[k].error = NULL;
          ok = FALSE;
        }
      g_clear_error (&bands[k].error);
      if (ok)
        {
          s2 = (s2 + bands[k].s2 + n * ((s1 + ADLER_BASE - 1) % ADLER_BASE)) % ADLER_BASE;
          s1 = (s1 + bands[k].s1 + ADLER_BASE - 1) % ADLER_BASE;
          g_byte_array_append (out, bands[k].chunk->data, bands[k].chunk->len);
        }
      if (bands[k].chunk != NULL)
        g_byte_array_unref (bands[k].chunk);
    }
  if (!ok)
    {
      g_byte_array_unref (out);
      return NULL;
    }
  start = chunk_begin (out, "IDAT");
  append_be32 (out, (s2 << 16) | s1);
  chunk_end (out, start);
  start = chunk_begin (out, "IEND");
  chunk_end (out, start);
  return out;
}

static gboolean
write_atomically (const char *path, const guint8 *data, gsize len, GError **error)
{
  g_autoptr (GError) local = NULL;

  if (!g_file_set_contents (path, (const char *) data, len, &local))
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, "Cannot write %s: %s", name,
                   local->message);
      return FALSE;
    }
  return TRUE;
}

static gboolean
save_png (const RowSource *rows, const char *path, GError **error)
{
  g_autoptr (GByteArray) png = NULL;
  g_autoptr (GError) local = NULL;

  png = png_encode (rows, &local);
  if (png == NULL)
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, "Cannot encode %s: %s", name,
                   local->message);
      return FALSE;
    }
  return write_atomically (path, png->data, png->len, error);
}

static gboolean
save_jpeg (const RowSource *rows, const char *path, GError **error)
{
  g_autofree char *name = g_filename_display_name (path);
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  g_autofree char *buffer = NULL;
  g_autoptr (GError) local = NULL;
  gsize size = 0;

  pixbuf = gdk_pixbuf_new (GDK_COLORSPACE_RGB, FALSE, 8, rows->width, rows->height);
  if (pixbuf == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Not enough memory to save %s (%d × %d pixels)", name, rows->width,
                   rows->height);
      return FALSE;
    }
  pack_all (rows, gdk_pixbuf_get_pixels (pixbuf), gdk_pixbuf_get_rowstride (pixbuf));
  if (!gdk_pixbuf_save_to_buffer (pixbuf, &buffer, &size, "jpeg", &local,
                                  "quality", "95", NULL))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT, "Cannot encode %s: %s",
                   name, local->message);
      return FALSE;
    }
  return write_atomically (path, (const guint8 *) buffer, size, error);
}

gboolean
crease_image_save (const CreaseImage *image, const char *path, GError **error)
{
  g_autofree char *lower = NULL;
  RowSource rows = { 0 };

  g_return_val_if_fail (image != NULL, FALSE);
  g_return_val_if_fail (path != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  rows = (RowSource) { image->width, image->height, image, pack_image_row };
  lower = g_ascii_strdown (path, -1);
  if (g_str_has_suffix (lower, ".png"))
    return save_png (&rows, path, error);
  if (g_str_has_suffix (lower, ".jpg") || g_str_has_suffix (lower, ".jpeg"))
    return save_jpeg (&rows, path, error);
  {
    g_autofree char *name = g_filename_display_name (path);

    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                 "Cannot save %s: the name must end in .png, .jpg or .jpeg", name);
    return FALSE;
  }
}

CreaseImage *
crease_image_rgb_to_yuv (const CreaseImage *rgb)
{
  CreaseImage *yuv;
  const float *r, *g, *b;
  float *py, *pu, *pv;
  gsize n;

  g_return_val_if_fail (rgb != NULL && rgb->channels == 3, NULL);

  yuv = crease_image_new (rgb->width, rgb->height, 3);
  n = crease_image_n_pixels (rgb);
  r = crease_image_plane (rgb, 0);
  g = crease_image_plane (rgb, 1);
  b = crease_image_plane (rgb, 2);
  py = crease_image_plane (yuv, 0);
  pu = crease_image_plane (yuv, 1);
  pv = crease_image_plane (yuv, 2);
  for (gsize i = 0; i < n; i++)
    {
      double y = KR * r[i] + KG * g[i] + KB * b[i];

      py[i] = y;
      pu[i] = b[i] - y;
      pv[i] = r[i] - y;
    }
  return yuv;
}

CreaseImage *
crease_image_luma (const CreaseImage *rgb)
{
  CreaseImage *luma;
  const float *r, *g, *b;
  float *py;
  gsize n;

  g_return_val_if_fail (rgb != NULL && rgb->channels == 3, NULL);

  luma = crease_image_new (rgb->width, rgb->height, 1);
  n = crease_image_n_pixels (rgb);
  r = crease_image_plane (rgb, 0);
  g = crease_image_plane (rgb, 1);
  b = crease_image_plane (rgb, 2);
  py = crease_image_plane (luma, 0);
  for (gsize i = 0; i < n; i++)
    py[i] = KR * r[i] + KG * g[i] + KB * b[i];
  return luma;
}

/* SPEC §4 for one pixel: "rounded to nearest" with halves up (values are clamped >= 0). */
static inline void
yuv_pixel_to_rgb (float y, float u, float v, float *r, float *g, float *b)
{
  double vr = (double) y + v;
  double vb = (double) y + u;
  double vg = (y - KR * vr - KB * vb) / KG;

  *r = to_byte (vr);
  *g = to_byte (vg);
  *b = to_byte (vb);
}

typedef struct {
  const CreaseImage *y, *yuv;
  CreaseImage *rgb;
  gsize start, end;
} RgbJob;

static gpointer
rgb_job (gpointer data)
{
  const RgbJob *job = data;
  const float *py = crease_image_plane (job->y, 0);
  const float *pu = crease_image_plane (job->yuv, 1), *pv = crease_image_plane (job->yuv, 2);
  float *r = crease_image_plane (job->rgb, 0), *g = crease_image_plane (job->rgb, 1);
  float *b = crease_image_plane (job->rgb, 2);

  for (gsize i = job->start; i < job->end; i++)
    yuv_pixel_to_rgb (py[i], pu[i], pv[i], &r[i], &g[i], &b[i]);
  return NULL;
}

CreaseImage *
crease_image_yuv_to_rgb (const CreaseImage *y, const CreaseImage *yuv)
{
  RgbJob jobs[2];
  gsize n;

  g_return_val_if_fail (y != NULL && y->channels == 1, NULL);
  g_return_val_if_fail (yuv != NULL && yuv->channels == 3, NULL);
  g_return_val_if_fail (y->width == yuv->width && y->height == yuv->height, NULL);

  n = crease_image_n_pixels (y);
  jobs[0] = (RgbJob) { y, yuv, crease_image_new (y->width, y->height, 3), 0, n / 2 };
  jobs[1] = jobs[0];
  jobs[1].start = n / 2;
  jobs[1].end = n;
  if (crease_use_two_threads (n))
    crease_run_halves (rgb_job, &jobs[0], &jobs[1]);
  else
    {
      rgb_job (&jobs[0]);
      rgb_job (&jobs[1]);
    }
  return jobs[0].rgb;
}

void
crease_image_yuv_to_rgb_at (const CreaseImage *y, const CreaseImage *yuv,
                            const guint32 *pixels, gsize n_pixels, CreaseImage *rgb)
{
  const float *py, *pu, *pv;
  float *r, *g, *b;

  g_return_if_fail (y != NULL && y->channels == 1 && (pixels != NULL || n_pixels == 0));
  g_return_if_fail (yuv != NULL && yuv->channels == 3 && rgb != NULL && rgb->channels == 3);
  g_return_if_fail (y->width == yuv->width && y->height == yuv->height);
  g_return_if_fail (rgb->width == y->width && rgb->height == y->height);

  py = crease_image_plane (y, 0);
  pu = crease_image_plane (yuv, 1);
  pv = crease_image_plane (yuv, 2);
  r = crease_image_plane (rgb, 0);
  g = crease_image_plane (rgb, 1);
  b = crease_image_plane (rgb, 2);
  for (gsize k = 0; k < n_pixels; k++)
    {
      guint32 i = pixels[k];
      yuv_pixel_to_rgb (py[i], pu[i], pv[i], &r[i], &g[i], &b[i]);
    }
}

/* ---- label maps ---- */

CreaseLabels *
crease_labels_new (int width, int height)
{
  CreaseLabels *labels;

  g_return_val_if_fail (width > 0 && height > 0, NULL);

  labels = g_new0 (CreaseLabels, 1);
  labels->width = width;
  labels->height = height;
  labels->data = g_malloc0 ((gsize) width * height);
  return labels;
}

CreaseLabels *
crease_labels_copy (const CreaseLabels *labels)
{
  CreaseLabels *copy;

  g_return_val_if_fail (labels != NULL, NULL);

  copy = crease_labels_new (labels->width, labels->height);
  memcpy (copy->data, labels->data, (gsize) labels->width * labels->height);
  return copy;
}

void
crease_labels_free (CreaseLabels *labels)
{
  if (labels == NULL)
    return;
  g_free (labels->data);
  g_free (labels);
}

gboolean
crease_labels_equal (const CreaseLabels *a, const CreaseLabels *b)
{
  g_return_val_if_fail (a != NULL && b != NULL, FALSE);

  return a->width == b->width && a->height == b->height &&
         memcmp (a->data, b->data, (gsize) a->width * a->height) == 0;
}

CreaseLabels *
crease_labels_load (const char *path, GError **error)
{
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  g_autofree char *name = NULL;
  CreaseLabels *labels;
  gboolean is_png = FALSE;
  const guint8 *pixels;
  int width, height, stride, nc;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  pixbuf = load_pixbuf (path, &is_png, error);
  if (pixbuf == NULL)
    return NULL;
  name = g_filename_display_name (path);
  if (!is_png)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "Region map %s is not a PNG: a lossy format would blur the region "
                   "numbers; save it as an 8-bit grey PNG", name);
      return NULL;
    }

  width = gdk_pixbuf_get_width (pixbuf);
  height = gdk_pixbuf_get_height (pixbuf);
  stride = gdk_pixbuf_get_rowstride (pixbuf);
  nc = gdk_pixbuf_get_n_channels (pixbuf);
  pixels = gdk_pixbuf_read_pixels (pixbuf);
  labels = crease_labels_new (width, height);
  /* The alpha channel, if any, is ignored: the value is the region number. */
  for (int y = 0; y < height; y++)
    {
      const guint8 *row = pixels + (gsize) y * stride;

      for (int x = 0; x < width; x++, row += nc)
        {
          if (row[0] != row[1] || row[0] != row[2])
            {
              g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                           "Region map %s is in colour (pixel %d, %d is %u, %u, %u): its "
                           "grey value must be the region number, save it as an 8-bit "
                           "grey PNG", name, x, y, row[0], row[1], row[2]);
              crease_labels_free (labels);
              return NULL;
            }
          labels->data[(gsize) y * width + x] = row[0];
        }
    }
  return labels;
}

gboolean
crease_labels_save (const CreaseLabels *labels, const char *path, GError **error)
{
  g_autofree char *lower = NULL;
  RowSource rows = { 0 };

  g_return_val_if_fail (labels != NULL, FALSE);
  g_return_val_if_fail (path != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  lower = g_ascii_strdown (path, -1);
  if (!g_str_has_suffix (lower, ".png"))
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "Cannot save region map %s: its name must end in .png (a lossless format)",
                   name);
      return FALSE;
    }
  rows = (RowSource) { labels->width, labels->height, labels, pack_labels_row };
  return save_png (&rows, path, error);
}
