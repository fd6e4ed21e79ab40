/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the PNG writer: row bands deflated in parallel, and the PNG begun before its patch (the draft). */
#include "config.h"

#include <glib/gstdio.h>
#include <png.h>

#include "crease-image.h"
#include "test-util.h"

static char *tmp_dir;

static char *
tmp_path (const char *name)
{
  return g_build_filename (tmp_dir, name, NULL);
}

/* The PNG writer's row bands (deflated apart, joined into one zlib stream) read back by
 * libpng itself, which checks the chunks' CRCs and the stream's Adler-32: images of one
 * band, a few and many, a last band shorter than the others, RGB and grey, noise and
 * flat areas (long runs) side by side. */
static void
test_png_bands (void)
{
  int sizes[][3] = { { 5000, 700, 3 }, { 3001, 1001, 1 }, { 800, 437, 3 }, { 7, 3, 1 },
                     { 1, 70000, 3 } };

  for (guint k = 0; k < G_N_ELEMENTS (sizes); k++)
    {
      int w = sizes[k][0], h = sizes[k][1], nc = sizes[k][2];
      g_autoptr (CreaseImage) image = crease_image_new (w, h, nc);
      g_autoptr (GError) error = NULL;
      g_autoptr (GBytes) png = NULL;
      g_autofree guint8 *back = NULL;
      png_image read = { 0 };
      GRand *rand = g_rand_new_with_seed (100 + k);
      gsize n = crease_image_n_pixels (image), len;
      const guint8 *data;

      for (gsize i = 0; i < nc * n; i++)
        image->data[i] = (int) ((i % n) % w) < w / 2 ? g_rand_int_range (rand, 0, 256)
                                             : (float) ((i % n) / w % 7);
      g_rand_free (rand);
      png = crease_image_encode (image, "bands.png", &error);
      g_assert_no_error (error);
      data = g_bytes_get_data (png, &len);
      read.version = PNG_IMAGE_VERSION;
      g_assert_true (png_image_begin_read_from_memory (&read, data, len));
      g_assert_cmpint (read.width, ==, w);
      g_assert_cmpint (read.height, ==, h);
      read.format = nc == 3 ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY;
      back = g_malloc (PNG_IMAGE_SIZE (read));
      g_assert_true (png_image_finish_read (&read, NULL, back, 0, NULL));
      g_assert_cmpint (read.warning_or_error, ==, 0);
      for (gsize i = 0; i < n; i++)
        for (int c = 0; c < nc; c++)
          if (back[nc * i + c] != image->data[c * n + i])
            g_error ("%d × %d × %d: pixel %" G_GSIZE_FORMAT " channel %d is %u, not %g", w,
                     h, nc, i, c, back[nc * i + c], image->data[c * n + i]);
      png_image_free (&read);
    }
}

/* A frame with noise in one half and runs in the other, as compact RGB. */
static CreaseImage *
noisy_frame (int w, int h, guint32 seed)
{
  g_autoptr (CreaseImage) image = crease_image_new (w, h, 3);
  g_autoptr (GError) error = NULL;
  g_autofree char *path = tmp_path ("draft-frame.jpg");
  GRand *rand = g_rand_new_with_seed (seed);
  gsize n = crease_image_n_pixels (image);
  CreaseImage *compact;

  for (gsize i = 0; i < 3 * n; i++)
    image->data[i] = (int) ((i % n) % w) < w / 2 ? g_rand_int_range (rand, 0, 256)
                                                 : (float) ((i % n) / w % 7);
  g_rand_free (rand);
  g_assert_true (crease_image_save (image, path, &error));
  compact = crease_image_load_compact (path, &error);
  g_assert_no_error (error);
  return compact;
}

/* The PNG begun from the frame before the patch is known (crease_png_draft_start()) is the
 * PNG written without it, byte for byte: a patch on the first rows, on the last, one row
 * under a band's end (the Up filter reads the row above), in the middle, a draft whose
 * face was elsewhere, a draft stopped at once, a draft of another frame. */
static void
test_png_draft (void)
{
  g_autoptr (CreaseImage) frame = noisy_frame (1500, 2000, 7);
  g_autoptr (CreaseImage) other = noisy_frame (1500, 2000, 8);
  /* Bands of 233 rows (a megabyte of 1500 RGB pixels): patch y, height, hint y0, y1. */
  int cases[][4] = { { 0, 100, 0, 100 }, { 1900, 100, 1900, 2000 }, { 234, 50, 234, 284 }, { 183, 50, 183, 233 },
                     { 233, 50, 233, 283 }, { 1000, 150, 1000, 1150 },
                     { 1000, 150, 0, 10 }, { 1700, 300, 900, 1000 } };

  for (guint k = 0; k < G_N_ELEMENTS (cases) + 2; k++)
    {
      int *c = cases[MIN (k, G_N_ELEMENTS (cases) - 1)];
      g_autoptr (CreaseImage) patch = crease_image_new (600, c[1], 3);
      g_autoptr (CreasePngDraft) draft = NULL;
      g_autoptr (GBytes) plain = NULL, drafted = NULL;
      g_autoptr (GError) error = NULL;
      gboolean stopped = k == G_N_ELEMENTS (cases), foreign = k > G_N_ELEMENTS (cases);

      for (gsize i = 0; i < 3 * crease_image_n_pixels (patch); i++)
        patch->data[i] = (float) ((i * 37) % 251);
      draft = crease_png_draft_start (foreign ? other : frame, c[2], c[3]);
      if (!stopped)
        crease_png_draft_wait (draft);
      plain = crease_image_encode_pasted (frame, patch, 450, c[0], "draft.png", &error);
      g_assert_no_error (error);
      drafted = crease_image_encode_pasted_drafted (frame, patch, 450, c[0], "draft.png", draft,
                                                    &error);
      g_assert_no_error (error);
      g_test_message ("patch rows %d-%d, face hint %d-%d: %u of 9 bands taken over", c[0],
                      c[0] + c[1], c[2], c[3], crease_png_draft_reused (draft));
      g_assert_true (g_bytes_equal (plain, drafted));
      if (foreign)
        g_assert_cmpuint (crease_png_draft_reused (draft), ==, 0);
      else if (!stopped && c[2] == c[0])
        g_assert_cmpuint (crease_png_draft_reused (draft), >=, 6);
    }
}

int
main (int argc, char **argv)
{
  g_autoptr (GError) error = NULL;
  g_autofree char *frame = NULL;
  int status;

  g_test_init (&argc, &argv, NULL);
  tmp_dir = g_dir_make_tmp ("crease-test-png-XXXXXX", &error);
  g_assert_no_error (error);
  g_test_add_func ("/png/bands", test_png_bands);
  g_test_add_func ("/png/draft", test_png_draft);
  status = g_test_run ();
  frame = tmp_path ("draft-frame.jpg");
  g_unlink (frame);
  g_rmdir (tmp_dir);
  g_free (tmp_dir);
  return status;
}
