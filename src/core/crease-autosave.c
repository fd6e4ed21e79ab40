/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The editor's recovery copy in the user's cache folder (written, found, discarded). */
#include "config.h"

#include <errno.h>
#include <glib/gstdio.h>

#include "crease-autosave.h"
#include "crease-error.h"

#define GROUP "autosave"

static char *
autosave_dir (void)
{
  return g_build_filename (g_get_user_cache_dir (), "crease", NULL);
}

char *
crease_autosave_path (void)
{
  g_autofree char *dir = autosave_dir ();

  return g_build_filename (dir, "autosave.crease", NULL);
}

static char *
info_path (void)
{
  g_autofree char *dir = autosave_dir ();

  return g_build_filename (dir, "autosave.ini", NULL);
}

gboolean
crease_autosave_write (const CreaseProject *project, const char *origin, GError **error)
{
  g_autofree char *dir = autosave_dir ();
  g_autofree char *path = crease_autosave_path ();
  g_autofree char *info = info_path ();
  g_autoptr (GKeyFile) kf = g_key_file_new ();
  g_autoptr (GError) local = NULL;

  g_return_val_if_fail (project != NULL, FALSE);

  if (g_mkdir_with_parents (dir, 0700) != 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, "Cannot create the folder %s: %s",
                   dir, g_strerror (errno));
      return FALSE;
    }
  /* The companion first: a copy found without its own companion would be taken for a
   * copy of whatever the last one named. */
  g_key_file_set_string (kf, GROUP, "origin", origin ? origin : "");
  if (!g_key_file_save_to_file (kf, info, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, "Cannot write %s: %s", info,
                   local->message);
      return FALSE;
    }
  return crease_project_save (project, path, error);
}

gboolean
crease_autosave_find (char **origin, GDateTime **when)
{
  g_autofree char *path = crease_autosave_path ();
  g_autofree char *info = info_path ();
  g_autoptr (GKeyFile) kf = g_key_file_new ();
  GStatBuf st;

  if (origin)
    *origin = NULL;
  if (when)
    *when = NULL;
  if (g_stat (path, &st) != 0 || !S_ISREG (st.st_mode))
    return FALSE;
  if (when)
    *when = g_date_time_new_from_unix_local (st.st_mtime);
  if (origin && g_key_file_load_from_file (kf, info, G_KEY_FILE_NONE, NULL))
    {
      g_autofree char *o = g_key_file_get_string (kf, GROUP, "origin", NULL);

      if (o != NULL && *o != '\0')
        *origin = g_steal_pointer (&o);
    }
  return TRUE;
}

void
crease_autosave_discard (void)
{
  g_autofree char *path = crease_autosave_path ();
  g_autofree char *info = info_path ();

  g_unlink (path);
  g_unlink (info);
}
