/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The window's checks before a run: landmarks, aligned sizes, regions. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-labels.h"
#include "crease-window-private.h"

/* Aligned photos (doc/algorithm.md §8) are the user's choice (win.aligned), never a fallback: without
 * it, a photo without landmarks means no result, and the window says what to do. */
static gboolean
check_landmarks (CreaseWindow *self, const CreaseInputs *in)
{
  g_autoptr (GString) names = g_string_new (NULL);
  g_autofree char *text = NULL;
  g_autofree char *reason = NULL;
  int n = 0;

  if (self->aligned)
    return TRUE;
  for (int r = 0; r < 3; r++)
    if (in->landmarks[r] == NULL)
      g_string_append_printf (names, "%s%s", n++ ? ", " : "", _(crease_role_name (r)));
  if (n == 0)
    return TRUE;
  reason = g_strdup_printf (g_dngettext (NULL, "the %s photo has no landmarks yet",
                                         "the %s photos have no landmarks yet", n), names->str);
  text = g_strdup_printf (g_dngettext (NULL, "No result yet: the %s photo has no landmarks. Detect "
                                       "them (Ctrl+D), or place them with three clicks in its view. "
                                       "If the three photos are already on one grid, turn on "
                                       "Aligned Photos in the main menu.",
                                       "No result yet: the %s photos have no landmarks. Detect "
                                       "them (Ctrl+D), or place them with three clicks in each "
                                       "view. If the three photos are already on one grid, turn "
                                       "on Aligned Photos in the main menu.", n),
                          names->str);
  _crease_window_show_state_message (self, text, TRUE, CREASE_MESSAGE_CHECK);
  _crease_window_mark_stale (self, reason);
  return FALSE;
}

/* Whether any pixel is painted, asked at every dab: the one found last time answers at
 * once while it still is, else the map is scanned (mostly 0 up to the face). */
static gboolean
any_region (CreaseWindow *self, const CreaseLabels *labels)
{
  if (labels == NULL)
    return FALSE;
  if (self->painted_hint < (gsize) labels->width * labels->height
      && labels->data[self->painted_hint] != 0)
    return TRUE;
  for (int y = 0; y < labels->height; y++)
    {
      int x = crease_next_nonzero (labels->data + (gsize) y * labels->width, 0, labels->width);

      if (x < labels->width)
        {
          self->painted_hint = (gsize) y * labels->width + x;
          return TRUE;
        }
    }
  return FALSE;
}

/* A new project has no regions yet: that is the next step, not an error. */
static gboolean
check_regions (CreaseWindow *self, const CreaseInputs *in)
{
  if (any_region (self, in->labels))
    return TRUE;
  _crease_window_show_state_message (self, _("No result yet: paint the wrinkle regions on the source "
                              "expression with the brush (B), suggest them (Ctrl+R), or "
                              "import a region map from the main menu."), FALSE,
                      CREASE_MESSAGE_CHECK);
  _crease_window_mark_stale (self, _("no wrinkle region is painted yet"));
  return FALSE;
}

/* Said at once, before any run: aligned photos must be of one size. */
static gboolean
check_aligned_sizes (CreaseWindow *self, const CreaseInputs *in)
{
  const CreaseImage *sn = in->image[CREASE_ROLE_SN], *se = in->image[CREASE_ROLE_SE];
  const CreaseImage *tn = in->image[CREASE_ROLE_TN];
  g_autofree char *text = NULL;

  if (!self->aligned
      || ((sn->width == se->width && sn->width == tn->width)
          && (sn->height == se->height && sn->height == tn->height)))
    return TRUE;
  text = g_strdup_printf (_("No new result: aligned photos must be of one size, but these "
                            "differ (source neutral %d×%d, source expression %d×%d, target "
                            "neutral %d×%d). Turn off Aligned Photos in the main menu and give "
                            "them landmarks, or use photos of one size."),
                          sn->width, sn->height, se->width, se->height, tn->width, tn->height);
  _crease_window_show_state_message (self, text, TRUE, CREASE_MESSAGE_CHECK);
  _crease_window_mark_stale (self, _("the aligned photos differ in size"));
  return FALSE;
}

/* Why no run can start, said in the message bar and the result view; TRUE when one can. */
gboolean
_crease_window_check_inputs (CreaseWindow *self, const CreaseInputs *in)
{
  return check_landmarks (self, in) && check_aligned_sizes (self, in) && check_regions (self, in);
}
