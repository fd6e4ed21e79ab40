/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-cli: DaWF and ERI from the command line (synth, map, bench, detect, suggest). */
#include "config.h"

#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crease-cli.h"
#include "crease-error.h"
#include "crease-report.h"

static void
print_error (const GError *error)
{
  g_printerr ("crease-cli: error: %s\n", error->message);
}

/* Loads the three photos on threads of their own: JPEG decoding is most of a synth. */
typedef struct {
  const char *path;
  CreaseImage *image;
  GError *error;
} LoadJob;

static gpointer
load_job (gpointer data)
{
  LoadJob *job = data;

  job->image = crease_image_load (job->path, &job->error);
  return NULL;
}

gboolean
crease_cli_load_images (const char *const paths[3], CreaseImage *images[3], GError **error)
{
  LoadJob jobs[3] = { { 0 } };
  GThread *threads[3];
  gboolean ok = TRUE;

  for (int i = 0; i < 3; i++)
    {
      jobs[i].path = paths[i];
      threads[i] = g_thread_new ("load", load_job, &jobs[i]);
    }
  for (int i = 0; i < 3; i++)
    {
      g_thread_join (threads[i]);
      images[i] = jobs[i].image;
      if (jobs[i].error && ok)
        {
          g_propagate_error (error, jobs[i].error);
          ok = FALSE;
        }
      else
        g_clear_error (&jobs[i].error);
    }
  if (!ok)
    for (int i = 0; i < 3; i++)
      g_clear_pointer (&images[i], crease_image_unref);
  return ok;
}

gboolean
crease_cli_parse_method (const char *name, CreaseMethods *method, GError **error)
{
  if (name == NULL || g_str_equal (name, "dawf"))
    *method = CREASE_METHOD_DAWF;
  else if (g_str_equal (name, "eri"))
    *method = CREASE_METHOD_ERI;
  else if (g_str_equal (name, "warp"))
    *method = CREASE_METHOD_WARP;
  else
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Unknown method “%s”: use dawf, eri or warp.", name);
      return FALSE;
    }
  return TRUE;
}

/* "--lambda 3=1.5": a per-region override. */
static gboolean
parse_lambda (const char *text, CreaseParams *params, GError **error)
{
  g_autofree char *number = g_strndup (text, strcspn (text, "="));
  char *end = NULL;
  guint64 region;
  double value;

  if (!g_ascii_string_to_unsigned (number, 10, 1, CREASE_MAX_REGIONS - 1, &region, NULL)
      || strchr (text, '=') == NULL)
    goto bad;
  value = g_ascii_strtod (strchr (text, '=') + 1, &end);
  if (end == NULL || *end != '\0' || !isfinite (value))
    goto bad;
  params->lambda_override[region] = value;
  return TRUE;

bad:
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
               "Bad --lambda “%s”: write REGION=VALUE, e.g. --lambda 2=1.5.", text);
  return FALSE;
}

gboolean
crease_cli_apply_params (CreaseParams *params, double d0, double sigma, double epsilon,
                         char **lambdas, GError **error)
{
  if (!(d0 >= 0) || !(sigma >= 0) || !(epsilon > 0))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Parameters out of range: --d0 and --eri-sigma must be ≥ 0 and "
                   "--eri-epsilon > 0.");
      return FALSE;
    }
  params->d0 = d0;
  params->eri_sigma = sigma;
  params->eri_epsilon = epsilon;
  for (int i = 0; lambdas && lambdas[i]; i++)
    if (!parse_lambda (lambdas[i], params, error))
      return FALSE;
  return TRUE;
}

/* Runs the pipeline and writes the output image and report; nothing is written on error. */
gboolean
crease_cli_run_and_save (const CreaseInputs *inputs, CreaseMethods method, const char *output,
                         const char *report_path, GError **error)
{
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  g_autoptr (CreaseResult) result = NULL;
  g_autofree char *json = NULL;
  g_autofree char *text = NULL;
  CreaseImage *out;
  gint64 start;

  result = crease_pipeline_run (pipeline, inputs, method, CREASE_RUN_IMAGE_ONLY, NULL, error);
  if (result == NULL)
    return FALSE;
  out = method == CREASE_METHOD_DAWF ? result->dawf
        : method == CREASE_METHOD_ERI ? result->eri : result->warp;
  start = g_get_monotonic_time ();
  if (!crease_image_save (out, output, error))
    return FALSE;
  crease_result_add_timing (result, "save", (g_get_monotonic_time () - start) / 1000.0);
  json = crease_report_to_json (result, method);
  if (report_path && !g_file_set_contents (report_path, json, -1, error))
    return FALSE;
  text = crease_report_to_text (result, method);
  g_print ("%s", text);
  return TRUE;
}

static const char usage[] =
  "Usage: crease-cli COMMAND [OPTIONS]\n"
  "\n"
  "Commands:\n"
  "  synth    map an expression from a source pair onto a target photo (SPEC §2–§7)\n"
  "  map      the same on three photos already aligned on one grid (SPEC §8)\n"
  "  bench    time the fixed benchmark cases on ../shared/faces\n"
  "  detect   find 68 landmarks in photos and write IMAGE.pts\n"
  "  suggest  propose wrinkle regions from a source pair\n"
  "\n"
  "Run “crease-cli COMMAND --help” for a command's options.\n";

int
main (int argc, char **argv)
{
  const char *command = argc > 1 ? argv[1] : NULL;

  setlocale (LC_ALL, "");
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
