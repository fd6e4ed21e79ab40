/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-cli: DaWF, ERI, VTC and MD from the command line (synth, map, bench, detect, suggest). */
#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crease-cli.h"
#include "crease-error.h"
#include "crease-locale.h"
#include "crease-parallel.h"
#include "crease-report.h"

static void
print_error (const GError *error)
{
  g_printerr ("crease-cli: error: %s\n", error->message);
}

gboolean
crease_cli_parse_method (const char *name, CreaseMethods *method, GError **error)
{
  if (name == NULL)
    *method = CREASE_METHOD_DAWF;
  else if (!crease_method_parse (name, method))
    {
      g_autofree char *shown = g_utf8_make_valid (name, MIN (strlen (name), 40));

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Unknown method “%s”: use dawf, eri, vtc, md or warp.", shown);
      return FALSE;
    }
  return TRUE;
}

/* "--lambda 3=1.5": a per-region override, by the same rule as every parameter. */
static gboolean
parse_lambda (const char *text, CreaseParams *params, GError **error)
{
  g_autofree char *number = g_strndup (text, strcspn (text, "="));
  g_autofree char *name = NULL;
  guint64 region;

  if (!g_ascii_string_to_unsigned (number, 10, 1, CREASE_MAX_REGIONS - 1, &region, NULL)
      || strchr (text, '=') == NULL)
    {
      g_autofree char *shown = g_utf8_make_valid (text, MIN (strlen (text), 40));

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Bad --lambda “%s”: write REGION=VALUE with a region from 1 to %d, e.g. "
                   "--lambda 2=1.5.", shown, CREASE_MAX_REGIONS - 1);
      return FALSE;
    }
  name = g_strdup_printf ("--lambda %u", (guint) region);
  return crease_param_parse (CREASE_PARAM_LAMBDA, strchr (text, '=') + 1, name,
                             &params->lambda_override[region], error);
}

gboolean
crease_cli_apply_params (CreaseParams *params, const char *d0, const char *sigma,
                         const char *epsilon, char **lambdas, GError **error)
{
  if ((d0 && !crease_param_parse (CREASE_PARAM_D0, d0, "--d0", &params->d0, error))
      || (sigma && !crease_param_parse (CREASE_PARAM_ERI_SIGMA, sigma, "--eri-sigma",
                                        &params->eri_sigma, error))
      || (epsilon && !crease_param_parse (CREASE_PARAM_ERI_EPSILON, epsilon, "--eri-epsilon",
                                          &params->eri_epsilon, error)))
    return FALSE;
  for (int i = 0; lambdas && lambdas[i]; i++)
    if (!parse_lambda (lambdas[i], params, error))
      return FALSE;
  return TRUE;
}

gboolean
crease_cli_add_outputs (CreaseOutputs *outputs, const char *output, const char *report_path,
                        int *image_out, int *report_out, GError **error)
{
  *report_out = -1;
  if (!crease_image_check_save_name (output, NULL, error))
    return FALSE;
  *image_out = crease_outputs_add (outputs, output, "the output image", error);
  return *image_out >= 0
         && (report_path == NULL
             || (*report_out = crease_outputs_add (outputs, report_path, "the report",
                                                   error)) >= 0);
}

gboolean
crease_cli_apply_md_params (CreaseParams *params, const char *gain, const char *width,
                            GError **error)
{
  return (!gain || crease_param_parse (CREASE_PARAM_MD_GAIN, gain, "--md-gain",
                                       &params->md_gain, error))
         && (!width || crease_param_parse (CREASE_PARAM_MD_WIDTH, width, "--md-width",
                                           &params->md_width, error));
}

/* Runs the pipeline and writes the output image and report through @outputs (made by
 * the caller with every input noted, so that no output can replace one, and the outputs
 * added by crease_cli_add_outputs() before any photo was decoded): both are written, or
 * neither. */
