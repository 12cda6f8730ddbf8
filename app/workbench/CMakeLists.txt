find_package(Qt5 REQUIRED COMPONENTS Widgets)
find_package(VTK REQUIRED COMPONENTS GUISupportQt)
set(CMAKE_AUTOMOC ON)
# The window as a library, so that the GUI tests drive the same code as the executable.
add_library(hoi_workbench_window
  main_window.cpp main_window.h
  capture_controller.cpp capture_controller.h
  export_controller.cpp export_controller.h
  file_controller.cpp file_controller.h
  label_menu_controller.cpp label_menu_controller.h
  view_menu_controller.cpp view_menu_controller.h
  error_reporter.cpp error_reporter.h)
target_include_directories(hoi_workbench_window PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(hoi_workbench_window PUBLIC hoi_widgets Qt5::Widgets)
target_compile_options(hoi_workbench_window PRIVATE ${HOI_WARNINGS})

add_executable(hoi-workbench main.cpp)
target_link_libraries(hoi-workbench PRIVATE hoi_workbench_window ${VTK_LIBRARIES})
target_compile_options(hoi-workbench PRIVATE ${HOI_WARNINGS})
vtk_module_autoinit(TARGETS hoi-workbench MODULES ${VTK_LIBRARIES})
