/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Not a test: the probe of tests/pipeline/test-folds.c (doc/algorithm.md §5a) for other
 * sources and filter parameters, three runs of each detail per source, a few seconds:
 *   CREASE_FACES_DIR=tests/data/faces FOLDS_TENSOR=0.03 build/tests/folds-lab 119 092
 * (CREASE_FACES_DIR: any folder with neutral/ and smiling/, as tests/data/faces has)
 * FOLDS_SMOOTH, FOLDS_GRADIENT, FOLDS_TENSOR, FOLDS_ALONG, FOLDS_KEEP_LO and FOLDS_KEEP_HI
 * override CreaseFoldsParams' fields (in IOD, the gate's shares). */
#include "config.h"

#include <stdio.h>

#include "folds-probe.h"

/* A parameter of the filter from the environment, or its default. */
static void
env_param (const char *name, double *value)
{
  if (g_getenv (name))
    *value = g_ascii_strtod (g_getenv (name), NULL);
}

/* argv: the sources (119 and 140 when none), each onto 002. */
int
main (int argc, char **argv)
{
  const char *fallback[] = { "119", "140" };
  const char *const *sources = argc > 1 ? (const char *const *) argv + 1 : fallback;
  int n_sources = argc > 1 ? argc - 1 : 2;

  for (int s = 0; s < n_sources; s++)
    {
      Probe pr;
      g_autoptr (CreasePipeline) p = crease_pipeline_new ();
      CreaseFoldsParams fp;
      Paper paper;
      Figures fig;
      gsize n;

      probe_load (&pr, sources[s], "002");
      n = probe_grid_size (&pr, p);
      paper_run (&pr, p, &paper);
      crease_folds_params_init (&fp);
      env_param ("FOLDS_SMOOTH", &fp.smooth_iod);
      env_param ("FOLDS_GRADIENT", &fp.gradient_iod);
      env_param ("FOLDS_TENSOR", &fp.tensor_iod);
      env_param ("FOLDS_ALONG", &fp.along_iod);
      env_param ("FOLDS_KEEP_LO", &fp.keep_lo);
      env_param ("FOLDS_KEEP_HI", &fp.keep_hi);
      crease_pipeline_set_folds_params (p, &fp);
      fig = probe_figures (&pr, p, &paper, n);
      printf ("%s -> 002: projection %.3f correlation %.3f texture %.3f\n", sources[s],
              fig.projection, fig.correlation, fig.texture);
      fflush (stdout);
      paper_clear (&paper);
      probe_clear (&pr);
    }
  return 0;
}
