# GUI tests (QtTest). They need a display: ctest runs them through xvfb-run when there is none.
find_package(Qt5 REQUIRED COMPONENTS Widgets Test)
find_package(VTK REQUIRED COMPONENTS GUISupportQt)
set(CMAKE_AUTOMOC ON)
add_executable(hoi_workbench_tests workbench_test.cpp)
target_link_libraries(hoi_workbench_tests PRIVATE hoi_workbench_window Qt5::Test ${VTK_LIBRARIES})
target_compile_options(hoi_workbench_tests PRIVATE ${HOI_WARNINGS})
vtk_module_autoinit(TARGETS hoi_workbench_tests MODULES ${VTK_LIBRARIES})
add_dependencies(hoi_workbench_tests HoiSequence)  # the virtual OpenNI2 device of the capture test

set(HOI_GUI_TEST_LAUNCHER ${CMAKE_CURRENT_SOURCE_DIR}/run_with_display.sh)
add_test(NAME workbench_gui COMMAND ${HOI_GUI_TEST_LAUNCHER} $<TARGET_FILE:hoi_workbench_tests>)
# RUN_SERIAL: two xvfb-run at once can race in their clean-up (exit code 5).
set_tests_properties(workbench_gui PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)

# The screenshot command of the executable, end to end.
add_test(NAME workbench_screenshot_command
  COMMAND ${CMAKE_COMMAND}
    -DHOI=$<TARGET_FILE:hoi> -DWORKBENCH=$<TARGET_FILE:hoi-workbench>
    -DLAUNCHER=${HOI_GUI_TEST_LAUNCHER} -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/screenshot_command
    -P ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_command_test.cmake)
set_tests_properties(workbench_screenshot_command PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
