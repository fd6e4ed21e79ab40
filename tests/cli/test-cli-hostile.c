/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-cli refusing hostile input (README "Hostile input"): a message naming what is
 * wrong, exit status 1, no output, every input byte for byte as it was; and its messages
 * in Simplified Chinese. */
#include "config.h"

#include <glib/gstdio.h>
#include <json-glib/json-glib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "crease-demo.h"
#include "crease-error.h"
#include "crease-pipeline.h"
#include "crease-project.h"
#include "cli-fixture.h"
#include "cli-util.h"
#include "test-util.h"

/* Copies project @src to @dst (returned) with @section's member @key set to @value. */
static char *
edit_project (Fixture *f, const char *src, const char *dst, const char *section,
              const char *key, JsonNode *value)
{
  g_autoptr (JsonParser) parser = json_parser_new ();
  g_autoptr (JsonGenerator) generator = json_generator_new ();
  g_autoptr (GError) error = NULL;
  char *path = fixture_path (f, dst);
  JsonObject *root;

  json_parser_load_from_file (parser, src, &error);
  g_assert_no_error (error);
  root = json_node_get_object (json_parser_get_root (parser));
  json_object_set_member (json_object_get_object_member (root, section), key, value);
  json_generator_set_root (generator, json_parser_get_root (parser));
  json_generator_to_file (generator, path, &error);
  g_assert_no_error (error);
  fixture_snapshot (f, path);
  return path;
}

/* Row 1: a project nested 100 000 deep. */
static void
test_hostile_deep_json (void)
{
  Fixture f;
  g_autofree char *out = NULL, *deep = NULL;
  GString *text = g_string_new ("{\"format\": 1, \"x\": ");

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  for (int i = 0; i < 100000; i++)
    g_string_append_c (text, '[');
  deep = fixture_path (&f, "deep.crease");
  g_assert_true (g_file_set_contents (deep, text->str, text->len, NULL));
  g_string_free (text, TRUE);
  fixture_snapshot (&f, deep);
  expect_refusal (&f, out, NEEDLES ("deep.crease", "nested"), "synth", "--project", deep,
                  "--output", out, NULL);
  fixture_clear (&f);
}

/* Row 2: an output that names an input, or the other output. */
static void
test_hostile_output_is_input (void)
{
  Fixture f;
  g_autofree char *out = NULL, *link = NULL, *dotted = NULL, *json = NULL;

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  json = fixture_path (&f, "r.json");
#define SYNTH "synth", "--source-neutral", f.sn, "--source-expression", f.se, \
              "--target-neutral", f.tn, "--regions", f.labels
  expect_refusal (&f, NULL, NEEDLES ("labels.png", "the region map"), SYNTH, "--output",
                  f.labels, NULL);
  expect_refusal (&f, NULL, NEEDLES ("tn.png", "the target neutral photo"), SYNTH,
                  "--output", f.tn, NULL);
  expect_refusal (&f, out, NEEDLES ("sn.pts", "landmarks"), SYNTH, "--output", out,
                  "--report", f.pts[0], NULL);
  expect_refusal (&f, out, NEEDLES ("p.crease", "the project"), "synth", "--project",
                  f.project, "--output", out, "--report", f.project, NULL);
  expect_refusal (&f, out, NEEDLES ("out.png", "also the output image"), SYNTH, "--output",
                  out, "--report", out, NULL);
  /* the same file under another name: a symbolic link, and a path through ".." */
  link = fixture_path (&f, "link.png");
  g_assert_cmpint (symlink (f.se, link), ==, 0);
  expect_refusal (&f, NULL, NEEDLES ("link.png", "source expression photo"), SYNTH,
                  "--output", link, NULL);
  g_unlink (link);
  dotted = g_build_filename (f.dir, "..", "hostile", "sn.png", NULL);
  expect_refusal (&f, NULL, NEEDLES ("source neutral photo"), "map", "--aligned", f.sn,
                  f.tn, f.tn, f.labels, "--output", dotted, NULL);
  expect_refusal (&f, out, NEEDLES ("also the output image"), "map", "--aligned", f.tn,
                  f.tn, f.tn, f.labels, "--output", out, "--report", dotted, "--report", out,
                  NULL);
#undef SYNTH
  /* suggest: its output is not one of its photos, even with --force */
  expect_refusal (&f, NULL, NEEDLES ("se.png", "input"), "suggest", f.sn, f.se, "--output",
                  f.se, "--force", NULL);
  fixture_clear (&f);
}

