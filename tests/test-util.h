/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Helpers shared by the unit tests. */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Loads CREASE_FACES_DIR/@relative (e.g. "neutral/002.pts"), asserting that it parses.
 * Returns (transfer full) NULL when CREASE_FACES_DIR is unset or the file is missing, so
 * that the caller can skip. */
CreaseLandmarks *load_face (const char *relative);

/* TRUE when @text is one JSON value by RFC 8259 and nothing else: no NaN, no Infinity,
 * no "1e+22.0" (json-glib 1.6's double bug), no trailing comma. @error_offset (out,
 * optional) is where it stopped. */
gboolean strict_json_valid (const char *text, gsize *error_offset);

/* Aborts the test, naming @what and the place, unless @text is strict JSON. */
void assert_strict_json (const char *text, const char *what);

/* The same for the contents of the file @path. */
void assert_strict_json_file (const char *path);

G_END_DECLS
