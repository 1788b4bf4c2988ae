<?xml version="1.0"?>
<!-- Lets Drake's parser resolve package://apprentice/... URLs to the models of this folder. -->
<package format="2">
  <name>apprentice</name>
  <version>0.1.0</version>
  <description>Robot, table and object models of the apprentice project.</description>
  <maintainer email="apprentice@example.org">apprentice</maintainer>
  <license>BSD-3-Clause</license>
</package>
