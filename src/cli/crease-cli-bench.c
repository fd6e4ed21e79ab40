/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-cli bench: the fixed speed cases, each in a child process of its own so that its
 * peak memory is its own; medians over repeated runs, ERI timed beside DaWF as baseline. */
#include "config.h"

#include <glib/gstdio.h>
#include <json-glib/json-glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "crease-animate.h"
#include "crease-bench-frames.h"
#include "crease-cli.h"
#include "crease-eri.h"
#include "crease-error.h"
#include "crease-json.h"
#include "crease-parallel.h"
#include "crease-regions.h"

/* Relative to the current folder: the photos of a checkout (tests/data/faces/README.md). */
#define BENCH_DEFAULT_FACES "tests/data/faces"

typedef struct {
  const char *id;
  const char *title;
  double target_ms;     /* the DaWF target; 0: judged by its ratio to case (h) */
  int frame_width, frame_height;   /* the frame-size cases: (c) padded into this frame */
  const char *base;     /* the frame-size case whose time and memory this one's ratio is to */
  gboolean jpeg;        /* the output a JPEG made from the target's own file */
} BenchCase;

static const BenchCase cases[] = {
  { "a", "aligned map, the 5 regions of 136.labels.png, cold", 150 },
  { "b", "aligned map, one region of ~300 000 unknowns, cold", 1500 },
  { "c", "full synth 136 -> 002 from JPEG to PNG, end to end", 400 },
  { "d", "re-solve of (a) after d0 changed (factorisation kept)", 15 },
  { "e", "synth 136 -> 002 after one landmark moved, preview (held regions)", 60 },
  /* (c) runs the defaults, the source pair densely aligned (its "align" stage); this is
   * (c) without it, the paper's D_src, so that the two lines give its cost. */
  { "f", "(c) with --align-source off (the paper's D_src), for the alignment's cost", 400 },
  { "g", "PNG writing: photo 136 as RGB, then its region map as grey", 100 },
  { "h", "(c) padded into a 1350×1800 frame, the face at the same size", 0, 1350, 1800 },
  { "i", "(c) padded into a 4000×3000 frame (12 MP)", 0, 4000, 3000, "h" },
  { "j", "(c) padded into an 8000×6000 frame (48 MP)", 0, 8000, 6000, "h" },
  { "k", "(h) to a JPEG from the target's own file instead of a PNG", 0, 1350, 1800, NULL,
    TRUE },
  { "l", "(i) to a JPEG from the target's own file instead of a PNG", 0, 4000, 3000, "k",
    TRUE },
  { "m", "animate 136 -> 002, 48 frames from JPEG (the frames made, not encoded), against (c)",
    0, 0, 0, "c" },
};

/* Case (m) may cost this many times one cold synth, case (c). */
#define ANIMATE_RATIO_TARGET 4.0

/* Case (i) may cost this much more than (h), in time and in peak memory: the cost follows
 * the face, not the frame. */
#define FRAME_RATIO_TARGET 1.5
/* Case (j), 48 MP, must not need gigabytes. */
#define FRAME_PEAK_TARGET_MB 1024.0

/* Samples of one case: total DaWF and ERI ms per repetition, and DaWF's stages. The
 * total is the sum of the stages; a cold run's stages overlap on the pool (the solver's
 * build beside the regions stage), so its wall time is kept too. */
typedef struct {
  GArray *dawf;
  GArray *wall;
  GArray *eri;
  GHashTable *stages;   /* name -> GArray of double */
  GPtrArray *order;     /* stage names in first-seen order */
  gsize unknowns;
} Samples;

static void
samples_init (Samples *s)
{
  s->dawf = g_array_new (FALSE, FALSE, sizeof (double));
  s->wall = g_array_new (FALSE, FALSE, sizeof (double));
  s->eri = g_array_new (FALSE, FALSE, sizeof (double));
  s->stages = g_hash_table_new_full (g_str_hash, g_str_equal, g_free,
                                     (GDestroyNotify) g_array_unref);
  s->order = g_ptr_array_new_with_free_func (g_free);
  s->unknowns = 0;
}

