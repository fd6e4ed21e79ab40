/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Export: result image, JSON report, and the Fig. 7-style comparison sheet (cairo + pango). */
#include "config.h"

#include <glib/gi18n.h>
#include <math.h>
#include <pango/pangocairo.h>

#include "crease-error.h"
#include "crease-export.h"
#include "crease-palette.h"
#include "crease-report.h"

#define MARGIN 16
#define TITLE_HEIGHT 40
#define CAPTION_HEIGHT 48

static int
panel_height (int width, int height)
{
  return MAX (1, (int) lround ((double) CREASE_SHEET_PANEL_WIDTH * height / MAX (width, 1)));
}

void
crease_export_sheet_size (int width, int height, int *sheet_width, int *sheet_height)
{
  int ph = panel_height (width, height);

  *sheet_width = 3 * CREASE_SHEET_PANEL_WIDTH + 4 * MARGIN;
  *sheet_height = TITLE_HEIGHT + 2 * (ph + CAPTION_HEIGHT) + 3 * MARGIN;
}

void
crease_export_sheet_panel (int width, int height, int index, cairo_rectangle_int_t *rect)
{
  int ph = panel_height (width, height);
  int row = index / 3, col = index % 3;

  rect->x = MARGIN + col * (CREASE_SHEET_PANEL_WIDTH + MARGIN);
  rect->y = TITLE_HEIGHT + MARGIN + row * (ph + CAPTION_HEIGHT + MARGIN);
  rect->width = CREASE_SHEET_PANEL_WIDTH;
  rect->height = ph;
}

static guint8
to_byte (float v)
{
  return (guint8) CLAMP (lroundf (v), 0, 255);
}

/* An RGB image (or a 1-channel one, as grey) as an opaque ARGB32 surface. */
static cairo_surface_t *
surface_from_image (const CreaseImage *image)
{
  cairo_surface_t *s = cairo_image_surface_create (CAIRO_FORMAT_RGB24, image->width, image->height);
  int stride = cairo_image_surface_get_stride (s);
  guint8 *data = cairo_image_surface_get_data (s);
  const float *r = crease_image_plane (image, 0);
  const float *g = crease_image_plane (image, image->channels == 3 ? 1 : 0);
  const float *b = crease_image_plane (image, image->channels == 3 ? 2 : 0);

  cairo_surface_flush (s);
  for (int y = 0; y < image->height; y++)
    {
      guint32 *row = (guint32 *) (data + (gsize) y * stride);

      for (int x = 0; x < image->width; x++)
        {
          gsize i = (gsize) y * image->width + x;

          row[x] = 0xff000000u | (guint32) to_byte (r[i]) << 16
                   | (guint32) to_byte (g[i]) << 8 | to_byte (b[i]);
        }
    }
  cairo_surface_mark_dirty (s);
  return s;
}

/* Draws @image fitted (aspect kept, centred) into @rect. */
static void
draw_panel (cairo_t *cr, cairo_surface_t *image, const cairo_rectangle_int_t *rect)
{
  int w = cairo_image_surface_get_width (image), h = cairo_image_surface_get_height (image);
  double scale = MIN ((double) rect->width / w, (double) rect->height / h);
  double ox = rect->x + (rect->width - w * scale) / 2, oy = rect->y + (rect->height - h * scale) / 2;

  cairo_save (cr);
  cairo_rectangle (cr, rect->x, rect->y, rect->width, rect->height);
  cairo_set_source_rgb (cr, 0.2, 0.2, 0.2);
  cairo_fill (cr);
  cairo_translate (cr, ox, oy);
  cairo_scale (cr, scale, scale);
  cairo_set_source_surface (cr, image, 0, 0);
  cairo_pattern_set_filter (cairo_get_source (cr), CAIRO_FILTER_GOOD);
  cairo_paint (cr);
  cairo_restore (cr);
  cairo_surface_destroy (image);
}

static void
draw_text (cairo_t *cr, const char *markup, int x, int y, int width, const char *font)
{
  PangoLayout *layout = pango_cairo_create_layout (cr);
  PangoFontDescription *desc = pango_font_description_from_string (font);

  pango_layout_set_font_description (layout, desc);
  pango_layout_set_width (layout, width * PANGO_SCALE);
  pango_layout_set_alignment (layout, PANGO_ALIGN_CENTER);
  pango_layout_set_wrap (layout, PANGO_WRAP_WORD_CHAR);
  pango_layout_set_markup (layout, markup, -1);
  cairo_set_source_rgb (cr, 0, 0, 0);
  cairo_move_to (cr, x, y);
  pango_cairo_show_layout (cr, layout);
  pango_font_description_free (desc);
  g_object_unref (layout);
}

static char *
cord_caption (const char *title, const CreaseCord *cord, const CreaseCord *cord0)
{
  g_autofree char *t = g_markup_escape_text (title, -1);

  if (cord == NULL)
    return g_steal_pointer (&t);
  /* Translators: the figures under a panel of the comparison sheet. */
  return g_strdup_printf (_("<b>%s</b>\nCorD %.4f   CorD₀ %.4f"), t, cord->overall, cord0->overall);
}

static void
caption (cairo_t *cr, const cairo_rectangle_int_t *rect, char *markup)
{
  draw_text (cr, markup, rect->x, rect->y + rect->height + 4, rect->width, "Sans 11");
  g_free (markup);
}

