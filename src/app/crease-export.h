/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Exporting a result: the image (PNG or JPEG), the JSON report, and a comparison sheet
 * laid out like the paper's Fig. 7. Needs no display: usable from tests. */
#pragma once

#include <cairo.h>

#include "crease-pipeline.h"

G_BEGIN_DECLS

/* The sheet: a title, then two rows of three panels, each with a caption below:
 *   source expression | DaWF           | ERI
 *   D_src             | D_syn (DaWF)   | D_syn (ERI)
 * Difference maps are diverging heat maps (blue < 0, white 0, red > 0) on one scale,
 * the 99th percentile of |D_src|, so the three compare. Captions give CorD and CorD0. */
#define CREASE_SHEET_PANEL_WIDTH 360
#define CREASE_SHEET_N_PANELS 6

/* The sheet's size for a result of @width x @height pixels. */
void crease_export_sheet_size (int width, int height, int *sheet_width, int *sheet_height);
/* Where panel @index (0..5, row by row) lies on the sheet. */
void crease_export_sheet_panel (int width, int height, int index, cairo_rectangle_int_t *rect);

/* Returns (transfer full) the sheet as an ARGB32 image surface, or NULL with
 * CREASE_ERROR_FAILED when @result lacks a DaWF or ERI result or its difference maps
 * (a drag preview), or @source_expression is NULL. */
cairo_surface_t *crease_export_sheet_render (const CreaseImage *source_expression,
                                             const CreaseResult *result, GError **error);
/* Renders the sheet and writes it to @path as PNG, atomically (a temporary file beside
 * @path, then a rename). Fails with CREASE_ERROR_IO naming @path. */
gboolean crease_export_sheet (const CreaseImage *source_expression, const CreaseResult *result,
                              const char *path, GError **error);

/* Saves the image of @method (DAWF, ERI or WARP) as PNG or JPEG, chosen by @path's
 * extension (crease_image_save: atomic). Fails with CREASE_ERROR_FAILED when @result
 * lacks it, CREASE_ERROR_IO on a failed write, and CREASE_ERROR_UNSUPPORTED for another
 * extension. */
gboolean crease_export_result (const CreaseResult *result, CreaseMethods method,
                               const char *path, GError **error);

/* Writes crease_report_to_json (@result, @method) to @path, atomically. */
gboolean crease_export_report (const CreaseResult *result, CreaseMethods method,
                               const char *path, GError **error);

G_END_DECLS
