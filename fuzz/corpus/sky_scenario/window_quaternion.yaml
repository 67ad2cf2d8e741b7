camera: {width_px: 32, height_px: 24}
window_px: [0, 0, 8, 8]
attitude:
  quaternion_wxyz: [1, 0, 0, 0]