cairo_surface_t *
crease_export_sheet_render (const CreaseImage *se, const CreaseResult *result, GError **error)
{
  cairo_surface_t *sheet;
  cairo_t *cr;
  cairo_rectangle_int_t rect[CREASE_SHEET_N_PANELS];
  int sw, sh;
  double scale;
  g_autofree char *title = NULL;

  g_return_val_if_fail (result != NULL, NULL);

  if (se == NULL || result->dawf == NULL || result->eri == NULL || result->d_src == NULL
      || result->d_syn_dawf == NULL || result->d_syn_eri == NULL)
    {
      g_set_error_literal (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                           _("The comparison sheet needs a complete result with DaWF, ERI "
                             "and their difference maps: wait for the result to finish"));
      return NULL;
    }
  crease_export_sheet_size (result->width, result->height, &sw, &sh);
  for (int i = 0; i < CREASE_SHEET_N_PANELS; i++)
    crease_export_sheet_panel (result->width, result->height, i, &rect[i]);
  sheet = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, sw, sh);
  cr = cairo_create (sheet);
  cairo_set_source_rgb (cr, 1, 1, 1);
  cairo_paint (cr);

  title = g_strdup_printf (_("<b>Crease</b>: DaWF and ERI on a %d×%d target"),
                           result->width, result->height);
  draw_text (cr, title, MARGIN, MARGIN / 2, sw - 2 * MARGIN, "Sans 14");

  /* One scale for all three maps: the synthesised ones compare with the source's. */
  scale = crease_heat_scale (result->d_src);
  draw_panel (cr, surface_from_image (se), &rect[0]);
  draw_panel (cr, surface_from_image (result->dawf), &rect[1]);
  draw_panel (cr, surface_from_image (result->eri), &rect[2]);
  draw_panel (cr, crease_surface_heat (result->d_src, scale), &rect[3]);
  draw_panel (cr, crease_surface_heat (result->d_syn_dawf, scale), &rect[4]);
  draw_panel (cr, crease_surface_heat (result->d_syn_eri, scale), &rect[5]);

  caption (cr, &rect[0], cord_caption (_("Source expression"), NULL, NULL));
  caption (cr, &rect[1], cord_caption (_("DaWF"), &result->cord_dawf, &result->cord0_dawf));
  caption (cr, &rect[2], cord_caption (_("ERI"), &result->cord_eri, &result->cord0_eri));
  caption (cr, &rect[3], g_strdup_printf (_("<b>D_src</b>\nheat scale ±%.0f grey levels"), scale));
  caption (cr, &rect[4], cord_caption (_("D_syn (DaWF)"), &result->cord_dawf, &result->cord0_dawf));
  caption (cr, &rect[5], cord_caption (_("D_syn (ERI)"), &result->cord_eri, &result->cord0_eri));

  cairo_destroy (cr);
  cairo_surface_flush (sheet);
  return sheet;
}

static cairo_status_t
append_bytes (void *closure, const unsigned char *data, unsigned int length)
{
  g_byte_array_append (closure, data, length);
  return CAIRO_STATUS_SUCCESS;
}

gboolean
crease_export_sheet (const CreaseImage *se, const CreaseResult *result, const char *path,
                     GError **error)
{
  cairo_surface_t *sheet = crease_export_sheet_render (se, result, error);
  g_autoptr (GByteArray) png = NULL;
  g_autoptr (GError) local = NULL;
  cairo_status_t status;

  if (sheet == NULL)
    return FALSE;
  png = g_byte_array_new ();
  status = cairo_surface_write_to_png_stream (sheet, append_bytes, png);
  cairo_surface_destroy (sheet);
  if (status != CAIRO_STATUS_SUCCESS)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, _("Cannot make the sheet %s: %s"),
                   path, cairo_status_to_string (status));
      return FALSE;
    }
  /* g_file_set_contents writes a temporary file and renames it over @path. */
  if (!g_file_set_contents (path, (const char *) png->data, png->len, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s: %s"), path,
                   local->message);
      return FALSE;
    }
  return TRUE;
}

static const CreaseImage *
method_image (const CreaseResult *result, CreaseMethods method)
{
  switch (method)
    {
    case CREASE_METHOD_DAWF:
      return result->dawf;
    case CREASE_METHOD_ERI:
      return result->eri;
    case CREASE_METHOD_WARP:
      return result->warp;
    default:
      return NULL;
    }
}

gboolean
crease_export_result (const CreaseResult *result, CreaseMethods method, const char *path,
                      GError **error)
{
  const CreaseImage *image;
  g_autofree char *lower = g_ascii_strdown (path, -1);

  g_return_val_if_fail (result != NULL && path != NULL, FALSE);

  image = method_image (result, method);
  if (image == NULL)
    {
      g_set_error_literal (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                           _("There is no such result yet: wait for the result to finish"));
      return FALSE;
    }
  if (!g_str_has_suffix (lower, ".png") && !g_str_has_suffix (lower, ".jpg")
      && !g_str_has_suffix (lower, ".jpeg"))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_UNSUPPORTED,
                   _("Cannot save %s: the name must end in .png, .jpg or .jpeg"), path);
      return FALSE;
    }
  return crease_image_save (image, path, error);
}

gboolean
crease_export_report (const CreaseResult *result, CreaseMethods method, const char *path,
                      GError **error)
{
  g_autofree char *json = NULL;
  g_autoptr (GError) local = NULL;

  g_return_val_if_fail (result != NULL && path != NULL, FALSE);

  json = crease_report_to_json (result, method);
  if (!g_file_set_contents (path, json, -1, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s: %s"), path,
                   local->message);
      return FALSE;
    }
  return TRUE;
}
