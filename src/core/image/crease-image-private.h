/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private to the image, label-map and PNG units: the row source, loader and writer. */
#pragma once

#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-image.h"

G_BEGIN_DECLS

/* doc/algorithm.md §4: Y = KR R + KG G + KB B, U = B - Y, V = R - Y, in double. The one
 * formula of crease_image_luma(), crease_image_rgb_to_yuv() and crease_image_crop_yuv()
 * on both kinds of image, so that they give the same floats. */
#define KR 0.299
#define KG 0.587
#define KB 0.114

static inline double
crease_luma_of (double r, double g, double b)
{
  return KR * r + KG * g + KB * b;
}

static inline void
crease_yuv_of (double r, double g, double b, float *y, float *u, float *v)
{
  double l = crease_luma_of (r, g, b);

  *y = (float) l;
  *u = (float) (b - l);
  *v = (float) (r - l);
}

/* Rows of 8-bit RGB or grey to be written out, produced one at a time from an image or
 * labels. */
typedef struct {
  int width;
  int height;
  const void *src;
  void (*pack) (const void *src, int y, guint8 *out);   /* channels * width bytes of row y */
  int channels;                                          /* 3 (RGB) or 1 (grey) */
} RowSource;

/* Reads @path with gdk-pixbuf after checking that it is readable, within
 * CREASE_MAX_PIXELS and not cut short, and applies its EXIF orientation; *@is_png
 * (may be NULL) says whether it was a PNG, *@warning (may be NULL) gets what
 * crease_image_data_check_noting() noted. Errors as crease_image_load().
 * Returns (transfer full) or NULL. */
GdkPixbuf *crease_image_load_pixbuf (const char *path, gboolean *is_png, char **warning,
                                     GError **error);

/* An image file read and checked up to its pixels (crease_image_file_read()). */
typedef struct {
  char *contents;
  gsize len;
  char *format;        /* gdk-pixbuf's name: "png" or "jpeg" (no other is read) */
  char *name;          /* for messages */
  int width, height;   /* as stored, before any EXIF orientation */
} CreaseImageFile;

/* The checks of crease_image_load_pixbuf() before decoding: a regular file opened
 * once, a PNG or JPEG by its first bytes (any other format refused by name), a JPEG of
 * at most CREASE_MAX_JPEG_SCANS scans, within CREASE_MAX_PIXELS, (@check_memory) the memory to decode it all; then
 * reads it. @file is filled even on failure: clear it. */
gboolean crease_image_file_read (const char *path, gboolean check_memory,
                                 CreaseImageFile *file, GError **error);
/* The memory check of decoding @width × @height pixels of @file. */
gboolean crease_image_file_check_memory (const CreaseImageFile *file, int width, int height,
                                         GError **error);
/* crease_image_data_check_noting(), then gdk-pixbuf, then the EXIF orientation. */
GdkPixbuf *crease_image_file_decode (const CreaseImageFile *file, gboolean *is_png,
                                     char **warning, GError **error);
void crease_image_file_clear (CreaseImageFile *file);
/* @file holding a copy of @data (a JPEG by its first bytes, else taken as PNG). */
void crease_image_file_from_data (const guint8 *data, gsize len, const char *name,
                                  CreaseImageFile *file);

/* In crease-image-jpeg.c: what the header of a JPEG says. */
typedef struct {
  int width, height;   /* as stored */
  int orientation;     /* EXIF, as gdk-pixbuf reads it; 0 or 1: none */
  gboolean supported;  /* decoded here exactly as gdk-pixbuf would (not progressive) */
} CreaseJpegInfo;

/* FALSE when libjpeg cannot read the header. */
gboolean crease_jpeg_read_info (const guint8 *data, gsize len, CreaseJpegInfo *info);
/* Whether the orientation swaps width and height. */
gboolean crease_jpeg_turned (const CreaseJpegInfo *info);
/* Where pixel (@u, @v) of the upright image lies in the stored one. */
void crease_jpeg_stored_point (const CreaseJpegInfo *info, int u, int v, int *x, int *y);
/* @box of the upright image as a box of the stored one. */
CreaseRect crease_jpeg_stored_box (const CreaseJpegInfo *info, const CreaseRect *box);
/* Decodes the pixels of @box (of the stored image, inside it) of a supported JPEG as
 * packed RGB (3 * width a row), reading no row below the box. A scan that ends before
 * the box's last row is CREASE_ERROR_FORMAT "cut short"; libjpeg's errors are
 * "corrupt". @name is for messages. Returns (transfer full) or NULL. */
guint8 *crease_jpeg_decode_box (const guint8 *data, gsize len, const CreaseRect *box,
                                const char *name, GError **error);

/* In crease-image-format.c: "png" or "jpeg" by the first @n bytes of a file; NULL for
 * anything else, with *@other naming a format gdk-pixbuf reads ("an SVG", "a BMP") when
 * it is one, else NULL. */
