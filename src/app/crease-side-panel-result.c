/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The side panel's result display: the CorD tables, the range warning, the λ marks, when
 * the result was made and whether it is out of date. */
#include "config.h"

#include <glib/gi18n.h>
#include <math.h>

#include "crease-range.h"
#include "crease-side-panel-private.h"

static void
format_cord (GtkLabel *label, double value)
{
  g_autofree char *text = isfinite (value) ? g_strdup_printf ("%.4f", value) : g_strdup ("–");

  gtk_label_set_text (label, text);
}

/* The document keeps the default name "Region N" untranslated (projects are the same in
 * every language); the panel shows it translated. (transfer full) */
char *
_crease_side_panel_shown_region_name (CreaseSidePanel *self, int r)
{
  const char *name = self->doc ? crease_document_get_region_name (self->doc, r) : NULL;
  g_autofree char *untranslated = g_strdup_printf ("Region %d", r);

  if (name == NULL)
    return g_strdup ("");
  if (g_strcmp0 (name, untranslated) == 0)
    return g_strdup_printf (_("Region %d"), r);
  return g_strdup (name);
}

static void
set_dim (GtkLabel *label, gboolean dim)
{
  if (dim)
    gtk_widget_add_css_class (GTK_WIDGET (label), "dim-label");
  else
    gtk_widget_remove_css_class (GTK_WIDGET (label), "dim-label");
}

/* Figures of a method the last run did not compute are dimmed: they belong to an older
 * state of the document. */
static void
mark_methods (CreaseSidePanel *self, CreaseMethods current)
{
  CreaseMethods all = 0;

  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      set_dim (self->cord[k], !(current & crease_mappings[k]));
      set_dim (self->cord0[k], !(current & crease_mappings[k]));
      set_dim (self->cord_mapped[k], !(current & crease_mappings[k]));
      all |= crease_mappings[k];
    }
  set_dim (self->region_cords, (current & all) != all);
}

/* The column of CorD against the folds mapped: shown only when the result maps them. */
static void
show_mapped_column (CreaseSidePanel *self, gboolean shown)
{
  gtk_widget_set_visible (GTK_WIDGET (self->cord_mapped_title), shown);
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    gtk_widget_set_visible (GTK_WIDGET (self->cord_mapped[k]), shown);
}

static void
append_region_value (GString *s, gboolean current, double value)
{
  if (current)
    g_string_append_printf (s, "%.3f", value);
  else
    g_string_append (s, "…");
}

/* doc/algorithm.md §5: the regions whose DaWF result still leaves the target's own range
 * of light (a near-black stroke the CorD table does not show); hidden when none does. */
static void
show_range_warning (CreaseSidePanel *self, const CreaseResult *result)
{
  GString *s = g_string_new (NULL);

  for (int r = 1; result && r < CREASE_MAX_REGIONS; r++)
    if (result->range.present[r] && result->outside[r] > CREASE_RANGE_ALLOWED)
      {
        /* By the name the artist gave it, as the region table says it. */
        g_autofree char *name = r <= N_REGIONS ? _crease_side_panel_shown_region_name (self, r)
                                               : g_strdup_printf (_("Region %d"), r);

        if (s->len)
          g_string_append_c (s, '\n');
        g_string_append_printf (s, _("⚠ %s leaves the target's own range of light "
                                     "(%.1f %% of it darker or lighter than the target "
                                     "around it): repaint it off hair and background, "
                                     "or lower its λ"),
                                name, 100.0 * result->outside[r]);
      }
  gtk_label_set_text (self->range_warning, s->str);
  gtk_widget_set_visible (GTK_WIDGET (self->range_warning), s->len > 0);
  g_string_free (s, TRUE);
}

/* doc/algorithm.md §5, the dip: a mark after the λ of a region it lowered locally, which
 * the λ shown does not tell (an artist sees a fold fainter than the source's). In the λ
 * field's own text: a column of its own made the panel wider. */
