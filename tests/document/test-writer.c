/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the writer thread: jobs in order, the newer of a tag superseding the older
 * still waiting, errors reported, quitting waiting for a write, and a snapshot of the
 * document written as it was when taken while the document is painted meanwhile. */
#include "config.h"

#include <glib/gstdio.h>
#include <string.h>

#include "crease-autosave.h"
#include "crease-document-project.h"
#include "crease-error.h"
#include "crease-tsan.h"
#include "crease-writer.h"

/* A job that waits until the test opens its gate, so that what is queued after it is
 * still waiting, and what the test does meanwhile happens during a write. */
typedef struct {
  GMutex lock;
  GCond cond;
  gboolean started, open;
} Gate;

static gboolean
gate_run (gpointer data, GError **error)
{
  Gate *gate = data;

  crease_mutex_lock (&gate->lock);
  gate->started = TRUE;
  g_cond_broadcast (&gate->cond);
  while (!gate->open)
    crease_cond_wait (&gate->cond, &gate->lock);
  crease_mutex_unlock (&gate->lock);
  return TRUE;
}

static void
gate_wait_started (Gate *gate)
{
  crease_mutex_lock (&gate->lock);
  while (!gate->started)
    crease_cond_wait (&gate->cond, &gate->lock);
  crease_mutex_unlock (&gate->lock);
}

static void
gate_open (Gate *gate)
{
  crease_mutex_lock (&gate->lock);
  gate->open = TRUE;
  g_cond_broadcast (&gate->cond);
  crease_mutex_unlock (&gate->lock);
}

static gboolean
append_run (gpointer data, GError **error)
{
  GString *log = ((gpointer *) data)[0];
  const char *what = ((gpointer *) data)[1];

  g_string_append (log, what);
  return TRUE;
}

static void
queue_append (CreaseWriter *writer, const char *tag, GString *log, const char *what)
{
  gpointer *data = g_new (gpointer, 2);

  data[0] = log;
  data[1] = (gpointer) what;
  crease_writer_queue (writer, tag, append_run, data, g_free, NULL, NULL, NULL);
}

static void
test_order_supersede (void)
{
  g_autoptr (CreaseWriter) writer = crease_writer_new ();
  g_autoptr (GString) log = g_string_new (NULL);
  Gate gate = { 0 };

  crease_writer_queue (writer, "auto", gate_run, &gate, NULL, NULL, NULL, NULL);
  gate_wait_started (&gate);
  /* The gate's job is being written: a job of its tag does not supersede it. */
  queue_append (writer, "auto", log, "a");
  queue_append (writer, NULL, log, "s");
  queue_append (writer, "auto", log, "b");
  queue_append (writer, "auto", log, "c");
  g_assert_true (crease_writer_busy (writer));
  gate_open (&gate);
  crease_writer_flush (writer);
  g_assert_false (crease_writer_busy (writer));
  /* "a" and "b" were superseded by "c" while waiting; the untagged one stays in order. */
  g_assert_cmpstr (log->str, ==, "sc");
}

static void
on_done (const GError *error, gpointer data)
{
  GError **out = data;

  g_assert_null (*out);
  *out = error ? g_error_copy (error) : g_error_new_literal (G_IO_ERROR, 0, "ok");
}

static CreaseProject *
small_project (void)
{
  CreaseProject *project = crease_project_new ();

  project->labels = crease_labels_new (20, 10);
  project->labels->data[5] = 3;
  return project;
}

static void
test_error_reported (void)
{
  g_autoptr (CreaseWriter) writer = crease_writer_new ();
  g_autoptr (GError) got = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-writer-XXXXXX", NULL);
  g_autofree char *path = g_build_filename (dir, "missing", "p.crease", NULL);

  crease_project_queue_save (writer, small_project (), path, on_done, &got, NULL);
  crease_writer_flush (writer);
  g_assert_error (got, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (got->message, path));
  g_rmdir (dir);
}

