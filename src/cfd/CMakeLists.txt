# The gas solver: fields, gradients, boundary conditions, linear solvers, discretisation, SIMPLEC.
# Depends on core and mesh only (tools/check_layering.sh).
find_package(Eigen3 REQUIRED)
add_library(ember_cfd fields.cpp linear_system.cpp linear_solver.cpp sparse_ldlt.cpp gradient.cpp boundary_condition.cpp
                      convection_scheme.cpp discretisation.cpp scalar_transport.cpp simplec.cpp
                      turbulence.cpp energy.cpp)
target_link_libraries(ember_cfd PUBLIC ember_mesh Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)
