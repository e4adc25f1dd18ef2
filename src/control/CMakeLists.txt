# Riccati, Lyapunov, LQR and preview LQR (SLICOT for the Schur methods, as the plugin
# src/plugins/slicot).
halfcar_add_module(control
  SOURCES slicot.cc lyapunov.cc riccati.cc preview_lqr.cc
  DEPENDS numerics model
  INTERNAL_HEADERS slicot.h slicot_plugin_abi.h)
