/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What the drag probes (drag-probe.c, worker-probe.c) measure each move by. */
#pragma once

#include <glib.h>

#define PROBE_MAX_MOVES 400
#define PROBE_MAX_STAGES 24

double probe_cpu_ms (void);
double probe_faults (void);
double probe_median (double *v, int n);

/* Each stage's time per move, by the stage's name (zero-initialised). */
typedef struct {
  const char *names[PROBE_MAX_STAGES];
  double ms[PROBE_MAX_STAGES][PROBE_MAX_MOVES];
  int counts[PROBE_MAX_STAGES];     /* the moves that timed the stage */
  int last[PROBE_MAX_STAGES];       /* 1 + the last move that timed it */
  int n;
} ProbeStages;

/* Adds the timings (a GArray of CreaseTiming) of move @move, counted from 0: all that one
 * move timed under a name is summed, one figure a move. */
void probe_stages_add (ProbeStages *s, const GArray *timings, int move);
/* "  NAME MEDIAN ms (N runs)" a stage, in the order first timed. */
void probe_stages_print (ProbeStages *s);
