#include "deform/body_wave.h"

#include <cmath>
#include <numbers>

namespace finray::deform {

double wave_envelope(const BodyWave& w, double s) {
  const auto& a = w.envelope;
  const double at_tail = a[0] + a[1] + a[2];
  if (at_tail == 0) return 0;
  return w.tail_amplitude * (a[0] + a[1] * s + a[2] * s * s) / at_tail;
}

double wave_offset(const BodyWave& w, double s, double phase) {
  return wave_envelope(w, s) * std::sin(2 * std::numbers::pi * s / w.wavelength - phase);
}

std::vector<double> control_point_stations(const ControlAxis& axis) {
  const std::vector<double> g = greville_abscissae(axis.basis);
  const double total = axis_length(axis);
  std::vector<double> s(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) s[i] = axis_length(axis, 0, g[i]) / total;
  return s;
}

std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, const BodyWave& wave, double phase,
                                     double body_length) {
  const std::vector<double> s = control_point_stations(rest);
  std::vector<Vec3d> targets(rest.points.size());
  for (std::size_t i = 0; i < targets.size(); ++i)
    targets[i] = rest.points[i] + rest.sub_axes[i].e3 * (body_length * wave_offset(wave, s[i], phase));
  return targets;
}

}  // namespace finray::deform
