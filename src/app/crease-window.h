/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The main window: four views, header bar, side panel, the live result. */
#pragma once

#include <gtk/gtk.h>

#include "crease-canvas.h"
#include "crease-document.h"
#include "crease-landmark-tool.h"
#include "crease-side-panel.h"
#include "crease-worker.h"

G_BEGIN_DECLS

#define CREASE_TYPE_WINDOW (crease_window_get_type ())
G_DECLARE_FINAL_TYPE (CreaseWindow, crease_window, CREASE, WINDOW, GtkApplicationWindow)

/* Signal "result-shown" (guint64 generation): a worker result was put on screen (its
 * textures set; the next frame paints them). */

CreaseWindow *crease_window_new (GtkApplication *app);
/* Loads the built-in demo; on failure shows why in the window. */
void crease_window_load_demo (CreaseWindow *window);
/* Opens up to three photos as source neutral, source expression, target neutral. */
void crease_window_open_files (CreaseWindow *window, GFile **files, int n_files);
/* Replaces the document by @inputs (copied), clearing the history. */
void crease_window_load_inputs (CreaseWindow *window, const CreaseInputs *inputs);
/* Shows @message in the window's message bar (@error: red, else blue). */
void crease_window_show_message (CreaseWindow *window, const char *message, gboolean error);

/* The message shown, or "" when none. */
const char *crease_window_get_message (CreaseWindow *window);

CreaseDocument *crease_window_get_document (CreaseWindow *window);
CreaseCanvas *crease_window_get_canvas (CreaseWindow *window, CreaseRole role);
CreaseLandmarkTool *crease_window_get_landmark_tool (CreaseWindow *window, CreaseRole role);
/* The generation of the last request given to the worker, and of the result on screen. */
guint64 crease_window_get_submitted (CreaseWindow *window);
guint64 crease_window_get_shown (CreaseWindow *window);
/* (transfer none) The last good result, or NULL. */
const CreaseResult *crease_window_get_result (CreaseWindow *window);
CreaseSidePanel *crease_window_get_side_panel (CreaseWindow *window);
CreaseWorker *crease_window_get_worker (CreaseWindow *window);
/* Main-thread time spent handing the last result over (textures, labels), in ms. */
double crease_window_get_last_handover_ms (CreaseWindow *window);

G_END_DECLS
