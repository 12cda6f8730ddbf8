add_executable(hoi
  cli/main.cpp
  cli/command_info.cpp
  cli/command_synth.cpp
  cli/command_run.cpp
  cli/command_eval.cpp
  cli/command_params.cpp
  cli/command_labels.cpp
  cli/command_bench.cpp
  cli/command_calibrate_hand.cpp
  cli/command_learn_pose_prior.cpp
)
target_include_directories(hoi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hoi PRIVATE hoi_sim hoi_core CLI11::CLI11 fmt::fmt)
target_compile_options(hoi PRIVATE ${HOI_WARNINGS})

if(HOI_BUILD_GUI)
  add_subdirectory(workbench)
endif()
