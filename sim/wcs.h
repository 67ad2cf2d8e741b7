// FITS World Coordinate System for a rendered frame (sim/wcs.h).
//
// The pinhole camera is exactly a gnomonic (TAN) projection about the
// boresight, so without distortion the WCS is exact: CRVAL = (α, δ) of the
// principal point's ray, CRPIX = principal point in FITS pixels (our
// continuous coordinate + 0.5: FITS puts the centre of the first pixel at
// 1.0, we put it at 0.5), and
//     CD = (180/π) / f_px · [[x_s·e, y_s·e], [x_s·n, y_s·n]]   (degrees/pixel)
// with x_s, y_s the sensor axes and e, n east and north at CRVAL (standard
// coordinates ξ east, η north). With distortion the WCS is TAN-SIP
// (Shupe et al. 2005): A/B map distorted pixel offsets to ideal ones, AP/BP
// back, fitted by least squares on a grid over the detector. The thesis
// radial model (eq. 2.21–2.25) is a degree-5 polynomial in the distorted
// coordinates when OA is the principal point, so SIP order 5 represents it
// exactly; the fit residuals are reported in the summary and the header.
#pragma once

#include <string>
#include <vector>

#include "detector/fits_io.h"
#include "optics/camera.h"
#include "sim/attitude.h"

namespace starsim::sim {

struct WcsSummary {
  bool sip = false;
  int sip_order = 0;
  double max_forward_residual_px = 0.0;  // |A,B model − exact| over the fit grid
  double max_inverse_residual_px = 0.0;  // |AP,BP model − exact|
};

// FITS cards for a frame (or a window of it starting at origin_x/y_px).
std::vector<detector::FitsCard> MakeWcsCards(const optics::Camera& camera, const Attitude& attitude,
                                             int origin_x_px, int origin_y_px, WcsSummary* summary);

}  // namespace starsim::sim
