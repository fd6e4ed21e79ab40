/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Landmark repairs (doc/algorithm.md §1, §3) on faces of other shapes and frames (rolled,
 * at the edge, tiny), the demo under jitter and every cross pair of the test photos. */
#include "config.h"

#include <gdk-pixbuf/gdk-pixbuf.h>
#include <json-glib/json-glib.h>
#include <math.h>
#include <string.h>

#include "crease-demo.h"
#include "crease-error.h"
#include "crease-mesh.h"
#include "crease-pipeline.h"
#include "crease-plane.h"
#include "crease-repair.h"
#include "crease-report.h"
#include "crease-transfer.h"
#include "repair-util.h"
#include "test-util.h"

/* ---- other frames ---- */

/* @src resampled by the map dst -> src inverse of @m (src -> dst), bilinear, border
 * pixels replicated, onto @w x @h. */
static CreaseImage *
warp_image (const CreaseImage *src, const double m[6], int w, int h)
{
  CreaseImage *out = crease_image_new (w, h, src->channels);
  double det = m[0] * m[4] - m[1] * m[3];
  double i0 = m[4] / det, i1 = -m[1] / det, i3 = -m[3] / det, i4 = m[0] / det;

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        double u = x - m[2], v = y - m[5];
        double sx = i0 * u + i1 * v, sy = i3 * u + i4 * v;

        for (int c = 0; c < src->channels; c++)
          crease_image_plane (out, c)[(gsize) y * w + x] = (float) crease_plane_bilinear (
              crease_image_plane (src, c), src->width, src->height, sx, sy);
      }
  return out;
}

static CreaseLabels *
warp_labels (const CreaseLabels *src, const double m[6], int w, int h)
{
  CreaseLabels *out = crease_labels_new (w, h);
  double det = m[0] * m[4] - m[1] * m[3];
  double i0 = m[4] / det, i1 = -m[1] / det, i3 = -m[3] / det, i4 = m[0] / det;

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        double u = x - m[2], v = y - m[5];
        long sx = lround (i0 * u + i1 * v), sy = lround (i3 * u + i4 * v);

        if (sx >= 0 && sy >= 0 && sx < src->width && sy < src->height)
          out->data[(gsize) y * w + x] = src->data[sy * src->width + sx];
      }
  return out;
}

/* Moves image @role of @in (and its landmarks, and the region map with SE) by the
 * similarity: rotation @degrees about the image centre, scale @scale, then the centre
 * to (@cx, @cy) of a new @w x @h frame. */
static void
move_image (CreaseInputs *in, CreaseRole role, double degrees, double scale, int w, int h,
            double cx, double cy)
{
  CreaseImage *img = in->image[role];
  CreaseLandmarks *l = in->landmarks[role];
  double a = degrees * G_PI / 180, c = scale * cos (a), s = scale * sin (a);
  double ox = (img->width - 1) / 2.0, oy = (img->height - 1) / 2.0;
  double m[6] = { c, -s, cx - (c * ox - s * oy), s, c, cy - (s * ox + c * oy) };
  CreaseImage *moved = warp_image (img, m, w, h);

  for (int i = 0; i < l->n; i++)
    {
      CreasePoint p = l->points[i];
      l->points[i].x = m[0] * p.x + m[1] * p.y + m[2];
      l->points[i].y = m[3] * p.x + m[4] * p.y + m[5];
    }
  if (role == CREASE_ROLE_SE)
    {
      CreaseLabels *labels = warp_labels (in->labels, m, w, h);
      crease_labels_free (in->labels);
      in->labels = labels;
    }
  crease_image_unref (in->image[role]);
  in->image[role] = moved;
}

/* The result of a run on the demo with its images moved. */
static void
check_moved (const char *what, CreaseRole role, double degrees, double scale, int w, int h,
             double cx, double cy)
{
  CreaseInputs in;
  g_autoptr (CreaseResult) r = NULL;

  demo_inputs (&in);
  move_image (&in, role, degrees, scale, w, h, cx, cy);
  g_test_message ("%s: %s %d × %d, rolled %.0f°, scale %.2f, IOD %.1f px", what,
                  crease_role_name (role), w, h, degrees, scale,
                  crease_landmarks_iod (in.landmarks[role]));
  r = run_ok (&in);
  log_repairs (r);
  g_assert_cmpint (r->frame_width, ==, in.image[CREASE_ROLE_TN]->width);
  g_assert_cmpint (r->frame_x + r->width, <=, r->frame_width);
  for (guint i = 0; i < r->repairs->len; i++)
    g_assert_cmpfloat (g_array_index (r->repairs, CreaseRepair, i).moved_iod, <=, 0.15);
  crease_inputs_clear (&in);
}

