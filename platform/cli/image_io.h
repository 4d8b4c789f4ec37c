// Image files in and out of the tool, with errors that say what went wrong.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace lensvp::cli {

// Reads an 8-bit grey or colour image (other depths are converted, alpha dropped).
// "@pattern" is the built-in 640x480 colour test pattern.
cv::Mat read_image(const std::string& path);
// Writes an image; refuses to overwrite an existing file unless `overwrite`.
void write_image(const std::string& path, const cv::Mat& img, bool overwrite);

}  // namespace lensvp::cli
