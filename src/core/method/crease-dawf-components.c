/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The DaWF solver's components: the 8-connected components of BM, found on the whole
 * grid or, after an edit, only near where BM changed. */
#include "config.h"

#include <string.h>

#include "crease-dawf-internal.h"
#include "crease-dawf-private.h"
#include "crease-labels.h"
#include "crease-plane.h"

gsize
crease_dawf_copy_bm (const guint8 *data, gsize n, guint8 *bm)
{
  gsize count = 0, i = 0;

  for (; i + 8 <= n; i += 8)
    {
      guint64 word;

      memcpy (&word, data + i, 8);
      if (word == 0)
        {
          memcpy (bm + i, &word, 8);
          continue;
        }
      for (gsize k = i; k < i + 8; k++)
        {
          bm[k] = data[k] > 0;
          count += bm[k];
        }
    }
  for (; i < n; i++)
    {
      bm[i] = data[i] > 0;
      count += bm[i];
    }
  return count;
}

/* The BM pixels in raster order. */
static int *
list_bm_pixels (const guint8 *bm, gsize n, gsize count)
{
  int *list = g_new (int, count);
  gsize k = 0;

  for (int i = crease_next_nonzero (bm, 0, (int) n); i < (int) n;
       i = crease_next_nonzero (bm, i + 1, (int) n))
    list[k++] = i;
  return list;
}

static int
by_size_desc (gconstpointer a, gconstpointer b, gpointer data)
{
  const Component *components = data;
  int na = components[*(const int *) a].n, nb = components[*(const int *) b].n;

  return na != nb ? (na < nb ? 1 : -1) : *(const int *) a - *(const int *) b;
}

static void
set_box (Component *c, int w)
{
  c->y0 = c->pixels[0] / w;
  c->y1 = c->pixels[c->n - 1] / w;
  c->x0 = G_MAXINT;
  c->x1 = -1;
  for (int j = 0; j < c->n; j++)
    {
      c->x0 = MIN (c->x0, c->pixels[j] % w);
      c->x1 = MAX (c->x1, c->pixels[j] % w);
    }
}

/* Components @first.. from the component map solver->local of the @count pixels of
 * @list (raster order), @n_comp of them; the map becomes the local index map. */
static void
fill_components (CreaseDawfSolver *solver, const int *list, gsize count, int first, int n_comp)
{
  Component *components = solver->components + first;
  g_autofree int *fill = g_new0 (int, n_comp);
  int *comp = solver->local;

  for (gsize k = 0; k < count; k++)
    components[comp[list[k]]].n++;
  for (int c = 0; c < n_comp; c++)
    components[c].pixels = g_new (int, components[c].n);
  for (gsize k = 0; k < count; k++)
    {
      int i = list[k], c = comp[i];

      components[c].pixels[fill[c]] = i;
      comp[i] = fill[c]++;
    }
  for (int c = 0; c < n_comp; c++)
    set_box (&components[c], solver->width);
}

static void
sort_order (CreaseDawfSolver *solver)
{
  solver->order = g_new (int, solver->n_components);
  for (int c = 0; c < solver->n_components; c++)
    solver->order[c] = c;
  g_qsort_with_data (solver->order, solver->n_components, sizeof (int), by_size_desc,
                     solver->components);
}

static void
find_all (CreaseDawfSolver *solver)
{
  gsize n = (gsize) solver->width * solver->height, count = solver->unknowns;
  g_autofree int *list = list_bm_pixels (solver->bm, n, count);
  int n_comp = crease_mask_components (solver->bm, solver->width, list, count, solver->local);

  solver->n_components = n_comp;
  solver->components = g_new0 (Component, n_comp);
  fill_components (solver, list, count, 0, n_comp);
}

/* The box (x0, y0, x1, y1 inclusive) of the pixels where @a and @b differ; FALSE when
 * none do. Words equal in both are skipped. */
static gboolean
changed_box (const guint8 *a, const guint8 *b, int w, gsize n, int box[4])
{
  gboolean any = FALSE;
  gsize i = 0;

  box[0] = box[1] = G_MAXINT;
  box[2] = box[3] = -1;
  while (i < n)
    {
      guint64 wa, wb;

      if (i + 8 <= n)
        {
          memcpy (&wa, a + i, 8);
          memcpy (&wb, b + i, 8);
          if (wa == wb)
            {
              i += 8;
              continue;
            }
        }
      if (a[i] != b[i])
        {
          int x = (int) (i % w), y = (int) (i / w);

          box[0] = MIN (box[0], x);
          box[1] = MIN (box[1], y);
          box[2] = MAX (box[2], x);
          box[3] = MAX (box[3], y);
          any = TRUE;
        }
      i++;
    }
  return any;
}