static void
samples_clear (Samples *s)
{
  g_array_unref (s->dawf);
  g_array_unref (s->wall);
  g_array_unref (s->eri);
  g_hash_table_unref (s->stages);
  g_ptr_array_unref (s->order);
}

static void
add_stage (Samples *s, const char *stage, double ms)
{
  GArray *values = g_hash_table_lookup (s->stages, stage);

  if (values == NULL)
    {
      values = g_array_new (FALSE, FALSE, sizeof (double));
      g_hash_table_insert (s->stages, g_strdup (stage), values);
      g_ptr_array_add (s->order, g_strdup (stage));
    }
  g_array_append_val (values, ms);
}

static void
add_result (Samples *s, const CreaseResult *result, double extra_ms)
{
  double total = crease_result_total_ms (result) + extra_ms;

  for (guint i = 0; i < result->timings->len; i++)
    {
      const CreaseTiming *t = &g_array_index (result->timings, CreaseTiming, i);
      add_stage (s, t->stage, t->ms);
    }
  g_array_append_val (s->dawf, total);
  s->unknowns = result->unknowns;
}

static double
median (GArray *values)
{
  return crease_percentile_of ((const double *) values->data, values->len, 50);
}

static double
now_ms (void)
{
  return g_get_monotonic_time () / 1000.0;
}