/* Row 3: a report that cannot be written: nothing is, and the message names the report. */
static void
test_hostile_report_unwritable (void)
{
  Fixture f;
  g_autofree char *out = NULL, *report = NULL, *ro = NULL, *ro_report = NULL;

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  report = fixture_path (&f, "no-such-dir/r.json");
  expect_refusal (&f, out, NEEDLES ("no-such-dir/r.json"), "map", "--aligned", f.sn, f.se,
                  f.tn, f.labels, "--output", out, "--report", report, NULL);
  /* a directory without write permission (root writes anywhere: then not tested) */
  if (geteuid () != 0)
    {
      ro = g_build_filename (tmpdir, "read-only", NULL);
      g_assert_cmpint (g_mkdir (ro, 0555), ==, 0);
      ro_report = g_build_filename (ro, "r.json", NULL);
      expect_refusal (&f, out, NEEDLES ("read-only/r.json", "ermission"), "map", "--aligned",
                      f.sn, f.se, f.tn, f.labels, "--output", out, "--report", ro_report,
                      NULL);
    }
  fixture_clear (&f);
}

/* Row 4: FIFOs, devices and directories as inputs, refused at once by what they are. */
static void
test_hostile_not_files (void)
{
  Fixture f;
  g_autofree char *out = NULL, *fifo = NULL;

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  fifo = fixture_path (&f, "fifo");
  g_assert_cmpint (mkfifo (fifo, 0644), ==, 0);
#define SYNTH_TN "synth", "--source-neutral", f.sn, "--source-expression", f.se, \
                 "--regions", f.labels, "--landmarks-sn", f.pts[0], "--landmarks-se", \
                 f.pts[1], "--landmarks-tn"
  expect_refusal (&f, out, NEEDLES ("fifo", "named pipe"), "map", "--aligned", fifo, f.se,
                  f.tn, f.labels, "--output", out, NULL);
  expect_refusal (&f, out, NEEDLES ("fifo", "named pipe"), SYNTH_TN, fifo,
                  "--target-neutral", f.tn, "--output", out, NULL);
  expect_refusal (&f, out, NEEDLES ("/dev/zero", "device"), SYNTH_TN, "/dev/zero",
                  "--target-neutral", f.tn, "--output", out, NULL);
  expect_refusal (&f, out, NEEDLES ("/dev/zero", "device"), "synth", "--project", "/dev/zero",
                  "--output", out, NULL);
  expect_refusal (&f, out, NEEDLES ("fifo", "named pipe"), "synth", "--project", fifo,
                  "--output", out, NULL);
  expect_refusal (&f, out, NEEDLES (f.dir, "directory"), "map", "--aligned", f.dir, f.se,
                  f.tn, f.labels, "--output", out, NULL);
  expect_refusal (&f, out, NEEDLES ("/dev/zero", "device"), "map", "--aligned", f.sn, f.se,
                  f.tn, "/dev/zero", "--output", out, NULL);
#undef SYNTH_TN
  g_unlink (fifo);
  fixture_clear (&f);
}

static void
put_be32 (GByteArray *a, guint32 v)
{
  guint8 b[4] = { v >> 24, v >> 16, v >> 8, v };

  g_byte_array_append (a, b, 4);
}

static void
put_chunk (GByteArray *a, const char *type, const guint8 *data, gsize len)
{
  gsize start = a->len + 4;

  put_be32 (a, len);
  g_byte_array_append (a, (const guint8 *) type, 4);
  if (len > 0)
    g_byte_array_append (a, data, len);
  put_be32 (a, test_crc32 (a->data + start, len + 4));
}

