// Private to render: the drawing surface of the charts (a white OpenCV image with DejaVu text
// through cv::freetype).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/freetype.hpp>
#include <stdexcept>
#include <string>

namespace pipeclimb::render {

inline constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// A white image with DejaVu text: the drawing surface of every chart.
struct Canvas {
  cv::Mat img;
  cv::Ptr<cv::freetype::FreeType2> ft;
  Canvas(int w, int h) : img(h, w, CV_8UC3, cv::Scalar(255, 255, 255)) {
    if (!std::filesystem::exists(kFont))
      throw std::runtime_error(std::string("font not found: ") + kFont);
    ft = cv::freetype::createFreeType2();
    ft->loadFontData(kFont, 0);
  }
  int Width(const std::string& s, double size) const {
    int base = 0;
    return ft->getTextSize(s, static_cast<int>(size), -1, &base).width;
  }
  /// `align`: 0 left, 1 centred, 2 right of `org` (the text's baseline).
  void Text(const std::string& s, cv::Point org, double size, cv::Scalar col, int align = 0) {
    if (align == 1) org.x -= Width(s, size) / 2;
    if (align == 2) org.x -= Width(s, size);
    ft->putText(img, s, org, static_cast<int>(size), col, -1, cv::LINE_AA, true);
  }
};

}  // namespace pipeclimb::render
