target_sources(halfcar_lib PRIVATE json_reader.cc result_writer.cc gnuplot.cc)
