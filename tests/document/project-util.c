/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Helpers of the project file tests (project-util.h). */
#include "config.h"

#include <math.h>

#include <glib/gstdio.h>

#include "project-util.h"
#include "test-util.h"


void
write_image (const char *path, int width, int height)
{
  g_autoptr (CreaseImage) image = crease_image_new (width, height, 3);
  g_autoptr (GError) error = NULL;

  for (gsize i = 0; i < 3 * crease_image_n_pixels (image); i++)
    image->data[i] = (i * 37) % 256;
  g_assert_true (crease_image_save (image, path, &error));
  g_assert_no_error (error);
}

void
tree_init (Tree *t)
{
  g_autoptr (GError) error = NULL;
  g_autofree char *photos = NULL, *common = NULL;

  t->root = g_dir_make_tmp ("crease-project-XXXXXX", &error);
  g_assert_no_error (error);
  photos = g_build_filename (t->root, "proj", "photos", NULL);
  common = g_build_filename (t->root, "common", NULL);
  g_assert_cmpint (g_mkdir_with_parents (photos, 0755), ==, 0);
  g_assert_cmpint (g_mkdir_with_parents (common, 0755), ==, 0);
  t->project = g_build_filename (t->root, "proj", "p.crease", NULL);
  t->image[0] = g_build_filename (t->root, "proj", "a.png", NULL);
  t->image[1] = g_build_filename (photos, "b.png", NULL);
  t->image[2] = g_build_filename (common, "c.png", NULL);
  for (int r = 0; r < 3; r++)
    write_image (t->image[r], W, H);
}

static void
remove_tree (const char *path)
{
  GDir *dir = g_dir_open (path, 0, NULL);
  const char *name;

  if (dir == NULL)
    {
      g_remove (path);
      return;
    }
  while ((name = g_dir_read_name (dir)) != NULL)
    {
      g_autofree char *child = g_build_filename (path, name, NULL);

      remove_tree (child);
    }
  g_dir_close (dir);
  g_rmdir (path);
}

void
tree_clear (Tree *t)
{
  remove_tree (t->root);
  g_free (t->root);
  g_free (t->project);
  for (int r = 0; r < 3; r++)
    g_free (t->image[r]);
}

static CreaseLandmarks *
make_landmarks (int n, double seed)
{
  CreaseLandmarks *l = crease_landmarks_new (n);

  for (int k = 0; k < n; k++)
    {
      /* fractions that need all 17 digits, and one that prints with an exponent */
      l->points[k].x = fmod (seed + k * 1.37 + 1.0 / 3, W - 1);
      l->points[k].y = fmod (seed * 2 + k * 0.71 + 0.1, H - 1);
    }
  l->points[1].x = 1e-5;
  return l;
}

CreaseProject *
full_project (const Tree *t)
{
  CreaseProject *p = crease_project_new ();

  for (int r = 0; r < 3; r++)
    p->image_path[r] = g_strdup (t->image[r]);
  p->landmarks[0] = make_landmarks (CREASE_N_IBUG, 0.5);
  p->landmarks[1] = make_landmarks (CREASE_N_FULL, 1.25);
  p->landmarks[2] = make_landmarks (CREASE_N_IBUG, 2.0);
  p->landmarks[2]->points[0].x = 7.125;
  p->landmarks[2]->points[0].y = 9.5;
  /* Points placed by hand in the editor (doc/algorithm.md §1). */
  crease_landmarks_set_hand (p->landmarks[1], 57, TRUE);
  crease_landmarks_set_hand (p->landmarks[1], 70, TRUE);
  p->labels = crease_labels_new (W, H);
  for (int i = 0; i < W * H; i++)
    p->labels->data[i] = (i * 7) % 11 == 0 ? 255 : (i / 13) % 9;
  p->region_name[1] = g_strdup ("right nasolabial fold");
  p->region_name[2] = g_strdup ("Ünïcödé \"quoted\" \\ back\nslash\ttab \x01");
  p->region_name[8] = g_strdup ("");
  p->params.d0 = 3.25;
  p->params.eri_sigma = 0;
  p->params.eri_epsilon = 1e-5;
  p->params.md_gain = 2.5;
  p->params.md_width = 0.25;
  p->params.intensity = 0.75;
  p->params.lambda_override[1] = 0.5;
  p->params.lambda_override[8] = 1e-7;
  p->params.lambda_override[255] = 2;
  p->params.mouth = CREASE_MOUTH_TARGET;      /* align_source stays AUTO: not written */
  p->params.colour = CREASE_COLOUR_LUMA;
  p->params.detail = CREASE_DETAIL_FOLDS;
  p->params.geometry = CREASE_GEOMETRY_TENT;
  return p;
}

