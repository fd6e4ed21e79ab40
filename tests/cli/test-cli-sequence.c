/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-cli sequence (doc/algorithm.md §17) on synthetic sequences, since tests/data
 * holds no freely licensed clip: a still one (one photo repeated with sensor noise and
 * sub-pixel shake) must give steady landmarks and a result that does not flicker; 136's
 * smile coming in (made by crease-cli animate) runs end to end onto 002 and its WebM is
 * read back as a sequence. */
#include "config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <glib/gstdio.h>
#include <json-glib/json-glib.h>

#include "cli-util.h"
#include "crease-image.h"
#include "test-util.h"

#define STILL_FRAMES 12
#define NOISE_SIGMA 2.0   /* grey levels, per channel */
#define SHAKE_PX 0.3

static double
gaussian (GRand *rand)
{
  double u = g_rand_double (rand), v = g_rand_double (rand);

  return sqrt (-2 * log (1 - u)) * cos (2 * G_PI * v);
}

/* @src shifted by (@dx, @dy) (bilinear) with Gaussian noise of NOISE_SIGMA added. */
static CreaseImage *
shaken (const CreaseImage *src, double dx, double dy, GRand *rand)
{
  int w = src->width, h = src->height;
  gsize n = (gsize) w * h;
  CreaseImage *out = crease_image_new (w, h, 3);

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        double sx = CLAMP (x - dx, 0, w - 1.001), sy = CLAMP (y - dy, 0, h - 1.001);
        int x0 = (int) sx, y0 = (int) sy;
        double ax = sx - x0, ay = sy - y0;

        for (int c = 0; c < 3; c++)
          {
            const float *p = src->data + c * n;
            double top = p[(gsize) y0 * w + x0] * (1 - ax) + p[(gsize) y0 * w + x0 + 1] * ax;
            double bottom = p[(gsize) (y0 + 1) * w + x0] * (1 - ax)
                            + p[(gsize) (y0 + 1) * w + x0 + 1] * ax;

            out->data[c * n + (gsize) y * w + x] =
              CLAMP (top * (1 - ay) + bottom * ay + NOISE_SIGMA * gaussian (rand), 0, 255);
          }
      }
  return out;
}

static JsonObject *
load_report (JsonParser *parser, const char *path)
{
  g_autofree char *json = NULL;

  g_assert_true (g_file_get_contents (path, &json, NULL, NULL));
  assert_strict_json (json, "the sequence's report");
  g_assert_true (json_parser_load_from_data (parser, json, -1, NULL));
  return json_object_get_object_member (json_node_get_object (json_parser_get_root (parser)),
                                        "sequence");
}

static int
sequence (const char *frames, const char *regions, const char *key, const char *output,
          const char *report)
{
  g_autofree char *out = NULL, *err = NULL, *tn = test_face_file ("neutral/002.jpg");
  int status = cli (&out, &err, "sequence", "--source-frames", frames, "--target-neutral", tn,
                    "--regions", regions, "--key-frame", key, "--output", output, "--report",
                    report, NULL);

  g_test_message ("%s%s", out, err);
  return status;
}

