/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of what the editor adds to projects: document <-> project round trip (every
 * field), opening broken projects into a document, and the autosave recovery copy. */
#include "config.h"

#include <math.h>
#include <string.h>

#include <glib/gstdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include "crease-autosave.h"
#include "crease-document-project.h"
#include "crease-error.h"
#include "test-util.h"

#define W 40
#define H 30

typedef struct {
  char *dir;
  char *photo[3];
} Photos;

static void
photos_init (Photos *p)
{
  g_autoptr (GError) error = NULL;

  p->dir = g_dir_make_tmp ("crease-autosave-XXXXXX", &error);
  g_assert_no_error (error);
  for (int r = 0; r < 3; r++)
    {
      g_autoptr (CreaseImage) image = crease_image_new (W, H, 3);
      g_autofree char *name = g_strdup_printf ("photo%d.png", r);

      for (gsize i = 0; i < 3 * crease_image_n_pixels (image); i++)
        image->data[i] = (i * (7 + r) + 3 * r) % 256;
      p->photo[r] = g_build_filename (p->dir, name, NULL);
      g_assert_true (crease_image_save (image, p->photo[r], &error));
      g_assert_no_error (error);
    }
}

static void
remove_tree (const char *path)
{
  g_autoptr (GDir) dir = g_dir_open (path, 0, NULL);
  const char *name;

  while (dir && (name = g_dir_read_name (dir)))
    {
      g_autofree char *child = g_build_filename (path, name, NULL);

      if (g_file_test (child, G_FILE_TEST_IS_DIR))
        remove_tree (child);
      else
        g_unlink (child);
    }
  g_rmdir (path);
}

static void
photos_clear (Photos *p)
{
  remove_tree (p->dir);
  g_free (p->dir);
  for (int r = 0; r < 3; r++)
    g_free (p->photo[r]);
}

static CreaseLandmarks *
make_landmarks (int seed)
{
  CreaseLandmarks *lm = crease_landmarks_new (CREASE_N_IBUG);

  for (int i = 0; i < lm->n; i++)
    lm->points[i] = (CreasePoint) { 2 + (i * 7 + seed) % (W - 4) + 0.25,
                                    2 + (i * 5 + 3 * seed) % (H - 4) + 0.5 };
  return lm;
}

/* A document with all three photos from files, landmarks, a painted map, two names and
 * non-default parameters. (transfer full) */
static CreaseDocument *
make_document (const Photos *p)
{
  CreaseDocument *doc = crease_document_new ();
  CreaseParams params;
  g_autoptr (GError) error = NULL;

  for (int r = 0; r < 3; r++)
    {
      g_autoptr (CreaseImage) image = crease_image_load (p->photo[r], &error);
      g_autoptr (CreaseLandmarks) lm = make_landmarks (r);

      g_assert_no_error (error);
      g_assert_true (crease_document_set_photo (doc, r, image, lm, p->photo[r], &error));
      g_assert_no_error (error);
    }
  crease_document_paint (doc, (CreasePoint) { 5, 5 }, (CreasePoint) { 15, 9 }, 2.5, 3);
  crease_document_paint (doc, (CreasePoint) { 30, 20 }, (CreasePoint) { 30, 20 }, 3, 7);
  crease_document_set_region_name (doc, 3, "right nasolabial fold");
  crease_document_set_region_name (doc, 7, "forehead “lines”");
  params = *crease_document_get_params (doc);
  params.d0 = 7.5;
  params.eri_sigma = 2;
  params.eri_epsilon = 0.5;
  params.lambda_override[3] = 0.8;
  crease_document_set_params (doc, &params, NULL);
  return doc;
}

