/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Helpers shared by the unit tests. */
#include "config.h"

#include "test-util.h"

CreaseLandmarks *
load_face (const char *relative)
{
  const char *dir = g_getenv ("CREASE_FACES_DIR");
  g_autofree char *path = NULL;
  g_autoptr (GError) error = NULL;
  CreaseLandmarks *l;

  if (dir == NULL)
    return NULL;
  path = g_build_filename (dir, relative, NULL);
  if (!g_file_test (path, G_FILE_TEST_EXISTS))
    return NULL;
  l = crease_landmarks_load (path, &error);
  g_assert_no_error (error);
  return l;
}
