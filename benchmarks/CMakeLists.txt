# Every benchmarks/bench_<module>.cpp is a Google Benchmark program, built with -march=native.
#
# The prebuilt Debian libraries whose ABI holds Eigen fixed-size members (libfcl: transforms inside
# CollisionObject, DistanceResult, ...; liborocos-kdl) were compiled for plain x86-64. With AVX, Eigen would
# align those members to 32 bytes and disagree with the libraries about the objects' layout (a probe crashed),
# so these programs pin Eigen's alignment to 16 bytes. Users who build without -march=native need nothing.
find_package(benchmark REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/VkcKdl.cmake)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source IN LISTS sources)
  get_filename_component(stem ${source} NAME_WE)
  add_executable(${stem} ${source})
  target_link_libraries(${stem} PRIVATE vkc::vkc vkc_dev_flags benchmark::benchmark)
  target_compile_options(${stem} PRIVATE -march=native)
  target_compile_definitions(${stem} PRIVATE EIGEN_MAX_ALIGN_BYTES=16)
  # g++ 12 with AVX-512 warns of '__Y' (maybe) used uninitialized inside its own avx512fintrin.h, inlined from Eigen's
  # packet max: a false positive of the compiler's headers, not of vkc's code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${stem} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
endforeach()
# KDL is the speed reference of the kinematics benchmark.
if(TARGET bench_kinematics)
  if(NOT VKC_KDL_FOUND)
    message(FATAL_ERROR "bench_kinematics needs KDL as the speed reference: install liborocos-kdl-dev libkdl-parser-dev")
  endif()
  target_link_libraries(bench_kinematics PRIVATE vkc_kdl_oracle)
endif()