/* Every field the document has, compared one by one. */
static void
assert_documents_equal (CreaseDocument *a, CreaseDocument *b)
{
  const CreaseParams *pa = crease_document_get_params (a), *pb = crease_document_get_params (b);

  for (int r = 0; r < 3; r++)
    {
      g_assert_cmpstr (crease_document_get_path (a, r), ==, crease_document_get_path (b, r));
      /* a photo opened again is compact (crease_project_open_photos()): its pixels */
      assert_images_same_bytes (crease_document_get_image (a, r), crease_document_get_image (b, r),
                                "a photo");
      g_assert_true (crease_landmarks_equal (crease_document_get_landmarks (a, r),
                                             crease_document_get_landmarks (b, r)));
    }
  g_assert_true (crease_labels_equal (crease_document_get_labels (a),
                                      crease_document_get_labels (b)));
  for (int r = 1; r <= CREASE_DOCUMENT_MAX_REGIONS; r++)
    g_assert_cmpstr (crease_document_get_region_name (a, r), ==,
                     crease_document_get_region_name (b, r));
  g_assert_cmpfloat (pa->d0, ==, pb->d0);
  g_assert_cmpfloat (pa->eri_sigma, ==, pb->eri_sigma);
  g_assert_cmpfloat (pa->eri_epsilon, ==, pb->eri_epsilon);
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    {
      g_assert_cmpint (isnan (pa->lambda_override[r]), ==, isnan (pb->lambda_override[r]));
      if (!isnan (pa->lambda_override[r]))
        g_assert_cmpfloat (pa->lambda_override[r], ==, pb->lambda_override[r]);
    }
}

/* Opens @path as the editor does into a new document. (transfer full) */
static CreaseDocument *
open_document (const char *path, GPtrArray *problems)
{
  CreaseInputs inputs;
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseProject) project = NULL;
  CreaseDocument *doc = crease_document_new ();

  crease_inputs_init (&inputs);
  project = crease_project_open (path, &inputs, TRUE, problems, &error);
  g_assert_no_error (error);
  g_assert_nonnull (project);
  crease_document_load_project (doc, project, &inputs);
  crease_inputs_clear (&inputs);
  return doc;
}

static void
test_round_trip (void)
{
  Photos p;
  g_autoptr (CreaseDocument) doc = NULL, back = NULL;
  g_autoptr (CreaseProject) project = NULL;
  g_autoptr (GError) error = NULL;
  g_autoptr (GPtrArray) problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autofree char *path = NULL, *sub = NULL;
  const CreaseLabels *labels;

  photos_init (&p);
  doc = make_document (&p);
  labels = crease_document_get_labels (doc);
  /* The two strokes really are in the map, with their values. */
  g_assert_cmpint (labels->data[5 * W + 5], ==, 3);
  g_assert_cmpint (labels->data[20 * W + 30], ==, 7);

  project = crease_document_to_project (doc);
  /* In a subfolder: the photos are stored as "../photoN.png". */
  sub = g_build_filename (p.dir, "sub", NULL);
  g_assert_cmpint (g_mkdir (sub, 0755), ==, 0);
  path = g_build_filename (sub, "doc.crease", NULL);
  g_assert_true (crease_project_save (project, path, &error));
  assert_strict_json_file (path);
  g_assert_no_error (error);

  back = open_document (path, problems);
  g_assert_cmpuint (problems->len, ==, 0);
  assert_documents_equal (doc, back);
  /* Opened with an empty history: the first undo would otherwise unname regions. */
  g_assert_false (crease_document_can_undo (back));
  g_assert_false (crease_document_can_redo (back));
  photos_clear (&p);
}

static void
test_defaults_not_written (void)
{
  Photos p;
  g_autoptr (CreaseDocument) doc = crease_document_new ();
  g_autoptr (CreaseProject) project = NULL;
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseImage) image = NULL;

  photos_init (&p);
  image = crease_image_load (p.photo[1], &error);
  g_assert_no_error (error);
  g_assert_true (crease_document_set_photo (doc, CREASE_ROLE_SE, image, NULL, p.photo[1], &error));
  /* An unpainted map and "Region r" names are not saved: the file says "nothing". */
  project = crease_document_to_project (doc);
  g_assert_null (project->labels);
  for (int r = 1; r <= CREASE_PROJECT_MAX_NAMES; r++)
    g_assert_null (project->region_name[r]);
  g_assert_null (project->image_path[0]);
  g_assert_cmpstr (project->image_path[1], ==, p.photo[1]);
  g_assert_false (crease_project_is_demo (project));
  photos_clear (&p);
}

