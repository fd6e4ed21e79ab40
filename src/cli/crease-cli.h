/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What the sub-commands of crease-cli share. */
#pragma once

#include "crease-pipeline.h"

G_BEGIN_DECLS

int crease_cli_synth (int argc, char **argv);
int crease_cli_map (int argc, char **argv);
int crease_cli_bench (int argc, char **argv);
/* In crease-cli-detect.c (automatic landmarks and suggested regions). */
int crease_cli_detect (int argc, char **argv);
int crease_cli_suggest (int argc, char **argv);

void crease_cli_report_error (const GError *error);
gboolean crease_cli_load_images (const char *const paths[3], CreaseImage *images[3],
                                 GError **error);
gboolean crease_cli_parse_method (const char *name, CreaseMethods *method, GError **error);
gboolean crease_cli_apply_params (CreaseParams *params, double d0, double sigma,
                                  double epsilon, char **lambdas, GError **error);
gboolean crease_cli_run_and_save (const CreaseInputs *inputs, CreaseMethods method,
                                  const char *output, const char *report_path,
                                  GError **error);

G_END_DECLS
