# Riccati, Lyapunov, LQR and preview LQR (SLICOT for the Schur methods).
halfcar_add_module(control
  SOURCES lyapunov.cc riccati.cc preview_lqr.cc
  DEPENDS numerics model
  LIBRARIES SLICOT::SLICOT)
