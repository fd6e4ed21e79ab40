/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The side panel: result mode, CorD figures, parameters, regions, brush and landmark options. */
#include "config.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

#include "crease-palette.h"
#include "crease-side-panel-private.h"

G_DEFINE_FINAL_TYPE (CreaseSidePanel, crease_side_panel, GTK_TYPE_WIDGET)

enum {
  PROP_0, PROP_MIRROR, PROP_OVERLAY_VISIBLE, PROP_OVERLAY_ON_RESULT, PROP_OVERLAY_OPACITY,
  PROP_MOUTH_ON_RESULT, PROP_COMPARE, N_PROPS
};

const CreaseMethods _crease_side_panel_compare_methods[CREASE_SIDE_PANEL_N_COMPARE] = {
  CREASE_METHOD_DAWF, CREASE_METHOD_ERI, CREASE_METHOD_VTC, CREASE_METHOD_MD,
};
static GParamSpec *properties[N_PROPS];

/* The CorD table's columns: the template's labels are "cord_dawf", "cord0_dawf",
 * "cord_mapped_dawf" and so on for each mapping. */
static const char *const cord_columns[] = { "cord", "cord0", "cord_mapped" };

static char *
cord_id (guint column, int k)
{
  return g_strdup_printf ("%s_%s", cord_columns[column], crease_method_name (crease_mappings[k]));
}

static gboolean
on_lambda_output (GtkSpinButton *spin, CreaseSidePanel *self)
{
  int r = GPOINTER_TO_INT (g_object_get_data (G_OBJECT (spin), "region"));
  g_autofree char *text = NULL;

  if (!(self->lowered[r] > 0))
    return FALSE;
  text = g_strdup_printf ("%.2f ↓", gtk_spin_button_get_value (spin));
  gtk_editable_set_text (GTK_EDITABLE (spin), text);
  return TRUE;
}

/* A marked field's value: its number, the mark ignored wherever it stands or whether it
 * was erased. Not a number: the value stays (GTK takes *value even with an error, and
 * g_strtod() reads "1 5" as 1; the field not numeric then, such text can be typed). */
static int
on_lambda_input (GtkSpinButton *spin, double *value, CreaseSidePanel *self)
{
  int r = GPOINTER_TO_INT (g_object_get_data (G_OBJECT (spin), "region"));
  const char *text = gtk_editable_get_text (GTK_EDITABLE (spin));
  g_autoptr (GString) number = NULL;
  char *end;

  if (!(self->lowered[r] > 0))
    return FALSE;
  number = g_string_new (text);
  g_string_replace (number, "↓", "", 0);
  g_strstrip (number->str);
  *value = g_strtod (number->str, &end);
  if (end != number->str && *end == '\0')
    return TRUE;
  *value = gtk_spin_button_get_value (spin);
  return GTK_INPUT_ERROR;
}

/* d0, ERI σ and ε: a field emptied keeps its value (GTK read "" as 0, so that clearing d0
 * and moving to a view turned the attenuation off). */
static int
on_number_input (GtkSpinButton *spin, double *value, CreaseSidePanel *self)
{
  g_autofree char *text = g_strstrip (g_strdup (gtk_editable_get_text (GTK_EDITABLE (spin))));

  if (*text != '\0')
    return FALSE;
  *value = gtk_spin_button_get_value (spin);
  return TRUE;
}

static gboolean
lambda_char (gunichar c)
{
  return g_ascii_isdigit (c) || (c < 0x80 && strchr (".,+- ", (int) c) != NULL) || c == 0x2193;
}

/* A marked field is not numeric (a numeric spin button refuses the mark): what is typed
 * into it is kept to what a number and the mark are made of, as a numeric one keeps it. */
static void
on_lambda_insert (GtkEditable *text, const char *new_text, int length, int *position,
                  CreaseSidePanel *self)
{
  const char *end = new_text + (length < 0 ? strlen (new_text) : (gsize) length);

  for (const char *p = new_text; p < end; p = g_utf8_next_char (p))
    if (!lambda_char (g_utf8_get_char (p)))
      {
        g_signal_stop_emission_by_name (text, "insert-text");
        return;
      }
}