/* zlib-compresses @len bytes of @raw (gio's converter: no zlib.h beside our crc32). */
static GBytes *
deflate_bytes (const guint8 *raw, gsize len)
{
  g_autoptr (GConverter) z = G_CONVERTER (g_zlib_compressor_new (G_ZLIB_COMPRESSOR_FORMAT_ZLIB, 9));
  gsize room = len + len / 100 + 1024, rd = 0, wr = 0;
  guint8 *out = g_malloc (room);
  g_autoptr (GError) error = NULL;

  g_assert_cmpint (g_converter_convert (z, raw, len, out, room, G_CONVERTER_INPUT_AT_END,
                                        &rd, &wr, &error), ==, G_CONVERTER_FINISHED);
  g_assert_no_error (error);
  return g_bytes_new_take (out, wr);
}

/* An 8-bit grey PNG of @w × @h zeros whose IDAT holds only the first @rows rows (all
 * of them when @rows >= @h), ending in IEND. */
static char *
write_grey_png (Fixture *f, const char *name, guint32 w, guint32 h, guint32 rows)
{
  g_autoptr (GByteArray) png = g_byte_array_new ();
  guint8 ihdr[13] = { 0 };
  gsize raw_len = (gsize) MIN (rows, h) * (w + 1);
  g_autofree guint8 *raw = g_malloc0 (raw_len);
  g_autoptr (GBytes) z = NULL;
  char *path = fixture_path (f, name);

  g_byte_array_append (png, (const guint8 *) "\x89PNG\r\n\x1a\n", 8);
  for (int i = 0; i < 4; i++)
    {
      ihdr[i] = w >> (24 - 8 * i);
      ihdr[4 + i] = h >> (24 - 8 * i);
    }
  ihdr[8] = 8;
  put_chunk (png, "IHDR", ihdr, 13);
  z = deflate_bytes (raw, raw_len);
  put_chunk (png, "IDAT", g_bytes_get_data (z, NULL), g_bytes_get_size (z));
  put_chunk (png, "IEND", NULL, 0);
  g_assert_true (g_file_set_contents (path, (const char *) png->data, png->len, NULL));
  return path;
}

/* Not under AddressSanitizer (it reserves terabytes); gcc's ASan build would otherwise
 * fail on an unused function with -Werror. */
#if !defined(__SANITIZE_ADDRESS__)
static void
limit_memory (gpointer data)
{
  struct rlimit lim = { 1u << 30, 1u << 30 };   /* 1 GiB of address space */

  setrlimit (RLIMIT_AS, &lim);
}
#endif

/* Row 5: a tiny PNG whose header says 10000 × 10000; the memory a real one needs. */
static void
test_hostile_bomb (void)
{
  Fixture f;
  g_autofree char *out = NULL, *bomb = NULL, *big = NULL, *err = NULL;
#if !defined(__SANITIZE_ADDRESS__)
  int status;
#endif

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  bomb = write_grey_png (&f, "bomb.png", 10000, 10000, 0);
  g_assert_cmpint (g_file_test (bomb, G_FILE_TEST_EXISTS), ==, TRUE);
  expect_refusal (&f, out, NEEDLES ("bomb.png", "cut short"), "map", "--aligned", bomb, f.se,
                  f.tn, f.labels, "--output", out, NULL);
#if defined(__SANITIZE_ADDRESS__)
  g_test_message ("memory limit not tested under AddressSanitizer (it reserves terabytes)");
#else
  /* whole, 100 megapixels: inside the pixel limit, but not inside 1 GiB */
  big = write_grey_png (&f, "big.png", 10000, 10000, 10000);
  {
    const char *argv[] = { g_getenv ("CREASE_CLI"), "map", "--aligned", big, f.se, f.tn,
                           f.labels, "--output", out, NULL };

    g_assert_true (g_spawn_sync (NULL, (char **) argv, NULL, G_SPAWN_STDOUT_TO_DEV_NULL,
                                 limit_memory, NULL, NULL, &err, &status, NULL));
  }
  g_test_message ("stderr: %s", err);
  g_assert_true (WIFEXITED (status));
  g_assert_cmpint (WEXITSTATUS (status), ==, 1);
  g_assert_nonnull (strstr (err, "big.png"));
  g_assert_nonnull (strstr (err, "memory"));
  g_assert_false (g_file_test (out, G_FILE_TEST_EXISTS));
  g_unlink (big);
#endif
  fixture_clear (&f);
}

