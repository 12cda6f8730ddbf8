# The core: everything that computes. Headless: no Qt, no VTK (docs/architecture.md).
#
# One static library per module, hoi_<module>, linked to the modules it declares (DEPENDS). Each
# library's include root holds only its own folder (a link core/<module> -> include/<module>/<module>),
# so a module sees the headers of what it declares and of their dependencies, nothing else: an include
# against the layering fails the build. tests/core/module_graph_test.cpp checks that the includes in
# the sources form no cycle, stay inside the declared graph, and name no Qt or VTK header. The order
# of the layers is the table in docs/architecture.md.
set(hoi_core_module_graph "")

function(hoi_core_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  set(root ${CMAKE_CURRENT_BINARY_DIR}/include/${name})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${name} ${root}/${name} SYMBOLIC)
  add_library(hoi_${name} STATIC ${M_SOURCES})
  target_include_directories(hoi_${name} PUBLIC ${root})
  set(module_targets "")
  foreach(dep IN LISTS M_DEPENDS)
    list(APPEND module_targets hoi_${dep})
  endforeach()
  target_link_libraries(hoi_${name} PUBLIC ${module_targets} ${M_PUBLIC_LIBS} PRIVATE ${M_PRIVATE_LIBS})
  target_compile_options(hoi_${name} PRIVATE ${HOI_WARNINGS})
  string(REPLACE ";" "," deps_csv "${M_DEPENDS}")
  set(hoi_core_module_graph "${hoi_core_module_graph}${name}:${deps_csv}\n" PARENT_SCOPE)
endfunction()

set(HOI_OPENCV opencv_core opencv_imgproc opencv_imgcodecs)

# The error type InputError(where, problem, remedy), JSON helpers with atomic writes, the options'
# field descriptions, a checkpoint's state as bytes.
hoi_core_module(base
  SOURCES base/error.cpp base/json_io.cpp base/file_io.cpp base/option_fields.cpp base/state_stream.cpp
  PUBLIC_LIBS Eigen3::Eigen nlohmann_json::nlohmann_json)

# Cameras and the RGB-D rig, rigid transforms, triangle meshes and their mass properties (Eq. 4).
hoi_core_module(geometry
  SOURCES geometry/camera.cpp geometry/rigid_transform.cpp geometry/triangle_mesh.cpp geometry/mesh_files.cpp
  DEPENDS base)

hoi_core_module(hand
  SOURCES hand/hand_model.cpp hand/hand_mesh.cpp
  DEPENDS base geometry)

hoi_core_module(object
  SOURCES object/object_shape.cpp object/triangle_mesh_distance.cpp object/tsdf_volume.cpp
          object/fused_object_shape.cpp object/distance_grid.cpp object/deformation_graph.cpp
  DEPENDS base geometry
  PUBLIC_LIBS ${HOI_OPENCV}
  PRIVATE_LIBS ${PCL_LIBRARIES} OpenMP::OpenMP_CXX)
