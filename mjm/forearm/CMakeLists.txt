# mjm_forearm: seed 000's PR-H-R-S surrogate of forearm pronation–supination (closed-form
# kinematics, kinetostatics, stiffness identification). Depends on core (and Eigen).
add_library(mjm_forearm surrogate.cpp)
target_link_libraries(mjm_forearm PUBLIC mjm_core)
