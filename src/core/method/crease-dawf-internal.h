/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Internal to the DaWF solver: its components and how they are found. */
#pragma once

#include <suitesparse/cholmod.h>

#include "crease-dawf.h"
#include "crease-multigrid.h"

G_BEGIN_DECLS

/* A right-hand side solved before and its solution. A solve of the same b, to the bit,
 * gives the same x: the factor's solve always, multigrid's when it starts as this one did
 * (from 0, or warm). */
typedef struct {
  double *b, *x;            /* n each; NULL while empty */
  gboolean cold;            /* x solved from 0 (multigrid) */
} Kept;

/* A range-bounded run solves twice, with and without the bound: two kept. */
#define N_KEPT 2

/* A component's factor made while the editor is idle (crease-dawf-idle.c). */
typedef struct _CreaseDawfIdle CreaseDawfIdle;

/* One 8-connected component of BM: an independent system. */
typedef struct {
  int n;                    /* unknowns */
  int *pixels;              /* n linear pixel indices, raster order */
  int x0, y0, x1, y1;       /* the box of its pixels, inclusive */
  cholmod_factor *factor;   /* the direct path, or */
  CreaseMultigrid *mg;      /* the iterative one (both once a re-solve factorised it) */
  CreaseDawfIdle *idle;     /* its factor in the making while idle, or NULL */
  /* The previous solver's hierarchy of this component, when its pixels differed only in
   * the changed box: the build copies what it can (not owned). */
  const CreaseMultigrid *near;
  int iterations;           /* of its last solve */
  gboolean reused;          /* its last solve gave a kept solution */
  gboolean warm;            /* x holds a solution of a nearby system (multigrid only) */
  cholmod_dense *b, *x, *y_work, *e_work;
  Kept kept[N_KEPT];
  int kept_next;            /* the slot the next solve replaces */
} Component;

struct _CreaseDawfSolver {
  int width;
  int height;
  guint8 *bm;               /* width * height, 1 on BM */
  int *local;               /* width * height, index inside its component (BM only)
                             * while the factors are built; then scratch, handed on to
                             * the solver of the next edit */
  Component *components;
  int n_components;
  int *order;               /* component indices, largest first */
  gsize unknowns;
  CreaseBox changed;        /* where BM differs from the previous solver's */
  gsize direct_limit;
  gboolean warm_starts;     /* multigrid solves start from the last solution */
  gboolean factorise;       /* multigrid components are factorised before a solve */
  GCancellable *cancellable;   /* of the solves, not owned; nullable */
  gboolean common_started;
  cholmod_common common[2]; /* one per thread */
};

/* bm = (data > 0), skipping zero words; returns the number of BM pixels. */
gsize crease_dawf_copy_bm (const guint8 *data, gsize n, guint8 *bm);
/* Fills @solver's components (pixels, box, the local index map in solver->local) and
 * their order from solver->bm. With @previous (nullable; the same grid) only the
 * components near where the two BM differ are found again: a component farther than one
 * pixel from every changed pixel is unchanged, its pixels copied. */
void crease_dawf_find_components (CreaseDawfSolver *solver, const CreaseDawfSolver *previous);

/* crease-dawf-reuse.c: the components of @previous with the same pixels as one of
 * @solver's move over with their factor or hierarchy and last solution; each component
 * to be built by multigrid gets a hierarchy of @previous near it; those built anew start
 * from @previous's solutions. */
void crease_dawf_take_over (CreaseDawfSolver *solver, CreaseDawfSolver *previous);
void crease_dawf_find_near_hierarchies (CreaseDawfSolver *solver,
                                        const CreaseDawfSolver *previous);
void crease_dawf_seed_from (CreaseDawfSolver *solver, const CreaseDawfSolver *previous);

/* @common started for factors in the order given (nd_order()'s), postordered. */
void crease_dawf_setup_common (cholmod_common *common);

/* AᵀA of the component of @n pixels @pixels (raster order) on a @width x @height grid,
 * factorised by CHOLMOD; NULL when that fails (common->status says why). */
cholmod_factor *crease_dawf_factorise_pixels (const int *pixels, int n, int width, int height,
                                              cholmod_common *common);

/* A factor of @pixels to be made (a copy is kept), waiting for crease_dawf_idle_start(). */
CreaseDawfIdle *crease_dawf_idle_new (const int *pixels, int n, int width, int height);
/* Makes the factors of @idles in turn on a thread of its own, which holds a reference to
 * each; once @cancellable (nullable) is cancelled it starts no other. Returns at once. */
void crease_dawf_idle_start (CreaseDawfIdle *const *idles, int n, GCancellable *cancellable);
/* The factor, once made (transfer full; *@idle is let go then, and when it failed);
 * NULL while it waits or is in the making. */
cholmod_factor *crease_dawf_idle_take (CreaseDawfIdle **idle, cholmod_common *common);
/* Lets go of *@idle unless its factor is in the making or made: FALSE then. */
gboolean crease_dawf_idle_drop (CreaseDawfIdle **idle, cholmod_common *common);
/* Lets go of *@idle (nullable), stopping it if it has not started. */
void crease_dawf_idle_clear (CreaseDawfIdle **idle, cholmod_common *common);

G_END_DECLS
