/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The window's document as a file: open, save, save as, recent files, the changed mark
 * in the title, asking before changes are lost, autosave and recovery, export. */
#pragma once

#include "crease-window.h"

G_BEGIN_DECLS

typedef struct _CreaseWindowProject CreaseWindowProject;

/* From crease-window.c: class_init, init (after the document exists), dispose. */
void _crease_window_project_class_init (GtkWidgetClass *widget_class);
void _crease_window_project_init (CreaseWindow *window);
void _crease_window_project_dispose (CreaseWindow *window);

/* The .crease file of the document, or NULL while it has none. */
const char *_crease_window_get_project_path (CreaseWindow *window);
/* Opens the .crease file @path in place of the document (the caller asked about unsaved
 * changes). A file that cannot be read leaves the document as it was; a damaged one
 * opens what it can, with a message saying what is wrong. One naming photos outside its
 * folder is opened only once the user agreed to a question (answered later, the document
 * kept until then). Returns FALSE on the first. */
gboolean crease_window_open_project (CreaseWindow *window, const char *path);
/* The same once unsaved changes are asked about (at once without any). */
void _crease_window_open_project_asking (CreaseWindow *window, const char *path);

/* Saves the document to @path as Save As does once a name is chosen, without the
 * chooser; a failure is said in the message bar. */
void crease_window_save_project (CreaseWindow *window, const char *path);

typedef enum { CREASE_EXPORT_RESULT, CREASE_EXPORT_REPORT, CREASE_EXPORT_SHEET } CreaseExportKind;

/* Exports to @path as the Export action of @kind does once a name is chosen, without the
 * chooser: the result of the method shown (PNG or JPEG), its report, or the comparison
 * sheet (@no_title: without its title line). What is exported is taken now; the file is
 * written on a thread, atomically, while the message bar says "Exporting…" and the
 * export actions wait, then says that it is there, or why not. FALSE, with the reason
 * said, when no export can start now (no exact result yet, or one still being written). */
gboolean crease_window_export_file (CreaseWindow *window, CreaseExportKind kind,
                                    const char *path, gboolean no_title);

/* When a recovery copy left by a crash exists and no other window offers it, claims it
 * and offers it in the message bar; TRUE then. */
gboolean crease_window_offer_recovery (CreaseWindow *window);

/* Runs @then once unsaved changes are saved or the user chose to drop them; not at all
 * when cancelled. Without changes, at once. */
void _crease_window_confirm_discard (CreaseWindow *window, void (*then) (CreaseWindow *window));

/* TRUE when the document changed since it was opened or saved. */
gboolean _crease_window_is_modified (CreaseWindow *window);
/* The document as it stands counts as unchanged (photos opened from the command line:
 * nothing the user made yet). */
void _crease_window_mark_unchanged (CreaseWindow *window);

/* (nullable) The editor's settings; NULL when the schema is not installed (then the
 * defaults apply). */
GSettings *crease_window_get_settings (CreaseWindow *window);

/* In crease-window-recent.c: the Open Recent menu made again from the settings, and
 * @path put first in them. */
void _crease_window_rebuild_recent_menu (CreaseWindow *window);
void _crease_window_remember_recent (CreaseWindow *window, const char *path);

/* In crease-window-export.c: the export actions and their keys. */
void _crease_window_export_class_init (GtkWidgetClass *widget_class);

G_END_DECLS
