# Every tutorials/NN_name.cpp is a standalone program named tutorial_NN_name.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
# The later tutorials (whole tasks) compile longest: defined first, make starts them first.
set(build_order ${sources})
list(REVERSE build_order)
foreach(source IN LISTS build_order)
  get_filename_component(stem ${source} NAME_WE)
  add_executable(tutorial_${stem} ${source})
  target_link_libraries(tutorial_${stem} PRIVATE vkc::vkc vkc_dev_flags)
endforeach()

# Each tutorial also runs as a test, writing into the build tree.
if(VKC_BUILD_TESTS)
  foreach(source IN LISTS sources)
    get_filename_component(stem ${source} NAME_WE)
    add_test(NAME tutorial_${stem}
             COMMAND tutorial_${stem} ${CMAKE_CURRENT_BINARY_DIR}/output/${stem})
  endforeach()
endif()
