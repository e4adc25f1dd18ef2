# Result documents (JSON), CSV tables and gnuplot figures.
halfcar_add_module(report
  SOURCES result_writer.cc evaluation_report.cc simulation_report.cc fit_report.cc documents.cc
          output_reference.cc comparison.cc
          csv_table.cc gnuplot.cc plots.cc loop_plot.cc
  DEPENDS spec)
add_dependencies(halfcar_report halfcar_ceres_fit)  # the fit plugin, built with whatever fits
