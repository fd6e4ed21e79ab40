/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The synth and map sub-commands: read photos, landmarks and regions, run, write. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-cli-detect.h"
#include "crease-cli.h"
#include "crease-encode.h"
#include "crease-error.h"
#include "crease-project.h"

typedef struct {
  char *paths[3];
  char *landmark_paths[3];
  char *regions;
  char *project;
  char *method;
  char *output;
  char *report;
  char **lambdas;
  char **remaining;
  char *d0, *sigma, *epsilon;      /* NULL = not given: the defaults or the project's */
  char *md_gain, *md_width;
  char *intensity;
  char *frames, *fps;              /* animate */
  char *sequence, *neutral_frame, *key_frame, *smooth;   /* sequence */
  gboolean animate;
  char *used_landmarks[3];         /* the .pts files read */
  char *project_photos[3];
  char *mouth, *align_source, *colour, *detail;
  char *geometry;
  gboolean aligned;
  gboolean detect;
  gboolean allow_outside;
} Options;

static void
options_clear (Options *o)
{
  for (int i = 0; i < 3; i++)
    {
      g_free (o->paths[i]);
      g_free (o->landmark_paths[i]);
      g_free (o->used_landmarks[i]);
      g_free (o->project_photos[i]);
    }
  g_free (o->d0);
  g_free (o->sigma);
  g_free (o->epsilon);
  g_free (o->md_gain);
  g_free (o->md_width);
  g_free (o->intensity);
  g_free (o->frames);
  g_free (o->fps);
  g_free (o->sequence);
  g_free (o->neutral_frame);
  g_free (o->key_frame);
  g_free (o->smooth);
  g_free (o->regions);
  g_free (o->project);
  g_free (o->method);
  g_free (o->output);
  g_free (o->report);
  g_strfreev (o->lambdas);
  g_strfreev (o->remaining);
  g_free (o->mouth);
  g_free (o->align_source);
  g_free (o->colour);
  g_free (o->detail);
  g_free (o->geometry);
}

static void
options_init (Options *o)
{
  memset (o, 0, sizeof *o);
}

#define COMMON_ENTRIES(o) \
  { "method", 0, 0, G_OPTION_ARG_STRING, &(o)->method, "dawf (default), eri, vtc, md or warp", "M" }, \
  { "geometry", 0, 0, G_OPTION_ARG_STRING, &(o)->geometry, \
    "how the landmarks move: motion (eq. 1's scaling of the motion, the default; doc/algorithm.md §2), dawf (eq. 1 as the paper writes it) or tent (§13)", "motion|dawf|tent" }, \
  { "d0", 0, 0, G_OPTION_ARG_STRING, &(o)->d0, "attenuation width in pixels (5; 0 = off; up to 10000)", "D" }, \
  { "eri-sigma", 0, 0, G_OPTION_ARG_STRING, &(o)->sigma, "ERI smoothing σ (1; 0 to 100)", "S" }, \
  { "eri-epsilon", 0, 0, G_OPTION_ARG_STRING, &(o)->epsilon, "ERI ε (1; 1e-6 to 255)", "E" }, \
  { "md-gain", 0, 0, G_OPTION_ARG_STRING, &(o)->md_gain, "MD's λ_k, the ratio's gain (1; 0 to 255)", "G" }, \
  { "md-width", 0, 0, G_OPTION_ARG_STRING, &(o)->md_width, "MD's w_db, the damping width in RMS radii (1; 0.01 to 100)", "W" }, \
  { "intensity", 0, 0, G_OPTION_ARG_STRING, &(o)->intensity, "the expression's share: 0 the target neutral, 1 the source's (the default), up to 1.5", "A" }, \
  { "lambda", 0, 0, G_OPTION_ARG_STRING_ARRAY, &(o)->lambdas, "override λ of a region (0 to 255)", "R=X" }, \
  { "output", 'o', 0, G_OPTION_ARG_FILENAME, &(o)->output, "output image (.png or .jpg)", "OUT" }, \
  { "report", 0, 0, G_OPTION_ARG_FILENAME, &(o)->report, "write the JSON report here", "F.json" }, \
  { "mouth", 0, 0, G_OPTION_ARG_STRING, &(o)->mouth, \
    "an opened mouth: source (filled from SE; synth's default) or target (the paper)", "M" }, \
  { "align-source", 0, 0, G_OPTION_ARG_STRING, &(o)->align_source, \
    "dense alignment of the source pair: on (synth's default) or off (the paper)", "on|off" }, \
  { "colour", 0, 0, G_OPTION_ARG_STRING, &(o)->colour, \
    "keep-chroma (synth's default) or luma (the paper; map --aligned's default)", "C" }, \
  { "detail", 0, 0, G_OPTION_ARG_STRING, &(o)->detail, \
    "the source's lighting change mapped: folds (its folds and smooth shading; synth's default) or all (the paper; map --aligned's default)", \
    "folds|all" }