static void
test_moved_photo (void)
{
  Photos p;
  g_autoptr (CreaseDocument) doc = NULL, back = NULL;
  g_autoptr (CreaseProject) project = NULL;
  g_autoptr (GError) error = NULL;
  g_autoptr (GPtrArray) problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autofree char *path = NULL, *moved = NULL, *before = NULL, *after = NULL;

  photos_init (&p);
  doc = make_document (&p);
  project = crease_document_to_project (doc);
  path = g_build_filename (p.dir, "doc.crease", NULL);
  g_assert_true (crease_project_save (project, path, &error));
  assert_strict_json_file (path);
  g_assert_true (g_file_get_contents (path, &before, NULL, NULL));
  moved = g_strconcat (p.photo[2], ".moved", NULL);
  g_assert_cmpint (g_rename (p.photo[2], moved), ==, 0);

  back = open_document (path, problems);
  /* The problem names the missing photo; the rest is kept; the file is untouched. */
  g_assert_cmpuint (problems->len, ==, 1);
  g_assert_nonnull (strstr (((GError *) problems->pdata[0])->message, "photo2.png"));
  g_assert_null (crease_document_get_image (back, CREASE_ROLE_TN));
  g_assert_null (crease_document_get_path (back, CREASE_ROLE_TN));
  g_assert_null (crease_document_get_landmarks (back, CREASE_ROLE_TN));
  for (int r = 0; r < 2; r++)
    {
      g_assert_cmpstr (crease_document_get_path (back, r), ==, p.photo[r]);
      g_assert_true (crease_landmarks_equal (crease_document_get_landmarks (back, r),
                                             crease_document_get_landmarks (doc, r)));
    }
  g_assert_true (crease_labels_equal (crease_document_get_labels (back),
                                      crease_document_get_labels (doc)));
  g_assert_cmpstr (crease_document_get_region_name (back, 3), ==, "right nasolabial fold");
  g_assert_cmpfloat (crease_document_get_params (back)->d0, ==, 7.5);
  g_assert_true (g_file_get_contents (path, &after, NULL, NULL));
  g_assert_cmpstr (before, ==, after);
  g_rename (moved, p.photo[2]);
  photos_clear (&p);
}

static void
test_bad_names_kept_rest (void)
{
  Photos p;
  g_autoptr (CreaseDocument) back = NULL;
  g_autoptr (GPtrArray) problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autofree char *path = NULL, *json = NULL;
  g_autoptr (GError) error = NULL;

  photos_init (&p);
  path = g_build_filename (p.dir, "hand.crease", NULL);
  /* Names that are not strings and a d0 out of range: those parts fall back to their
   * defaults, the photo and the other name still load. */
  json = g_strdup_printf ("{\"format\": 1, \"images\": {\"source-expression\": \"photo1.png\"},"
                          " \"regions\": {\"names\": {\"2\": \"brow\", \"4\": 17}},"
                          " \"parameters\": {\"d0\": -3, \"eri_sigma\": 1.5}}");
  g_assert_true (g_file_set_contents (path, json, -1, &error));
  back = open_document (path, problems);
  g_assert_cmpuint (problems->len, >=, 1);
  g_assert_nonnull (crease_document_get_image (back, CREASE_ROLE_SE));
  g_assert_cmpstr (crease_document_get_path (back, CREASE_ROLE_SE), ==, p.photo[1]);
  g_assert_cmpstr (crease_document_get_region_name (back, 2), ==, "brow");
  g_assert_cmpstr (crease_document_get_region_name (back, 4), ==, "Region 4");
  g_assert_cmpfloat (crease_document_get_params (back)->d0, ==, 5.0);
  g_assert_cmpfloat (crease_document_get_params (back)->eri_sigma, ==, 1.5);
  photos_clear (&p);
}

