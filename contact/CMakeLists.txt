# mjm_contact: articular contact between meshes. FCL (with libccd) finds intersecting triangle
# pairs; the project computes penetration and forces. FCL types stay inside this folder.
find_package(fcl REQUIRED)
add_library(mjm_contact mesh_query.cpp mesh_contact.cpp vtk_output.cpp)
target_link_libraries(mjm_contact PUBLIC mjm_core PRIVATE fcl)
