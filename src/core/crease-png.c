/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The PNG writer: Up-filtered rows deflated in parallel bands, one IDAT chunk each. */
#include "config.h"

#include <gio/gio.h>

#include "crease-image-private.h"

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
      /* the final flush passes no input (in = NULL): NULL + 0 is undefined in C */
      if (rd > 0)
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
GByteArray *
crease_png_encode (const RowSource *rows, GError **error)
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
