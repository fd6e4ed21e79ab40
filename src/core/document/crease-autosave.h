/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The editor's recovery copies, one per window: where they live, writing, finding the
 * ones a crash left behind, discarding. */
#pragma once

#include "crease-project.h"
#include "crease-writer.h"

G_BEGIN_DECLS

/* One window's recovery copy, in g_get_user_cache_dir()/crease/: autosave-ID.crease, its
 * companion autosave-ID.ini naming the project it is a copy of, and autosave-ID.lock,
 * locked (flock) while its owner lives. A copy whose lock nobody holds was left by a
 * process that ended without discarding it (a crash, a kill): an orphan, to be offered.
 * So each window's copy is its own, and a crash of one window never discards another's. */
typedef struct _CreaseAutosave CreaseAutosave;

/* A new slot with an id of its own, locked; no copy is written yet. Fails with
 * CREASE_ERROR_IO naming the folder or file. (transfer full) */
CreaseAutosave *crease_autosave_new (GError **error);

/* Takes over the newest orphan: locked from now on, so that nobody else offers it.
 * (transfer full, nullable: no orphan) */
CreaseAutosave *crease_autosave_claim_orphan (void);
/* TRUE when some copy is an orphan (nothing is claimed). */
gboolean crease_autosave_orphan_exists (void);

/* Drops a reference; the last releases the lock. The copy, if any, stays (it becomes an
 * orphan, offered at the next start); the lock file goes with the copy's absence. */
void crease_autosave_free (CreaseAutosave *autosave);
/* (transfer full) Another reference, for a write queued on another thread. */
CreaseAutosave *crease_autosave_ref (CreaseAutosave *autosave);

/* (transfer none) The copy's file name. */
const char *crease_autosave_get_path (const CreaseAutosave *autosave);

/* Writes @project as the recovery copy (atomically, creating the folder), remembering
 * @origin (nullable: a document never saved), the .crease file it was opened from or
 * last saved to. Fails with CREASE_ERROR_IO naming the file. */
gboolean crease_autosave_write (CreaseAutosave *autosave, const CreaseProject *project,
                                const char *origin, GError **error);

/* crease_autosave_write() on @writer's thread, from @project (taken over: a snapshot
 * nothing else changes), then @done (nullable) with @user_data as crease_writer_queue.
 * A write or discard of this copy still waiting is superseded. */
void crease_autosave_queue_write (CreaseAutosave *autosave, CreaseWriter *writer,
                                  CreaseProject *project, const char *origin,
                                  CreaseWrittenFunc done, gpointer user_data);
/* crease_autosave_discard() on @writer's thread, after the write of this copy in flight;
 * one still waiting is dropped. */
void crease_autosave_queue_discard (CreaseAutosave *autosave, CreaseWriter *writer);

/* crease_project_save() of @project (taken over) to @path on @writer's thread; once it
 * is saved, @autosave's copy (nullable: none) is discarded, in the same job, so that no
 * copy of what is saved outlives the save. @done etc. as crease_writer_queue. */
void crease_autosave_queue_save (CreaseAutosave *autosave, CreaseWriter *writer,
                                 CreaseProject *project, const char *path,
                                 CreaseWrittenFunc done, gpointer user_data,
                                 GDestroyNotify free_user_data);

/* TRUE when the copy exists. @origin (nullable) gets (transfer full) the project it is a
 * copy of, or NULL; @when (nullable) (transfer full) when it was written. */
gboolean crease_autosave_find (const CreaseAutosave *autosave, char **origin, GDateTime **when);

/* Deletes the copy and its companion; nothing to delete is no error. */
void crease_autosave_discard (CreaseAutosave *autosave);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseAutosave, crease_autosave_free)

G_END_DECLS
