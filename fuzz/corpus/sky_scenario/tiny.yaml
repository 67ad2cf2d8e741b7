kind: sky
seed: 1
frames: 2
exposure_s: 0.1
attitude: {ra_deg: 83.8, dec_deg: -1.0, roll_deg: 180}
camera: {width_px: 64, height_px: 48, pitch_um: 2.2, focal_length_mm: 12, aperture_mm: 6}
psf: {model: gaussian, sigma_px: 1.0}
output: {prefix: frame, formats: [fits, truth]}

