# A user's project: finds the INSTALLED vkc package and links vkc::vkc. Built by `scripts/vkc.sh test`.
cmake_minimum_required(VERSION 3.16)
project(vkc_downstream LANGUAGES CXX)
find_package(vkc 0.1 REQUIRED)
add_executable(vkc_downstream main.cpp)
target_link_libraries(vkc_downstream PRIVATE vkc::vkc)
target_compile_definitions(vkc_downstream PRIVATE VKC_INSTALLED_MODELS_DIR="${vkc_MODELS_DIR}")
