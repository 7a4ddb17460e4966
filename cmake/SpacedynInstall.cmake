# Install rules and the installed CMake package / pkg-config file (included from the
# top-level CMakeLists.txt after the targets exist):
#   include/spacedyn/...                     headers (and the configured version.hpp)
#   lib/libspacedyn.a (or .so)               the library, exported as spacedyn::spacedyn
#   bin/spacedyn                             the command-line tool
#   share/spacedyn/models/                   model files (rrc7.json)
#   lib/cmake/spacedyn/                      spacedynConfig.cmake, ...ConfigVersion.cmake, ...Targets.cmake
#   lib/pkgconfig/spacedyn.pc                pkg-config file
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SPACEDYN_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/spacedyn")
set(SPACEDYN_INSTALL_MODELSDIR "${CMAKE_INSTALL_DATADIR}/spacedyn/models")

install(TARGETS spacedyn EXPORT spacedynTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libspacedyn/include/spacedyn
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${SPACEDYN_VERSION_HEADER} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spacedyn)
install(TARGETS spacedyn_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(BUILD_SHARED_LIBS)
  set_target_properties(spacedyn_app PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${SPACEDYN_INSTALL_MODELSDIR})

# Packages a consumer's find_package(spacedyn) must find besides Eigen3. A shared library
# resolves its PRIVATE dependencies itself; a static one leaves them to the final link, so
# the export names them as $<LINK_ONLY:Pkg::target> and the config must define those
# targets. They are read from the target's link libraries, so a dependency added later
# (e.g. PRIVATE urdfdom::urdfdom_model or PkgConfig::TINYXML2) is covered without editing
# this file: Pkg::target is taken from find_package(Pkg), PkgConfig::PREFIX from
# pkg_check_modules(PREFIX IMPORTED_TARGET module). Plain library names and paths need nothing.
get_target_property(_spacedyn_type spacedyn TYPE)
if(_spacedyn_type STREQUAL "STATIC_LIBRARY")
  get_target_property(_spacedyn_links spacedyn LINK_LIBRARIES)
else()
  get_target_property(_spacedyn_links spacedyn INTERFACE_LINK_LIBRARIES)
endif()
set(SPACEDYN_CONFIG_DEPENDENCIES "")       # CMake packages
set(SPACEDYN_CONFIG_PKGCONFIG_MODULES "")  # PREFIX module pairs for pkg_check_modules
set(SPACEDYN_PC_REQUIRES "")               # pkg-config modules for spacedyn.pc
foreach(_link IN LISTS _spacedyn_links)
  if(_link MATCHES "^PkgConfig::(.+)$")
    set(_prefix "${CMAKE_MATCH_1}")
    set(_module "${${_prefix}_MODULE_NAME}")
    if(NOT _module)
      message(FATAL_ERROR "spacedyn links ${_link} but ${_prefix}_MODULE_NAME is not set: "
                          "use pkg_check_modules(${_prefix} IMPORTED_TARGET module) with one module")
    endif()
    list(APPEND SPACEDYN_CONFIG_PKGCONFIG_MODULES "${_prefix}" "${_module}")
    list(APPEND SPACEDYN_PC_REQUIRES "${_module}")
  elseif(_link MATCHES "^([A-Za-z0-9_.+-]+)::" AND NOT CMAKE_MATCH_1 STREQUAL "Eigen3")
    set(_package "${CMAKE_MATCH_1}")
    if(NOT DEFINED ${_package}_DIR)
      message(FATAL_ERROR "spacedyn links ${_link}, but no package ${_package} was found by "
                          "find_package(${_package}), so the installed spacedynConfig.cmake could "
                          "not find it for a static libspacedyn: find it by its package name, or "
                          "extend cmake/SpacedynInstall.cmake")
    endif()
    if(NOT _package IN_LIST SPACEDYN_CONFIG_DEPENDENCIES)
      list(APPEND SPACEDYN_CONFIG_DEPENDENCIES "${_package}")
      # pkg-config module names are the lower-case package names (nlohmann_json, urdfdom, tinyxml2).
      string(TOLOWER "${_package}" _module)
      list(APPEND SPACEDYN_PC_REQUIRES "${_module}")
    endif()
  endif()
endforeach()
string(REPLACE ";" " " SPACEDYN_CONFIG_DEPENDENCIES "${SPACEDYN_CONFIG_DEPENDENCIES}")
string(REPLACE ";" " " SPACEDYN_CONFIG_PKGCONFIG_MODULES "${SPACEDYN_CONFIG_PKGCONFIG_MODULES}")
list(REMOVE_DUPLICATES SPACEDYN_PC_REQUIRES)
list(PREPEND SPACEDYN_PC_REQUIRES "")  # a leading ", " after eigen3
string(REPLACE ";" ", " SPACEDYN_PC_REQUIRES "${SPACEDYN_PC_REQUIRES}")

install(EXPORT spacedynTargets NAMESPACE spacedyn:: DESTINATION ${SPACEDYN_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/spacedynConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/spacedynConfig.cmake
                              INSTALL_DESTINATION ${SPACEDYN_INSTALL_CMAKEDIR}
                              PATH_VARS SPACEDYN_INSTALL_MODELSDIR CMAKE_INSTALL_BINDIR)
# 0.x: a minor release may change the API (semantic versioning), so find_package(spacedyn 0.1)
# accepts 0.1.z only. From 1.0 on this becomes SameMajorVersion.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/spacedynConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/spacedynConfig.cmake ${PROJECT_BINARY_DIR}/spacedynConfigVersion.cmake
        DESTINATION ${SPACEDYN_INSTALL_CMAKEDIR})

# The .pc file sits in LIBDIR/pkgconfig; its prefix is found relative to it (${pcfiledir}),
# so the installed tree can be moved (and `cmake --install --prefix DIR` needs no reconfigure).
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  message(FATAL_ERROR "spacedyn.pc needs a relative CMAKE_INSTALL_LIBDIR, got ${CMAKE_INSTALL_LIBDIR}")
endif()
file(RELATIVE_PATH SPACEDYN_PC_PREFIX_FROM_PCFILEDIR "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" SPACEDYN_PC_PREFIX_FROM_PCFILEDIR "${SPACEDYN_PC_PREFIX_FROM_PCFILEDIR}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/spacedyn.pc.in ${PROJECT_BINARY_DIR}/spacedyn.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/spacedyn.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
