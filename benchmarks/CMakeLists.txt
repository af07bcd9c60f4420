# Every benchmarks/bench_<module>.cpp is a Google Benchmark program.
find_package(benchmark REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/VkcKdl.cmake)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source IN LISTS sources)
  get_filename_component(stem ${source} NAME_WE)
  add_executable(${stem} ${source})
  target_link_libraries(${stem} PRIVATE vkc::vkc vkc_dev_flags benchmark::benchmark)
  target_compile_options(${stem} PRIVATE -march=native)
endforeach()
# KDL is the speed reference for the kinematics benchmark. The prebuilt KDL was compiled without
# -march=native; with AVX Eigen would align its fixed-size members to 32 bytes and disagree with
# KDL's objects, so this one program pins Eigen's alignment to 16 bytes. Users never pay for this.
if(TARGET bench_kinematics)
  if(NOT VKC_KDL_FOUND)
    message(FATAL_ERROR "bench_kinematics needs KDL as the speed reference: install liborocos-kdl-dev libkdl-parser-dev")
  endif()
  target_link_libraries(bench_kinematics PRIVATE vkc_kdl_oracle)
  target_compile_definitions(bench_kinematics PRIVATE EIGEN_MAX_ALIGN_BYTES=16)
endif()
