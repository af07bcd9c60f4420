cmake_minimum_required(VERSION 3.16)
project(vkc VERSION 0.1.0
        DESCRIPTION "Virtual Kinematic Chain planning for coordinated mobile manipulation (header-only)"
        LANGUAGES CXX)

# Tests, tutorials, benchmarks and docs are on by default only when vkc is the top-level project.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(VKC_TOP_LEVEL ON)
else()
  set(VKC_TOP_LEVEL OFF)
endif()
option(VKC_BUILD_TESTS "Build the Catch2 test suite" ${VKC_TOP_LEVEL})
option(VKC_BUILD_TUTORIALS "Build the tutorials" ${VKC_TOP_LEVEL})
option(VKC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${VKC_TOP_LEVEL})
option(VKC_BUILD_DOCS "Add the 'docs' target (Doxygen, warnings are errors)" ${VKC_TOP_LEVEL})
option(VKC_BUILD_TOOLS "Build the command-line programs (vkc_plan)" ${VKC_TOP_LEVEL})
option(VKC_UNITY_TESTS "Compile each test executable as one translation unit (faster clean builds; scripts/vkc.sh sets it)" OFF)
option(VKC_SANITIZE "Build tests/tutorials with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(VKC_WERROR "Warnings are errors in everything vkc builds itself (tests, tutorials, benchmarks)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)  # scene files (vkc/scenes/scene_file.hpp)

include(GNUInstallDirs)

add_library(vkc INTERFACE)
add_library(vkc::vkc ALIAS vkc)
target_compile_features(vkc INTERFACE cxx_std_17)
target_include_directories(vkc INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vkc INTERFACE Eigen3::Eigen fcl urdfdom::urdfdom_model nlohmann_json::nlohmann_json)

# Where the shipped robot/object/scene models live, for tutorials and tests in the build tree.
set(VKC_SOURCE_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")

# ---------------------------------------------------------------- install + package config
include(CMakePackageConfigHelpers)
install(DIRECTORY include/vkc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vkc/models)
# The replay page's template (three.js and its licence inlined; made by `npm ci && npm run build` in tools/replay,
# which scripts/vkc.sh runs): vkc::writeReplayHtml() of an installed vkc finds it in share/vkc/replay. Skipped if not
# built: the glTF export itself needs nothing from npm.
install(FILES tools/replay/build/replay_template.html DESTINATION ${CMAKE_INSTALL_DATADIR}/vkc/replay OPTIONAL)
install(TARGETS vkc EXPORT vkcTargets)
install(EXPORT vkcTargets NAMESPACE vkc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkc)
configure_package_config_file(cmake/vkcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vkcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkc
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vkcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vkcConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/vkcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkc)

# ---------------------------------------------------------------- developer targets
# Flags shared by everything vkc builds itself (never imposed on users of vkc::vkc).
add_library(vkc_dev_flags INTERFACE)
target_compile_options(vkc_dev_flags INTERFACE -Wall -Wextra -Wpedantic)
if(VKC_WERROR)
  target_compile_options(vkc_dev_flags INTERFACE -Werror)
endif()
target_compile_definitions(vkc_dev_flags INTERFACE VKC_MODELS_DIR="${VKC_SOURCE_MODELS_DIR}")
if(VKC_SANITIZE)
  target_compile_options(vkc_dev_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(vkc_dev_flags INTERFACE -fsanitize=address,undefined)
endif()

# VKC_COMPILED: the project's own programs against the library compiled once (VKC_CLIENT_TARGET).
include(cmake/VkcCompiled.cmake)

if(VKC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VKC_BUILD_TUTORIALS)
  add_subdirectory(tutorials)
endif()
if(VKC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(VKC_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(VKC_BUILD_DOCS)
  find_package(Doxygen REQUIRED dot)
  # Formulas render offline with Debian's MathJax 2.7 (libjs-mathjax): the parts the pages use (TeX input, HTML-CSS
  # output, the TeX fonts in woff; about 2 MB) are copied into html/mathjax, so the pages need no network and can be
  # moved anywhere. scripts/check_docs.sh checks the rendering in headless Chromium.
  find_path(VKC_MATHJAX_DIR MathJax.js PATHS /usr/share/javascript/mathjax NO_DEFAULT_PATH
            DOC "MathJax 2.7 folder (Debian: libjs-mathjax)")
  set(_vkc_html ${CMAKE_CURRENT_BINARY_DIR}/docs/html)
  if(NOT VKC_MATHJAX_DIR)
    # Only the docs need MathJax: configuring and building everything else still works without it.
    add_custom_target(docs
      COMMAND ${CMAKE_COMMAND} -E echo
              "docs: MathJax 2.7 not found (install Debian's libjs-mathjax, or set VKC_MATHJAX_DIR), so no docs"
      COMMAND ${CMAKE_COMMAND} -E false
      VERBATIM)
  else()
    set(_mj ${VKC_MATHJAX_DIR})
    set(_mj_out ${VKC_MATHJAX_DIR}/jax/output/HTML-CSS)
    set(_to ${_vkc_html}/mathjax)
    add_custom_target(docs
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/docs
      COMMAND ${CMAKE_COMMAND} -E env VKC_DOCS_OUT=${CMAKE_CURRENT_BINARY_DIR}/docs
              ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/Doxyfile
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${_to}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_to}/jax/output/HTML-CSS
      COMMAND ${CMAKE_COMMAND} -E copy ${_mj}/MathJax.js ${_to}/
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${_mj}/extensions ${_to}/extensions
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${_mj}/jax/input/TeX ${_to}/jax/input/TeX
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${_mj}/jax/element ${_to}/jax/element
      COMMAND ${CMAKE_COMMAND} -E copy ${_mj_out}/config.js ${_mj_out}/jax.js ${_mj_out}/imageFonts.js
              ${_to}/jax/output/HTML-CSS/
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${_mj_out}/autoload ${_to}/jax/output/HTML-CSS/autoload
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${_mj_out}/fonts/TeX ${_to}/jax/output/HTML-CSS/fonts/TeX
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${_mj}/fonts/HTML-CSS/TeX/woff ${_to}/fonts/HTML-CSS/TeX/woff
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${_mj}/localization/en ${_to}/localization/en
      # the pages' pictures (docs/images: replay screenshots, the experiments' figures), at the paths the pages
      # link them by: docs/*.md as images/..., README.md as docs/images/...
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/docs/images ${_vkc_html}/images
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/docs/images ${_vkc_html}/docs/images
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
      COMMENT "Doxygen API docs (warnings fail the build) -> ${_vkc_html}"
      VERBATIM)
  endif()
endif()
