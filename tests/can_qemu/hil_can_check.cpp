// hil-can-check: the verdicts inside the qemu guest (built static: the guest has only busybox).
//   hil-can-check json FILE PATH<OP>VALUE ...   OP: < <= > >= == (PATH: a.b.c into the JSON)
//   hil-can-check logs CANDUMP_LOG RIG_LOG ID_BASE
//     Every data message of the ID block (hil::link::kCanIdBlockSize IDs from ID_BASE) in the
//     rig's log is in candump's, ID by ID in the same order with the same bytes (each ID has one
//     sender, so per-ID order is the bus order); candump may only have more after the rig's last
//     message (the rig stopped reading); prints the largest timestamp difference.
//     Exit 0 = pass, 1 = fail (with a reason), 2 = usage.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <linux/can.h>

#include "hil/link/can_codec.hpp"
#include "hil/link/can_frame_log.hpp"

namespace {

int fail(const std::string& why) {
  std::printf("hil-can-check: FAIL %s\n", why.c_str());
  return 1;
}

int check_json(const std::string& file, int argc, char** argv) {
  std::ifstream in(file);
  if (!in) return fail("cannot read " + file);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    return fail(file + ": " + e.what());
  }
  int bad = 0;
  for (int i = 0; i < argc; ++i) {
    const std::string expr = argv[i];
    const std::size_t op_pos = expr.find_first_of("<>=");
    if (op_pos == std::string::npos) return fail("bad expression " + expr);
    std::size_t op_len = (op_pos + 1 < expr.size() && expr[op_pos + 1] == '=') ? 2 : 1;
    const std::string path = expr.substr(0, op_pos), op = expr.substr(op_pos, op_len);
    const double want = std::stod(expr.substr(op_pos + op_len));
    const nlohmann::json* node = &j;
    std::stringstream ss(path);
    std::string key;
    while (std::getline(ss, key, '.')) {
      if (!node->is_object() || !node->contains(key)) {
        ++bad;
        std::printf("hil-can-check: FAIL %s: %s missing\n", file.c_str(), path.c_str());
        node = nullptr;
        break;
      }
      node = &(*node)[key];
    }
    if (node == nullptr) continue;
    const double got = node->is_boolean() ? (node->get<bool>() ? 1.0 : 0.0) : node->get<double>();
    const bool ok = op == "<"    ? got < want
                    : op == "<=" ? got <= want
                    : op == ">"  ? got > want
                    : op == ">=" ? got >= want
                                 : std::abs(got - want) < 1e-9;
    std::printf("hil-can-check: %s %s = %g (want %s %g)\n", ok ? "ok  " : "FAIL", path.c_str(), got,
                op.c_str(), want);
    if (!ok) ++bad;
  }
  return bad == 0 ? 0 : 1;
}

struct Entry {
  double t = 0;
  std::string data;  // everything after '#'
};

// (sec.usec) iface ID#DATA -> per ID, data messages only (error frames have 8-digit IDs).
bool load_log(const std::string& file, uint32_t base, std::map<uint32_t, std::vector<Entry>>& out,
              std::size_t& total) {
  std::ifstream in(file);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    // The rig's own reader of the format (a malformed line, e.g. a non-hex ID, is skipped: it
    // used to throw std::invalid_argument out of std::stoul).
    const auto r = hil::link::CanFrameLog::parse_line(line);
    if (!r || (r->can_id & (CAN_EFF_FLAG | CAN_ERR_FLAG)) != 0) continue;  // extended, errors
    const uint32_t id = r->can_id & CAN_SFF_MASK;
    if (id < base || id >= base + hil::link::kCanIdBlockSize) continue;
    out[id].push_back(
        Entry{static_cast<double>(r->realtime_ns) / 1e9, line.substr(line.find('#') + 1)});
    ++total;
  }
  return true;
}

int check_logs(const std::string& candump, const std::string& rig, uint32_t base) {
  std::map<uint32_t, std::vector<Entry>> a, b;
  std::size_t na = 0, nb = 0;
  if (!load_log(candump, base, a, na)) return fail("cannot read " + candump);
  if (!load_log(rig, base, b, nb)) return fail("cannot read " + rig);
  std::printf(
      "hil-can-check: candump %zu messages, rig log %zu messages in the block 0x%03X..0x%03X\n", na,
      nb, base, base + hil::link::kCanIdBlockSize - 1);
  if (nb == 0) return fail("the rig logged nothing");
  // The rig stops reading when its loop ends, the DUT keeps sending until it is stopped: candump
  // may hold more messages after the rig's last one, never fewer or different ones before it.
  double rig_last = 0;
  for (const auto& [id, list] : b) rig_last = std::max(rig_last, list.back().t);
  double max_dt = 0;
  std::size_t after = 0;
  for (const auto& [id, list] : a) {
    const auto& other = b[id];
    if (list.size() < other.size()) {
      return fail("ID " + std::to_string(id) + ": candump " + std::to_string(list.size()) +
                  " < rig " + std::to_string(other.size()));
    }
    for (std::size_t i = 0; i < other.size(); ++i) {
      if (list[i].data != other[i].data) {
        return fail("ID " + std::to_string(id) + " message " + std::to_string(i) + ": candump " +
                    list[i].data + ", rig " + other[i].data);
      }
      max_dt = std::max(max_dt, std::abs(list[i].t - other[i].t));
    }
    for (std::size_t i = other.size(); i < list.size(); ++i) {
      if (list[i].t < rig_last - 0.05) {
        return fail("ID " + std::to_string(id) + " message " + std::to_string(i) + " (" +
                    list[i].data + ") is missing from the rig log");
      }
      ++after;
    }
    std::printf("hil-can-check: ID 0x%03X: %zu messages agree (%zu more after the rig stopped)\n",
                id, other.size(), list.size() - other.size());
  }
  for (const auto& [id, list] : b) {
    if (a.find(id) == a.end()) return fail("ID " + std::to_string(id) + " only in the rig log");
  }
  std::printf(
      "hil-can-check: largest timestamp difference %.6f s; %zu candump messages after the rig "
      "stopped\n",
      max_dt, after);
  if (max_dt > 0.5) return fail("timestamps differ by more than 0.5 s");
  if (after > 100) return fail("too many messages after the rig stopped");
  std::printf("hil-can-check: ok   logs agree frame by frame\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "json" && argc >= 3) return check_json(argv[2], argc - 3, argv + 3);
  if (mode == "logs" && argc == 5)
    return check_logs(argv[2], argv[3], static_cast<uint32_t>(std::stoul(argv[4], nullptr, 0)));
  std::fprintf(
      stderr,
      "usage: hil-can-check json FILE PATH<OP>VALUE... | logs CANDUMP_LOG RIG_LOG ID_BASE\n");
  return 2;
}
