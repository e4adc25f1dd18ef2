# Errors and exit codes, numeric ranges and their messages, number text, atomic files, version,
# the parallel loop and the task executor interface.
halfcar_add_module(base
  SOURCES number_rule.cc number_text.cc atomic_file.cc parallel_for.cc task_executor.cc
  LIBRARIES Threads::Threads)