void
crease_side_panel_set_brush_mode (CreaseSidePanel *self, CreaseBrushMode mode)
{
  GtkToggleButton *button = mode == CREASE_BRUSH_ERASE ? self->mode_erase
                            : mode == CREASE_BRUSH_FILL ? self->mode_fill : self->mode_paint;

  gtk_toggle_button_set_active (button, TRUE);
}

/* --- Edits from the widgets --- */

static void
edit_params (CreaseSidePanel *self, const char *tag, void (*change) (CreaseParams *, double, int),
             double value, int region)
{
  CreaseParams p;

  if (self->syncing || self->doc == NULL)
    return;
  p = *crease_document_get_params (self->doc);
  change (&p, value, region);
  crease_document_set_params (self->doc, &p, tag);
}

static void set_d0 (CreaseParams *p, double v, int r) { p->d0 = v; }
static void set_intensity (CreaseParams *p, double v, int r) { p->intensity = v; }
static void set_sigma (CreaseParams *p, double v, int r) { p->eri_sigma = v; }
static void set_epsilon (CreaseParams *p, double v, int r) { p->eri_epsilon = v; }
static void set_lambda (CreaseParams *p, double v, int r) { p->lambda_override[r] = v; }

static void
on_d0 (GtkSpinButton *spin, CreaseSidePanel *self)
{
  edit_params (self, "d0", set_d0, gtk_spin_button_get_value (spin), 0);
}

static void
on_intensity (GtkRange *range, CreaseSidePanel *self)
{
  edit_params (self, "intensity", set_intensity, gtk_range_get_value (range), 0);
}

static void
on_sigma (GtkSpinButton *spin, CreaseSidePanel *self)
{
  edit_params (self, "sigma", set_sigma, gtk_spin_button_get_value (spin), 0);
}

static void
on_epsilon (GtkSpinButton *spin, CreaseSidePanel *self)
{
  edit_params (self, "epsilon", set_epsilon, gtk_spin_button_get_value (spin), 0);
}

/* The switches beyond the paper: ticked is the improvement (the default, AUTO, in a
 * document with landmarks), unticked the paper; a click sets the mode explicitly. */
static void set_mouth (CreaseParams *p, double v, int r)
{ p->mouth = v ? CREASE_MOUTH_SOURCE : CREASE_MOUTH_TARGET; }
static void set_align (CreaseParams *p, double v, int r)
{ p->align_source = v ? CREASE_ALIGN_ON : CREASE_ALIGN_OFF; }
static void set_colour (CreaseParams *p, double v, int r)
{ p->colour = v ? CREASE_COLOUR_KEEP_CHROMA : CREASE_COLOUR_LUMA; }
static void set_detail (CreaseParams *p, double v, int r)
{ p->detail = v ? CREASE_DETAIL_FOLDS : CREASE_DETAIL_ALL; }
static void set_geometry (CreaseParams *p, double v, int r)
{ p->geometry = (CreaseGeometry) v; }

static void
on_geometry (GtkDropDown *drop_down, GParamSpec *pspec, CreaseSidePanel *self)
{
  edit_params (self, NULL, set_geometry, gtk_drop_down_get_selected (drop_down), 0);
}

static void
on_switch (GtkCheckButton *check, CreaseSidePanel *self)
{
  gboolean on = gtk_check_button_get_active (check);

  if (check == self->mouth_check)
    {
      gtk_widget_set_sensitive (GTK_WIDGET (self->mouth_on_result), on);
      edit_params (self, NULL, set_mouth, on, 0);
    }
  else if (check == self->align_check)
    edit_params (self, NULL, set_align, on, 0);
  else if (check == self->detail_check)
    edit_params (self, NULL, set_detail, on, 0);
  else
    edit_params (self, NULL, set_colour, on, 0);
}

static int
region_of (GtkWidget *widget)
{
  return GPOINTER_TO_INT (g_object_get_data (G_OBJECT (widget), "region"));
}