gboolean
crease_cli_run_and_save (const CreaseInputs *inputs, CreaseMethods method,
                         CreaseOutputs *outputs, const char *output, int image_out,
                         int report_out, const char *target_path, GError **error)
{
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  g_autoptr (CreaseResult) result = NULL;
  g_autoptr (CreasePngDraft) draft = NULL;
  g_autofree char *json = NULL;
  g_autofree char *text = NULL;
  GBytes *image;
  CreaseImage *out;
  gint64 start;

  if (!crease_image_check_jpeg_from (target_path, output, error))
    return FALSE;
  draft = crease_result_draft_start (inputs, output);
  result = crease_pipeline_run (pipeline, inputs, method, CREASE_RUN_IMAGE_ONLY, NULL, error);
  if (result == NULL)
    return FALSE;
  crease_result_method (result, method, &out, NULL, NULL, NULL);
  if (out == NULL)
    out = result->warp;
  start = g_get_monotonic_time ();
  image = crease_result_encode_from (result, out, output, target_path, draft, error);
  if (image == NULL)
    return FALSE;
  crease_outputs_set_data (outputs, image_out, image);
  crease_result_add_timing (result, "save", (g_get_monotonic_time () - start) / 1000.0);
  json = crease_report_to_json (result, method);
  if (report_out >= 0)
    crease_outputs_set_data (outputs, report_out, g_bytes_new (json, strlen (json)));
  if (!crease_outputs_commit (outputs, error))
    return FALSE;
  text = crease_report_to_text (result, method);
  g_print ("%s", text);
  return TRUE;
}

static const char usage[] =
  "Usage: crease-cli COMMAND [OPTIONS]\n"
  "\n"
  "Commands:\n"
  "  synth    map an expression from a source pair onto a target photo (doc/algorithm.md §2–§7)\n"
  "  map      the same on three photos already aligned on one grid (doc/algorithm.md §8)\n"
  "  animate  the target from neutral to the expression and back, as WebM, MP4, GIF or PNG frames\n"
  "  sequence a source sequence (frames or a video) onto the target, frame by frame\n"
  "  bench    time the fixed benchmark cases (on ./tests/data/faces, or --faces DIR)\n"
  "  detect   find 68 landmarks in photos and write IMAGE.pts\n"
  "  suggest  propose wrinkle regions from a source pair\n"
  "\n"
  "Run “crease-cli COMMAND --help” for a command's options.\n";

int
main (int argc, char **argv)
{
  const char *command = argc > 1 ? argv[1] : NULL;

  /* A cold run in a new process: its planes fault in by huge pages (crease-parallel.h). */
  crease_heap_on_huge_pages ();
  /* The core's messages (errors, warnings, the report's text) are translated. */
  crease_locale_init ();
  /* Ctrl+C or a kill leaves no temporary output beside the user's files. */
  crease_outputs_remove_on_signals ();
  if (command == NULL || g_str_equal (command, "--help") || g_str_equal (command, "-h")
      || g_str_equal (command, "help"))
    {
      g_print ("%s", usage);
      return command == NULL ? 2 : 0;
    }
  if (g_str_equal (command, "--version"))
    {
      g_print ("crease-cli %s\n", PACKAGE_VERSION);
      return 0;
    }
  if (g_str_equal (command, "synth"))
    return crease_cli_synth (argc - 1, argv + 1);
  if (g_str_equal (command, "animate"))
    return crease_cli_animate (argc - 1, argv + 1);
  if (g_str_equal (command, "sequence"))
    return crease_cli_sequence (argc - 1, argv + 1);
  if (g_str_equal (command, "map"))
    return crease_cli_map (argc - 1, argv + 1);
  if (g_str_equal (command, "bench"))
    return crease_cli_bench (argc - 1, argv + 1);
  if (g_str_equal (command, "detect"))
    return crease_cli_detect (argc - 1, argv + 1);
  if (g_str_equal (command, "suggest"))
    return crease_cli_suggest (argc - 1, argv + 1);
  g_printerr ("crease-cli: unknown command “%s”\n\n%s", command, usage);
  return 2;
}

void
crease_cli_report_error (const GError *error)
{
  print_error (error);
}
