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

/* Properties (read-only unless said):
 *   "busy" (gboolean): a result for the document as it stands is being computed;
 *   "result-generation" (guint64): the request last answered, by a result or a refusal
 *     (each request to the worker gets the next number);
 *   "message" (string): what the message bar says, "" when it is hidden;
 *   "suggested-regions" (int): regions proposed by Suggest Regions awaiting Accept or
 *     Discard, 0 when none;
 *   "detecting" (gboolean): a landmark detection or region suggestion is running;
 *   "mouth-overlay" (gboolean): the mouth filled from the source (doc/algorithm.md §10) is
 *     outlined on the result now (asked for, filled, the result current, not in Diff);
 *   "figures-pending" (gboolean): the side panel does not show the last result's figures
 *     yet (CorD, λ): they follow the frame that paints its picture;
 *   "preview-reduction" (int, read-write): the factor by which drag previews shrink the
 *     photos, 0 (the default) to choose it from the result view's zoom; "tool",
 *     "result-mode" (string, read-write): the win.tool and win.result-mode states.
 * Signals:
 *   "result-shown" (guint64 generation, CreaseResult *result): a worker result was put on
 *     screen (its textures set; the next frame paints them); @result is the window's,
 *     valid during the emission;
 *   "landmarks-detected" (const char *summary): a detection's landmarks were applied;
 *     @summary is what the message bar says of it, "" when nothing needed saying. */

CreaseWindow *crease_window_new (GtkApplication *app);
/* Loads the built-in demo; on failure shows why in the window. */
void crease_window_load_demo (CreaseWindow *window);
/* Opens up to three photos as source neutral, source expression, target neutral. */
void crease_window_open_files (CreaseWindow *window, GFile **files, int n_files);
/* What the command line and a drop give: a project alone opens as a project, once unsaved
 * changes are asked about (one beside other files is refused, said why); anything else
 * as photos (crease_window_open_files()). */
void crease_window_open_given (CreaseWindow *window, GFile **files, int n_files);
/* Replaces the document by @inputs (copied), clearing the history. */
void crease_window_load_inputs (CreaseWindow *window, const CreaseInputs *inputs);
/* Shows @message in the window's message bar (@error: red, else blue). */
void crease_window_show_message (CreaseWindow *window, const char *message, gboolean error);

/* The message shown, or "" when none. */
const char *crease_window_get_message (CreaseWindow *window);

CreaseDocument *crease_window_get_document (CreaseWindow *window);
/* The landmark tool of a photo view, whose drag can be driven without a pointer. */
CreaseLandmarkTool *crease_window_get_landmark_tool (CreaseWindow *window, CreaseRole role);

G_END_DECLS
