/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the editor's export: comparison sheet (layout, face box, zoom row, colour bar,
 * every panel drawn with its own content, PDF and SVG, atomic write), result image, JSON
 * report. No display needed. */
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

  result->width = result->frame_width = W;
  result->height = result->frame_height = H;
  result->target = flat_rgb (W, H, 10, 20, 30);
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

/* Region 1 everywhere but the first column (D_src is shown in the regions only). */
static void
add_labels (CreaseResult *result)
{
  result->labels = crease_labels_new (W, H);
  for (int y = 0; y < H; y++)
    for (int x = 1; x < W; x++)
      result->labels->data[y * W + x] = 1;
}

static CreaseSheet
make_sheet (CreaseResult *result, const CreaseImage *se, const CreaseImage *tn)
{
  CreaseSheet sheet = { .source_expression = se, .target_neutral = tn, .result = result };

  return sheet;
}

/* What most sheet tests start from: make_result ()'s result, a blue source expression
 * and a yellow target neutral of its size, and their sheet (which points at the three:
 * a test may change them before the layout). */
typedef struct
{
  CreaseResult *result;
  CreaseImage *se, *tn;
  CreaseSheet sheet;
} Fixture;

static void
fixture_set_up (Fixture *f, gconstpointer data)
{
  f->result = make_result ();
  f->se = flat_rgb (W, H, 0, 0, 250);
  f->tn = flat_rgb (W, H, 250, 250, 0);
  f->sheet = make_sheet (f->result, f->se, f->tn);
}

static void
fixture_tear_down (Fixture *f, gconstpointer data)
{
  crease_result_free (f->result);
  crease_image_unref (f->se);
  crease_image_unref (f->tn);
}

static void
test_sheet_layout (Fixture *f, gconstpointer data)
{
  g_autoptr (CreaseImage) se = flat_rgb (60, 80, 0, 0, 250);   /* another size, blue */
  g_autoptr (GError) error = NULL;
  CreaseSheetLayout l;
  cairo_surface_t *png;
  int r, g, b;

  add_labels (f->result);
  f->sheet.source_expression = se;
  png = crease_export_sheet_render (&f->sheet, &error);
  g_assert_no_error (error);
  g_assert_nonnull (png);
  crease_export_sheet_layout (&f->sheet, &l);
  g_assert_cmpint (cairo_image_surface_get_width (png), ==, l.width);
  g_assert_cmpint (cairo_image_surface_get_height (png), ==, l.height);
  /* No te landmarks (aligned): the whole result at full resolution, in 4 x 2 cells. */
  g_assert_cmpint (l.cell_width, ==, W);
  g_assert_cmpint (l.cell_height, ==, H);
  g_assert_cmpint (l.n_panels, ==, 8);
  g_assert_false (l.has_zoom);
  for (int i = 0; i < l.n_panels; i++)
    {
      g_assert_cmpint (l.panel[i].width, ==, W);
      g_assert_cmpint (l.panel[i].height, ==, H);
      g_assert_cmpint (l.panel[i].x + l.panel[i].width, <=, l.width);
      g_assert_cmpint (l.panel[i].y + l.panel[i].height, <, l.height);
      if (i < 7)
        g_assert_true (has_text_below (png, &l.panel[i]));
      if (i % 4 != 0)
        g_assert_cmpint (l.panel[i].x, >=, l.panel[i - 1].x + l.panel[i - 1].width);
    }
  g_assert_cmpint (l.panel[4].y, >=, l.panel[0].y + l.panel[0].height);
  assert_centre (png, &l.panel[0], 0, 0, 250);
  assert_centre (png, &l.panel[1], 250, 250, 0);
  assert_centre (png, &l.panel[2], 250, 0, 0);
  assert_centre (png, &l.panel[3], 0, 250, 0);
  /* The heat maps saturate at the P99 of |D_src| in the regions: 40. */
  assert_centre (png, &l.panel[4], 255, 0, 0);
  assert_centre (png, &l.panel[5], 0, 0, 255);
  assert_centre (png, &l.panel[6], 255, 255, 255);
  /* D_src outside the regions (the first column) is left white. */
  pixel_at (png, l.panel[4].x, l.panel[4].y + H / 2, &r, &g, &b);
  g_assert_cmpint (MIN (r, MIN (g, b)), >=, 250);
  cairo_surface_destroy (png);
}

