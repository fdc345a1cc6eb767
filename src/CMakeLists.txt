# Modules depend downward only (docs/architecture.md): common <- astro <- control, constraints
# <- governor <- sim, learn; sim <- mpc; <- config (the user's inputs), record (what a flight produced) <- io
# (file formats) <- run (orchestration) <- apps.
include(${PROJECT_SOURCE_DIR}/cmake/governor_sources.cmake)
ltsg_add_module(common COMPONENT governor SOURCES ${LTSG_SOURCES_common} DEPENDS Eigen3::Eigen)
ltsg_add_module(astro COMPONENT governor SOURCES ${LTSG_SOURCES_astro} DEPENDS ltsg::common)
ltsg_add_module(control COMPONENT governor SOURCES ${LTSG_SOURCES_control} DEPENDS ltsg::astro)
ltsg_add_module(constraints COMPONENT governor SOURCES ${LTSG_SOURCES_constraints}
  DEPENDS ltsg::astro)
ltsg_add_module(governor SOURCES ${LTSG_SOURCES_governor}
  DEPENDS ltsg::control ltsg::constraints)
ltsg_add_module(sim
  SOURCES sim/mission_counters.cpp sim/mission_outcome.cpp sim/dispersion.cpp sim/mission.cpp sim/faults.cpp
          sim/fault_plant.cpp
  DEPENDS ltsg::governor)
# mpc: the fuel-optimal MPC peer (docs/peers.md), the only module that links COIN-OR CLP (its
# own package component, so governor-only users never need CLP).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LTSG_CLP REQUIRED IMPORTED_TARGET GLOBAL clp)
ltsg_add_module(mpc
  SOURCES mpc/mpc_options.cpp mpc/polytopes.cpp mpc/linear_program.cpp mpc/lp_solver.cpp
          mpc/mpc_guidance.cpp
  DEPENDS ltsg::sim
  PRIVATE_DEPENDS PkgConfig::LTSG_CLP)
# learn: features, windows, the Eigen network and the predictor (no LibTorch; Eigen only).
ltsg_add_module(learn SOURCES ${LTSG_SOURCES_learn} DEPENDS ltsg::governor)
# flight: the governor file and the C interface (docs/flight.md); Eigen only, like learn.
ltsg_add_module(flight SOURCES ${LTSG_SOURCES_flight} DEPENDS ltsg::learn)
# digest: SHA-256 (OpenSSL) for every content hash; below learn and io, which both hash.
ltsg_add_module(digest COMPONENT io
  SOURCES digest/sha256.cpp
  PRIVATE_DEPENDS OpenSSL::Crypto)
# config: what a user writes (the scenario, the training configuration): values, checks, the key
# table and the TOML text; reading the files is io's.
ltsg_add_module(config COMPONENT io
  SOURCES config/scenario_values.cpp config/scenario_keys.cpp config/scenario_start.cpp
          config/scenario_checks.cpp
          config/scenario_loader.cpp config/train_config.cpp config/family.cpp
  DEPENDS ltsg::sim ltsg::learn ltsg::mpc ltsg::digest
  PRIVATE_DEPENDS tomlplusplus::tomlplusplus fmt::fmt)
# record: what a flight produced, as data: run records, the campaign summary and its field
# table, the trajectory as a table and its hash. Written and read by io, computed by sim and run.
ltsg_add_module(record COMPONENT io
  SOURCES record/run_record.cpp record/campaign_summary.cpp record/trajectory_table.cpp
  DEPENDS ltsg::sim ltsg::digest)
# io: the file formats (records, datasets, model files, results, the input files), nothing flown.
ltsg_add_module(io
  SOURCES io/config_files.cpp io/grid_record.cpp io/results.cpp io/campaign_files.cpp io/run_record.cpp
          io/outcome_io.cpp io/campaign_summary.cpp
          io/dataset.cpp io/files.cpp io/model_file.cpp
          io/results_file.cpp io/oem.cpp
          ${PROJECT_BINARY_DIR}/generated/build_info.cpp
  DEPENDS ltsg::config ltsg::record
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json fmt::fmt HDF5::HDF5)
# run: flying missions from scenarios: governors by name, campaigns, dataset generation.
ltsg_add_module(run
  SOURCES run/governor_factory.cpp run/worker_pool.cpp run/campaign.cpp
          run/dataset_generation.cpp run/simulate.cpp run/training_data.cpp
          run/campaign_summary.cpp run/report.cpp run/report_writer.cpp
          run/scenario_options.cpp run/output_lock.cpp run/output_path.cpp run/export_governor.cpp
  DEPENDS ltsg::io ltsg::flight
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json fmt::fmt)
# Where the report's scripts and interpreter are found when nothing else says (report_writer).
set_source_files_properties(run/report_writer.cpp PROPERTIES COMPILE_DEFINITIONS
  "LTSG_SCRIPTS_DIR=\"${PROJECT_SOURCE_DIR}/scripts\";LTSG_DEFAULT_PYTHON=\"${LTSG_PYTHON}\"")

add_library(ltsg INTERFACE)
add_library(ltsg::ltsg ALIAS ltsg)
target_link_libraries(ltsg INTERFACE ltsg::common ltsg::astro ltsg::control ltsg::constraints
                                     ltsg::governor ltsg::sim ltsg::mpc ltsg::learn ltsg::flight ltsg::digest ltsg::config ltsg::record ltsg::io
                                     ltsg::run)
install(TARGETS ltsg EXPORT ltsg-run-targets)

# learn_torch: training with LibTorch, the only target that includes it. Not installed: embedding
# code runs the Eigen network (ltsg::learn) and needs no LibTorch.
if(NOT LTSG_WITH_TORCH)
  return()
endif()
find_package(Torch REQUIRED)
add_library(ltsg_learn_torch STATIC learn/trainer.cpp learn/evaluate.cpp)
add_library(ltsg::learn_torch ALIAS ltsg_learn_torch)
target_include_directories(ltsg_learn_torch PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(ltsg_learn_torch SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_link_libraries(ltsg_learn_torch PUBLIC ltsg::learn PRIVATE ltsg::digest ${TORCH_LIBRARIES})
ltsg_register_layer(learn_torch "" SOURCES learn/trainer.cpp learn/evaluate.cpp
                    DEPENDS ltsg::learn ltsg::digest)
ltsg_set_warnings(ltsg_learn_torch)
ltsg_apply_sanitizers(ltsg_learn_torch)
# train: TrainPredictor, the training run (grid search, final training, model directory).
# ltsg learn's default training configuration is configs/leo.toml, compiled in.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/leo.toml)
file(READ ${PROJECT_SOURCE_DIR}/configs/leo.toml LTSG_LEARN_CONFIG_TEXT)
configure_file(run/learn_default_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/learn_default_config.cpp
               @ONLY)
add_library(ltsg_train STATIC run/train_predictor.cpp run/learn_model.cpp run/learn_family.cpp
                              ${CMAKE_CURRENT_BINARY_DIR}/learn_default_config.cpp)
add_library(ltsg::train ALIAS ltsg_train)
target_include_directories(ltsg_train PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ltsg_train PUBLIC ltsg::run ltsg::learn_torch
                      PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
ltsg_register_layer(train "" SOURCES run/train_predictor.cpp run/learn_model.cpp run/learn_family.cpp DEPENDS ltsg::run ltsg::learn_torch)
ltsg_set_warnings(ltsg_train)
ltsg_apply_sanitizers(ltsg_train)
