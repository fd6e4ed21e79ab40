/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the editor's export: comparison sheet (size, every panel drawn with its own
 * content, atomic write), result image, JSON report. No display needed. */
#include "config.h"

#include <math.h>
#include <string.h>

#include <gdk-pixbuf/gdk-pixbuf.h>
#include <glib/gstdio.h>
#include <json-glib/json-glib.h>

#include "crease-error.h"
#include "crease-export.h"
#include "test-util.h"

#define W 120
#define H 90

static CreaseImage *
flat_rgb (int width, int height, float r, float g, float b)
{
  CreaseImage *image = crease_image_new (width, height, 3);
  gsize n = crease_image_n_pixels (image);

  for (gsize i = 0; i < n; i++)
    {
      image->data[i] = r;
      image->data[n + i] = g;
      image->data[2 * n + i] = b;
    }
  return image;
}

static CreaseImage *
flat_plane (float v)
{
  CreaseImage *image = crease_image_new (W, H, 1);

  for (gsize i = 0; i < crease_image_n_pixels (image); i++)
    image->data[i] = v;
  return image;
}

/* A result whose six panels are told apart by colour: DaWF red, ERI green, D_src
 * positive (red heat), D_syn DaWF negative (blue heat), D_syn ERI zero (white). */
static CreaseResult *
make_result (void)
{
  CreaseResult *result = g_new0 (CreaseResult, 1);

  result->width = W;
  result->height = H;
  result->methods = CREASE_METHOD_DAWF | CREASE_METHOD_ERI | CREASE_METHOD_WARP;
  result->warp = flat_rgb (W, H, 90, 90, 90);
  result->dawf = flat_rgb (W, H, 250, 0, 0);
  result->eri = flat_rgb (W, H, 0, 250, 0);
  result->d_src = flat_plane (40);
  result->d_syn_dawf = flat_plane (-40);
  result->d_syn_eri = flat_plane (0);
  result->cord_dawf.overall = 0.8125;
  result->cord0_dawf.overall = 0.5;
  result->cord_eri.overall = 0.25;
  result->cord0_eri.overall = 0.125;
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    {
      result->cord_dawf.region[r] = result->cord_eri.region[r] = NAN;
      result->cord0_dawf.region[r] = result->cord0_eri.region[r] = NAN;
      result->lambda[r] = 1;
    }
  result->timings = g_array_new (FALSE, TRUE, sizeof (CreaseTiming));
  result->warnings = g_ptr_array_new_with_free_func (g_free);
  return result;
}

static void
pixel_at (cairo_surface_t *s, int x, int y, int *r, int *g, int *b)
{
  const guint8 *data = cairo_image_surface_get_data (s);
  guint32 p = *(const guint32 *) (data + (gsize) y * cairo_image_surface_get_stride (s) + 4 * x);

  *r = (p >> 16) & 0xff;
  *g = (p >> 8) & 0xff;
  *b = p & 0xff;
}

static void
assert_centre (cairo_surface_t *s, const cairo_rectangle_int_t *rect, int r, int g, int b)
{
  int pr, pg, pb;

  pixel_at (s, rect->x + rect->width / 2, rect->y + rect->height / 2, &pr, &pg, &pb);
  g_assert_cmpint (ABS (pr - r), <=, 3);
  g_assert_cmpint (ABS (pg - g), <=, 3);
  g_assert_cmpint (ABS (pb - b), <=, 3);
}

/* Some pixel of the caption strip under @rect is dark: text was drawn there. */
static gboolean
has_text_below (cairo_surface_t *s, const cairo_rectangle_int_t *rect)
{
  for (int y = rect->y + rect->height + 2; y < rect->y + rect->height + 40; y++)
    for (int x = rect->x; x < rect->x + rect->width; x++)
      {
        int r, g, b;

        pixel_at (s, x, y, &r, &g, &b);
        if (r + g + b < 200)
          return TRUE;
      }
  return FALSE;
}

static void
test_sheet_layout (void)
{
  g_autoptr (CreaseResult) result = make_result ();
  g_autoptr (CreaseImage) se = flat_rgb (60, 80, 0, 0, 250);   /* another size, blue */
  g_autoptr (GError) error = NULL;
  cairo_surface_t *sheet;
  cairo_rectangle_int_t rect[CREASE_SHEET_N_PANELS];
  int sw, sh;
  /* White at 0; the heat map at +40 / -40 on the scale of D_src (P99 of 40 -> 41). */
  int fade = (int) lround (255 * (1 - 40.0 / 41.0));

  sheet = crease_export_sheet_render (se, result, &error);
  g_assert_no_error (error);
  g_assert_nonnull (sheet);
  crease_export_sheet_size (W, H, &sw, &sh);
  g_assert_cmpint (cairo_image_surface_get_width (sheet), ==, sw);
  g_assert_cmpint (cairo_image_surface_get_height (sheet), ==, sh);
  /* Three panels of the fixed width and the result's aspect, two rows. */
  g_assert_cmpint (sw, >=, 3 * CREASE_SHEET_PANEL_WIDTH);
  for (int i = 0; i < CREASE_SHEET_N_PANELS; i++)
    {
      crease_export_sheet_panel (W, H, i, &rect[i]);
      g_assert_cmpint (rect[i].width, ==, CREASE_SHEET_PANEL_WIDTH);
      g_assert_cmpint (rect[i].height, ==, CREASE_SHEET_PANEL_WIDTH * H / W);
      g_assert_cmpint (rect[i].x + rect[i].width, <=, sw);
      g_assert_cmpint (rect[i].y + rect[i].height, <, sh);
      g_assert_true (has_text_below (sheet, &rect[i]));
      if (i > 0 && i % 3 != 0)
        g_assert_cmpint (rect[i].x, >=, rect[i - 1].x + rect[i - 1].width);
    }
  g_assert_cmpint (rect[3].y, >=, rect[0].y + rect[0].height);
  assert_centre (sheet, &rect[0], 0, 0, 250);
  assert_centre (sheet, &rect[1], 250, 0, 0);
  assert_centre (sheet, &rect[2], 0, 250, 0);
  assert_centre (sheet, &rect[3], 255, fade, fade);
  assert_centre (sheet, &rect[4], fade, fade, 255);
  assert_centre (sheet, &rect[5], 255, 255, 255);
  cairo_surface_destroy (sheet);
}

