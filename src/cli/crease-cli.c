/* SPDX-License-Identifier: GPL-3.0-or-later */
/* PLACEHOLDER */
#include "config.h"
int main (void) { return 1; }
