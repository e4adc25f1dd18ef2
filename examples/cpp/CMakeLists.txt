# The C++ guide's examples (docs/cpp.md), a project of their own against an installed halfcar:
#   cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(halfcar_examples LANGUAGES CXX)
find_package(halfcar 0.8 REQUIRED)

# One design: its rms responses and their exact derivatives (the inner solver).
add_executable(evaluate_design evaluate_design.cc)
target_link_libraries(evaluate_design PRIVATE halfcar::solver)
add_executable(design_sensitivities design_sensitivities.cc)
target_link_libraries(design_sensitivities PRIVATE halfcar::solver)

# LQR and the Riccati equation on your own matrices.
add_executable(lqr lqr.cc)
target_link_libraries(lqr PRIVATE halfcar::control)
