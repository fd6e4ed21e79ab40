/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the .crease project file: round trip, relative paths, loading its photos,
 * atomic save. */
#include "config.h"

#include <math.h>
#include <signal.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gdk-pixbuf/gdk-pixbuf.h>
#include <glib/gstdio.h>
#include <json-glib/json-glib.h>

#include "crease-error.h"
#include "crease-project.h"
#include "project-util.h"
#include "test-util.h"

static void
test_round_trip (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL;

  tree_init (&t);
  p = full_project (&t);
  save_ok (p, t.project);
  q = load_clean (t.project);
  assert_same_project (p, q);
  /* Each geometry comes back as saved. */
  for (int g = CREASE_GEOMETRY_DAWF; g <= CREASE_GEOMETRY_MOTION; g++)
    {
      g_autoptr (CreaseProject) r = NULL;

      p->params.geometry = g;
      save_ok (p, t.project);
      r = load_clean (t.project);
      assert_same_project (p, r);
    }
  /* proj/a.png and proj/photos/b.png are in the project's folder, common/c.png is not */
  g_assert_false (q->outside[0]);
  g_assert_false (q->outside[1]);
  g_assert_true (q->outside[2]);
  /* nor is a photo reached through a symbolic link in the folder that points out of it */
  {
    g_autofree char *dir = g_path_get_dirname (t.project);
    g_autofree char *link = g_build_filename (dir, "link.png", NULL);
    g_autoptr (CreaseProject) r = NULL;

    g_assert_cmpint (symlink (t.image[2], link), ==, 0);
    g_free (p->image_path[2]);
    p->image_path[2] = g_strdup (link);
    save_ok (p, t.project);
    r = load_clean (t.project);
    g_assert_true (r->outside[2]);
    g_assert_false (r->outside[0]);
  }
  tree_clear (&t);
}

/* A project whose source pair is a sequence: its folder stored relative to the project,
 * its neutral and key frames from 1, and it reads back the same; none of it written when
 * there is no sequence. */
static void
test_sequence_round_trip (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL, plain = NULL;
  g_autofree char *text = NULL;

  tree_init (&t);
  p = sequence_project (&t);
  save_ok (p, t.project);
  text = read_text (t.project);
  g_assert_nonnull (strstr (text, "\"path\" : \"clip\""));
  g_assert_nonnull (strstr (text, "\"neutral_frame\" : 2"));
  g_assert_nonnull (strstr (text, "\"key_frame\" : 3"));
  q = load_clean (t.project);
  assert_same_project (p, q);
  g_assert_false (q->sequence_outside);
  /* The frames are the source pair: no photo is named for it. */
  g_assert_null (q->image_path[CREASE_ROLE_SN]);
  g_assert_null (q->image_path[CREASE_ROLE_SE]);
  /* A sequence outside the project's folder is said to be, as a photo is. */
  g_free (p->sequence_path);
  p->sequence_path = g_strdup (t.image[2]);
  save_ok (p, t.project);
  g_clear_pointer (&q, crease_project_free);
  q = load_clean (t.project);
  g_assert_true (q->sequence_outside);
  q->outside[2] = FALSE;
  g_assert_true (crease_project_has_outside (q));
  plain = full_project (&t);
  save_ok (plain, t.project);
  g_free (text);
  text = read_text (t.project);
  g_assert_null (strstr (text, "sequence"));
  tree_clear (&t);
}

/* A project named with a leading "//" (Linux reads it as "/") is the same project: saved
 * so, its photos are stored relative to its folder as before; read so, they are in its
 * folder and named without the doubled slash. */
static void
test_double_slash (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL;
  g_autoptr (JsonParser) parser = json_parser_new ();
  g_autoptr (GError) error = NULL;
  g_autofree char *doubled = NULL;
  JsonObject *images;

  tree_init (&t);
  p = full_project (&t);
  g_assert_true (g_path_is_absolute (t.project));
  doubled = g_strconcat ("/", t.project, NULL);
  save_ok (p, doubled);
  g_assert_true (json_parser_load_from_file (parser, t.project, &error));
  g_assert_no_error (error);
  images = json_object_get_object_member (json_node_get_object (json_parser_get_root (parser)),
                                          "images");
  g_assert_cmpstr (json_object_get_string_member (images, "source-neutral"), ==, "a.png");
  g_assert_cmpstr (json_object_get_string_member (images, "target-neutral"), ==,
                   "../common/c.png");
  q = load_clean (doubled);
  for (int i = 0; i < 3; i++)
    g_assert_false (g_str_has_prefix (q->image_path[i], "//"));
  g_assert_cmpstr (q->image_path[2], ==, t.image[2]);
  g_assert_false (q->outside[0]);
  g_assert_false (q->outside[1]);
  g_assert_true (q->outside[2]);
  tree_clear (&t);
}

