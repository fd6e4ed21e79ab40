/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Fuzz harness: the photo loader (gdk-pixbuf behind Crease's own checks). */
#include "config.h"

#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-image.h"
#include "fuzz-common.h"

/* Larger images are legal but only slow the fuzzer down. */
#define FUZZ_MAX_PIXELS (1 << 22)

/* Also used by fuzz-labels.c: the image's header size, or 0 when none is readable. */
gboolean fuzz_small_enough (const char *path);

gboolean
fuzz_small_enough (const char *path)
{
  int w = 0, h = 0;

  if (gdk_pixbuf_get_file_info (path, &w, &h) == NULL)
    return TRUE;   /* the loader refuses it at once */
  return (gint64) w * h <= FUZZ_MAX_PIXELS;
}

#ifndef FUZZ_LABELS
int
LLVMFuzzerTestOneInput (const uint8_t *data, size_t size)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseImage) image = NULL;
  const char *path = fuzz_write_scratch (".img", data, size);

  if (!fuzz_small_enough (path))
    return 0;
  image = crease_image_load (path, &error);
  if (image == NULL)
    {
      g_assert (error != NULL && error->message[0] != '\0');
      return 0;
    }
  g_assert (image->width > 0 && image->height > 0 && image->channels == 3);
  for (gsize i = 0; i < crease_image_n_pixels (image) * 3; i++)
    g_assert (image->data[i] >= 0 && image->data[i] <= 255);
  return 0;
}
#endif
