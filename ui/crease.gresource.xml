<?xml version="1.0" encoding="UTF-8"?>
<gresources>
  <gresource prefix="/org/crease/Crease">
    <file preprocess="xml-stripblanks">crease-window.ui</file>
    <file preprocess="xml-stripblanks">crease-side-panel.ui</file>
    <file>style.css</file>
  </gresource>
</gresources>
