/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What the fuzz harnesses share: the libFuzzer entry point and a scratch file. */
#pragma once

#include <glib.h>
#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput (const uint8_t *data, size_t size);

/* A file name of this process's own in the temporary directory, created on first use
 * and removed at exit, ending in @suffix (".png", ".crease"): the loaders take paths. */
const char *fuzz_scratch_path (const char *suffix);
/* Writes @data to fuzz_scratch_path (@suffix) and returns that path. */
const char *fuzz_write_scratch (const char *suffix, const uint8_t *data, size_t size);
