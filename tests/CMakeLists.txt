# tests/: GoogleTest suites run through CTest (`ctest --test-dir build`).
include(GoogleTest)

function(settler_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE settler_validation settler_engine GTest::gtest_main
                                        Eigen3::Eigen)
  # One OpenMP thread per test: ctest runs tests side by side, and spinning OpenMP teams on
  # an oversubscribed 2-core machine slow the suite tenfold. Tests that need threads set them.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

settler_test(test_lattice
  lattice/test_stencil.cpp
  lattice/test_collision.cpp
  lattice/test_boundary.cpp
  lattice/test_params.cpp
  lattice/test_dispatch.cpp
  lattice/test_half.cpp
  lattice/test_walls_in_sweep.cpp)
settler_test(test_flows lattice/test_flows.cpp)
settler_test(test_refine refine/test_two_level.cpp refine/test_refine_walls.cpp)
settler_test(test_body body/test_shape.cpp body/test_rigid_body.cpp body/test_drag.cpp
  body/test_thin_bodies.cpp body/test_free_body.cpp body/test_settling.cpp
  body/test_hard_cases.cpp body/test_drag_correlation.cpp body/test_surface_mesh.cpp
  body/test_refill.cpp)
settler_test(test_io io/test_field_output.cpp io/test_trajectory.cpp io/test_strict_json.cpp
             io/test_atomic_file.cpp)
target_include_directories(test_io PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_io PRIVATE ${HDF5_C_LIBRARIES})
settler_test(test_cli cli/test_cli.cpp)
target_compile_definitions(test_cli PRIVATE SETTLER_BINARY="$<TARGET_FILE:settler>")
add_dependencies(test_cli settler)

# GCC 12 reports -Wmaybe-uninitialized inside Eigen's AVX-512 packet code once it is inlined
# (a known false positive of that compiler); only the dense reference test uses Eigen's GEMM.
set_source_files_properties(lattice/test_collision.cpp body/test_shape.cpp body/test_rigid_body.cpp
  body/test_drag.cpp body/test_thin_bodies.cpp body/test_free_body.cpp body/test_settling.cpp
  body/test_hard_cases.cpp body/test_refill.cpp PROPERTIES
  COMPILE_OPTIONS -Wno-maybe-uninitialized)
settler_test(test_contact contact/test_contact_geometry.cpp contact/test_contact_law.cpp
  contact/test_lubrication_flow.cpp contact/test_near_contact.cpp contact/test_face_film.cpp
  contact/test_friction.cpp)
set_source_files_properties(contact/test_contact_geometry.cpp contact/test_contact_law.cpp
  contact/test_lubrication_flow.cpp contact/test_near_contact.cpp contact/test_face_film.cpp PROPERTIES
  COMPILE_OPTIONS -Wno-maybe-uninitialized)
settler_test(test_scene scene/test_scene.cpp scene/test_simulation.cpp scene/test_two_disk.cpp
  scene/test_perturbation.cpp scene/test_mirror_symmetry.cpp scene/test_periodic_crossing.cpp
  scene/test_two_disk_knobs.cpp)
