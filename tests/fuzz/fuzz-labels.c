/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Fuzz harness: the region-map loader; a map it reads saves and reads back the same. */
#include "config.h"

#define FUZZ_LABELS
#include "fuzz-image.c"

int
LLVMFuzzerTestOneInput (const uint8_t *data, size_t size)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseLabels) labels = NULL;
  g_autoptr (CreaseLabels) again = NULL;
  const char *path = fuzz_write_scratch (".png", data, size);
  const char *copy = fuzz_scratch_path ("-saved.png");

  if (!fuzz_small_enough (path))
    return 0;
  labels = crease_labels_load (path, &error);
  if (labels == NULL)
    {
      g_assert (error != NULL && error->message[0] != '\0');
      return 0;
    }
  g_assert (crease_labels_save (labels, copy, NULL));
  again = crease_labels_load (copy, NULL);
  g_assert (again != NULL && crease_labels_equal (labels, again));
  return 0;
}
