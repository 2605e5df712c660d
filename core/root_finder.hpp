// Root of a scalar residual that falls monotonically, solved many times in a row for slowly
// changing residuals (the force-element stations' rate, core/station_balance.hpp): a Newton step
// from the last root with the last slope, secant steps, and a bracketed Illinois search as the
// fallback. Header-only: the residual is a lambda in the hot loop, inlined rather than called
// through a type-erased wrapper (which could also allocate).
#pragma once

#include <cmath>

namespace dicamp::core {

// What one root leaves for the next: its abscissa and the last secant slope (< 0 once known;
// 0 means unknown, so the first step is a small probe instead of a Newton step).
struct RootWarmStart {
  double guess = 0.0;
  double slope = 0.0;
};

namespace root_finder_detail {

// Newton from (q0, r0) with the remembered slope, then up to 8 secant steps. Returns the last
// abscissa evaluated; `converged` says whether its residual is within tol. Remembers the last
// secant slope when it is a falling one.
template <class Residual>
double secant_root(Residual& residual, double tol, double q0, double r0, RootWarmStart& warm,
                   bool& converged) {
  const double slope = warm.slope;
  double q1 = slope < 0.0 ? q0 - r0 / slope : q0 + 1e-4;
  double r1 = residual(q1);
  double c = q1;
  converged = std::abs(r1) <= tol;
  for (int it = 0; it < 8 && !converged; ++it) {
    if (r1 == r0) break;
    c = q1 - r1 * (q1 - q0) / (r1 - r0);
    const double rc = residual(c);
    q0 = q1;
    r0 = r1;
    q1 = c;
    r1 = rc;
    converged = std::abs(rc) <= tol;
  }
  if (q1 != q0 && (r1 - r0) / (q1 - q0) < 0.0) warm.slope = (r1 - r0) / (q1 - q0);
  return c;
}

// Brackets the root around `centre` (a +-0.05 interval, doubled towards the sign change up to 40
// times), then Illinois (regula falsi that halves the stale end's residual when one end is kept
// twice) until the residual is within tol or the bracket is below 1e-13. Returns the last
// abscissa evaluated.
template <class Residual>
double illinois_root(Residual& residual, double tol, double centre) {
  double a = centre - 0.05, b = centre + 0.05;
  double ra = residual(a), rb = residual(b);
  for (int grow = 0; grow < 40 && ra * rb > 0.0; ++grow) {
    const double span = 2.0 * (b - a);
    if (ra > 0.0) {
      a = b;
      ra = rb;
      b += span;
      rb = residual(b);
    } else {
      b = a;
      rb = ra;
      a -= span;
      ra = residual(a);
    }
  }
  // No sign change over the whole grown interval (a residual that saturates: a gear topped out
  // in the air), or a flat one: no root to find. The end nearest to balance, evaluated last, is
  // what a falling residual allows; before, the regula falsi divided 0 by 0 and the case failed
  // as a non-finite state (the mutation study's SS5 head-seas case after a 1 s ramp).
  if (ra * rb > 0.0 || ra == rb) {
    const double best = std::abs(ra) <= std::abs(rb) ? a : b;
    residual(best);
    return best;
  }
  double c = centre;
  int side = 0;
  for (int it = 0; it < 80; ++it) {
    c = (a * rb - b * ra) / (rb - ra);
    const double rc = residual(c);
    if (std::abs(rc) <= tol || b - a < 1e-13) break;
    if (rc * rb > 0.0) {
      b = c;
      rb = rc;
      if (side == -1) ra *= 0.5;
      side = -1;
    } else {
      a = c;
      ra = rc;
      if (side == 1) rb *= 0.5;
      side = 1;
    }
  }
  return c;
}

}  // namespace root_finder_detail

// Root of residual(q), which must fall monotonically in q, to |residual| <= tol, warm-started
// from (and updating) `warm`. The LAST call of residual is at the returned abscissa, so a
// residual that keeps side results (forces of the last evaluation) leaves those of the root.
// Rates and slopes change little between evaluations: typically 1-2 residuals.
template <class Residual>
double find_falling_root(Residual&& residual, double tol, RootWarmStart& warm) {
  const double q0 = warm.guess;
  const double r0 = residual(q0);
  double root = q0;
  if (!(std::abs(r0) <= tol)) {
    bool converged = false;
    root = root_finder_detail::secant_root(residual, tol, q0, r0, warm, converged);
    if (!converged) root = root_finder_detail::illinois_root(residual, tol, root);
  }
  warm.guess = root;
  return root;
}

}  // namespace dicamp::core
