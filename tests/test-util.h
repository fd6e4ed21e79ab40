/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Helpers shared by the unit tests. */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Loads CREASE_FACES_DIR/@relative (e.g. "neutral/002.pts"), asserting that it parses.
 * Returns (transfer full) NULL when CREASE_FACES_DIR is unset or the file is missing, so
 * that the caller can skip. */
CreaseLandmarks *load_face (const char *relative);

G_END_DECLS
