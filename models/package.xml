<?xml version="1.0"?>
<package format="2">
  <name>smclab</name>
  <version>0.1.0</version>
  <description>Robot models of smclab (arm3, exo7, nao_v5), written from public facts.</description>
  <maintainer email="smclab@example.org">smclab</maintainer>
  <license>BSD-3-Clause</license>
</package>
