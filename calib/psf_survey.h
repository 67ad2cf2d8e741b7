// The PSF survey of Dzamba (2009) sections 4.3–4.5 (calib/psf_survey.h).
//
// Each survey image (a pinhole seen through the lens, one spot per frame) is
//   1. converted to electrons, (DN − black) / gain;
//   2. located at its brightest 3 × 3 sum (the thesis' rough centroid);
//   3. windowed, (2 h + 1)² pixels around that pixel (h = window_half_px);
//   4. fitted with a bivariate normal plus a flat background, eq. 4.4–4.6,
//      by unweighted pixel-level least squares, eq. 4.7, solved with Ceres:
//        Q = Σ_ij [F_c(ij) g_ij(μx, μy, σx, σy, ρ) + B − I_ij]²,
//      g_ij the BVN integrated over pixel ij (3 × 3 Gauss–Legendre nodes),
//      F_c one flux per Bayer channel (a colour lamp on a Bayer mosaic), one
//      shape for all channels. The covariance of the estimate is the
//      sandwich (JᵀJ)⁻¹ Jᵀ V J (JᵀJ)⁻¹ with V the pixel variances (shot +
//      read), since eq. 4.7 is unweighted.
// Each image gets a status: ok, or why it is excluded (clipped by the frame
// edge, saturated, no source, no convergence, missing or mismatched angle
// record). Maps of σx, σy, ρxy over the field (Figs 4.6–4.8) and the PSF
// look-up table of section 4.3 (cell means over the field, bilinear) are
// built from the ok images.
//
// Coordinates: continuous full-sensor image coordinates, pixel (i, j) centred
// at (i + 0.5, j + 0.5) (docs/conventions.md).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "detector/frame.h"
#include "optics/psf.h"

namespace starsim::calib {

// Joint angles of the 3-axis platform (section 4.2.1), radians: a rotation
// about the sensor boresight (roll), then the off-axis tilts about the
// platform x (pitch) and y (yaw) axes (docs/lens_survey.md).
struct PlatformAngles {
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
};

enum class SurveyStatus { kOk, kClipped, kSaturated, kNoSource, kNoConvergence, kMissingAngles, kMismatchedAngles };
std::string_view SurveyStatusName(SurveyStatus s);  // "ok", "clipped", "saturated", ...

struct PixelWindow {
  int x0 = 0, y0 = 0, width = 0, height = 0;  // full-sensor pixels
};

// Pixels of one window, row-major, electrons.
struct WindowPixels {
  PixelWindow window;
  std::vector<double> signal_e;
  std::vector<int> channel;  // Bayer channel 0 R, 1 G, 2 B (1 for a monochrome sensor)
  bool mono = false;
};

struct BvnFit {
  bool ok = false;
  std::string message;
  double x_px = 0, y_px = 0;        // μx, μy
  optics::BivariateNormal shape;    // σx, σy, ρxy
  std::array<double, 3> flux_e{};   // per channel
  double background_e = 0;
  // Covariance of (μx, μy, σx, σy, ρ): sandwich of the unweighted fit.
  Eigen::Matrix<double, 5, 5> cov = Eigen::Matrix<double, 5, 5>::Zero();
  int iterations = 0;
  Eigen::Matrix<double, 5, 1> Vector() const {
    Eigen::Matrix<double, 5, 1> v;
    v << x_px, y_px, shape.sigma_x_px, shape.sigma_y_px, shape.rho;
    return v;
  }
};

struct BvnFitOptions {
  int max_iterations = 100;
  double read_noise_e = 2.0;   // for the sandwich covariance (detector default)
  bool tight = false;          // noiseless predictions: tolerances near machine precision
  bool covariance = true;
};

// Fits eq. 4.4–4.7 to the window; `start` (if given) seeds the shape and centre.
BvnFit FitBvn(const WindowPixels& pixels, const BvnFitOptions& options, const BvnFit* start = nullptr);

struct PsfSurveyOptions {
  int window_half_px = 7;       // 15 × 15 window: ±3.5 σ of the widest corner PSF (σ ≈ 2 px)
  double min_peak_snr = 20.0;   // brightest 3 × 3 excess over its noise
  BvnFitOptions fit;
};

struct SurveyRecord {
  std::string name;
  SurveyStatus status = SurveyStatus::kNoSource;
  std::string reason;           // why it is excluded, empty when ok
  PixelWindow window;
  BvnFit fit;
  std::optional<PlatformAngles> angles;  // the platform's record for this image
};

// Steps 1–4 for one frame (a window on the full sensor); name and angles are
// copied into the record (a missing record sets kMissingAngles after the fit).
SurveyRecord MeasurePsf(const detector::Frame& frame, const std::string& name,
                        const std::optional<PlatformAngles>& angles, const PsfSurveyOptions& options);

// Electrons of a window of the frame; false if it leaves the frame.
bool CutWindow(const detector::Frame& frame, const PixelWindow& window, WindowPixels* out, bool* saturated);

// Counts per status, in SurveyStatus order.
std::array<int, 7> CountStatus(const std::vector<SurveyRecord>& records);

// The section 4.3 look-up table: σx, σy, ρxy cell means on an nx × ny grid
// over the sensor (empty cells filled from the nearest filled cell), read
// bilinearly between cell centres.
class PsfLookupTable {
 public:
  PsfLookupTable(const std::vector<SurveyRecord>& records, int width_px, int height_px, int nx, int ny);
  optics::BivariateNormal At(double x_px, double y_px) const;
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  const std::vector<int>& count() const { return count_; }
  std::string Csv() const;  // cell_x,cell_y,x_px,y_px,n,sigma_x_px,sigma_y_px,rho

 private:
  int width_ = 0, height_ = 0, nx_ = 0, ny_ = 0;
  std::vector<double> sx_, sy_, rho_;
  std::vector<int> count_;
};

// σx, σy, ρxy maps of the ok records (Figs 4.6–4.8): on an nx × ny grid, a
// Gaussian-kernel mean (σ = half a cell) of the images within 1.5 cells of
// each cell centre (empty cells get the colour bar's low end): three PNGs `<prefix>sigma_x.png`,
// `<prefix>sigma_y.png`, `<prefix>rho_xy.png` and a panel `<prefix>maps.png`.
std::vector<std::string> WriteSurveyMaps(const std::vector<SurveyRecord>& records, int width_px, int height_px,
                                         int nx, int ny, const std::string& dir, const std::string& prefix);

}  // namespace starsim::calib
