/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A run's outputs put in place all or not at all, a replaced file keeping its mode, and no
 * temporary left by a process that died or was stopped by a signal. */
#include "config.h"

#include <errno.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <glib/gstdio.h>

#include "crease-outputs.h"

static char *tmp_dir;

static char *
tmp_path (const char *name)
{
  return g_build_filename (tmp_dir, name, NULL);
}

static void
assert_file (const char *path, const char *contents, mode_t mode)
{
  g_autofree char *now = NULL;
  GStatBuf st;

  g_assert_true (g_file_get_contents (path, &now, NULL, NULL));
  g_assert_cmpstr (now, ==, contents);
  g_assert_cmpint (g_stat (path, &st), ==, 0);
  g_assert_cmpint (st.st_mode & 07777, ==, mode);
}

/* Only @allowed (NULL-terminated) is in @dir: no temporary. */
static void
assert_only (const char *dir, const char *const *allowed)
{
  g_autoptr (GDir) d = g_dir_open (dir, 0, NULL);
  const char *name;

  g_assert_nonnull (d);
  while ((name = g_dir_read_name (d)) != NULL)
    if (!g_strv_contains (allowed, name))
      g_error ("%s was left in %s", name, dir);
}

/* The image is put in place, then the report cannot be: the image must be the old one
 * again (the probe's case: a sticky folder where another user owns the report; here the
 * report's folder is removed between the add and the commit, which fails the same
 * rename as root too). */
static void
test_all_or_nothing (void)
{
  g_autofree char *a = tmp_path ("a"), *b = tmp_path ("b");
  g_autofree char *image = NULL, *report = NULL, *fresh = NULL;
  g_autoptr (GError) error = NULL;
  CreaseOutputs *o = crease_outputs_new ();
  int i, r, f;

  g_assert_cmpint (g_mkdir (a, 0755), ==, 0);
  g_assert_cmpint (g_mkdir (b, 0755), ==, 0);
  image = g_build_filename (a, "out.png", NULL);
  fresh = g_build_filename (a, "new.png", NULL);
  report = g_build_filename (b, "out.json", NULL);
  g_assert_true (g_file_set_contents (image, "old image", -1, NULL));
  g_assert_cmpint (g_chmod (image, 0640), ==, 0);
  i = crease_outputs_add (o, image, "the output image", &error);
  f = crease_outputs_add (o, fresh, "the other image", &error);
  r = crease_outputs_add (o, report, "the report", &error);
  g_assert_no_error (error);
  crease_outputs_set_data (o, i, g_bytes_new_static ("new image", 9));
  crease_outputs_set_data (o, f, g_bytes_new_static ("new", 3));
  crease_outputs_set_data (o, r, g_bytes_new_static ("{}", 2));
  /* the report's temporary and its folder go: its rename fails */
  {
    g_autoptr (GDir) d = g_dir_open (b, 0, NULL);
    const char *name;

    while ((name = g_dir_read_name (d)) != NULL)
      {
        g_autofree char *p = g_build_filename (b, name, NULL);

        g_unlink (p);
      }
  }
  g_assert_cmpint (g_rmdir (b), ==, 0);
  g_assert_false (crease_outputs_commit (o, &error));
  g_assert_nonnull (error);
  g_test_message ("%s", error->message);
  g_assert_nonnull (strstr (error->message, "out.json"));
  g_assert_nonnull (strstr (error->message, "no output was changed"));
  crease_outputs_free (o);
  assert_file (image, "old image", 0640);
  g_assert_false (g_file_test (fresh, G_FILE_TEST_EXISTS));
  assert_only (a, (const char *const []) { "out.png", NULL });
  g_unlink (image);
  g_rmdir (a);
}

/* A replaced output keeps its mode (600 stayed 600, not the umask's 644); a new one gets
 * the umask's. */
static void
test_mode_kept (void)
{
  g_autofree char *kept = tmp_path ("kept.png"), *made = tmp_path ("made.png");
  g_autoptr (GError) error = NULL;
  CreaseOutputs *o = crease_outputs_new ();
  mode_t mask = umask (022);
  int k, m;

  g_assert_true (g_file_set_contents (kept, "old", -1, NULL));
  g_assert_cmpint (g_chmod (kept, 0600), ==, 0);
  k = crease_outputs_add (o, kept, "the output image", &error);
  m = crease_outputs_add (o, made, "the report", &error);
  g_assert_no_error (error);
  crease_outputs_set_data (o, k, g_bytes_new_static ("new", 3));
  crease_outputs_set_data (o, m, g_bytes_new_static ("made", 4));
  g_assert_true (crease_outputs_commit (o, &error));
  g_assert_no_error (error);
  crease_outputs_free (o);
  assert_file (kept, "new", 0600);
  assert_file (made, "made", 0644);
  assert_only (tmp_dir, (const char *const []) { "kept.png", "made.png", NULL });
  umask (mask);
  g_unlink (kept);
  g_unlink (made);
}