target_include_directories(hoi_object SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# Stages II-III of the paper (Eqs. 3-14).
hoi_core_module(physics
  SOURCES physics/friction_cone.cpp physics/contact_wrench.cpp physics/tip_ik.cpp
          physics/physics_options.cpp physics/contact_status.cpp physics/contact_optimizer.cpp
          physics/nonnegative_quadratic.cpp physics/slide_prevention.cpp
  DEPENDS base geometry hand object
  PRIVATE_LIBS Ceres::ceres)

# Sequences and their ground truth on disk, frame sources (folders, OpenNI2).
hoi_core_module(io
  SOURCES io/sequence_info.cpp io/sequence_folder.cpp io/openni_source.cpp io/open_frame_source.cpp io/openni_device_name.cpp
          io/ground_truth.cpp
  DEPENDS base geometry hand physics
  PUBLIC_LIBS ${HOI_OPENCV}
  PRIVATE_LIBS PkgConfig::OPENNI2)

# The project's OpenNI2 driver (app/openni_driver, a shared module) reads sequence folders with these.
set_target_properties(hoi_base hoi_geometry hoi_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Stage I: the kinematic tracker. The shipped finger-pose prior (resources/hand_pose_prior.json) is
# compiled in, so that the programs need no resource path at run time.
set(HOI_POSE_PRIOR_JSON ${PROJECT_SOURCE_DIR}/resources/hand_pose_prior.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HOI_POSE_PRIOR_JSON})
file(READ ${HOI_POSE_PRIOR_JSON} HOI_POSE_PRIOR_CONTENT)
configure_file(tracking/hand_pose_prior_resource.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/hand_pose_prior_resource.cpp @ONLY)
hoi_core_module(tracking
  SOURCES tracking/depth_preprocessing.cpp tracking/model_segmentation.cpp
          tracking/hand_object_segmentation.cpp tracking/segmentation_image.cpp
          tracking/hand_calibration.cpp tracking/hand_detection.cpp tracking/object_icp.cpp
          tracking/hand_pose_prior.cpp ${CMAKE_CURRENT_BINARY_DIR}/hand_pose_prior_resource.cpp
          tracking/hand_icp.cpp tracking/kinematic_tracker.cpp
  DEPENDS base geometry hand object io
  PUBLIC_LIBS ${HOI_OPENCV}
  PRIVATE_LIBS ${PCL_LIBRARIES} OpenMP::OpenMP_CXX)
target_include_directories(hoi_tracking SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# One frame of the whole method, whole runs, results.json, the parameter registry.
hoi_core_module(pipeline
  SOURCES pipeline/parameter_registry.cpp pipeline/pipeline_options.cpp pipeline/physics_refiner.cpp
          pipeline/perturbed_ground_truth.cpp pipeline/results_io.cpp pipeline/sequence_run.cpp
          pipeline/tracking_pipeline.cpp pipeline/run_checkpoint.cpp
  DEPENDS base geometry hand object physics io tracking)

# The paper's metrics, fingertip labels, plots.
hoi_core_module(eval
  SOURCES eval/metrics.cpp eval/physical_metrics.cpp eval/fingertip_labels.cpp eval/label_editor.cpp
          eval/coco_keypoints.cpp eval/metric_plots.cpp eval/frame_events.cpp
  DEPENDS base geometry hand object io pipeline)

# Generated sequences: scenarios, the renderer, sensor noise, the ijcv16 import.
hoi_core_module(synth
  SOURCES synth/primitive_scene.cpp synth/sr300_cameras.cpp synth/demo_scenario.cpp
          synth/mesh_renderer.cpp synth/sphere_mesh_fit.cpp synth/scenario.cpp
          synth/ijcv16_import.cpp synth/sensor_noise.cpp synth/scenario_writer.cpp
  DEPENDS base geometry hand object physics io tracking)

# The independent benchmark's ground truth, simulated by MuJoCo (docs/benchmarks.md). Only the
# benchmark links it; the method never sees MuJoCo.
hoi_core_module(sim
  SOURCES sim/object_primitives.cpp sim/interaction_simulation.cpp sim/skinned_hand.cpp sim/object_deformation.cpp
          sim/benchmark_split.cpp sim/benchmark_evaluation.cpp
  DEPENDS base geometry hand object physics io pipeline synth
  PRIVATE_LIBS mujoco::mujoco Ceres::ceres)

# hoi_core: the method and its tools (every module but sim), for the programs and the tests.
add_library(hoi_core INTERFACE)
target_link_libraries(hoi_core INTERFACE hoi_base hoi_geometry hoi_hand hoi_object hoi_physics hoi_io
                      hoi_tracking hoi_pipeline hoi_eval hoi_synth)

# The declared graph, one "module:dep,dep" line each, for tests/core/module_graph_test.cpp.
set(HOI_CORE_MODULE_GRAPH_FILE ${CMAKE_CURRENT_BINARY_DIR}/module_graph.txt CACHE INTERNAL "")
file(CONFIGURE OUTPUT ${HOI_CORE_MODULE_GRAPH_FILE} CONTENT "${hoi_core_module_graph}")