static void
test_rolled_heads (void)
{
  for (int sign = -1; sign <= 1; sign += 2)
    {
      check_moved ("rolled target", CREASE_ROLE_TN, 20 * sign, 1, 300, 300, 150, 150);
      check_moved ("rolled source", CREASE_ROLE_SN, 20 * sign, 1, 300, 300, 150, 150);
      check_moved ("rolled expression", CREASE_ROLE_SE, 12 * sign, 1, 300, 300, 150, 150);
    }
}

/* 16:9 and portrait frames, the face off-centre, on either side: the old proportional
 * frame stretched the background and folded a 1360 × 800 target. */
static void
test_frames (void)
{
  check_moved ("16:9 target", CREASE_ROLE_TN, 0, 1, 480, 270, 240, 135);
  check_moved ("16:9 target, face off-centre", CREASE_ROLE_TN, 0, 1, 480, 270, 330, 140);
  check_moved ("1360:800 target", CREASE_ROLE_TN, 0, 1, 435, 256, 217, 128);
  check_moved ("16:9 source", CREASE_ROLE_SN, 0, 1, 480, 270, 160, 135);
  check_moved ("portrait source", CREASE_ROLE_SN, 0, 1.2, 300, 450, 150, 200);
  check_moved ("portrait target", CREASE_ROLE_TN, 0, 1, 256, 400, 128, 160);
}

/* The centre to give the demo's image @role in a frame @w wide so that its landmarks'
 * box lies @dx px from the left (or, negative, from the right) and @dy px from the top. */
static CreasePoint
centre_for_edge (CreaseRole role, int w, double dx, double dy)
{
  CreaseInputs in;
  const CreaseLandmarks *l;
  double x0 = G_MAXDOUBLE, x1 = -G_MAXDOUBLE, y0 = G_MAXDOUBLE;
  double c = (DEMO_SIZE - 1) / 2.0;
  CreasePoint centre;

  demo_inputs (&in);
  l = in.landmarks[role];
  for (int i = 0; i < l->n; i++)
    {
      x0 = MIN (x0, l->points[i].x);
      x1 = MAX (x1, l->points[i].x);
      y0 = MIN (y0, l->points[i].y);
    }
  centre.x = dx >= 0 ? c - x0 + dx : (w - 1) + dx - (x1 - c);
  centre.y = c - y0 + dy;
  crease_inputs_clear (&in);
  return centre;
}

/* A face at the frame's edge: its landmarks 3 px from the border. */
static void
test_face_at_edge (void)
{
  CreasePoint c = centre_for_edge (CREASE_ROLE_TN, DEMO_SIZE, 3, 0);

  check_moved ("target at the left edge", CREASE_ROLE_TN, 0, 1, DEMO_SIZE, DEMO_SIZE, c.x,
               (DEMO_SIZE - 1) / 2.0);
  c = centre_for_edge (CREASE_ROLE_TN, 240, -3, 3);
  check_moved ("target in the top-right corner", CREASE_ROLE_TN, 0, 1, 240, 240, c.x, c.y);
  c = centre_for_edge (CREASE_ROLE_SN, 240, 3, 3);
  check_moved ("source in the top-left corner", CREASE_ROLE_SN, 0, 1, 240, 240, c.x, c.y);
}

/* A tiny face: IOD just above 10 px, all three images. */
static void
test_tiny_face (void)
{
  CreaseInputs in;
  g_autoptr (CreaseResult) r = NULL;
  double k;

  demo_inputs (&in);
  for (int role = 0; role < 3; role++)
    {
      int size;

      k = 10.6 / crease_landmarks_iod (in.landmarks[role]);
      size = (int) ceil (DEMO_SIZE * k) + 6;
      move_image (&in, role, 0, k, size, size, size / 2.0, size / 2.0);
    }
  g_test_message ("IOD %.2f px in %d × %d", crease_landmarks_iod (in.landmarks[CREASE_ROLE_TN]),
                  in.image[CREASE_ROLE_TN]->width, in.image[CREASE_ROLE_TN]->height);
  g_assert_cmpfloat (crease_landmarks_iod (in.landmarks[CREASE_ROLE_TN]), >, 10);
  r = run_ok (&in);
  log_repairs (r);
  crease_inputs_clear (&in);
}

/* ---- robustness ---- */

/* The demo with every landmark of every image jittered by up to ±3 px (fixed seeds):
 * never refused, never folded. */
