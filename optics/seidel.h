// Seidel-aberration lens and its Fourier-optics PSF (optics/seidel.h).
//
// Wavefront (Hopkins' expansion; Dzamba 2009 sections 4.1.2, Table 4.1):
//   W(H, ρ, φ) = W020 ρ² + W040 ρ⁴ + W131 H ρ³ cos φ + W222 H² ρ² cos² φ
//              + W220 H² ρ² + W311 H³ ρ cos φ
// Units and conventions:
//  * W and every coefficient are metres of optical path difference (YAML: µm),
//    so one set of coefficients serves every wavelength (no chromatic
//    aberration); the phase is 2π W / λ.
//  * H ∈ [0, 1] is the normalised field height: the ideal image radius from the
//    optical axis (principal point) divided by the radius of the detector
//    corner farthest from it.
//  * ρ ∈ [0, 1] is the normalised pupil radius, φ the pupil angle measured from
//    the field direction (the radial, meridional direction on the detector).
//  * Sign: the transverse ray error on the detector is ε = +2 F# ∇_ρ W. So a
//    positive tilt term moves the image away from the axis: W311 > 0 is
//    pincushion, W311 < 0 barrel; W131 > 0 throws the coma flare and the
//    energy centroid outward. W020 > 0 means the detector sits 8 F#² W020
//    nearer the lens than the paraxial focus (the geometric blur is a disc of
//    radius 4 F# |W020|).
//
// PSF by Fourier optics: the pupil P(ρ, φ) exp(i 2π W / λ) (P = 1 inside the
// aperture, 0 in the central obscuration and where vignetting clips it) is
// sampled on an M × M grid whose image-plane sample is dx = pitch / s, the
// same for every wavelength (the pupil's diameter in samples, M dx / (λ F#),
// scales as 1/λ). Intensity PSF = |FFT|², normalised to the unvignetted
// pupil's area (its integral over the plane is 1 without vignetting). Q = λ F#
// / dx ≥ 2 at the shortest wavelength (intensity Nyquist); M is chosen so the
// geometric blur plus the window fits in half the grid (no aliasing of the
// core; the pupil phase is then sampled at < π per sample).
//
// Stamps (docs/lens_model.md, "Field dependence" and "Accuracy"): a window
// table (full stamp, coarse (H, θ) nodes, bilinear) carries the halo; a core
// table (±(blur + 2) px, a finer (H, θ) grid read by Catmull–Rom, cubic
// B-spline in the sub-pixel phase) carries the star's image. Against an
// independent Fourier-optics PSF (tests/optics/seidel_reference_test.cc)
// stamps agree to ≤ 0.2% of the peak, enclosed energy to ≤ 0.04%, centroids
// to ≤ 8e-4 px.
//
// W311 (pure tilt) moves the image and does not change its shape: it is not in
// the PSF table but in the chief ray, as the exactly equivalent radial cubic
// Brown–Conrady k1 (DistortionWithSeidelW311): Δr = 2 F# W311 H³.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "optics/camera.h"
#include "optics/psf.h"
#include "optics/sampled_epsf.h"
#include "core/spectrum.h"

