# halfcar_ipopt.so: Ipopt as a plugin (optimization/ipopt_plugin_abi.h), so that only an
# Ipopt run loads Ipopt, MUMPS, METIS and SCOTCH.
halfcar_add_plugin(ipopt SOURCES ipopt_plugin.cc HEADERS_OF optimization
                   LIBRARIES PkgConfig::IPOPT)
add_dependencies(halfcar_optimization halfcar_ipopt)  # built with whatever links optimization