target_compile_definitions(test_scene PRIVATE SETTLER_SCHEMA_DIR="${PROJECT_SOURCE_DIR}/schema")
set_source_files_properties(scene/test_scene.cpp scene/test_simulation.cpp
  scene/test_two_disk.cpp scene/test_perturbation.cpp scene/test_mirror_symmetry.cpp
  scene/test_periodic_crossing.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
settler_test(test_run run/test_run.cpp run/test_reynolds_control.cpp run/test_settle_watch.cpp
  run/test_flow_scenes.cpp run/test_mass_conservation.cpp run/test_run_record.cpp)
target_compile_definitions(test_run PRIVATE SETTLER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
settler_test(test_hard_cases run/test_hard_cases.cpp)
settler_test(test_instability run/test_instability.cpp)
target_compile_definitions(test_instability PRIVATE SETTLER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_source_files_properties(run/test_run.cpp run/test_reynolds_control.cpp run/test_settle_watch.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
settler_test(test_analysis analysis/test_observables.cpp analysis/test_classifier.cpp
             analysis/test_motion.cpp analysis/test_signal.cpp analysis/test_growth_rate.cpp)
set_source_files_properties(analysis/test_observables.cpp analysis/test_classifier.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
settler_test(test_orchestrator orchestrator/test_store.cpp orchestrator/test_reference.cpp
  orchestrator/test_compare.cpp orchestrator/test_committed_keys.cpp
  orchestrator/test_result_row.cpp)
target_link_libraries(test_orchestrator PRIVATE settler_orchestrator)
target_compile_definitions(test_orchestrator PRIVATE SETTLER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
settler_test(test_daemon orchestrator/test_daemon.cpp)
target_link_libraries(test_daemon PRIVATE settler_orchestrator)
target_compile_definitions(test_daemon PRIVATE SETTLER_BINARY="$<TARGET_FILE:settler>")
add_dependencies(test_daemon settler)
find_path(SETTLER_TEST_HTTPLIB_DIR httplib.h REQUIRED)
find_library(SETTLER_TEST_HTTPLIB cpp-httplib REQUIRED)
settler_test(test_web web/test_web.cpp)
target_include_directories(test_web PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/web ${SETTLER_TEST_HTTPLIB_DIR})
target_link_libraries(test_web PRIVATE settler_web settler_orchestrator ${SETTLER_TEST_HTTPLIB})
settler_test(test_request_head web/test_request_head.cpp)
target_include_directories(test_request_head PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/web)
target_link_libraries(test_request_head PRIVATE settler_web)
settler_test(test_web_hardening web/test_web_hardening.cpp)
target_include_directories(test_web_hardening PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/web)
target_link_libraries(test_web_hardening PRIVATE settler_web settler_orchestrator)
settler_test(test_browser web/test_browser.cpp)
target_include_directories(test_browser PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/web)
target_link_libraries(test_browser PRIVATE settler_web settler_orchestrator)
target_compile_definitions(test_browser PRIVATE
  SETTLER_E2E_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web/e2e"
  SETTLER_ARTIFACTS_DIR="${CMAKE_BINARY_DIR}/test-artifacts")
# The Slurm tests share one cluster per process, so they run as one ctest test.
add_executable(test_slurm orchestrator/test_slurm.cpp)
target_link_libraries(test_slurm PRIVATE settler_orchestrator settler_engine GTest::gtest_main)
add_test(NAME test_slurm COMMAND test_slurm)
# COST: it runs ~90 s, mostly waiting on the cluster, so ctest starts it first (a fresh build
# has no timings of its own to order by) instead of leaving it as the suite's tail.
set_tests_properties(test_slurm PROPERTIES TIMEOUT 900 COST 1000 ENVIRONMENT "OMP_NUM_THREADS=1")
target_compile_definitions(test_slurm PRIVATE SETTLER_BINARY="$<TARGET_FILE:settler>"
  SETTLER_SLURM_CLUSTER="${CMAKE_CURRENT_SOURCE_DIR}/orchestrator/slurm_cluster.sh")
add_dependencies(test_slurm settler)

# The seams between the layers (issue 18): a grep over the source tree.
add_test(NAME layers COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-layers.sh)
# The key references are what the committed schemas give (scripts/write-schemas.sh writes both).
foreach(doc scene sweep)
  string(SUBSTRING ${doc} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${doc} 1 -1 rest)
  add_test(NAME ${doc}_keys_reference COMMAND /usr/bin/python3
           ${CMAKE_SOURCE_DIR}/scripts/schema_keys.py ${CMAKE_SOURCE_DIR}/schema/${doc}.schema.json
           "${first}${rest} document keys" --check
           ${CMAKE_SOURCE_DIR}/docs/reference/${doc}-keys.md)
endforeach()

# The bodies in the field snapshots' XDMF, read back with ElementTree and h5py (issue 19).
add_test(NAME body_surfaces_xdmf COMMAND /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/io/check_body_surfaces.py $<TARGET_FILE:settler>
  ${CMAKE_BINARY_DIR}/test-artifacts/body-surfaces)
set_tests_properties(body_surfaces_xdmf PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")

# examples/analysis.py (pandas, h5py, matplotlib) on a tiny job: it keeps working (issue 19).
add_test(NAME example_analysis COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/check_analysis.sh
  $<TARGET_FILE:settler> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts/example-analysis)
set_tests_properties(example_analysis PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")

# The README's main-job figures are what scripts/measure-main-job.sh measured (issue 40).
add_test(NAME readme_figures COMMAND /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_readme_figures.py ${CMAKE_SOURCE_DIR}
  $<TARGET_FILE:settler>)

# The Python client, installed offline into a venv, against a real settler serve (issue 40).
add_test(NAME python_client COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/check_client.sh
  $<TARGET_FILE:settler> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts/python-client)
set_tests_properties(python_client PROPERTIES TIMEOUT 600)
# examples/analysis.ipynb executed with nbclient against a real daemon (issue 40).
add_test(NAME example_notebook COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/check_client.sh
  $<TARGET_FILE:settler> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-artifacts/notebook notebook)
set_tests_properties(example_notebook PROPERTIES TIMEOUT 600)
# The committed exports read as results: `--compare --results docs/results` takes every *.json
# in that folder, so anything else there would break it.
add_test(NAME committed_results_compare COMMAND settler diagram --compare paper
  --results ${CMAKE_SOURCE_DIR}/docs/results --json)
# settler report on a finished tiny campaign: HTML and, through chromium, its PDF (issue 40).
add_test(NAME campaign_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/check_report.sh
  $<TARGET_FILE:settler> ${CMAKE_BINARY_DIR}/test-artifacts/campaign-report)
set_tests_properties(campaign_report PROPERTIES TIMEOUT 600)
# No committed result row names a dirty or unknown build (issue 40).
add_test(NAME committed_rows_rebuildable COMMAND /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_committed_rows.py ${CMAKE_SOURCE_DIR})
# The single disk through a refined run (bench/refined-disk-drag.sh's program): it runs and
# reports the refined lattice (issue 36).
add_test(NAME settle_disk_refined COMMAND settler-settle-disk --deq 16 --re 30 --steps 100
  --every 50 --tank-bottom --refine-levels 2)
set_tests_properties(settle_disk_refined PROPERTIES
  PASS_REGULAR_EXPRESSION "RESULT .*\"refine_levels\": 2}" TIMEOUT 300)
