/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The side panel's λ field while it carries the dip's mark ("0.98 ↓"): what is typed into
 * it is kept to a number and the mark, and its value is the number, the mark ignored.
 * Under a display (`meson test` runs it under Xvfb). */
#include "config.h"

#include <gtk/gtk.h>
#include <string.h>

#include "crease-range.h"
#include "crease-side-panel.h"

static GtkWidget *
find_named (GtkWidget *widget, const char *name)
{
  if (g_strcmp0 (gtk_widget_get_name (widget), name) == 0)
    return widget;
  for (GtkWidget *c = gtk_widget_get_first_child (widget); c; c = gtk_widget_get_next_sibling (c))
    {
      GtkWidget *found = find_named (c, name);

      if (found)
        return found;
    }
  return NULL;
}

/* A result whose DaWF lowered region 1's λ of 0.98 locally on half of it. */
static CreaseResult *
lowered_result (void)
{
  CreaseResult *result = crease_result_new ();

  result->methods = CREASE_METHOD_DAWF;
  result->lambda[1] = result->lambda_unbounded[1] = 0.98;
  result->lowered[1] = 0.5;
  return result;
}

/* Typed at @position of the field, as its GtkText takes a key. */
static void
type_at (GtkSpinButton *spin, int position, const char *text)
{
  GtkEditable *delegate = gtk_editable_get_delegate (GTK_EDITABLE (spin));

  gtk_editable_insert_text (delegate, text, -1, &position);
}

static double
value_of (GtkSpinButton *spin, const char *text)
{
  gtk_editable_set_text (GTK_EDITABLE (spin), text);
  gtk_spin_button_update (spin);
  return gtk_spin_button_get_value (spin);
}

static void
test_marked_field (void)
{
  GtkWidget *panel = g_object_ref_sink (g_object_new (CREASE_TYPE_SIDE_PANEL, NULL));
  g_autoptr (CreaseResult) result = lowered_result ();
  GtkSpinButton *spin = GTK_SPIN_BUTTON (find_named (panel, "lambda-1"));
  GtkCheckButton *set = GTK_CHECK_BUTTON (find_named (panel, "lambda-set-1"));
  GtkEditable *field = GTK_EDITABLE (spin);
  g_autofree char *want = g_strdup_printf ("lowered locally on 50 %% of this region, by more "
                                           "than %g %%,", 100.0 * (1.0 - CREASE_RANGE_LOWERED));

  g_assert_nonnull (spin);
  g_assert_nonnull (set);
  /* The result, λ ticked by hand, then a result made before the tick: the field marked
   * and open. */
  crease_side_panel_show_result (CREASE_SIDE_PANEL (panel), result, 1, FALSE, 1);
  /* the share, and the least lowering counted from the constant */
  g_assert_nonnull (strstr (gtk_widget_get_tooltip_text (GTK_WIDGET (spin)), want));
  gtk_check_button_set_active (set, TRUE);
  g_assert_cmpstr (gtk_editable_get_text (field), ==, "0.98");
  crease_side_panel_show_result (CREASE_SIDE_PANEL (panel), result, 1, FALSE, 1);
  g_assert_cmpstr (gtk_editable_get_text (field), ==, "0.98 ↓");
  g_assert_true (gtk_widget_get_sensitive (GTK_WIDGET (spin)));

  type_at (spin, -1, "x");
  type_at (spin, 0, "abc");
  type_at (spin, 4, "é");
  g_assert_cmpstr (gtk_editable_get_text (field), ==, "0.98 ↓");
  type_at (spin, 4, "5");
  g_assert_cmpstr (gtk_editable_get_text (field), ==, "0.985 ↓");
  gtk_spin_button_update (spin);
  g_assert_cmpfloat_with_epsilon (gtk_spin_button_get_value (spin), 0.985, 1e-9);

  /* The number, the mark ignored wherever it stands. */
  g_assert_cmpfloat_with_epsilon (value_of (spin, "1.5 ↓"), 1.5, 1e-9);
  g_assert_cmpfloat_with_epsilon (value_of (spin, "1.25↓"), 1.25, 1e-9);
  g_assert_cmpfloat_with_epsilon (value_of (spin, " 2 ↓ "), 2, 1e-9);
  /* Not a number: the value stays, and the field shows it again. */
  g_assert_cmpfloat_with_epsilon (value_of (spin, "1 5 ↓"), 2, 1e-9);
  g_assert_cmpstr (gtk_editable_get_text (field), ==, "2.00 ↓");
  /* The same with the mark erased (GTK's own reading took "1 5" and "1,5" as 1). */
  g_assert_cmpfloat_with_epsilon (value_of (spin, "1 5"), 2, 1e-9);
  g_assert_cmpfloat_with_epsilon (value_of (spin, "1,5"), 2, 1e-9);
  g_assert_cmpfloat_with_epsilon (value_of (spin, "1.75"), 1.75, 1e-9);
  g_assert_cmpstr (gtk_editable_get_text (field), ==, "1.75 ↓");
  g_object_unref (panel);
}

int
main (int argc, char **argv)
{
  /* No accessibility bus: Xvfb has no session bus, which GTK would warn of (fatal here). */
  g_setenv ("GTK_A11Y", "none", TRUE);
  g_test_init (&argc, &argv, NULL);
  gtk_init ();
  g_test_add_func ("/side-panel/lambda-marked-field", test_marked_field);
  return g_test_run ();
}
