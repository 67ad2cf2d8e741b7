psf: {model: seidel, w020_um: 0.5}
camera:
  distortion: {model: brown_conrady, k1: 0.01, center_px: [10, 10]}
