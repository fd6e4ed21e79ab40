/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Saves a built-in demo (drawn at SIZE px, or the photos) as files and a project, so that
 * crease-cli can run it: demo-save drawn|photos DIR [SIZE]. */
#include "config.h"

#include <stdio.h>
#include <stdlib.h>

#include <glib/gstdio.h>

#include "crease-demo.h"
#include "crease-project.h"

int
main (int argc, char **argv)
{
  static const char *photo[3] = { "sn.png", "se.png", "tn.png" };
  static const char *pts[3] = { "sn.pts", "se.pts", "tn.pts" };
  g_autoptr (CreaseProject) project = crease_project_new ();
  g_autoptr (GError) error = NULL;
  g_autofree char *labels = NULL, *path = NULL;
  CreaseInputs in;
  gboolean drawn;

  if (argc < 3)
    {
      fprintf (stderr, "usage: demo-save drawn|photos DIR [SIZE]\n");
      return 2;
    }
  drawn = g_strcmp0 (argv[1], "drawn") == 0;
  crease_inputs_init (&in);
  if (!(drawn ? crease_demo_generate (argc > 3 ? atoi (argv[3]) : 512, &in, &error)
        : crease_demo_photos (&in, &error)) || g_mkdir_with_parents (argv[2], 0755) != 0)
    {
      fprintf (stderr, "demo-save: %s\n", error ? error->message : "no directory");
      return 1;
    }
  for (int i = 0; i < 3; i++)
    {
      g_autofree char *image = g_build_filename (argv[2], photo[i], NULL);
      g_autofree char *points = g_build_filename (argv[2], pts[i], NULL);

      if (!crease_image_save (in.image[i], image, &error)
          || !crease_landmarks_save (in.landmarks[i], points, &error))
        break;
      project->image_path[i] = g_strdup (photo[i]);
    }
  labels = g_build_filename (argv[2], "labels.png", NULL);
  path = g_build_filename (argv[2], "demo.crease", NULL);
  if (error == NULL)
    crease_labels_save (in.labels, labels, &error);
  if (error == NULL)
    {
      crease_project_set_inputs (project, &in);
      crease_project_save (project, path, &error);
    }
  crease_inputs_clear (&in);
  if (error)
    {
      fprintf (stderr, "demo-save: %s\n", error->message);
      return 1;
    }
  return 0;
}
