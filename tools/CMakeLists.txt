# Command-line programs installed with vkc.

# vkc_plan SCENE.json TASK OUTDIR: plan a task of a scene file, write CSV and SVG (docs/vkc_plan.md).
add_executable(vkc_plan vkc_plan.cpp)
target_link_libraries(vkc_plan PRIVATE ${VKC_CLIENT_TARGET} vkc_dev_flags)
# Its own install component ("tools"), so that the header-only library (component "Unspecified") can be installed
# before the program is built: `cmake --install BUILD --component Unspecified` (the downstream check does that).
install(TARGETS vkc_plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)

if(VKC_BUILD_TESTS)
  # The door task end to end, then bad input (exit status 2 and the message); each runs in its own fresh folder.
  set(_scenes ${VKC_SOURCE_MODELS_DIR}/scenes)
  set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_vkc_plan.sh)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/test_output)
  add_test(NAME vkc_plan_door
           COMMAND bash ${_check} door $<TARGET_FILE:vkc_plan> ${_scenes}/door_room.json ${_out}/door)
  add_test(NAME vkc_plan_unknown_task
           COMMAND bash ${_check} unknown_task $<TARGET_FILE:vkc_plan> ${_scenes}/door_room.json ${_out}/unknown_task)
  add_test(NAME vkc_plan_missing_file
           COMMAND bash ${_check} missing_file $<TARGET_FILE:vkc_plan> ${_scenes}/no_such_scene.json
                   ${_out}/missing_file)
  add_test(NAME vkc_plan_bad_scene
           COMMAND bash ${_check} bad_scene $<TARGET_FILE:vkc_plan> ${_scenes}/door_room.json ${_out}/bad_scene)
  add_test(NAME vkc_plan_bad_start
           COMMAND bash ${_check} bad_start $<TARGET_FILE:vkc_plan> ${_scenes}/door_room.json ${_out}/bad_start)
endif()

# vkc_qp_bench DIR|--generated: the QP solver on a folder of QPS files (e.g. the Maros-Meszaros set) or on the
# generated hard families, judged by the qpbenchmark rules (docs/qp_solver.md). Not installed and not part of `all`
# (the test command does not build it): `cmake --build BUILD --target vkc_qp_bench`.
add_executable(vkc_qp_bench EXCLUDE_FROM_ALL vkc_qp_bench.cpp)
target_link_libraries(vkc_qp_bench PRIVATE ${VKC_CLIENT_TARGET} vkc_dev_flags)