namespace starsim::optics {

struct SeidelCoefficients {
  double w020_m = 0.0;  // defocus
  double w040_m = 0.0;  // spherical
  double w131_m = 0.0;  // coma
  double w222_m = 0.0;  // astigmatism
  double w220_m = 0.0;  // field curvature (sagittal; Petzval + astigmatism share)
  double w311_m = 0.0;  // distortion
};

struct SeidelLens {
  SeidelCoefficients w;
  double obscuration = 0.0;  // central obscuration radius / pupil radius, [0, 0.9]
  // Cat's-eye vignetting: a second aperture of the pupil's size, shifted by
  // vignetting × H pupil radii against the field direction, clips the pupil;
  // the lost light is lost (the PSF then sums to the transmitted fraction).
  double vignetting = 0.0;   // [0, 1]
  // The thesis prototype (Dzamba 2009 section 1.2 optics, section 4.3:
  // astigmatism, field curvature and distortion dominant), with f = 12 mm,
  // D = 6 mm (F/2.0), 2.2 µm pixels: defocused so a star is a ~3-px disc on
  // the axis and a ~5-px ellipse in the corners; 0.5% barrel at the corner.
  static SeidelLens ThesisPrototype();
};

// W(H, ρ, φ) in metres; `include_tilt` adds the W311 term.
double SeidelWavefrontM(const SeidelCoefficients& w, double h, double rho, double cos_phi,
                        bool include_tilt);

// A PSF sampled on a square grid, row-major, x along columns, y along rows,
// the chief ray at sample (n/2, n/2); values are fractions of the pupil's light.
struct PsfGrid {
  int n = 0;
  double dx_m = 0.0;
  std::vector<double> value;
  double Sum() const;
};

// The monochromatic intensity PSF at field height h, azimuth (radial
// direction on the detector, from +x towards +y) and wavelength, on an n × n
// grid of spacing dx_m. Stand-alone (plans its own FFT); for tests and maps.
PsfGrid MonochromaticPsf(const SeidelLens& lens, double f_number, double h, double azimuth_rad,
                         double wavelength_m, int n, double dx_m, bool include_tilt);

// Fraction of one pupil sample (centre px, py and half-width hw in
// normalised pupil units) inside the aperture: the clear pupil (the central
// obscuration out, clipped by the vignetting aperture centred at −(vx, vy))
// and the full disc (the normalisation). Exact away from the edges, 4 × 4
// sub-samples near them. MonochromaticPsf samples its pupil with it.
struct PupilSample {
  double clear;
  double disc;
};
PupilSample PupilCoverage(double obscuration, double px, double py, double hw, double vx, double vy);

// The open pupil samples for one wavelength and field point: grid index,
// amplitude (with the (−1)^(i+j) that centres the chief ray) and normalised
// coordinates; norm = n² π R² (R the pupil radius in samples, the continuous
// disc's area), which gives the unvignetted PSF its true peak and total 1 over
// the plane; the grid itself holds Σ|P|²/πR² (≈ 1 − 1/(3R): the halo the
// rim's sub-sampling tapers, restored in the table build). Pupil axes are the detector axes; (cos_t, sin_t)
// is the field's radial direction, for the vignetting. The pupil radius in
// samples is n dx / (2 λ F#). Shared by MonochromaticPsf, the PSF table and
// calib's lens-survey model.
struct PupilMask {
  int row_begin = 0, row_end = 0;  // rows holding open samples
  std::vector<int> index;
  std::vector<float> amplitude, px, py;
  double norm = 0.0;
};
PupilMask MakePupilMask(const SeidelLens& lens, double h, double cos_t, double sin_t, double wavelength_m,
                        double f_number, double dx_m, int n);

// Adds W311 to a camera distortion as the equivalent Brown–Conrady k1
// (k1 = 2 F# W311 / (f r_max³), r_max the normalised corner radius). Throws
// InputError (key "psf.w311_um") with the thesis radial model, which is a
// correction of the other direction and cannot hold it exactly.
DistortionParams DistortionWithSeidelW311(const CameraParams& camera, double w311_m,
                                          const std::string& source);

struct SeidelPsfOptions {
  int wavelengths_per_channel = 5;  // equal-electron bins of the channel's band, ≥ 5
  int field_nodes = 6;              // H nodes from 0 to H_max (the corner plus the window)
  int azimuth_nodes = 3;            // θ nodes over [0°, 45°]; the rest by the square's symmetry
  std::vector<double> colour_bv = {0.0, 0.65, 1.4};  // star-colour bins (nearest is used)
  double min_enclosed = 0.995;      // of each channel's light inside the stamp window
  // The core table: a finer (H, θ) grid over ±core_half_px about the chief
  // ray, read by Catmull–Rom in field and phase (docs/lens_model.md, "Accuracy").
  int core_field_nodes = 8;         // H nodes from 0 to H_max (plus one beyond each end)
  int core_azimuth_nodes = 4;       // θ nodes over [0°, 45°] (plus one beyond each end)
  int core_half_px = 0;             // 0: the geometric blur radius + 2 px
  int threads = 0;
  std::string source = "lens";      // names the input in error messages
};

// What the table build chose and measured.
struct SeidelTableInfo {
  int grid_n = 0;                // FFT size M
  int samples_per_pixel = 0;     // s: dx = pitch / s
  double q_min = 0.0;            // λ_min F# / dx (≥ 2)
  double pupil_samples_min = 0;  // pupil diameter in samples at the longest wavelength
  double pupil_samples_max = 0;
  double blur_radius_max_px = 0; // geometric (2 F# max|∇W|) over the table's field
  double h_max = 0;
  std::array<int, 3> window_half_px{};       // stamp half-width per channel
  std::array<double, 3> enclosed_min{};      // worst window capture per channel
  std::array<std::vector<double>, 3> wavelength_nm;  // monochromatic nodes per channel
  std::array<std::vector<double>, 3> weight_solar;   // their weights for B−V = 0.65
  int ffts = 0;
  double build_s = 0.0;
  std::string note;              // automatic sampling changes, empty if none
};

class SeidelPsf final : public Psf {
 public:
  SeidelPsf(const SeidelLens& lens, const Camera& camera, const QuantumEfficiency& qe,
            const SeidelPsfOptions& options = {});

