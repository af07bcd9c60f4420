# One test executable per module: tests/<module>/*.cpp -> test_<module>.
# Catch2's main is compiled once and shared, because header-only templates compile slowly.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(vkc_catch_main OBJECT catch_main.cpp)
target_link_libraries(vkc_catch_main PUBLIC Catch2::Catch2 vkc_dev_flags)
# Catch2's runner (its command line, reporters, test registry) is not what the tests measure, and its code is large:
# unoptimized, it compiles in 8 s of CPU under clang's sanitizers instead of 30 s at -O1, and in 11 s instead of 15 s
# with g++ at -O2. The test cases themselves keep the build's optimization.
target_compile_options(vkc_catch_main PRIVATE -O0)

include(${PROJECT_SOURCE_DIR}/cmake/VkcKdl.cmake)

# Test cases tagged [slow] repeat, on many starts, what other cases check once, or are single long plans (10 s and more
# under the sanitizers) whose code paths other cases reach; the sanitizer pass (about 15x slower) skips them, the
# Release pass runs everything.
if(VKC_SANITIZE)
  set(VKC_TEST_FILTER "~[slow]")
endif()

# With clang, the test executables share one precompiled header holding Catch2 and the whole library, its templates
# instantiated once (-fpch-instantiate-templates, added by CMake for clang): each module then compiles 15-20% faster
# under the sanitizers. g++'s precompiled headers were measured to save nothing here (its cost is instantiation).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(VKC_TEST_PCH_DEFAULT ON)
else()
  set(VKC_TEST_PCH_DEFAULT OFF)
endif()
option(VKC_TEST_PCH "Test executables share a precompiled header of Catch2 and vkc (useful with clang)"
       ${VKC_TEST_PCH_DEFAULT})
if(VKC_TEST_PCH)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/vkc_test_pch.cpp "// holds the tests' precompiled header\n")
  add_library(vkc_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/vkc_test_pch.cpp)
  target_link_libraries(vkc_test_pch PRIVATE ${VKC_CLIENT_TARGET} vkc_dev_flags Catch2::Catch2)
  target_compile_definitions(vkc_test_pch PRIVATE VKC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_precompile_headers(vkc_test_pch PRIVATE <catch2/catch.hpp> <vkc/vkc.hpp>)
endif()

# Extra compile options of the test executables only. The scripts' Release pass gives -O1: the test modules then
# compile about 18 % faster than at the build type's -O2 (test_optim's unity TU: 35.8 -> 29.5 s of CPU, g++ 12),
# while the tutorials and the demo keep -O2; the sanitizer pass is -O1 as well.
set(VKC_TEST_COMPILE_OPTIONS "" CACHE STRING "Extra compile options of the test executables (e.g. -O1)")

# Test modules compiled unoptimized (-O0), for a build where compiling costs more than running: the sanitizer pass
# gives the modules whose cases run in seconds there, whose compile time then halves (test_models under clang's ASan +
# UBSan: 122 s of CPU at -O1 with the precompiled header, 62 s at -O0 without it, its run 3 s -> 12 s). They do not
# use the shared precompiled header, which is compiled at the build's optimization level (clang refuses a header
# built with a different __OPTIMIZE__).
set(VKC_TEST_O0_MODULES "" CACHE STRING "Test modules (e.g. models;graph) compiled at -O0, without the precompiled header")

set(VKC_TEST_TMPDIR ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${VKC_TEST_TMPDIR})

# Longest to compile first (the sanitizer pass's clang units: planning, optim and kinematics are the three largest, then
# models and collision): make starts targets in this order, so the big translation units do not end the build alone
# on one core. With -j2 make gives a freed job slot to the first target in this list that can start; in the sanitizer
# pass the -O0 modules (no precompiled header) take the slots until the header is built, so the order among the
# modules that share the header decides what ends the build. CTest runs the entries in this order too (the long
# sanitized planning, optim and collision files first).
set(VKC_TEST_MODULES planning optim kinematics models collision search graph model core io)
foreach(module IN LISTS VKC_TEST_MODULES)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(test_${module} ${sources} $<TARGET_OBJECTS:vkc_catch_main>)
  # One translation unit per module (a unity build): the header-only library is parsed, and its inline
  # functions compiled, once per test executable instead of once per test file.
  set_target_properties(test_${module} PROPERTIES UNITY_BUILD ${VKC_UNITY_TESTS} UNITY_BUILD_MODE BATCH
                                                  UNITY_BUILD_BATCH_SIZE 0)
  target_link_libraries(test_${module} PRIVATE ${VKC_CLIENT_TARGET} vkc_dev_flags Catch2::Catch2)
  target_compile_options(test_${module} PRIVATE ${VKC_TEST_COMPILE_OPTIONS})
  target_compile_definitions(test_${module} PRIVATE VKC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(module IN_LIST VKC_TEST_O0_MODULES)
    target_compile_options(test_${module} PRIVATE -O0)
  elseif(VKC_TEST_PCH)
    target_precompile_headers(test_${module} REUSE_FROM vkc_test_pch)
  endif()
  # One CTest entry per test file (Catch2 tags each case with its file name), so that `ctest -j` spreads a module's
  # long files over the cores; --warn NoTests fails an entry that matches no test case. (catch_discover_tests would
  # run every binary at build time.)
  foreach(source IN LISTS sources)
    get_filename_component(stem ${source} NAME_WE)
    add_test(NAME ${module}/${stem}
             COMMAND test_${module} "[#${stem}]${VKC_TEST_FILTER}" --filenames-as-tags --warn NoTests --order decl)
    # The temporary files of the tests (test_acm, test_trials, test_models_directory use fixed names) in this build
    # folder: two build trees' tests (the Release and the sanitizer pass) never share them.
    set_tests_properties(${module}/${stem} PROPERTIES ENVIRONMENT "TMPDIR=${VKC_TEST_TMPDIR}")
  endforeach()
endforeach()

# KDL is a test oracle only (FK and Jacobians).
if(TARGET test_kinematics)
  if(NOT VKC_KDL_FOUND)
    message(FATAL_ERROR "The kinematics tests need KDL as an oracle: install liborocos-kdl-dev libkdl-parser-dev")
  endif()
  target_link_libraries(test_kinematics PRIVATE vkc_kdl_oracle)
endif()