/* FALSE when the command line is of the wrong shape: the error is reported and @o
 * cleared, and the command exits 2. */
static gboolean
parse (Options *o, GOptionEntry *entries, const char *summary, int *argc, char ***argv)
{
  g_autoptr (GOptionContext) context = g_option_context_new (summary);
  g_autoptr (GError) error = NULL;

  g_option_context_add_main_entries (context, entries, NULL);
  if (g_option_context_parse (context, argc, argv, &error))
    return TRUE;
  crease_cli_report_error (error);
  options_clear (o);
  return FALSE;
}

static const char *landmark_options[3] = { "--landmarks-sn", "--landmarks-se", "--landmarks-tn" };

static gboolean
load_landmarks (Options *o, CreaseInputs *inputs, GError **error)
{
  for (int i = 0; i < 3; i++)
    {
      g_autofree char *path = o->landmark_paths[i] ? g_strdup (o->landmark_paths[i])
                                                   : crease_path_beside (o->paths[i], ".pts");
      g_autoptr (GError) local = NULL;

      inputs->landmarks[i] = crease_landmarks_load (path, &local);
      if (inputs->landmarks[i] != NULL)
        {
          o->used_landmarks[i] = g_steal_pointer (&path);
          continue;
        }
      /* --detect fills in only what no file gives: a broken .pts is still an error. */
      if (o->detect && g_error_matches (local, CREASE_ERROR, CREASE_ERROR_IO))
        {
          g_clear_error (&local);
          inputs->landmarks[i] = crease_cli_detect_landmarks (inputs->image[i], FALSE,
                                                              o->paths[i], error);
          if (inputs->landmarks[i] == NULL)
            return FALSE;
          continue;
        }
      if (o->landmark_paths[i] == NULL && g_error_matches (local, CREASE_ERROR, CREASE_ERROR_IO))
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                     "No landmarks for the %s photo %s: %s. Give them with %s F.pts, or "
                     "detect them with “crease-cli detect %s”.",
                     crease_role_name (i), o->paths[i], local->message, landmark_options[i],
                     o->paths[i]);
      else
        g_propagate_error (error, g_steal_pointer (&local));
      return FALSE;
    }
  return TRUE;
}

static gboolean
check_required (Options *o, gboolean aligned, GError **error)
{
  const char *missing = NULL;

  if (o->project && (o->paths[0] || o->paths[1] || o->paths[2] || o->regions))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "--project gives the photos and regions: drop --source-neutral, "
                   "--source-expression, --target-neutral and --regions.");
      return FALSE;
    }
  if (aligned && o->geometry)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "map --aligned has no geometry (the photos are aligned already): "
                   "drop --geometry.");
      return FALSE;
    }
  if (o->project && !o->output)
    missing = "--output";
  else if (o->project)
    ;
  else if (!aligned && !o->paths[0])
    missing = "--source-neutral";
  else if (!aligned && !o->paths[1])
    missing = "--source-expression";
  else if (!aligned && !o->paths[2])
    missing = "--target-neutral";
  else if (!aligned && !o->regions)
    missing = "--regions";
  else if (!o->output)
    missing = "--output";
  if (missing)
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                 "%s is missing (see --help).", missing);
  return missing == NULL;
}

