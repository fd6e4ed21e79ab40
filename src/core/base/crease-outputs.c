/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The outputs of one run: never an input, never each other, written together or not at all. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <glib/gstdio.h>

#include "crease-error.h"
#include "crease-file.h"
#include "crease-outputs.h"

typedef struct {
  char *path;        /* as the user gave it */
  char *canonical;   /* symlinks of the directory resolved */
  char *what;
  gboolean exists;
  dev_t dev;
  ino_t ino;
  mode_t mode;
  uid_t uid;
  gid_t gid;
} Entry;

typedef struct {
  Entry e;
  char *temp;
  int fd;
  int slot;          /* in live_temps, or -1 */
  GBytes *data;
  gboolean renamed;
  gboolean swapped;  /* exchanged with the old file, which the temporary now holds */
  gboolean external; /* the caller writes the temporary (crease_outputs_add_written) */
  gboolean folder;   /* ... and it is a folder of files */
} Output;

struct _CreaseOutputs {
  GArray *inputs;    /* of Entry */
  GArray *outputs;   /* of Output */
};

/* @path with its directory's symbolic links and "..", "." resolved; the file itself may
 * not exist yet (a symbolic link as the last part is followed when it resolves). */
static char *
canonical_path (const char *path)
{
  g_autofree char *abs = g_canonicalize_filename (path, NULL);
  g_autofree char *dir = g_path_get_dirname (abs);
  g_autofree char *base = g_path_get_basename (abs);
  g_autofree char *real_dir = NULL;
  char *real;

  real = realpath (abs, NULL);
  if (real != NULL)
    {
      char *copy = g_strdup (real);

      free (real);
      return copy;
    }
  real = realpath (dir, NULL);
  real_dir = g_strdup (real != NULL ? real : dir);
  free (real);
  return g_build_filename (real_dir, base, NULL);
}

static void
entry_init (Entry *e, const char *path, const char *what)
{
  GStatBuf st;

  e->path = g_strdup (path);
  e->canonical = canonical_path (path);
  e->what = g_strdup (what);
  e->exists = g_stat (path, &st) == 0;
  if (e->exists)
    {
      e->dev = st.st_dev;
      e->ino = st.st_ino;
      e->mode = st.st_mode;
      e->uid = st.st_uid;
      e->gid = st.st_gid;
    }
}

/* ---- temporaries removed on SIGINT, SIGTERM and SIGHUP ---- */

/* The temporaries of this process not yet renamed, for the signal handler: fixed slots
 * that it reads without locking (a run has two or three outputs). */
#define MAX_LIVE_TEMPS 16
static char *volatile live_temps[MAX_LIVE_TEMPS];

static int
live_temp_add (char *path)
{
  for (int i = 0; i < MAX_LIVE_TEMPS; i++)
    if (live_temps[i] == NULL)
      {
        live_temps[i] = path;
        return i;
      }
  return -1;
}

static void
live_temp_remove (int slot)
{
  if (slot >= 0)
    live_temps[slot] = NULL;
}

/* Async-signal-safe: unlink and raise only. */
static void
on_fatal_signal (int sig)
{
  for (int i = 0; i < MAX_LIVE_TEMPS; i++)
    if (live_temps[i] != NULL)
      unlink (live_temps[i]);
  signal (sig, SIG_DFL);
  raise (sig);
}

void
crease_outputs_remove_on_signals (void)
{
  static const int sigs[] = { SIGINT, SIGTERM, SIGHUP };
  struct sigaction sa;

  memset (&sa, 0, sizeof sa);
  sa.sa_handler = on_fatal_signal;
  sigemptyset (&sa.sa_mask);
  for (guint i = 0; i < G_N_ELEMENTS (sigs); i++)
    sigaddset (&sa.sa_mask, sigs[i]);
  for (guint i = 0; i < G_N_ELEMENTS (sigs); i++)
    sigaction (sigs[i], &sa, NULL);
}

/* Temporaries are named ".NAME.crease-PID-XXXXXX": those beside @dir/@base of a process
 * that no longer runs (killed by SIGKILL, or a crash) are removed. A PID taken again
 * by another process keeps its file: never a live run's temporary removed. */
static void
remove_stale_temps (const char *dir, const char *base)
{
  g_autofree char *prefix = g_strdup_printf (".%s.crease-", base);
  g_autoptr (GDir) d = g_dir_open (dir, 0, NULL);
  const char *name;

  while (d != NULL && (name = g_dir_read_name (d)) != NULL)
    {
      const char *p = name + strlen (prefix);
      char *end = NULL;
      guint64 pid;

      if (!g_str_has_prefix (name, prefix) || !g_ascii_isdigit (*p))
        continue;
      pid = g_ascii_strtoull (p, &end, 10);
      if (*end != '-' || strlen (end + 1) != 6 || pid == 0 || pid > G_MAXINT
          || (pid_t) pid == getpid ())
        continue;
      if (kill ((pid_t) pid, 0) != 0 && errno == ESRCH)
        {
          g_autofree char *path = g_build_filename (dir, name, NULL);

          g_unlink (path);
        }
    }
}

