// Fuzz target: the controller binary's TOML configuration and gain readers (toml++ into the one configuration
// reader, cpp/cli/config_file.hpp and cpp/config). Bit 0 of the first byte picks the reader: a configuration, or
// a gain file laid over the defaults. (Building the simulator from it, 9 ms, would cut the rate a hundredfold:
// the configure() calls are tested on their ranges by tests/cpp/test_config.cpp instead.) What must hold for any input: it is accepted, or refused with one line that names
// the file; an accepted configuration writes back and reads again to the same document.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "../cpp/cli/config_file.hpp"

namespace {
void require(bool ok) {
  if (!ok) std::abort();
}
bool names_file(const std::string& err) { return err.rfind("fuzz.toml", 0) == 0 && err.find('\n') == std::string::npos; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace loadersim;
  if (size == 0) return 0;
  const bool gains = data[0] & 1;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  cli::FileConfig cfg;
  std::string err;
  bool ok = false;
  if (gains) {
    cfg.path = "defaults";
    ok = cli::read_gains_text(text, "fuzz.toml", cfg, err);
  } else {
    ok = cli::read_config_text(text, "fuzz.toml", cfg, err);
  }
  if (!ok) {
    require(names_file(err));
    return 0;
  }
  // what was accepted survives its own writer: write, read again, write: the same document
  const config::Node once = config::write(cfg.params);
  config::ConfigParams again;
  require(!config::read(once, again, {}, nullptr));
  require(config::to_json(config::write(again)) == config::to_json(once));
  return 0;
}
