// When a pixel counts as on time at the display: ready no later than its display time plus
// this much rounding (a ready time and a display time, each rounded to the 1 ps resolution).
// A pixel made in its own display clock (lock-step with the display) is on time.  Plain C++.
#pragma once

namespace lensvp::models {

constexpr double kOnTimeTolerancePs = 1.5;

}  // namespace lensvp::models