/* A temporary of a process that no longer runs (SIGKILL gives it no chance) is removed by
 * the next run to the same output; a live process's is left alone, and so is any other
 * file. */
static void
test_stale_temps (void)
{
  g_autofree char *out = tmp_path ("s.png"), *dead = NULL, *live = NULL, *other = NULL;
  g_autoptr (GError) error = NULL;
  CreaseOutputs *o = crease_outputs_new ();
  GPid pid;
  int status = 0, k;
  char *argv[] = { (char *) "/bin/true", NULL };

  /* a PID that was just freed: the child's */
  g_assert_true (g_spawn_async (NULL, argv, NULL, G_SPAWN_DO_NOT_REAP_CHILD, NULL, NULL, &pid,
                                NULL));
  g_assert_cmpint (waitpid (pid, &status, 0), ==, pid);
  dead = g_strdup_printf ("%s/.s.png.crease-%d-AbC123", tmp_dir, (int) pid);
  live = g_strdup_printf ("%s/.s.png.crease-%d-XyZ789", tmp_dir, (int) getppid ());
  other = g_strdup_printf ("%s/.s.png.mine", tmp_dir);
  g_assert_true (g_file_set_contents (dead, "x", -1, NULL));
  g_assert_true (g_file_set_contents (live, "x", -1, NULL));
  g_assert_true (g_file_set_contents (other, "x", -1, NULL));
  k = crease_outputs_add (o, out, "the output image", &error);
  g_assert_no_error (error);
  g_assert_false (g_file_test (dead, G_FILE_TEST_EXISTS));
  g_assert_true (g_file_test (live, G_FILE_TEST_EXISTS));
  g_assert_true (g_file_test (other, G_FILE_TEST_EXISTS));
  crease_outputs_set_data (o, k, g_bytes_new_static ("s", 1));
  g_assert_true (crease_outputs_commit (o, &error));
  crease_outputs_free (o);
  g_unlink (live);
  g_unlink (other);
  g_unlink (out);
}

/* A child adds and drops an output over and over until SIGTERM or SIGINT comes, at a random
 * moment: no kill may leave its temporary, not even one taken on the return from the
 * open() that made it. */
static void
test_signal_while_adding (void)
{
  g_autofree char *out = tmp_path ("sig.png");
  int left = 0;

  for (int trial = 0; trial < 300; trial++)
    {
      int sig = trial % 2 ? SIGINT : SIGTERM, status = 0;
      g_autoptr (GDir) d = NULL;
      const char *name;
      pid_t pid = fork ();

      g_assert_cmpint (pid, >=, 0);
      if (pid == 0)
        {
          crease_outputs_remove_on_signals ();
          for (;;)
            {
              CreaseOutputs *o = crease_outputs_new ();

              crease_outputs_add (o, out, "the output image", NULL);
              crease_outputs_free (o);
            }
        }
      g_usleep (g_random_int_range (500, 3000));
      g_assert_cmpint (kill (pid, sig), ==, 0);
      g_assert_cmpint (waitpid (pid, &status, 0), ==, pid);
      g_assert_true (WIFSIGNALED (status) && WTERMSIG (status) == sig);
      /* counted before the next child's add removes a dead process's temporaries */
      d = g_dir_open (tmp_dir, 0, NULL);
      while ((name = g_dir_read_name (d)) != NULL)
        {
          g_autofree char *path = tmp_path (name);

          g_test_message ("left by signal %d: %s", sig, name);
          g_unlink (path);
          left++;
        }
    }
  g_assert_cmpint (left, ==, 0);
}

int
main (int argc, char **argv)
{
  int status;

  g_test_init (&argc, &argv, NULL);
  tmp_dir = g_dir_make_tmp ("crease-outputs-XXXXXX", NULL);
  g_test_add_func ("/outputs/all-or-nothing", test_all_or_nothing);
  g_test_add_func ("/outputs/mode-kept", test_mode_kept);
  g_test_add_func ("/outputs/stale-temps", test_stale_temps);
  g_test_add_func ("/outputs/signal-while-adding", test_signal_while_adding);
  status = g_test_run ();
  g_rmdir (tmp_dir);
  return status;
}
