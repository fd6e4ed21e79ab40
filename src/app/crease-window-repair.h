/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The editor's side of the repairs (doc/algorithm.md §1, §3, §9): marks, message, Apply
 * Repairs. Part of CreaseWindow (crease-window-private.h). */
#pragma once

#include "crease-window.h"
#include "crease-worker.h"

G_BEGIN_DECLS

/* Installs win.apply-repairs. */
void _crease_window_repair_class_init (GtkWidgetClass *widget_class);
/* Draws the result's repair marks on the result view; after the views are set up. */
void _crease_window_repair_init (CreaseWindow *window);
void _crease_window_repair_dispose (CreaseWindow *window);
/* After the window's result changed (NULL too): marks the repaired landmarks in every
 * view and, once per new set of repairs, names them in the message with an Apply
 * Repairs button. @reduction: the result's (Apply Repairs only from an exact one). */
void _crease_window_show_repairs (CreaseWindow *window, int reduction);
/* Marks the fold of a refused run (@reply, NULL: none) where it is to be mended. */
void _crease_window_set_folded (CreaseWindow *window, const CreaseWorkerReply *reply);
/* (transfer full) The message of a run that failed. */
char *_crease_window_failure_text (CreaseWindow *window, const CreaseWorkerReply *reply);

G_END_DECLS