/* With te landmarks the panels are the face box, at 1:1; the colour bar goes from red at
 * the top to blue at the bottom; a zoom region adds a row of 100 % crops. */
static void
test_sheet_face_box_and_zoom (Fixture *f, gconstpointer data)
{
  g_autoptr (GError) error = NULL;
  CreaseSheetLayout l;
  cairo_surface_t *png;
  int r, g, b, bx, by;

  add_labels (f->result);
  for (int y = 0; y < H; y++)
    for (int x = 1; x < W; x++)
      f->result->labels->data[y * W + x] = (x >= 60 && x < 70 && y >= 40 && y < 50) ? 2 : 1;
  f->result->landmarks_te = crease_landmarks_new (CREASE_N_IBUG);
  for (int i = 0; i < CREASE_N_IBUG; i++)
    f->result->landmarks_te->points[i] = i % 2 ? (CreasePoint) { 40, 30 } : (CreasePoint) { 80, 70 };
  f->sheet.zoom_region = 2;
  crease_export_sheet_layout (&f->sheet, &l);
  /* 40 x 40 widened by a fifth each side (and a half more above, for the forehead). */
  g_assert_cmpint (l.face.x, ==, 32);
  g_assert_cmpint (l.face.y, ==, 18);
  g_assert_cmpint (l.face.width, ==, 56);
  g_assert_cmpint (l.face.height, ==, 60);
  g_assert_cmpint (l.cell_width, ==, 56);
  g_assert_true (l.has_zoom);
  g_assert_cmpint (l.n_panels, ==, 11);
  /* Region 2 is 10 x 10 at (60, 40), widened by 8 px each side, then to two thirds of
   * the 56 x 60 cell about its centre: shown at 100 %. */
  g_assert_cmpint (l.zoom.x, ==, 47);
  g_assert_cmpint (l.zoom.width, ==, 37);
  g_assert_cmpint (l.zoom.height, ==, 40);
  for (int i = 8; i < 11; i++)
    {
      g_assert_cmpint (l.panel[i].width, ==, 37);
      g_assert_cmpint (l.panel[i].height, ==, 40);
      g_assert_cmpint (l.panel[i].y, >, l.panel[4].y + l.panel[4].height);
    }
  png = crease_export_sheet_render (&f->sheet, &error);
  g_assert_no_error (error);
  g_assert_cmpint (cairo_image_surface_get_width (png), ==, l.width);
  assert_centre (png, &l.panel[9], 250, 0, 0);
  assert_centre (png, &l.panel[10], 0, 250, 0);
  /* The colour bar: its column a sixth into its panel, red at the top, white halfway,
   * blue at the bottom. */
  bx = l.panel[7].x + l.panel[7].width / 6 + 3;
  by = l.panel[7].y + (l.panel[7].height - l.panel[7].height * 3 / 4) / 2;
  pixel_at (png, bx, by + 3, &r, &g, &b);
  g_assert_cmpint (r - b, >, 100);
  pixel_at (png, bx, by + l.panel[7].height * 3 / 8, &r, &g, &b);
  g_assert_cmpint (MIN (r, MIN (g, b)), >, 200);
  pixel_at (png, bx, by + l.panel[7].height * 3 / 4 - 4, &r, &g, &b);
  g_assert_cmpint (b - r, >, 100);
  cairo_surface_destroy (png);
}