static void
test_demo_project (void)
{
  g_autoptr (CreaseProject) project = crease_project_new ();

  g_assert_true (crease_project_is_demo (project));
  project->image_path[2] = g_strdup ("/x.png");
  g_assert_false (crease_project_is_demo (project));
}

/* Deletes every copy and lock in the cache folder: each test starts with none. */
static void
clear_cache (void)
{
  g_autofree char *dir = g_build_filename (g_get_user_cache_dir (), "crease", NULL);

  remove_tree (dir);
}

static CreaseAutosave *
new_slot (void)
{
  g_autoptr (GError) error = NULL;
  CreaseAutosave *slot = crease_autosave_new (&error);

  g_assert_no_error (error);
  g_assert_nonnull (slot);
  return slot;
}

static void
test_autosave_path (void)
{
  g_autoptr (CreaseAutosave) a = NULL, b = NULL;
  g_autofree char *dir = g_build_filename (g_get_user_cache_dir (), "crease", NULL);
  g_autofree char *folder = NULL, *name = NULL;

  clear_cache ();
  a = new_slot ();
  b = new_slot ();
  folder = g_path_get_dirname (crease_autosave_get_path (a));
  name = g_path_get_basename (crease_autosave_get_path (a));
  g_assert_cmpstr (folder, ==, dir);
  g_assert_true (g_str_has_prefix (name, "autosave-"));
  g_assert_true (g_str_has_suffix (name, ".crease"));
  /* One copy per window: two slots never share a file. */
  g_assert_cmpstr (crease_autosave_get_path (a), !=, crease_autosave_get_path (b));
}

static void
test_autosave_cycle (void)
{
  Photos p;
  g_autoptr (CreaseDocument) doc = NULL, back = NULL;
  g_autoptr (CreaseProject) project = NULL;
  g_autoptr (GError) error = NULL;
  g_autoptr (GPtrArray) problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autoptr (CreaseAutosave) slot = NULL;
  const char *path;
  g_autofree char *origin = NULL;
  g_autoptr (GDateTime) when = NULL;

  clear_cache ();
  photos_init (&p);
  slot = new_slot ();
  path = crease_autosave_get_path (slot);
  g_assert_false (crease_autosave_find (slot, &origin, &when));
  g_assert_null (origin);
  g_assert_null (when);

  doc = make_document (&p);
  project = crease_document_to_project (doc);
  g_assert_true (crease_autosave_write (slot, project, "/home/x/face.crease", &error));
  g_assert_no_error (error);
  g_assert_true (g_file_test (path, G_FILE_TEST_IS_REGULAR));
  assert_strict_json_file (path);
  g_assert_true (crease_autosave_find (slot, &origin, &when));
  g_assert_cmpstr (origin, ==, "/home/x/face.crease");
  g_assert_nonnull (when);

  /* Recovery: the copy in the cache folder opens into the same document, its photos
   * found through paths relative to the cache folder. */
  back = open_document (path, problems);
  g_assert_cmpuint (problems->len, ==, 0);
  assert_documents_equal (doc, back);

  /* A later copy of an unsaved document forgets the old origin. */
  g_clear_pointer (&origin, g_free);
  g_assert_true (crease_autosave_write (slot, project, NULL, &error));
  g_assert_true (crease_autosave_find (slot, &origin, NULL));
  g_assert_null (origin);

  /* The companion has the size rule of every input: one over 64 KiB is not read (the copy
   * is still found). A FIFO or a directory in its place is not read either. */
  {
    g_autofree char *stem = g_strndup (path, strlen (path) - strlen (".crease"));
    g_autofree char *info = g_strconcat (stem, ".ini", NULL);
    g_autoptr (GString) big = g_string_new ("[autosave]\norigin=/home/x/big.crease\n");

    g_assert_true (g_str_has_suffix (path, ".crease"));
    g_assert_true (g_file_test (info, G_FILE_TEST_IS_REGULAR));
    while (big->len <= 64 << 10)
      g_string_append (big, "# padding padding padding padding padding padding padding\n");
    g_assert_true (g_file_set_contents (info, big->str, big->len, NULL));
    g_assert_true (crease_autosave_find (slot, &origin, NULL));
    g_assert_null (origin);
    g_assert_cmpint (g_unlink (info), ==, 0);
    g_assert_cmpint (mkfifo (info, 0600), ==, 0);
    g_assert_true (crease_autosave_find (slot, &origin, NULL));
    g_assert_null (origin);
  }

  crease_autosave_discard (slot);
  g_assert_false (g_file_test (path, G_FILE_TEST_EXISTS));
  g_assert_false (crease_autosave_find (slot, NULL, NULL));
  /* Discarding nothing is fine. */
  crease_autosave_discard (slot);
  photos_clear (&p);
}