static double
peak_mb (void)
{
  struct rusage usage;

  getrusage (RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

/* The photos of the cases: 136 (source, neutral and smiling) and 002 (target). */
static gboolean
photo_paths (const char *faces, char *paths[4])
{
  paths[0] = g_build_filename (faces, "neutral", "136.jpg", NULL);
  paths[1] = g_build_filename (faces, "smiling", "136.jpg", NULL);
  paths[2] = g_build_filename (faces, "neutral", "002.jpg", NULL);
  paths[3] = g_build_filename (faces, "smiling", "136.labels.png", NULL);
  return g_file_test (paths[3], G_FILE_TEST_EXISTS);
}

static gboolean
load_aligned (const char *faces, CreaseInputs *inputs, GError **error)
{
  char *paths[4];
  gboolean ok;

  photo_paths (faces, paths);
  ok = crease_inputs_load_photos (inputs, (const char *const *) paths, error);
  if (ok)
    inputs->labels = crease_labels_load (paths[3], error);
  for (int i = 0; i < 4; i++)
    g_free (paths[i]);
  return ok && inputs->labels != NULL;
}

/* Case (b): one elliptic region of pi * 330 * 290 ~ 300 600 pixels on the face. */
static void
paint_ellipse (CreaseLabels *labels)
{
  double cx = labels->width / 2.0, cy = labels->height * 0.55;

  memset (labels->data, 0, (gsize) labels->width * labels->height);
  for (int y = 0; y < labels->height; y++)
    for (int x = 0; x < labels->width; x++)
      {
        double u = (x - cx) / 330.0, v = (y - cy) / 290.0;
        if (u * u + v * v <= 1.0)
          labels->data[(gsize) y * labels->width + x] = 1;
      }
}

/* ERI from scratch on the same photos, as the baseline of every case. */
static double
time_eri (const CreaseInputs *inputs)
{
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  g_autoptr (CreaseResult) result = NULL;
  double start = now_ms ();

  result = crease_pipeline_run (pipeline, inputs, CREASE_METHOD_ERI, CREASE_RUN_EXACT, NULL,
                                NULL);
  return result ? now_ms () - start : NAN;
}

static gboolean
run_cold (const CreaseInputs *inputs, int repeat, Samples *s, GError **error)
{
  for (int i = 0; i < repeat; i++)
    {
      g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
      g_autoptr (CreaseResult) result = NULL;
      double eri, start = now_ms (), wall;

      result = crease_pipeline_run (pipeline, inputs, CREASE_METHOD_DAWF, CREASE_RUN_EXACT,
                                    NULL, error);
      if (result == NULL)
        return FALSE;
      wall = now_ms () - start;
      g_array_append_val (s->wall, wall);
      add_result (s, result, 0);
      eri = time_eri (inputs);
      g_array_append_val (s->eri, eri);
    }
  return TRUE;
}

/* Case (d): the first run factorises; each later one changes only d0. */
static gboolean
run_d0_changes (const CreaseInputs *inputs, int repeat, Samples *s, GError **error)
{
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  g_autoptr (CreaseResult) first = NULL;
  CreaseInputs changed;

  first = crease_pipeline_run (pipeline, inputs, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, NULL,
                               error);
  if (first == NULL)
    return FALSE;
  crease_inputs_copy (inputs, &changed);
  for (int i = 0; i < repeat; i++)
    {
      g_autoptr (CreaseResult) result = NULL;
      double eri;

      changed.params.d0 = i % 2 ? 5.0 : 4.0;
      result = crease_pipeline_run (pipeline, &changed, CREASE_METHOD_DAWF, CREASE_RUN_EXACT,
                                    NULL, error);
      if (result == NULL)
        break;
      add_result (s, result, 0);
      eri = time_eri (inputs);
      g_array_append_val (s->eri, eri);
    }
  crease_inputs_clear (&changed);
  return s->dawf->len == (guint) repeat;
}

/* The photos of a synth case: the bench pair itself, or the frame written for case @id. */
static void
synth_paths (const char *faces, const char *frames, char *paths[4])
{
  if (frames == NULL)
    photo_paths (faces, paths);
  else
    crease_bench_frame_paths (frames, paths);
}

static gboolean
load_synth (const char *faces, const char *frames, CreaseInputs *inputs, GError **error)
{
  char *paths[4];
  gboolean ok;

  synth_paths (faces, frames, paths);
  ok = TRUE;
  for (int i = 0; ok && i < 3; i++)
    {
      g_autofree char *pts = g_strdup (paths[i]);
      strcpy (pts + strlen (pts) - 4, ".pts");
      inputs->landmarks[i] = crease_landmarks_load (pts, error);
      ok = inputs->landmarks[i] != NULL;
    }
  if (ok)
    inputs->labels = crease_labels_load (paths[3], error);
  /* As crease-cli synth does: the sources decoded only in their face boxes. */
  ok = ok && inputs->labels != NULL
       && crease_inputs_load_photos (inputs, (const char *const *) paths, error);
  for (int i = 0; i < 4; i++)
    g_free (paths[i]);
  return ok;
}

/* Case (c): from the JPEG files to the PNG on disk, as `crease-cli synth` does. */
static gboolean
run_synth (const char *faces, const char *frames, int repeat, CreaseAlignMode align,
           gboolean jpeg, Samples *s, GError **error)
{
  g_autofree char *dir = g_dir_make_tmp ("crease-bench-XXXXXX", error);
  g_autofree char *out = dir ? g_build_filename (dir, jpeg ? "out.jpg" : "out.png", NULL)
                             : NULL;
  g_autofree char *tn = NULL;
  char *paths[4];

  synth_paths (faces, frames, paths);
  tn = paths[2];
  g_free (paths[0]), g_free (paths[1]), g_free (paths[3]);

  for (int i = 0; dir && i < repeat; i++)
    {
      CreasePipeline *pipeline = crease_pipeline_new ();
      CreaseResult *result;
      CreaseInputs inputs;
      CreasePngDraft *draft;
      GBytes *png;
      double start = now_ms (), load_ms, save_start, eri;
      gboolean ok;

      crease_inputs_init (&inputs);
      if (!load_synth (faces, frames, &inputs, error))
        return FALSE;
      inputs.params.align_source = align;
      /* As crease-cli synth does: F_tn's rows away from the face deflated meanwhile
       * (its start counted in the load). */
      draft = crease_result_draft_start (&inputs, out);
      load_ms = now_ms () - start;
      result = crease_pipeline_run (pipeline, &inputs, CREASE_METHOD_DAWF,
                                    CREASE_RUN_IMAGE_ONLY, NULL, error);
      save_start = now_ms ();
      png = result ? crease_result_encode_from (result, result->dawf, out,
                                                jpeg ? tn : NULL, draft, error)
                   : NULL;
      ok = png && g_file_set_contents (out, g_bytes_get_data (png, NULL),
                                       (gssize) g_bytes_get_size (png), error);
      g_clear_pointer (&png, g_bytes_unref);
      if (ok)
        {
          add_stage (s, "load", load_ms);
          add_stage (s, "save", now_ms () - save_start);
          add_result (s, result, load_ms + now_ms () - save_start);
        }
      /* Freed before the baseline runs, so that the peak is DaWF's own. */
      g_clear_pointer (&draft, crease_png_draft_free);
      crease_result_free (result);
      crease_pipeline_free (pipeline);
      if (ok)
        {
          eri = time_eri (&inputs) + load_ms;
          g_array_append_val (s->eri, eri);
        }
      crease_inputs_clear (&inputs);
      if (!ok)
        return FALSE;
    }
  if (out)
    g_unlink (out);
  if (dir)
    g_rmdir (dir);
  return dir != NULL;
}

static gboolean
ignore_frame (const guint8 *rgb, int width, int height, int index, gpointer data,
              GError **error)
{
  return TRUE;
}

/* Case (m): as (c) from the JPEG files, then crease_animate()'s 48 frames. */
static gboolean
run_animate (const char *faces, int repeat, Samples *s, GError **error)
{
  for (int i = 0; i < repeat; i++)
    {
      g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
      CreaseAnimateStats st;
      CreaseInputs inputs;
      double start = now_ms (), load_ms, total;
      gboolean ok;

      crease_inputs_init (&inputs);
      ok = load_synth (faces, NULL, &inputs, error);
      load_ms = now_ms () - start;
      ok = ok && crease_animate (pipeline, &inputs, CREASE_METHOD_DAWF, 48, ignore_frame, NULL,
                                 NULL, &st, NULL, error);
      crease_inputs_clear (&inputs);
      if (!ok)
        return FALSE;
      total = now_ms () - start;
      add_stage (s, "load", load_ms);
      add_stage (s, "pipeline", st.pipeline_ms);
      add_stage (s, "frames", st.frames_ms);
      g_array_append_val (s->dawf, total);
    }
  return TRUE;
}

/* Case (e): a landmark of the source expression moves by one pixel per run, as in a drag. */
static gboolean
run_landmark_moves (const char *faces, int repeat, Samples *s, GError **error)
{
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  g_autoptr (CreaseResult) first = NULL;
  CreaseInputs inputs;
  gboolean ok = TRUE;

  crease_inputs_init (&inputs);
  if (!load_synth (faces, NULL, &inputs, error))
    return FALSE;
  first = crease_pipeline_run (pipeline, &inputs, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, NULL,
                               error);
  ok = first != NULL;
  for (int i = 0; ok && i < repeat; i++)
    {
      g_autoptr (CreaseResult) result = NULL;
      double eri;

      inputs.landmarks[CREASE_ROLE_SE]->points[54].x += i % 2 ? -1.0 : 1.0;
      result = crease_pipeline_run (pipeline, &inputs, CREASE_METHOD_DAWF, CREASE_RUN_PREVIEW,
                                    NULL, error);
      ok = result != NULL;
      if (ok)
        add_result (s, result, 0);
      eri = time_eri (&inputs);
      g_array_append_val (s->eri, eri);
    }
  crease_inputs_clear (&inputs);
  return ok;
}

/* Case (g): the PNG encoder and the atomic write, on a photo and on a label map. */
static gboolean
run_png (const char *faces, int repeat, Samples *s, GError **error)
{
  g_autofree char *dir = g_dir_make_tmp ("crease-bench-XXXXXX", error);
  g_autofree char *photo = dir ? g_build_filename (dir, "photo.png", NULL) : NULL;
  g_autofree char *map = dir ? g_build_filename (dir, "map.png", NULL) : NULL;
  CreaseInputs inputs;
  gboolean ok = dir != NULL;

  crease_inputs_init (&inputs);
  ok = ok && load_aligned (faces, &inputs, error);
  for (int i = 0; ok && i < repeat; i++)
    {
      double start = now_ms (), rgb_ms;

      ok = crease_image_save (inputs.image[CREASE_ROLE_SN], photo, error);
      rgb_ms = now_ms () - start;
      ok = ok && crease_labels_save (inputs.labels, map, error);
      if (!ok)
        break;
      add_stage (s, "rgb", rgb_ms);
      add_stage (s, "grey", now_ms () - start - rgb_ms);
      start = now_ms () - start;
      g_array_append_val (s->dawf, start);
    }
  crease_inputs_clear (&inputs);
  if (photo)
    g_unlink (photo);
  if (map)
    g_unlink (map);
  if (dir)
    g_rmdir (dir);
  return ok;
}

static gboolean
run_case (const char *id, const char *faces, const char *frames, int repeat, Samples *s,
          GError **error)
{
  CreaseInputs inputs;
  gboolean ok;

  if (g_str_equal (id, "c"))
    return run_synth (faces, NULL, repeat, CREASE_ALIGN_AUTO, FALSE, s, error);
  if (g_str_equal (id, "f"))
    return run_synth (faces, NULL, repeat, CREASE_ALIGN_OFF, FALSE, s, error);
  if (frames != NULL)
    return run_synth (faces, frames, repeat, CREASE_ALIGN_AUTO,
                      g_str_equal (id, "k") || g_str_equal (id, "l"), s, error);
  if (g_str_equal (id, "e"))
    return run_landmark_moves (faces, repeat, s, error);
  if (g_str_equal (id, "m"))
    return run_animate (faces, repeat, s, error);
  if (g_str_equal (id, "g"))
    return run_png (faces, repeat, s, error);
  crease_inputs_init (&inputs);
  ok = load_aligned (faces, &inputs, error);
  if (ok && g_str_equal (id, "b"))
    paint_ellipse (inputs.labels);
  if (ok)
    ok = g_str_equal (id, "d") ? run_d0_changes (&inputs, repeat, s, error)
                               : run_cold (&inputs, repeat, s, error);
  crease_inputs_clear (&inputs);
  return ok;
}

/* The child's answer: one JSON object on stdout. */
static char *
samples_to_json (const char *id, Samples *s)
{
  g_autoptr (JsonBuilder) b = json_builder_new ();
  g_autoptr (JsonNode) root = NULL;

  json_builder_begin_object (b);
  json_builder_set_member_name (b, "case");
  json_builder_add_string_value (b, id);
  crease_json_set_number (b, "dawf_ms", median (s->dawf));
  if (s->wall->len > 0)
    {
      crease_json_set_number (b, "wall_ms", median (s->wall));
      json_builder_set_member_name (b, "wall_runs_ms");
      json_builder_begin_array (b);
      for (guint i = 0; i < s->wall->len; i++)
        json_builder_add_double_value (b, g_array_index (s->wall, double, i));
      json_builder_end_array (b);
    }
  crease_json_set_number (b, "eri_ms", median (s->eri));
  json_builder_set_member_name (b, "unknowns");
  json_builder_add_int_value (b, s->unknowns);
  crease_json_set_number (b, "peak_mb", peak_mb ());
  json_builder_set_member_name (b, "stages");
  json_builder_begin_object (b);
  for (guint i = 0; i < s->order->len; i++)
    {
      const char *name = g_ptr_array_index (s->order, i);
      crease_json_set_number (b, name, median (g_hash_table_lookup (s->stages, name)));
    }
  json_builder_end_object (b);
  json_builder_end_object (b);
  root = json_builder_get_root (b);
  return json_to_string (root, FALSE);
}

static int
run_child (const char *id, const char *faces, const char *frames, int repeat)
{
  g_autoptr (GError) error = NULL;
  g_autofree char *json = NULL;
  Samples s;
  int status = 0;

  samples_init (&s);
  if (run_case (id, faces, frames, repeat, &s, &error))
    {
      json = samples_to_json (id, &s);
      g_print ("%s\n", json);
    }
  else
    {
      crease_cli_report_error (error);
      status = 1;
    }
  samples_clear (&s);
  return status;
}

static JsonObject *
spawn_case (const char *id, const char *faces, const char *frames, int repeat,
            JsonParser *parser)
{
  g_autofree char *exe = g_file_read_link ("/proc/self/exe", NULL);
  g_autofree char *repeat_text = g_strdup_printf ("%d", repeat);
  const char *argv[] = { exe, "bench", "--case", id, "--faces", faces, "--repeat",
                         repeat_text, frames ? "--frames" : NULL, frames, NULL };
  g_autofree char *out = NULL;
  g_autofree char *err = NULL;
  g_autoptr (GError) error = NULL;
  int status = 0;

  if (!g_spawn_sync (NULL, (char **) argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, &err,
                     &status, &error)
      || !g_spawn_check_wait_status (status, &error))
    {
      g_printerr ("case (%s) failed: %s\n%s", id, error->message, err ? err : "");
      return NULL;
    }
  if (!json_parser_load_from_data (parser, out, -1, &error))
    {
      g_printerr ("case (%s) answered no JSON: %s\n", id, error->message);
      return NULL;
    }
  return json_node_get_object (json_parser_get_root (parser));
}

static void
print_stages (JsonObject *stages)
{
  g_autoptr (GList) names = json_object_get_members (stages);

  g_print ("      stages (median ms):");
  for (GList *l = names; l; l = l->next)
    g_print (" %s %.1f", (const char *) l->data,
             json_object_get_double_member (stages, l->data));
  g_print ("\n");
}

/* The frame-size cases against their base case ((h) or (k)), the same face in a small
 * frame. */
static gboolean
print_frame_ratio (const BenchCase *c, JsonObject *o, JsonObject *small)
{
  double ms_ratio, mb_ratio, peak = json_object_get_double_member (o, "peak_mb");
  gboolean ok;

  if (small == NULL)
    {
      g_print ("      no ratio: case (%s) failed\n", c->base);
      return FALSE;
    }
  ms_ratio = json_object_get_double_member (o, "dawf_ms")
             / json_object_get_double_member (small, "dawf_ms");
  mb_ratio = peak / json_object_get_double_member (small, "peak_mb");
  if (g_str_equal (c->id, "j"))
    {
      ok = peak <= FRAME_PEAK_TARGET_MB;
      g_print ("      %d×%d / (%s): time ×%.2f, peak memory ×%.2f; peak target ≤ %.0f MB: "
               "%s\n", c->frame_width, c->frame_height, c->base, ms_ratio, mb_ratio, FRAME_PEAK_TARGET_MB,
               ok ? "met" : "MISSED");
      return ok;
    }
  ok = ms_ratio <= FRAME_RATIO_TARGET && mb_ratio <= FRAME_RATIO_TARGET;
  g_print ("      %d×%d / (%s): time ×%.2f, peak memory ×%.2f; target ≤ ×%.1f both: %s\n",
           c->frame_width, c->frame_height, c->base, ms_ratio, mb_ratio, FRAME_RATIO_TARGET,
           ok ? "met" : "MISSED");
  return ok;
}

static gboolean
print_case (const BenchCase *c, JsonObject *o, JsonObject *small)
{
  double dawf = json_object_get_double_member (o, "dawf_ms");
  double eri = json_object_get_null_member (o, "eri_ms")
               ? NAN : json_object_get_double_member (o, "eri_ms");
  double peak = json_object_get_double_member (o, "peak_mb");
  gboolean ok = c->target_ms == 0 || dawf <= c->target_ms;
  g_autofree char *target = c->target_ms > 0 ? g_strdup_printf ("target ≤ %.0f ms: %s   ",
                                                                c->target_ms,
                                                                ok ? "met" : "MISSED")
                                             : g_strdup ("");

  g_print ("(%s) %s\n", c->id, c->title);
  if (isnan (eri))
    g_print ("      %.1f ms   %speak %.0f MB\n", dawf, target, peak);
  else
    g_print ("      DaWF %.1f ms   ERI %.1f ms   DaWF/ERI %.2f   %s"
             "peak %.0f MB   %" G_GINT64_FORMAT " unknowns\n",
             dawf, eri, dawf / eri, target, peak, json_object_get_int_member (o, "unknowns"));
  print_stages (json_object_get_object_member (o, "stages"));
  if (g_str_equal (c->id, "m") && small != NULL)
    {
      double cold = json_object_get_double_member (small, "dawf_ms");
      gboolean met = dawf <= ANIMATE_RATIO_TARGET * cold;

      g_print ("      animate 48 frames %.1f ms, one cold synth (c) %.1f ms in the same run: "
               "x%.2f, target ≤ x%.0f: %s\n", dawf, cold, dawf / cold, ANIMATE_RATIO_TARGET,
               met ? "met" : "MISSED");
      ok = ok && met;
    }
  else if (c->base != NULL)
    ok = print_frame_ratio (c, o, small) && ok;
  if (g_str_equal (c->id, "c"))
    {
      g_print ("      peak memory target ≤ 400 MB: %s\n", peak <= 400 ? "met" : "MISSED");
      ok = ok && peak <= 400;
    }
  return ok;
}

/* Writes the padded photos of the frame-size cases under @dir, one folder per case. */
static char *
write_frames (const char *faces, const char *dir, const BenchCase *c, GError **error)
{
  g_autofree char *name = g_strdup_printf ("%dx%d", c->frame_width, c->frame_height);
  char *frame = g_build_filename (dir, name, NULL);
  char *paths[4];
  gboolean ok;

  photo_paths (faces, paths);
  ok = crease_bench_write_frame ((const char *const *) paths, c->frame_width,
                                 c->frame_height, frame, error);
  for (int i = 0; i < 4; i++)
    g_free (paths[i]);
  if (!ok)
    g_clear_pointer (&frame, g_free);
  return frame;
}

static void
remove_frames (const char *dir)
{
  g_autoptr (GDir) d = dir ? g_dir_open (dir, 0, NULL) : NULL;
  const char *name;

  while (d && (name = g_dir_read_name (d)))
    {
      g_autofree char *sub = g_build_filename (dir, name, NULL);
      g_autoptr (GDir) sd = g_dir_open (sub, 0, NULL);
      const char *file;

      while (sd && (file = g_dir_read_name (sd)))
        {
          g_autofree char *path = g_build_filename (sub, file, NULL);
          g_unlink (path);
        }
      g_rmdir (sub);
    }
  if (dir)
    g_rmdir (dir);
}

/* Runs case @c in a child; the frame-size cases first get their photos (not timed). */
static JsonObject *
run_one (const BenchCase *c, const char *faces, const char *frames_dir, int repeat,
         JsonParser *parser)
{
  g_autoptr (GError) error = NULL;
  g_autofree char *frame = NULL;

  if (c->frame_width == 0)
    return spawn_case (c->id, faces, NULL, repeat, parser);
  if (frames_dir == NULL || !(frame = write_frames (faces, frames_dir, c, &error)))
    {
      g_printerr ("case (%s) failed: %s\n", c->id,
                  error ? error->message : "no temporary folder");
      return NULL;
    }
  return spawn_case (c->id, faces, frame, repeat, parser);
}

/* Whether case @id is to run: all when @only is NULL; a base case also whenever a case is
 * timed against it. */
static gboolean
wanted (const BenchCase *c, const char *only)
{
  if (only == NULL || strchr (only, c->id[0]) != NULL)
    return TRUE;
  for (guint i = 0; i < G_N_ELEMENTS (cases); i++)
    if (cases[i].base && g_str_equal (cases[i].base, c->id) && strchr (only, cases[i].id[0]))
      return TRUE;
  return FALSE;
}

/* The index of case @id. */
static guint
case_index (const char *id)
{
  guint i = 0;

  while (i + 1 < G_N_ELEMENTS (cases) && !g_str_equal (cases[i].id, id))
    i++;
  return i;
}

static int
run_parent (const char *faces, const char *only, int repeat)
{
  int n_run = 0;
  int missed = 0, failed = 0;
  g_autofree char *frames_dir = g_dir_make_tmp ("crease-bench-frames-XXXXXX", NULL);
  JsonParser *parsers[G_N_ELEMENTS (cases)] = { NULL };
  JsonObject *done[G_N_ELEMENTS (cases)] = { NULL };

  g_print ("crease-cli bench: %d repetitions per case, medians; photos from %s; %d cores, "
           "a pool of %u threads\n"
           "(ERI runs from scratch on the same inputs in the same process, as baseline)\n\n",
           repeat, faces, g_get_num_processors (), crease_parallel_threads ());
  for (guint i = 0; i < G_N_ELEMENTS (cases); i++)
    {
      JsonObject *base = cases[i].base ? done[case_index (cases[i].base)] : NULL;

      if (!wanted (&cases[i], only))
        continue;
      n_run++;
      parsers[i] = json_parser_new ();
      done[i] = run_one (&cases[i], faces, frames_dir, repeat, parsers[i]);
      if (done[i] == NULL)
        failed++;
      else if (!print_case (&cases[i], done[i], base))
        missed++;
    }
  for (guint i = 0; i < G_N_ELEMENTS (cases); i++)
    g_clear_object (&parsers[i]);
  remove_frames (frames_dir);
  g_print ("\n%d cases: %d met their targets, %d missed, %d failed\n",
           n_run, n_run - missed - failed, missed, failed);
  return failed ? 1 : 0;
}

int
crease_cli_bench (int argc, char **argv)
{
  g_autoptr (GOptionContext) context = g_option_context_new ("- time the fixed cases");
  g_autoptr (GError) error = NULL;
  g_autofree char *only = NULL;
  g_autofree char *faces = NULL;
  g_autofree char *frames = NULL;
  g_autofree char *cases_list = NULL;
  int repeat = 7;
  GOptionEntry entries[] = {
    { "case", 0, 0, G_OPTION_ARG_STRING, &only, "run one case (a–m) in this process", "X" },
    { "frames", 0, 0, G_OPTION_ARG_FILENAME, &frames,
      "with --case h, i, j, k or l: the folder of padded photos the bench wrote", "DIR" },
    { "faces", 0, 0, G_OPTION_ARG_FILENAME, &faces,
      "the photos: neutral/ and smiling/ with 136 and 002 (./tests/data/faces)", "DIR" },
    { "repeat", 0, 0, G_OPTION_ARG_INT, &repeat, "repetitions per case (7)", "N" },
    { "cases", 0, 0, G_OPTION_ARG_STRING, &cases_list,
      "run only these cases, each in its own process, e.g. hij (all)", "LIST" },
    { NULL }
  };

  g_option_context_add_main_entries (context, entries, NULL);
  if (!g_option_context_parse (context, &argc, &argv, &error) || repeat < 1)
    {
      g_printerr ("crease-cli: error: %s\n", error ? error->message : "--repeat must be ≥ 1");
      return 2;
    }
  /* The repository's photos, found from the checkout: an installed binary holds no
   * build path. */
  if (faces == NULL && g_file_test (BENCH_DEFAULT_FACES, G_FILE_TEST_IS_DIR))
    faces = g_strdup (BENCH_DEFAULT_FACES);
  if (faces == NULL)
    {
      g_printerr ("crease-cli: error: no benchmark photos: %s is not in the current folder. "
                  "Run the bench from the top of a Crease checkout, or give --faces DIR "
                  "(a folder with neutral/ and smiling/ holding 136 and 002).\n",
                  BENCH_DEFAULT_FACES);
      return 1;
    }
  if (!g_file_test (faces, G_FILE_TEST_IS_DIR))
    {
      g_printerr ("crease-cli: error: the benchmark photos are not at %s: give --faces DIR "
                  "(a folder with neutral/ and smiling/ holding 136 and 002).\n", faces);
      return 1;
    }
  if (only)
    return run_child (only, faces, frames, repeat);
  return run_parent (faces, cases_list, repeat);
}