static gboolean apply_switches (Options *o, CreaseParams *params, GError **error);

static gboolean
apply_params (Options *o, CreaseParams *params, GError **error)
{
  return apply_switches (o, params, error)
         && crease_cli_apply_params (params, o->d0, o->sigma, o->epsilon, o->lambdas, error)
         && crease_cli_apply_md_params (params, o->md_gain, o->md_width, error)
         && (!o->intensity || crease_param_parse (CREASE_PARAM_INTENSITY, o->intensity,
                                                  "--intensity", &params->intensity, error));
}

/* The switches beyond the paper: each given one replaces the default (or the project's). */
static gboolean
apply_switches (Options *o, CreaseParams *params, GError **error)
{
  const char *bad = NULL, *value = NULL, *choices = NULL;

  if (o->mouth && !crease_mouth_mode_parse (o->mouth, &params->mouth))
    bad = "--mouth", value = o->mouth, choices = "source or target";
  else if (o->align_source && !crease_align_mode_parse (o->align_source, &params->align_source))
    bad = "--align-source", value = o->align_source, choices = "on or off";
  else if (o->colour && !crease_colour_mode_parse (o->colour, &params->colour))
    bad = "--colour", value = o->colour, choices = "keep-chroma or luma";
  else if (o->detail && !crease_detail_mode_parse (o->detail, &params->detail))
    bad = "--detail", value = o->detail, choices = "folds or all";
  else if (o->geometry && !crease_geometry_parse (o->geometry, &params->geometry))
    bad = "--geometry", value = o->geometry, choices = "dawf, motion or tent";
  if (bad)
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, "%s “%s” is not known: give %s.",
                 bad, value, choices);
  return bad == NULL;
}

static const char *const photo_names[3] = { "the source neutral photo",
                                            "the source expression photo",
                                            "the target neutral photo" };

static gboolean
project_problems (const Options *o, GPtrArray *problems, GError **error)
{
  GString *text;

  if (problems->len == 0)
    return FALSE;
  text = g_string_new (NULL);
  for (guint i = 0; i < problems->len; i++)
    g_string_append_printf (text, "%s%s", i ? "\n  " : "",
                            ((GError *) g_ptr_array_index (problems, i))->message);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT, "%s: cannot run: %s", o->project,
               text->str);
  g_string_free (text, TRUE);
  return TRUE;
}

/* A project runs only when it is whole: a photo that moved is an error, not a guess.
 * What is cheap (the file, its parameters, the options) is checked before any photo is
 * decoded. */
static gboolean
load_project (Options *o, CreaseInputs *inputs, CreaseOutputs *outputs, GError **error)
{
  g_autoptr (GPtrArray) problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autoptr (CreaseProject) project = crease_project_load (o->project, problems, error);

  if (project == NULL)
    return FALSE;
  /* Before anything is said about such a photo, even whether it exists. */
  for (int i = 0; i < 3 && !o->allow_outside; i++)
    if (project->outside[i])
      {
        g_autofree char *name = g_filename_display_name (project->image_path[i]);

        g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                     "%s names %s “%s”, outside the project's folder: move the "
                     "photo into that folder, or give --allow-outside-photos if you trust "
                     "the project.", o->project, photo_names[i], name);
        return FALSE;
      }
  for (int i = 0; i < 3; i++)
    {
      o->project_photos[i] = g_strdup (project->image_path[i]);
      if (!crease_outputs_check_input (outputs, o->project_photos[i], photo_names[i], error))
        return FALSE;
    }
  if (project_problems (o, problems, error))
    return FALSE;
  crease_project_load_photos (project, inputs, problems);
  if (project_problems (o, problems, error))
    return FALSE;
  return apply_params (o, &inputs->params, error);
}