void
crease_path_remove_folder (const char *path)
{
  g_autoptr (GDir) dir = g_dir_open (path, 0, NULL);
  const char *name;

  while (dir != NULL && (name = g_dir_read_name (dir)) != NULL)
    {
      g_autofree char *file = g_build_filename (path, name, NULL);

      g_unlink (file);
    }
  g_rmdir (path);
}

static void
entry_clear (Entry *e)
{
  g_free (e->path);
  g_free (e->canonical);
  g_free (e->what);
}

static gboolean
entry_same (const Entry *a, const Entry *b)
{
  if (a->exists && b->exists)
    return a->dev == b->dev && a->ino == b->ino;
  return g_strcmp0 (a->canonical, b->canonical) == 0;
}

gboolean
crease_path_same_file (const char *a, const char *b)
{
  Entry ea = { 0 }, eb = { 0 };
  gboolean same;

  if (a == NULL || b == NULL)
    return FALSE;
  entry_init (&ea, a, "");
  entry_init (&eb, b, "");
  same = entry_same (&ea, &eb);
  entry_clear (&ea);
  entry_clear (&eb);
  return same;
}

CreaseOutputs *
crease_outputs_new (void)
{
  CreaseOutputs *o = g_new0 (CreaseOutputs, 1);

  o->inputs = g_array_new (FALSE, TRUE, sizeof (Entry));
  o->outputs = g_array_new (FALSE, TRUE, sizeof (Output));
  return o;
}

void
crease_outputs_free (CreaseOutputs *o)
{
  if (o == NULL)
    return;
  for (guint i = 0; i < o->inputs->len; i++)
    entry_clear (&g_array_index (o->inputs, Entry, i));
  for (guint i = 0; i < o->outputs->len; i++)
    {
      Output *out = &g_array_index (o->outputs, Output, i);

      if (out->fd >= 0)
        g_close (out->fd, NULL);
      if (!out->renamed && out->temp != NULL && out->folder)
        crease_path_remove_folder (out->temp);
      else if (!out->renamed && out->temp != NULL)
        g_unlink (out->temp);
      live_temp_remove (out->slot);
      g_free (out->temp);
      g_clear_pointer (&out->data, g_bytes_unref);
      entry_clear (&out->e);
    }
  g_array_unref (o->inputs);
  g_array_unref (o->outputs);
  g_free (o);
}

void
crease_outputs_add_input (CreaseOutputs *o, const char *path, const char *what)
{
  Entry e = { 0 };

  g_return_if_fail (o != NULL && what != NULL);
  if (path == NULL)
    return;
  entry_init (&e, path, what);
  g_array_append_val (o->inputs, e);
}

static gboolean check_clash (CreaseOutputs *o, const Entry *e, GError **error);

gboolean
crease_outputs_check_input (CreaseOutputs *o, const char *path, const char *what,
                            GError **error)
{
  Entry e = { 0 };

  g_return_val_if_fail (o != NULL && what != NULL, FALSE);
  if (path == NULL)
    return TRUE;
  entry_init (&e, path, what);
  for (guint i = 0; i < o->outputs->len; i++)
    {
      const Output *out = &g_array_index (o->outputs, Output, i);

      if (entry_same (&e, &out->e))
        {
          g_autofree char *name = g_filename_display_name (out->e.path);

          g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
                       _("Refusing to write %s %s: it is %s, an input of this run; choose "
                       "another name, so that the input is not overwritten"), out->e.what,
                       name, what);
          entry_clear (&e);
          return FALSE;
        }
    }
  g_array_append_val (o->inputs, e);
  return TRUE;
}

static gboolean
check_clash (CreaseOutputs *o, const Entry *e, GError **error)
{
  g_autofree char *name = g_filename_display_name (e->path);

  for (guint i = 0; i < o->inputs->len; i++)
    {
      const Entry *in = &g_array_index (o->inputs, Entry, i);

      if (entry_same (e, in))
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
                       _("Refusing to write %s %s: it is %s, an input of this run; choose "
                       "another name, so that the input is not overwritten"), e->what, name,
                       in->what);
          return FALSE;
        }
    }
  for (guint i = 0; i < o->outputs->len; i++)
    {
      const Output *out = &g_array_index (o->outputs, Output, i);

      if (entry_same (e, &out->e))
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
                       _("Refusing to write %s %s: it is also %s; give the two different "
                       "names"), e->what, name, out->e.what);
          return FALSE;
        }
    }
  return TRUE;
}