/* Row 6: a PNG with IEND but 4 of its 64 rows; a JPEG cut mid-scan with FF D9 appended. */
static void
test_hostile_cut_images (void)
{
  Fixture f;
  g_autofree char *out = NULL, *cut = NULL, *jpeg = NULL, *data = NULL, *cut_jpeg = NULL;
  g_autoptr (CreaseImage) image = NULL;
  gsize len = 0;
  const char *scan;

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  cut = write_grey_png (&f, "rows.png", 64, 64, 4);
  expect_refusal (&f, out, NEEDLES ("rows.png", "cut short"), "map", "--aligned", cut, cut,
                  cut, f.labels, "--output", out, NULL);
  expect_refusal (&f, out, NEEDLES ("rows.png", "cut short"), "map", "--aligned", f.sn, f.se,
                  f.tn, cut, "--output", out, NULL);
  /* a JPEG of the demo face, cut in the middle of its scan, FF D9 put back at the end */
  jpeg = fixture_path (&f, "whole.jpg");
  image = crease_image_load (f.tn, NULL);
  g_assert_true (crease_image_save (image, jpeg, NULL));
  g_assert_true (g_file_get_contents (jpeg, &data, &len, NULL));
  scan = memmem (data, len, "\xff\xda", 2);
  g_assert_nonnull (scan);
  len = (scan - data) + (len - (scan - data)) / 2;
  data[len] = (char) 0xff;
  data[len + 1] = (char) 0xd9;
  cut_jpeg = fixture_path (&f, "cut.jpg");
  g_assert_true (g_file_set_contents (cut_jpeg, data, len + 2, NULL));
  expect_refusal (&f, out, NEEDLES ("cut.jpg", "cut short"), "map", "--aligned", f.sn, f.se,
                  cut_jpeg, f.labels, "--output", out, NULL);
  fixture_clear (&f);
}

/* @png (a fixture photo) as a progressive JPEG cut after @scans scans, FF D9 appended,
 * saved as @name with a copy of @pts beside it. Returns (transfer full) its path. */
static char *
write_progressive_cut (Fixture *f, const char *png, const char *pts, const char *name,
                       int scans)
{
  g_autofree char *jpeg = fixture_path (f, "baseline.jpg"), *data = NULL, *marks = NULL;
  g_autofree char *base = g_strndup (name, strlen (name) - strlen (".jpg"));
  g_autofree char *pts_name = g_strconcat (base, ".pts", NULL);
  g_autofree char *pts_path = fixture_path (f, pts_name);
  g_autoptr (CreaseImage) image = crease_image_load (png, NULL);
  g_autoptr (GBytes) cut = NULL;
  char *path = fixture_path (f, name);
  gsize len = 0;

  g_assert_true (crease_image_save (image, jpeg, NULL));
  g_assert_true (g_file_get_contents (jpeg, &data, &len, NULL));
  g_unlink (jpeg);
  cut = test_jpeg_progressive ((const guint8 *) data, len, scans);
  g_assert_true (g_file_set_contents (path, g_bytes_get_data (cut, NULL),
                                      g_bytes_get_size (cut), NULL));
  g_assert_true (g_file_get_contents (pts, &marks, &len, NULL));
  g_assert_true (g_file_set_contents (pts_path, marks, len, NULL));
  fixture_snapshot (f, path);
  fixture_snapshot (f, pts_path);
  return path;
}

/* A progressive JPEG cut exactly between two scans, FF D9 appended: valid, decoded
 * without a word from libjpeg, only coarser. The run goes on, and its text and JSON
 * reports warn, naming each such photo (the source expression is decoded in its face box
 * only, the target whole). */
