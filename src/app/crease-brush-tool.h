/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The region brush on the source-expression view: paint, erase, fill a closed outline,
 * brush size, and the region map shown as an overlay kept in image space. */
#pragma once

#include "crease-canvas.h"
#include "crease-document.h"

G_BEGIN_DECLS

typedef enum {
  CREASE_BRUSH_PAINT,
  CREASE_BRUSH_ERASE,
  CREASE_BRUSH_FILL,
} CreaseBrushMode;

typedef struct _CreaseBrushTool CreaseBrushTool;

/* Shows @doc's region map on @canvas (always, unless hidden) and paints while set as the
 * canvas's tool (crease_brush_tool_set_active). */
CreaseBrushTool *crease_brush_tool_new (CreaseDocument *doc, CreaseCanvas *canvas);
void crease_brush_tool_free (CreaseBrushTool *tool);
/* TRUE makes the brush the canvas's tool; FALSE only stops drawing its cursor (the caller
 * sets another tool). */
void crease_brush_tool_set_active (CreaseBrushTool *tool, gboolean active);

void crease_brush_tool_set_region (CreaseBrushTool *tool, int region);
int crease_brush_tool_get_region (CreaseBrushTool *tool);
void crease_brush_tool_set_mode (CreaseBrushTool *tool, CreaseBrushMode mode);
/* Radius in image pixels, 1..500. */
void crease_brush_tool_set_radius (CreaseBrushTool *tool, double radius);
double crease_brush_tool_get_radius (CreaseBrushTool *tool);
void crease_brush_tool_set_overlay (CreaseBrushTool *tool, gboolean visible, double opacity);
/* Called with the new radius after [ or ] (for the side panel to follow). */
void crease_brush_tool_set_radius_notify (CreaseBrushTool *tool, void (*func) (double, gpointer),
                                          gpointer data);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseBrushTool, crease_brush_tool_free)

G_END_DECLS