/* The done callback comes in the main context, not on the writer's thread. */
static void
test_done_in_main_context (void)
{
  g_autoptr (CreaseWriter) writer = crease_writer_new ();
  g_autoptr (GError) got = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-writer-XXXXXX", NULL);
  g_autofree char *path = g_build_filename (dir, "p.crease", NULL);
  gint64 until = g_get_monotonic_time () + 20 * G_USEC_PER_SEC;

  crease_project_queue_save (writer, small_project (), path, on_done, &got, NULL);
  while (got == NULL && g_get_monotonic_time () < until)
    g_main_context_iteration (NULL, TRUE);
  g_assert_nonnull (got);
  g_assert_cmpstr (got->message, ==, "ok");
  g_assert_true (g_file_test (path, G_FILE_TEST_IS_REGULAR));
  g_unlink (path);
  g_rmdir (dir);
}

/* Freeing the writer (a window closing, a quit) waits for the write in flight and the
 * ones queued, and drops what they would say. */
static void
test_free_waits (void)
{
  CreaseWriter *writer = crease_writer_new ();
  g_autoptr (GError) got = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-writer-XXXXXX", NULL);
  g_autofree char *path = g_build_filename (dir, "p.crease", NULL);
  g_autoptr (CreaseProject) back = NULL;
  Gate gate = { 0 };

  crease_writer_queue (writer, NULL, gate_run, &gate, NULL, NULL, NULL, NULL);
  crease_project_queue_save (writer, small_project (), path, on_done, &got, NULL);
  gate_wait_started (&gate);
  g_assert_false (g_file_test (path, G_FILE_TEST_EXISTS));
  gate_open (&gate);
  crease_writer_free (writer);
  g_assert_null (got);
  back = crease_project_load (path, NULL, NULL);
  g_assert_nonnull (back);
  g_assert_nonnull (back->labels);
  g_assert_cmpint (back->labels->data[5], ==, 3);
  g_unlink (path);
  g_rmdir (dir);
}

/* The snapshot owns what it holds: a document painted after the snapshot was taken, and
 * while it waits to be written, is written as it was. */
static void
test_snapshot_immutable (void)
{
  g_autoptr (CreaseDocument) doc = crease_document_new ();
  g_autoptr (CreaseWriter) writer = crease_writer_new ();
  g_autoptr (CreaseLabels) before = NULL;
  g_autoptr (CreaseProject) back = NULL;
  g_autoptr (GError) got = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-writer-XXXXXX", NULL);
  g_autofree char *path = g_build_filename (dir, "p.crease", NULL);
  CreaseInputs in;
  CreaseParams params;
  Gate gate = { 0 };

  crease_inputs_init (&in);
  for (int r = 0; r < 3; r++)
    in.image[r] = crease_image_new (300, 200, 3);
  crease_document_load (doc, &in);
  crease_inputs_clear (&in);
  crease_document_paint (doc, (CreasePoint) { 40, 40 }, (CreasePoint) { 120, 60 }, 12, 2);
  before = crease_labels_copy (crease_document_get_labels (doc));

  crease_writer_queue (writer, NULL, gate_run, &gate, NULL, NULL, NULL, NULL);
  crease_project_queue_save (writer, crease_document_to_project (doc), path, on_done, &got,
                             NULL);
  gate_wait_started (&gate);
  /* Painted, erased, filled and set while the snapshot is queued. */
  crease_document_paint (doc, (CreasePoint) { 30, 30 }, (CreasePoint) { 250, 150 }, 25, 1);
  crease_document_paint (doc, (CreasePoint) { 60, 45 }, (CreasePoint) { 100, 55 }, 10, 0);
  crease_document_fill (doc, 290, 190, 4);
  params = *crease_document_get_params (doc);
  params.d0 = 9;
  crease_document_set_params (doc, &params, NULL);
  g_assert_false (crease_labels_equal (before, crease_document_get_labels (doc)));
  gate_open (&gate);
  crease_writer_flush (writer);
  g_assert_nonnull (got);
  g_assert_cmpstr (got->message, ==, "ok");

  back = crease_project_load (path, NULL, NULL);
  g_assert_nonnull (back);
  g_assert_nonnull (back->labels);
  g_assert_true (crease_labels_equal (back->labels, before));
  g_assert_cmpfloat (back->params.d0, !=, 9);
  g_unlink (path);
  g_rmdir (dir);
}