static void
on_lambda_set (GtkCheckButton *check, CreaseSidePanel *self)
{
  int r = region_of (GTK_WIDGET (check));
  gboolean on = gtk_check_button_get_active (check);

  gtk_widget_set_sensitive (GTK_WIDGET (self->lambda[r]), on);
  if (on)
    _crease_side_panel_mark_lowered (self, r, 0);   /* the dip never lowers a λ given by hand */
  edit_params (self, NULL, set_lambda, on ? gtk_spin_button_get_value (self->lambda[r]) : NAN, r);
}

/* Enter commits a number field (λ, d0, ERI σ and ε, the brush's diameter) and gives the
 * keys back to the views: 0, 1, + are theirs, and Ctrl+Z is the document's undo (left in
 * the field, it undid the field's text, which the field then set: d0 9 undone became 0). */
static void
on_field_activate (GtkText *text, CreaseSidePanel *self)
{
  gtk_widget_activate_action (GTK_WIDGET (self), "win.focus-views", NULL);
}

static void
keys_back_on_enter (CreaseSidePanel *self, GtkSpinButton *spin)
{
  g_signal_connect_after (gtk_editable_get_delegate (GTK_EDITABLE (spin)), "activate",
                          G_CALLBACK (on_field_activate), self);
}

static void
on_lambda (GtkSpinButton *spin, CreaseSidePanel *self)
{
  int r = region_of (GTK_WIDGET (spin));
  g_autofree char *tag = g_strdup_printf ("lambda-%d", r);

  if (gtk_check_button_get_active (self->lambda_set[r]))
    edit_params (self, tag, set_lambda, gtk_spin_button_get_value (spin), r);
}

static void
commit_name (CreaseSidePanel *self, GtkEntry *entry)
{
  int r = region_of (GTK_WIDGET (entry));
  const char *text = gtk_editable_get_text (GTK_EDITABLE (entry));

  g_autofree char *translated = g_strdup_printf (_("Region %d"), r);

  if (self->syncing || self->doc == NULL || *text == '\0')
    return;
  if (g_strcmp0 (text, translated) == 0)
    {
      g_autofree char *untranslated = g_strdup_printf ("Region %d", r);

      crease_document_set_region_name (self->doc, r, untranslated);
      return;
    }
  crease_document_set_region_name (self->doc, r, text);
}

static void
on_name_activate (GtkEntry *entry, CreaseSidePanel *self)
{
  commit_name (self, entry);
}

static void
on_name_focus_leave (GtkEventControllerFocus *focus, CreaseSidePanel *self)
{
  commit_name (self, GTK_ENTRY (gtk_event_controller_get_widget (GTK_EVENT_CONTROLLER (focus))));
}

static void
on_region_pick (GtkCheckButton *check, CreaseSidePanel *self)
{
  if (gtk_check_button_get_active (check) && self->brush)
    crease_brush_tool_set_region (self->brush, region_of (GTK_WIDGET (check)));
}

static void
on_mode (GtkToggleButton *button, CreaseSidePanel *self)
{
  if (self->brush == NULL || !gtk_toggle_button_get_active (button))
    return;
  if (button == self->mode_erase)
    crease_brush_tool_set_mode (self->brush, CREASE_BRUSH_ERASE);
  else if (button == self->mode_fill)
    crease_brush_tool_set_mode (self->brush, CREASE_BRUSH_FILL);
  else
    crease_brush_tool_set_mode (self->brush, CREASE_BRUSH_PAINT);
}

static void
on_radius (GtkSpinButton *spin, CreaseSidePanel *self)
{
  if (self->brush)
    /* The panel and the preferences give the diameter; the tool keeps the radius. */
    crease_brush_tool_set_radius (self->brush, gtk_spin_button_get_value (spin) / 2);
}

static void
on_overlay (CreaseSidePanel *self)
{
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_OVERLAY_VISIBLE]);
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_OVERLAY_ON_RESULT]);
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_OVERLAY_OPACITY]);
}

static void
on_mouth_on_result (CreaseSidePanel *self)
{
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_MOUTH_ON_RESULT]);
}

static void
on_mirror (CreaseSidePanel *self)
{
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_MIRROR]);
}

/* --- Region rows --- */

