# hoi_widgets: Qt + VTK views of a Session. Views render and emit user intents; they compute
# nothing of the method (that lives in hoi_core).
find_package(Qt5 REQUIRED COMPONENTS Widgets PrintSupport)
find_package(QCustomPlot REQUIRED)
find_package(VTK REQUIRED COMPONENTS
  GUISupportQt RenderingOpenGL2 RenderingCore RenderingAnnotation InteractionStyle
  CommonCore CommonDataModel FiltersCore FiltersSources)

set(CMAKE_AUTOMOC ON)
add_library(hoi_widgets
  session.cpp
  sequence_truth.cpp
  sequence_labels.cpp
  background_run.cpp
  contact_choice_text.cpp
  frame_prefetcher.cpp
  image_conversion.cpp
  image_markers.cpp
  image_view.cpp
  inspector_text.cpp
  labeling_controller.cpp
  live_capture.cpp
  loaded_runs.cpp
  evaluation_panel.cpp
  finger_palette.cpp
  physics_overlay.cpp
  tuning_panel.cpp
  plots_panel.cpp
  point_cloud_view.cpp
  view_layers.cpp
  timeline_widget.cpp
  tuning.cpp
)
target_include_directories(hoi_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(hoi_widgets PUBLIC hoi_core Qt5::Widgets PRIVATE ${VTK_LIBRARIES} QCustomPlot::QCustomPlot)
target_compile_options(hoi_widgets PRIVATE ${HOI_WARNINGS})
vtk_module_autoinit(TARGETS hoi_widgets MODULES ${VTK_LIBRARIES})