static CreaseProject *
project_with_d0 (double d0)
{
  CreaseProject *project = small_project ();

  project->params.d0 = d0;
  return project;
}

/* The recovery copy: a newer write supersedes one still waiting; a save discards the copy
 * in its own job, so none outlives it. */
static void
test_autosave_jobs (void)
{
  g_autoptr (CreaseWriter) writer = crease_writer_new ();
  g_autoptr (CreaseAutosave) slot = crease_autosave_new (NULL);
  g_autoptr (CreaseProject) copy = NULL, saved = NULL;
  g_autoptr (GError) got = NULL;
  g_autofree char *dir = g_dir_make_tmp ("crease-writer-XXXXXX", NULL);
  g_autofree char *path = g_build_filename (dir, "p.crease", NULL);
  Gate gate = { 0 };

  g_assert_nonnull (slot);
  crease_writer_queue (writer, NULL, gate_run, &gate, NULL, NULL, NULL, NULL);
  crease_autosave_queue_write (slot, writer, project_with_d0 (3), NULL, on_done, &got);
  crease_autosave_queue_write (slot, writer, project_with_d0 (4), NULL, NULL, NULL);
  gate_open (&gate);
  crease_writer_flush (writer);
  g_assert_null (got);   /* superseded: its done never ran */
  copy = crease_project_load (crease_autosave_get_path (slot), NULL, NULL);
  g_assert_nonnull (copy);
  g_assert_cmpfloat (copy->params.d0, ==, 4);

  crease_project_queue_save (writer, project_with_d0 (5), path, NULL, NULL, NULL);
  crease_autosave_queue_save (slot, writer, project_with_d0 (6), path, on_done, &got, NULL);
  crease_writer_flush (writer);
  g_assert_nonnull (got);
  g_assert_cmpstr (got->message, ==, "ok");
  g_assert_false (g_file_test (crease_autosave_get_path (slot), G_FILE_TEST_EXISTS));
  saved = crease_project_load (path, NULL, NULL);
  g_assert_nonnull (saved);
  g_assert_cmpfloat (saved->params.d0, ==, 6);
  g_unlink (path);
  g_rmdir (dir);
}

static void
remove_cache (const char *cache)
{
  g_autofree char *dir = g_build_filename (cache, "crease", NULL);
  g_autoptr (GDir) d = g_dir_open (dir, 0, NULL);
  const char *name;

  while (d && (name = g_dir_read_name (d)))
    {
      g_autofree char *path = g_build_filename (dir, name, NULL);

      g_unlink (path);
    }
  g_rmdir (dir);
  g_rmdir (cache);
}

int
main (int argc, char **argv)
{
  g_autofree char *cache = g_dir_make_tmp ("crease-cache-XXXXXX", NULL);
  int status;

  /* Recovery copies in a folder of this test's own, set before GLib reads it.
   * (G_TEST_OPTION_ISOLATE_DIRS leaks what it sets under LeakSanitizer.) */
  g_assert_nonnull (cache);
  g_setenv ("XDG_CACHE_HOME", cache, TRUE);
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/writer/autosave-jobs", test_autosave_jobs);
  g_test_add_func ("/writer/order-supersede", test_order_supersede);
  g_test_add_func ("/writer/error-reported", test_error_reported);
  g_test_add_func ("/writer/done-in-main-context", test_done_in_main_context);
  g_test_add_func ("/writer/free-waits", test_free_waits);
  g_test_add_func ("/writer/snapshot-immutable", test_snapshot_immutable);
  status = g_test_run ();
  remove_cache (cache);
  return status;
}