/* Opening in one go reads a photo outside the project's folder only when allowed (a
 * recovery copy, whose photos are all outside its cache folder); otherwise it is a fatal
 * problem naming the photo and the folder, and no photo is read. */
static void
test_open_outside (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL, r = NULL;
  g_autoptr (GPtrArray) problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autoptr (GError) error = NULL;
  g_autofree char *dir = NULL;
  CreaseInputs inputs;

  tree_init (&t);
  p = full_project (&t);
  save_ok (p, t.project);
  dir = g_path_get_dirname (t.project);
  crease_inputs_init (&inputs);
  q = crease_project_open (t.project, &inputs, FALSE, problems, &error);
  g_assert_null (q);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FAILED);
  g_test_message ("%s", error->message);
  g_assert_nonnull (strstr (error->message, "target neutral"));
  g_assert_nonnull (strstr (error->message, t.image[2]));
  g_assert_nonnull (strstr (error->message, dir));
  for (int role = 0; role < 3; role++)
    g_assert_null (inputs.image[role]);
  g_clear_error (&error);
  g_ptr_array_set_size (problems, 0);
  r = crease_project_open (t.project, &inputs, TRUE, problems, &error);
  g_assert_no_error (error);
  g_assert_nonnull (r);
  g_assert_cmpuint (problems->len, ==, 0);
  for (int role = 0; role < 3; role++)
    g_assert_nonnull (inputs.image[role]);
  crease_inputs_clear (&inputs);
  tree_clear (&t);
}

static void
test_round_trip_empty (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = crease_project_new (), q = NULL;
  g_autoptr (CreaseProject) r = NULL;

  tree_init (&t);
  save_ok (p, t.project);
  q = load_clean (t.project);
  assert_same_project (p, q);
  /* a project saved again from what was loaded reads back the same */
  g_clear_pointer (&p, crease_project_free);
  p = full_project (&t);
  save_ok (p, t.project);
  q = (crease_project_free (q), load_clean (t.project));
  save_ok (q, t.project);
  r = load_clean (t.project);
  assert_same_project (p, r);
  tree_clear (&t);
}

/* On disk the photos are relative to the project file. */
static void
test_relative_paths (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL;
  g_autoptr (JsonParser) parser = json_parser_new ();
  g_autoptr (GError) error = NULL;
  g_autofree char *moved = NULL, *moved_project = NULL, *from = NULL;
  JsonObject *root, *images;

  tree_init (&t);
  p = full_project (&t);
  save_ok (p, t.project);
  g_assert_true (json_parser_load_from_file (parser, t.project, &error));
  g_assert_no_error (error);
  root = json_node_get_object (json_parser_get_root (parser));
  g_assert_cmpint (json_object_get_int_member (root, "format"), ==, 1);
  images = json_object_get_object_member (root, "images");
  g_assert_cmpstr (json_object_get_string_member (images, "source-neutral"), ==, "a.png");
  g_assert_cmpstr (json_object_get_string_member (images, "source-expression"), ==,
                   "photos/b.png");
  g_assert_cmpstr (json_object_get_string_member (images, "target-neutral"), ==,
                   "../common/c.png");

  /* the project folder moved as a whole: its photos follow it */
  from = g_build_filename (t.root, "proj", NULL);
  moved = g_build_filename (t.root, "moved", NULL);
  g_assert_cmpint (g_rename (from, moved), ==, 0);
  moved_project = g_build_filename (moved, "p.crease", NULL);
  q = load_clean (moved_project);
  g_assert_true (g_str_has_prefix (q->image_path[0], moved));
  g_assert_true (g_str_has_suffix (q->image_path[1], "/moved/photos/b.png"));
  g_assert_cmpstr (q->image_path[2], ==, t.image[2]);
  tree_clear (&t);
}

