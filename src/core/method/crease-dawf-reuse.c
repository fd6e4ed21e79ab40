/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What a DaWF solver built after an edit takes from the one before it: the components
 * that kept their pixels, a hierarchy near each new one, and the last solutions as a
 * start. */
#include "config.h"

#include <string.h>

#include "crease-dawf-internal.h"

/* The components of @previous whose pixels are the same as one of @solver's (an edit
 * leaves most regions alone) move over with their factor or hierarchy and last solution. */
void
crease_dawf_take_over (CreaseDawfSolver *solver, CreaseDawfSolver *previous)
{
  g_autoptr (GHashTable) first = g_hash_table_new (NULL, NULL);

  for (int k = 0; k < previous->n_components; k++)
    g_hash_table_insert (first, GINT_TO_POINTER (previous->components[k].pixels[0]),
                         &previous->components[k]);
  for (int k = 0; k < solver->n_components; k++)
    {
      Component *c = &solver->components[k];
      Component *old = g_hash_table_lookup (first, GINT_TO_POINTER (c->pixels[0]));

      if (old == NULL || old->n != c->n || (old->factor == NULL && old->mg == NULL)
          || memcmp (old->pixels, c->pixels, sizeof (int) * c->n) != 0)
        continue;
      c->factor = g_steal_pointer (&old->factor);
      c->mg = g_steal_pointer (&old->mg);
      c->idle = g_steal_pointer (&old->idle);
      c->warm = old->warm;
      c->b = g_steal_pointer (&old->b);
      c->x = g_steal_pointer (&old->x);
      c->y_work = g_steal_pointer (&old->y_work);
      c->e_work = g_steal_pointer (&old->e_work);
      memcpy (c->kept, old->kept, sizeof c->kept);
      memset (old->kept, 0, sizeof old->kept);
      c->kept_next = old->kept_next;
    }
}

static gboolean
in_changed (int pixel, const CreaseBox *box, int w)
{
  int x = pixel % w, y = pixel / w;

  return x >= box->x0 && x <= box->x1 && y >= box->y0 && y <= box->y1;
}

/* Whether @a and @b have the same pixels outside @box. */
static gboolean
same_outside (const Component *a, const Component *b, const CreaseBox *box, int w)
{
  int i = 0, j = 0;

  for (;;)
    {
      while (i < a->n && in_changed (a->pixels[i], box, w))
        i++;
      while (j < b->n && in_changed (b->pixels[j], box, w))
        j++;
      if (i == a->n || j == b->n)
        return i == a->n && j == b->n;
      if (a->pixels[i++] != b->pixels[j++])
        return FALSE;
    }
}

/* Each component to be built by multigrid gets the previous hierarchy of the component
 * that had its pixels outside the changed box, if one is left. */
void
crease_dawf_find_near_hierarchies (CreaseDawfSolver *solver, const CreaseDawfSolver *previous)
{
  for (int k = 0; k < solver->n_components; k++)
    {
      Component *c = &solver->components[k];

      if (c->mg != NULL || c->factor != NULL || (gsize) c->n <= solver->direct_limit)
        continue;
      for (int o = 0; o < previous->n_components && c->near == NULL; o++)
        {
          const Component *old = &previous->components[o];

          if (old->mg != NULL && old->x0 <= c->x1 + 1 && c->x0 <= old->x1 + 1
              && old->y0 <= c->y1 + 1 && c->y0 <= old->y1 + 1
              && same_outside (old, c, &solver->changed, solver->width))
            c->near = old->mg;
        }
    }
}

/* A component built anew by multigrid starts from the previous solver's solution on the
 * pixels it had (0 on the new ones). The index map's plane, no longer needed, holds the
 * previous solutions meanwhile: every old BM pixel is written, and only those are read. */
void
crease_dawf_seed_from (CreaseDawfSolver *solver, const CreaseDawfSolver *previous)
{
  float *offset = (float *) solver->local;
  gboolean any = FALSE;

  for (int k = 0; k < solver->n_components; k++)
    any = any || (solver->components[k].mg != NULL && !solver->components[k].warm);
  if (!any)
    return;
  for (int k = 0; k < previous->n_components; k++)
    {
      const Component *old = &previous->components[k];
      gboolean usable = old->x != NULL && (old->mg == NULL || old->warm);

      for (int j = 0; j < old->n; j++)
        offset[old->pixels[j]] = usable ? (float) ((const double *) old->x->x)[j] : 0.0f;
    }
  for (int k = 0; k < solver->n_components; k++)
    {
      Component *c = &solver->components[k];

      if (c->mg == NULL || c->warm)
        continue;
      for (int j = 0; j < c->n; j++)
        ((double *) c->x->x)[j] = previous->bm[c->pixels[j]] ? offset[c->pixels[j]] : 0.0f;
      c->warm = TRUE;
    }
}
