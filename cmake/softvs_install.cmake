# softvs_install.cmake — what `cmake --install` puts under the prefix (included by CMakeLists.txt):
#
#   include/softvs/*.hpp                 the public API (#include <softvs/softvs.hpp>)
#   include/softvs/internal/<folder>/    the implementation headers the public ones include by their
#                                        source-tree paths ("scenes/render.hpp"): an include directory
#                                        of its own, so those paths resolve unchanged
#   lib/libsoftvs_*.a                    the static libraries
#   lib/softvs/libsoftvs_oiio.so         the OpenImageIO module, dlopen'ed by softvs on first need
#   lib/cmake/softvs/                    softvsConfig.cmake, its version file, the exported targets
#                                        (softvs::oiio's in a file of their own) and softvs_add_cli()
#   lib/pkgconfig/softvs.pc, softvs-oiio.pc   the same for pkg-config
#   bin/softvs                           the command line
#   share/softvs/scenes/                 the shipped scenes, their README and JSON Schema
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SOFTVS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/softvs)

function(softvs_install_headers)
  file(GLOB public CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/softvs/*.hpp)
  install(FILES ${public} DESTINATION include/softvs)
  foreach(folder rasterizer vertex_programs scenes)
    file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.hpp)
    install(FILES ${headers} DESTINATION include/softvs/internal/${folder})
  endforeach()
  # Of tools/, only the command line as a function is part of the package (softvs::cli).
  install(FILES ${PROJECT_SOURCE_DIR}/tools/cli_main.hpp DESTINATION include/softvs/internal/tools)
endfunction()

# Every library is exported, softvs_flags included: consumers compile the headers' inline code and
# their own programs, which must get the same determinism (and sanitizer) flags as softvs itself.
function(softvs_install_targets)
  set_target_properties(softvs_library PROPERTIES EXPORT_NAME softvs)
  set_target_properties(softvs_testing PROPERTIES EXPORT_NAME testing)
  set_target_properties(softvs_cli PROPERTIES EXPORT_NAME cli)
  set_target_properties(softvs_scenes PROPERTIES EXPORT_NAME scenes)
  set_target_properties(softvs_programs PROPERTIES EXPORT_NAME programs)
  set_target_properties(softvs_rasterizer PROPERTIES EXPORT_NAME rasterizer)
  set_target_properties(softvs_flags PROPERTIES EXPORT_NAME flags)
  set_target_properties(softvs_oiio_api PROPERTIES EXPORT_NAME oiio)
  # A program linking the installed softvs finds the module in the prefix through its RUNPATH
  # (tools/oiio_loader.hpp); $<INSTALL_PREFIX> is where the package is found, wherever it is moved.
  target_link_options(softvs_scenes INTERFACE
                      "$<INSTALL_INTERFACE:LINKER:-rpath,$<INSTALL_PREFIX>/${SOFTVS_OIIO_MODULE_DIR}>")
  install(TARGETS softvs_library softvs_testing softvs_cli softvs_scenes softvs_programs softvs_rasterizer
                  softvs_flags
          EXPORT softvsTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT softvsTargets NAMESPACE softvs:: DESTINATION ${SOFTVS_CMAKE_DIR})
  # softvs::oiio needs OpenImageIO to be found: its own file, loaded only when it is (softvsConfig).
  install(TARGETS softvs_oiio_api EXPORT softvsOiioTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT softvsOiioTargets NAMESPACE softvs:: DESTINATION ${SOFTVS_CMAKE_DIR})
  install(TARGETS softvs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS softvs_oiio LIBRARY DESTINATION ${SOFTVS_OIIO_MODULE_DIR})
endfunction()

function(softvs_install_config)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/softvsConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/package/softvsConfig.cmake
                                INSTALL_DESTINATION ${SOFTVS_CMAKE_DIR})
  # 0.x: a new minor version may break the API, so only the same minor version is compatible.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/softvsConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/package/softvsConfig.cmake
                ${PROJECT_BINARY_DIR}/package/softvsConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/softvs_add_cli.cmake
          DESTINATION ${SOFTVS_CMAKE_DIR})
endfunction()

# softvs.pc: the flags are softvs_flags' own, read from the target (its build-only warnings
# stripped), so that the two packages cannot disagree; the prefix is found relative to the .pc
# file, because `cmake --install --prefix` chooses it after configure_file has run.
function(softvs_install_pkg_config)
  get_target_property(compile softvs_flags INTERFACE_COMPILE_OPTIONS)
  get_target_property(link softvs_flags INTERFACE_LINK_OPTIONS)
  string(GENEX_STRIP "${compile}" compile)
  string(GENEX_STRIP "${link}" link)
  list(JOIN compile " " SOFTVS_PC_CFLAGS)
  set(SOFTVS_PC_LDFLAGS "")
  if(link)
    list(JOIN link " " SOFTVS_PC_LDFLAGS)
    string(PREPEND SOFTVS_PC_LDFLAGS " ")
  endif()
  set(pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  file(RELATIVE_PATH SOFTVS_PC_PREFIX /prefix/${pc_dir} /prefix)
  string(REGEX REPLACE "/$" "" SOFTVS_PC_PREFIX "${SOFTVS_PC_PREFIX}")
  foreach(pc softvs softvs-oiio)
    configure_file(${PROJECT_SOURCE_DIR}/cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/package/${pc}.pc @ONLY)
    install(FILES ${PROJECT_BINARY_DIR}/package/${pc}.pc DESTINATION ${pc_dir})
  endforeach()
endfunction()

function(softvs_install_scenes)
  file(GLOB scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.json)
  install(FILES ${scenes} ${PROJECT_SOURCE_DIR}/scenes/README.md
          DESTINATION ${CMAKE_INSTALL_DATADIR}/softvs/scenes)
endfunction()

softvs_install_headers()
softvs_install_targets()
softvs_install_config()
softvs_install_pkg_config()
softvs_install_scenes()
