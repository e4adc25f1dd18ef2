halfcar_add_test(lyapunov_test)
halfcar_add_test(preview_lqr_test)
halfcar_add_test(riccati_test)
# CAREX: the test links SLICOT itself for the collection's generator BB01AD and the condition
# estimator SB02QD (tests/support/carex.h); its Riccati solves go through the plugin as any
# program's do.
add_library(halfcar_carex STATIC ${PROJECT_SOURCE_DIR}/tests/support/carex.cc)
target_include_directories(halfcar_carex PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(halfcar_carex PUBLIC Eigen3::Eigen SLICOT::SLICOT)
halfcar_set_warnings(halfcar_carex)
halfcar_add_test(carex_test halfcar_carex)