static void
build_region_rows (CreaseSidePanel *self)
{
  GtkCheckButton *group = NULL;

  for (int r = 1; r <= N_REGIONS; r++)
    {
      GdkRGBA c;
      g_autofree char *markup = NULL;
      GtkWidget *swatch;
      GtkEventController *focus;

      crease_region_color (r, &c);
      markup = g_strdup_printf ("<span foreground='#%02x%02x%02x' size='x-large'>■</span>",
                                (int) (c.red * 255), (int) (c.green * 255), (int) (c.blue * 255));
      self->region_pick[r] = GTK_CHECK_BUTTON (gtk_check_button_new ());
      gtk_check_button_set_group (self->region_pick[r], group);
      group = self->region_pick[r];
      swatch = gtk_label_new (NULL);
      gtk_label_set_markup (GTK_LABEL (swatch), markup);
      self->region_name[r] = GTK_ENTRY (gtk_entry_new ());
      gtk_editable_set_width_chars (GTK_EDITABLE (self->region_name[r]), 12);
      gtk_widget_set_hexpand (GTK_WIDGET (self->region_name[r]), TRUE);
      self->lambda_set[r] = GTK_CHECK_BUTTON (gtk_check_button_new_with_label ("λ"));
      gtk_widget_set_tooltip_text (GTK_WIDGET (self->lambda_set[r]),
                                   _("Override the λ computed from the photos"));
      self->lambda[r] = GTK_SPIN_BUTTON (gtk_spin_button_new_with_range (0, CREASE_LAMBDA_MAX,
                                                                         0.05));
      gtk_spin_button_set_digits (self->lambda[r], 2);
      gtk_spin_button_set_numeric (self->lambda[r], TRUE);   /* unmarked: self->lowered[r] 0 */
      gtk_spin_button_set_value (self->lambda[r], 1);
      gtk_widget_set_sensitive (GTK_WIDGET (self->lambda[r]), FALSE);
      {
        /* Named for the GUI tests, which aim at them. */
        g_autofree char *set_name = g_strdup_printf ("lambda-set-%d", r);
        g_autofree char *name = g_strdup_printf ("lambda-%d", r);

        gtk_widget_set_name (GTK_WIDGET (self->lambda_set[r]), set_name);
        gtk_widget_set_name (GTK_WIDGET (self->lambda[r]), name);
      }

      g_object_set_data (G_OBJECT (self->region_pick[r]), "region", GINT_TO_POINTER (r));
      g_object_set_data (G_OBJECT (self->region_name[r]), "region", GINT_TO_POINTER (r));
      g_object_set_data (G_OBJECT (self->lambda_set[r]), "region", GINT_TO_POINTER (r));
      g_object_set_data (G_OBJECT (self->lambda[r]), "region", GINT_TO_POINTER (r));
      g_signal_connect (self->region_pick[r], "toggled", G_CALLBACK (on_region_pick), self);
      g_signal_connect (self->region_name[r], "activate", G_CALLBACK (on_name_activate), self);
      focus = gtk_event_controller_focus_new ();
      g_signal_connect (focus, "leave", G_CALLBACK (on_name_focus_leave), self);
      gtk_widget_add_controller (GTK_WIDGET (self->region_name[r]), focus);
      g_signal_connect (self->lambda_set[r], "toggled", G_CALLBACK (on_lambda_set), self);
      g_signal_connect (self->lambda[r], "value-changed", G_CALLBACK (on_lambda), self);
      g_signal_connect (self->lambda[r], "output", G_CALLBACK (on_lambda_output), self);
      g_signal_connect (self->lambda[r], "input", G_CALLBACK (on_lambda_input), self);
      g_signal_connect (gtk_editable_get_delegate (GTK_EDITABLE (self->lambda[r])),
                        "insert-text", G_CALLBACK (on_lambda_insert), self);
      keys_back_on_enter (self, self->lambda[r]);

      gtk_grid_attach (self->regions, GTK_WIDGET (self->region_pick[r]), 0, r, 1, 1);
      gtk_grid_attach (self->regions, swatch, 1, r, 1, 1);
      gtk_grid_attach (self->regions, GTK_WIDGET (self->region_name[r]), 2, r, 1, 1);
      gtk_grid_attach (self->regions, GTK_WIDGET (self->lambda_set[r]), 3, r, 1, 1);
      gtk_grid_attach (self->regions, GTK_WIDGET (self->lambda[r]), 4, r, 1, 1);
    }
  gtk_check_button_set_active (self->region_pick[1], TRUE);
}

