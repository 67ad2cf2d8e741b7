# A Monte Carlo centroid study (docs/studies.md): 10,000 random attitudes on
# the sphere through the default camera and Seidel lens, at two defocus
# settings; every star with V <= 5.5 is measured in a 24 x 24 window (stamp
# mode) by the Poisson maximum-likelihood Gaussian fit.
#   starsim run scenarios/study-centroid.yaml -o study_out
kind: study
seed: 2026
trials: 10000
block_trials: 50
base: default               # the embedded default sky scenario (scenarios/default_sky.yaml)
sweep:
  - key: attitude
    uniform_sphere: true
  - key: psf.w020_um
    list: [0.45, 0.9]
  - key: exposure_s
    uniform: [0.5, 1.0]
measure:
  type: centroid
  stamp_mode: true
  mag_limit: 5.5
  window_px: 24
  method: ml