/* Loads everything the options name into @inputs; nothing is written. The cheap parts
 * (parameters, region map, .pts files) come before the photos are decoded. */
static gboolean
load_inputs (Options *o, gboolean aligned, CreaseInputs *inputs, CreaseOutputs *outputs,
             GError **error)
{
  const char *paths[3] = { o->paths[0], o->paths[1], o->paths[2] };

  if (o->project)
    return load_project (o, inputs, outputs, error);
  if (!apply_params (o, &inputs->params, error))
    return FALSE;
  inputs->labels = crease_labels_load (o->regions, error);
  if (inputs->labels == NULL)
    return FALSE;
  /* With the landmarks known, the sources are decoded only in their face boxes: time and
   * memory follow the face, not the frame. Detection needs the whole photos. */
  if (!aligned && !o->detect)
    return load_landmarks (o, inputs, error) && crease_inputs_load_photos (inputs, paths, error);
  if (!crease_inputs_load_photos (inputs, paths, error))
    return FALSE;
  if (!aligned && o->detect && !load_landmarks (o, inputs, error))
    return FALSE;
  crease_inputs_crop_sources (inputs);
  return TRUE;
}

/* Every file the run reads, so that no output can be one of them: those the options
 * name, and the .pts files read by default beside the photos. */
static CreaseOutputs *
outputs_new (const Options *o)
{
  const char *const *photo = photo_names;
  static const char *const pts[3] = { "the source neutral landmarks",
                                      "the source expression landmarks",
                                      "the target neutral landmarks" };
  CreaseOutputs *outputs = crease_outputs_new ();

  for (int i = 0; i < 3; i++)
    {
      crease_outputs_add_input (outputs, o->paths[i], photo[i]);
      crease_outputs_add_input (outputs, o->project_photos[i], photo[i]);
      crease_outputs_add_input (outputs, o->used_landmarks[i], pts[i]);
      crease_outputs_add_input (outputs, o->landmark_paths[i], pts[i]);
      if (o->paths[i] != NULL && o->landmark_paths[i] == NULL)
        {
          g_autofree char *beside = crease_path_beside (o->paths[i], ".pts");

          crease_outputs_add_input (outputs, beside, pts[i]);
        }
    }
  crease_outputs_add_input (outputs, o->regions, "the region map");
  crease_outputs_add_input (outputs, o->project, "the project");
  return outputs;
}

/* The outputs come first: one that is an input or cannot be written is refused before
 * any photo is decoded. A project's photos are known, and checked, once it is read. */
static int
run (Options *o, gboolean aligned)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseOutputs) outputs = NULL;
  CreaseInputs inputs;
  CreaseMethods method;
  int image_out = -1, report_out = -1;
  gboolean ok;

  /* A command line of the wrong shape exits 2, as GOption's errors do; a value or a file
   * that fails its check exits 1 (README, "Exit status"). */
  if (!check_required (o, aligned, &error))
    {
      crease_cli_report_error (error);
      return 2;
    }
  crease_inputs_init (&inputs);
  outputs = outputs_new (o);
  if (o->animate)
    {
      int frames = 48;
      double fps = 24;
      CreaseCliAnimationOutputs ids;

      ok = crease_cli_parse_method (o->method, &method, &error)
           && crease_cli_parse_animation (o->frames, o->fps, &frames, &fps, &error)
           && crease_cli_add_animation (outputs, o->output, frames, o->report, &ids, &error)
           && load_inputs (o, aligned, &inputs, outputs, &error)
           && crease_cli_animate_save (&inputs, method, outputs, &ids, o->output, frames, fps,
                                       &error);
    }
  else
    ok = crease_cli_parse_method (o->method, &method, &error)
         && crease_cli_add_outputs (outputs, o->output, o->report, &image_out, &report_out,
                                    &error)
         && load_inputs (o, aligned, &inputs, outputs, &error)
         && crease_cli_run_and_save (&inputs, method, outputs, o->output, image_out,
                                     report_out,
                                     o->project ? o->project_photos[2] : o->paths[2], &error);
  crease_inputs_clear (&inputs);
  if (!ok)
    crease_cli_report_error (error);
  return ok ? 0 : 1;
}

