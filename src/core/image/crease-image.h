/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Planar float images and 8-bit label maps: allocation, load/save, sRGB <-> Y,U,V. */
#pragma once

#include <glib.h>

G_BEGIN_DECLS

/* Largest image accepted, in pixels; checked from the file header before decoding. */
#define CREASE_MAX_PIXELS 100000000

/* A planar float image. Channel c, pixel (x, y) is
 * data[(gsize) c * width * height + (gsize) y * width + x]. RGB images hold 8-bit sRGB
 * values as floats in [0, 255]; YUV images hold Y, U = B - Y, V = R - Y (doc/algorithm.md §4).
 * Reference counted and, once handed on, never modified: the editor shares one loaded
 * photo between the document and worker snapshots.
 *
 * A *compact* image (crease_image_load_compact()) is a photo kept as its decoder gave it,
 * 8-bit RGB, 3 bytes a pixel instead of 12: @data is NULL and its pixels are read with
 * crease_image_get_row() or cropped to float with crease_image_crop_yuv(). The pipeline
 * takes either kind; a 48 MP photo held as floats alone would be 576 MB. */
typedef struct {
  int width;
  int height;
  int channels;     /* 1 or 3; a compact image has 3 */
  float *data;      /* NULL in a compact image */
  /* Of a loaded photo (kept by copies and crops): why it is used although it is not the
   * whole photo, naming the file (a progressive JPEG whose last scans are missing);
   * NULL when nothing is wrong. */
  char *warning;
  /*< private >*/
  gatomicrefcount ref_count;
  guint8 *bytes;          /* compact: RGB of pixel (x, y) at bytes + y * stride + 3 * x */
  gsize stride;
  gpointer owner;         /* compact: the GObject (GdkPixbuf) owning @bytes, or NULL
                           * when @bytes is g_malloc()ed */
} CreaseImage;

/* Fails with CREASE_ERROR_TOO_LARGE, "@what needs about N GB of memory, ...", when
 * @bytes is more than this process may still allocate (available memory, ulimit -v). */
gboolean crease_memory_check (double bytes, const char *what, GError **error);
/* A rectangle of pixels: columns x .. x + width - 1, rows y .. y + height - 1. */
typedef struct {
  int x, y, width, height;
} CreaseRect;

gboolean crease_rect_equal (const CreaseRect *a, const CreaseRect *b);

/* Returns (transfer full) a zero-filled image. */
CreaseImage *crease_image_new (int width, int height, int channels);
/* The same, its floats not set: for an image whose every pixel is written at once. */
CreaseImage *crease_image_new_unset (int width, int height, int channels);
/* Returns (transfer full) a deep copy; of a compact image, a float one. */
CreaseImage *crease_image_copy (const CreaseImage *image);
/* Returns (transfer full) @image itself when it is float, else a float copy of it. */
CreaseImage *crease_image_to_float (CreaseImage *image);
gboolean crease_image_is_compact (const CreaseImage *image);
/* Row @y of a compact image, 3 * width bytes of RGB (no copy). */
const guint8 *crease_image_compact_row (const CreaseImage *image, int y);
/* Row @y of either kind as 3 * width bytes of 8-bit RGB (floats rounded and clamped; a
 * 1-channel image replicated to grey). */
void crease_image_get_row (const CreaseImage *image, int y, guint8 *out);
/* doc/algorithm.md §4 on the pixels of @box (inside @image) only: returns (transfer full) a float
 * image of @box's size holding Y (@full FALSE) or Y, U, V (@full TRUE), computed exactly
 * as crease_image_luma() and crease_image_rgb_to_yuv() compute them. Either kind. */
CreaseImage *crease_image_crop_yuv (const CreaseImage *image, const CreaseRect *box,
                                    gboolean full);
/* Rows [@y0, @y1) of crease_image_crop_yuv() into @out, of @box's size and of 3 channels
 * (Y, U, V) or 1 (Y): a crop in pieces on the pool. */
void crease_image_crop_yuv_rows (const CreaseImage *image, const CreaseRect *box, int y0,
                                 int y1, CreaseImage *out);
/* Returns (transfer full) a compact copy of the pixels of @box of the photo @image (either
 * kind; a float one must hold whole numbers in [0, 255], as a loaded photo does). */
CreaseImage *crease_image_crop_compact (const CreaseImage *image, const CreaseRect *box);
/* Returns (transfer full) a compact image of one colour, @rgb at every pixel. */
CreaseImage *crease_image_new_compact (int width, int height, const guint8 rgb[3]);
CreaseImage *crease_image_ref (CreaseImage *image);
void crease_image_unref (CreaseImage *image);
float *crease_image_plane (const CreaseImage *image, int channel);
gsize crease_image_n_pixels (const CreaseImage *image);

