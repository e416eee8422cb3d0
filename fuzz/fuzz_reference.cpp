// Fuzz target: the controller binary's reference CSV reader (cpp/inputs/reference.hpp). The first byte picks
// the commissioning overtravel (0 or 1 mm); the rest is the file. What must hold for any input:
//   - it is accepted, or refused with one message that names the file;
//   - an accepted reference has ≥ 2 samples, finite, time strictly increasing, and resamples (bounded here to
//     20,000 controller samples, so that one input stays fast) to finite lengths, or is refused by name.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "loadersim/inputs/reference.hpp"

namespace {
void require(bool ok) {
  if (!ok) std::abort();
}
const loadersim::Mechanism& mechanism() {
  static const loadersim::Mechanism m;
  return m;
}
bool names_file(const std::string& err) { return err.rfind("fuzz.csv", 0) == 0 && err.find('\n') == std::string::npos; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace loadersim;
  if (size == 0) return 0;
  const double overtravel_m = (data[0] & 1) ? 1e-3 : 0.0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  ReferenceLimits limits;
  limits.max_samples = 20'000;
  Reference ref;
  std::string err;
  const ReadStatus st = parse_reference(text, "fuzz.csv", mechanism(), overtravel_m, ref, err, limits);
  if (st != ReadStatus::kOk) {
    require(names_file(err));
    return 0;
  }
  require(ref.t.size() >= 2 && ref.t.size() == ref.a.size() && ref.t.size() == ref.b.size());
  for (std::size_t k = 0; k < ref.t.size(); ++k) {
    require(std::isfinite(ref.t[k]) && std::isfinite(ref.a[k]) && std::isfinite(ref.b[k]));
    if (k > 0) require(ref.t[k] > ref.t[k - 1]);
  }
  Trajectory tr;
  err.clear();
  if (!resample(ref, mechanism(), 5e-4, "fuzz.csv", tr, err, limits)) {
    require(names_file(err));
    return 0;
  }
  require(tr.n >= 3 && static_cast<std::uint64_t>(tr.n) <= limits.max_samples + 1);
  for (double v : tr.s) require(std::isfinite(v));
  return 0;
}
