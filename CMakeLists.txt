# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.20)
project(pencilvox VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(PENCILVOX_BUILD_TESTS "Build the GoogleTest tests" ON)
option(PENCILVOX_BUILD_BENCH "Build the Google Benchmark benchmarks" ON)
option(PENCILVOX_BUILD_PYTHON "Build the _pencilvox Python module" ON)
option(PENCILVOX_BUILD_IO "Build the OpenVDB/OIIO layer, the CLI and the module" ON)
option(PENCILVOX_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

if(PENCILVOX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()
add_subdirectory(native)

# The version lives in project() above and nowhere else: the CLI's --version
# and the module's __version__ get it as PENCILVOX_VERSION (set on these two
# files only, so a version bump recompiles two files); the wheel reads it with
# pyproject.toml's regex, the extension manifest from the wheel build's
# CMakeCache (scripts/build-extension.sh). bl_info must stay a literal copy:
# addon/tests/test_extension.py keeps it equal.
if(TARGET pencilvox)
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/native/cli/main.cpp DIRECTORY native/cli APPEND PROPERTY
    COMPILE_DEFINITIONS PENCILVOX_VERSION="${PROJECT_VERSION}")
endif()
if(TARGET _pencilvox)
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/native/python/module.cpp DIRECTORY native/python APPEND PROPERTY
    COMPILE_DEFINITIONS PENCILVOX_VERSION="${PROJECT_VERSION}")
endif()

add_subdirectory(addon)

# Python and Blender tests join the GoogleTest suites under ctest, so one
# `ctest` runs everything (scripts/run-tests.sh).
if(PENCILVOX_BUILD_TESTS AND TARGET _pencilvox)
  find_program(PENCILVOX_BLENDER blender)
  add_test(NAME python_module
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/native/python/tests)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "PENCILVOX_MODULE_DIR=$<TARGET_FILE_DIR:_pencilvox>")
  # The CLI's contract on hard inputs (exit codes, one-line errors, no partial
  # files, clipping warnings, kills, determinism): native/tests/cli.
  add_test(NAME cli_contract
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/native/tests/cli)
  set_tests_properties(cli_contract PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PENCILVOX_CLI=$<TARGET_FILE:pencilvox>;PENCILVOX_MODULE_DIR=$<TARGET_FILE_DIR:_pencilvox>")
  # Every command that README.md, docs/ and addon/README.md show, run on small
  # inputs (tests/docs/test_docs_commands.py: what it runs and how it rewrites).
  add_test(NAME docs_commands
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/docs)
  set_tests_properties(docs_commands PROPERTIES TIMEOUT 1200 ENVIRONMENT
    "PENCILVOX_CLI=$<TARGET_FILE:pencilvox>;PENCILVOX_MODULE_DIR=$<TARGET_FILE_DIR:_pencilvox>;PENCILVOX_BUILD_DIR=${PROJECT_BINARY_DIR}")
  add_test(NAME python_addon_logic
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/addon/tests)
  set_tests_properties(python_addon_logic PROPERTIES ENVIRONMENT "PENCILVOX_MODULE_DIR=$<TARGET_FILE_DIR:_pencilvox>")
  if(PENCILVOX_BLENDER)
    add_test(NAME blender_tests
      COMMAND ${PENCILVOX_BLENDER} -b --factory-startup -noaudio --python-exit-code 1
              --python ${PROJECT_SOURCE_DIR}/blender_tests/run.py --
              --cli $<TARGET_FILE:pencilvox> --module-dir $<TARGET_FILE_DIR:_pencilvox>)
    set_tests_properties(blender_tests PROPERTIES TIMEOUT 1800)
    # The add-on in Blender's real UI (sidebar tab, mouse stroke, modal bake,
    # Esc cancel, preview, screenshots in blender_ui/): needs an X server, so
    # it runs under xvfb-run, and is skipped (code 77) only when that is missing.
    find_program(PENCILVOX_XVFB_RUN xvfb-run)
    if(PENCILVOX_XVFB_RUN)
      add_test(NAME blender_ui
        COMMAND ${PENCILVOX_XVFB_RUN} -a -s "-screen 0 1600x900x24"
                ${PENCILVOX_BLENDER} --factory-startup -noaudio --enable-event-simulate
                --python ${PROJECT_SOURCE_DIR}/blender_tests/ui/ui_test.py --
                --module-dir $<TARGET_FILE_DIR:_pencilvox> --out ${PROJECT_BINARY_DIR}/blender_ui)
    else()
      add_test(NAME blender_ui COMMAND sh -c "echo 'xvfb-run is missing (apt-get install xvfb xauth): blender_ui skipped'; exit 77")
    endif()
    set_tests_properties(blender_ui PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
    # An artist's first hour in the real UI (blender_tests/ui/first_hour.py):
    # Blender's own startup file (Cube, Camera, Light) with a temporary HOME,
    # the add-on installed from the zip through Preferences, mouse strokes, an
    # SVG joined into the drawing, bake, preview, save, reopen, render; it
    # checks counts and images (screenshots and renders in first_hour/).  The
    # launcher skips (77) without xvfb-run.
    add_test(NAME blender_first_hour
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/blender_tests/ui/first_hour.py
              --blender ${PENCILVOX_BLENDER} --zip ${PROJECT_BINARY_DIR}/pencilvox-addon.zip
              --out ${PROJECT_BINARY_DIR}/first_hour --timeout 420)
    set_tests_properties(blender_first_hour PROPERTIES TIMEOUT 480 SKIP_RETURN_CODE 77)
  else()
    message(WARNING "blender not found: blender_tests are not registered (run scripts/setup-debian.sh)")
  endif()
  # Colour agreement of the native preview and Cycles on the swatch chart
  # (scripts/colour-chart.py, examples/colour_chart; ARCHITECTURE 8b), in
  # bpy 4.5 with OpenImageDenoise: a smaller chart and fewer samples than the
  # documented figures, with the bounds it holds.
  add_test(NAME colour_chart
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/colour-chart.py
            --cli $<TARGET_FILE:pencilvox> --blender ${PROJECT_SOURCE_DIR}/.venvs/bpy-4.5/bin/python
            --swatch 48 --samples 16 --work ${PROJECT_BINARY_DIR}/colour_chart_test
            --hold mean=2,max=5,chosen=5,hue=12)
  set_tests_properties(colour_chart PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  # The pumpkin's agreement (issue 11's mean of 3 over its pigment) at the
  # default step rate, at 16 samples rather than the documented 64 (a few
  # minutes of Cycles).
  add_test(NAME colour_pumpkin
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/colour-chart.py --pumpkin --check
            --cli $<TARGET_FILE:pencilvox> --blender ${PROJECT_SOURCE_DIR}/.venvs/bpy-4.5/bin/python
            --samples 16 --work ${PROJECT_BINARY_DIR}/colour_pumpkin_test)
  set_tests_properties(colour_pumpkin PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  # The figure gallery's script (scripts/make-figures.py, docs/FIGURES.md) in
  # its --quick smoke run, so that it cannot rot: every figure's canvas drawn
  # on a sheet 16 times smaller, previewed and rendered by Cycles in bpy 4.5
  # at 64 px and 2 samples, and every fact it prints present (about a minute).
  add_test(NAME make_figures_quick
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/make-figures.py --quick
            --cli $<TARGET_FILE:pencilvox> --module-dir $<TARGET_FILE_DIR:_pencilvox>
            --blender ${PROJECT_SOURCE_DIR}/.venvs/bpy-4.5/bin/python --work ${PROJECT_BINARY_DIR}/figures_quick_test)
  set_tests_properties(make_figures_quick PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  # The same Blender tests in each Blender that PyPI ships as a Python module
  # (scripts/blenders/bpy-X.txt, installed into .venvs/bpy-X by
  # scripts/setup-blenders.sh), in background mode: blender_tests_bpy-4.5 ...
  # A missing environment skips (77) with the reason (scripts/run-in-bpy.sh).
  file(GLOB PENCILVOX_BPY_REQUIREMENTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/blenders/bpy-*.txt)
  foreach(requirements ${PENCILVOX_BPY_REQUIREMENTS})
    get_filename_component(bpy_env ${requirements} NAME)
    string(REGEX REPLACE "\\.txt$" "" bpy_env ${bpy_env})
    add_test(NAME blender_tests_${bpy_env}
      COMMAND ${PROJECT_SOURCE_DIR}/scripts/run-in-bpy.sh ${bpy_env}
              ${PROJECT_SOURCE_DIR}/blender_tests/run.py --
              --cli $<TARGET_FILE:pencilvox> --module-dir $<TARGET_FILE_DIR:_pencilvox>)
    set_tests_properties(blender_tests_${bpy_env} PROPERTIES TIMEOUT 1800 SKIP_RETURN_CODE 77)
  endforeach()
endif()
