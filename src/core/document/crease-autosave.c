/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The editor's recovery copies in the user's cache folder, one per window (written,
 * found, claimed after a crash, discarded). */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <errno.h>
#include <fcntl.h>
#include <glib/gstdio.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include "crease-autosave.h"
#include "crease-error.h"
#include "crease-file.h"
#include "crease-tsan.h"

#define GROUP "autosave"
#define PREFIX "autosave-"
#define SUFFIX ".crease"

struct _CreaseAutosave {
  char *id;
  char *path;     /* DIR/autosave-ID.crease */
  char *info;     /* DIR/autosave-ID.ini */
  char *lock;     /* DIR/autosave-ID.lock */
  int fd;         /* of the lock file, locked */
  gint refs;
};

static char *
autosave_dir (void)
{
  return g_build_filename (g_get_user_cache_dir (), "crease", NULL);
}

static char *
file_of (const char *id, const char *suffix)
{
  g_autofree char *dir = autosave_dir ();
  g_autofree char *name = g_strconcat (PREFIX, id, suffix, NULL);

  return g_build_filename (dir, name, NULL);
}

/* Opens and locks @id's lock file without waiting: -1 when its owner lives (EWOULDBLOCK)
 * or it cannot be opened (@error set, nullable). */
static int
lock_id (const char *id, GError **error)
{
  g_autofree char *lock = file_of (id, ".lock");
  int fd = g_open (lock, O_RDWR | O_CREAT | O_CLOEXEC, 0600);

  if (fd < 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
                   _("Cannot create the autosave lock %s: %s"),
                   lock, g_strerror (errno));
      return -1;
    }
  if (flock (fd, LOCK_EX | LOCK_NB) != 0)
    {
      close (fd);
      return -1;
    }
  return fd;
}

static CreaseAutosave *
slot_new (const char *id, int fd)
{
  CreaseAutosave *self = g_new0 (CreaseAutosave, 1);

  self->id = g_strdup (id);
  self->path = file_of (id, SUFFIX);
  self->info = file_of (id, ".ini");
  self->lock = file_of (id, ".lock");
  self->fd = fd;
  self->refs = 1;
  return self;
}

CreaseAutosave *
crease_autosave_new (GError **error)
{
  g_autofree char *dir = autosave_dir ();
  g_autofree char *id = g_uuid_string_random ();
  int fd;

  if (g_mkdir_with_parents (dir, 0700) != 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot create the folder %s: %s"),
                   dir, g_strerror (errno));
      return NULL;
    }
  fd = lock_id (id, error);
  if (fd < 0)
    {
      if (error && *error == NULL)
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot lock a new autosave in %s"),
                     dir);
      return NULL;
    }
  return slot_new (id, fd);
}

/* The ids of the copies in the folder, with their times, newest first. */
typedef struct {
  char *id;
  gint64 mtime;
} Copy;

static int
newest_first (gconstpointer a, gconstpointer b)
{
  const Copy *x = *(Copy *const *) a, *y = *(Copy *const *) b;

  return (y->mtime > x->mtime) - (y->mtime < x->mtime);
}

static void
copy_free (gpointer data)
{
  Copy *c = data;

  g_free (c->id);
  g_free (c);
}

static GPtrArray *
list_copies (void)
{
  g_autofree char *dir = autosave_dir ();
  g_autoptr (GDir) d = g_dir_open (dir, 0, NULL);
  GPtrArray *copies = g_ptr_array_new_with_free_func (copy_free);
  const char *name;

  while (d && (name = g_dir_read_name (d)))
    {
      g_autofree char *path = NULL;
      GStatBuf st;
      Copy *c;

      if (!g_str_has_prefix (name, PREFIX) || !g_str_has_suffix (name, SUFFIX)
          || strlen (name) <= strlen (PREFIX SUFFIX))
        continue;
      path = g_build_filename (dir, name, NULL);
      if (g_stat (path, &st) != 0 || !S_ISREG (st.st_mode))
        continue;
      c = g_new0 (Copy, 1);
      c->id = g_strndup (name + strlen (PREFIX), strlen (name) - strlen (PREFIX SUFFIX));
      c->mtime = st.st_mtime;
      g_ptr_array_add (copies, c);
    }
  g_ptr_array_sort (copies, newest_first);
  return copies;
}

CreaseAutosave *
crease_autosave_claim_orphan (void)
{
  g_autoptr (GPtrArray) copies = list_copies ();

  for (guint i = 0; i < copies->len; i++)
    {
      const char *id = ((Copy *) copies->pdata[i])->id;
      int fd = lock_id (id, NULL);
      CreaseAutosave *slot;

      if (fd < 0)
        continue;
      slot = slot_new (id, fd);
      /* Its owner may have discarded it and gone between the listing and the lock. */
      if (g_file_test (slot->path, G_FILE_TEST_IS_REGULAR))
        return slot;
      crease_autosave_free (slot);
    }
  return NULL;
}

gboolean
crease_autosave_orphan_exists (void)
{
  g_autoptr (CreaseAutosave) slot = crease_autosave_claim_orphan ();

  return slot != NULL;
}

CreaseAutosave *
crease_autosave_ref (CreaseAutosave *self)
{
  g_return_val_if_fail (self != NULL, NULL);

  g_atomic_int_inc (&self->refs);
  return self;
}

