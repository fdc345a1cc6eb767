# Modules depend downward only: astro <- control, constraints <- governor <- sim <- io.
ltsg_add_module(astro
  SOURCES common/check.cpp astro/two_body.cpp astro/kepler.cpp astro/orbital_elements.cpp
          astro/frames.cpp astro/ephemeris.cpp
  DEPENDS Eigen3::Eigen)
ltsg_add_module(control
  SOURCES control/linearization.cpp control/zoh.cpp control/dare.cpp control/gain_schedule.cpp
  DEPENDS ltsg::astro)
ltsg_add_module(constraints
  SOURCES constraints/constraint_set.cpp
  DEPENDS ltsg::astro)
ltsg_add_module(governor
  SOURCES governor/closed_loop_model.cpp governor/prediction.cpp governor/tsg_bisection.cpp
          governor/certificate.cpp
  DEPENDS ltsg::control ltsg::constraints)
ltsg_add_module(sim
  SOURCES sim/random.cpp sim/dispersion.cpp sim/mission.cpp
  DEPENDS ltsg::governor)
ltsg_add_module(io
  SOURCES io/scenario_config.cpp io/results.cpp io/sha256.cpp io/campaign.cpp io/dataset.cpp
          io/parallel.cpp
  DEPENDS ltsg::sim
  PRIVATE_DEPENDS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt HDF5::HDF5)

add_library(ltsg INTERFACE)
add_library(ltsg::ltsg ALIAS ltsg)
target_link_libraries(ltsg INTERFACE ltsg::astro ltsg::control ltsg::constraints ltsg::governor
                                     ltsg::sim ltsg::io)
install(TARGETS ltsg EXPORT ltsgTargets)