static void
test_hostile_progressive_cut (void)
{
  Fixture f;
  g_autofree char *out = NULL, *report = NULL, *text = NULL;
  g_autofree char *se = NULL, *tn = NULL;
  g_autoptr (JsonParser) parser = json_parser_new ();
  g_autoptr (GError) error = NULL;
  JsonArray *warnings;
  gboolean named[2] = { FALSE, FALSE };

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  report = fixture_path (&f, "r.json");
  se = write_progressive_cut (&f, f.se, f.pts[1], "se-cut.jpg", 6);
  tn = write_progressive_cut (&f, f.tn, f.pts[2], "tn-cut.jpg", 3);
  g_assert_cmpint (cli (&text, NULL, "synth", "--source-neutral", f.sn, "--source-expression",
                        se, "--target-neutral", tn, "--regions", f.labels, "--output", out,
                        "--report", report, NULL), ==, 0);
  g_test_message ("stdout: %s", text);
  g_assert_nonnull (strstr (text, "warning: "));
  g_assert_nonnull (strstr (text, "se-cut.jpg is a progressive JPEG whose last scans are"));
  g_assert_nonnull (strstr (text, "tn-cut.jpg is a progressive JPEG whose last scans are"));
  g_assert_true (json_parser_load_from_file (parser, report, &error));
  g_assert_no_error (error);
  warnings = json_object_get_array_member (json_node_get_object (json_parser_get_root (parser)),
                                           "warnings");
  for (guint i = 0; i < json_array_get_length (warnings); i++)
    {
      const char *w = json_array_get_string_element (warnings, i);

      named[0] |= strstr (w, "se-cut.jpg") != NULL && strstr (w, "progressive") != NULL;
      named[1] |= strstr (w, "tn-cut.jpg") != NULL && strstr (w, "progressive") != NULL;
    }
  g_assert_true (named[0] && named[1]);
  /* the whole progressive file: no such warning */
  g_clear_pointer (&text, g_free);
  g_free (tn);
  tn = write_progressive_cut (&f, f.tn, f.pts[2], "tn-whole.jpg", 0);
  g_assert_cmpint (cli (&text, NULL, "synth", "--source-neutral", f.sn, "--source-expression",
                        f.se, "--target-neutral", tn, "--regions", f.labels, "--output", out,
                        NULL), ==, 0);
  g_assert_null (strstr (text, "progressive"));
  g_unlink (out);
  g_unlink (report);
  assert_inputs_intact (&f);
  fixture_clear (&f);
}

/* Row 7: parameters out of their ranges or not decimal numbers, from the command line and
 * from a project; one rule for both. */
static void
test_hostile_parameters (void)
{
  static const char *const bad[][2] = {
    { "--eri-epsilon", "inf" }, { "--eri-epsilon", "1e-300" }, { "--eri-epsilon", "0" },
    { "--d0", "inf" }, { "--d0", "nan" }, { "--d0", "-1" }, { "--d0", "5x" },
    { "--eri-sigma", "1e999" }, { "--eri-sigma", "0x1p3" }, { "--d0", " 5" },
    { "--lambda", "1=1e38" }, { "--lambda", "1=1e308" }, { "--lambda", "1=-5" },
    { "--lambda", "1=0x10" }, { "--lambda", "1=" }, { "--lambda", "1=nan" },
    { "--intensity", "1.6" }, { "--intensity", "-0.1" }, { "--intensity", "0x1" },
    { "--intensity", "nan" },
  };
  Fixture f;
  g_autofree char *out = NULL, *project = NULL;

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  for (guint i = 0; i < G_N_ELEMENTS (bad); i++)
    {
      g_autofree char *shown = g_strndup (bad[i][0], strcspn (bad[i][0], " "));

      expect_refusal (&f, out, NEEDLES (shown), "map", "--aligned", f.sn, f.se, f.tn,
                      f.labels, "--method", i % 2 ? "eri" : "dawf", bad[i][0], bad[i][1],
                      "--output", out, NULL);
    }
  /* the project loader: the same ranges, the run refused with the parameter named */
  {
    JsonObject *lambda = json_object_new ();

    json_object_set_double_member (lambda, "1", 1e38);
    project = edit_project (&f, f.project, "lambda.crease", "parameters", "lambda",
                            json_node_init_object (json_node_alloc (), lambda));
    json_object_unref (lambda);
  }
  expect_refusal (&f, out, NEEDLES ("lambda.crease", "lambda of region 1", "1e+38"), "synth",
                  "--project", project, "--output", out, NULL);
  fixture_clear (&f);
}

