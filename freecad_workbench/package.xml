<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>Medial CAD</name>
  <description>Partition planar faces into blocks for block-structured quad meshing, by the medial axis and a mesh-singularity flux balance (medial_cad).</description>
  <version>0.1.0</version>
  <date>2026-12-14</date>
  <maintainer email="medial_cad@users.noreply.github.com">medial_cad developers</maintainer>
  <license>MIT</license>
  <icon>medialcad_workbench/resources/icons/MedialCad.svg</icon>
  <tag>meshing</tag>
  <tag>medial axis</tag>
  <tag>quad mesh</tag>
  <content>
    <workbench>
      <name>Medial CAD</name>
      <classname>MedialCadWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>medialcad_workbench/resources/icons/MedialCad.svg</icon>
      <freecadmin>0.20.0</freecadmin>
      <pythonmin>3.10</pythonmin>
    </workbench>
  </content>
</package>