/* One photo, twelve times, each with its own noise and a shake of up to 0.3 px. */
static void
test_still (void)
{
  g_autofree char *photo = test_face_file ("smiling/136.jpg");
  g_autofree char *regions = test_face_file ("smiling/136.labels.png");
  g_autofree char *folder = tmp ("still");
  g_autofree char *output = tmp ("still-out");
  g_autofree char *report = tmp ("still.json");
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseImage) src = crease_image_load (photo, &error);
  g_autoptr (GRand) rand = g_rand_new_with_seed (21);
  g_autoptr (JsonParser) parser = json_parser_new ();
  JsonObject *seq;
  double jitter_raw, spread;

  g_assert_no_error (error);
  g_assert_cmpint (g_mkdir (folder, 0700), ==, 0);
  for (int t = 0; t < STILL_FRAMES; t++)
    {
      g_autofree char *name = g_strdup_printf ("%s/still-%d.png", folder, t + 1);
      double dx = SHAKE_PX * (2 * g_rand_double (rand) - 1);
      double dy = SHAKE_PX * (2 * g_rand_double (rand) - 1);
      g_autoptr (CreaseImage) frame = shaken (src, dx, dy, rand);

      g_assert_true (crease_image_save (frame, name, &error));
      g_assert_no_error (error);
    }
  g_assert_cmpint (sequence (folder, regions, "1", output, report), ==, 0);
  seq = load_report (parser, report);
  g_assert_cmpint (json_object_get_int_member (seq, "frames"), ==, STILL_FRAMES);
  jitter_raw = json_object_get_double_member (seq, "jitter_raw_px");
  spread = json_object_get_double_member (seq, "spread_px");
  g_test_message ("jitter %.3f px detected, %.3f smoothed; spread %.3f px detected, %.3f "
                  "smoothed; flicker %.3f, in the regions %.3f",
                  jitter_raw, json_object_get_double_member (seq, "jitter_px"),
                  json_object_get_double_member (seq, "spread_raw_px"), spread,
                  json_object_get_double_member (seq, "flicker"),
                  json_object_get_double_member (seq, "region_flicker"));
  /* The face does not move: the smoothed landmarks' spread about their mean is their
   * jitter, and it is at most half a pixel. */
  g_assert_cmpfloat (spread, <=, 0.5);
  g_assert_cmpfloat (json_object_get_double_member (seq, "jitter_px"), <, jitter_raw);
  g_assert_cmpfloat (json_object_get_double_member (seq, "flicker"), <=, 0.5);
  g_assert_cmpint (json_object_get_int_member (seq, "static_pixels"), >, 100000);
  /* Inside the regions too, with the default --detail folds (0.15 measured): --detail all
   * maps the source's sensor noise into the target, 0.99 grey levels here. */
  g_assert_cmpfloat (json_object_get_double_member (seq, "region_flicker"), <=, 0.5);
  g_assert_cmpint (json_object_get_int_member (seq, "region_pixels"), >, 10000);
  g_assert_cmpint (json_object_get_array_member (seq, "per_frame") ? json_array_get_length (
                     json_object_get_array_member (seq, "per_frame")) : 0, ==, STILL_FRAMES);
}

/* Mean absolute difference in grey levels of two images of one size. */
static double
mean_difference (const CreaseImage *a, const CreaseImage *b)
{
  g_autofree guint8 *ra = g_malloc (3 * (gsize) a->width), *rb = g_malloc (3 * (gsize) a->width);
  double sum = 0;

  g_assert_cmpint (a->width, ==, b->width);
  g_assert_cmpint (a->height, ==, b->height);
  for (int y = 0; y < a->height; y++)
    {
      crease_image_get_row (a, y, ra);
      crease_image_get_row (b, y, rb);
      for (int k = 0; k < 3 * a->width; k++)
        sum += abs (ra[k] - rb[k]);
    }
  return sum / (3.0 * a->width * a->height);
}

static CreaseImage *
output_frame (const char *folder, int index)
{
  g_autofree char *name = g_strdup_printf ("%s/frame-%04d.png", folder, index);
  g_autoptr (GError) error = NULL;
  CreaseImage *img = crease_image_load (name, &error);

  g_assert_no_error (error);
  return img;
}

#define SMILE_FRAMES 9

/* 136's smile coming in and going, as animate makes it (the neutral's geometry moved to
 * the smile's, its lighting change appearing), written as a WebM at 25 fps; read back as
 * the source sequence, onto 002. */
