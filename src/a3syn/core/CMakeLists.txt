add_library(a3syn_core
  math.cpp
  file_io.cpp
  temp_cleanup.cpp
  parallel.cpp
  serial_worker.cpp
  png_codec.cpp
  png_io.cpp
  image.cpp
  image_resize.cpp
  camera.cpp
  base64.cpp
  bounding_box.cpp
  solid_angle.cpp
  json_values.cpp
  median.cpp
  text.cpp
  format.cpp
)
target_include_directories(a3syn_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
# stb_easy_font (text.cpp) is header-only.
target_include_directories(a3syn_core SYSTEM PRIVATE ${STB_INCLUDE_DIRS})
target_link_libraries(a3syn_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE TBB::tbb PNG::PNG a3syn_warnings)
