# The bit-accurate algorithm core: plain C++ (no SystemC).
add_library(lensvp_core STATIC magnification.cpp mapping.cpp correction.cpp four_point_row.cpp)
target_include_directories(lensvp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# core and imgproc only: image/video files go through models/media (a plugin loaded on first use).
# Highway: four_point_row's SIMD.
target_link_libraries(lensvp_core PUBLIC lensvp_fileio opencv_core opencv_imgproc hwy::hwy)
target_include_directories(lensvp_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_features(lensvp_core PUBLIC cxx_std_17)
