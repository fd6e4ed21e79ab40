/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Landmark editing on one input view: hover, select, drag, box select, group move/scale/
 * rotate, nudge, mirror to the symmetric partner, three-click placement, fold and repair
 * marks. */
#pragma once

#include "crease-canvas.h"
#include "crease-document.h"

G_BEGIN_DECLS

typedef struct _CreaseLandmarkTool CreaseLandmarkTool;

/* Draws on @canvas (always) and handles its events while set as the canvas's tool
 * (crease_landmark_tool_activate). Edits go to @role of @doc. */
CreaseLandmarkTool *crease_landmark_tool_new (CreaseDocument *doc, CreaseRole role,
                                              CreaseCanvas *canvas);
void crease_landmark_tool_free (CreaseLandmarkTool *tool);
void crease_landmark_tool_activate (CreaseLandmarkTool *tool);

void crease_landmark_tool_set_mirror (CreaseLandmarkTool *tool, gboolean mirror);
/* Marks @indices (of int, nullable: clears) in red with @reason beneath. */
/* While a detection runs on its photo, the view says so instead of asking for the three
 * placement clicks, and takes none. */
void crease_landmark_tool_set_detecting (CreaseLandmarkTool *tool, gboolean detecting);
/* What the view asks of the user (the next placement click), or NULL. */
const char *crease_landmark_tool_get_prompt (CreaseLandmarkTool *tool);
void crease_landmark_tool_set_folded (CreaseLandmarkTool *tool, const GArray *indices,
                                      const char *reason);

/* Marks where the last result's repairs (doc/algorithm.md §1, §3) put the landmarks
 * that differ from the document's: a ring on each and a line to its repaired place.
 * @repaired (nullable: clears) is copied. */
void crease_landmark_tool_set_repaired (CreaseLandmarkTool *tool,
                                        const CreaseLandmarks *repaired);
/* Whether any marked landmark differs from the document's. */
gboolean crease_landmark_tool_has_repairs (CreaseLandmarkTool *tool);

/* The size of the landmark markers (dots, rings, the hit area) at @zoom (view pixels per
 * image pixel), as a factor of their size at 60 % and over: it shrinks with the zoom below
 * that, to 0.45 at 27 % and under, so that the markers of neighbouring landmarks of a
 * large photo fitted to the window do not merge. */
double crease_landmark_marker_scale (double zoom);

/* The path a pointer drag takes, for the benchmark: select @index alone and start moving
 * it, move it to image point @to (repeatable), finish. */
void crease_landmark_tool_begin_move (CreaseLandmarkTool *tool, int index);
void crease_landmark_tool_move_to (CreaseLandmarkTool *tool, CreasePoint to);
void crease_landmark_tool_end_move (CreaseLandmarkTool *tool);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseLandmarkTool, crease_landmark_tool_free)

G_END_DECLS