static void
test_load_images (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL;
  g_autoptr (GPtrArray) problems = problems_new ();
  CreaseInputs inputs;

  tree_init (&t);
  p = full_project (&t);
  crease_inputs_init (&inputs);
  g_assert_true (crease_project_load_images (p, &inputs, problems));
  g_assert_cmpuint (problems->len, ==, 0);
  for (int r = 0; r < 3; r++)
    {
      g_assert_nonnull (inputs.image[r]);
      g_assert_cmpint (inputs.image[r]->width, ==, W);
      g_assert_cmpint (inputs.image[r]->height, ==, H);
      g_assert_true (inputs.landmarks[r] != p->landmarks[r]);
      assert_same_landmarks (inputs.landmarks[r], p->landmarks[r]);
    }
  g_assert_true (crease_labels_equal (inputs.labels, p->labels));
  assert_same_params (&inputs.params, &p->params);

  /* landmarks outside their photo, a region map of another size than its photo */
  p->landmarks[2]->points[5].x = W + 3;
  write_image (t.image[1], W + 1, H);
  g_assert_false (crease_project_load_images (p, &inputs, problems));
  print_problems (problems);
  g_assert_cmpuint (problems->len, ==, 2);
  g_assert_error (PROBLEM (problems, 0), CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_error (PROBLEM (problems, 1), CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH);
  g_assert_nonnull (inputs.image[2]);
  g_assert_null (inputs.landmarks[2]);
  g_assert_nonnull (inputs.landmarks[0]);
  g_assert_null (inputs.labels);

  /* a saved demo: landmarks and a map, but no photos */
  g_ptr_array_set_size (problems, 0);
  for (int r = 0; r < 3; r++)
    g_clear_pointer (&p->image_path[r], g_free);
  g_assert_false (crease_project_load_images (p, &inputs, problems));
  g_assert_cmpuint (problems->len, ==, 0);
  for (int r = 0; r < 3; r++)
    {
      g_assert_null (inputs.image[r]);
      g_assert_null (inputs.landmarks[r]);
    }
  g_assert_null (inputs.labels);
  assert_same_params (&inputs.params, &p->params);
  crease_inputs_clear (&inputs);
  tree_clear (&t);
}

/* ---- atomic save ---- */

static char *
dir_listing (const char *dir)
{
  g_autoptr (GPtrArray) names = g_ptr_array_new_with_free_func (g_free);
  GDir *d = g_dir_open (dir, 0, NULL);
  const char *name;

  while ((name = g_dir_read_name (d)) != NULL)
    g_ptr_array_add (names, g_strdup (name));
  g_dir_close (d);
  g_ptr_array_sort (names, compare_names);
  g_ptr_array_add (names, NULL);
  return g_strjoinv (" ", (char **) names->pdata);
}

static void
test_save_over_directory (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *target = NULL, *before = NULL, *after = NULL;

  tree_init (&t);
  p = full_project (&t);
  target = g_build_filename (t.root, "dir.crease", NULL);
  g_assert_cmpint (g_mkdir (target, 0755), ==, 0);
  before = dir_listing (t.root);
  g_assert_false (crease_project_save (p, target, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (error->message, target));
  g_assert_true (g_file_test (target, G_FILE_TEST_IS_DIR));
  after = dir_listing (t.root);
  g_assert_cmpstr (before, ==, after);
  tree_clear (&t);
}

static void
test_save_invalid_keeps_old (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *old = NULL, *now = NULL;

  tree_init (&t);
  p = full_project (&t);
  save_ok (p, t.project);
  old = read_text (t.project);
  p->landmarks[0]->points[3].y = NAN;
  g_assert_false (crease_project_save (p, t.project, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FAILED);
  g_assert_nonnull (strstr (error->message, "source neutral"));
  now = read_text (t.project);
  g_assert_cmpstr (old, ==, now);
  tree_clear (&t);
}

/* A write that fails half way (the file-size limit stops it, as a full disk would)
 * leaves the old file whole and no temporary file behind. */
static void
test_save_failure_keeps_old (void)
{
  const char *path = g_getenv ("CREASE_TEST_PROJECT_PATH");

  if (g_test_subprocess ())
    {
      g_autoptr (CreaseProject) p = crease_project_new ();
      g_autoptr (GError) error = NULL;
      struct rlimit limit = { 4096, 4096 };

      p->labels = crease_labels_new (300, 300);
      for (int i = 0; i < 300 * 300; i++)
        p->labels->data[i] = g_random_int_range (0, 256);
      signal (SIGXFSZ, SIG_IGN);
      g_assert_cmpint (setrlimit (RLIMIT_FSIZE, &limit), ==, 0);
      g_assert_false (crease_project_save (p, path, &error));
      g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
      return;
    }
  else
    {
      Tree t;
      g_autoptr (CreaseProject) p = NULL;
      g_autofree char *old = NULL, *now = NULL, *dir = NULL, *before = NULL, *after = NULL;

      tree_init (&t);
      p = full_project (&t);
      save_ok (p, t.project);
      old = read_text (t.project);
      dir = g_path_get_dirname (t.project);
      before = dir_listing (dir);
      g_setenv ("CREASE_TEST_PROJECT_PATH", t.project, TRUE);
      g_test_trap_subprocess (NULL, 0, G_TEST_SUBPROCESS_DEFAULT);
      g_test_trap_assert_passed ();
      now = read_text (t.project);
      g_assert_cmpstr (old, ==, now);
      after = dir_listing (dir);
      g_assert_cmpstr (before, ==, after);
      tree_clear (&t);
    }
  (void) path;
}

static void
test_save_read_only_dir (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *old = NULL, *now = NULL, *dir = NULL;
  gboolean root = geteuid () == 0;

  tree_init (&t);
  p = full_project (&t);
  save_ok (p, t.project);
  old = read_text (t.project);
  dir = g_path_get_dirname (t.project);
  g_assert_cmpint (g_chmod (dir, 0555), ==, 0);
  p->params.d0 = 1;
  /* root writes into read-only directories (CI runs as root): save as nobody */
  if (root)
    {
      g_assert_cmpint (g_chmod (t.root, 0755), ==, 0);
      g_assert_cmpint (setegid (65534), ==, 0);
      g_assert_cmpint (seteuid (65534), ==, 0);
    }
  g_assert_false (crease_project_save (p, t.project, &error));
  if (root)
    {
      g_assert_cmpint (seteuid (0), ==, 0);
      g_assert_cmpint (setegid (0), ==, 0);
    }
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_cmpint (g_chmod (dir, 0755), ==, 0);
  now = read_text (t.project);
  g_assert_cmpstr (old, ==, now);
  tree_clear (&t);
}

/* crease_project_load_photos (crease-cli synth --project): compact photos, the same
 * problems as crease_project_load_images, and no photo decoded when there is one. */
static void
test_load_photos (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL;
  g_autoptr (GPtrArray) problems = problems_new ();
  CreaseInputs inputs, floats;
  g_autofree guint8 *a = g_malloc (3 * W), *b = g_malloc (3 * W);

  tree_init (&t);
  p = full_project (&t);
  crease_inputs_init (&inputs);
  crease_inputs_init (&floats);
  g_assert_true (crease_project_load_photos (p, &inputs, problems));
  g_assert_cmpuint (problems->len, ==, 0);
  g_assert_true (crease_project_load_images (p, &floats, problems));
  for (int r = 0; r < 3; r++)
    g_assert_true (crease_image_is_compact (inputs.image[r]));
  /* the target whole, pixel for pixel; the map on the source expression's grid */
  g_assert_cmpint (inputs.image[2]->width, ==, W);
  g_assert_cmpint (inputs.image[2]->height, ==, H);
  for (int y = 0; y < H; y++)
    {
      crease_image_get_row (inputs.image[2], y, a);
      crease_image_get_row (floats.image[2], y, b);
      g_assert_cmpmem (a, 3 * W, b, 3 * W);
    }
  g_assert_cmpint (inputs.labels->width, ==, inputs.image[1]->width);
  g_assert_cmpint (inputs.labels->height, ==, inputs.image[1]->height);
  assert_same_params (&inputs.params, &p->params);
  /* the editor's: every photo whole and compact, pixel for pixel the floats */
  {
    CreaseInputs opened;

    crease_inputs_init (&opened);
    g_assert_true (crease_project_open_photos (p, &opened, problems));
    g_assert_cmpuint (problems->len, ==, 0);
    for (int r = 0; r < 3; r++)
      {
        g_assert_true (crease_image_is_compact (opened.image[r]));
        assert_images_same_bytes (opened.image[r], floats.image[r], "an opened photo");
      }
    crease_inputs_clear (&opened);
  }

  /* the broken project of test_load_images: the same two problems, nothing decoded */
  p->landmarks[2]->points[5].x = W + 3;
  write_image (t.image[1], W + 1, H);
  g_ptr_array_set_size (problems, 0);
  g_assert_false (crease_project_load_photos (p, &inputs, problems));
  print_problems (problems);
  g_assert_cmpuint (problems->len, ==, 2);
  g_assert_error (PROBLEM (problems, 0), CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_error (PROBLEM (problems, 1), CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH);
  for (int r = 0; r < 3; r++)
    g_assert_null (inputs.image[r]);
  crease_inputs_clear (&inputs);
  crease_inputs_clear (&floats);
  tree_clear (&t);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/project/round-trip", test_round_trip);
  g_test_add_func ("/project/sequence-round-trip", test_sequence_round_trip);
  g_test_add_func ("/project/load-photos", test_load_photos);
  g_test_add_func ("/project/open-outside", test_open_outside);
  g_test_add_func ("/project/double-slash", test_double_slash);
  g_test_add_func ("/project/round-trip-empty", test_round_trip_empty);
  g_test_add_func ("/project/relative-paths", test_relative_paths);
  g_test_add_func ("/project/load-images", test_load_images);
  g_test_add_func ("/project/save-over-directory", test_save_over_directory);
  g_test_add_func ("/project/save-invalid-keeps-old", test_save_invalid_keeps_old);
  g_test_add_func ("/project/save-failure-keeps-old", test_save_failure_keeps_old);
  g_test_add_func ("/project/save-read-only-dir", test_save_read_only_dir);
  return g_test_run ();
}