void
_crease_side_panel_mark_lowered (CreaseSidePanel *self, int r, double share)
{
  g_autofree char *tip = NULL;
  gboolean syncing = self->syncing;

  /* Unchanged, as for most results: writing the five fields again took about 1 ms of
   * the main thread in every result's hand-over. */
  if (share == self->lowered[r])
    return;
  if (share > 0)
    tip = g_strdup_printf (_("λ was lowered locally on %.*f %% of this region, by more than "
                             "%g %%, to keep it within the target's own darkest and lightest "
                             "skin. Tick λ and set it by hand to map the fold as the paper "
                             "would."),
                           share < 1 ? 1 : 0, share, 100.0 * (1.0 - CREASE_RANGE_LOWERED));
  self->lowered[r] = share;
  gtk_widget_set_tooltip_text (GTK_WIDGET (self->lambda[r]), tip);
  /* A numeric spin button refuses the mark's character. */
  gtk_spin_button_set_numeric (self->lambda[r], !(share > 0));
  /* The same value: its text written again, with or without the mark. */
  self->syncing = TRUE;
  gtk_spin_button_set_value (self->lambda[r], gtk_spin_button_get_value (self->lambda[r]));
  self->syncing = syncing;
}

static void
show_lowered (CreaseSidePanel *self, const CreaseResult *result)
{
  for (int r = 1; r <= N_REGIONS; r++)
    _crease_side_panel_mark_lowered (self, r, result ? 100.0 * result->lowered[r] : 0);
}

/* The region table: each painted region's name, its CorD by method and its λ. */
static void
show_region_table (CreaseSidePanel *self, const CreaseResult *result)
{
  gboolean dawf = (result->methods & CREASE_METHOD_DAWF) != 0;
  GString *s;

  s = g_string_new (NULL);
  g_string_append_printf (s, "<small>%s</small>", _("region    CorD DaWF / ERI / VTC / MD    λ"));
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      g_autofree char *name = NULL;
      gboolean present = FALSE;

      for (int k = 0; k < CREASE_N_MAPPINGS; k++)
        if (result->methods & crease_mappings[k])
          {
            const CreaseCord *cord;

            crease_result_method (result, crease_mappings[k], NULL, NULL, &cord, NULL);
            present |= cord->present[r];
          }
      if (!present)
        continue;
      g_autofree char *shown = r <= N_REGIONS ? _crease_side_panel_shown_region_name (self, r)
                                              : g_strdup ("");

      name = g_markup_escape_text (shown, -1);
      g_string_append_printf (s, "\n<small>%d %s   ", r, name);
      for (guint m = 0; m < G_N_ELEMENTS (_crease_side_panel_compare_methods); m++)
        {
          CreaseMethods method = _crease_side_panel_compare_methods[m];
          const CreaseCord *cord;

          crease_result_method (result, method, NULL, NULL, &cord, NULL);
          if (m > 0)
            g_string_append (s, " / ");
          append_region_value (s, (result->methods & method) != 0, cord->region[r]);
        }
      g_string_append_printf (s, "   %.2f", result->lambda[r]);
      /* The Regions list's mark, so that the table tells the same (its tooltip says why). */
      if (dawf && result->lowered[r] > 0)
        g_string_append (s, " ↓");
      /* On a line of its own: the panel keeps its width when it comes and goes. */
      if (dawf && result->lambda[r] != result->lambda_unbounded[r])
        {
          g_string_append (s, "\n    ");
          /* TRANSLATORS: eq. 6's λ, before the bound that keeps the result in range */
          g_string_append_printf (s, _(" (eq. 6: %.2f)"), result->lambda_unbounded[r]);
        }
      g_string_append (s, "</small>");
    }
  gtk_label_set_markup (self->region_cords, s->str);
  g_string_free (s, TRUE);
}

/* A region renamed: the table and the range warning show the new name at once, not with
 * the next result. */
