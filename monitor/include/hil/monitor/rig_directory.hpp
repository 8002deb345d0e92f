#pragma once
// What hil-monitor knows about each rig from the topics of rig_topics.hpp: its status and
// configuration, the newest timing and link statistics, its events, and sequence accounting per
// topic (every sample carries a seq).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/monitor/port_table.hpp"
#include "hil/monitor/rig_topics.hpp"
#include "hil/monitor/sequence_tracker.hpp"

namespace hil::monitor {

// One rig process seen on hil_rig_status (RigStatus.instance_id).
struct RigInstance {
  uint64_t writer_handle = 0;  // its status writer (DDS publication handle)
  std::string state, host;
  int32_t pid = 0;
  bool gone = false;  // the writer went away or lost its liveliness
};

struct RigInfo {
  std::optional<RigStatusSample> status;
  std::optional<TimingStatisticsSample> timing;
  std::optional<LinkStatisticsSample> link;
  std::optional<PortTableSample> ports;  // the newest valid port table (hil_ports)
  std::vector<EventSample> events;       // the newest kMaxEvents, oldest first
  uint64_t events_total = 0;
  SequenceTracker timing_seq, link_seq, status_seq;
  std::map<std::string, SequenceTracker, std::less<>> event_seq;  // per event source
  uint64_t check_violations = 0;              // filled in by the checker's caller
  std::string last_violation;                 // text of the newest violation
  std::map<uint64_t, RigInstance> instances;  // by instance id
  // An instance's status writer went away while it was not "stopped": the rig vanished.
  bool lost = false;
  std::string lost_text;
  // Two instances were running with this name at once.
  bool duplicate_name = false;
  std::string duplicate_text;
  // The instance of the newest status is gone without having stopped (the live view's "lost").
  bool lost_now() const;
};

class RigDirectory {
 public:
  static constexpr std::size_t kMaxEvents = 1000;

  // rig_filter: only that rig; empty: all rigs.
  explicit RigDirectory(std::string rig_filter = {});

  // Each returns false (and counts the sample as ignored) if it is about a rig not watched.
  bool accept(const RigStatusSample& s);
  bool accept(const TimingStatisticsSample& s);
  bool accept(const LinkStatisticsSample& s);
  bool accept(const EventSample& e);
  // Also false if the table is malformed (validate(): counted in rejected_port_tables(), the
  // reason in last_rejection(); the rig's previous table stays).
  bool accept(const PortTableSample& t);
  // Status writers that went away (RigTopicsReader::take_gone_status_writers): an instance not
  // "stopped" is lost (RigInfo::lost, an event rig_lost, an alert).
  void writers_gone(const std::vector<uint64_t>& handles);
  // Events this directory raised itself (rig_lost, duplicate_rig_name; also in the rig's events,
  // source "monitor") since the last call, for the caller to print.
  std::vector<EventSample> take_alerts();

  bool watches(std::string_view rig) const { return filter_.empty() || rig == filter_; }
  RigInfo& rig(std::string_view name);
  const std::map<std::string, RigInfo, std::less<>>& rigs() const { return rigs_; }
  uint64_t ignored() const { return ignored_; }
  uint64_t rejected_port_tables() const { return rejected_port_tables_; }
  const std::string& last_rejection() const { return last_rejection_; }

  nlohmann::json report_json() const;

 private:
  std::string filter_;
  std::map<std::string, RigInfo, std::less<>> rigs_;
  uint64_t ignored_ = 0;
  uint64_t rejected_port_tables_ = 0;
  std::string last_rejection_;
  std::vector<EventSample> alerts_;

  void raise(RigInfo& r, std::string_view rig, const char* kind, const std::string& text);
};

}  // namespace hil::monitor
