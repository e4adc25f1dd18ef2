halfcar_add_test(central_difference_gradient_test)
halfcar_add_test(evaluation_tracker_test)
halfcar_add_test(optimizer_test)
halfcar_add_test(output_space_mapping_test)
halfcar_add_test(pareto_front_test Pagmo::pagmo)  # checked against pagmo::hypervolume
halfcar_add_test(pareto_test)
halfcar_add_test(problem_test)
