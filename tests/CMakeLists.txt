find_package(GTest REQUIRED)
include(GoogleTest)

# Core tests: mirror core/. Labelled "core" so the sanitizer build can run exactly these.
add_executable(hoi_core_tests
  core/test_support.cpp
  core/module_graph_test.cpp
  fuzz/fuzzed_readers.cpp
  fuzz/fuzz_regressions_test.cpp
  core/geometry/camera_test.cpp
  core/geometry/rigid_transform_test.cpp
  core/geometry/mesh_files_test.cpp
  core/io/sequence_folder_test.cpp
  core/io/sequence_info_test.cpp
  core/io/openni_source_test.cpp
  core/io/ground_truth_test.cpp
  core/base/json_io_test.cpp
  core/eval/fingertip_labels_test.cpp
  core/eval/label_editor_test.cpp
  core/eval/coco_keypoints_test.cpp
  core/eval/metrics_test.cpp
  core/eval/physical_metrics_test.cpp
  core/eval/metric_plots_test.cpp
  core/eval/frame_events_test.cpp
  core/hand/hand_model_test.cpp
  core/object/object_shape_test.cpp
  core/object/triangle_mesh_distance_test.cpp
  core/object/distance_grid_test.cpp
  core/object/deformation_graph_test.cpp
  core/tracking/depth_preprocessing_test.cpp
  core/tracking/model_segmentation_test.cpp
  core/tracking/tracking_scene.cpp
  core/tracking/hand_object_segmentation_test.cpp
  core/tracking/object_icp_test.cpp
  core/tracking/hand_icp_test.cpp
  core/tracking/hand_detection_test.cpp
  core/tracking/hand_calibration_test.cpp
  core/tracking/hand_pose_prior_test.cpp
  core/tracking/kinematic_tracker_test.cpp
  core/object/tsdf_volume_test.cpp
  core/synth/primitive_scene_test.cpp
  core/synth/scenario_writer_test.cpp
  core/synth/scenario_test.cpp
  core/physics/contact_optimizer_test.cpp
  core/physics/contact_status_test.cpp
  core/physics/nonnegative_quadratic_test.cpp
  core/physics/slide_prevention_test.cpp
  core/physics/tip_ik_test.cpp
  core/pipeline/pipeline_test.cpp
  core/pipeline/run_checkpoint_test.cpp
  core/synth/mesh_renderer_test.cpp
  core/synth/ijcv16_import_test.cpp
  core/synth/sphere_mesh_fit_test.cpp
  core/sim/interaction_simulation_test.cpp
  core/sim/object_primitives_test.cpp
  core/sim/benchmark_split_test.cpp
  core/sim/object_deformation_test.cpp
  core/sim/skinned_hand_test.cpp
  core/sim/benchmark_evaluation_test.cpp
  core/synth/sensor_noise_test.cpp
)
target_include_directories(hoi_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Reference data beside the project (absent in a plain clone: the tests that need it skip).
get_filename_component(HOI_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
target_compile_definitions(hoi_core_tests PRIVATE HOI_SHARED_DATA_DIR="${HOI_SHARED_DATA_DIR}"
  HOI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HOI_MODULE_GRAPH_FILE="${HOI_CORE_MODULE_GRAPH_FILE}")
target_link_libraries(hoi_core_tests PRIVATE hoi_sim hoi_core GTest::gtest GTest::gtest_main)
target_compile_options(hoi_core_tests PRIVATE ${HOI_WARNINGS})
# The virtual OpenNI2 device the OpenNI tests play from (app/openni_driver); OpenNI2 itself for the
# recording made from its DummyDevice.
add_dependencies(hoi_core_tests HoiSequence)
target_link_libraries(hoi_core_tests PRIVATE PkgConfig::OPENNI2)
gtest_discover_tests(hoi_core_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)

# The command line, run as a user runs it.
add_executable(hoi_cli_tests app/cli_test.cpp)
target_link_libraries(hoi_cli_tests PRIVATE hoi_core GTest::gtest GTest::gtest_main)
target_compile_definitions(hoi_cli_tests PRIVATE HOI_CLI_PATH="$<TARGET_FILE:hoi>")
target_compile_options(hoi_cli_tests PRIVATE ${HOI_WARNINGS})
add_dependencies(hoi_cli_tests hoi)
gtest_discover_tests(hoi_cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

if(HOI_BUILD_GUI)
  # The widgets' pure functions (overlays, inspector text, markers, palette): no display needed.
  add_executable(hoi_widgets_tests
    widgets/physics_overlay_test.cpp
    widgets/inspector_text_test.cpp
    widgets/loaded_runs_test.cpp
    widgets/live_capture_test.cpp
    widgets/tuning_test.cpp
    widgets/sequence_truth_test.cpp
    widgets/image_markers_test.cpp
    widgets/sequence_labels_test.cpp
  )
  target_link_libraries(hoi_widgets_tests PRIVATE hoi_widgets GTest::gtest GTest::gtest_main)
  target_compile_options(hoi_widgets_tests PRIVATE ${HOI_WARNINGS})
  gtest_discover_tests(hoi_widgets_tests PROPERTIES LABELS widgets DISCOVERY_TIMEOUT 60)
  add_subdirectory(gui)
endif()

if(HOI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(hoi-bench bench/hoi_bench.cpp)
  find_package(OpenCV REQUIRED COMPONENTS rgbd)  # OpenCV's TSDF volume, the reference of BM_TsdfIntegrate128
  target_link_libraries(hoi-bench PRIVATE hoi_sim hoi_core benchmark::benchmark opencv_rgbd)
  target_compile_options(hoi-bench PRIVATE ${HOI_WARNINGS})
endif()

# The readers' libFuzzer harnesses (HOI_FUZZ, clang): one executable per reader of
# tests/fuzz/fuzzed_readers.h, each run by `ctest -L fuzz` for HOI_FUZZ_RUNS inputs from a fixed seed
# (so that a run is repeatable: CI finds the same inputs every time), at most HOI_FUZZ_SECONDS, from
# its seeds and the inputs that once crashed it; new interesting inputs go to build/fuzz-corpus/READER.
if(HOI_FUZZ)
  set(HOI_FUZZED_READERS sequence_json depth_png color_image ground_truth_json results_json labels_json coco_json
      hand_json pose_json parameters_json pose_prior_json mesh_ply mesh_obj checkpoint ijcv16_off ijcv16_motion
      ijcv16_skin)
  add_custom_target(fuzz_all)
  foreach(reader IN LISTS HOI_FUZZED_READERS)
    add_executable(fuzz_${reader} fuzz/fuzz_reader.cpp fuzz/fuzzed_readers.cpp core/test_support.cpp)
    target_include_directories(fuzz_${reader} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(fuzz_${reader} PRIVATE HOI_FUZZ_READER="${reader}")
    target_link_libraries(fuzz_${reader} PRIVATE hoi_core)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all fuzz_${reader})
    set(corpus ${CMAKE_BINARY_DIR}/fuzz-corpus/${reader})
    file(MAKE_DIRECTORY ${corpus})
    set(inputs ${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/${reader})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${reader})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${reader})
    endif()
    add_test(NAME fuzz_${reader}
             COMMAND fuzz_${reader} -seed=1 -runs=${HOI_FUZZ_RUNS} -max_total_time=${HOI_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                     -malloc_limit_mb=1024 -print_final_stats=1 -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz-crash-${reader}- ${inputs})
    set_tests_properties(fuzz_${reader} PROPERTIES LABELS fuzz TIMEOUT 600)
  endforeach()
endif()
