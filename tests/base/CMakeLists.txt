halfcar_add_test(parallel_for_test)
halfcar_add_test(number_rule_test)
halfcar_add_test(task_executor_test)
halfcar_add_test(errors_test)
halfcar_add_test(plugin_loader_test)
target_compile_definitions(plugin_loader_test PRIVATE
  HALFCAR_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/${HALFCAR_PLUGIN_DIR}")
add_dependencies(plugin_loader_test halfcar_slicot)
