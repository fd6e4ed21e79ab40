<?xml version="1.0" encoding="UTF-8"?>
<gresources>
  <gresource prefix="/org/crease/Crease">
    <file preprocess="xml-stripblanks">crease-window.ui</file>
    <file preprocess="xml-stripblanks">crease-side-panel.ui</file>
    <file preprocess="xml-stripblanks">crease-preferences-dialog.ui</file>
    <!-- GtkApplication loads it as the windows' help overlay (win.show-help-overlay). -->
    <file preprocess="xml-stripblanks" alias="gtk/help-overlay.ui">crease-shortcuts.ui</file>
    <file>style.css</file>
    <!-- Under the resource base path's icons/, so that a build run from its tree finds it. -->
    <file alias="icons/scalable/apps/org.crease.Crease.svg">../icons/scalable/apps/org.crease.Crease.svg</file>
  </gresource>
</gresources>
