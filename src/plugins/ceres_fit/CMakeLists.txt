# halfcar_ceres_fit.so: the Ceres solve of the fit as a plugin (fitting/fit_plugin_abi.h), so
# that only a fit loads Ceres's sparse back ends and glog.
halfcar_add_plugin(ceres_fit SOURCES ceres_fit.cc MODULES fitting LIBRARIES Ceres::ceres)
# Built with whatever links report (which runs fits): src/report/CMakeLists.txt.