static void
sync_from_document (CreaseSidePanel *self)
{
  const CreaseParams *p = crease_document_get_params (self->doc);

  self->syncing = TRUE;
  gtk_spin_button_set_value (self->d0, p->d0);
  gtk_range_set_value (GTK_RANGE (self->intensity), p->intensity);
  gtk_spin_button_set_value (self->sigma, p->eri_sigma);
  gtk_spin_button_set_value (self->epsilon, p->eri_epsilon);
  gtk_check_button_set_active (self->mouth_check, p->mouth != CREASE_MOUTH_TARGET);
  gtk_widget_set_sensitive (GTK_WIDGET (self->mouth_on_result), p->mouth != CREASE_MOUTH_TARGET);
  gtk_check_button_set_active (self->align_check, p->align_source != CREASE_ALIGN_OFF);
  gtk_check_button_set_active (self->colour_check, p->colour != CREASE_COLOUR_LUMA);
  gtk_check_button_set_active (self->detail_check, p->detail != CREASE_DETAIL_ALL);
  gtk_drop_down_set_selected (self->geometry, p->geometry);
  for (int r = 1; r <= N_REGIONS; r++)
    {
      gboolean set = isfinite (p->lambda_override[r]);
      g_autofree char *name = _crease_side_panel_shown_region_name (self, r);

      gtk_check_button_set_active (self->lambda_set[r], set);
      gtk_widget_set_sensitive (GTK_WIDGET (self->lambda[r]), set);
      gtk_spin_button_set_value (self->lambda[r], set ? p->lambda_override[r]
                                                      : self->auto_lambda[r]);
      gtk_editable_set_text (GTK_EDITABLE (self->region_name[r]), name);
    }
  self->syncing = FALSE;
}

static void
on_doc_changed (CreaseDocument *doc, guint what, CreaseSidePanel *self)
{
  if (what & (CREASE_CHANGE_PARAMS | CREASE_CHANGE_NAMES))
    sync_from_document (self);
}

void
crease_side_panel_setup (CreaseSidePanel *self, CreaseDocument *doc, CreaseBrushTool *brush)
{
  g_return_if_fail (CREASE_IS_SIDE_PANEL (self));

  if (self->doc)
    g_clear_signal_handler (&self->changed_id, self->doc);
  g_set_object (&self->doc, doc);
  self->brush = brush;
  self->changed_id = g_signal_connect (doc, "changed", G_CALLBACK (on_doc_changed), self);
  gtk_spin_button_set_value (self->radius, 2 * crease_brush_tool_get_radius (brush));
  sync_from_document (self);
}

void
crease_side_panel_set_radius (CreaseSidePanel *self, double radius)
{
  gtk_spin_button_set_value (self->radius, 2 * radius);
}

gboolean
crease_side_panel_get_mirror (CreaseSidePanel *self)
{
  return gtk_check_button_get_active (self->mirror);
}

gboolean
crease_side_panel_get_overlay_visible (CreaseSidePanel *self)
{
  return gtk_check_button_get_active (self->show_overlay);
}

gboolean
crease_side_panel_get_overlay_on_result (CreaseSidePanel *self)
{
  return gtk_check_button_get_active (self->overlay_on_result);
}

gboolean
crease_side_panel_get_mouth_on_result (CreaseSidePanel *self)
{
  return gtk_check_button_get_active (self->mouth_on_result);
}

double
crease_side_panel_get_overlay_opacity (CreaseSidePanel *self)
{
  return gtk_range_get_value (GTK_RANGE (self->opacity));
}

static CreaseMethods
selected_method (GtkDropDown *drop_down)
{
  guint i = gtk_drop_down_get_selected (drop_down);

  return _crease_side_panel_compare_methods[i < CREASE_SIDE_PANEL_N_COMPARE ? i : 0];
}