const char *crease_image_sniff (const guint8 *head, gsize n, const char **other);
/* The size in the header of the @format file open on @fd (@size bytes, its first @n
 * bytes @head): PNG's IHDR, JPEG's first frame header. FALSE when it has none. */
gboolean crease_image_header_size (int fd, guint64 size, const char *format,
                                   const guint8 *head, gsize n, int *width, int *height);

/* In crease-jpeg-out.c: what a JPEG made from the target's file re-encoded, in stored
 * pixels (before EXIF orientation). Width 0: nothing. */
typedef struct {
  CreaseRect recoded;    /* whole MCUs holding every changed pixel: their blocks computed
                          * again; every other block keeps its coefficients */
  CreaseRect touched;    /* @recoded and one ring of MCUs around it: outside it the pixels
                          * decode as the target's */
  gboolean progressive;  /* written progressive, as the target was */
} CreaseJpegEdit;

/* The JPEG of @frame (the upright decode of @data, RGB) with @patch at (@x, @y) over it,
 * made from @data's own coefficients: CREASE_ERROR_UNSUPPORTED for a JPEG it cannot write
 * from (CMYK, YCCK, 12-bit), CREASE_ERROR_FORMAT when @data is not @frame's size or is
 * corrupt. @edit (may be NULL) says what changed. @name is for messages.
 * Returns (transfer full) or NULL. */
GBytes *crease_jpeg_encode_pasted (const guint8 *data, gsize len, const char *name,
                                   const CreaseImage *frame, const CreaseImage *patch, int x,
                                   int y, CreaseJpegEdit *edit, GError **error);

/* In crease-image-check.c: whether the JPEG's markers run to its end-of-image marker. */
gboolean crease_jpeg_has_eoi (const guint8 *data, gsize len);
/* libjpeg decodes every scan of a progressive JPEG over the whole image: a file of a few
 * kB can hold thousands. Encoders write at most a few dozen (cjpeg -progressive: 10;
 * mozjpeg's optimised scans: under 70); libjpeg-turbo's own fuzzers stop at 500. */
#define CREASE_MAX_JPEG_SCANS 500
/* CREASE_ERROR_FORMAT, naming @name, when the JPEG has more scans than that. */
gboolean crease_jpeg_check_scans (const char *name, const guint8 *data, gsize len,
                                  GError **error);
/* crease_image_data_check(); *@warning (nullable, set only on success) is a message
 * naming @name when the data is whole but not all of the image: a progressive JPEG
 * whose scans stop before every coefficient is at full precision. */
gboolean crease_image_data_check_noting (const char *format, const char *name,
                                         const guint8 *data, gsize len, char **warning,
                                         GError **error);
/* CREASE_ERROR_FORMAT "The image @name is cut short (@why): re-export or re-download it". */
void crease_image_cut_error (const char *name, const char *why, GError **error);

/* Encodes @rows as PNG or JPEG by the extension of @path (crease_image_encode()). */
GBytes *crease_image_encode_rows (const RowSource *rows, const char *path, GError **error);

/* Takes @pixbuf; returns (transfer full) its RGB as a compact image, NULL without the
 * memory. A 3-channel pixbuf is kept as it is, not copied. */
CreaseImage *crease_image_compact_from_pixbuf (GdkPixbuf *pixbuf);
/* Returns (transfer full) a float copy of the compact @image. */
CreaseImage *crease_image_compact_to_float (const CreaseImage *image);

/* Encodes @rows as PNG (crease_png_encode()) and writes it to @path atomically. */
gboolean crease_image_save_png (const RowSource *rows, const char *path, GError **error);

/* Encodes @rows as an 8-bit RGB or grey PNG (Up filter, Z_RLE, bands in parallel; @rows->pack
 * is called from several threads at once).
 * Returns (transfer full) or NULL. */
GByteArray *crease_png_encode (const RowSource *rows, GError **error);
/* crease_png_encode(), taking over the bands @draft finished whose rows (or the row above
 * their first) lie outside [@y0, @y1), where @rows differ from the draft's frame. Stops the
 * draft. @rows: RGB, the frame's size. */
GByteArray *crease_png_encode_drafted (const RowSource *rows, CreasePngDraft *draft, int y0,
                                       int y1, GError **error);
/* Whether @draft is one of @frame. */
gboolean crease_png_draft_matches (const CreasePngDraft *draft, const CreaseImage *frame);
/* crease_image_encode_rows(), the PNG through crease_png_encode_drafted() when @draft is
 * not NULL. */
GBytes *crease_image_encode_rows_drafted (const RowSource *rows, const char *path,
                                          CreasePngDraft *draft, int y0, int y1,
                                          GError **error);

G_END_DECLS