static void
test_jitter (void)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  int n_trials = g_test_slow () ? 200 : 12, n_repaired = 0;
  double largest = 0;
  CreaseInputs base;

  demo_inputs (&base);
  for (int trial = 0; trial < n_trials; trial++)
    {
      GRand *rand = g_rand_new_with_seed (1000 + trial);
      g_autoptr (GError) error = NULL;
      g_autoptr (CreaseResult) r = NULL;
      CreaseInputs in;

      crease_inputs_copy (&base, &in);
      for (int role = 0; role < 3; role++)
        for (int i = 0; i < in.landmarks[role]->n; i++)
          {
            in.landmarks[role]->points[i].x += g_rand_double_range (rand, -3, 3);
            in.landmarks[role]->points[i].y += g_rand_double_range (rand, -3, 3);
          }
      r = crease_pipeline_run (p, &in, CREASE_METHOD_WARP, CREASE_RUN_IMAGE_ONLY, NULL, &error);
      if (error)
        g_test_message ("trial %d: %s", trial, error->message);
      g_assert_no_error (error);
      g_assert_cmpint (r->mesh_inverted, ==, 0);
      n_repaired += r->repairs->len > 0;
      for (guint k = 0; k < r->repairs->len; k++)
        largest = MAX (largest, g_array_index (r->repairs, CreaseRepair, k).moved_iod);
      crease_inputs_clear (&in);
      g_rand_free (rand);
    }
  g_test_message ("%d trials, %d with repairs, largest %.4f IOD", n_trials, n_repaired,
                  largest);
  crease_inputs_clear (&base);
}

/* The largest repair of an input image (not the result's), in px; 0 when none. */
static double
input_repairs_px (const CreaseResult *r)
{
  double most = 0;

  for (guint k = 0; k < r->repairs->len; k++)
    {
      const CreaseRepair *rep = &g_array_index (r->repairs, CreaseRepair, k);

      if (rep->image != CREASE_REPAIR_RESULT)
        most = MAX (most, rep->moved_px);
    }
  return most;
}

/* The editor's Apply Repairs writes each input's repaired landmarks (landmarks_used)
 * into the document; the run on them must repair no input again. A target landmark
 * dragged past its neighbour on 136 -> 002 (the mouth corner 48 past the inner lip's
 * corner 60, a jaw point past the next) folds the sources' meshes. Their unfolding
 * brought 48 and 60 within 0.3 px; §1 separated them on the next run, which folded and
 * repaired the sources again. */
static void
test_apply_is_final (void)
{
  static const struct { int moved, past; double px; } cases[] = {
    { 48, 60, 6 }, { 48, 60, 12 }, { 48, 60, 18 }, { 48, 60, 24 },
    { 5, 6, 4 }, { 5, 6, 10 }, { 11, 10, 4 }, { 11, 10, 10 },
  };
  CreaseInputs base;

  test_load_pair ("136", "002", FALSE, &base);
  base.params.align_source = CREASE_ALIGN_OFF;   /* pixels only: the same meshes */
  for (guint k = 0; k < G_N_ELEMENTS (cases); k++)
    {
      g_autoptr (CreaseResult) first = NULL, again = NULL;
      CreaseInputs in;
      CreasePoint *p, q;
      double dx, dy, len;
      char *said;

      crease_inputs_copy (&base, &in);
      p = &in.landmarks[CREASE_ROLE_TN]->points[cases[k].moved];
      q = in.landmarks[CREASE_ROLE_TN]->points[cases[k].past];
      dx = q.x - p->x;
      dy = q.y - p->y;
      len = hypot (dx, dy);
      p->x = q.x + dx / len * cases[k].px;
      p->y = q.y + dy / len * cases[k].px;
      first = run_ok (&in);
      said = crease_repairs_summary (first->repairs);
      g_test_message ("%d %g px past %d: %.1f px on the inputs; %s", cases[k].moved,
                      cases[k].px, cases[k].past, input_repairs_px (first), said);
      g_free (said);
      g_assert_cmpfloat (input_repairs_px (first), >, 1);
      for (int r = 0; r < 3; r++)
        {
          crease_landmarks_free (in.landmarks[r]);
          in.landmarks[r] = crease_landmarks_copy (first->landmarks_used[r]);
        }
      again = run_ok (&in);
      said = crease_repairs_summary (again->repairs);
      g_test_message ("after Apply Repairs: %s", said);
      g_free (said);
      g_assert_cmpfloat (input_repairs_px (again), <, 1e-6);
      for (int r = 0; r < 3; r++)
        g_assert_cmpfloat (moved_most (again->landmarks_used[r], in.landmarks[r]), <, 1e-6);
      crease_inputs_clear (&in);
    }
  crease_inputs_clear (&base);
}