static void
test_smile_webm (void)
{
  g_autofree char *sn = test_face_file ("neutral/136.jpg");
  g_autofree char *se = test_face_file ("smiling/136.jpg");
  g_autofree char *regions = test_face_file ("smiling/136.labels.png");
  g_autofree char *tn = test_face_file ("neutral/002.jpg");
  g_autofree char *video = tmp ("smile.webm");
  g_autofree char *output = tmp ("smile-out");
  g_autofree char *report = tmp ("smile.json");
  g_autofree char *out = NULL, *err = NULL;
  g_autoptr (JsonParser) parser = json_parser_new ();
  g_autoptr (CreaseImage) target = crease_image_load (tn, NULL);
  g_autoptr (CreaseImage) first = NULL, middle = NULL;
  JsonObject *seq;
  JsonArray *frames;
  int status;

  status = cli (&out, &err, "animate", "--source-neutral", sn, "--source-expression", se,
                "--target-neutral", sn, "--regions", regions, "--frames",
                G_STRINGIFY (SMILE_FRAMES), "--fps", "25", "--output", video, NULL);
  g_test_message ("%s%s", out, err);
  g_assert_cmpint (status, ==, 0);
  /* The key frame is the middle one, the full smile: eq. 1 with F_tn = F_sn puts its
   * landmarks on the smile's, where the regions were painted. */
  g_assert_cmpint (sequence (video, regions, "5", output, report), ==, 0);
  seq = load_report (parser, report);
  /* Read from the video: its frame count, size and rate. */
  g_assert_cmpint (json_object_get_int_member (seq, "frames"), ==, SMILE_FRAMES);
  g_assert_cmpint (json_object_get_int_member (seq, "source_width"), ==, 1350);
  g_assert_cmpint (json_object_get_int_member (seq, "source_height"), ==, 1350);
  g_assert_cmpfloat (fabs (json_object_get_double_member (seq, "fps") - 25), <, 1e-6);
  frames = json_object_get_array_member (seq, "per_frame");
  g_assert_cmpint (json_array_get_length (frames), ==, SMILE_FRAMES);
  g_test_message ("jitter %.3f -> %.3f px, flicker %.3f, regions %.3f, smoothness %.3f",
                  json_object_get_double_member (seq, "jitter_raw_px"),
                  json_object_get_double_member (seq, "jitter_px"),
                  json_object_get_double_member (seq, "flicker"),
                  json_object_get_double_member (seq, "region_flicker"),
                  json_object_get_double_member (seq, "smoothness"));
  g_assert_cmpfloat (json_object_get_double_member (seq, "jitter_px"), <=,
                     json_object_get_double_member (seq, "jitter_raw_px"));
  g_assert_cmpfloat (json_object_get_double_member (seq, "flicker"), <=, 0.5);
  g_assert_cmpfloat (json_object_get_double_member (seq, "smoothness"), >, 0);
  g_assert_cmpfloat (json_object_get_double_member (seq, "smoothness"), <, 20);
  g_assert_cmpint (json_object_get_int_member (seq, "region_pixels"), >, 0);
  g_assert_cmpfloat (json_object_get_double_member (seq, "cold_run_ms"), >, 0);
  g_assert_cmpfloat (json_object_get_double_member (seq, "warm_run_ms"), >, 0);
  /* Frame 1 is the neutral and the middle one shows the smile. (A run whose source pair
   * is one photo twice is not F_tn to the bit: the mesh moves it a little, 2.5 grey
   * levels on 136 -> 002, in synth too.) */
  first = output_frame (output, 1);
  middle = output_frame (output, SMILE_FRAMES / 2 + 1);
  g_test_message ("first from 002 %.3f; middle from first %.3f",
                  mean_difference (first, target), mean_difference (middle, first));
  g_assert_cmpfloat (mean_difference (first, target), <, 4);
  g_assert_cmpfloat (mean_difference (middle, first), >, 1.5);
}

/* The same animation as frames: the last is the neutral again, with no drift. Its
 * source frame is the first one to the bit, and so is the result. (Through the WebM the
 * two differ by the codec: its first frame is a key frame, its last is predicted, and
 * the landmarks detected on them differ by a pixel or so along the whole face outline:
 * the results' frames differed by 0.23-0.87 grey levels, all over the face, as small
 * changes of the video moved the codec's rendering; that measured the codec.) */
