// Centroid and detection studies against truth (studies/centroid_study.h).
//
// `starsim study centroid` renders single stars through the scenario's lens
// (Gaussian defocus PSF, optics/psf.h) and detector (detector_model.h, the
// full noise chain) into 32×32 windows and measures every estimator of
// calib/centroid.h against the true position and the Cramér–Rao bound:
//   scurve.csv / scurve_<defocus>um.png   bias against sub-pixel phase (the
//       S-curve) per method, with the thesis method's analytic S-curve;
//   snr.csv / rms_snr_<defocus>um.png     per-axis RMS error against SNR per
//       method, with the √CRB curve;
//   defocus.csv / defocus.png             RMS / √CRB and worst bias against defocus.
// `starsim study detection` renders full frames of the scenario and measures
// detection completeness against SNR, false detections, centroid error over
// the bound and the attitude (matched by truth, Wahba SVD) with its NEES:
//   detection_frames.csv, completeness.csv, completeness.png, summary.txt,
//   missed.csv (every missed star above snr_min), false_detections.csv.
// Every file is written atomically; randomness is keyed by (seed, config,
// trial), so the output does not depend on the thread count.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "calib/centroid.h"
#include "calib/detection.h"
#include "studies/scenario_vocabulary.h"

namespace starsim::studies {

struct CentroidStudyOptions {
  std::string out_dir = "study_centroid";
  int trials = 200;                              // noise realisations per point
  std::vector<double> defocus_um = {10, 20, 30};
  std::vector<double> v_mag = {1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5, 5.5, 6, 6.5, 7, 7.5};
  double scurve_v_mag = 3.0;                     // the S-curve star
  calib::BayerMode bayer = calib::BayerMode::kPerChannel;
  int threads = 0;
};

struct DetectionStudyOptions {
  std::string out_dir = "study_detection";
  int frames = 100;
  double snr_min = 10.0;  // completeness is counted above this matched-filter SNR
  calib::DetectionOptions detection;  // the detector under study
};

using Progress = std::function<void(const std::string& stage, int done, int total)>;

// Both throw InputError on bad options.
void RunCentroidStudy(const SkyScenario& scenario, const CentroidStudyOptions& options, const Progress& progress);
void RunDetectionStudy(const SkyScenario& scenario, const DetectionStudyOptions& options, const Progress& progress);

}  // namespace starsim::studies