/* Row 9: numbers in messages are short; a count that overflows says "too many". */
static void
test_hostile_messages (void)
{
  Fixture f;
  g_autofree char *out = NULL, *pts = NULL, *many = NULL, *text = NULL;
  g_autoptr (CreaseLandmarks) lm = NULL;

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  lm = crease_landmarks_load (f.pts[2], NULL);
  lm->points[8].x = 1e308;
  pts = fixture_path (&f, "far.pts");
  g_assert_true (crease_landmarks_save (lm, pts, NULL));
  expect_refusal (&f, out, NEEDLES ("8", "1e+308"), "synth", "--source-neutral", f.sn,
                  "--source-expression", f.se, "--target-neutral", f.tn, "--regions",
                  f.labels, "--landmarks-tn", pts, "--output", out, NULL);
  many = fixture_path (&f, "many.pts");
  text = g_strdup ("version: 1\nn_points: 99999999999999999999999\n{\n}\n");
  g_assert_true (g_file_set_contents (many, text, -1, NULL));
  expect_refusal (&f, out, NEEDLES ("many.pts", "too many"), "synth", "--source-neutral",
                  f.sn, "--source-expression", f.se, "--target-neutral", f.tn, "--regions",
                  f.labels, "--landmarks-tn", many, "--output", out, NULL);
  /* the value as written: rounded to 10000 it would look inside the range */
  expect_refusal (&f, out, NEEDLES ("--d0 is “10000.000000000002”", "from 0 to 10000"), "map",
                  "--aligned", f.sn, f.se, f.tn, f.labels, "--d0", "10000.000000000002",
                  "--output", out, NULL);
  /* a command line of the wrong shape exits 2, whether GOption or Crease finds it */
  {
    g_autofree char *err = NULL;

    g_assert_cmpint (cli (NULL, NULL, "synth", "--source-neutral", f.sn, "--no-such-option",
                          NULL), ==, 2);
    g_assert_cmpint (cli (NULL, &err, "synth", "--source-neutral", f.sn,
                          "--source-expression", f.se, "--target-neutral", f.tn,
                          "--regions", f.labels, NULL), ==, 2);
    g_assert_nonnull (strstr (err, "--output is missing"));
    g_assert_cmpint (cli (NULL, NULL, "map", "--aligned", f.sn, f.se, NULL), ==, 2);
  }
  fixture_clear (&f);
}

/* Row 10: a project photo that is a FIFO, a directory or /dev/zero. */
static void
test_hostile_project_photos (void)
{
  const char *kinds[] = { "named pipe", "directory", "device" };
  Fixture f;
  g_autofree char *out = NULL, *fifo = NULL;

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  fifo = fixture_path (&f, "photo-fifo");
  g_assert_cmpint (mkfifo (fifo, 0644), ==, 0);
  for (guint i = 0; i < G_N_ELEMENTS (kinds); i++)
    {
      const char *as[] = { "photo-fifo", "..", "/dev/zero" };
      g_autofree char *name = g_strdup_printf ("photo-%u.crease", i);
      g_autofree char *path = edit_project (&f, f.project, name, "images", "source-neutral",
                                            json_node_init_string (json_node_alloc (), as[i]));

      expect_refusal (&f, out, NEEDLES ("source neutral photo", kinds[i]), "synth",
                      "--project", path, "--allow-outside-photos", "--output", out, NULL);
      {
        g_autofree char *err = NULL;

        cli (NULL, &err, "synth", "--project", path, "--allow-outside-photos", "--output",
             out, NULL);
        g_assert_null (strstr (err, "moved"));
      }
      /* ".." and "/dev/zero" are outside the project's folder: refused before anything
       * is said of them, even whether they exist */
      if (i > 0)
        {
          g_autofree char *err = NULL;

          g_assert_cmpint (cli (NULL, &err, "synth", "--project", path, "--output", out,
                                NULL), ==, 1);
          g_assert_nonnull (strstr (err, "outside the project's folder"));
          g_assert_null (strstr (err, kinds[i]));
        }
    }
  g_unlink (fifo);
  fixture_clear (&f);
}

