// 1/f (flicker) noise sequences along the readout (detector/flicker_noise.h).
//
// The amplifier's flicker noise shows in a CMOS frame as offsets shared by a
// whole row (rows are read one after another) and by a whole column (each
// column has its own amplifier), with a power spectrum ∝ 1/f^α along the
// readout order. A sequence is white Gaussian noise shaped in the Fourier
// domain by |H(f)| = f^(−α/2) (DC removed), scaled so that its expected
// variance is exactly 1: with Z_j the DFT of n unit normals, E|Z_j|² = n,
// so x = IDFT(H Z)/n has E[x²] = Σ_j |H_j|² / n.
#pragma once

#include <cstdint>
#include <vector>

#include "core/random.h"

namespace starsim::detector {

// n values with unit expected variance and PSD ∝ 1/f^alpha (alpha = 0 is
// white), drawn from (seed, stream) at counter (trial, frame, k).
std::vector<double> FlickerSequence(int n, double alpha, uint64_t seed, Stream stream, uint64_t trial,
                                    uint64_t frame);

// The expected periodogram shape the sequence follows: |H_j|² normalised so
// that its mean over all n bins is 1 (bin 0 is 0). For tests.
std::vector<double> FlickerPowerSpectrum(int n, double alpha);

}  // namespace starsim::detector
