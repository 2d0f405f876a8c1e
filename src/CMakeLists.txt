# Dependencies point inward: cli -> sweep -> app -> setup/measure/io -> core, analysis.

add_library(chuteflow_core
  core/glued_bed.cpp
  core/cell_grid.cpp
  core/contact_laws.cpp
  core/contact_pass.cpp
  core/verlet_integrator.cpp
  core/hertz_mindlin.cpp
  core/linear_spring_dashpot.cpp
  core/engine.cpp
  core/multi_front_schedule.cpp
  core/single_step_schedule.cpp
  core/neighbor_list.cpp
  core/particles.cpp
  core/reference_stepper.cpp
  core/time_step.cpp
)
target_include_directories(chuteflow_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(chuteflow_core PUBLIC OpenMP::OpenMP_CXX)

add_library(chuteflow_analysis
  analysis/atmosphere.cpp
  analysis/blocking.cpp
  analysis/least_squares.cpp
  analysis/oscillation.cpp
  analysis/regime.cpp
  analysis/rheology.cpp
  analysis/saturation_fit.cpp
  analysis/scaling.cpp
  analysis/statistics.cpp
  analysis/steady_state.cpp
  analysis/stop_rule.cpp
  analysis/summary.cpp
)
target_include_directories(chuteflow_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(chuteflow_analysis PRIVATE GSL::gsl fmt::fmt)

add_library(chuteflow_measure
  measure/field_accumulator.cpp
  measure/timeseries_observer.cpp
)
target_link_libraries(chuteflow_measure PUBLIC chuteflow_core chuteflow_analysis)

add_library(chuteflow_setup
  setup/glued_monolayer.cpp
  setup/holdup.cpp
  setup/lattice_packing.cpp
  setup/init_file.cpp
  setup/orthorhombic_lattice.cpp
  setup/packing_helpers.cpp
  setup/random_packing.cpp
)
target_link_libraries(chuteflow_setup PUBLIC chuteflow_core PRIVATE fmt::fmt)

add_library(chuteflow_io
  io/atomic_file.cpp
  io/checkpoint_file.cpp
  io/config.cpp
  io/csv_reader.cpp
  io/csv_writer.cpp
  io/fields_hdf5.cpp
  io/json_writer.cpp
  io/provenance_comment.cpp
  io/run_files.cpp
  io/stop_record.cpp
  io/frame_file.cpp
  io/lammps_input.cpp
  io/lammps_output.cpp
  io/sweep_file.cpp
  io/vtp_writer.cpp
  io/whole_file.cpp
)
target_link_libraries(chuteflow_io PUBLIC chuteflow_core chuteflow_analysis chuteflow_measure
  PRIVATE fmt::fmt PkgConfig::TOMLPP)
target_include_directories(chuteflow_io PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(chuteflow_io PRIVATE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})

include(GNUInstallDirs)
# The build's provenance (version, commit, compiler, flags), regenerated at every build.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
get_directory_property(directory_options COMPILE_OPTIONS)
list(JOIN directory_options " " directory_options)
set(provenance_header ${CMAKE_CURRENT_BINARY_DIR}/generated/provenance_values.hpp)
add_custom_target(chuteflow_provenance
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${provenance_header}
          -DVERSION=${PROJECT_VERSION}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          "-DFLAGS=${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} ${directory_options}"
          -P ${PROJECT_SOURCE_DIR}/cmake/provenance.cmake
  BYPRODUCTS ${provenance_header}
  COMMENT "chuteflow provenance")

add_library(chuteflow_app
  app/benchmark.cpp
  app/build_provenance.cpp
  app/export_state.cpp
  app/frame_series.cpp
  app/lammps_exchange.cpp
  app/known_stop.cpp
  app/run_lock.cpp
  app/prepared_run.cpp
  app/progress.cpp
  app/run_directory.cpp
  app/run_simulation.cpp
  app/run_loop.cpp
  app/run_opening.cpp
  app/run_cost.cpp
  app/timeseries_sink.cpp
  app/snapshot_series.cpp
  app/report.cpp
)
target_link_libraries(chuteflow_app PUBLIC chuteflow_setup chuteflow_measure chuteflow_io PRIVATE fmt::fmt)
add_dependencies(chuteflow_app chuteflow_provenance)
target_include_directories(chuteflow_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The plotting scripts of `chuteflow report` (CHUTEFLOW_PYTHON_DIR overrides at run time).
set_source_files_properties(app/report.cpp PROPERTIES COMPILE_DEFINITIONS
  "CHUTEFLOW_PYTHON_DIR=\"${PROJECT_SOURCE_DIR}/python\";CHUTEFLOW_INSTALLED_PYTHON_DIR=\"../${CMAKE_INSTALL_DATADIR}/chuteflow/python\"")

add_library(chuteflow_sweep
  sweep/local_pool.cpp
  sweep/mpi_launch.cpp
  sweep/phase_diagram.cpp
  sweep/point_runner.cpp
  sweep/refinement.cpp
  sweep/slurm_scripts.cpp
  sweep/sweep.cpp
  sweep/sweep_plan.cpp
  sweep/sweep_progress.cpp
)
target_link_libraries(chuteflow_sweep PUBLIC chuteflow_app PRIVATE fmt::fmt)
# MPI is optional: without it a sweep runs on one machine (local workers or SLURM arrays).
if(CHUTEFLOW_MPI AND MPI_CXX_FOUND)
  target_sources(chuteflow_sweep PRIVATE sweep/mpi_session_mpi.cpp)
  target_link_libraries(chuteflow_sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(chuteflow_sweep PUBLIC CHUTEFLOW_HAVE_MPI=1)
else()
  target_sources(chuteflow_sweep PRIVATE sweep/mpi_session_none.cpp)
endif()

add_executable(chuteflow cli/main.cpp cli/cpu_check.cpp cli/cpu_target.cpp)
# The CPU check runs before anything else, so it is compiled for the baseline ISA (the last
# -march given wins).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(cli/cpu_check.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64;-mtune=generic")
endif()
if(CHUTEFLOW_NATIVE)
  set(target_arch_text "-march=${CHUTEFLOW_ARCH}")
else()
  set(target_arch_text "the compiler's default ISA")
endif()
set_source_files_properties(cli/cpu_target.cpp PROPERTIES COMPILE_DEFINITIONS
  "CHUTEFLOW_TARGET_ARCH=\"${target_arch_text}\"")
target_link_libraries(chuteflow PRIVATE chuteflow_sweep CLI11::CLI11 fmt::fmt)

# cmake --install build --prefix P: P/bin/chuteflow, and what `report` and the validation
# scripts need in P/share/chuteflow (found from the binary's own location).
include(GNUInstallDirs)
install(TARGETS chuteflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/python/chuteflow_report.py
              ${PROJECT_SOURCE_DIR}/python/rheology.py
              ${PROJECT_SOURCE_DIR}/python/validation_report.py
              ${PROJECT_SOURCE_DIR}/python/validation_table.py
              ${PROJECT_SOURCE_DIR}/python/time_to_solution.py
              ${PROJECT_SOURCE_DIR}/python/base_layer.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/chuteflow/python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/chuteflow
        DESTINATION ${CMAKE_INSTALL_DATADIR}/chuteflow/python
        PATTERN __pycache__ EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/chuteflow/examples)
