/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Loading photos from files or memory: the checks before decoding, then gdk-pixbuf. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <glib/gstdio.h>
#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-error.h"
#include "crease-file.h"
#include "crease-image.h"
#include "crease-image-private.h"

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

void
crease_image_file_clear (CreaseImageFile *file)
{
  g_clear_pointer (&file->contents, g_free);
  g_clear_pointer (&file->format, g_free);
  g_clear_pointer (&file->name, g_free);
}

/* The format of the file open on @fd from its first bytes: "png" or "jpeg", the only
 * two whose every byte Crease checks (cut short, memory, scans); any other gdk-pixbuf
 * reads is refused by name. Fills @file's format and size from the header. */
static gboolean
read_header (int fd, const GStatBuf *st, CreaseImageFile *file, GError **error)
{
  guint8 head[4096];
  gssize n;
  const char *other = NULL;

  do
    n = pread (fd, head, sizeof head, 0);
  while (n < 0 && errno == EINTR);
  if (n < 0)
    {
      int saved = errno;

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot read image %s: %s"),
                   file->name, g_strerror (saved));
      return FALSE;
    }
  file->format = g_strdup (crease_image_sniff (head, n, &other));
  if (file->format == NULL && other != NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("%s is %s: save it as PNG or JPEG"), file->name, other);
      return FALSE;
    }
  if (file->format == NULL
      || !crease_image_header_size (fd, st->st_size, file->format, head, n, &file->width,
                                    &file->height))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("%s is not an image this program can read (or its header is damaged): "
                   "save it as PNG or JPEG"), file->name);
      return FALSE;
    }
  return TRUE;
}

static gboolean
check_pixels (const CreaseImageFile *file, GError **error)
{
  int width = file->width, height = file->height;

  if ((gint64) width * height <= CREASE_MAX_PIXELS)
    return TRUE;
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_TOO_LARGE,
               _("%s is %d × %d pixels (%.4g megapixels), over the limit of %.0f "
               "megapixels: scale it down first"), file->name, width, height,
               (double) width * height / 1e6, CREASE_MAX_PIXELS / 1e6);
  return FALSE;
}

gboolean
crease_image_file_read (const char *path, gboolean check_memory, CreaseImageFile *file,
                        GError **error)
{
  GStatBuf st;
  gboolean ok;
  int fd;

  memset (file, 0, sizeof *file);
  file->name = g_filename_display_name (path);
  /* Opened once: a FIFO, device or directory is refused before anything reads it, and
   * what was checked is what is read. */
  fd = crease_file_open (path, "image", &st, error);
  if (fd < 0)
    return FALSE;
  /* The whole file is read only after its header passed, so that a huge file that is
   * no image is never read. The limit is generous: a 100-megapixel PNG of noise is
   * about 300 MB. */
  ok = read_header (fd, &st, file, error) && check_pixels (file, error)
       && (!check_memory || crease_image_file_check_memory (file, file->width, file->height,
                                                            error))
       && crease_file_read_fd (fd, &st, path, "image", 1u << 30, &file->contents, &file->len,
                               error);
  g_close (fd, NULL);
  if (ok && strcmp (file->format, "jpeg") == 0)
    ok = crease_jpeg_check_scans (file->name, (const guint8 *) file->contents, file->len,
                                  error);
  return ok;
}

gboolean
crease_image_file_check_memory (const CreaseImageFile *file, int width, int height,
                                GError **error)
{
  /* The decoded pixbuf (up to 4 bytes a pixel) and the float image (12) beside it. */
  g_autofree char *what = g_strdup_printf ("Decoding %s (%d × %d pixels)", file->name, width,
                                           height);

  return crease_memory_check ((double) width * height * 16, what, error);
}

GdkPixbuf *
crease_image_file_decode (const CreaseImageFile *file, gboolean *is_png, char **warning,
                          GError **error)
{
  g_autoptr (GdkPixbufLoader) loader = NULL;
  g_autoptr (GError) local = NULL;
  GdkPixbuf *pixbuf;
  const char *name = file->name;

  if (!crease_image_data_check_noting (file->format, name, (const guint8 *) file->contents,
                                       file->len, warning, error))
    return NULL;
  loader = gdk_pixbuf_loader_new_with_type (file->format, NULL);
  if (loader == NULL ||
      !gdk_pixbuf_loader_write (loader, (const guchar *) file->contents, file->len, &local) ||
      !gdk_pixbuf_loader_close (loader, &local) ||
      gdk_pixbuf_loader_get_pixbuf (loader) == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("%s is corrupt (%s): re-export or re-download it"), name,
                   local ? local->message : "the decoder gave no image");
      return NULL;
    }
  pixbuf = gdk_pixbuf_loader_get_pixbuf (loader);
  if (gdk_pixbuf_get_bits_per_sample (pixbuf) != 8 ||
      gdk_pixbuf_get_colorspace (pixbuf) != GDK_COLORSPACE_RGB)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("%s decodes to an unsupported pixel layout: save it as 8-bit RGB"), name);
      return NULL;
    }
  if (is_png != NULL)
    *is_png = g_strcmp0 (file->format, "png") == 0;
  /* The paper is silent on EXIF orientation; we apply it, as every viewer does, so that the
   * landmarks a user places are on the upright face. */
  return gdk_pixbuf_apply_embedded_orientation (pixbuf);
}