static gboolean
in_box (int x, int y, int x0, int y0, int x1, int y1)
{
  return x >= x0 && x <= x1 && y >= y0 && y <= y1;
}

/* @a and @b merged, both in raster order; @a is freed. */
static GArray *
merge (GArray *a, const int *b, guint nb)
{
  GArray *out = g_array_sized_new (FALSE, FALSE, sizeof (int), a->len + nb);
  const int *pa = (const int *) a->data;
  guint i = 0, j = 0;

  while (i < a->len || j < nb)
    {
      int v = j >= nb || (i < a->len && pa[i] < b[j]) ? pa[i++] : b[j++];

      g_array_append_val (out, v);
    }
  g_array_unref (a);
  return out;
}

/* A component is found again when its box, grown by one pixel, meets the changed box
 * (a superset of those with a pixel beside a change). A BM pixel's BM neighbours are all
 * among those found again: either in the changed box, or unchanged and in the same old
 * component. So the rest keep their pixels, and no new pixel joins them. */
static void
find_near (CreaseDawfSolver *solver, const CreaseDawfSolver *previous, const int box[4])
{
  int w = solver->width;
  g_autofree gboolean *again = g_new0 (gboolean, previous->n_components);
  GArray *list = g_array_new (FALSE, FALSE, sizeof (int));
  g_autofree int *kept_pixels = NULL;
  gboolean any = box[0] <= box[2];
  int n_again = 0, n_comp, k_out;

  for (int y = box[1]; any && y <= box[3]; y++)
    for (int x = box[0]; x <= box[2]; x++)
      {
        int i = y * w + x;

        if (solver->bm[i])
          g_array_append_val (list, i);
      }
  kept_pixels = g_new (int, solver->unknowns);
  for (int k = 0; k < previous->n_components; k++)
    {
      const Component *old = &previous->components[k];
      guint nk = 0;

      again[k] = any && old->x0 - 1 <= box[2] && old->x1 + 1 >= box[0] && old->y0 - 1 <= box[3]
                 && old->y1 + 1 >= box[1];
      if (!again[k])
        continue;
      n_again++;
      for (int j = 0; j < old->n; j++)
        {
          int i = old->pixels[j];

          if (solver->bm[i] && !in_box (i % w, i / w, box[0], box[1], box[2], box[3]))
            kept_pixels[nk++] = i;
        }
      list = merge (list, kept_pixels, nk);
    }
  n_comp = crease_mask_components (solver->bm, w, (const int *) list->data, list->len,
                                   solver->local);
  solver->n_components = n_comp + previous->n_components - n_again;
  solver->components = g_new0 (Component, solver->n_components);
  fill_components (solver, (const int *) list->data, list->len, 0, n_comp);
  k_out = n_comp;
  for (int k = 0; k < previous->n_components; k++)
    {
      const Component *old = &previous->components[k];
      Component *c = &solver->components[k_out++];

      if (again[k])
        {
          k_out--;
          continue;
        }
      c->n = old->n;
      c->pixels = g_memdup2 (old->pixels, sizeof (int) * old->n);
      c->x0 = old->x0;
      c->y0 = old->y0;
      c->x1 = old->x1;
      c->y1 = old->y1;
      for (int j = 0; j < c->n; j++)
        solver->local[c->pixels[j]] = j;
    }
  g_array_unref (list);
}

void
crease_dawf_find_components (CreaseDawfSolver *solver, const CreaseDawfSolver *previous)
{
  int box[4];

  if (previous == NULL)
    find_all (solver);
  else
    {
      if (!changed_box (previous->bm, solver->bm, solver->width,
                        (gsize) solver->width * solver->height, box))
        box[0] = 0, box[1] = 0, box[2] = -1, box[3] = -1;
      solver->changed = (CreaseBox) { box[0], box[1], box[2], box[3] };
      find_near (solver, previous, box);
    }
  sort_order (solver);
}

void
crease_dawf_solver_first_pixels (const CreaseDawfSolver *solver, int *out)
{
  g_return_if_fail (solver != NULL && out != NULL);
  for (gsize i = 0; i < (gsize) solver->width * solver->height; i++)
    out[i] = -1;
  for (int k = 0; k < solver->n_components; k++)
    for (int j = 0; j < solver->components[k].n; j++)
      out[solver->components[k].pixels[j]] = solver->components[k].pixels[0];
}
