# libFuzzer targets for vkc's input parsers (issue #16). A standalone project, configured apart from the main build
# because it needs clang:
#   CC=clang CXX=clang++ cmake -S tests/fuzz -B build/fuzz && cmake --build build/fuzz
# scripts/fuzz.sh does this, builds the seed corpora from the shipped models and runs every target.
cmake_minimum_required(VERSION 3.16)
project(vkc_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The fuzz targets need clang++ (libFuzzer): configure with CXX=clang++")
endif()
# No build type by default: the flags below set -O1 -g, and without NDEBUG Eigen's assertions stay on.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)

set(VKC_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1
    -fno-omit-frame-pointer)
foreach(target fuzz_urdf fuzz_stl fuzz_scene)
  add_executable(${target} ${target}.cpp)
  target_compile_features(${target} PRIVATE cxx_std_17)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
  target_link_libraries(${target} PRIVATE Eigen3::Eigen fcl urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE VKC_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../models")
  target_compile_options(${target} PRIVATE ${VKC_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
