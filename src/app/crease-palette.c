/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Colours of regions and parts, region overlays and heat maps as textures. */
#include "config.h"

#include <math.h>

#include "crease-palette.h"

static const guint8 region_rgb[8][3] = {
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
crease_part_color (CreasePart part, GdkRGBA *color)
{
  const guint8 *c = part_rgb[part < CREASE_N_PARTS ? part : 0];

  *color = (GdkRGBA) { c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1.f };
}

GdkTexture *
crease_texture_from_image (const CreaseImage *image)
{
  g_autoptr (GBytes) bytes = NULL;

  g_return_val_if_fail (image != NULL, NULL);

  bytes = crease_image_to_rgb8 (image);
  return gdk_memory_texture_new (image->width, image->height, GDK_MEMORY_R8G8B8, bytes,
                                 (gsize) 3 * image->width);
}

void
crease_labels_to_rgba (const CreaseLabels *labels, guint8 *rgba, int x, int y, int width,
                       int height)
{
  for (int j = y; j < y + height; j++)
    for (int i = x; i < x + width; i++)
      {
        guint8 v = labels->data[(gsize) j * labels->width + i];
        guint8 *out = rgba + ((gsize) j * labels->width + i) * 4;

        if (v == 0)
          {
            out[0] = out[1] = out[2] = out[3] = 0;
            continue;
          }
        out[0] = region_rgb[(v - 1) % 8][0];
        out[1] = region_rgb[(v - 1) % 8][1];
        out[2] = region_rgb[(v - 1) % 8][2];
        out[3] = 255;
      }
}

GdkTexture *
crease_texture_from_labels (const CreaseLabels *labels)
{
  gsize size;
  guint8 *rgba;
  g_autoptr (GBytes) bytes = NULL;

  g_return_val_if_fail (labels != NULL, NULL);

  size = (gsize) labels->width * labels->height * 4;
  rgba = g_malloc (size);
  crease_labels_to_rgba (labels, rgba, 0, 0, labels->width, labels->height);
  bytes = g_bytes_new_take (rgba, size);
  return gdk_memory_texture_new (labels->width, labels->height, GDK_MEMORY_R8G8B8A8, bytes,
                                 (gsize) 4 * labels->width);
}

double
crease_heat_scale (const CreaseImage *plane)
{
  guint hist[256] = { 0 };
  gsize n = crease_image_n_pixels (plane), seen = 0;

  /* |D| is at most 255: a histogram of whole grey levels is exact enough. */
  for (gsize i = 0; i < n; i++)
    hist[MIN ((int) fabsf (plane->data[i]), 255)]++;
  for (int v = 0; v < 256; v++)
    {
      seen += hist[v];
      if (seen >= 0.99 * n)
        return MAX (v + 1, 1);
    }
  return 255;
}

GdkTexture *
crease_texture_heat (const CreaseImage *plane, double scale)
{
  gsize n = crease_image_n_pixels (plane);
  guint8 *rgb = g_malloc (n * 3);
  g_autoptr (GBytes) bytes = NULL;

  for (gsize i = 0; i < n; i++)
    {
      double t = CLAMP (plane->data[i] / scale, -1.0, 1.0);
      guint8 fade = (guint8) lround (255 * (1 - fabs (t)));

      rgb[3 * i] = t > 0 ? 255 : fade;
      rgb[3 * i + 1] = fade;
      rgb[3 * i + 2] = t < 0 ? 255 : fade;
    }
  bytes = g_bytes_new_take (rgb, n * 3);
  return gdk_memory_texture_new (plane->width, plane->height, GDK_MEMORY_R8G8B8, bytes,
                                 (gsize) 3 * plane->width);
}