void
crease_autosave_free (CreaseAutosave *self)
{
  if (self == NULL)
    return;
  crease_tsan_release (self);
  if (!g_atomic_int_dec_and_test (&self->refs))
    return;
  crease_tsan_acquire (self);
  if (!g_file_test (self->path, G_FILE_TEST_EXISTS))
    g_unlink (self->lock);
  close (self->fd);
  g_free (self->id);
  g_free (self->path);
  g_free (self->info);
  g_free (self->lock);
  g_free (self);
}

const char *
crease_autosave_get_path (const CreaseAutosave *self)
{
  return self->path;
}

gboolean
crease_autosave_write (CreaseAutosave *self, const CreaseProject *project, const char *origin,
                       GError **error)
{
  g_autofree char *dir = autosave_dir ();
  g_autoptr (GKeyFile) kf = g_key_file_new ();
  g_autoptr (GError) local = NULL;

  g_return_val_if_fail (self != NULL && project != NULL, FALSE);

  if (g_mkdir_with_parents (dir, 0700) != 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot create the folder %s: %s"),
                   dir, g_strerror (errno));
      return FALSE;
    }
  /* The companion first: a copy found without its own companion would be taken for a
   * copy of whatever the last one named. */
  g_key_file_set_string (kf, GROUP, "origin", origin ? origin : "");
  if (!g_key_file_save_to_file (kf, self->info, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s: %s"), self->info,
                   local->message);
      return FALSE;
    }
  return crease_project_save (project, self->path, error);
}

/* The companion as every input: opened once, a regular file, of a bounded size. One
 * that fails is taken as absent: the copy is still offered, of an unnamed document. */
static gboolean
load_info (GKeyFile *kf, const char *path)
{
  g_autofree char *text = NULL;
  gsize len;

  return crease_file_read (path, "autosave companion", CREASE_MAX_AUTOSAVE_INFO_BYTES, &text,
                           &len, NULL)
         && g_key_file_load_from_data (kf, text, len, G_KEY_FILE_NONE, NULL);
}

gboolean
crease_autosave_find (const CreaseAutosave *self, char **origin, GDateTime **when)
{
  g_autoptr (GKeyFile) kf = g_key_file_new ();
  GStatBuf st;

  if (origin)
    *origin = NULL;
  if (when)
    *when = NULL;
  if (g_stat (self->path, &st) != 0 || !S_ISREG (st.st_mode))
    return FALSE;
  if (when)
    *when = g_date_time_new_from_unix_local (st.st_mtime);
  if (origin && load_info (kf, self->info))
    {
      g_autofree char *o = g_key_file_get_string (kf, GROUP, "origin", NULL);

      if (o != NULL && *o != '\0')
        *origin = g_steal_pointer (&o);
    }
  return TRUE;
}

void
crease_autosave_discard (CreaseAutosave *self)
{
  g_unlink (self->path);
  g_unlink (self->info);
}

typedef struct {
  CreaseAutosave *slot;
  CreaseProject *project;   /* NULL: a discard */
  char *origin;
} Job;

static void
job_free (gpointer data)
{
  Job *job = data;

  g_clear_pointer (&job->slot, crease_autosave_free);
  if (job->project != NULL)
    crease_project_free (job->project);
  g_free (job->origin);
  g_free (job);
}

static gboolean
job_run (gpointer data, GError **error)
{
  Job *job = data;

  if (job->project == NULL)
    {
      crease_autosave_discard (job->slot);
      return TRUE;
    }
  return crease_autosave_write (job->slot, job->project, job->origin, error);
}

static void
queue_job (CreaseAutosave *self, CreaseWriter *writer, CreaseProject *project,
           const char *origin, CreaseWrittenFunc done, gpointer user_data)
{
  Job *job = g_new0 (Job, 1);

  job->slot = crease_autosave_ref (self);
  job->project = project;
  job->origin = g_strdup (origin);
  crease_writer_queue (writer, self->path, job_run, job, job_free, done, user_data, NULL);
}

static gboolean
discard_saved (gpointer data, GError **error)
{
  crease_autosave_discard (data);
  return TRUE;
}

void
crease_autosave_queue_save (CreaseAutosave *self, CreaseWriter *writer, CreaseProject *project,
                            const char *path, CreaseWrittenFunc done, gpointer user_data,
                            GDestroyNotify free_user_data)
{
  g_return_if_fail (writer != NULL && project != NULL && path != NULL);

  crease_project_queue_save_full (writer, project, path, self ? discard_saved : NULL,
                                  self ? crease_autosave_ref (self) : NULL,
                                  (GDestroyNotify) crease_autosave_free, done, user_data,
                                  free_user_data);
}

void
crease_autosave_queue_write (CreaseAutosave *self, CreaseWriter *writer, CreaseProject *project,
                             const char *origin, CreaseWrittenFunc done, gpointer user_data)
{
  g_return_if_fail (self != NULL && writer != NULL && project != NULL);
  queue_job (self, writer, project, origin, done, user_data);
}

void
crease_autosave_queue_discard (CreaseAutosave *self, CreaseWriter *writer)
{
  g_return_if_fail (self != NULL && writer != NULL);
  queue_job (self, writer, NULL, NULL, NULL, NULL);
}