  PsfStamp Render(double x_px, double y_px, int channel) const override;  // solar colour
  PsfStamp RenderStar(double x_px, double y_px, int channel, double b_v) const override;
  double SupportRadiusPx() const override;

  // The star's ePSF over ±half_px about its chief ray at (x_px, y_px) for
  // fitting: the core table's cubic B-spline coefficients, interpolated in
  // (H, θ) exactly as RenderStar does and turned to the detector's axes, so
  // Value() at a pixel's offset reproduces RenderStar's core value. half_px
  // is capped at the core table (CoreHalfPx()).
  SampledEpsf LocalEpsf(double x_px, double y_px, double b_v, double half_px) const;
  int CoreHalfPx() const { return core_half_px_; }

  // Hopkins' (paraxial) field height of the star whose chief ray lands at
  // (x_px, y_px): the camera's distortion undone, then the radius / corner.
  double FieldHeight(double x_px, double y_px) const;
  const SeidelTableInfo& info() const { return info_; }
  const SeidelLens& lens() const { return lens_; }

 private:
  struct Node {
    // [channel][colour] pixel-integrated PSF (ePSF) on the fine grid, cropped.
    std::array<std::vector<std::vector<float>>, 3> epsf;
  };
  struct StampFrame;
  struct TapList {
    std::vector<const float*> ptr;
    std::vector<float> wt;
  };
  StampFrame FrameOf(double x_px, double y_px) const;
  void AddTaps(const StampFrame& f, const float* table, int P, double w, double dx, double dy, int order,
               TapList* taps) const;
  void FillRegion(const StampFrame& f, const TapList& taps, int np, int i0, int j0, int w, int h, PsfStamp* stamp) const;
  int NodeIndex(int h_index, int theta_index) const;
  Eigen::Vector2d IdealFromChief(double x_px, double y_px) const;
  void Build(const Camera& camera, const QuantumEfficiency& qe);
  void CheckInputs(const Camera& camera);
  void ChooseWavelengths(const QuantumEfficiency& qe);
  int ChooseSampling();
  void BuildFieldNodes(int n);

  SeidelLens lens_;
  SeidelPsfOptions options_;
  std::optional<Distortion> distortion_;  // the camera's, W311 included; none if identity
  double f_number_ = 0, pitch_m_ = 0, cx_px_ = 0, cy_px_ = 0, corner_px_ = 0;
  std::array<int, 3> crop_half_{};  // table radius in whole pixels (window + 1), per channel
  double h_step_ = 0, theta_step_ = 0;
  std::vector<Node> nodes_;
  // The core table: rows H = −1 … core_field_nodes steps, columns θ = −1 …
  // core_azimuth_nodes steps (core_nh_ × core_nt_), ±core_crop_ px.
  std::vector<Node> core_nodes_;
  int core_nh_ = 0, core_nt_ = 0, core_half_px_ = 0;
  double core_h_step_ = 0, core_theta_step_ = 0;
  std::array<int, 3> core_crop_{};
  std::array<std::vector<std::vector<double>>, 3> colour_weights_;  // [c][colour][k]
  SeidelTableInfo info_;
};

}  // namespace starsim::optics
