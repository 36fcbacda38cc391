# SPDX-License-Identifier: GPL-3.0-or-later
# `ninja addon_zip` packs the add-on with the native module for Blender's
# Install button (Edit > Preferences > Add-ons > Install).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(TARGET _pencilvox)
  set(PENCILVOX_ADDON_ZIP ${PROJECT_BINARY_DIR}/pencilvox-addon.zip)
  file(GLOB_RECURSE PENCILVOX_ADDON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pencilvox/*.py
       ${PROJECT_SOURCE_DIR}/data/*.json)
  add_custom_command(
    OUTPUT ${PENCILVOX_ADDON_ZIP}
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_addon_zip.py
            --addon ${CMAKE_CURRENT_SOURCE_DIR}/pencilvox --module $<TARGET_FILE:_pencilvox> -o ${PENCILVOX_ADDON_ZIP}
    DEPENDS _pencilvox ${PENCILVOX_ADDON_SOURCES} ${PROJECT_SOURCE_DIR}/scripts/make_addon_zip.py
    COMMENT "Packing the Blender add-on")
  add_custom_target(addon_zip ALL DEPENDS ${PENCILVOX_ADDON_ZIP})
endif()

# `ninja extension_zip`: the Blender 4.2+ extension with the module as a
# bundled wheel, build/pencilvox-extension.zip (scripts/build-extension.sh,
# which scripts/build.sh runs after this build; not part of ALL). Not defined
# inside the wheel's own configure (SKBUILD).
if(TARGET _pencilvox AND NOT SKBUILD)
  add_custom_target(extension_zip
    COMMAND ${CMAKE_COMMAND} -E env PENCILVOX_EXTENSION_ZIP=${PROJECT_BINARY_DIR}/pencilvox-extension.zip
            bash ${PROJECT_SOURCE_DIR}/scripts/build-extension.sh
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL
    COMMENT "Building the Blender extension (wheel in build/wheel, zip)")
endif()