/* PDF and SVG by the name; a PDF that pdfinfo reads, one page, fonts embedded. */
static void
test_sheet_pdf_svg (Fixture *f, gconstpointer data)
{
  g_autoptr (GError) error = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-export-XXXXXX", NULL);
  g_autofree char *pdf = g_build_filename (dir, "sheet.PDF", NULL);
  g_autofree char *svg = g_build_filename (dir, "sheet.svg", NULL);
  g_autofree char *tiff = g_build_filename (dir, "sheet.tiff", NULL);
  g_autofree char *contents = NULL;
  gsize len;

  add_labels (f->result);
  g_assert_true (crease_export_sheet (&f->sheet, pdf, &error));
  g_assert_no_error (error);
  g_assert_true (g_file_get_contents (pdf, &contents, &len, NULL));
  g_assert_cmpmem (contents, 5, "%PDF-", 5);
  g_clear_pointer (&contents, g_free);
  g_assert_true (crease_export_sheet (&f->sheet, svg, &error));
  g_assert_true (g_file_get_contents (svg, &contents, &len, NULL));
  g_assert_nonnull (strstr (contents, "<svg"));
  g_assert_nonnull (strstr (contents, "<image"));
  g_assert_false (crease_export_sheet (&f->sheet, tiff, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_UNSUPPORTED);
  g_assert_false (g_file_test (tiff, G_FILE_TEST_EXISTS));

  if (g_find_program_in_path ("pdfinfo") && g_find_program_in_path ("pdffonts"))
    {
      g_autofree char *info = NULL, *fonts = NULL;
      const char *argv1[] = { "pdfinfo", pdf, NULL };
      const char *argv2[] = { "pdffonts", pdf, NULL };
      int status;

      g_assert_true (g_spawn_sync (NULL, (char **) argv1, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL,
                                   &info, NULL, &status, NULL));
      g_assert_cmpint (status, ==, 0);
      g_assert_nonnull (strstr (info, "Pages:           1"));
      g_assert_true (g_spawn_sync (NULL, (char **) argv2, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL,
                                   &fonts, NULL, &status, NULL));
      g_assert_cmpint (status, ==, 0);
      /* A header, a rule, then one line per font: each embedded ("yes" in "emb"). */
      g_assert_nonnull (strstr (fonts, " yes "));
      g_assert_null (strstr (fonts, " no  no "));
    }
  else
    g_test_message ("pdfinfo/pdffonts (poppler-utils) not installed: the PDF is not parsed");
  g_unlink (pdf);
  g_unlink (svg);
  g_rmdir (dir);
}

/* The sheet's title line names how its results were made: the geometry (none in aligned
 * mode) and the detail mapped; in the PDF too, where the text is text. */
static void
test_sheet_title (Fixture *f, gconstpointer data)
{
  g_autofree char *aligned = NULL, *dawf = NULL, *tent = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-export-XXXXXX", NULL);
  g_autofree char *pdf = g_build_filename (dir, "sheet.pdf", NULL);
  g_autoptr (GError) error = NULL;

  f->result->detail = CREASE_DETAIL_FOLDS;
  aligned = crease_export_sheet_title (&f->sheet);
  g_test_message ("aligned: %s", aligned);
  g_assert_nonnull (strstr (aligned, "DaWF and ERI on a 120×90 target (detail folds)"));
  g_assert_null (strstr (aligned, "geometry"));
  f->result->landmarks_te = crease_landmarks_new (CREASE_N_IBUG);
  for (int i = 0; i < CREASE_N_IBUG; i++)
    f->result->landmarks_te->points[i] = i % 2 ? (CreasePoint) { 40, 30 } : (CreasePoint) { 80, 70 };
  dawf = crease_export_sheet_title (&f->sheet);
  g_assert_nonnull (strstr (dawf, "(geometry DaWF, detail folds)"));
  f->result->geometry = CREASE_GEOMETRY_TENT;
  f->result->detail = CREASE_DETAIL_ALL;
  tent = crease_export_sheet_title (&f->sheet);
  g_test_message ("tent: %s", tent);
  g_assert_nonnull (strstr (tent, "(geometry Tent, detail all)"));

  add_labels (f->result);
  g_assert_true (crease_export_sheet (&f->sheet, pdf, &error));
  g_assert_no_error (error);
  if (g_find_program_in_path ("pdftotext"))
    {
      const char *argv[] = { "pdftotext", pdf, "-", NULL };
      g_autofree char *text = NULL;
      int status;

      g_assert_true (g_spawn_sync (NULL, (char **) argv, NULL, G_SPAWN_SEARCH_PATH, NULL, NULL,
                                   &text, NULL, &status, NULL));
      g_assert_cmpint (status, ==, 0);
      g_strdelimit (text, "\n", ' ');
      g_test_message ("the PDF's text: %s", text);
      /* (a line may break after "Tent,", and pdftotext drops a comma at a break) */
      g_assert_nonnull (strstr (text, "geometry Tent"));
      g_assert_nonnull (strstr (text, "detail all)"));
    }
  else
    g_test_message ("pdftotext (poppler-utils) not installed: the PDF's text is not read");
  g_unlink (pdf);
  g_rmdir (dir);
}

static void
test_sheet_needs_complete_result (void)
{
  g_autoptr (CreaseResult) result = make_result ();
  g_autoptr (CreaseImage) se = flat_rgb (W, H, 0, 0, 250);
  g_autoptr (GError) error = NULL;
  CreaseSheet sheet = make_sheet (result, se, se);

  /* A drag preview computes only the method on screen. */
  g_clear_pointer (&result->eri, crease_image_unref);
  g_assert_null (crease_export_sheet_render (&sheet, &error));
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
  CreaseSheet sheet = make_sheet (result, se, se);
  CreaseSheetLayout l;

  /* Over an old file: replaced whole, no temporary file left beside it. */
  g_assert_true (g_file_set_contents (path, "old", -1, NULL));
  g_assert_true (crease_export_sheet (&sheet, path, &error));
  g_assert_no_error (error);
  g_assert_cmpint (count_entries (dir), ==, 1);
  pixbuf = gdk_pixbuf_new_from_file (path, &error);
  g_assert_no_error (error);
  crease_export_sheet_layout (&sheet, &l);
  g_assert_cmpint (gdk_pixbuf_get_width (pixbuf), ==, l.width);
  g_assert_cmpint (gdk_pixbuf_get_height (pixbuf), ==, l.height);

  /* A failed write (the name is a non-empty folder) names the file and leaves what was
   * there, and no temporary file. */
  g_assert_cmpint (g_mkdir (blocked, 0755), ==, 0);
  g_assert_true (g_file_set_contents (inside, "x", -1, NULL));
  g_assert_false (crease_export_sheet (&sheet, blocked, &error));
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

  g_assert_true (crease_export_result (result, CREASE_METHOD_ERI, png, NULL, &error));
  g_assert_no_error (error);
  back = crease_image_load (png, &error);
  g_assert_no_error (error);
  g_assert_cmpint (back->width, ==, W);
  g_assert_cmpmem (back->data, sizeof (float) * 3 * W * H, result->eri->data, sizeof (float) * 3 * W * H);
  g_assert_true (crease_export_result (result, CREASE_METHOD_DAWF, jpg, NULL, &error));
  back_jpg = crease_image_load (jpg, &error);
  g_assert_no_error (error);
  g_assert_cmpfloat (fabs (back_jpg->data[0] - 250), <, 8);
  g_assert_false (crease_export_result (result, CREASE_METHOD_DAWF, txt, NULL, &error));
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

/* Export of a result over a real JPEG target as .jpg: made from the target's file, every
 * pixel more than an MCU and its ring away from the changed patch is the target's. */
static void
test_result_jpeg_from_target (void)
{
  g_autofree char *photo = test_face_path ("neutral", "002", ".jpg");
  g_autofree char *dir = g_dir_make_tmp ("crease-export-XXXXXX", NULL);
  g_autofree char *jpg = g_build_filename (dir, "r.jpg", NULL);
  g_autoptr (CreaseResult) result = make_result ();
  g_autoptr (CreaseImage) target = crease_image_load (photo, NULL);
  g_autoptr (CreaseImage) back = NULL;
  g_autoptr (GError) error = NULL;
  const int px = 500, py = 600, pw = 200, ph = 120;
  gsize kept = 0;

  g_clear_pointer (&result->target, crease_image_unref);
  g_clear_pointer (&result->dawf, crease_image_unref);
  result->target = crease_image_ref (target);
  result->frame_width = target->width, result->frame_height = target->height;
  result->frame_x = px, result->frame_y = py;
  result->width = pw, result->height = ph;
  result->dawf = flat_rgb (pw, ph, 200, 40, 40);
  g_assert_true (crease_export_result (result, CREASE_METHOD_DAWF, jpg, photo, &error));
  g_assert_no_error (error);
  back = crease_image_load (jpg, &error);
  g_assert_no_error (error);
  for (int c = 0; c < 3; c++)
    for (int y = 0; y < target->height; y++)
      for (int x = 0; x < target->width; x++)
        {
          gsize i = (gsize) c * target->width * target->height + (gsize) y * target->width + x;

          /* 4:2:0: the patch's MCUs, then one more of ring, 16 pixels each. */
          if (x < px / 16 * 16 - 16 || x >= (px + pw + 15) / 16 * 16 + 16
              || y < py / 16 * 16 - 16 || y >= (py + ph + 15) / 16 * 16 + 16)
            {
              g_assert_cmpfloat (back->data[i], ==, target->data[i]);
              kept++;
            }
        }
  g_assert_cmpuint (kept, >, 0);
  g_assert_cmpfloat (fabs (back->data[(gsize) (py + 60) * target->width + px + 100] - 200), <, 6);
  g_unlink (jpg);
  g_rmdir (dir);
}

/* All four methods: the paper's Fig. 7 columns, ERI, VTC, MD, DaWF after the source
 * expression and the target neutral, each over its D_syn; the title line can be left out. */
static void
test_sheet_four_columns (Fixture *f, gconstpointer data)
{
  g_autoptr (GError) error = NULL;
  CreaseSheetLayout l, untitled;
  cairo_surface_t *png;

  add_labels (f->result);
  f->result->vtc = flat_rgb (W, H, 0, 250, 250);
  f->result->md = flat_rgb (W, H, 250, 0, 250);
  f->result->d_syn_vtc = flat_plane (40);
  f->result->d_syn_md = flat_plane (-40);
  f->result->methods |= CREASE_METHOD_VTC | CREASE_METHOD_MD;
  crease_export_sheet_layout (&f->sheet, &l);
  g_assert_cmpint (l.columns, ==, 6);
  g_assert_cmpint (l.n_panels, ==, 12);
  g_assert_cmpint (l.width, ==, 6 * W + 7 * (l.panel[1].x - l.panel[0].x - W));
  png = crease_export_sheet_render (&f->sheet, &error);
  g_assert_no_error (error);
  g_assert_cmpint (cairo_image_surface_get_width (png), ==, l.width);
  assert_centre (png, &l.panel[2], 0, 250, 0);      /* ERI */
  assert_centre (png, &l.panel[3], 0, 250, 250);    /* VTC */
  assert_centre (png, &l.panel[4], 250, 0, 250);    /* MD */
  assert_centre (png, &l.panel[5], 250, 0, 0);      /* DaWF */
  assert_centre (png, &l.panel[9], 255, 0, 0);      /* D_syn (VTC), +40 */
  assert_centre (png, &l.panel[10], 0, 0, 255);     /* D_syn (MD), -40 */
  for (int i = 2; i < 6; i++)
    {
      g_assert_true (has_text_below (png, &l.panel[i]));
      g_assert_true (has_text_below (png, &l.panel[i + 6]));
      g_assert_cmpint (l.panel[i + 6].x, ==, l.panel[i].x);
    }
  cairo_surface_destroy (png);

  f->sheet.no_title = TRUE;
  crease_export_sheet_layout (&f->sheet, &untitled);
  g_assert_cmpint (untitled.height, <, l.height);
  g_assert_cmpint (untitled.panel[0].y, <, l.panel[0].y);
  png = crease_export_sheet_render (&f->sheet, &error);
  g_assert_no_error (error);
  /* Nothing dark above the first row: no title. */
  for (int y = 0; y < untitled.panel[0].y; y++)
    for (int x = 0; x < untitled.width; x++)
      {
        int r, g, b;

        pixel_at (png, x, y, &r, &g, &b);
        g_assert_cmpint (r + g + b, >, 600);
      }
  cairo_surface_destroy (png);
}

/* A source expression of another shape than the cell fills it as far as the photo goes,
 * and no dark letterbox bars are drawn beside it. */
static void
test_sheet_no_letterbox (Fixture *f, gconstpointer data)
{
  g_autoptr (CreaseImage) se = flat_rgb (3 * W, 2 * H, 0, 0, 250);
  g_autoptr (CreaseLandmarks) lm = crease_landmarks_new (CREASE_N_IBUG);
  g_autoptr (GError) error = NULL;
  CreaseSheetLayout l;
  cairo_surface_t *png;

  add_labels (f->result);
  /* A face box much taller than wide in a wide photo. */
  for (int i = 0; i < CREASE_N_IBUG; i++)
    lm->points[i] = i % 2 ? (CreasePoint) { 1.5 * W - 5, 0.5 * H } : (CreasePoint) { 1.5 * W + 5, 1.5 * H };
  f->sheet.source_expression = se;
  f->sheet.source_landmarks = lm;
  crease_export_sheet_layout (&f->sheet, &l);
  png = crease_export_sheet_render (&f->sheet, &error);
  g_assert_no_error (error);
  for (int y = l.panel[0].y; y < l.panel[0].y + l.panel[0].height; y++)
    for (int x = l.panel[0].x; x < l.panel[0].x + l.panel[0].width; x++)
      {
        int r, g, b;

        pixel_at (png, x, y, &r, &g, &b);
        g_assert_cmpint (r, <=, 3);
        g_assert_cmpint (g, <=, 3);
        g_assert_cmpint (b, >=, 247);
      }
  cairo_surface_destroy (png);
}

/* The difference maps are cut to the regions' box (widened by 8 px), at full
 * resolution: no white face box around a few small regions. */
static void
test_sheet_difference_cropped (Fixture *f, gconstpointer data)
{
  g_autoptr (GError) error = NULL;
  CreaseSheetLayout l;
  cairo_surface_t *png;

  f->result->labels = crease_labels_new (W, H);
  for (int y = 30; y < 50; y++)
    for (int x = 40; x < 70; x++)
      f->result->labels->data[y * W + x] = 1;
  crease_export_sheet_layout (&f->sheet, &l);
  g_assert_cmpint (l.content.x, ==, 32);
  g_assert_cmpint (l.content.y, ==, 22);
  g_assert_cmpint (l.content.width, ==, 46);
  g_assert_cmpint (l.content.height, ==, 36);
  for (int i = 4; i < 7; i++)
    {
      g_assert_cmpint (l.panel[i].width, ==, 46);
      g_assert_cmpint (l.panel[i].height, ==, 36);
    }
  g_assert_cmpint (l.panel[7].width, ==, W);   /* the colour bar keeps its cell's width */
  png = crease_export_sheet_render (&f->sheet, &error);
  g_assert_no_error (error);
  g_assert_cmpint (cairo_image_surface_get_height (png), ==, l.height);
  assert_centre (png, &l.panel[4], 255, 0, 0);    /* D_src +40 in the region */
  assert_centre (png, &l.panel[5], 0, 0, 255);    /* D_syn DaWF -40 */
  g_assert_true (has_text_below (png, &l.panel[5]));
  cairo_surface_destroy (png);
}

/* The te-grid images of @r, by address. */
static void
images_of (CreaseResult *r, CreaseImage **images[10])
{
  CreaseImage **list[10] = { &r->warp, &r->dawf, &r->eri, &r->vtc, &r->md, &r->d_src,
                             &r->d_syn_dawf, &r->d_syn_eri, &r->d_syn_vtc, &r->d_syn_md };

  memcpy (images, list, sizeof list);
}

/* An image whose every pixel tells where it is: a misplaced cut shows. */
static CreaseImage *
pattern (int width, int height, int channels, int seed, float offset)
{
  CreaseImage *image = crease_image_new (width, height, channels);

  for (int c = 0; c < channels; c++)
    for (int y = 0; y < height; y++)
      for (int x = 0; x < width; x++)
        crease_image_plane (image, c)[(gsize) y * width + x]
          = (float) ((x * (3 + c) + y * (7 + seed) + 40 * c + 29 * seed) % 200) + offset;
  return image;
}

#define FRAME_W 300
#define FRAME_H 240
#define TE_X 97
#define TE_Y 71

/* A result on a W × H te grid at (TE_X, TE_Y) of a FRAME_W × FRAME_H target, its face
 * box reaching past the te grid, a zoom region, four methods when @four. */
static CreaseResult *
padded_result (gboolean four)
{
  CreaseResult *r = make_result ();
  CreaseImage **images[10];

  images_of (r, images);
  r->frame_x = TE_X;
  r->frame_y = TE_Y;
  r->frame_width = FRAME_W;
  r->frame_height = FRAME_H;
  g_clear_pointer (&r->target, crease_image_unref);
  r->target = pattern (FRAME_W, FRAME_H, 3, 0, 20);
  for (int i = 0; i < 10; i++)
    g_clear_pointer (images[i], crease_image_unref);
  r->warp = pattern (W, H, 3, 1, 0);
  r->dawf = pattern (W, H, 3, 2, 0);
  r->eri = pattern (W, H, 3, 3, 0);
  r->d_src = pattern (W, H, 1, 4, -100);
  r->d_syn_dawf = pattern (W, H, 1, 5, -100);
  r->d_syn_eri = pattern (W, H, 1, 6, -100);
  if (four)
    {
      r->vtc = pattern (W, H, 3, 7, 0);
      r->md = pattern (W, H, 3, 8, 0);
      r->d_syn_vtc = pattern (W, H, 1, 9, -100);
      r->d_syn_md = pattern (W, H, 1, 10, -100);
      r->methods |= CREASE_METHOD_VTC | CREASE_METHOD_MD;
    }
  r->labels = crease_labels_new (W, H);
  for (int y = 5; y < H - 5; y++)
    for (int x = 10; x < W; x++)
      r->labels->data[y * W + x] = (x >= 60 && x < 75 && y >= 40 && y < 52) ? 2 : 1;
  r->landmarks_te = crease_landmarks_new (CREASE_N_IBUG);
  for (int i = 0; i < CREASE_N_IBUG; i++)
    r->landmarks_te->points[i] = i % 2 ? (CreasePoint) { TE_X - 6, TE_Y + 4 }
                                       : (CreasePoint) { TE_X + 80, TE_Y + 70 };
  return r;
}

/* The same result laid on the whole frame (its te grid is F_tn), as the sheet once made
 * it before cutting its panels. */
static CreaseResult *
whole_of (const CreaseResult *p)
{
  CreaseResult *w = crease_result_share (p);
  CreaseImage **images[10];

  images_of (w, images);
  for (int i = 0; i < 10; i++)
    if (*images[i] != NULL)
      {
        CreaseImage *pasted = crease_result_paste (p, *images[i]);

        crease_image_unref (*images[i]);
        *images[i] = pasted;
      }
  crease_labels_free (w->labels);
  w->labels = crease_result_paste_labels (p);
  w->width = FRAME_W;
  w->height = FRAME_H;
  w->frame_x = w->frame_y = 0;
  return w;
}

/* A sheet cut from a te grid inside a larger frame is the sheet of the same result laid
 * on the whole frame, to the byte: every panel (the face box crossing the te grid's edge,
 * the difference maps, the zoom row, the source expression scaled into its cell) reads
 * the same pixels. */
static void
test_sheet_frame_cut (void)
{
  for (int four = 0; four < 2; four++)
    {
      g_autoptr (CreaseResult) padded = padded_result (four);
      g_autoptr (CreaseResult) whole = whole_of (padded);
      g_autoptr (CreaseImage) se = pattern (400, 330, 3, 11, 30);
      g_autoptr (CreaseLandmarks) se_lm = crease_landmarks_new (CREASE_N_IBUG);
      CreaseSheet a = make_sheet (padded, se, padded->target), b;
      g_autoptr (GError) error = NULL;
      cairo_surface_t *sa, *sb;
      CreaseSheetLayout la;
      gsize differ = 0;

      for (int i = 0; i < CREASE_N_IBUG; i++)
        se_lm->points[i] = i % 2 ? (CreasePoint) { 181, 160 } : (CreasePoint) { 247, 221 };
      a.source_landmarks = se_lm;
      a.zoom_region = 2;
      b = a;
      b.result = whole;
      crease_export_sheet_layout (&a, &la);
      g_assert_cmpint (la.columns, ==, four ? 6 : 4);
      g_assert_true (la.has_zoom);
      g_assert_cmpint (la.face.x, <, TE_X);   /* the face box reaches past the te grid */
      g_assert_cmpint (la.face.y, <, TE_Y);
      sa = crease_export_sheet_render (&a, &error);
      g_assert_no_error (error);
      sb = crease_export_sheet_render (&b, &error);
      g_assert_no_error (error);
      g_assert_cmpint (cairo_image_surface_get_width (sa), ==, cairo_image_surface_get_width (sb));
      g_assert_cmpint (cairo_image_surface_get_height (sa), ==, cairo_image_surface_get_height (sb));
      for (int y = 0; y < cairo_image_surface_get_height (sa); y++)
        for (int x = 0; x < cairo_image_surface_get_width (sa); x++)
          {
            int r1, g1, b1, r2, g2, b2;

            pixel_at (sa, x, y, &r1, &g1, &b1);
            pixel_at (sb, x, y, &r2, &g2, &b2);
            differ += r1 != r2 || g1 != g2 || b1 != b2;
          }
      g_test_message ("%s: %d x %d sheet, %" G_GSIZE_FORMAT " pixels differ", four ? "four" : "two",
                      cairo_image_surface_get_width (sa), cairo_image_surface_get_height (sa), differ);
      g_assert_cmpuint (differ, ==, 0);
      cairo_surface_destroy (sa);
      cairo_surface_destroy (sb);
    }
}

static void
add_sheet_test (const char *path, void (*test) (Fixture *f, gconstpointer data))
{
  g_test_add (path, Fixture, NULL, fixture_set_up, test, fixture_tear_down);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  add_sheet_test ("/export/sheet-layout", test_sheet_layout);
  add_sheet_test ("/export/sheet-four-columns", test_sheet_four_columns);
  add_sheet_test ("/export/sheet-no-letterbox", test_sheet_no_letterbox);
  add_sheet_test ("/export/sheet-difference-cropped", test_sheet_difference_cropped);
  add_sheet_test ("/export/sheet-face-box-and-zoom", test_sheet_face_box_and_zoom);
  add_sheet_test ("/export/sheet-pdf-svg", test_sheet_pdf_svg);
  add_sheet_test ("/export/sheet-title", test_sheet_title);
  g_test_add_func ("/export/sheet-frame-cut", test_sheet_frame_cut);
  g_test_add_func ("/export/sheet-needs-complete-result", test_sheet_needs_complete_result);
  g_test_add_func ("/export/sheet-written-atomically", test_sheet_written_atomically);
  g_test_add_func ("/export/result-and-report", test_result_and_report);
  g_test_add_func ("/export/result-jpeg-from-target", test_result_jpeg_from_target);
  return g_test_run ();
}
