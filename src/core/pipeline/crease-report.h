/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The JSON report of a run (the CLI's --report, the editor's export). */
#pragma once

#include <json-glib/json-glib.h>

#include "crease-pipeline.h"

G_BEGIN_DECLS

/* Returns (transfer full) the report of @result for @method (DAWF, ERI, VTC, MD or WARP):
 * keys method, geometry ("dawf", "tent"; null in aligned mode), intensity (doc/algorithm.md §15), cord, cord0 ({"overall": x, "regions": {"1": x}}), lambda, unknowns,
 * size, timings_ms, warnings, repairs ([{"image", "part", "landmarks", "moved_px",
 * "moved_iod"}]) and mesh ({"inverted", "min_angle_deg"}), doc/algorithm.md §9;
 * landmarks ({"result": [[x, y], ...]}: V_te, null in aligned mode), switches
 * ({"mouth", "align_source", "colour", "detail"}: the modes applied), mouth_filled_px,
 * mouth_gain, mouth_colour and mouth_source_colour (the fill's gain, the share of the source's colour it keeps and the share of colour the source shows, null when nothing is filled), doc/algorithm.md §10; for VTC, vtc_gain ({"1": c_1, ...}, doc/algorithm.md §13). NaN is
 * written as null. */
char *crease_report_to_json (const CreaseResult *result, CreaseMethods method);
/* The same members into @builder's open object, for a report with more of its own (the
 * animation's). */
void crease_report_add_members (JsonBuilder *builder, const CreaseResult *result,
                                CreaseMethods method);

/* A few lines for a terminal: CorD, CorD0, unknowns, total time, the one-line summary of
 * the repairs (with landmarks), warnings. */
char *crease_report_to_text (const CreaseResult *result, CreaseMethods method);

G_END_DECLS