void
assert_same_params (const CreaseParams *a, const CreaseParams *b)
{
  g_assert_cmpfloat (a->d0, ==, b->d0);
  g_assert_cmpfloat (a->eri_sigma, ==, b->eri_sigma);
  g_assert_cmpfloat (a->eri_epsilon, ==, b->eri_epsilon);
  g_assert_cmpfloat (a->md_gain, ==, b->md_gain);
  g_assert_cmpfloat (a->md_width, ==, b->md_width);
  g_assert_cmpfloat (a->intensity, ==, b->intensity);
  g_assert_cmpint (a->mouth, ==, b->mouth);
  g_assert_cmpint (a->align_source, ==, b->align_source);
  g_assert_cmpint (a->colour, ==, b->colour);
  g_assert_cmpint (a->detail, ==, b->detail);
  g_assert_cmpint (a->geometry, ==, b->geometry);
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    {
      g_assert_cmpint (isnan (a->lambda_override[r]), ==, isnan (b->lambda_override[r]));
      if (!isnan (a->lambda_override[r]))
        g_assert_cmpfloat (a->lambda_override[r], ==, b->lambda_override[r]);
    }
}

void
assert_same_landmarks (const CreaseLandmarks *a, const CreaseLandmarks *b)
{
  g_assert_true ((a == NULL) == (b == NULL));
  if (a != NULL)
    g_assert_true (crease_landmarks_equal (a, b));
}

void
assert_same_project (const CreaseProject *a, const CreaseProject *b)
{
  for (int r = 0; r < 3; r++)
    {
      g_assert_cmpstr (a->image_path[r], ==, b->image_path[r]);
      assert_same_landmarks (a->landmarks[r], b->landmarks[r]);
    }
  g_assert_true ((a->labels == NULL) == (b->labels == NULL));
  if (a->labels != NULL)
    g_assert_true (crease_labels_equal (a->labels, b->labels));
  for (int r = 0; r <= CREASE_PROJECT_MAX_NAMES; r++)
    g_assert_cmpstr (a->region_name[r], ==, b->region_name[r]);
  assert_same_params (&a->params, &b->params);
  g_assert_cmpstr (a->sequence_path, ==, b->sequence_path);
  g_assert_cmpint (a->sequence_neutral, ==, b->sequence_neutral);
  g_assert_cmpint (a->sequence_key, ==, b->sequence_key);
}

CreaseProject *
sequence_project (const Tree *t)
{
  CreaseProject *p = full_project (t);
  g_autofree char *dir = g_path_get_dirname (t->project);
  g_autofree char *clip = g_build_filename (dir, "clip", NULL);

  g_assert_cmpint (g_mkdir_with_parents (clip, 0755), ==, 0);
  for (int k = 1; k <= 3; k++)
    {
      g_autofree char *name = g_strdup_printf ("frame-%d.png", k);
      g_autofree char *frame = g_build_filename (clip, name, NULL);

      write_image (frame, W, H);
    }
  for (int role = 0; role < 2; role++)
    g_clear_pointer (&p->image_path[role], g_free);
  p->sequence_path = g_steal_pointer (&clip);
  p->sequence_neutral = 1;
  p->sequence_key = 2;
  return p;
}

GPtrArray *
problems_new (void)
{
  return g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
}

void
print_problems (GPtrArray *problems)
{
  for (guint k = 0; k < problems->len; k++)
    g_test_message ("problem: %s", PROBLEM (problems, k)->message);
}

CreaseProject *
load_clean (const char *path)
{
  g_autoptr (GPtrArray) problems = problems_new ();
  g_autoptr (GError) error = NULL;
  CreaseProject *p = crease_project_load (path, problems, &error);

  g_assert_no_error (error);
  g_assert_nonnull (p);
  print_problems (problems);
  g_assert_cmpuint (problems->len, ==, 0);
  return p;
}

void
save_ok (const CreaseProject *p, const char *path)
{
  g_autoptr (GError) error = NULL;

  g_assert_true (crease_project_save (p, path, &error));
  assert_strict_json_file (path);
  g_assert_no_error (error);
}


char *
read_text (const char *path)
{
  g_autoptr (GError) error = NULL;
  char *text = NULL;

  g_assert_true (g_file_get_contents (path, &text, NULL, &error));
  g_assert_no_error (error);
  return text;
}

int
compare_names (gconstpointer a, gconstpointer b)
{
  return strcmp (*(char *const *) a, *(char *const *) b);
}