/* The rename at the end would replace a directory's entry, a FIFO or a device node
 * (/dev/null!) with a file: an existing output must be a regular file. */
static gboolean
check_kind (const Entry *e, GError **error)
{
  GStatBuf st;
  const char *kind;
  g_autofree char *name = NULL;

  if (!e->exists || g_stat (e->path, &st) != 0 || (kind = crease_file_kind (&st)) == NULL)
    return TRUE;
  name = g_filename_display_name (e->path);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
               _("Refusing to write %s %s: it is %s, not a file; name a file"), e->what, name,
               kind);
  return FALSE;
}

int
crease_outputs_add (CreaseOutputs *o, const char *path, const char *what, GError **error)
{
  g_autofree char *name = NULL, *dir = NULL, *base = NULL;
  Output out = { 0 };

  g_return_val_if_fail (o != NULL && path != NULL && what != NULL, -1);

  entry_init (&out.e, path, what);
  if (!check_clash (o, &out.e, error) || !check_kind (&out.e, error))
    {
      entry_clear (&out.e);
      return -1;
    }
  /* The temporary is beside the output, so that the rename is atomic (one file system),
   * and named after it and this process, so that a user can tell what it is. */
  dir = g_path_get_dirname (path);
  base = g_path_get_basename (path);
  remove_stale_temps (dir, base);
  out.temp = g_strdup_printf ("%s/.%s.crease-%d-XXXXXX", dir, base, (int) getpid ());
  /* Known to the signal handler before the file is made: a signal taken on the return from
   * open() would leave it otherwise. Until then the name, this process's, names no file. */
  out.slot = live_temp_add (out.temp);
  /* A new file gets the umask's mode; a replaced one keeps its mode, owner and group (the
   * owner only where this process may give it). */
  out.fd = g_mkstemp_full (out.temp, O_RDWR | O_CLOEXEC, 0666);
  if (out.fd >= 0 && out.e.exists)
    {
      if (fchown (out.fd, out.e.uid, out.e.gid) != 0 && fchown (out.fd, -1, out.e.gid) != 0)
        out.e.mode &= ~(mode_t) (S_ISUID | S_ISGID);
      fchmod (out.fd, out.e.mode & 07777);
    }
  if (out.fd < 0)
    {
      int saved = errno;

      live_temp_remove (out.slot);
      out.slot = -1;
      name = g_filename_display_name (path);
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s %s: %s"), what,
                   name, g_strerror (saved));
      out.renamed = TRUE;   /* nothing to remove */
    }
  g_array_append_val (o->outputs, out);
  return out.fd < 0 ? -1 : (int) o->outputs->len - 1;
}

int
crease_outputs_add_written (CreaseOutputs *o, const char *path, const char *what,
                            gboolean folder, GError **error)
{
  Output out = { 0 };

  g_return_val_if_fail (o != NULL && path != NULL && what != NULL, -1);

  entry_init (&out.e, path, what);
  if (!check_clash (o, &out.e, error) || (!folder && !check_kind (&out.e, error)))
    {
      entry_clear (&out.e);
      return -1;
    }
  out.fd = -1;
  out.slot = -1;
  out.external = TRUE;
  out.folder = folder;
  g_array_append_val (o->outputs, out);
  return (int) o->outputs->len - 1;
}

void
crease_outputs_set_written (CreaseOutputs *o, int index, const char *temp)
{
  Output *out;
  mode_t mask = umask (0);

  umask (mask);
  g_return_if_fail (o != NULL && index >= 0 && (guint) index < o->outputs->len);
  out = &g_array_index (o->outputs, Output, index);
  g_return_if_fail (out->external && out->temp == NULL);
  out->temp = g_strdup (temp);
  if (out->e.exists && !out->folder)
    g_chmod (temp, out->e.mode & 0777);
  else
    g_chmod (temp, (out->folder ? 0777 : 0666) & ~mask);
  if (!out->folder)
    out->slot = live_temp_add (out->temp);
}

void
crease_outputs_set_data (CreaseOutputs *o, int index, GBytes *data)
{
  Output *out;

  g_return_if_fail (o != NULL && index >= 0 && (guint) index < o->outputs->len);
  out = &g_array_index (o->outputs, Output, index);
  g_clear_pointer (&out->data, g_bytes_unref);
  out->data = data;
}

