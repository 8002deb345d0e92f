// Soak record reader (load_soak_record): the input is split at "\n@@@\n" into the files of a run
// directory (resources.csv, monitor.txt, rig.txt, rig.json, monitor.json, run.json; missing ones
// are absent). A std::runtime_error naming the file is the documented outcome.
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <typeinfo>

#include "fuzz_support.hpp"
#include "hil/soak/soak_record.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const fs::path dir = [] {
    // tmpfs when there is one: six files are written per input, and a disk-backed /tmp halves
    // the rate.
    std::error_code ec;
    const fs::path base =
        fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("hil-fuzz-soak-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  static constexpr std::array<const char*, 6> kFiles{"resources.csv", "monitor.txt",  "rig.txt",
                                                     "rig.json",      "monitor.json", "run.json"};
  std::string_view rest = hil::fuzz::as_text(data, size);
  for (const char* name : kFiles) {
    const fs::path p = dir / name;
    if (rest.data() == nullptr) {
      fs::remove(p);
      continue;
    }
    const std::size_t cut = rest.find("\n@@@\n");
    std::ofstream(p, std::ios::binary | std::ios::trunc) << rest.substr(0, cut);
    rest = cut == std::string_view::npos ? std::string_view() : rest.substr(cut + 5);
  }
  try {
    (void)hil::soak::load_soak_record(dir.string());
  } catch (const std::runtime_error& e) {
    hil::fuzz::expect_names(e, dir.string());
  } catch (const std::exception& e) {
    hil::fuzz::finding(std::string("not a runtime_error: ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}
