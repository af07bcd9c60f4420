# KDL as a test and benchmark oracle only. kdl_parser's own CMake config drags in ROS 2's ament machinery
# (and a Python module), so find the two libraries directly; creates the imported target vkc_kdl_oracle.
if(TARGET vkc_kdl_oracle)
  return()
endif()
find_path(VKC_KDL_INCLUDE_DIR kdl/chain.hpp)
find_path(VKC_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_library(VKC_KDL_LIBRARY orocos-kdl)
find_library(VKC_KDL_PARSER_LIBRARY kdl_parser)
if(VKC_KDL_INCLUDE_DIR AND VKC_KDL_PARSER_INCLUDE_DIR AND VKC_KDL_LIBRARY AND VKC_KDL_PARSER_LIBRARY)
  add_library(vkc_kdl_oracle INTERFACE IMPORTED)
  set_target_properties(vkc_kdl_oracle PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${VKC_KDL_INCLUDE_DIR};${VKC_KDL_PARSER_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${VKC_KDL_PARSER_LIBRARY};${VKC_KDL_LIBRARY}")
  set(VKC_KDL_FOUND TRUE)
else()
  set(VKC_KDL_FOUND FALSE)
endif()
