/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Bilinear sampling of a float plane and the 8-connected components of a mask, shared by
 * the solver, the refinements, Suggest Regions and the tests. */
#include "config.h"

#include <math.h>

#include "crease-plane.h"

/* One formula in two precisions, as libm's sin and sinf: the flow's inner loops work in
 * float, the rest in double. */
#define DEFINE_BILINEAR(name, T)                                                            \
  T                                                                                         \
  name (const float *p, int w, int h, T x, T y)                                             \
  {                                                                                         \
    int x0, y0, x1, y1;                                                                     \
    T fx, fy;                                                                               \
                                                                                            \
    /* CLAMP lets NaN through to (int) NaN, an index anywhere. A NaN place has no value,    \
     * as its weights fx, fy would be NaN: NaN out; ±inf is clamped to the edge. */         \
    if (isnan (x) || isnan (y))                                                             \
      return (T) NAN;                                                                       \
    x = CLAMP (x, (T) 0, (T) (w - 1));                                                      \
    y = CLAMP (y, (T) 0, (T) (h - 1));                                                      \
    x0 = (int) x;                                                                           \
    y0 = (int) y;                                                                           \
    x1 = MIN (x0 + 1, w - 1);                                                               \
    y1 = MIN (y0 + 1, h - 1);                                                               \
    fx = x - x0;                                                                            \
    fy = y - y0;                                                                            \
    return (1 - fy) * ((1 - fx) * p[(gsize) y0 * w + x0] + fx * p[(gsize) y0 * w + x1])     \
           + fy * ((1 - fx) * p[(gsize) y1 * w + x0] + fx * p[(gsize) y1 * w + x1]);        \
  }

DEFINE_BILINEAR (crease_plane_bilinear, double)
DEFINE_BILINEAR (crease_plane_bilinearf, float)

/* The four neighbours that precede a pixel in raster order. */
static const int BEFORE_DX[4] = { -1, 0, 1, -1 };
static const int BEFORE_DY[4] = { -1, -1, -1, 0 };

static int
uf_find (int *parent, int i)
{
  while (parent[i] != i)
    {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
  return i;
}

static void
uf_union (int *parent, int a, int b)
{
  a = uf_find (parent, a);
  b = uf_find (parent, b);
  /* The smaller index stays root, so roots are met in raster order. */
  if (a < b)
    parent[b] = a;
  else if (b < a)
    parent[a] = b;
}

int
crease_mask_components (const guint8 *mask, int w, const int *pixels, gsize count, int *comp)
{
  int n_comp = 0;

  for (gsize k = 0; k < count; k++)
    {
      int i = pixels[k], x = i % w, y = i / w;

      comp[i] = i;
      for (int nb = 0; nb < 4; nb++)
        {
          int px = x + BEFORE_DX[nb], py = y + BEFORE_DY[nb];

          if (px >= 0 && px < w && py >= 0 && mask[py * w + px])
            uf_union (comp, i, py * w + px);
        }
    }
  /* A root is the smallest index of its set, so a raster pass meets it before any
   * member: it is renumbered in place (as -1 - id), and each member then follows its
   * parent chain to a renumbered pixel and copies the code. */
  for (gsize k = 0; k < count; k++)
    {
      int i = pixels[k], j = i;

      if (comp[i] == i)
        {
          comp[i] = -1 - n_comp++;
          continue;
        }
      while (comp[j] >= 0)
        j = comp[j];
      comp[i] = comp[j];
    }
  for (gsize k = 0; k < count; k++)
    comp[pixels[k]] = -1 - comp[pixels[k]];
  return n_comp;
}