/* Every cross pair (source i, target j, i != j) of the test photos, geometry only: the
 * §1 repairs, the transfer, the four meshes and their unfolding, all fold-free. (The
 * full runs, images included, are tests/tools/cross-pairs.sh; with CREASE_FACES_DIR set
 * to the 16 annotated faces of the London set this covers their 240 pairs.) */
static void
test_cross_pairs (void)
{
  g_auto (GStrv) ids = test_face_ids ();
  int n = g_strv_length (ids), n_pairs = 0, n_repaired = 0;
  CreaseLandmarks **neutral = g_new0 (CreaseLandmarks *, n);
  CreaseLandmarks **smiling = g_new0 (CreaseLandmarks *, n);
  int *width = g_new (int, n), *height = g_new (int, n);
  double largest = 0;

  g_assert_cmpint (n, >=, 4);
  for (int i = 0; i < n; i++)
    {
      g_autofree char *np = g_strdup_printf ("neutral/%s.pts", ids[i]);
      g_autofree char *sp = g_strdup_printf ("smiling/%s.pts", ids[i]);
      g_autofree char *jpg = test_face_path ("neutral", ids[i], ".jpg");
      g_autoptr (GError) error = NULL;

      g_assert_nonnull (gdk_pixbuf_get_file_info (jpg, &width[i], &height[i]));
      neutral[i] = load_face (np);
      smiling[i] = load_face (sp);
      g_assert_true (crease_landmarks_repair (neutral[i], width[i], height[i],
                                              CREASE_REPAIR_SOURCE_NEUTRAL, NULL, &error));
      g_assert_true (crease_landmarks_repair (smiling[i], width[i], height[i],
                                              CREASE_REPAIR_SOURCE_EXPRESSION, NULL, &error));
      g_assert_no_error (error);
    }
  for (int t = 0; t < n; t++)
    {
      g_autoptr (GError) error = NULL;
      g_autoptr (CreaseTopology) topo = crease_topology_build (neutral[t], width[t],
                                                               height[t], &error);

      g_assert_no_error (error);
      for (int s = 0; s < n; s++)
        {
          const CreaseLandmarks *sets[3] = { neutral[s], smiling[s], NULL };
          g_autoptr (CreaseLandmarks) te = NULL;

          if (s == t)
            continue;
          te = crease_transfer (neutral[s], smiling[s], neutral[t], NULL, &error);
          g_assert_no_error (error);
          sets[2] = te;
          for (int k = 0; k < 3; k++)
            {
              g_autoptr (CreaseLandmarks) moved = crease_landmarks_copy (sets[k]);
              CreaseMeshRest rest = k == 2 ? CREASE_MESH_TARGET_GRID : CREASE_MESH_OWN_REST;
              g_autoptr (CreaseMesh) mesh = crease_mesh_place_unchecked (topo, moved, rest, &error);
              double iod = crease_landmarks_iod (k == 2 ? neutral[t] : sets[k]), d;
              int inverted;

              g_assert_no_error (error);
              if (!crease_mesh_unfold (topo, mesh, moved, rest, 0.15 * iod, "mesh", NULL, &error))
                g_test_message ("%s onto %s: %s", ids[s], ids[t], error->message);
              g_assert_no_error (error);
              crease_mesh_quality (topo, mesh, &inverted, NULL);
              g_assert_cmpint (inverted, ==, 0);
              d = moved_most (moved, sets[k]) / iod;
              n_repaired += d > 0;
              largest = MAX (largest, d);
            }
          n_pairs++;
        }
    }
  g_test_message ("%d faces, %d pairs, %d meshes unfolded, largest change %.4f IOD", n,
                  n_pairs, n_repaired, largest);
  g_assert_cmpint (n_pairs, ==, n * (n - 1));
  for (int i = 0; i < n; i++)
    {
      crease_landmarks_free (neutral[i]);
      crease_landmarks_free (smiling[i]);
    }
  g_free (neutral);
  g_free (smiling);
  g_free (width);
  g_free (height);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/repair/rolled-heads", test_rolled_heads);
  g_test_add_func ("/repair/frames", test_frames);
  g_test_add_func ("/repair/face-at-edge", test_face_at_edge);
  g_test_add_func ("/repair/tiny-face", test_tiny_face);
  g_test_add_func ("/repair/jitter", test_jitter);
  g_test_add_func ("/repair/cross-pairs", test_cross_pairs);
  g_test_add_func ("/repair/apply-is-final", test_apply_is_final);
  return g_test_run ();
}