static void
write_demo (CreaseAutosave *slot, const char *origin, double d0)
{
  g_autoptr (CreaseProject) project = crease_project_new ();
  g_autoptr (GError) error = NULL;

  project->params.d0 = d0;
  g_assert_true (crease_autosave_write (slot, project, origin, &error));
  g_assert_no_error (error);
}

static double
d0_of (const char *path)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (GPtrArray) problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autoptr (CreaseProject) project = crease_project_load (path, problems, &error);

  g_assert_no_error (error);
  return project->params.d0;
}

/* Two windows: each its own copy; discarding one keeps the other; a copy is offered only
 * once its owner is gone, and to one claimer at a time. */
static void
test_autosave_two_windows (void)
{
  g_autoptr (CreaseAutosave) a = NULL, b = NULL, claimed = NULL;
  g_autofree char *origin = NULL;
  g_autofree char *b_path = NULL;

  clear_cache ();
  a = new_slot ();
  b = new_slot ();
  write_demo (a, "/x/a.crease", 3);
  write_demo (b, "/x/b.crease", 7);
  g_assert_cmpfloat (d0_of (crease_autosave_get_path (a)), ==, 3);
  g_assert_cmpfloat (d0_of (crease_autosave_get_path (b)), ==, 7);
  /* Both owners live: nothing is an orphan. */
  g_assert_false (crease_autosave_orphan_exists ());
  g_assert_null (crease_autosave_claim_orphan ());

  crease_autosave_discard (a);
  g_assert_false (g_file_test (crease_autosave_get_path (a), G_FILE_TEST_EXISTS));
  g_assert_true (crease_autosave_find (b, &origin, NULL));
  g_assert_cmpstr (origin, ==, "/x/b.crease");
  g_clear_pointer (&origin, g_free);

  /* b's owner goes without discarding: its copy is an orphan, claimed once. */
  b_path = g_strdup (crease_autosave_get_path (b));
  g_clear_pointer (&b, crease_autosave_free);
  g_assert_true (crease_autosave_orphan_exists ());
  claimed = crease_autosave_claim_orphan ();
  g_assert_nonnull (claimed);
  g_assert_cmpstr (crease_autosave_get_path (claimed), ==, b_path);
  g_assert_true (crease_autosave_find (claimed, &origin, NULL));
  g_assert_cmpstr (origin, ==, "/x/b.crease");
  g_assert_null (crease_autosave_claim_orphan ());
  g_assert_false (crease_autosave_orphan_exists ());
  /* Released unrestored, it is an orphan again; discarded, it is gone. */
  g_clear_pointer (&claimed, crease_autosave_free);
  claimed = crease_autosave_claim_orphan ();
  g_assert_nonnull (claimed);
  crease_autosave_discard (claimed);
  g_clear_pointer (&claimed, crease_autosave_free);
  g_assert_false (crease_autosave_orphan_exists ());
}