static int
run_and_clear (Options *o, gboolean aligned)
{
  int status = run (o, aligned);

  options_clear (o);
  return status;
}

#define PHOTO_ENTRIES(o) \
      { "source-neutral", 0, 0, G_OPTION_ARG_FILENAME, &(o)->paths[0], "F_sn photo", "SN" }, \
      { "source-expression", 0, 0, G_OPTION_ARG_FILENAME, &(o)->paths[1], "F_se photo", "SE" }, \
      { "target-neutral", 0, 0, G_OPTION_ARG_FILENAME, &(o)->paths[2], "F_tn photo", "TN" }, \
      { "regions", 0, 0, G_OPTION_ARG_FILENAME, &(o)->regions, \
        "region map painted on SE (8-bit PNG, 0 = none)", "LABELS" }, \
      { "landmarks-sn", 0, 0, G_OPTION_ARG_FILENAME, &(o)->landmark_paths[0], \
        "landmarks of SN (default: SN.pts beside it)", "F.pts" }, \
      { "landmarks-se", 0, 0, G_OPTION_ARG_FILENAME, &(o)->landmark_paths[1], \
        "landmarks of SE", "F.pts" }, \
      { "landmarks-tn", 0, 0, G_OPTION_ARG_FILENAME, &(o)->landmark_paths[2], \
        "landmarks of TN", "F.pts" }, \
      { "project", 0, 0, G_OPTION_ARG_FILENAME, &(o)->project, \
        "run a saved .crease project (photos, landmarks, regions, parameters)", "F.crease" }, \
      { "allow-outside-photos", 0, 0, G_OPTION_ARG_NONE, &(o)->allow_outside, \
        "run a --project whose photos are outside its folder (absolute or ..)", NULL }, \
      { "detect", 0, 0, G_OPTION_ARG_NONE, &(o)->detect, \
        "detect the landmarks that no .pts file gives (needs dlib)", NULL }

int
crease_cli_animate (int argc, char **argv)
{
  Options o;

  options_init (&o);
  o.animate = TRUE;
  {
    GOptionEntry entries[] = {
      PHOTO_ENTRIES (&o),
      COMMON_ENTRIES (&o),
      { "frames", 0, 0, G_OPTION_ARG_STRING, &o.frames,
        "frames, neutral -> expression -> neutral (48; 2 to 10000)", "N" },
      { "fps", 0, 0, G_OPTION_ARG_STRING, &o.fps, "frames a second (24; 1 to 120)", "F" },
      { NULL }
    };
    if (!parse (&o, entries, "- animate the target from neutral to the expression and back; "
                "--output OUT.webm, .mp4, .gif, a folder or frame-%04d.png", &argc, &argv))
      return 2;
  }
  return run_and_clear (&o, FALSE);
}

static int
run_sequence (Options *o)
{
  g_autoptr (GError) error = NULL;
  CreaseCliSequenceOptions so = { o->sequence, o->paths[2], o->landmark_paths[2], o->regions,
                                  o->neutral_frame, o->key_frame, o->smooth, o->fps,
                                  o->output, o->report, o->detect };
  const char *missing = !o->sequence ? "--source-frames" : !o->paths[2] ? "--target-neutral"
                        : !o->regions ? "--regions" : !o->output ? "--output" : NULL;
  CreaseParams params;
  CreaseMethods method;
  gboolean ok;

  if (missing)
    {
      g_printerr ("crease-cli: error: %s is missing (see --help).\n", missing);
      return 2;
    }
  crease_params_init (&params);
  ok = apply_params (o, &params, &error) && crease_cli_parse_method (o->method, &method, &error)
       && crease_cli_sequence_run (&so, &params, method, &error);
  if (!ok)
    crease_cli_report_error (error);
  return ok ? 0 : 1;
}

