#include "loadersim/live/telemetry.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "loadersim/controller/supervisor.hpp"

namespace loadersim {
namespace {

// An append-only writer into a fixed buffer; once full it stays failed.
class Out {
 public:
  Out(char* p, std::size_t cap) : p_(p), cap_(cap) {}
  void raw(const char* fmt, ...) noexcept __attribute__((format(printf, 2, 3))) {
    if (failed_) return;
    va_list ap;
    va_start(ap, fmt);
    const int n = std::vsnprintf(p_ + len_, cap_ - len_, fmt, ap);
    va_end(ap);
    if (n < 0 || static_cast<std::size_t>(n) >= cap_ - len_) failed_ = true;
    else len_ += static_cast<std::size_t>(n);
  }
  // compact separators, and 7 significant digits (0.1 µm of a length, 1 Pa of a pressure below 100 bar): one
  // datagram stays inside one Ethernet frame
  void key(const char* k) noexcept { raw("%s\"%s\":", first_ ? "{" : ",", k), first_ = false; }
  void num(double x, const char* fmt = "%.7g") noexcept {
    if (std::isfinite(x)) raw(fmt, x);
    else raw("null");
  }
  void number(const char* k, double x) noexcept { key(k), num(x); }
  void count(const char* k, std::uint64_t x) noexcept { key(k), raw("%llu", static_cast<unsigned long long>(x)); }
  void flag(const char* k, bool x) noexcept { key(k), raw("%s", x ? "true" : "false"); }
  template <class V>
  void array(const char* k, const V& v, int n) noexcept {
    key(k);
    raw("[");
    for (int i = 0; i < n; ++i) {
      if (i) raw(",");
      num(static_cast<double>(v[i]));
    }
    raw("]");
  }
  std::size_t finish() noexcept {
    raw("}");
    return failed_ ? 0 : len_;
  }

 private:
  char* p_;
  std::size_t cap_, len_ = 0;
  bool first_ = true, failed_ = false;
};

}  // namespace

std::size_t format_telemetry(const TelemetrySample& t, char* out, std::size_t capacity) noexcept {
  if (out == nullptr || capacity == 0) return 0;
  Out o(out, capacity < kTelemetryMaxBytes ? capacity : kTelemetryMaxBytes);
  o.key("t_s"), o.num(t.t_s, "%.10g");  // 1 ms resolution up to 10^7 s
  o.key("state"), o.raw("\"%s\"", to_string(static_cast<MotionState>(t.state)));
  o.count("state_code", t.state);  // PlotJuggler plots numbers only
  o.key("faults"), o.raw("[");
  bool first = true;
  for (int b = 0; b < kFaultBits; ++b)
    if (t.faults >> b & 1u) o.raw("%s\"%s\"", first ? "" : ",", fault_name(b)), first = false;
  o.raw("]");
  o.count("fault_word", t.faults);
  const LiveTotals& c = t.totals;
  o.count("datagrams", c.datagrams);
  o.count("unread_at_exit", c.unread_at_exit);
  o.count("valid", c.valid);
  char name[48];
  for (int i = 0; i < static_cast<int>(Drop::kCount); ++i) {
    std::snprintf(name, sizeof name, "dropped_%s", to_string(static_cast<Drop>(i)));
    o.count(name, c.dropped[static_cast<std::size_t>(i)]);
  }
  o.count("sequence_resets", c.sequence_resets);
  o.count("commands", c.commands);
  o.count("kernel_drops", c.kernel_drops);
  o.count("ring_drops", c.ring_drops);
  o.key("governed_samples"), o.raw("[%lld,%lld]", static_cast<long long>(c.governed_samples[0]),
                                   static_cast<long long>(c.governed_samples[1]));
  o.count("late_steps", c.late_steps);
  o.count("missed_periods", c.missed_periods);
  o.count("log_drops", c.log_drops);
  o.count("telemetry_drops", c.telemetry_drops);
  o.count("extrapolated", c.extrapolated);
  o.count("held", c.held);
  o.count("engage_refused", c.engage_refused);
  o.array("s", t.s, 2);
  o.array("s_ref", t.s_ref, 2);
  o.array("pressure_pa", t.pressure_pa, 4);
  o.number("supply_pa", t.supply_pa);
  o.array("valve", t.valve, 2);
  o.number("roll_rad", t.roll_rad);
  o.number("pitch_rad", t.pitch_rad);
  o.array("jitter_us", t.jitter_us, 4);
  o.array("latency_us", t.latency_us, 3);
  o.number("intensity", t.intensity);
  o.flag("paused", t.paused);
  o.number("cue_gain", t.cue_gain);
  o.number("cue_age_s", t.cue_age_s);
  o.flag("enable", t.enable);
  o.flag("final", t.final);
  return o.finish();
}

}  // namespace loadersim
