/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the plane primitives: bilinear sampling and 8-connected components. */
#include "config.h"

#include <math.h>

#include "crease-plane.h"

/* A plane linear in x and y is reproduced exactly inside; outside, the border is. */
static void
test_bilinear_ramp (void)
{
  float p[7 * 5];

  for (int y = 0; y < 5; y++)
    for (int x = 0; x < 7; x++)
      p[y * 7 + x] = 2.0f + 3.0f * x - 0.5f * y;
  g_assert_cmpfloat_with_epsilon (crease_plane_bilinear (p, 7, 5, 2.25, 3.5), 2 + 6.75 - 1.75,
                                  1e-12);
  g_assert_cmpfloat_with_epsilon (crease_plane_bilinear (p, 7, 5, 5.9, 0.1), 2 + 17.7 - 0.05,
                                  1e-12);
  /* the last column and row are samples, not past the end */
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, 6, 4), ==, p[4 * 7 + 6]);
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, 6, 2.5), ==, 2 + 18 - 1.25);
  /* clamped */
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, -3, -1), ==, p[0]);
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, 100, 2), ==, p[2 * 7 + 6]);
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, 1, 9.5), ==, p[4 * 7 + 1]);
}

/* Not linear: the four corners weighted by hand. */
static void
test_bilinear_corners (void)
{
  static const float p[4] = { 0, 1, 2, 4 };

  g_assert_cmpfloat (crease_plane_bilinear (p, 2, 2, 0.5, 0.5), ==, 1.75);
  g_assert_cmpfloat (crease_plane_bilinear (p, 2, 2, 0.25, 0.75),
                     ==, 0.25 * (0.75 * 0 + 0.25 * 1) + 0.75 * (0.75 * 2 + 0.25 * 4));
  /* in float, rounded as float: 0.1 is not 0.1f */
  g_assert_cmpfloat (crease_plane_bilinearf (p, 2, 2, 0.1f, 0.3f), ==,
                     (1 - 0.3f) * ((1 - 0.1f) * 0 + 0.1f * 1) + 0.3f * ((1 - 0.1f) * 2 + 0.1f * 4));
  g_assert_cmpfloat (crease_plane_bilinearf (p, 2, 2, -1.0f, 5.0f), ==, 2.0f);
}

/* NaN anywhere gives NaN, in both precisions; ±inf gives the edge, as a far coordinate
 * does. (Before, (int) NaN indexed far outside the plane.) */
static void
test_bilinear_nonfinite (void)
{
  float p[7 * 5];

  for (int i = 0; i < 7 * 5; i++)
    p[i] = (float) (i + 1);
  g_assert_true (isnan (crease_plane_bilinear (p, 7, 5, NAN, 2)));
  g_assert_true (isnan (crease_plane_bilinear (p, 7, 5, 3, NAN)));
  g_assert_true (isnan (crease_plane_bilinear (p, 7, 5, NAN, INFINITY)));
  g_assert_true (isnan (crease_plane_bilinearf (p, 7, 5, NAN, 2.0f)));
  g_assert_true (isnan (crease_plane_bilinearf (p, 7, 5, -INFINITY, NAN)));
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, INFINITY, 2), ==, p[2 * 7 + 6]);
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, -INFINITY, 3), ==, p[3 * 7]);
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, 4, INFINITY), ==, p[4 * 7 + 4]);
  g_assert_cmpfloat (crease_plane_bilinear (p, 7, 5, INFINITY, -INFINITY), ==, p[6]);
  g_assert_cmpfloat (crease_plane_bilinearf (p, 7, 5, -INFINITY, INFINITY), ==, p[4 * 7]);
  g_assert_cmpfloat (crease_plane_bilinearf (p, 7, 5, 1.0f, -INFINITY), ==, p[1]);
}

static int
label (const guint8 *mask, int w, int h, int *comp, int *pixels)
{
  gsize count = 0;

  for (int i = 0; i < w * h; i++)
    {
      comp[i] = -7;
      if (mask[i])
        pixels[count++] = i;
    }
  return crease_mask_components (mask, w, pixels, count, comp);
}

/* Diagonal neighbours join; components are numbered by their first pixel; pixels off
 * the mask are left alone. */
static void
test_components (void)
{
  static const guint8 mask[4 * 6] = {
    1, 1, 0, 0, 1, 0,
    0, 0, 0, 1, 0, 0,
    1, 0, 0, 0, 0, 0,
    0, 1, 0, 0, 1, 1,
  };
  static const int want[4 * 6] = {
    0, 0, -7, -7, 1, -7,
    -7, -7, -7, 1, -7, -7,
    2, -7, -7, -7, -7, -7,
    -7, 2, -7, -7, 3, 3,
  };
  int comp[24], pixels[24];

  g_assert_cmpint (label (mask, 6, 4, comp, pixels), ==, 4);
  for (int i = 0; i < 24; i++)
    g_assert_cmpint (comp[i], ==, want[i]);
}

/* Two arms that meet only at the bottom, by diagonal steps, are one component: the right
 * arm's root, met first at the top, is merged into the left one's. */
static void
test_components_merge (void)
{
  static const guint8 u[5 * 5] = {
    1, 0, 0, 0, 1,
    1, 0, 1, 0, 1,
    1, 0, 0, 1, 0,
    1, 0, 1, 0, 0,
    0, 1, 0, 0, 0,
  };
  int comp[25], pixels[25];

  g_assert_cmpint (label (u, 5, 5, comp, pixels), ==, 1);
  for (int i = 0; i < 25; i++)
    g_assert_cmpint (comp[i], ==, u[i] ? 0 : -7);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/plane/bilinear-ramp", test_bilinear_ramp);
  g_test_add_func ("/plane/bilinear-corners", test_bilinear_corners);
  g_test_add_func ("/plane/bilinear-nonfinite", test_bilinear_nonfinite);
  g_test_add_func ("/plane/components", test_components);
  g_test_add_func ("/plane/components-merge", test_components_merge);
  return g_test_run ();
}