GdkPixbuf *
crease_image_load_pixbuf (const char *path, gboolean *is_png, char **warning, GError **error)
{
  CreaseImageFile file;
  GdkPixbuf *pixbuf = NULL;

  if (crease_image_file_read (path, TRUE, &file, error))
    pixbuf = crease_image_file_decode (&file, is_png, warning, error);
  crease_image_file_clear (&file);
  return pixbuf;
}

/* The RGB of @pixbuf as a float image; NULL (and @error names @name) without the memory. */
static CreaseImage *
image_from_pixbuf (GdkPixbuf *pixbuf, const char *name, GError **error)
{
  CreaseImage *image;
  const guint8 *pixels;
  float *r, *g, *b;
  int width, height, stride, nc;

  width = gdk_pixbuf_get_width (pixbuf);
  height = gdk_pixbuf_get_height (pixbuf);
  stride = gdk_pixbuf_get_rowstride (pixbuf);
  nc = gdk_pixbuf_get_n_channels (pixbuf);
  pixels = gdk_pixbuf_read_pixels (pixbuf);
  image = image_try_new (width, height, 3);
  if (image == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Not enough memory to hold %s (%d × %d pixels)"), name, width, height);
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

/* The image of @pixbuf, float or (@compact) 8-bit, with @warning (taken). */
static CreaseImage *
image_of (GdkPixbuf *pixbuf, const char *name, char *warning, gboolean compact,
          GError **error)
{
  CreaseImage *image;

  if (!compact)
    image = image_from_pixbuf (pixbuf, name, error);
  else if ((image = crease_image_compact_from_pixbuf (g_object_ref (pixbuf))) == NULL)
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                 _("Not enough memory to hold %s (%d × %d pixels)"), name,
                 gdk_pixbuf_get_width (pixbuf), gdk_pixbuf_get_height (pixbuf));
  if (image != NULL)
    image->warning = g_steal_pointer (&warning);
  g_free (warning);
  return image;
}

static CreaseImage *
load_file (const char *path, gboolean compact, GError **error)
{
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  g_autofree char *name = NULL;
  char *warning = NULL;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  pixbuf = crease_image_load_pixbuf (path, NULL, &warning, error);
  if (pixbuf == NULL)
    return NULL;
  name = g_filename_display_name (path);
  return image_of (pixbuf, name, warning, compact, error);
}

CreaseImage *
crease_image_load (const char *path, GError **error)
{
  return load_file (path, FALSE, error);
}

CreaseImage *
crease_image_load_rgb8 (const char *path, GError **error)
{
  return load_file (path, TRUE, error);
}

void
crease_image_file_from_data (const guint8 *data, gsize len, const char *name,
                             CreaseImageFile *file)
{
  memset (file, 0, sizeof *file);
  file->contents = g_memdup2 (data, len);
  file->len = len;
  file->name = g_strdup (name);
  file->format = g_strdup (len >= 2 && data[0] == 0xff && data[1] == 0xd8 ? "jpeg" : "png");
}

static CreaseImage *
load_data (const guint8 *data, gsize len, const char *name, gboolean compact, GError **error)
{
  CreaseImageFile file;
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  char *warning = NULL;

  g_return_val_if_fail (data != NULL && name != NULL, NULL);
  crease_image_file_from_data (data, len, name, &file);
  pixbuf = crease_image_file_decode (&file, NULL, &warning, error);
  crease_image_file_clear (&file);
  if (pixbuf == NULL)
    {
      g_free (warning);
      return NULL;
    }
  return image_of (pixbuf, name, warning, compact, error);
}

CreaseImage *
crease_image_load_data (const guint8 *data, gsize len, const char *name, GError **error)
{
  return load_data (data, len, name, FALSE, error);
}

CreaseImage *
crease_image_load_data_rgb8 (const guint8 *data, gsize len, const char *name,
                             GError **error)
{
  return load_data (data, len, name, TRUE, error);
}
