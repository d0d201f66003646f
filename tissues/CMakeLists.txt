# mjm_tissues: force elements (spring-dashpots, bushings, ligaments, joint limits and friction, muscles,
# paths with wrapping) and their force laws. Depends on mjm_core.
add_library(mjm_tissues
  spring_dashpot.cpp
  bushing_frames.cpp
  linear_bushing.cpp
  nonlinear_bushing.cpp
  force_law.cpp
  path.cpp
  ligament.cpp
  joint_limit.cpp
  joint_friction.cpp
  muscle.cpp
  penalty_joint.cpp)
target_link_libraries(mjm_tissues PUBLIC mjm_core)
mjm_precompile(mjm_tissues ${mjm_pch_eigen})
