target_sources(halfcar_lib PRIVATE lyapunov.cc riccati.cc preview_lqr.cc)
