// pixel_times.h, compiled once per Highway target (foreach_target.h) and dispatched at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "common/pixel_times.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include "common/pixel_times.h"

HWY_BEFORE_NAMESPACE();
namespace lensvp::models::pixel_times {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

int TimeUnheld(const double* free_at, const double* exit, int n, double write_sync, double hold, double sync_read,
               double row_shown, double pixel_ps, int x0, double* ready, double* read_at) {
  const hn::ScalableTag<double> d;
  const int L = int(hn::Lanes(d));
  const auto vsync = hn::Set(d, write_sync), vhold = hn::Set(d, hold), vread = hn::Set(d, sync_read);
  const auto vrow = hn::Set(d, row_shown), vpix = hn::Set(d, pixel_ps);
  auto xs = hn::Iota(d, double(x0));  // pixel indices: whole numbers, exact in double
  const auto step = hn::Set(d, double(L));
  int j = 0;
  for (; j + L <= n; j += L, xs = hn::Add(xs, step)) {
    const auto write = hn::Add(hn::LoadU(d, exit + j), vhold);
    if (!hn::AllFalse(d, hn::Gt(hn::Add(hn::LoadU(d, free_at + j), vsync), write))) break;
    const auto r = hn::Add(write, vread);
    const auto shown = hn::Add(vrow, hn::Mul(xs, vpix));
    hn::StoreU(r, d, ready + j);
    hn::StoreU(hn::IfThenElse(hn::Gt(shown, r), shown, r), d, read_at + j);
  }
  for (; j < n; ++j) {
    const double write = exit[j] + hold;
    if (free_at[j] + write_sync > write) break;
    const double r = write + sync_read;
    const double shown = row_shown + double(x0 + j) * pixel_ps;
    ready[j] = r;
    read_at[j] = shown > r ? shown : r;
  }
  return j;
}

std::uint64_t CountLate(double slack0, double step, const double* ready, int width, double tolerance) {
  const hn::ScalableTag<double> d;
  const hn::RebindToSigned<decltype(d)> di;
  const int L = int(hn::Lanes(d));
  const auto vs = hn::Set(d, slack0), vstep = hn::Set(d, step), limit = hn::Set(d, -tolerance);
  auto xs = hn::Iota(d, 0.0);
  const auto inc = hn::Set(d, double(L));
  auto count = hn::Zero(di);  // per lane: minus the late pixels (a true mask is -1)
  int x = 0;
  for (; x + L <= width; x += L, xs = hn::Add(xs, inc)) {
    const auto slack = hn::Sub(hn::Add(vs, hn::Mul(vstep, xs)), hn::LoadU(d, ready + x));
    count = hn::Add(count, hn::VecFromMask(di, hn::RebindMask(di, hn::Lt(slack, limit))));
  }
  std::uint64_t n = std::uint64_t(-hn::GetLane(hn::SumOfLanes(di, count)));
  for (; x < width; ++x) n += slack0 + step * x - ready[x] < -tolerance;
  return n;
}

void LineTimes(double first, double step, const double* offsets, int n, double* out) {
  const hn::ScalableTag<double> d;
  const int L = int(hn::Lanes(d));
  const auto vfirst = hn::Set(d, first);
  int x = 0;
  if (offsets) {
    for (; x + L <= n; x += L) hn::StoreU(hn::Add(vfirst, hn::LoadU(d, offsets + x)), d, out + x);
    for (; x < n; ++x) out[x] = first + offsets[x];
    return;
  }
  const auto vstep = hn::Set(d, step), inc = hn::Set(d, double(L));
  auto xs = hn::Iota(d, 0.0);
  for (; x + L <= n; x += L, xs = hn::Add(xs, inc)) hn::StoreU(hn::Add(vfirst, hn::Mul(vstep, xs)), d, out + x);
  for (; x < n; ++x) out[x] = first + step * x;
}

void Subtract(double* v, double c, int n) {
  const hn::ScalableTag<double> d;
  const int L = int(hn::Lanes(d));
  const auto vc = hn::Set(d, c);
  int x = 0;
  for (; x + L <= n; x += L) hn::StoreU(hn::Sub(hn::LoadU(d, v + x), vc), d, v + x);
  for (; x < n; ++x) v[x] -= c;
}

}  // namespace HWY_NAMESPACE
}  // namespace lensvp::models::pixel_times
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lensvp::models::pixel_times {

HWY_EXPORT(TimeUnheld);
HWY_EXPORT(CountLate);
HWY_EXPORT(LineTimes);
HWY_EXPORT(Subtract);

void line_times(double first, double step, const double* offsets, int n, double* out) {
  HWY_DYNAMIC_DISPATCH(LineTimes)(first, step, offsets, n, out);
}
void subtract(double* v, double c, int n) { HWY_DYNAMIC_DISPATCH(Subtract)(v, c, n); }

int time_unheld(const double* free_at, const double* exit, int n, double write_sync, double hold, double sync_read,
                double row_shown, double pixel_ps, int x0, double* ready, double* read_at) {
  return HWY_DYNAMIC_DISPATCH(TimeUnheld)(free_at, exit, n, write_sync, hold, sync_read, row_shown, pixel_ps, x0,
                                          ready, read_at);
}

std::uint64_t count_late(double slack0, double step, const double* ready, int width, double tolerance) {
  return HWY_DYNAMIC_DISPATCH(CountLate)(slack0, step, ready, width, tolerance);
}

}  // namespace lensvp::models::pixel_times
#endif  // HWY_ONCE
