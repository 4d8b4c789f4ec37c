# The fine resampler of Přibyl & Zemčík (2010): plain C++ (no SystemC), bit-accurate.
add_library(lensvp_resampler_core STATIC mesh.cpp fir_bank.cpp fine_resampler.cpp fine_resampler_simd.cpp spectral.cpp)
target_include_directories(lensvp_resampler_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lensvp_resampler_core PUBLIC lensvp_core opencv_calib3d Eigen3::Eigen hwy::hwy)
