/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-cli map --aligned with each of the four mappings on the five test pairs, and MD's
 * parameters through the one parameter rule (doc/algorithm.md §13, §14). */
#include "config.h"

#include <glib/gstdio.h>
#include <json-glib/json-glib.h>
#include <math.h>
#include <string.h>
#include <sys/wait.h>

#include "crease-pipeline.h"
#include "test-util.h"

static char *tmpdir;

static int
cli (char **err, ...)
{
  g_autoptr (GPtrArray) argv = g_ptr_array_new ();
  g_autoptr (GError) error = NULL;
  g_autofree char *out = NULL, *ignored = NULL;
  const char *arg;
  int status;
  va_list ap;

  g_ptr_array_add (argv, (char *) g_getenv ("CREASE_CLI"));
  va_start (ap, err);
  while ((arg = va_arg (ap, const char *)))
    g_ptr_array_add (argv, (char *) arg);
  va_end (ap);
  g_ptr_array_add (argv, NULL);
  g_assert_true (g_spawn_sync (NULL, (char **) argv->pdata, NULL, G_SPAWN_DEFAULT, NULL, NULL,
                               &out, err ? err : &ignored, &status, &error));
  g_assert_no_error (error);
  return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

static CreaseImage *
load (const char *path)
{
  g_autoptr (GError) error = NULL;
  CreaseImage *image = crease_image_load (path, &error);

  g_assert_no_error (error);
  return image;
}

/* An aligned triple from a landmark run of @src → @dst: sn = tn = the deformed target,
 * se = its DaWF result, saved as PNG files in @dir. */
static void
make_aligned (const char *src, const char *dst, const char *dir, char *paths[4])
{
  const char *kinds[3] = { "neutral", "smiling", "neutral" };
  const char *ids[3] = { src, src, dst };
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (CreaseResult) r = NULL;
  g_autoptr (CreaseImage) warp = NULL, dawf = NULL;
  g_autoptr (CreaseLabels) labels = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *map = test_face_path ("smiling", src, ".labels.png");
  CreaseInputs in;

  crease_inputs_init (&in);
  for (int i = 0; i < 3; i++)
    {
      g_autofree char *jpg = test_face_path (kinds[i], ids[i], ".jpg");
      g_autofree char *pts = test_face_path (kinds[i], ids[i], ".pts");

      in.image[i] = load (jpg);
      in.landmarks[i] = crease_landmarks_load (pts, &error);
      g_assert_no_error (error);
    }
  in.labels = crease_labels_load (map, &error);
  g_assert_no_error (error);
  /* An expression with all of its skin's detail, as a photo has (the paper's mapping). */
  in.params.detail = CREASE_DETAIL_ALL;
  r = crease_pipeline_run (p, &in, CREASE_METHOD_DAWF, 0, NULL, &error);
  g_assert_no_error (error);
  warp = crease_result_paste (r, r->warp);
  dawf = crease_result_paste (r, r->dawf);
  labels = crease_result_paste_labels (r);
  paths[0] = g_build_filename (dir, "sn.png", NULL);
  paths[1] = g_build_filename (dir, "se.png", NULL);
  paths[2] = g_build_filename (dir, "tn.png", NULL);
  paths[3] = g_build_filename (dir, "labels.png", NULL);
  g_assert_true (crease_image_save (warp, paths[0], &error));
  g_assert_true (crease_image_save (dawf, paths[1], &error));
  g_assert_true (crease_image_save (warp, paths[2], &error));
  g_assert_true (crease_labels_save (labels, paths[3], &error));
  g_assert_no_error (error);
  crease_inputs_clear (&in);
}

static double
report_cord (const char *path)
{
  g_autoptr (JsonParser) parser = json_parser_new ();
  g_autoptr (GError) error = NULL;
  JsonObject *root, *cord;

  assert_strict_json_file (path);
  json_parser_load_from_file (parser, path, &error);
  g_assert_no_error (error);
  root = json_node_get_object (json_parser_get_root (parser));
  cord = json_object_get_object_member (root, "cord");
  return json_object_get_double_member (cord, "overall");
}

/* With tn = sn and the raw ratio (σ = 0), ERI is tn (se + ε) / (sn + ε) ≈ se and DaWF's
 * λ is 1: both give D_syn ≈ D_src, CorD near 1. VTC's c_r is 1, so it is ERI to a
 * rounding; MD is ERI damped (D_syn times w ≤ 1), so it moves tn less than ERI inside BM
 * and not at all outside, and its CorD is lower. The CLI's output is the in-process
 * run's, byte for byte in 8 bits. */
static void
check_pair (const char *src, const char *dst)
{
  g_autofree char *dir = g_build_filename (tmpdir, src, NULL);
  char *paths[4];
  CreaseInputs in;
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (CreaseResult) r = NULL;
  g_autoptr (GError) error = NULL;
  double sum_eri = 0, sum_md = 0;
  gsize n = 0;

  g_assert_cmpint (g_mkdir_with_parents (dir, 0700), ==, 0);
  make_aligned (src, dst, dir, paths);
  crease_inputs_init (&in);
  for (int i = 0; i < 3; i++)
    in.image[i] = load (paths[i]);
  in.labels = crease_labels_load (paths[3], &error);
  g_assert_no_error (error);
  in.params.eri_sigma = 0.0;
  r = crease_pipeline_run (p, &in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI | CREASE_METHOD_VTC
                           | CREASE_METHOD_MD, 0, NULL, &error);
  g_assert_no_error (error);
  for (int m = 0; m < CREASE_N_MAPPINGS; m++)
    {
      CreaseMethods method = crease_mappings[m];
      const char *name = crease_method_name (method);
      g_autofree char *out = g_strdup_printf ("%s/%s.png", dir, name);
      g_autofree char *json = g_strdup_printf ("%s/%s.json", dir, name);
      g_autoptr (CreaseImage) got = NULL, want8 = NULL;
      g_autofree char *want_path = g_strdup_printf ("%s/%s-want.png", dir, name);
      CreaseImage *rgb;
      const CreaseCord *cord;

      g_assert_cmpint (cli (NULL, "map", "--aligned", paths[0], paths[1], paths[2], paths[3],
                            "--method", name, "--eri-sigma", "0", "--output", out,
                            "--report", json, NULL), ==, 0);
      crease_result_method (r, method, &rgb, NULL, &cord, NULL);
      g_assert_nonnull (rgb);
      g_assert_true (crease_image_save (rgb, want_path, &error));
      got = load (out);
      want8 = load (want_path);
      g_assert_cmpmem (got->data, 3 * crease_image_n_pixels (got) * sizeof (float),
                       want8->data, 3 * crease_image_n_pixels (want8) * sizeof (float));
      g_assert_cmpfloat_with_epsilon (report_cord (json), cord->overall, 1e-9);
      g_test_message ("%s → %s aligned, tn = sn: %s CorD %.4f", src, dst, name, cord->overall);
      g_assert_cmpfloat (cord->overall, >, method == CREASE_METHOD_MD ? 0.9 : 0.99);
    }
  for (int c = 0; c < 3; c++)
    for (gsize i = 0; i < crease_image_n_pixels (r->eri); i++)
      {
        float t = crease_image_plane (r->warp, c)[i];

        g_assert_cmpfloat_with_epsilon (crease_image_plane (r->vtc, c)[i],
                                        crease_image_plane (r->eri, c)[i], 0.01);
        if (r->labels->data[i] == 0)
          g_assert_cmpfloat (crease_image_plane (r->md, c)[i], ==, t);
        else
          {
            sum_eri += fabs (crease_image_plane (r->eri, c)[i] - t);
            sum_md += fabs (crease_image_plane (r->md, c)[i] - t);
            n++;
          }
      }
  g_assert_cmpuint (n, >, 0);
  g_assert_cmpfloat (sum_md, <, sum_eri);
  g_assert_cmpfloat (sum_md, >, 0.0);
  for (int i = 0; i < 4; i++)
    g_free (paths[i]);
  crease_inputs_clear (&in);
}

static void
test_aligned_pairs (void)
{
  static const char *const pairs[][2] = {
    { "136", "002" }, { "092", "030" }, { "119", "136" }, { "030", "119" }, { "002", "092" },
  };

  for (guint i = 0; i < G_N_ELEMENTS (pairs); i++)
    check_pair (pairs[i][0], pairs[i][1]);
}

/* --md-gain and --md-width: strict numbers in their ranges, the option named; an unknown
 * method lists the five. */
static void
test_md_parameters (void)
{
  static const char *const bad[][2] = {
    { "--md-gain", "-1" }, { "--md-gain", "256" }, { "--md-gain", "nan" },
    { "--md-gain", "0x1" }, { "--md-width", "0" }, { "--md-width", "0.009" },
    { "--md-width", "101" }, { "--md-width", "inf" }, { "--md-width", "1 " },
  };
  g_autofree char *dir = g_build_filename (tmpdir, "params", NULL);
  g_autofree char *out = g_build_filename (dir, "out.png", NULL);
  char *paths[4];

  g_assert_cmpint (g_mkdir_with_parents (dir, 0700), ==, 0);
  make_aligned ("136", "002", dir, paths);
  for (guint i = 0; i < G_N_ELEMENTS (bad); i++)
    {
      g_autofree char *err = NULL;

      g_assert_cmpint (cli (&err, "map", "--aligned", paths[0], paths[1], paths[2], paths[3],
                            "--method", "md", bad[i][0], bad[i][1], "--output", out, NULL),
                       !=, 0);
      g_assert_nonnull (strstr (err, bad[i][0]));
      g_assert_false (g_file_test (out, G_FILE_TEST_EXISTS));
    }
  {
    g_autofree char *err = NULL;

    g_assert_cmpint (cli (&err, "map", "--aligned", paths[0], paths[1], paths[2], paths[3],
                          "--method", "mdx", "--output", out, NULL), !=, 0);
    g_assert_nonnull (strstr (err, "dawf, eri, vtc, md or warp"));
  }
  /* Both ends of each range run. */
  g_assert_cmpint (cli (NULL, "map", "--aligned", paths[0], paths[1], paths[2], paths[3],
                        "--method", "md", "--md-gain", "255", "--md-width", "0.01",
                        "--output", out, NULL), ==, 0);
  g_assert_cmpint (cli (NULL, "map", "--aligned", paths[0], paths[1], paths[2], paths[3],
                        "--method", "md", "--md-gain", "0", "--md-width", "100",
                        "--output", out, NULL), ==, 0);
  for (int i = 0; i < 4; i++)
    g_free (paths[i]);
}

/* --geometry: "dawf", "motion" or "tent" exactly, synth only (map --aligned has no
 * geometry); the report names the one used; "motion" is the default to the byte. */
static void
test_geometry_option (void)
{
  static const char *const bad[] = { "Tent", "tent ", "", "vtc", "auto", "Motion" };
  g_autofree char *sn = test_face_path ("neutral", "136", ".jpg");
  g_autofree char *se = test_face_path ("smiling", "136", ".jpg");
  g_autofree char *tn = test_face_path ("neutral", "002", ".jpg");
  g_autofree char *labels = test_face_path ("smiling", "136", ".labels.png");
  g_autofree char *dir = g_build_filename (tmpdir, "geometry", NULL);
  g_autofree char *out = g_build_filename (dir, "out.png", NULL);
  g_autofree char *plain = g_build_filename (dir, "plain.png", NULL);
  g_autofree char *report = g_build_filename (dir, "tent.json", NULL);
  g_autofree char *a = NULL, *b = NULL;
  g_autoptr (JsonParser) parser = json_parser_new ();
  gsize na, nb;
  char *paths[4];

  g_assert_cmpint (g_mkdir_with_parents (dir, 0700), ==, 0);
  for (guint i = 0; i < G_N_ELEMENTS (bad); i++)
    {
      g_autofree char *err = NULL;

      g_assert_cmpint (cli (&err, "synth", "--source-neutral", sn, "--source-expression", se,
                            "--target-neutral", tn, "--regions", labels, "--geometry", bad[i],
                            "--output", out, NULL), !=, 0);
      g_assert_nonnull (strstr (err, "--geometry"));
      g_assert_nonnull (strstr (err, "dawf, motion or tent"));
      g_assert_false (g_file_test (out, G_FILE_TEST_EXISTS));
    }
  make_aligned ("136", "002", dir, paths);
  {
    g_autofree char *err = NULL;

    g_assert_cmpint (cli (&err, "map", "--aligned", paths[0], paths[1], paths[2], paths[3],
                          "--geometry", "dawf", "--output", out, NULL), !=, 0);
    g_assert_nonnull (strstr (err, "--geometry"));
    g_assert_false (g_file_test (out, G_FILE_TEST_EXISTS));
  }
  for (int i = 0; i < 4; i++)
    g_free (paths[i]);

  g_assert_cmpint (cli (NULL, "synth", "--source-neutral", sn, "--source-expression", se,
                        "--target-neutral", tn, "--regions", labels, "--output", plain, NULL),
                   ==, 0);
  g_assert_cmpint (cli (NULL, "synth", "--source-neutral", sn, "--source-expression", se,
                        "--target-neutral", tn, "--regions", labels, "--geometry", "motion",
                        "--output", out, NULL), ==, 0);
  g_assert_true (g_file_get_contents (plain, &a, &na, NULL));
  g_assert_true (g_file_get_contents (out, &b, &nb, NULL));
  g_assert_true (na == nb && memcmp (a, b, na) == 0);
  g_assert_cmpint (cli (NULL, "synth", "--source-neutral", sn, "--source-expression", se,
                        "--target-neutral", tn, "--regions", labels, "--geometry", "tent",
                        "--output", out, "--report", report, NULL), ==, 0);
  g_assert_true (json_parser_load_from_file (parser, report, NULL));
  g_assert_cmpstr (json_object_get_string_member (json_node_get_object (
                     json_parser_get_root (parser)), "geometry"), ==, "tent");
  g_clear_pointer (&b, g_free);
  g_assert_true (g_file_get_contents (out, &b, &nb, NULL));
  g_assert_false (na == nb && memcmp (a, b, na) == 0);
  g_assert_cmpint (cli (NULL, "synth", "--source-neutral", sn, "--source-expression", se,
                        "--target-neutral", tn, "--regions", labels, "--geometry", "dawf",
                        "--output", out, "--report", report, NULL), ==, 0);
  g_assert_true (json_parser_load_from_file (parser, report, NULL));
  g_assert_cmpstr (json_object_get_string_member (json_node_get_object (
                     json_parser_get_root (parser)), "geometry"), ==, "dawf");
  g_clear_pointer (&b, g_free);
  g_assert_true (g_file_get_contents (out, &b, &nb, NULL));
  g_assert_false (na == nb && memcmp (a, b, na) == 0);
}

int
main (int argc, char **argv)
{
  int status;

  g_test_init (&argc, &argv, NULL);
  if (g_getenv ("CREASE_CLI") == NULL)
    {
      g_printerr ("Set CREASE_CLI to the crease-cli binary (meson test does).\n");
      return 1;
    }
  tmpdir = g_dir_make_tmp ("crease-rivals-XXXXXX", NULL);
  g_test_add_func ("/cli-rivals/aligned-pairs", test_aligned_pairs);
  g_test_add_func ("/cli-rivals/md-parameters", test_md_parameters);
  g_test_add_func ("/cli-rivals/geometry-option", test_geometry_option);
  status = g_test_run ();
  g_test_message ("temporary files in %s", tmpdir);
  return status;
}
