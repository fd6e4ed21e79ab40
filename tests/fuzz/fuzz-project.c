/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Fuzz harness: the project reader; every project it reads saves and reads back the same. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-project.h"
#include "fuzz-common.h"

static gboolean
same_number (double a, double b)
{
  return (isnan (a) && isnan (b)) || a == b;
}

static void
assert_same (const CreaseProject *a, const CreaseProject *b)
{
  for (int role = 0; role < 3; role++)
    {
      g_assert_cmpstr (a->image_path[role], ==, b->image_path[role]);
      g_assert ((a->landmarks[role] == NULL) == (b->landmarks[role] == NULL));
      if (a->landmarks[role] != NULL)
        g_assert (crease_landmarks_equal (a->landmarks[role], b->landmarks[role]));
    }
  g_assert ((a->labels == NULL) == (b->labels == NULL));
  if (a->labels != NULL)
    g_assert (crease_labels_equal (a->labels, b->labels));
  for (int r = 0; r <= CREASE_PROJECT_MAX_NAMES; r++)
    {
      g_autofree char *valid = a->region_name[r] ? g_utf8_make_valid (a->region_name[r], -1)
                                                 : NULL;

      g_assert_cmpstr (valid, ==, b->region_name[r]);
    }
  g_assert (same_number (a->params.d0, b->params.d0));
  g_assert (same_number (a->params.eri_sigma, b->params.eri_sigma));
  g_assert (same_number (a->params.eri_epsilon, b->params.eri_epsilon));
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    g_assert (same_number (a->params.lambda_override[r], b->params.lambda_override[r]));
}

int
LLVMFuzzerTestOneInput (const uint8_t *data, size_t size)
{
  g_autoptr (GPtrArray) problems = g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseProject) project = NULL;
  g_autoptr (CreaseProject) again = NULL;
  const char *path = fuzz_scratch_path (".crease");

  /* as if read from the scratch file, so that photo paths resolve the same both times */
  project = crease_project_parse ((const char *) data, size, path, problems, &error);
  if (project == NULL)
    {
      g_assert (error != NULL && error->message[0] != '\0');
      return 0;
    }
  for (guint i = 0; i < problems->len; i++)
    g_assert (((GError *) g_ptr_array_index (problems, i))->message[0] != '\0');
  if (!crease_project_save (project, path, &error))
    {
      /* the one refusal allowed: a photo name that is not UTF-8 cannot come from JSON */
      g_error ("a project that loads cannot be saved: %s", error->message);
    }
  again = crease_project_load (path, NULL, &error);
  g_assert (again != NULL);
  assert_same (project, again);
  return 0;
}
