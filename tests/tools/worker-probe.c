/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Times a landmark drag's previews through the editor's worker thread, as the editor asks
 * for them (DaWF alone, full size, the DaWF view's texture): 40 moves (CREASE_PROBE_MOVES)
 * of landmark 48 of the source expression on a 4 px circle, 136 -> 002, its photos loaded as
 * the editor loads them. Prints the medians of the worker's total (its stages, "unstaged"
 * and "textures", what the live bench's worker median is of), of process CPU time per move
 * and of each stage (summed in a move by name, as drag-probe). No display needed. */
#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crease-worker.h"
#include "probe-time.h"
#include "test-util.h"

typedef struct {
  guint64 answered;
  CreaseResult *result;
  GdkTexture *shown;          /* held until the next reply, as the result view does */
} Probe;

static void
on_reply (CreaseWorkerReply *reply, gpointer data)
{
  Probe *p = data;
  int k = crease_mapping_index (CREASE_METHOD_DAWF);

  g_assert_no_error (reply->error);
  p->answered = reply->answers;
  g_clear_pointer (&p->result, crease_result_free);
  p->result = g_steal_pointer (&reply->result);
  if (reply->mapped[k] != NULL)
    g_set_object (&p->shown, reply->mapped[k]);
}

static void
wait_for (Probe *p, guint64 generation)
{
  while (p->answered < generation)
    g_main_context_iteration (NULL, TRUE);
}

static void
load_inputs (CreaseInputs *in)
{
  const char *kinds[3] = { "neutral", "smiling", "neutral" };
  const char *ids[3] = { "136", "136", "002" };
  g_autofree char *labels = test_face_path ("smiling", "136", ".labels.png");
  g_autoptr (GError) error = NULL;

  crease_inputs_init (in);
  for (int i = 0; i < 3; i++)
    {
      g_autofree char *jpg = test_face_path (kinds[i], ids[i], ".jpg");
      g_autofree char *pts = test_face_path (kinds[i], ids[i], ".pts");

      in->image[i] = crease_image_load_rgb8 (jpg, &error);
      g_assert_no_error (error);
      in->landmarks[i] = crease_landmarks_load (pts, &error);
      g_assert_no_error (error);
    }
  in->labels = crease_labels_load (labels, &error);
  g_assert_no_error (error);
  in->labels_stamp = crease_labels_stamp_new ();
}

int
main (int argc, char **argv)
{
  Probe p = { 0 };
  CreaseWorker *worker = crease_worker_new (on_reply, &p);
  CreaseInputs in;
  CreasePoint origin;
  static double total[PROBE_MAX_MOVES], cpu[PROBE_MAX_MOVES], flt[PROBE_MAX_MOVES];
  static ProbeStages stages;
  int n_moves = g_getenv ("CREASE_PROBE_MOVES") ? CLAMP (atoi (g_getenv ("CREASE_PROBE_MOVES")), 1, PROBE_MAX_MOVES) : 40;
  CreaseTextures shown = CREASE_TEXTURE_DAWF;

  load_inputs (&in);
  crease_worker_set_on_screen (worker, shown);
  wait_for (&p, crease_worker_submit (worker, &in, CREASE_METHOD_DAWF | CREASE_METHOD_WARP,
                                      CREASE_RUN_EXACT, 1, shown));
  origin = in.landmarks[CREASE_ROLE_SE]->points[48];
  for (int k = 0; k < n_moves; k++)
    {
      double angle = k * 2 * G_PI / 12, c0 = probe_cpu_ms (), f0 = probe_faults ();

      in.landmarks[CREASE_ROLE_SE]->points[48]
        = (CreasePoint) { origin.x + 4 * cos (angle), origin.y + 4 * sin (angle) };
      wait_for (&p, crease_worker_submit (worker, &in, CREASE_METHOD_DAWF, CREASE_RUN_PREVIEW,
                                          1, shown));
      cpu[k] = probe_cpu_ms () - c0;
      flt[k] = probe_faults () - f0;
      g_assert_nonnull (p.result);
      total[k] = crease_result_total_ms (p.result);
      probe_stages_add (&stages, p.result->timings, k);
    }
  printf ("worker-probe: %d moves, worker median %.1f ms, process CPU median %.1f ms, "
          "page faults median %.0f\n", n_moves, probe_median (total, n_moves), probe_median (cpu, n_moves),
          probe_median (flt, n_moves));
  probe_stages_print (&stages);
  crease_worker_free (worker);
  g_clear_pointer (&p.result, crease_result_free);
  g_clear_object (&p.shown);
  crease_inputs_clear (&in);
  (void) argc;
  (void) argv;
  return 0;
}