void
crease_side_panel_get_pair (CreaseSidePanel *self, CreaseMethods *first, CreaseMethods *second)
{
  *first = selected_method (self->compare_first);
  *second = selected_method (self->compare_second);
}

/* The two mode buttons name the methods compared. */
static const char *
method_tooltip (CreaseMethods method)
{
  switch (method)
    {
    case CREASE_METHOD_ERI:
      return _("ERI: expression ratio image, the target’s lighting times the source’s "
               "expression/neutral ratio (Liu et al.)");
    case CREASE_METHOD_VTC:
      return _("VTC: the ratio with its deviation scaled per region by the target’s and "
               "source’s spreads (Song et al.; doc/algorithm.md §13)");
    case CREASE_METHOD_MD:
      return _("MD: the ratio damped by a Gaussian of the distance to each region’s centre "
               "(Zhang et al.; doc/algorithm.md §14)");
    case CREASE_METHOD_DAWF:
    default:
      return _("DaWF: wrinkles mapped by solving for lighting differences that follow the "
               "source’s (Xie et al.)");
    }
}

static void
on_compare (CreaseSidePanel *self)
{
  CreaseMethods first, second;

  crease_side_panel_get_pair (self, &first, &second);
  gtk_button_set_label (GTK_BUTTON (self->mode_first), crease_method_label (first));
  gtk_button_set_label (GTK_BUTTON (self->mode_second), crease_method_label (second));
  gtk_widget_set_tooltip_text (GTK_WIDGET (self->mode_first), method_tooltip (first));
  gtk_widget_set_tooltip_text (GTK_WIDGET (self->mode_second), method_tooltip (second));
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_COMPARE]);
}

static void
crease_side_panel_get_property (GObject *object, guint prop_id, GValue *value, GParamSpec *pspec)
{
  CreaseSidePanel *self = CREASE_SIDE_PANEL (object);

  switch (prop_id)
    {
    case PROP_MIRROR:
      g_value_set_boolean (value, crease_side_panel_get_mirror (self));
      break;
    case PROP_OVERLAY_VISIBLE:
      g_value_set_boolean (value, crease_side_panel_get_overlay_visible (self));
      break;
    case PROP_OVERLAY_ON_RESULT:
      g_value_set_boolean (value, crease_side_panel_get_overlay_on_result (self));
      break;
    case PROP_OVERLAY_OPACITY:
      g_value_set_double (value, crease_side_panel_get_overlay_opacity (self));
      break;
    case PROP_MOUTH_ON_RESULT:
      g_value_set_boolean (value, crease_side_panel_get_mouth_on_result (self));
      break;
    case PROP_COMPARE:
      {
        CreaseMethods first, second;

        crease_side_panel_get_pair (self, &first, &second);
        g_value_take_string (value, g_strdup_printf ("%s,%s", crease_method_name (first),
                                                     crease_method_name (second)));
      }
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
    }
}

static void
crease_side_panel_dispose (GObject *object)
{
  CreaseSidePanel *self = CREASE_SIDE_PANEL (object);
  GtkWidget *child;

  if (self->doc)
    g_clear_signal_handler (&self->changed_id, self->doc);
  g_clear_object (&self->doc);
  self->brush = NULL;
  while ((child = gtk_widget_get_first_child (GTK_WIDGET (self))))
    gtk_widget_unparent (child);
  G_OBJECT_CLASS (crease_side_panel_parent_class)->dispose (object);
}

/* --- The wheel over the panel --- */

/* The wheel scrolls the panel even when a slider or a number field passes under the
 * pointer: such a control takes the wheel only once it has the focus (clicked or
 * tabbed to), so that scrolling down to the regions never changes the intensity or d0
 * on the way. The step is GtkScrolledWindow's own for a wheel detent. */
