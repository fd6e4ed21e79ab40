/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The window's project state, shared by crease-window-project.c (opening, the title,
 * recovery) and crease-window-save.c (saving, autosave, asking before changes are lost). */
#pragma once

#include "crease-autosave.h"
#include "crease-window-private.h"
#include "crease-writer.h"

G_BEGIN_DECLS

struct _CreaseWindowProject {
  char *path;                 /* the .crease file, or NULL */
  gboolean keep_original;     /* opened with problems: Save asks for a new name */
  guint64 saved_revision;     /* the document's revision when opened or saved */
  gboolean loading;           /* our own load: not a "fresh document" */
  GSettings *settings;
  guint autosave_id;
  guint64 autosaved_revision; /* the last copy queued */
  CreaseWriter *writer;       /* saves and autosaves, off the main thread */
  CreaseAutosave *own;        /* this window's recovery copy, once one is written */
  CreaseAutosave *offered;    /* a copy a crash left, claimed to be offered here: neither
                                 restored nor declined, it is kept */
  gboolean offer_shown;       /* ... and the message offering it is on screen */
  gboolean autosave_failed;   /* said once */
  gboolean close_confirmed;
  void (*then) (CreaseWindow *window);   /* after the unsaved-changes question */
  char *then_path;
  char *problems;             /* what a damaged project lacked, kept above later messages */
  GtkWidget *question;        /* the unsaved-changes dialog, while it is open */
  gboolean relabelling;
};

static inline CreaseWindowProject *
state (CreaseWindow *self)
{
  return self->project;
}

/* In crease-window-project.c: the document's name for the title and the questions (its
 * file's, "Demo", "Unsaved document"; NULL on the start page), and the title made again
 * with its changed mark. */
char *_crease_window_display_name (CreaseWindow *window);
void _crease_window_update_title (CreaseWindow *window);

/* In crease-window-save.c: the Save and Save As actions and their keys; the autosave's
 * timer started again from the settings; the recovery copy queued for discarding (its
 * changes saved or dropped); the window's size from the settings; its "close-request"
 * handler; the choosers' filter of .crease files. */
void _crease_window_save_class_init (GtkWidgetClass *widget_class);
void _crease_window_restart_autosave (CreaseWindow *window);
void _crease_window_discard_autosave (CreaseWindow *window);
void _crease_window_restore_size (CreaseWindow *window);
gboolean _crease_window_on_close_request (GtkWindow *window, gpointer data);
GtkFileFilter *_crease_window_project_filter (void);

G_END_DECLS
