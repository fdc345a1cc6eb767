# The sources of the modules flight code builds, relative to src/: one list, read by
# src/CMakeLists.txt and by the cross-compilable flight project (flight/CMakeLists.txt).
# Everything here needs Eigen and the C++ standard library only.
set(LTSG_SOURCES_common common/check.cpp common/random.cpp common/statistics.cpp)
set(LTSG_SOURCES_astro astro/two_body.cpp astro/kepler.cpp astro/orbital_elements.cpp
    astro/frames.cpp astro/ephemeris.cpp astro/epoch.cpp)
set(LTSG_SOURCES_control control/linearization.cpp control/zoh.cpp control/dare.cpp
    control/gain_schedule.cpp)
set(LTSG_SOURCES_constraints constraints/constraint_set.cpp)
set(LTSG_SOURCES_governor governor/closed_loop_model.cpp governor/prediction.cpp
    governor/tsg_bisection.cpp governor/certificate.cpp governor/hybrid_governor.cpp
    governor/verified_shift.cpp governor/expert_shadow.cpp)
set(LTSG_SOURCES_learn learn/features.cpp learn/net_weights.cpp learn/eigen_net.cpp
    learn/lstm_kernel.cpp learn/network_predictor.cpp learn/training_set.cpp)
set(LTSG_SOURCES_flight flight/governor_file.cpp flight/governor_c.cpp)
set(LTSG_FLIGHT_MODULES common astro control constraints governor learn flight)
