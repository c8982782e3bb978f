// Smoothing a sampled curve.
#pragma once

#include <vector>

namespace finray {

// The Whittaker smoother (Eilers 2003, "A perfect smoother", Anal. Chem.
// 75(14)): the z minimising sum w (y - z)^2 + lambda sum (z's second
// difference)^2. Where w is 0 z is the curve of least bending
// between the data around, its slopes there set by all of it. Solved as a
// pentadiagonal system by its LDL^T factors; fewer than 4 values come back as they are.
std::vector<float> whittaker(const std::vector<float>& y, const std::vector<float>& w, double lambda);

}  // namespace finray
