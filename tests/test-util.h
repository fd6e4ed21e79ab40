/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Helpers shared by the unit tests. */
#pragma once

#include "crease-image.h"
#include "crease-labels-log.h"
#include "crease-landmarks.h"
#include "crease-pipeline.h"
#include "crease-repair.h"

G_BEGIN_DECLS

/* The folder of real test photos: CREASE_FACES_DIR, which tests/meson.build sets to the
 * repository's tests/data/faces. Unset or missing, the test fails: fixtures never skip. */
const char *test_faces_dir (void);

/* (transfer full) test_faces_dir()/@kind/@id@ext, e.g. ("smiling", "136", ".jpg"). The
 * test fails when the file is missing. */
char *test_face_path (const char *kind, const char *id, const char *ext);

/* (transfer full) test_faces_dir()/@relative, e.g. "neutral/002.jpg"; fails the test
 * when the file is missing. */
char *test_face_file (const char *relative);

/* (transfer full) The ids with both neutral/ID.jpg and smiling/ID.jpg in test_faces_dir(),
 * sorted, NULL-terminated: at least 002, 030, 119 and 136 (the repository's four). */
char **test_face_ids (void);

/* The pair @src -> @dst of test_faces_dir() into @in (initialised here): SN and SE are
 * @src's photos with its region map, TN is @dst's neutral photo, each with its .pts; float
 * images, or compact ones when @compact. Asserts that every file loads. */
void test_load_pair (const char *src, const char *dst, gboolean compact, CreaseInputs *in);

/* Loads test_faces_dir()/@relative (e.g. "neutral/002.pts"), asserting that it exists
 * and parses. Returns (transfer full). */
CreaseLandmarks *load_face (const char *relative);

/* Every tests/data photo is TEST_FACE_SIDE × TEST_FACE_SIDE. */
#define TEST_FACE_SIDE 1350

/* load_face(), then repaired as the pipeline repairs @image's landmarks on a tests/data
 * photo, asserting that it succeeds. Returns (transfer full). */
CreaseLandmarks *load_face_repaired (const char *relative, CreaseRepairImage image);

/* A round dab of @value at (@cx, @cy) as the document makes it: painted into in->labels,
 * a new stamp, and its rectangle in @log. */
void test_dab (CreaseInputs *in, CreaseLabelsLog *log, double cx, double cy, double radius,
               guint8 value);

/* Loads test_faces_dir()/@kind/@id.jpg (e.g. "smiling", "136") as float RGB, asserting
 * that it exists and decodes. Returns (transfer full). */
CreaseImage *load_photo (const char *kind, const char *id);

/* Asserts that @a and @b have the same size and the same 8-bit RGB rows (what a PNG of
 * each holds); a row that differs fails the test naming @what and the row. */
void assert_images_same_bytes (const CreaseImage *a, const CreaseImage *b, const char *what);

/* Fills @in with the demo's inputs at @size px (crease_demo_generate()), asserting that
 * they are made. */
void test_demo_inputs (CreaseInputs *in, int size);

/* (transfer full) The PNG of @r's DaWF result that the CLI would write, as bytes,
 * asserting that it is made. */
GBytes *test_encode_dawf (const CreaseResult *r);

/* Asserts that @a and @b have the same size, channels and every float bit for bit. */
void assert_images_equal (const CreaseImage *a, const CreaseImage *b);

/* (transfer full) A @width × @height plane of values drawn uniformly from [@lo, @hi). */
float *random_plane (GRand *rand, int width, int height, double lo, double hi);

/* TRUE when @text is one JSON value by RFC 8259 and nothing else: no NaN, no Infinity,
 * no "1e+22.0" (json-glib 1.6's double bug), no trailing comma. @error_offset (out,
 * optional) is where it stopped. */
gboolean strict_json_valid (const char *text, gsize *error_offset);

/* Aborts the test, naming @what and the place, unless @text is strict JSON. */
void assert_strict_json (const char *text, const char *what);

/* The same for the contents of the file @path. */
void assert_strict_json_file (const char *path);

/* (transfer full) The JPEG @data made progressive without loss (its own coefficients,
 * libjpeg's simple progression of 10 scans for colour), then, when @scans > 0, cut after
 * its first @scans scans, exactly at the next scan's marker, with the end-of-image
 * marker appended: a valid file that holds only part of the image's detail. */
GBytes *test_jpeg_progressive (const guint8 *data, gsize len, int scans);

G_END_DECLS