/* Loads any format gdk-pixbuf reads as 3-channel RGB (alpha dropped).
 * Fails with CREASE_ERROR_IO (missing/unreadable), CREASE_ERROR_FORMAT (corrupt or
 * truncated: a JPEG cut short is an error, not a grey bottom), CREASE_ERROR_TOO_LARGE
 * (over CREASE_MAX_PIXELS, said before any pixel is allocated). Messages name @path.
 * Returns (transfer full) or NULL. */
CreaseImage *crease_image_load (const char *path, GError **error);
/* The same, of a PNG or JPEG held in memory (the demo's embedded photos); @name is for
 * messages. */
CreaseImage *crease_image_load_data (const guint8 *data, gsize len, const char *name,
                                     GError **error);
/* The same two, kept compact (see CreaseImage): the very pixels, warning and errors of
 * crease_image_load() and crease_image_load_data() (both decode with gdk-pixbuf), in 3
 * bytes a pixel instead of 12. For the editor's photos. */
CreaseImage *crease_image_load_rgb8 (const char *path, GError **error);
CreaseImage *crease_image_load_data_rgb8 (const guint8 *data, gsize len, const char *name,
                                          GError **error);
/* The same, kept compact (8-bit RGB, see CreaseImage): for the photos of a synth, whose
 * float planes are made only inside the face box. A JPEG is decoded by libjpeg directly
 * (crease_photo_decode()), to the same pixels as gdk-pixbuf's. Returns (transfer full) or
 * NULL. */
CreaseImage *crease_image_load_compact (const char *path, GError **error);

/* A photo opened for decoding part of it: read and checked as crease_image_load_compact()
 * checks it (same errors), its upright size (after EXIF orientation) known. A JPEG is
 * decoded later, only in the box asked for; another format is decoded at opening. */
typedef struct _CreasePhoto CreasePhoto;

/* Returns (transfer full) or NULL. */
CreasePhoto *crease_photo_open (const char *path, GError **error);
/* The upright size. */
void crease_photo_size (const CreasePhoto *photo, int *width, int *height);
/* Returns (transfer full) the compact pixels of @box (NULL: all; inside the photo), the
 * same as crease_image_load_compact() then crease_image_crop_compact(). A JPEG's rows
 * below the box are not decoded, so a file cut there is not noticed (its end-of-image
 * marker is still required); only the box's columns are converted. Thread-safe: one
 * photo may be decoded in several boxes at once. */
CreaseImage *crease_photo_decode (const CreasePhoto *photo, const CreaseRect *box,
                                  GError **error);
void crease_photo_free (CreasePhoto *photo);

/* Fails with CREASE_ERROR_FORMAT, naming @name, when the data of a "png" or "jpeg"
 * (gdk-pixbuf's format names) is cut short: a PNG without IEND or whose IDAT data
 * inflates to fewer bytes than its rows, a JPEG without EOI or whose scan ends before the
 * last row. Other formats pass. */
gboolean crease_image_data_check (const char *format, const char *name, const guint8 *data,
                                  gsize len, GError **error);

/* Saves a 1- or 3-channel image as PNG or JPEG (chosen by the extension of @path),
 * values rounded to nearest and clamped to [0, 255]. Atomic: writes a temporary file
 * beside @path and renames it, so a failure leaves any old file untouched. */
gboolean crease_image_save (const CreaseImage *image, const char *path, GError **error);
/* FALSE with CREASE_ERROR_FORMAT when @path does not end in .png, .jpg or .jpeg (any
 * case); *@is_png (may be NULL) says which. For checking an output before any work. */
gboolean crease_image_check_save_name (const char *path, gboolean *is_png, GError **error);
/* The file crease_image_save () would write, in memory; @path chooses the format and is
 * named in messages. Returns (transfer full) or NULL. */
GBytes *crease_image_encode (const CreaseImage *image, const char *path, GError **error);
/* Saves @frame (either kind, RGB) with the float RGB @patch pasted at (@x, @y) over it,
 * as crease_image_save() does, row by row: no full-size copy of the frame is made for a
 * PNG (a JPEG is encoded from one 8-bit copy). @patch must lie inside @frame. */
gboolean crease_image_save_pasted (const CreaseImage *frame, const CreaseImage *patch,
                                   int x, int y, const char *path, GError **error);
/* The file crease_image_save_pasted() would write, in memory. Returns (transfer full). */
GBytes *crease_image_encode_pasted (const CreaseImage *frame, const CreaseImage *patch,
                                    int x, int y, const char *path, GError **error);

/* Whether the file at @path begins as a JPEG does (by its bytes, not its name). */
gboolean crease_image_file_is_jpeg (const char *path);
/* The JPEG of @frame with @patch pasted at (@x, @y), made from the file @target_path,
 * which @frame was loaded from (upright, after its EXIF orientation): every 8×8 block
 * outside the MCUs the patch changes keeps that file's coefficients bit for bit, the
 * changed ones are encoded again with its own quantisation tables, colour space and
 * subsampling; its markers (EXIF, ICC) are kept, a progressive file stays progressive.
 * Fails with CREASE_ERROR_UNSUPPORTED for a CMYK, YCCK or 12-bit JPEG, and with
 * CREASE_ERROR_FORMAT when the file is no longer @frame's size. Returns (transfer full)
 * or NULL. */