static gboolean
on_guarded_scroll (GtkEventControllerScroll *scroll, double dx, double dy, gpointer data)
{
  GtkWidget *widget = gtk_event_controller_get_widget (GTK_EVENT_CONTROLLER (scroll));
  GtkWidget *focus = gtk_root_get_focus (gtk_widget_get_root (widget));
  GtkWidget *window = gtk_widget_get_ancestor (widget, GTK_TYPE_SCROLLED_WINDOW);
  GtkAdjustment *adjustment;
  double step = 1;

  if (focus != NULL && (focus == widget || gtk_widget_is_ancestor (focus, widget)))
    return FALSE;
  if (window == NULL)
    return TRUE;
  adjustment = gtk_scrolled_window_get_vadjustment (GTK_SCROLLED_WINDOW (window));
  if (gtk_event_controller_scroll_get_unit (scroll) == GDK_SCROLL_UNIT_WHEEL)
    step = pow (gtk_adjustment_get_page_size (adjustment), 2.0 / 3.0);
  gtk_adjustment_set_value (adjustment, gtk_adjustment_get_value (adjustment) + dy * step);
  return TRUE;
}

static void
guard_scroll (GtkWidget *widget)
{
  if (GTK_IS_RANGE (widget) || GTK_IS_SPIN_BUTTON (widget))
    {
      GtkEventController *scroll = gtk_event_controller_scroll_new (GTK_EVENT_CONTROLLER_SCROLL_VERTICAL);

      gtk_event_controller_set_propagation_phase (scroll, GTK_PHASE_CAPTURE);
      g_signal_connect (scroll, "scroll", G_CALLBACK (on_guarded_scroll), NULL);
      gtk_widget_add_controller (widget, scroll);
      return;
    }
  for (GtkWidget *child = gtk_widget_get_first_child (widget); child != NULL;
       child = gtk_widget_get_next_sibling (child))
    guard_scroll (child);
}

static void
crease_side_panel_class_init (CreaseSidePanelClass *klass)
{
  GObjectClass *object_class = G_OBJECT_CLASS (klass);
  GtkWidgetClass *widget_class = GTK_WIDGET_CLASS (klass);

  object_class->dispose = crease_side_panel_dispose;
  object_class->get_property = crease_side_panel_get_property;

  properties[PROP_MIRROR] = g_param_spec_boolean ("mirror", NULL, NULL, FALSE,
                                                  G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  properties[PROP_OVERLAY_VISIBLE] = g_param_spec_boolean ("overlay-visible", NULL, NULL, TRUE,
                                                           G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  properties[PROP_OVERLAY_ON_RESULT] = g_param_spec_boolean ("overlay-on-result", NULL, NULL, FALSE,
                                                             G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  properties[PROP_OVERLAY_OPACITY] = g_param_spec_double ("overlay-opacity", NULL, NULL, 0, 1, 0.45,
                                                          G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  properties[PROP_MOUTH_ON_RESULT] = g_param_spec_boolean ("mouth-on-result", NULL, NULL, FALSE,
                                                           G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  properties[PROP_COMPARE] = g_param_spec_string ("compare", NULL, NULL, "dawf,eri",
                                                  G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  g_object_class_install_properties (object_class, N_PROPS, properties);

  gtk_widget_class_set_template_from_resource (widget_class, "/org/crease/Crease/crease-side-panel.ui");
  gtk_widget_class_set_layout_manager_type (widget_class, GTK_TYPE_BIN_LAYOUT);
  for (guint c = 0; c < G_N_ELEMENTS (cord_columns); c++)
    for (int k = 0; k < CREASE_N_MAPPINGS; k++)
      {
        g_autofree char *id = cord_id (c, k);

        /* No field: crease_side_panel_init () puts it in its column's array. */
        gtk_widget_class_bind_template_child_full (widget_class, id, FALSE, 0);
      }
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, cord_mapped_title);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, compare_first);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, geometry);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, compare_second);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, mode_first);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, mode_second);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, region_cords);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, range_warning);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, updated);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, d0);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, intensity);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, mouth_check);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, mouth_on_result);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, align_check);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, colour_check);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, detail_check);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, sigma);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, epsilon);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, regions);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, mode_paint);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, mode_erase);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, mode_fill);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, radius);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, show_overlay);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, overlay_on_result);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, opacity);
  gtk_widget_class_bind_template_child (widget_class, CreaseSidePanel, mirror);
}

/* The spin buttons span the core's ranges (crease_param_range), so that every value a
 * project or the command line may hold is shown as it is, not clamped. */
