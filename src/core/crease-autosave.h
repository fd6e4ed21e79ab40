/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The editor's recovery copy: where it lives, writing, finding and discarding it. */
#pragma once

#include "crease-project.h"

G_BEGIN_DECLS

/* Returns (transfer full) the recovery copy's file name:
 * g_get_user_cache_dir()/crease/autosave.crease. Its companion autosave.ini (same folder)
 * names the project it is a copy of. */
char *crease_autosave_path (void);

/* Writes @project as the recovery copy (atomically, creating the folder), remembering
 * @origin (nullable: a document never saved), the .crease file it was opened from or
 * last saved to. Fails with CREASE_ERROR_IO naming the file. */
gboolean crease_autosave_write (const CreaseProject *project, const char *origin,
                                GError **error);

/* TRUE when a recovery copy exists. @origin (nullable) gets (transfer full) the project
 * it is a copy of, or NULL; @when (nullable) (transfer full) when it was written. */
gboolean crease_autosave_find (char **origin, GDateTime **when);

/* Deletes the recovery copy and its companion; nothing to delete is no error. */
void crease_autosave_discard (void);

G_END_DECLS
