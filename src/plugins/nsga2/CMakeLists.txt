# halfcar_nsga2.so: pagmo2's NSGA-II as a plugin (optimization/nsga2_plugin_abi.h), so that
# only an NSGA-II run loads pagmo2 and pays for its initialisation.
halfcar_add_plugin(nsga2 SOURCES nsga2_pagmo.cc HEADERS_OF optimization LIBRARIES Pagmo::pagmo)
add_dependencies(halfcar_optimization halfcar_nsga2)  # built with whatever links optimization