void
crease_side_panel_show_region_names (CreaseSidePanel *self, const CreaseResult *result)
{
  g_return_if_fail (CREASE_IS_SIDE_PANEL (self));

  if (result == NULL)
    return;
  show_region_table (self, result);
  if (result->methods & CREASE_METHOD_DAWF)
    show_range_warning (self, result);
}

void
crease_side_panel_show_result (CreaseSidePanel *self, const CreaseResult *result, double ms,
                               gboolean opened, int reduction)
{
  g_autoptr (GDateTime) now = g_date_time_new_now_local ();
  g_autofree char *clock = g_date_time_format (now, "%H:%M:%S");
  g_autofree char *when = NULL;
  gboolean dawf;

  g_return_if_fail (CREASE_IS_SIDE_PANEL (self));

  if (result == NULL)
    {
      for (int k = 0; k < CREASE_N_MAPPINGS; k++)
        {
          format_cord (self->cord[k], NAN);
          format_cord (self->cord0[k], NAN);
          format_cord (self->cord_mapped[k], NAN);
        }
      show_mapped_column (self, FALSE);
      gtk_label_set_text (self->region_cords, "");
      show_range_warning (self, NULL);
      show_lowered (self, NULL);
      gtk_label_set_text (self->updated, "");
      mark_methods (self, ~0);
      /* No result, no λ computed: an automatic one shows the default again, not the
       * last document's. */
      self->syncing = TRUE;
      for (int r = 1; r <= N_REGIONS; r++)
        {
          self->auto_lambda[r] = 1;
          if (!gtk_check_button_get_active (self->lambda_set[r]))
            gtk_spin_button_set_value (self->lambda[r], 1);
        }
      self->syncing = FALSE;
      return;
    }
  /* A preview computes only the methods on screen: the others' figures are dimmed and
   * their columns of the region table wait ("…"), so that both tables tell one state. */
  dawf = (result->methods & CREASE_METHOD_DAWF) != 0;
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    if (result->methods & crease_mappings[k])
      {
        const CreaseCord *cord, *cord0;

        crease_result_method (result, crease_mappings[k], NULL, NULL, &cord, &cord0);
        format_cord (self->cord[k], cord->overall);
        format_cord (self->cord0[k], cord0->overall);
        format_cord (self->cord_mapped[k],
                     crease_result_cord_mapped (result, crease_mappings[k])->overall);
      }
  show_mapped_column (self, result->detail == CREASE_DETAIL_FOLDS);
  mark_methods (self, result->methods);

  show_region_table (self, result);
  if (dawf)
    {
      show_range_warning (self, result);
      show_lowered (self, result);
    }

  if (reduction > 1)
    when = g_strdup_printf (_("Preview at 1/%d size, %s, %.0f ms after the edit"), reduction,
                            clock, ms);
  else if (opened)
    when = g_strdup_printf (_("Updated %s, %.0f ms after opening the photos"), clock, ms);
  else
    when = g_strdup_printf (_("Updated %s, %.0f ms after the edit"), clock, ms);
  gtk_label_set_text (self->updated, when);

  /* An automatic λ shows what the photos gave. */
  self->syncing = TRUE;
  for (int r = 1; r <= N_REGIONS; r++)
    {
      self->auto_lambda[r] = result->lambda[r];
      if (!gtk_check_button_get_active (self->lambda_set[r]))
        gtk_spin_button_set_value (self->lambda[r], result->lambda[r]);
    }
  self->syncing = FALSE;
}

void
crease_side_panel_set_stale (CreaseSidePanel *self, const char *reason)
{
  g_autofree char *text = NULL;

  g_return_if_fail (CREASE_IS_SIDE_PANEL (self));
  if (reason == NULL)
    return;   /* the next result clears the marks */
  mark_methods (self, 0);
  text = g_strdup_printf (_("Out of date: %s"), reason);
  gtk_label_set_text (self->updated, text);
}

gboolean
crease_side_panel_get_stale (CreaseSidePanel *self)
{
  return gtk_widget_has_css_class (GTK_WIDGET (self->cord[crease_mapping_index (CREASE_METHOD_DAWF)]), "dim-label");
}
