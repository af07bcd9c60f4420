# Every tutorials/NN_name.cpp is a standalone program named tutorial_NN_name.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
# The later tutorials (whole tasks) compile longest: defined first, make starts them first.
set(build_order ${sources})
list(REVERSE build_order)
foreach(source IN LISTS build_order)
  get_filename_component(stem ${source} NAME_WE)
  add_executable(tutorial_${stem} ${source})
  target_link_libraries(tutorial_${stem} PRIVATE ${VKC_CLIENT_TARGET} vkc_dev_flags)
endforeach()

# Each tutorial also runs as a test, writing into the build tree.
if(VKC_BUILD_TESTS)
  # The experiment tutorials (Sec. IV-B, IV-C, IV-D) start their trials over in CTest (--fresh: a CSV of an earlier
  # run would otherwise be resumed), and their figures are drawn from what they wrote (scripts/figures.py, matplotlib
  # from Debian's python3-matplotlib).
  set(experiments 06_vkc_vs_baselines 07_initialization 08_household)
  foreach(source IN LISTS sources)
    get_filename_component(stem ${source} NAME_WE)
    set(extra "")
    if(stem IN_LIST experiments)
      set(extra --fresh)
    endif()
    add_test(NAME tutorial_${stem}
             COMMAND tutorial_${stem} ${CMAKE_CURRENT_BINARY_DIR}/output/${stem} ${extra})
    if(stem IN_LIST experiments)
      set_tests_properties(tutorial_${stem} PROPERTIES FIXTURES_SETUP experiment_${stem})
    endif()
  endforeach()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/output)
  add_test(NAME tutorial_figures
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/figures.py --ivb ${out}/07_initialization
                   --ivc ${out}/06_vkc_vs_baselines --ivd ${out}/08_household)
  set_tests_properties(tutorial_figures PROPERTIES FIXTURES_REQUIRED
                       "experiment_06_vkc_vs_baselines;experiment_07_initialization;experiment_08_household")
endif()
