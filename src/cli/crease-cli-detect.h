/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-cli detect and suggest, and landmark detection for the other sub-commands. */
#pragma once

#include "crease-image.h"
#include "crease-landmarks.h"

G_BEGIN_DECLS

/* The sub-commands; argv[0] is the sub-command's name, as main() passes argv + 1. */
int crease_cli_detect (int argc, char **argv);
int crease_cli_suggest (int argc, char **argv);

/* TRUE when this crease-cli was built with dlib (HAVE_DETECT). */
gboolean crease_cli_detect_available (void);

/* Detects the landmarks of the largest face in @rgb with the process-wide detector
 * (the model is loaded on the first call, kept for the next). @what names the photo in
 * messages. Without dlib, fails with CREASE_ERROR_UNSUPPORTED saying what to install.
 * Prints nothing. Returns (transfer full) 68 (or, with @forehead, 79) points, or NULL. */
CreaseLandmarks *crease_cli_detect_landmarks (const CreaseImage *rgb, gboolean forehead,
                                              const char *what, GError **error);

G_END_DECLS
