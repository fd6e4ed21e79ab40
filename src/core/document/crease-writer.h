/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Writing files on a thread of their own, one after another, so that the editor's main
 * loop never waits for an encoder or a disk. */
#pragma once

#include "crease-project.h"

G_BEGIN_DECLS

typedef struct _CreaseWriter CreaseWriter;

/* Runs on the writer's thread. It may read only what @data owns (a snapshot: nothing
 * the caller changes afterwards can reach it). */
typedef gboolean (*CreaseWriteFunc) (gpointer data, GError **error);
/* Runs in the main context of the thread that made the writer, once the write is done:
 * @error is NULL when it succeeded. */
typedef void (*CreaseWrittenFunc) (const GError *error, gpointer user_data);

/* (transfer full) A writer; its thread starts with the first job. */
CreaseWriter *crease_writer_new (void);

/* Waits for the job being written and every one queued, then frees. The "done"
 * callbacks not yet run are dropped (their @user_data may be going away too). */
void crease_writer_free (CreaseWriter *writer);

/* Queues @write (@data taken over, freed by @free_data on the writer's thread or here),
 * then @done (nullable) with @user_data, freed by @free_user_data (nullable) after @done
 * or when @done is dropped. A job of the same @tag (nullable: none) still waiting is
 * dropped for this one, without its @done: the newer supersedes it. A job already being
 * written is never interrupted. */
void crease_writer_queue (CreaseWriter *writer, const char *tag, CreaseWriteFunc write,
                          gpointer data, GDestroyNotify free_data, CreaseWrittenFunc done,
                          gpointer user_data, GDestroyNotify free_user_data);

/* crease_project_save() of @project (taken over: a snapshot) to @path on @writer's
 * thread, then @done as crease_writer_queue (never superseded). */
void crease_project_queue_save (CreaseWriter *writer, CreaseProject *project, const char *path,
                                CreaseWrittenFunc done, gpointer user_data,
                                GDestroyNotify free_user_data);
/* The same, and once @project is saved, @then (nullable) with @then_data in the same job
 * on the writer's thread (its error is the job's); @then_data is freed there by
 * @free_then_data (nullable), whether @then ran or not. */
void crease_project_queue_save_full (CreaseWriter *writer, CreaseProject *project,
                                     const char *path, CreaseWriteFunc then,
                                     gpointer then_data, GDestroyNotify free_then_data,
                                     CreaseWrittenFunc done, gpointer user_data,
                                     GDestroyNotify free_user_data);

/* TRUE while a job is queued or being written. */
gboolean crease_writer_busy (CreaseWriter *writer);

/* Waits until every job queued is written, then runs the "done" callbacks still due,
 * here (for a window closing, or a quit, that must not lose a write in flight). */
void crease_writer_flush (CreaseWriter *writer);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseWriter, crease_writer_free)

G_END_DECLS
