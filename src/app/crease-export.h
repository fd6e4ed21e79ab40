/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Exporting a result: the image (PNG or JPEG), the JSON report, and a comparison sheet
 * laid out like the paper's Fig. 7. Needs no display: usable from tests. */
#pragma once

#include <cairo.h>

#include "crease-pipeline.h"

G_BEGIN_DECLS

/* The comparison sheet, laid out like the paper's Fig. 7 but cut to the face box of the
 * result (its te landmarks widened by a fifth; the whole image in aligned mode) at full
 * resolution:
 *   source expression | target neutral | DaWF         | ERI
 *   D_src (regions)   | D_syn (DaWF)   | D_syn (ERI)  | one colour bar with its scale
 * and, with a zoom region, a row of 100 % crops of it: target neutral | DaWF | ERI.
 * Difference maps are diverging heat maps (blue < 0, white 0, red > 0) on one scale, the
 * 99th percentile of |D_src| in the regions; D_src is shown in the regions only (where
 * CorD is measured), so that hair and background misregistration do not swamp it.
 * Captions give CorD and CorD0 under each result and D_syn panel. */
typedef struct {
  const CreaseImage *source_expression;       /* F_se, on its own grid */
  const CreaseLandmarks *source_landmarks;    /* nullable: the whole F_se */
  const CreaseImage *target_neutral;          /* F_tn: the result's grid */
  const CreaseResult *result;
  int zoom_region;                            /* 1..: 100 % crops of it; 0: none */
  gboolean no_title;                          /* leave the title line out */
} CreaseSheet;

#define CREASE_SHEET_N_PANELS 17

typedef struct {
  int width, height;                          /* the sheet, in image pixels */
  int cell_width, cell_height;                /* the face box's size */
  cairo_rectangle_int_t face;                 /* on F_tn's frame (the result's te grid at
                                               * frame_x, frame_y in it) */
  cairo_rectangle_int_t content;              /* the regions' box in it: the difference maps' crop */
  gboolean has_zoom;
  cairo_rectangle_int_t zoom;                 /* the zoom region's box, on the frame */
  int columns;                                /* 4, or 6 with all four methods */
  int n_panels;                               /* 2 × columns, + columns − 1 with the zoom row */
  cairo_rectangle_int_t panel[CREASE_SHEET_N_PANELS];   /* row by row; 7: the colour bar */
} CreaseSheetLayout;

/* TRUE when @result holds all four methods and their D_syn: the sheet then has the
 * paper's Fig. 7 columns, source expression | target neutral | ERI | VTC | MD | DaWF over
 * D_src | colour bar | D_syn of each, and a zoom row target neutral | the four. */
gboolean crease_export_sheet_has_four (const CreaseResult *result);

/* Returns (transfer full) the sheet's title line, Pango markup: the methods, the target's
 * size, and how the results were made (the geometry, none in aligned mode, and the detail
 * mapped). */
char *crease_export_sheet_title (const CreaseSheet *sheet);

typedef enum { CREASE_SHEET_UNKNOWN, CREASE_SHEET_PNG, CREASE_SHEET_PDF, CREASE_SHEET_SVG } CreaseSheetFormat;

void crease_export_sheet_layout (const CreaseSheet *sheet, CreaseSheetLayout *layout);
/* By @path's extension (.png, .pdf, .svg, any case). */
CreaseSheetFormat crease_export_sheet_format (const char *path);

/* Each panel converts only the pixels it shows (the te grid's images pasted into F_tn
 * there), so that a sheet costs what the face costs, whatever the frame's size.
 * Returns (transfer full) the sheet as an ARGB32 image surface, or NULL with
 * CREASE_ERROR_FAILED when the result lacks a DaWF or ERI result or its difference maps
 * (a drag preview), or a photo is NULL. */
cairo_surface_t *crease_export_sheet_render (const CreaseSheet *sheet, GError **error);
/* Writes the sheet to @path as PNG, PDF or SVG (by its extension; else
 * CREASE_ERROR_UNSUPPORTED), atomically (a temporary file beside @path, then a rename).
 * PDF and SVG keep the photos at full resolution and the text as text, fonts embedded.
 * Fails with CREASE_ERROR_IO naming @path. */
gboolean crease_export_sheet (const CreaseSheet *sheet, const char *path, GError **error);

/* Saves the image of @method (one of crease_mappings, or WARP) as PNG or JPEG, chosen by @path's
 * extension (crease_image_save: atomic); a JPEG from a JPEG target @target_path (the file
 * the target was loaded from, or NULL) is made from that file, its blocks away from the
 * face kept (crease_result_encode_from()). Fails with CREASE_ERROR_FAILED when @result
 * lacks it, CREASE_ERROR_IO on a failed write, and CREASE_ERROR_UNSUPPORTED for another
 * extension or a target it cannot write a JPEG from (CMYK). */
gboolean crease_export_result (const CreaseResult *result, CreaseMethods method,
                               const char *path, const char *target_path, GError **error);

/* Writes crease_report_to_json (@result, @method) to @path, atomically. */
gboolean crease_export_report (const CreaseResult *result, CreaseMethods method,
                               const char *path, GError **error);

G_END_DECLS