static gboolean
write_all (Output *out, GError **error)
{
  gsize len = 0, done = 0;
  const guint8 *p = out->data ? g_bytes_get_data (out->data, &len) : NULL;

  while (done < len)
    {
      gssize n = write (out->fd, p + done, len - done);

      if (n < 0 && errno == EINTR)
        continue;
      if (n < 0)
        goto fail;
      done += n;
    }
  if (fsync (out->fd) != 0)
    goto fail;
  if (!g_close (out->fd, NULL))
    {
      out->fd = -1;
      goto fail;
    }
  out->fd = -1;
  return TRUE;

fail:
  {
    int saved = errno;
    g_autofree char *name = g_filename_display_name (out->e.path);

    g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s %s: %s"), out->e.what,
                 name, g_strerror (saved));
    return FALSE;
  }
}

/* A temporary the caller wrote is on disk before it takes the output's name. */
static gboolean
sync_written (Output *out, GError **error)
{
  g_autofree char *name = NULL;
  int fd, saved;

  if (out->folder)
    return TRUE;
  fd = g_open (out->temp, O_RDONLY | O_CLOEXEC, 0);
  if (fd >= 0 && fsync (fd) == 0)
    {
      close (fd);
      return TRUE;
    }
  saved = errno;
  if (fd >= 0)
    close (fd);
  name = g_filename_display_name (out->e.path);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s %s: %s"), out->e.what,
               name, g_strerror (saved));
  return FALSE;
}

/* Puts @out's temporary in place: an existing output is exchanged with it (the old file
 * then under the temporary's name, to undo or remove), a new one renamed. A folder is
 * renamed only (an existing one is replaced only when empty, nothing of it lost). */
static gboolean
put_in_place (Output *out, gboolean *no_exchange)
{
  if (out->folder)
    return g_rename (out->temp, out->e.path) == 0;
  if (out->e.exists && !*no_exchange)
    {
      if (renameat2 (AT_FDCWD, out->temp, AT_FDCWD, out->e.path, RENAME_EXCHANGE) == 0)
        {
          out->swapped = TRUE;
          return TRUE;
        }
      if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP && errno != ENOENT)
        return FALSE;
      /* a file system without exchange (or the old file gone): a plain rename */
      *no_exchange = errno != ENOENT;
    }
  return g_rename (out->temp, out->e.path) == 0;
}

/* Undoes put_in_place(): the old file back, or the new one removed. FALSE when an old
 * file was replaced by a plain rename and is lost. */
static gboolean
take_back (Output *out)
{
  if (out->folder)
    {
      if (g_rename (out->e.path, out->temp) != 0)
        return FALSE;
      if (out->e.exists)
        g_mkdir (out->e.path, out->e.mode & 07777);
      return TRUE;
    }
  if (out->swapped)
    {
      if (renameat2 (AT_FDCWD, out->temp, AT_FDCWD, out->e.path, RENAME_EXCHANGE) != 0)
        return FALSE;
      out->swapped = FALSE;
      return TRUE;
    }
  if (out->e.exists)
    return FALSE;
  g_unlink (out->e.path);
  return TRUE;
}

gboolean
crease_outputs_commit (CreaseOutputs *o, GError **error)
{
  gboolean no_exchange = FALSE;
  guint done = 0;

  g_return_val_if_fail (o != NULL, FALSE);

  for (guint i = 0; i < o->outputs->len; i++)
    {
      Output *out = &g_array_index (o->outputs, Output, i);

      g_return_val_if_fail (!out->external || out->temp != NULL, FALSE);
      if (!(out->external ? sync_written (out, error) : write_all (out, error)))
        return FALSE;
    }
  /* All or nothing: when one cannot be put in place (a sticky folder where another user
   * owns it, a folder removed), those already in place are taken back. An output on a
   * file system that cannot exchange two names is renamed plainly, and cannot be. */
  for (; done < o->outputs->len; done++)
    {
      Output *out = &g_array_index (o->outputs, Output, done);

      if (!put_in_place (out, &no_exchange))
        {
          int saved = errno;
          g_autofree char *name = g_filename_display_name (out->e.path);
          const Output *lost = NULL;

          while (done-- > 0)
            if (!take_back (&g_array_index (o->outputs, Output, done)))
              lost = &g_array_index (o->outputs, Output, done);
          if (lost == NULL)
            g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
                         _("Cannot write %s %s: %s; no output was changed"), out->e.what,
                         name, g_strerror (saved));
          else
            {
              g_autofree char *lost_name = g_filename_display_name (lost->e.path);

              g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
                           _("Cannot write %s %s: %s; %s %s was already replaced (its file "
                           "system cannot exchange files)"), out->e.what, name,
                           g_strerror (saved), lost->e.what, lost_name);
            }
          return FALSE;
        }
    }
  for (guint i = 0; i < o->outputs->len; i++)
    {
      Output *out = &g_array_index (o->outputs, Output, i);

      if (out->swapped)
        g_unlink (out->temp);    /* the old file */
      out->renamed = TRUE;
      live_temp_remove (out->slot);
      out->slot = -1;
    }
  return TRUE;
}
