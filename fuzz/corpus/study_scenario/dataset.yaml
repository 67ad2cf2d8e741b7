# A ground-truth dataset for star-identification software (docs/studies.md):
# full frames at attitudes uniform on the sphere, with false stars, missing
# and dimmed stars, magnitude noise, a slow body rate and a rolling shutter.
#   starsim dataset scenarios/dataset.yaml -o dataset_out
kind: dataset
seed: 77
frames: 20
base: default
formats: [fits, truth]
sweep:
  - key: attitude
    uniform_sphere: true
dataset:
  false_stars:
    planets: 1
    planet_vmag: [-1.0, 2.0]
    hot_pixels: 20
    hot_pixel_e: [2000, 6000]
    cosmic_rays: 5
    cosmic_ray_e: [1000, 5000]
    cosmic_ray_length_px: 10
  missing_fraction: 0.02
  dimmed_fraction: 0.02
  dim_mag: 1.0
  magnitude_noise_mag: 0.05
  rate_deg_per_s: 0.02
  line_time_us: 20
