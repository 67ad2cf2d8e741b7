caowx: [0, 0, :, 8]
attitude:
 ? quaternion_wxyz: [2, 0, 0, 0]
