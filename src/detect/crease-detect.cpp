/* SPDX-License-Identifier: GPL-3.0-or-later */
/* dlib's HOG face detector and 68-point shape predictor behind the C API of crease-detect.h. */
#include "config.h"

#include "crease-detect.h"
#include "crease-error.h"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_transforms.h>

#include <exception>
#include <fstream>
#include <string>
#include <vector>

struct _CreaseDetector
{
  dlib::frontal_face_detector faces;
  dlib::shape_predictor shapes;
  GMutex lock;   /* object_detector::operator() is not const: it keeps scratch buffers */
};

static const char install_hint[] =
  "install it with \342\200\234apt-get install libdlib-data\342\200\235, or give the path "
  "of another copy";

CreaseDetector *
crease_detector_new (const char *model_path, GError **error)
{
  const char *path = model_path != NULL ? model_path : CREASE_DLIB_MODEL;

  if (!g_file_test (path, G_FILE_TEST_IS_REGULAR))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_UNSUPPORTED,
                   "The dlib landmark model %s is missing: %s", path, install_hint);
      return NULL;
    }

  CreaseDetector *detector = new (std::nothrow) CreaseDetector;
  if (detector == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Out of memory loading the dlib landmark model %s", path);
      return NULL;
    }
  try
    {
      std::ifstream in (path, std::ios::binary);
      if (!in)
        throw std::runtime_error ("cannot open the file");
      dlib::deserialize (detector->shapes, in);
      if (detector->shapes.num_parts () != CREASE_N_IBUG)
        throw std::runtime_error ("it predicts " + std::to_string (detector->shapes.num_parts ())
                                  + " points, not 68");
      detector->faces = dlib::get_frontal_face_detector ();
    }
  catch (const std::exception &e)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "The dlib landmark model %s cannot be read (%s): %s", path, e.what (),
                   install_hint);
      delete detector;
      return NULL;
    }
  g_mutex_init (&detector->lock);
  return detector;
}

void
crease_detector_free (CreaseDetector *detector)
{
  if (detector == NULL)
    return;
  g_mutex_clear (&detector->lock);
  delete detector;
}

CreaseDetector *
crease_detector_get_default (GError **error)
{
  static GMutex lock;
  static CreaseDetector *shared;
  CreaseDetector *detector;

  g_mutex_lock (&lock);
  if (shared == NULL)
    shared = crease_detector_new (NULL, error);
  detector = shared;
  g_mutex_unlock (&lock);
  return detector;
}

/* 8-bit grey as dlib makes it from RGB, (R + G + B) / 3 truncated, so that the shape
 * predictor sees what it would see given the photo itself. */
static void
make_grey (const CreaseImage *rgb, dlib::array2d<unsigned char> &grey)
{
  std::vector<guint8> rgb8 ((gsize) rgb->width * 3);

  /* Either kind of image (float or compact), as rounded 8-bit RGB. */
  grey.set_size (rgb->height, rgb->width);
  for (int y = 0; y < rgb->height; y++)
    {
      unsigned char *row = &grey[y][0];

      crease_image_get_row (rgb, y, rgb8.data ());
      for (int x = 0; x < rgb->width; x++)
        row[x] = (unsigned char) ((rgb8[3 * x] + rgb8[3 * x + 1] + rgb8[3 * x + 2]) / 3);
    }
}

/* Block average over @f x @f pixels (the partial blocks at the right and bottom edges
 * are dropped). */
static void
downscale (const dlib::array2d<unsigned char> &src, int f, dlib::array2d<unsigned char> &dst)
{
  long w = src.nc () / f, h = src.nr () / f;
  std::vector<unsigned> acc (w);

  dst.set_size (h, w);
  for (long y = 0; y < h; y++)
    {
      std::fill (acc.begin (), acc.end (), 0u);
      for (int dy = 0; dy < f; dy++)
        {
          const unsigned char *row = &src[y * f + dy][0];
          for (long x = 0; x < w; x++)
            for (int dx = 0; dx < f; dx++)
              acc[x] += row[x * f + dx];
        }
      for (long x = 0; x < w; x++)
        dst[y][x] = (unsigned char) ((acc[x] + f * f / 2) / (f * f));
    }
}

/* Searches faces on @grey downscaled by @f (f < 0: upsampled by -f, via dlib's pyramid)
 * and returns their boxes in @grey's coordinates. */
