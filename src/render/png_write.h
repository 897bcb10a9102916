// Private to the render library (it includes OpenCV): PNG files written through core's atomic
// writer, so a failed write (a full disk) is an OutputError and leaves nothing behind.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace pipeclimb::render {

/// Encodes `img` (BGR) as PNG and writes it atomically. Throws OutputError.
void WritePngFile(const cv::Mat& img, const std::string& path);

}  // namespace pipeclimb::render