static void
test_smile_frames (void)
{
  g_autofree char *sn = test_face_file ("neutral/136.jpg");
  g_autofree char *se = test_face_file ("smiling/136.jpg");
  g_autofree char *regions = test_face_file ("smiling/136.labels.png");
  g_autofree char *frames = tmp ("smile-frames");
  g_autofree char *pattern = g_build_filename (frames, "frame-%04d.png", NULL);
  g_autofree char *output = tmp ("smile-frames-out");
  g_autofree char *report = tmp ("smile-frames.json");
  g_autofree char *out = NULL, *err = NULL;
  g_autoptr (CreaseImage) first = NULL, middle = NULL, last = NULL;
  int status;

  g_assert_cmpint (g_mkdir_with_parents (frames, 0700), ==, 0);
  status = cli (&out, &err, "animate", "--source-neutral", sn, "--source-expression", se,
                "--target-neutral", sn, "--regions", regions, "--frames",
                G_STRINGIFY (SMILE_FRAMES), "--output", pattern, NULL);
  g_test_message ("%s%s", out, err);
  g_assert_cmpint (status, ==, 0);
  g_assert_cmpint (sequence (frames, regions, "5", output, report), ==, 0);
  first = output_frame (output, 1);
  middle = output_frame (output, SMILE_FRAMES / 2 + 1);
  last = output_frame (output, SMILE_FRAMES);
  g_test_message ("middle from first %.3f, last from first %.4f",
                  mean_difference (middle, first), mean_difference (last, first));
  g_assert_cmpfloat (mean_difference (middle, first), >, 1.5);
  g_assert_cmpfloat (mean_difference (last, first), <, 0.01);
}

/* The new options' values are checked as every parameter is: strictly, in range. */
static void
test_refusals (void)
{
  g_autofree char *regions = test_face_file ("smiling/136.labels.png");
  g_autofree char *tn = test_face_file ("neutral/002.jpg");
  g_autofree char *folder = tmp ("refusals");
  g_autofree char *output = tmp ("refused.webm");
  static const char *cases[][3] = {
    { "--smooth", "11", "--smooth is “11”" }, { "--smooth", "nan", "--smooth is “nan”" },
    { "--smooth", "-0.5", "--smooth is “-0.5”" }, { "--neutral-frame", "0", "from 1 to 2" },
    { "--neutral-frame", "3", "from 1 to 2" }, { "--key-frame", "1.5", "--key-frame is" },
    { "--fps", "0x10", "--fps is" },
  };

  g_assert_cmpint (g_mkdir (folder, 0700), ==, 0);
  for (int i = 1; i <= 2; i++)
    {
      g_autofree char *src = test_face_file (i == 1 ? "neutral/136.jpg" : "smiling/136.jpg");
      g_autofree char *dst = g_strdup_printf ("%s/f%d.jpg", folder, i);
      g_autofree char *bytes = NULL;
      gsize len;

      g_assert_true (g_file_get_contents (src, &bytes, &len, NULL));
      g_assert_true (g_file_set_contents (dst, bytes, len, NULL));
    }
  for (guint i = 0; i < G_N_ELEMENTS (cases); i++)
    {
      g_autofree char *out = NULL, *err = NULL;
      int status = cli (&out, &err, "sequence", "--source-frames", folder, "--target-neutral",
                        tn, "--regions", regions, cases[i][0], cases[i][1], "--output", output,
                        NULL);

      g_test_message ("%s %s: %s", cases[i][0], cases[i][1], err);
      g_assert_cmpint (status, ==, 1);
      g_assert_nonnull (strstr (err, cases[i][2]));
      g_assert_false (g_file_test (output, G_FILE_TEST_EXISTS));
    }
}

int
main (int argc, char **argv)
{
  if (!cli_test_init (&argc, &argv))
    return 1;
  g_test_add_func ("/sequence/refusals", test_refusals);
  g_test_add_func ("/sequence/still", test_still);
  g_test_add_func ("/sequence/smile-webm", test_smile_webm);
  g_test_add_func ("/sequence/smile-frames", test_smile_frames);
  return g_test_run ();
}