/* crease-cli binds the text domain as the editor does: run from the build tree with
 * LANGUAGE=zh_CN, a core message (a photo it cannot read) comes out in Simplified
 * Chinese, naming the file; with LANGUAGE unset, in English. */
static void
test_chinese_messages (void)
{
  Fixture f;
  g_autofree char *out = NULL, *bad = NULL;
  const char *languages[] = { "zh_CN", NULL };

  fixture_init (&f);
  out = fixture_path (&f, "out.png");
  bad = fixture_path (&f, "not-a-photo.png");
  g_assert_true (g_file_set_contents (bad, "this is text, not a PNG\n", -1, NULL));
  for (guint k = 0; k < G_N_ELEMENTS (languages); k++)
    {
      const char *argv[] = { g_getenv ("CREASE_CLI"), "synth", "--source-neutral", bad,
                             "--landmarks-sn", f.pts[0],
                             "--source-expression", f.se, "--target-neutral", f.tn,
                             "--regions", f.labels, "--output", out, NULL };
      g_auto (GStrv) env = g_get_environ ();
      g_autofree char *err = NULL;
      g_autoptr (GError) error = NULL;
      int status;

      env = g_environ_setenv (env, "LC_ALL", "C.UTF-8", TRUE);
      env = g_environ_unsetenv (env, "LANGUAGE");
      if (languages[k])
        env = g_environ_setenv (env, "LANGUAGE", languages[k], TRUE);
      g_assert_true (g_spawn_sync (NULL, (char **) argv, env, G_SPAWN_STDOUT_TO_DEV_NULL,
                                   NULL, NULL, NULL, &err, &status, &error));
      g_assert_no_error (error);
      g_test_message ("LANGUAGE=%s: %s", languages[k] ? languages[k] : "(unset)", err);
      g_assert_false (g_spawn_check_wait_status (status, NULL));
      g_assert_nonnull (strstr (err, "not-a-photo.png"));
      if (languages[k])
        {
          g_assert_nonnull (strstr (err, "不是本程序能读取的图像"));
          g_assert_null (strstr (err, "is not an image"));
        }
      else
        g_assert_nonnull (strstr (err, "is not an image this program can read"));
      g_assert_false (g_file_test (out, G_FILE_TEST_EXISTS));
    }
  fixture_clear (&f);
}

int
main (int argc, char **argv)
{
  int status;

  if (!cli_test_init (&argc, &argv))
    return 1;
  g_test_add_func ("/cli/hostile/deep-json", test_hostile_deep_json);
  g_test_add_func ("/cli/hostile/output-is-input", test_hostile_output_is_input);
  g_test_add_func ("/cli/hostile/report-unwritable", test_hostile_report_unwritable);
  g_test_add_func ("/cli/hostile/not-files", test_hostile_not_files);
  g_test_add_func ("/cli/hostile/bomb", test_hostile_bomb);
  g_test_add_func ("/cli/hostile/cut-images", test_hostile_cut_images);
  g_test_add_func ("/cli/hostile/progressive-cut", test_hostile_progressive_cut);
  g_test_add_func ("/cli/hostile/parameters", test_hostile_parameters);
  g_test_add_func ("/cli/hostile/messages", test_hostile_messages);
  g_test_add_func ("/cli/hostile/project-photos", test_hostile_project_photos);
  g_test_add_func ("/cli/chinese-messages", test_chinese_messages);
  status = g_test_run ();
  g_test_message ("temporary files in %s", tmpdir);
  return status;
}