static void
set_range (GtkSpinButton *spin, CreaseParam param)
{
  double min, max;

  crease_param_range (param, &min, &max);
  gtk_spin_button_set_range (spin, min, max);
}

static void
crease_side_panel_init (CreaseSidePanel *self)
{
  GtkLabel **column[G_N_ELEMENTS (cord_columns)] = { self->cord, self->cord0, self->cord_mapped };

  gtk_widget_init_template (GTK_WIDGET (self));
  for (guint c = 0; c < G_N_ELEMENTS (column); c++)
    for (int k = 0; k < CREASE_N_MAPPINGS; k++)
      {
        g_autofree char *id = cord_id (c, k);

        column[c][k] = GTK_LABEL (gtk_widget_get_template_child (GTK_WIDGET (self),
                                                                 CREASE_TYPE_SIDE_PANEL, id));
      }
  g_signal_connect_swapped (self->compare_first, "notify::selected", G_CALLBACK (on_compare), self);
  g_signal_connect_swapped (self->compare_second, "notify::selected", G_CALLBACK (on_compare), self);
  on_compare (self);
  set_range (self->d0, CREASE_PARAM_D0);
  {
    double min, max;

    crease_param_range (CREASE_PARAM_INTENSITY, &min, &max);
    gtk_range_set_range (GTK_RANGE (self->intensity), min, max);
    gtk_scale_add_mark (self->intensity, 1.0, GTK_POS_BOTTOM, NULL);
  }
  set_range (self->sigma, CREASE_PARAM_ERI_SIGMA);
  set_range (self->epsilon, CREASE_PARAM_ERI_EPSILON);
  for (int r = 0; r <= N_REGIONS; r++)
    self->auto_lambda[r] = 1;
  build_region_rows (self);
  guard_scroll (GTK_WIDGET (self));
  keys_back_on_enter (self, self->d0);
  g_signal_connect (self->d0, "input", G_CALLBACK (on_number_input), self);
  g_signal_connect (self->sigma, "input", G_CALLBACK (on_number_input), self);
  g_signal_connect (self->epsilon, "input", G_CALLBACK (on_number_input), self);
  keys_back_on_enter (self, self->sigma);
  keys_back_on_enter (self, self->epsilon);
  keys_back_on_enter (self, self->radius);
  g_signal_connect (self->d0, "value-changed", G_CALLBACK (on_d0), self);
  g_signal_connect (self->intensity, "value-changed", G_CALLBACK (on_intensity), self);
  g_signal_connect (self->mouth_check, "toggled", G_CALLBACK (on_switch), self);
  g_signal_connect (self->align_check, "toggled", G_CALLBACK (on_switch), self);
  g_signal_connect (self->colour_check, "toggled", G_CALLBACK (on_switch), self);
  g_signal_connect (self->detail_check, "toggled", G_CALLBACK (on_switch), self);
  g_signal_connect (self->geometry, "notify::selected", G_CALLBACK (on_geometry), self);
  g_signal_connect (self->sigma, "value-changed", G_CALLBACK (on_sigma), self);
  g_signal_connect (self->epsilon, "value-changed", G_CALLBACK (on_epsilon), self);
  g_signal_connect (self->mode_paint, "toggled", G_CALLBACK (on_mode), self);
  g_signal_connect (self->mode_erase, "toggled", G_CALLBACK (on_mode), self);
  g_signal_connect (self->mode_fill, "toggled", G_CALLBACK (on_mode), self);
  g_signal_connect (self->radius, "value-changed", G_CALLBACK (on_radius), self);
  g_signal_connect_swapped (self->show_overlay, "toggled", G_CALLBACK (on_overlay), self);
  g_signal_connect_swapped (self->overlay_on_result, "toggled", G_CALLBACK (on_overlay), self);
  g_signal_connect_swapped (self->opacity, "value-changed", G_CALLBACK (on_overlay), self);
  g_signal_connect_swapped (self->mirror, "toggled", G_CALLBACK (on_mirror), self);
  g_signal_connect_swapped (self->mouth_on_result, "toggled", G_CALLBACK (on_mouth_on_result), self);
}
