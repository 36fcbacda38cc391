# SPDX-License-Identifier: GPL-3.0-or-later
# _pencilvox for /usr/bin/python3 (3.11), the Python Blender embeds:
# configure with -DPython3_EXECUTABLE=/usr/bin/python3.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)
pybind11_add_module(_pencilvox
  module.cpp
  py_accessibility.cpp
  py_canvas.cpp
  py_drawing.cpp
  py_files.cpp
  py_preview.cpp
)
target_link_libraries(_pencilvox PRIVATE pencilvox_io)
# OpenVDB inside a module with hidden visibility crashes in
# openvdb::initialize() (TOOLCHAIN.md).
set_target_properties(_pencilvox PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF)

# The wheel (pyproject.toml, scikit-build-core, scripts/build-extension.sh):
# the module at the wheel's top level, so `import _pencilvox` finds it in
# Blender's extension site-packages. Only scikit-build-core's configure
# defines SKBUILD: the normal build has no install rule.
if(SKBUILD)
  install(TARGETS _pencilvox LIBRARY DESTINATION . COMPONENT python_module)
endif()
