# engine/: the solver library. Knows nothing of queues, databases or HTTP.
add_library(settler_engine
  run/checkpoint.cpp
  run/classify_run.cpp
  run/flow_report.cpp
  run/instability.cpp
  run/run.cpp
  run/run_record.cpp
  run/settle_watch.cpp
  run/stability.cpp
  scene/effect_registry.cpp
  scene/contacts.cpp
  scene/effects.cpp
  scene/perturbation.cpp
  scene/presets.cpp
  scene/refinement.cpp
  scene/reynolds_control.cpp
  scene/scene.cpp
  scene/simulation.cpp
  scene/two_disk.cpp
  scene/two_disk_knobs.cpp
  scene/until_settled.cpp
  contact/contact_geometry.cpp
  contact/contact_model.cpp
  contact/face_film.cpp
  contact/friction.cpp
  contact/interaction_law.cpp
  coupling/body_coupling.cpp
  analysis/classifier.cpp
  analysis/labels.cpp
  analysis/features.cpp
  analysis/flow_coefficients.cpp
  analysis/growth_rate.cpp
  analysis/motion.cpp
  analysis/observables.cpp
  analysis/signal.cpp
  common/param_table.cpp
  body/drag_correlation.cpp
  body/rigid_body.cpp
  body/shape.cpp
  body/surface_mesh.cpp
  demo/cavity.cpp
  io/atomic_file.cpp
  io/body_series.cpp
  io/field_output.cpp
  io/hdf5_util.cpp
  io/sealed_file.cpp
  io/strict_json.cpp
  io/trajectory.cpp
  lattice/boundary.cpp
  lattice/collision.cpp
  lattice/fluid_lattice.cpp
  lattice/population_store.cpp
  lattice/stream_collide.cpp
  perf/bandwidth.cpp
  perf/contact_bench.cpp
  perf/coupled_bench.cpp
  perf/lattice_bench.cpp
  refine/regrid.cpp
  refine/two_level.cpp
)
# The commit the library is built from, refreshed at every build (common/build_info.hpp).
set(SETTLER_BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(settler_build_info
  COMMAND ${CMAKE_COMMAND} -DOUT=${SETTLER_BUILD_INFO_CPP} -DSRC=${PROJECT_SOURCE_DIR}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/common/write_build_info.cmake
  BYPRODUCTS ${SETTLER_BUILD_INFO_CPP}
  COMMENT "Recording the commit"
  VERBATIM)
target_sources(settler_engine PRIVATE ${SETTLER_BUILD_INFO_CPP})
add_dependencies(settler_engine settler_build_info)
target_include_directories(settler_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(settler_engine PRIVATE ${HDF5_INCLUDE_DIRS})
# XXH3 (Debian's libxxhash) seals checkpoints: a whole-file hash at memory speed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
target_link_libraries(settler_engine
  PUBLIC OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE hwy_static ${HDF5_C_LIBRARIES} PkgConfig::XXHASH)
target_compile_definitions(settler_engine PRIVATE SETTLER_PREFETCH_LINES=${SETTLER_PREFETCH_LINES})
if(SETTLER_FUZZ)
  # No fuzz input reaches the SIMD kernels (a harness at most steps a fixed tiny scene once, at
  # start), and instrumented they took 220 s of one core, half the sanitizer build's time.
  set_source_files_properties(lattice/stream_collide.cpp perf/bandwidth.cpp PROPERTIES
    COMPILE_OPTIONS "-fno-sanitize=all;-g0")
endif()
