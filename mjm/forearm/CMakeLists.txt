#mjm_forearm : seed 000's PR - H - R - S surrogate of forearm pronation–supination(closed - form
#kinematics, kinetostatics, stiffness identification) and its 6 - DOF multibody version.
#Depends on core and tissues(and Eigen).
add_library(mjm_forearm surrogate.cpp multibody.cpp)
    target_link_libraries(mjm_forearm PUBLIC mjm_core mjm_tissues)
