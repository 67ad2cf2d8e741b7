// Colour filter arrays (detector/bayer.h).
//
// A Bayer pattern is named by the colours of its top-left 2x2 cell read row
// by row: GRBG (the thesis detector, section 3.2.3, Fig. 3.2) has green at
// (0,0), red at (1,0), blue at (0,1) and green at (1,1), with (column, row).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace starsim::detector {

enum class BayerPattern { kGRBG, kRGGB, kGBRG, kBGGR, kMono };
enum class Channel { kRed = 0, kGreen = 1, kBlue = 2 };
inline constexpr int kNumChannels = 3;

// Colour of the pixel at column x, row y of the full sensor grid (a mono
// sensor reports green, the channel whose QE curve it uses).
Channel ChannelAt(BayerPattern pattern, int x, int y);

std::string_view BayerPatternName(BayerPattern pattern);   // "GRBG", ..., "MONO"
std::optional<BayerPattern> ParseBayerPattern(std::string_view name);
std::string_view ChannelName(Channel channel);             // "R", "G", "B"

}  // namespace starsim::detector