static std::vector<dlib::rectangle>
find_faces (CreaseDetector *detector, const dlib::array2d<unsigned char> &grey, int f)
{
  std::vector<dlib::rectangle> boxes;
  dlib::array2d<unsigned char> small;

  if (f > 1)
    downscale (grey, f, small);
  else if (f < 0)
    dlib::pyramid_up (grey, small, dlib::pyramid_down<2> ());

  g_mutex_lock (&detector->lock);
  try
    {
      boxes = detector->faces (f == 1 ? grey : small);
    }
  catch (...)
    {
      g_mutex_unlock (&detector->lock);
      throw;
    }
  g_mutex_unlock (&detector->lock);

  for (auto &r : boxes)
    {
      if (f > 1)
        r = dlib::rectangle (r.left () * f, r.top () * f, r.right () * f + f - 1,
                             r.bottom () * f + f - 1);
      else if (f < 0)
        r = dlib::pyramid_down<2> ().rect_down (r);
    }
  return boxes;
}

/* The scales to try in turn: the one that brings the longer side near CREASE_DETECT_SIZE,
 * then finer ones, then (for images of up to 1 megapixel) twice the full size, which is
 * how dlib's examples find faces under 80 pixels. Larger images are not upsampled: the
 * search would take seconds, for faces too small to be worth mapping wrinkles from. */
static std::vector<int>
search_scales (int width, int height)
{
  std::vector<int> scales;
  int f = MAX (1, (MAX (width, height) + CREASE_DETECT_SIZE - 1) / CREASE_DETECT_SIZE);

  for (; f > 1; f /= 2)
    scales.push_back (f);
  scales.push_back (1);
  if ((gint64) width * height <= 1000000)
    scales.push_back (-2);
  return scales;
}

static double
ms_since (gint64 start)
{
  return (g_get_monotonic_time () - start) / 1000.0;
}

CreaseLandmarks *
crease_detector_detect_timed (CreaseDetector *detector, const CreaseImage *rgb,
                              gboolean forehead, int *n_faces, CreaseDetectTimings *timings,
                              GError **error)
{
  CreaseDetectTimings t = { 0, 0, 0, 0 };
  gint64 start = g_get_monotonic_time (), mark;

  g_return_val_if_fail (detector != NULL, NULL);
  g_return_val_if_fail (rgb != NULL, NULL);

  if (n_faces != NULL)
    *n_faces = 0;
  if (rgb->channels != 3)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "Landmark detection needs an RGB image, not one with %d channel(s)",
                   rgb->channels);
      return NULL;
    }

  try
    {
      dlib::array2d<unsigned char> grey;
      std::vector<dlib::rectangle> boxes;

      make_grey (rgb, grey);
      t.convert_ms = ms_since (start);

      mark = g_get_monotonic_time ();
      for (int f : search_scales (rgb->width, rgb->height))
        {
          boxes = find_faces (detector, grey, f);
          if (!boxes.empty ())
            break;
        }
      t.faces_ms = ms_since (mark);

      if (boxes.empty ())
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       "No face found in the %d\303\227%d image: the detector needs an "
                       "upright, frontal face at least about 80 pixels wide; place the "
                       "landmarks by hand instead",
                       rgb->width, rgb->height);
          return NULL;
        }

      size_t best = 0;
      for (size_t i = 1; i < boxes.size (); i++)
        if (boxes[i].area () > boxes[best].area ())
          best = i;

      mark = g_get_monotonic_time ();
      dlib::full_object_detection shape = detector->shapes (grey, boxes[best]);
      t.shape_ms = ms_since (mark);

      CreaseLandmarks *lm = crease_landmarks_new (CREASE_N_IBUG);
      for (int i = 0; i < CREASE_N_IBUG; i++)
        {
          /* dlib rounds its points to whole pixels, centred like ours (doc/algorithm.md §1). */
          lm->points[i].x = CLAMP ((double) shape.part (i).x (), 0, rgb->width - 1);
          lm->points[i].y = CLAMP ((double) shape.part (i).y (), 0, rgb->height - 1);
        }
      if (forehead)
        {
          CreaseLandmarks *full = crease_landmarks_add_forehead (lm, rgb->width, rgb->height);
          crease_landmarks_free (lm);
          lm = full;
        }
      if (n_faces != NULL)
        *n_faces = (int) boxes.size ();
      t.total_ms = ms_since (start);
      if (timings != NULL)
        *timings = t;
      return lm;
    }
  catch (const std::exception &e)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Landmark detection failed: %s", e.what ());
      return NULL;
    }
}

CreaseLandmarks *
crease_detector_detect (CreaseDetector *detector, const CreaseImage *rgb, gboolean forehead,
                        int *n_faces, GError **error)
{
  return crease_detector_detect_timed (detector, rgb, forehead, n_faces, NULL, error);
}
