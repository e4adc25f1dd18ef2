# Errors and exit codes, numeric ranges and their messages, number text, atomic files, version.
halfcar_add_module(base
  SOURCES number_rule.cc number_text.cc atomic_file.cc parallel_for.cc
  LIBRARIES Threads::Threads)
