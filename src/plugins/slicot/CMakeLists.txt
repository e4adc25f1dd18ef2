# halfcar_slicot.so: SLICOT's Schur-method Riccati and Bartels–Stewart Lyapunov solvers as a
# plugin (control/slicot_plugin_abi.h), so that only a process that falls back to them loads
# SLICOT, LAPACK, BLAS and the Fortran runtime.
halfcar_add_plugin(slicot SOURCES slicot_plugin.cc HEADERS_OF control LIBRARIES SLICOT::SLICOT)
add_dependencies(halfcar_control halfcar_slicot)  # built with whatever links control
