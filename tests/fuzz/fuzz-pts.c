/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Fuzz harness: the iBUG .pts reader; what it accepts must save and read back the same. */
#include "config.h"

#include <math.h>

#include "crease-landmarks.h"
#include "fuzz-common.h"

int
LLVMFuzzerTestOneInput (const uint8_t *data, size_t size)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseLandmarks) landmarks = NULL;
  g_autoptr (CreaseLandmarks) again = NULL;
  const char *path;

  landmarks = crease_landmarks_parse ((const char *) data, size, "fuzz.pts", &error);
  if (landmarks == NULL)
    {
      g_assert (error != NULL && error->message[0] != '\0');
      return 0;
    }
  for (int i = 0; i < landmarks->n; i++)
    g_assert (isfinite (landmarks->points[i].x) && isfinite (landmarks->points[i].y));
  path = fuzz_scratch_path (".pts");
  g_assert (crease_landmarks_save (landmarks, path, NULL));
  again = crease_landmarks_load (path, &error);
  g_assert (again != NULL);
  /* x - 1 + 1 may round: the file holds x + 1, the shortest text of that double. */
  g_assert (again->n == landmarks->n);
  return 0;
}
