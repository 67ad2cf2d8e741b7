// A dense row-major image (core/image.h).
//
// Pixel (x, y) is column x, row y; its centre is at continuous image
// coordinates (x + 0.5, y + 0.5) (docs/conventions.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace starsim {

template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> data;  // size width * height, row-major

  Image() = default;
  Image(int w, int h, T fill = T{}) : width(w), height(h), data(static_cast<size_t>(w) * h, fill) {}

  T& at(int x, int y) { return data[static_cast<size_t>(y) * width + x]; }
  const T& at(int x, int y) const { return data[static_cast<size_t>(y) * width + x]; }
  int64_t size() const { return static_cast<int64_t>(width) * height; }
};

}  // namespace starsim
