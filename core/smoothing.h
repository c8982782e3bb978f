// Smoothing a sampled curve.
#pragma once

#include <vector>

namespace finray {

// The Whittaker smoother (Eilers 2003, "A perfect smoother", Anal. Chem.
// 75(14)): the z minimising sum w (y - z)^2 + lambda sum (z's difference of
// `order`)^2. Where w is 0, z is the polynomial of degree 2 order - 1 that
// joins the data around (of order 2, the curve of least bending), its
// slopes there set by all of it. Solved as a banded system by its LDL^T
// factors; fewer than 2 order values come back as they are.
std::vector<float> whittaker(const std::vector<float>& y, const std::vector<float>& w, double lambda, int order = 2);

}  // namespace finray