/* Before any work: FALSE, with the error crease_image_encode_pasted_jpeg() would give, when
 * @path is a JPEG and @target_path (may be NULL) a JPEG it cannot write from. */
gboolean crease_image_check_jpeg_from (const char *target_path, const char *path,
                                       GError **error);
GBytes *crease_image_encode_pasted_jpeg (const char *target_path, const CreaseImage *frame,
                                         const CreaseImage *patch, int x, int y,
                                         GError **error);

/* A PNG of a frame begun before the patch to paste into it is known (crease-png.c). */
typedef struct _CreasePngDraft CreasePngDraft;
/* Starts deflating the rows of @frame (RGB, either kind; kept by reference, unchanged
 * meanwhile) on a thread of its own, the farthest from rows [@y0, @y1) first (the face,
 * where the patch will go): crease_image_encode_pasted_drafted() takes over the bands it
 * finished and the patch leaves alone. */
CreasePngDraft *crease_png_draft_start (const CreaseImage *frame, int y0, int y1);
void crease_png_draft_free (CreasePngDraft *draft);
/* Waits until the draft has deflated every band it meant to (for tests). */
void crease_png_draft_wait (CreasePngDraft *draft);
/* How many bands the last encode took over from the draft. */
guint crease_png_draft_reused (const CreasePngDraft *draft);
/* crease_image_encode_pasted(), with the bands @draft (may be NULL) finished taken over
 * when it is a draft of @frame and @path a PNG. The bytes are the same either way. */
GBytes *crease_image_encode_pasted_drafted (const CreaseImage *frame, const CreaseImage *patch,
                                            int x, int y, const char *path,
                                            CreasePngDraft *draft, GError **error);
/* Returns (transfer full) a float copy of @frame with @patch pasted at (@x, @y); a
 * 1-channel @patch goes into a 1-channel image of @frame's size, 0 elsewhere. */
CreaseImage *crease_image_paste (const CreaseImage *frame, const CreaseImage *patch, int x,
                                 int y);

/* Returns (transfer full) packed 8-bit RGB (stride 3 * width), rounded and clamped; a
 * 1-channel image is replicated to grey. For GdkMemoryTexture (GDK_MEMORY_R8G8B8). */
GBytes *crease_image_to_rgb8 (const CreaseImage *image);

/* doc/algorithm.md §4: returns (transfer full) a 3-channel image of Y, U = B - Y, V = R - Y, with
 * Y = 0.299 R + 0.587 G + 0.114 B. */
CreaseImage *crease_image_rgb_to_yuv (const CreaseImage *rgb);
/* Returns (transfer full) only the Y plane of @rgb (1 channel). */
CreaseImage *crease_image_luma (const CreaseImage *rgb);
/* doc/algorithm.md §4: rebuilds RGB from @y (1 channel) and the U, V planes (channels 1, 2) of
 * @yuv, rounded to nearest and clamped to [0, 255]. Sizes must match. Returns (transfer full). */
CreaseImage *crease_image_yuv_to_rgb (const CreaseImage *y, const CreaseImage *yuv);
/* crease_image_yuv_to_rgb() of @yuv's own Y, written into @rgb (3 channels, the same size)
 * whole: no new image and no copy of the Y plane. */
void crease_image_yuv_own_to_rgb_into (const CreaseImage *yuv, CreaseImage *rgb);
/* The same conversion written into @rgb at the @n_pixels linear pixel indices
 * @pixels only; elsewhere @rgb is left as it is. */
void crease_image_yuv_to_rgb_at (const CreaseImage *y, const CreaseImage *yuv,
                                 const guint32 *pixels, gsize n_pixels, CreaseImage *rgb);
/* With @keep_chroma FALSE as above. With TRUE (beyond the paper, doc/algorithm.md §4):
 * the colour of @yuv (its own Y in channel 0) brought to luma @y keeping its
 * chromaticity, RGB scaled by y / Y_yuv; below Y_yuv = 8 it blends into the luma-only
 * rule (defined at 0), and a channel that would pass 255 is moved towards grey just
 * enough to keep Y. Where @y equals Y_yuv both give the same bytes. */
CreaseImage *crease_image_yuv_to_rgb_full (const CreaseImage *y, const CreaseImage *yuv,
                                           gboolean keep_chroma);
void crease_image_yuv_to_rgb_full_at (const CreaseImage *y, const CreaseImage *yuv,
                                      const guint32 *pixels, gsize n_pixels,
                                      gboolean keep_chroma, CreaseImage *rgb);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseImage, crease_image_unref)
G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreasePhoto, crease_photo_free)
G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreasePngDraft, crease_png_draft_free)

G_END_DECLS
