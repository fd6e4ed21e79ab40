/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The .crease project file: photos (by relative path), landmarks, region map and names,
 * parameters; load, save, and loading the photos into CreaseInputs. */
#pragma once

#include "crease-pipeline.h"

G_BEGIN_DECLS

/* The "format" this version writes and the newest it reads. */
#define CREASE_PROJECT_FORMAT 1
/* Named regions 1..8, as many as the editor paints (CREASE_DOCUMENT_MAX_REGIONS). */
#define CREASE_PROJECT_MAX_NAMES 8

/* A project document. Everything is owned by the struct; every pointer may be NULL:
 * image_path[role] (indexed by CreaseRole SN, SE, TN): absolute, canonical file names;
 * NULL when that photo is not chosen (the demo). On disk they are stored relative to the
 *   project file, so a folder holding both can be moved or shared as a whole.
 * landmarks[role]: 0-based pixel coordinates (68 or 79 points); NULL when absent.
 * labels: the region map painted on the source expression; NULL when nothing is painted.
 * region_name[r] for r = 1..CREASE_PROJECT_MAX_NAMES (index 0 unused): NULL = unnamed.
 *
 * The file is JSON:
 *   { "format": 1, "generator": "Crease 0.1.0",
 *     "images":     { "source-neutral": "a.jpg", "source-expression": "b.jpg",
 *                     "target-neutral": null },
 *     "landmarks":  { "source-neutral": [[x, y], ...], ..., "target-neutral": null },
 *     "regions":    { "names": { "1": "right nasolabial fold", ... },
 *                     "map": "<base64 of a PNG whose grey level R = G = B is the
 *                              region number>" | null },
 *     "parameters": { "d0": 5, "eri_sigma": 1, "eri_epsilon": 1, "md_gain": 1, "md_width": 1,
 *                     "lambda": { "3": 0.8 } },
 *     "sequence":   { "path": "clip.webm", "neutral_frame": 1, "key_frame": 5 } }
 * "sequence" (optional; null or absent: none) is a source sequence (doc/algorithm.md §17)
 * as the source pair: a folder of frames or a video, relative to the project, the frame
 * that is the source neutral and the key frame the region map was painted on, counted
 * from 1. The source photos then have no path: they are those frames.
 * "lambda" lists only the regions whose lambda_r is overridden. Unknown members are
 * ignored, so later versions may add some without raising "format". */
typedef struct {
  char *image_path[3];
  /* Set by loading: the photo is named outside the project's folder (an absolute path,
   * or one through ".."), so a shared project could make Crease read any image. */
  gboolean outside[3];
  CreaseLandmarks *landmarks[3];
  CreaseLabels *labels;
  char *region_name[CREASE_PROJECT_MAX_NAMES + 1];
  CreaseParams params;
  /* The source sequence, absolute and canonical, or NULL; its frames from 0 (on disk
   * from 1); sequence_outside as outside[]. */
  char *sequence_path;
  gboolean sequence_outside;
  int sequence_neutral, sequence_key;
} CreaseProject;

/* Returns (transfer full) an empty project with default parameters. */
CreaseProject *crease_project_new (void);
void crease_project_free (CreaseProject *project);

/* Replaces the landmarks, labels and parameters of @project by copies of those of
 * @inputs; paths and names are left alone. */
void crease_project_set_inputs (CreaseProject *project, const CreaseInputs *inputs);

/* Writes @project to @path atomically (a temporary file beside @path, then a rename), so
 * a failed save leaves any old file as it was. Fails with CREASE_ERROR_IO naming @path,
 * or CREASE_ERROR_FAILED for a project that cannot be written (non-finite landmarks or
 * parameters). */
gboolean crease_project_save (const CreaseProject *project, const char *path,
                              GError **error);

/* Reads @path; never writes anything.
 *
 * Fatal problems return NULL with @error set: the file cannot be read (CREASE_ERROR_IO),
 * is not JSON or not a Crease project, i.e. has no integer "format" (CREASE_ERROR_FORMAT),
 * or was written by a newer version (CREASE_ERROR_UNSUPPORTED).
 *
 * Any other problem spoils only its own part, which is left empty or at its default,
 * while everything else loads: a missing or malformed member, landmarks of the wrong
 * count, a corrupt region map, a parameter out of range (CREASE_ERROR_FORMAT), a photo
 * no longer where the project says (CREASE_ERROR_IO; its path is kept, so the editor can
 * say which file to look for). Each such problem is appended to @problems as a GError
 * (create it with g_ptr_array_new_with_free_func ((GDestroyNotify) g_error_free);
 * nullable) whose message names the project file and the part. The project returned
 * (transfer full) is complete exactly when nothing was appended. */
CreaseProject *crease_project_load (const char *path, GPtrArray *problems, GError **error);
/* The same reading of the @len bytes of @text already in memory, as if read from @path
 * (photo paths are relative to its directory; messages name it). */
CreaseProject *crease_project_parse (const char *text, gsize len, const char *path,
                                     GPtrArray *problems, GError **error);

/* Loads the photos of @project (crease_image_load) into @inputs (crease_inputs_init'ed;
 * its old content is cleared), with copies of the landmarks, labels and parameters.
 * A photo that cannot be loaded is left NULL, and so are its landmarks; landmarks outside
 * their photo are left out; the region map goes in only when the source-expression
 * photo loaded and has the map's size. Each of these appends a GError to @problems
 * (nullable) naming the photo, except landmarks or a map left out with their photo
 * (that photo's problem says it, or it has no path). Returns TRUE when everything in
 * @project went into @inputs. */
gboolean crease_project_load_images (const CreaseProject *project, CreaseInputs *inputs,
                                     GPtrArray *problems);

/* For a batch run (crease-cli synth --project): the same checks and problems, but the
 * photos are opened first for their sizes only and, when everything fits, loaded
 * compact by crease_inputs_load_photos(): the sources only in their face boxes, so that
 * time and memory follow the face, not the frame. On a problem no photo is decoded and
 * FALSE is returned; @inputs then holds no images. */
gboolean crease_project_load_photos (const CreaseProject *project, CreaseInputs *inputs,
                                     GPtrArray *problems);

/* Whether any photo of @project is named outside its folder (CreaseProject.outside). */
gboolean crease_project_has_outside (const CreaseProject *project);

/* The photos of a project just loaded, as the editor opens them:
 * crease_project_load_images (), but the photos are kept compact
 * (crease_image_load_rgb8(): the same pixels in 3 bytes a pixel instead of 12) and a
 * photo the loading found missing or not a file is not reported a second time. */
gboolean crease_project_open_photos (const CreaseProject *project, CreaseInputs *inputs,
                                     GPtrArray *problems);

/* Opening a project in one go: crease_project_load () then crease_project_open_photos ().
 * A photo outside the project's folder is read only with @allow_outside (a recovery
 * copy, whose photos all lie outside the cache folder it is kept in); without it such
 * a project is a fatal problem, CREASE_ERROR_FAILED naming the photo and the folder, and
 * no photo is read. (The editor asks first instead: crease_project_has_outside().)
 * Returns (transfer full) the project, or NULL with @error set on a fatal problem. */
CreaseProject *crease_project_open (const char *path, CreaseInputs *inputs,
                                    gboolean allow_outside, GPtrArray *problems,
                                    GError **error);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseProject, crease_project_free)

G_END_DECLS
