# Calibration tests: each test one line.
