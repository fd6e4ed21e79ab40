/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What the drag probes (drag-probe.c, worker-probe.c) measure each move by. */
#pragma once

double probe_cpu_ms (void);
double probe_faults (void);
double probe_median (double *v, int n);