int
crease_cli_sequence (int argc, char **argv)
{
  Options o;
  int status;

  options_init (&o);
  {
    GOptionEntry entries[] = {
      { "source-frames", 0, 0, G_OPTION_ARG_FILENAME, &o.sequence,
        "the source sequence: a folder of PNG or JPEG frames (in name order) or a video", "SEQ" },
      { "neutral-frame", 0, 0, G_OPTION_ARG_STRING, &o.neutral_frame,
        "the frame that is the source neutral (1, the first)", "K" },
      { "key-frame", 0, 0, G_OPTION_ARG_STRING, &o.key_frame,
        "the frame the regions were painted on (the neutral frame)", "K" },
      { "smooth", 0, 0, G_OPTION_ARG_STRING, &o.smooth,
        "the landmark smoother's strength, a factor on the widths it chooses (1; 0 = off; up to 10)", "S" },
      { "fps", 0, 0, G_OPTION_ARG_STRING, &o.fps,
        "frames a second of the output (the video's, else 24; 1 to 120)", "F" },
      { "target-neutral", 0, 0, G_OPTION_ARG_FILENAME, &o.paths[2], "F_tn photo", "TN" },
      { "landmarks-tn", 0, 0, G_OPTION_ARG_FILENAME, &o.landmark_paths[2],
        "landmarks of TN (default: TN.pts beside it)", "F.pts" },
      { "regions", 0, 0, G_OPTION_ARG_FILENAME, &o.regions,
        "region map painted on the key frame (8-bit PNG, 0 = none)", "LABELS" },
      { "detect", 0, 0, G_OPTION_ARG_NONE, &o.detect,
        "detect TN's landmarks when no .pts file gives them (the frames' are always detected)",
        NULL },
      COMMON_ENTRIES (&o),
      { NULL }
    };
    if (!parse (&o, entries, "- a source sequence's expression onto the target, frame by "
                "frame; --output OUT.webm, .mp4, .gif, a folder or frame-%04d.png", &argc, &argv))
      return 2;
  }
  status = run_sequence (&o);
  options_clear (&o);
  return status;
}

int
crease_cli_synth (int argc, char **argv)
{
  Options o;

  options_init (&o);
  {
    GOptionEntry entries[] = {
      PHOTO_ENTRIES (&o),
      COMMON_ENTRIES (&o),
      { NULL }
    };
    if (!parse (&o, entries, "- map an expression and its wrinkles onto another face", &argc,
                &argv))
      return 2;
  }
  return run_and_clear (&o, FALSE);
}

int
crease_cli_map (int argc, char **argv)
{
  Options o;

  options_init (&o);
  {
    GOptionEntry entries[] = {
      { "aligned", 0, 0, G_OPTION_ARG_NONE, &o.aligned,
        "the photos are on one grid, in correspondence (required)", NULL },
      COMMON_ENTRIES (&o),
      { G_OPTION_REMAINING, 0, 0, G_OPTION_ARG_FILENAME_ARRAY, &o.remaining, NULL,
        "SN SE TN LABELS" },
      { NULL }
    };
    if (!parse (&o, entries,
                "--aligned SN SE TN LABELS - DaWF on aligned photos (doc/algorithm.md §8)",
                &argc, &argv))
      return 2;
  }
  if (!o.aligned || o.remaining == NULL || g_strv_length (o.remaining) != 4)
    {
      g_printerr ("crease-cli: error: map takes --aligned SN SE TN LABELS (four files).\n");
      options_clear (&o);
      return 2;
    }
  for (int i = 0; i < 3; i++)
    o.paths[i] = g_strdup (o.remaining[i]);
  o.regions = g_strdup (o.remaining[3]);
  return run_and_clear (&o, TRUE);
}
