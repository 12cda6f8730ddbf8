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
  cli/command_convert.cpp
)
target_include_directories(hoi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hoi PRIVATE hoi_sim hoi_core CLI11::CLI11 fmt::fmt)
target_compile_options(hoi PRIVATE ${HOI_WARNINGS})

# The virtual OpenNI2 device: a sequence folder served as a depth and colour camera (the driver
# OpenNI2 loads from build/openni2/OpenNI2/Drivers, see the top CMakeLists.txt).
add_library(HoiSequence MODULE openni_driver/sequence_device_driver.cpp)
target_include_directories(HoiSequence SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIRS})
target_link_libraries(HoiSequence PRIVATE hoi_io)
target_compile_options(HoiSequence PRIVATE ${HOI_WARNINGS})
set_target_properties(HoiSequence PROPERTIES PREFIX "lib" SUFFIX ".so.0"
                      LIBRARY_OUTPUT_DIRECTORY ${HOI_OPENNI2_DRIVERS_DIR})
add_dependencies(hoi HoiSequence)

if(HOI_BUILD_GUI)
  add_subdirectory(workbench)
endif()
