/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Scratch files for the fuzz harnesses whose loaders read from a path. */
#include "config.h"

#include <stdio.h>
#include <stdlib.h>
#include <glib/gstdio.h>

#include "fuzz-common.h"

static char *scratch_dir;
static GHashTable *scratch_files;

static void
remove_scratch (void)
{
  GHashTableIter iter;
  gpointer value;

  g_hash_table_iter_init (&iter, scratch_files);
  while (g_hash_table_iter_next (&iter, NULL, &value))
    g_unlink (value);
  g_rmdir (scratch_dir);
}

const char *
fuzz_scratch_path (const char *suffix)
{
  char *path;

  if (scratch_dir == NULL)
    {
      scratch_dir = g_dir_make_tmp ("crease-fuzz-XXXXXX", NULL);
      g_assert (scratch_dir != NULL);
      scratch_files = g_hash_table_new (g_str_hash, g_str_equal);
      atexit (remove_scratch);
    }
  path = g_hash_table_lookup (scratch_files, suffix);
  if (path == NULL)
    {
      path = g_strconcat (scratch_dir, "/input", suffix, NULL);
      g_hash_table_insert (scratch_files, g_strdup (suffix), path);
    }
  return path;
}

const char *
fuzz_write_scratch (const char *suffix, const uint8_t *data, size_t size)
{
  const char *path = fuzz_scratch_path (suffix);
  FILE *f = fopen (path, "wb");

  g_assert (f != NULL);
  if (size > 0)
    g_assert (fwrite (data, 1, size, f) == size);
  g_assert (fclose (f) == 0);
  return path;
}