static void
test_sheet_needs_complete_result (void)
{
  g_autoptr (CreaseResult) result = make_result ();
  g_autoptr (CreaseImage) se = flat_rgb (W, H, 0, 0, 250);
  g_autoptr (GError) error = NULL;

  /* A drag preview computes only the method on screen. */
  g_clear_pointer (&result->eri, crease_image_unref);
  g_assert_null (crease_export_sheet_render (se, result, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FAILED);
}

static int
count_entries (const char *dir)
{
  g_autoptr (GDir) d = g_dir_open (dir, 0, NULL);
  int n = 0;

  while (d && g_dir_read_name (d))
    n++;
  return n;
}

static void
test_sheet_written_atomically (void)
{
  g_autoptr (CreaseResult) result = make_result ();
  g_autoptr (CreaseImage) se = flat_rgb (W, H, 0, 0, 250);
  g_autoptr (GError) error = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-export-XXXXXX", NULL);
  g_autofree char *path = g_build_filename (dir, "sheet.png", NULL);
  g_autofree char *blocked = g_build_filename (dir, "blocked.png", NULL);
  g_autofree char *inside = g_build_filename (blocked, "keep", NULL);
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  int sw, sh;

  /* Over an old file: replaced whole, no temporary file left beside it. */
  g_assert_true (g_file_set_contents (path, "old", -1, NULL));
  g_assert_true (crease_export_sheet (se, result, path, &error));
  g_assert_no_error (error);
  g_assert_cmpint (count_entries (dir), ==, 1);
  pixbuf = gdk_pixbuf_new_from_file (path, &error);
  g_assert_no_error (error);
  crease_export_sheet_size (W, H, &sw, &sh);
  g_assert_cmpint (gdk_pixbuf_get_width (pixbuf), ==, sw);
  g_assert_cmpint (gdk_pixbuf_get_height (pixbuf), ==, sh);

  /* A failed write (the name is a non-empty folder) names the file and leaves what was
   * there, and no temporary file. */
  g_assert_cmpint (g_mkdir (blocked, 0755), ==, 0);
  g_assert_true (g_file_set_contents (inside, "x", -1, NULL));
  g_assert_false (crease_export_sheet (se, result, blocked, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (error->message, blocked));
  g_assert_true (g_file_test (inside, G_FILE_TEST_IS_REGULAR));
  g_assert_cmpint (count_entries (dir), ==, 2);

  g_unlink (inside);
  g_rmdir (blocked);
  g_unlink (path);
  g_rmdir (dir);
}

static void
test_result_and_report (void)
{
  g_autoptr (CreaseResult) result = make_result ();
  g_autoptr (GError) error = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-export-XXXXXX", NULL);
  g_autofree char *png = g_build_filename (dir, "r.png", NULL);
  g_autofree char *jpg = g_build_filename (dir, "r.JPG", NULL);
  g_autofree char *txt = g_build_filename (dir, "r.tiff", NULL);
  g_autofree char *json = g_build_filename (dir, "r.json", NULL);
  g_autoptr (CreaseImage) back = NULL, back_jpg = NULL;
  g_autoptr (JsonParser) parser = json_parser_new ();
  JsonObject *root;

  g_assert_true (crease_export_result (result, CREASE_METHOD_ERI, png, &error));
  g_assert_no_error (error);
  back = crease_image_load (png, &error);
  g_assert_no_error (error);
  g_assert_cmpint (back->width, ==, W);
  g_assert_cmpmem (back->data, sizeof (float) * 3 * W * H, result->eri->data, sizeof (float) * 3 * W * H);
  g_assert_true (crease_export_result (result, CREASE_METHOD_DAWF, jpg, &error));
  back_jpg = crease_image_load (jpg, &error);
  g_assert_no_error (error);
  g_assert_cmpfloat (fabs (back_jpg->data[0] - 250), <, 8);
  g_assert_false (crease_export_result (result, CREASE_METHOD_DAWF, txt, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_UNSUPPORTED);
  g_assert_false (g_file_test (txt, G_FILE_TEST_EXISTS));
  g_clear_error (&error);

  g_assert_true (crease_export_report (result, CREASE_METHOD_DAWF, json, &error));
  assert_strict_json_file (json);
  g_assert_no_error (error);
  g_assert_true (json_parser_load_from_file (parser, json, &error));
  root = json_node_get_object (json_parser_get_root (parser));
  g_assert_cmpstr (json_object_get_string_member (root, "method"), ==, "dawf");
  g_assert_cmpfloat (json_object_get_double_member (json_object_get_object_member (root, "cord"),
                                                    "overall"), ==, 0.8125);
  g_unlink (png);
  g_unlink (jpg);
  g_unlink (json);
  g_rmdir (dir);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/export/sheet-layout", test_sheet_layout);
  g_test_add_func ("/export/sheet-needs-complete-result", test_sheet_needs_complete_result);
  g_test_add_func ("/export/sheet-written-atomically", test_sheet_written_atomically);
  g_test_add_func ("/export/result-and-report", test_result_and_report);
  return g_test_run ();
}
