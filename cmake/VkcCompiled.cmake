# The compiled mode of vkc's own builds (option VKC_COMPILED): the tests, tutorials and tools compile against a
# generated copy of the headers in which the non-template inline functions are declarations only, and link the
# static library vkc_compiled, which defines each of them once (cmake/vkc_split_headers.py explains the split).
# The library stays header-only: nothing here is installed or exported, users include include/vkc. The header-only
# form is still compiled by the benchmarks, the fuzzers and the downstream find_package(vkc) project.
#
# Sets VKC_CLIENT_TARGET: the target the project's own programs link (vkc_compiled, or vkc::vkc when off).
option(VKC_COMPILED "Build vkc's own tests, tutorials and tools against the library compiled once (faster builds)" OFF)
set(VKC_COMPILED_GROUPS 4 CACHE STRING "Translation units of the compiled mode's library (compiled in parallel)")

if(NOT VKC_COMPILED)
  set(VKC_CLIENT_TARGET vkc::vkc)
  return()
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_vkc_split ${CMAKE_CURRENT_LIST_DIR}/vkc_split_headers.py)
set(_vkc_gen ${CMAKE_CURRENT_BINARY_DIR}/compiled)
set(_vkc_include ${PROJECT_SOURCE_DIR}/include)
file(GLOB_RECURSE _vkc_headers CONFIGURE_DEPENDS ${_vkc_include}/vkc/*.hpp)
execute_process(
  COMMAND ${Python3_EXECUTABLE} ${_vkc_split} ${_vkc_include} ${_vkc_gen} ${VKC_COMPILED_GROUPS} --list
  OUTPUT_VARIABLE _vkc_generated OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _vkc_rc)
if(NOT _vkc_rc EQUAL 0)
  message(FATAL_ERROR "VKC_COMPILED: ${_vkc_split} --list failed (exit ${_vkc_rc})")
endif()
string(REPLACE "\n" ";" _vkc_generated "${_vkc_generated}")
set(_vkc_sources ${_vkc_generated})
list(FILTER _vkc_sources INCLUDE REGEX "\\.cpp$")

# Regenerated when a header or the script changes; files whose content is unchanged keep their time stamps, so an
# edit recompiles only what includes the edited header.
add_custom_command(
  OUTPUT ${_vkc_gen}/stamp
  BYPRODUCTS ${_vkc_generated}
  COMMAND ${Python3_EXECUTABLE} ${_vkc_split} ${_vkc_include} ${_vkc_gen} ${VKC_COMPILED_GROUPS}
  COMMAND ${CMAKE_COMMAND} -E touch ${_vkc_gen}/stamp
  DEPENDS ${_vkc_headers} ${_vkc_split}
  COMMENT "vkc compiled mode: splitting the headers into declarations and ${VKC_COMPILED_GROUPS} definition units"
  VERBATIM)
add_custom_target(vkc_split_headers DEPENDS ${_vkc_gen}/stamp)

add_library(vkc_compiled STATIC ${_vkc_sources})
add_dependencies(vkc_compiled vkc_split_headers)
target_compile_features(vkc_compiled PUBLIC cxx_std_17)
target_include_directories(vkc_compiled PUBLIC ${_vkc_gen}/include)
target_link_libraries(vkc_compiled PUBLIC Eigen3::Eigen fcl urdfdom::urdfdom_model nlohmann_json::nlohmann_json
                      PRIVATE vkc_dev_flags)
set(VKC_CLIENT_TARGET vkc_compiled)
