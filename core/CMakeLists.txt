# hoi_core: everything that computes. Headless: no Qt, no VTK.
# The shipped finger-pose prior (resources/hand_pose_prior.json) is compiled in, so that the
# programs need no resource path at run time.
set(HOI_POSE_PRIOR_JSON ${PROJECT_SOURCE_DIR}/resources/hand_pose_prior.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HOI_POSE_PRIOR_JSON})
file(READ ${HOI_POSE_PRIOR_JSON} HOI_POSE_PRIOR_CONTENT)
configure_file(tracking/hand_pose_prior_resource.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/hand_pose_prior_resource.cpp @ONLY)
add_library(hoi_core
  geometry/camera.cpp
  geometry/rigid_transform.cpp
  io/error.cpp
  io/option_fields.cpp
  io/json_io.cpp
  io/sequence_info.cpp
  io/sequence_folder.cpp
  io/openni_source.cpp
  io/open_frame_source.cpp
  hand/hand_model.cpp
  hand/hand_mesh.cpp
  object/triangle_mesh.cpp
  object/object_shape.cpp
  object/triangle_mesh_distance.cpp
  object/tsdf_volume.cpp
  object/fused_object_shape.cpp
  physics/friction_cone.cpp
  physics/contact_wrench.cpp
  physics/tip_ik.cpp
  physics/physics_options.cpp
  physics/contact_status.cpp
  physics/contact_optimizer.cpp
  physics/nonnegative_quadratic.cpp
  physics/slide_prevention.cpp
  pipeline/parameter_registry.cpp
  pipeline/pipeline_options.cpp
  pipeline/physics_refiner.cpp
  pipeline/perturbed_ground_truth.cpp
  pipeline/results_io.cpp
  pipeline/sequence_run.cpp
  pipeline/tracking_pipeline.cpp
  eval/metrics.cpp
  eval/physical_metrics.cpp
  eval/fingertip_labels.cpp
  eval/label_editor.cpp
  eval/coco_keypoints.cpp
  eval/metric_plots.cpp
  eval/frame_events.cpp
  tracking/depth_preprocessing.cpp
  tracking/model_segmentation.cpp
  tracking/hand_object_segmentation.cpp
  tracking/segmentation_image.cpp
  tracking/hand_calibration.cpp
  tracking/hand_detection.cpp
  tracking/object_icp.cpp
  tracking/hand_pose_prior.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/hand_pose_prior_resource.cpp
  tracking/hand_icp.cpp
  tracking/kinematic_tracker.cpp
  synth/primitive_scene.cpp
  synth/sr300_cameras.cpp
  synth/demo_scenario.cpp
  synth/mesh_renderer.cpp
  synth/sphere_mesh_fit.cpp
  synth/scenario.cpp
  synth/ground_truth.cpp
  synth/ijcv16_import.cpp
  synth/sensor_noise.cpp
  synth/scenario_writer.cpp
)
target_include_directories(hoi_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hoi_core
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OPENNI2 Ceres::ceres ${PCL_LIBRARIES} OpenMP::OpenMP_CXX)
target_include_directories(hoi_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_options(hoi_core PRIVATE ${HOI_WARNINGS})

# hoi_sim: the independent benchmark's ground truth, simulated by MuJoCo (docs/benchmarks.md). Only
# the benchmark links it; the method (hoi_core) never sees MuJoCo.
add_library(hoi_sim
  sim/object_primitives.cpp
  sim/interaction_simulation.cpp
  sim/skinned_hand.cpp
  sim/benchmark_split.cpp
  sim/benchmark_evaluation.cpp
)
target_link_libraries(hoi_sim PUBLIC hoi_core PRIVATE mujoco::mujoco Ceres::ceres)
target_compile_options(hoi_sim PRIVATE ${HOI_WARNINGS})
