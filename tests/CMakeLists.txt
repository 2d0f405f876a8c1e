find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(chuteflow_tests
  test_contact_law.cpp
  test_contact_batch.cpp
  test_skin_choice.cpp
  test_benchmark.cpp
  test_collisions.cpp
  test_bumpy_base.cpp
  test_hertz.cpp
  test_reference_stepper.cpp
  test_incline.cpp
  test_rolling_resistance.cpp
  test_energy.cpp
  test_neighbor_list.cpp
  test_engine_boundaries.cpp
  test_config.cpp
  test_setup.cpp
  test_random_packing.cpp
  test_run.cpp
  test_cli.cpp
  test_fields.cpp
  test_stress.cpp
  test_lammps.cpp
  test_analysis.cpp
  test_measurements.cpp
  test_checkpoint.cpp
  test_regime.cpp
  test_sweep.cpp
  test_stop_rule.cpp
  test_refinement.cpp
  test_hostile.cpp
  test_frames.cpp
  test_bands.cpp
  test_snapshots.cpp
  test_report.cpp
  test_staggered_allocator.cpp
)
target_link_libraries(chuteflow_tests PRIVATE chuteflow_sweep fmt::fmt GTest::gtest_main
  ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(chuteflow_tests PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(chuteflow_tests PRIVATE
  CHUTEFLOW_BINARY="$<TARGET_FILE:chuteflow>"
  CHUTEFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CHUTEFLOW_BUILD_DIR="${PROJECT_BINARY_DIR}"
  CHUTEFLOW_CMAKE="${CMAKE_COMMAND}")
add_dependencies(chuteflow_tests chuteflow)
# Passive OpenMP waiting: tests run in parallel under ctest -j, and spinning threads of
# one test would starve the others.
gtest_discover_tests(chuteflow_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
# The time-to-solution script (python/time_to_solution.py) on hand-made run directories.
add_test(NAME TimeToSolution.Script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_time_to_solution.py)
# How grains on a flat base move (python/base_layer.py), on a rolling and a falling grain.
add_test(NAME BaseLayer.Script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_base_layer.py $<TARGET_FILE:chuteflow>)
# A band sweep's runs/ rebuilt from its collected points (python/bands_restore.py).
add_test(NAME BandsRestore.Script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bands_restore.py $<TARGET_FILE:chuteflow>)
# A queue entry's unfinished points kept through a lost runs/ (scripts/park.sh).
add_test(NAME Park.Script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_park.py $<TARGET_FILE:chuteflow>)
# One finished run copied into the validation set (python/collect_point.py).
add_test(NAME CollectPoint.Script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_collect_point.py $<TARGET_FILE:chuteflow>)
# The momentum balance, mu(I) fit and kinetic-theory pressure of python/rheology.py.
add_test(NAME Rheology.Script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_rheology.py)
# The exponent of V_L against the holdup at one angle (python/holdup_exponent.py).
add_test(NAME HoldupExponent.Script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_holdup_exponent.py)
