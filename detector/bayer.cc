#include "detector/bayer.h"

namespace starsim::detector {
namespace {

// Colours of the 2x2 cell, index (y & 1) * 2 + (x & 1).
constexpr Channel kCells[4][4] = {
    {Channel::kGreen, Channel::kRed, Channel::kBlue, Channel::kGreen},   // GRBG
    {Channel::kRed, Channel::kGreen, Channel::kGreen, Channel::kBlue},   // RGGB
    {Channel::kGreen, Channel::kBlue, Channel::kRed, Channel::kGreen},   // GBRG
    {Channel::kBlue, Channel::kGreen, Channel::kGreen, Channel::kRed},   // BGGR
};

}  // namespace

Channel ChannelAt(BayerPattern pattern, int x, int y) {
  if (pattern == BayerPattern::kMono) return Channel::kGreen;
  return kCells[static_cast<int>(pattern)][((y & 1) << 1) | (x & 1)];
}

std::string_view BayerPatternName(BayerPattern pattern) {
  switch (pattern) {
    case BayerPattern::kGRBG: return "GRBG";
    case BayerPattern::kRGGB: return "RGGB";
    case BayerPattern::kGBRG: return "GBRG";
    case BayerPattern::kBGGR: return "BGGR";
    case BayerPattern::kMono: return "MONO";
  }
  return "MONO";
}

std::optional<BayerPattern> ParseBayerPattern(std::string_view name) {
  for (BayerPattern p : {BayerPattern::kGRBG, BayerPattern::kRGGB, BayerPattern::kGBRG,
                         BayerPattern::kBGGR, BayerPattern::kMono}) {
    if (name == BayerPatternName(p)) return p;
  }
  return std::nullopt;
}

std::string_view ChannelName(Channel channel) {
  switch (channel) {
    case Channel::kRed: return "R";
    case Channel::kGreen: return "G";
    case Channel::kBlue: return "B";
  }
  return "G";
}

}  // namespace starsim::detector
