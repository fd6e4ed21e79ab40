/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of what compose tells of each method's output: the box out of which it is the
 * method's last output, to the bit, and the outputs' numbers (the editor's tiles are made
 * again only there). */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-pipeline.h"
#include "test-util.h"

static CreaseResult *
run (CreasePipeline *live, const CreaseInputs *in, CreaseRunFlags flags)
{
  g_autoptr (GError) error = NULL;
  CreaseResult *result = crease_pipeline_run (live, in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI,
                                              flags, NULL, &error);

  g_assert_no_error (error);
  return result;
}

/* Every pixel where @b's @image differs from @a's lies in @box. */
static void
assert_changes_in (const CreaseImage *a, const CreaseImage *b, const CreaseRect *box)
{
  for (int c = 0; c < a->channels; c++)
    for (int y = 0; y < a->height; y++)
      for (int x = 0; x < a->width; x++)
        {
          gsize i = (gsize) c * crease_image_n_pixels (a) + (gsize) y * a->width + x;

          if (memcmp (&a->data[i], &b->data[i], sizeof (float)) == 0)
            continue;
          if (x < box->x || x >= box->x + box->width || y < box->y || y >= box->y + box->height)
            g_error ("pixel (%d, %d) changed outside the box (%d, %d) %d x %d", x, y, box->x,
                     box->y, box->width, box->height);
        }
}

/* Each result says, per method, the box out of which its RGB image and D_syn are the
 * last result's: a dab's is small, d0's all of BM, a new warp all of the grid, an
 * unchanged method keeps its number. Random dabs and erases, paint and erase, a d0 step,
 * a landmark move. */
static void
test_changed_box (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (5);
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  g_autoptr (CreaseResult) last = NULL;
  int dawf = crease_mapping_index (CREASE_METHOD_DAWF);
  int eri = crease_mapping_index (CREASE_METHOD_ERI);
  CreaseInputs in;
  CreaseRect painted;
  int small = 0;

  test_demo_inputs (&in, 256);
  /* As the live tests run it: a dab changes the detail mapped, not the source's alignment. */
  in.params.detail = CREASE_DETAIL_FOLDS;
  in.params.align_source = CREASE_ALIGN_OFF;
  in.labels_stamp = crease_labels_stamp_new ();
  crease_labels_log_add (log, in.labels_stamp, NULL);
  in.labels_log = log;
  g_assert_true (crease_labels_bounds (in.labels, &painted));
  last = run (live, &in, CREASE_RUN_EXACT);
  for (int k = 0; k < 26; k++)
    {
      g_autoptr (CreaseResult) next = NULL;

      if (k == 20)
        in.params.d0 += 1.5;
      else if (k == 23)
        in.landmarks[CREASE_ROLE_SE]->points[48].y += 2.0;
      else
        {
          double x = painted.x + g_rand_double_range (rand, -6, painted.width + 6);
          double y = painted.y + g_rand_double_range (rand, -6, painted.height + 6);
          double r = g_rand_double_range (rand, 1, 6);

          test_dab (&in, log, x, y, r, (guint8) g_rand_int_range (rand, 0, 4));
        }
      next = run (live, &in, k % 3 == 2 ? CREASE_RUN_PREVIEW : CREASE_RUN_EXACT);
      for (int m = 0; m < 2; m++)
        {
          int i = m == 0 ? dawf : eri;
          const CreaseRect *box = &next->out_changed[i];
          CreaseImage *a_rgb, *a_d, *b_rgb, *b_d;

          crease_result_method (last, crease_mappings[i], &a_rgb, &a_d, NULL, NULL);
          crease_result_method (next, crease_mappings[i], &b_rgb, &b_d, NULL, NULL);
          g_assert_cmpuint (next->out_serial[i], >, 0);
          if (next->out_serial[i] == last->out_serial[i])
            {
              g_assert_true (b_rgb == a_rgb);
              continue;
            }
          g_assert_cmpuint (next->out_serial[i], ==, last->out_serial[i] + 1);
          assert_changes_in (a_rgb, b_rgb, box);
          assert_changes_in (a_d, b_d, box);
          small += k < 20 && box->width * box->height < next->width * next->height / 8;
          if (k == 23)
            g_assert_cmpint (box->width * box->height, ==, next->width * next->height);
        }
      g_clear_pointer (&last, crease_result_free);
      last = g_steal_pointer (&next);
    }
  g_assert_cmpint (small, >=, 20);
  crease_inputs_clear (&in);
}

/* A result shares the pipeline's region map of the te grid: a run that leaves it (a d0
 * step) gives the same map, a dab a new one, and the earlier results' maps stay as they
 * were. */
static void
test_labels_shared (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (CreaseLabelsLog) log = crease_labels_log_new ();
  g_autoptr (CreaseResult) a = NULL, b = NULL, c = NULL;
  g_autoptr (CreaseLabels) was = NULL;
  CreaseInputs in;

  test_demo_inputs (&in, 256);
  in.labels_stamp = crease_labels_stamp_new ();
  crease_labels_log_add (log, in.labels_stamp, NULL);
  in.labels_log = log;
  a = run (live, &in, CREASE_RUN_EXACT);
  was = crease_labels_copy (a->labels);
  in.params.d0 += 1.5;
  b = run (live, &in, CREASE_RUN_EXACT);
  g_assert_true (b->labels == a->labels);
  for (gsize i = 0; i < (gsize) in.labels->width * in.labels->height; i++)
    if (in.labels->data[i] != 0)
      {
        test_dab (&in, log, (double) (i % in.labels->width), (double) (i / in.labels->width), 4, 0);
        break;
      }
  c = run (live, &in, CREASE_RUN_PREVIEW);
  g_assert_true (c->labels != a->labels);
  g_assert_false (crease_labels_equal (c->labels, was));
  g_assert_true (crease_labels_equal (a->labels, was));
  crease_inputs_clear (&in);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/compose/changed-box", test_changed_box);
  g_test_add_func ("/compose/labels-shared", test_labels_shared);
  return g_test_run ();
}
