# Dependencies point inward: cli -> sweep -> app -> setup/measure/io -> core, analysis.

add_library(chuteflow_core
  core/cell_grid.cpp
  core/contact_law.cpp
  core/engine.cpp
  core/neighbor_list.cpp
  core/particles.cpp
  core/time_step.cpp
)
target_include_directories(chuteflow_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(chuteflow_core PUBLIC OpenMP::OpenMP_CXX)

add_library(chuteflow_analysis
  analysis/statistics.cpp
)
target_include_directories(chuteflow_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_library(chuteflow_measure
  measure/timeseries_observer.cpp
)
target_link_libraries(chuteflow_measure PUBLIC chuteflow_core chuteflow_analysis)

add_library(chuteflow_setup
  setup/holdup.cpp
  setup/lattice_packing.cpp
  setup/init_file.cpp
)
target_link_libraries(chuteflow_setup PUBLIC chuteflow_core PRIVATE fmt::fmt)

add_library(chuteflow_io
  io/config.cpp
  io/csv_writer.cpp
  io/atomic_file.cpp
)
target_link_libraries(chuteflow_io PUBLIC chuteflow_core PRIVATE fmt::fmt PkgConfig::TOMLPP)

add_library(chuteflow_app
  app/prepared_run.cpp
  app/progress.cpp
  app/run_simulation.cpp
)
target_link_libraries(chuteflow_app PUBLIC chuteflow_setup chuteflow_measure chuteflow_io PRIVATE fmt::fmt)

add_executable(chuteflow cli/main.cpp)
target_link_libraries(chuteflow PRIVATE chuteflow_app CLI11::CLI11 fmt::fmt)
