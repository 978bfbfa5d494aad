pegnav_add_module(viz
  SOURCES src/render.cpp src/write_png.cpp src/plot.cpp
  PUBLIC_DEPS pegnav::core
  PRIVATE_DEPS PkgConfig::CAIRO PNG::PNG fmt::fmt)

# The tests read written PNGs back with cairo to compare them with the in-memory render.
pegnav_add_tests(viz_tests
  SOURCES test/render_test.cpp test/demo_scene_test.cpp test/plot_test.cpp
  DEPS pegnav::viz PkgConfig::CAIRO)