/* A process that dies with a copy written (no free, no discard: a crash) leaves it to be
 * claimed; the copy of a window alive meanwhile is never the one offered. */
static void
test_autosave_crash (void)
{
  g_autoptr (CreaseAutosave) live = NULL, claimed = NULL;
  g_autofree char *origin = NULL;

  if (g_test_subprocess ())
    {
      CreaseAutosave *slot = new_slot ();

      write_demo (slot, "/x/crashed.crease", 9);
      _exit (0);   /* the lock goes with the process, the copy stays */
    }
  clear_cache ();
  live = new_slot ();
  write_demo (live, "/x/live.crease", 2);
  g_test_trap_subprocess (NULL, 0, G_TEST_SUBPROCESS_DEFAULT);
  g_test_trap_assert_passed ();

  claimed = crease_autosave_claim_orphan ();
  g_assert_nonnull (claimed);
  g_assert_cmpstr (crease_autosave_get_path (claimed), !=, crease_autosave_get_path (live));
  g_assert_true (crease_autosave_find (claimed, &origin, NULL));
  g_assert_cmpstr (origin, ==, "/x/crashed.crease");
  g_assert_cmpfloat (d0_of (crease_autosave_get_path (claimed)), ==, 9);
  g_assert_null (crease_autosave_claim_orphan ());
  g_assert_true (crease_autosave_find (live, NULL, NULL));
}

static void
test_autosave_unwritable (void)
{
  g_autofree char *dir = g_build_filename (g_get_user_cache_dir (), "crease", NULL);
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseAutosave) slot = NULL;

  /* A file where the folder should be: an IO error naming it, no crash, nothing found. */
  clear_cache ();
  g_assert_cmpint (g_mkdir_with_parents (g_get_user_cache_dir (), 0700), ==, 0);
  g_assert_true (g_file_set_contents (dir, "not a folder", -1, NULL));
  slot = crease_autosave_new (&error);
  g_assert_null (slot);
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (error->message, dir));
  g_assert_null (crease_autosave_claim_orphan ());
  g_unlink (dir);
}

int
main (int argc, char **argv)
{
  gboolean child = FALSE;
  g_autofree char *cache = NULL;
  int status;

  /* A cache folder of our own, set before GLib reads it: the user's recovery copy is
   * never touched. A test's subprocess (a crash) shares its parent's. (G_TEST_OPTION_
   * ISOLATE_DIRS would also hide the MIME database gdk-pixbuf needs to read the photos.) */
  for (int i = 1; i < argc; i++)
    child |= g_str_equal (argv[i], "--GTestSubprocess");
  if (!child)
    {
      cache = g_dir_make_tmp ("crease-cache-XXXXXX", NULL);
      g_assert_nonnull (cache);
      g_setenv ("XDG_CACHE_HOME", cache, TRUE);
    }
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/document-project/round-trip", test_round_trip);
  g_test_add_func ("/document-project/defaults-not-written", test_defaults_not_written);
  g_test_add_func ("/document-project/moved-photo", test_moved_photo);
  g_test_add_func ("/document-project/bad-parts", test_bad_names_kept_rest);
  g_test_add_func ("/document-project/demo", test_demo_project);
  g_test_add_func ("/autosave/path", test_autosave_path);
  g_test_add_func ("/autosave/cycle", test_autosave_cycle);
  g_test_add_func ("/autosave/two-windows", test_autosave_two_windows);
  g_test_add_func ("/autosave/crash", test_autosave_crash);
  g_test_add_func ("/autosave/unwritable", test_autosave_unwritable);
  status = g_test_run ();
  if (cache)
    remove_tree (cache);
  return status;
}
