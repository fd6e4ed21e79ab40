/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The side panel: result mode, CorD figures, parameters, regions (names, λ), brush, landmarks. */
#pragma once

#include <gtk/gtk.h>

#include "crease-brush-tool.h"
#include "crease-document.h"

G_BEGIN_DECLS

#define CREASE_TYPE_SIDE_PANEL (crease_side_panel_get_type ())
G_DECLARE_FINAL_TYPE (CreaseSidePanel, crease_side_panel, CREASE, SIDE_PANEL, GtkWidget)

/* Properties (notified): "mirror", "overlay-visible", "overlay-on-result", "mouth-on-result"
 * (boolean), "overlay-opacity" (double), "compare" (string: the two methods compared,
 * "dawf,eri" at first). */

void crease_side_panel_setup (CreaseSidePanel *panel, CreaseDocument *doc, CreaseBrushTool *brush);
/* Shows CorD and CorD0 of @result (nullable: none yet), overall and per region, and when
 * it was made, in @ms from the edit to the result, or from opening the photos when
 * @opened; @reduction > 1 marks a reduced drag preview. */
void crease_side_panel_show_region_names (CreaseSidePanel *panel, const CreaseResult *result);
void crease_side_panel_show_result (CreaseSidePanel *panel, const CreaseResult *result,
                                    double ms, gboolean opened, int reduction);
/* Dims every figure and says why they are out of date (@reason nullable: the next result
 * clears the marks). */
/* Presses the panel's Paint, Erase or Fill button (which sets the brush's mode). */
void crease_side_panel_set_brush_mode (CreaseSidePanel *panel, CreaseBrushMode mode);
void crease_side_panel_set_stale (CreaseSidePanel *panel, const char *reason);
/* TRUE while the DaWF figures are marked out of date. */
gboolean crease_side_panel_get_stale (CreaseSidePanel *panel);
void crease_side_panel_set_radius (CreaseSidePanel *panel, double radius);
gboolean crease_side_panel_get_mirror (CreaseSidePanel *panel);
gboolean crease_side_panel_get_overlay_visible (CreaseSidePanel *panel);
gboolean crease_side_panel_get_overlay_on_result (CreaseSidePanel *panel);
double crease_side_panel_get_overlay_opacity (CreaseSidePanel *panel);
/* The outline of the mouth filled from the source (doc/algorithm.md §10) asked for on the result. */
gboolean crease_side_panel_get_mouth_on_result (CreaseSidePanel *panel);
/* The two methods picked in the Compare drop-downs (each one of crease_mappings). */
void crease_side_panel_get_pair (CreaseSidePanel *panel, CreaseMethods *first,
                                 CreaseMethods *second);

G_END_DECLS
