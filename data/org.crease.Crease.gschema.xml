<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: GPL-3.0-or-later -->
<!-- Settings of the Crease editor: defaults for new documents, tools, and window state -->
<schemalist gettext-domain="crease">
  <schema id="org.crease.Crease" path="/org/crease/Crease/">
    <key name="default-d0" type="d">
      <range min="0" max="100"/>
      <default>5</default>
      <summary>Default attenuation distance</summary>
      <description>The distance d0, in pixels, over which the wrinkle gain rises from zero at a region’s edge to its full value, for new documents. 0 turns the attenuation off.</description>
    </key>
    <key name="overlay-colors" type="as">
      <!-- The same colours as src/app/crease-palette.c, region 1 first. -->
      <default>['#e6194b', '#3cb44b', '#4363d8', '#ffe119', '#f58231', '#911eb4', '#42d4f4', '#f032e6']</default>
      <summary>Region colours</summary>
      <description>The colours, as “#rrggbb”, in which wrinkle regions 1 to 8 are painted and overlaid.</description>
    </key>
    <key name="brush-size" type="i">
      <range min="1" max="512"/>
      <default>24</default>
      <summary>Brush size</summary>
      <description>The diameter of the region brush, in image pixels.</description>
    </key>
    <key name="autosave-interval" type="i">
      <range min="0" max="3600"/>
      <default>60</default>
      <summary>Autosave interval</summary>
      <description>How often, in seconds, a modified document is saved to its recovery copy. 0 turns autosave off.</description>
    </key>
    <key name="recent-files" type="as">
      <default>[]</default>
      <summary>Recent documents</summary>
      <description>The documents opened most recently, as URIs, newest first.</description>
    </key>
    <key name="window-width" type="i">
      <default>1280</default>
      <summary>Window width</summary>
      <description>The width of the main window, in pixels, when it was last closed.</description>
    </key>
    <key name="window-height" type="i">
      <default>800</default>
      <summary>Window height</summary>
      <description>The height of the main window, in pixels, when it was last closed.</description>
    </key>
    <key name="window-maximized" type="b">
      <default>false</default>
      <summary>Window maximized</summary>
      <description>Whether the main window was maximized when it was last closed.</description>
    </key>
  </schema>
</schemalist>
