#pragma once
// The component build-up export (GET /aircraft/{id}/buildup): at every condition that
// all the configurations compared at its control setting have in common, each
// configuration's coefficients (repeats combined) and what its added components
// bring over its base. Produced piece by piece from a cursor, so that memory stays
// that of one condition whatever the campaign's size.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/buildup/buildup.hpp"
#include "server/store/buildup_cursor.hpp"
#include "server/store/records.hpp"

namespace rotary::api {

enum class ExportFormat { csv, json };

struct BuildupExportSetup {
  store::AircraftRecord aircraft;
  std::vector<store::ConfigurationRecord> configurations;  // those the filter selects
  std::vector<store::ControlParticipants> participants;
  ExportFormat format = ExportFormat::csv;
};

class BuildupExport {
 public:
  BuildupExport(BuildupExportSetup setup, std::unique_ptr<store::BuildupCursor> cursor);

  // Appends the next piece (some tens of kB) to `out`; false once the last is given.
  bool next(std::string& out);

  [[nodiscard]] std::int64_t conditions_exported() const { return exported_; }
  [[nodiscard]] std::int64_t conditions_left_out() const { return left_out_; }

 private:
  // The comparison at one control setting: members in build-up order and their links.
  struct Plan {
    std::vector<analysis::BuildupMember> members;
    std::vector<analysis::BuildupLink> links;
    std::vector<std::size_t> order;
  };

  void write_begin(std::string& out) const;
  void write_condition(const store::BuildupCondition& c, const Plan& plan, std::string& out);
  void write_end(std::string& out) const;

  BuildupExportSetup setup_;
  std::unique_ptr<store::BuildupCursor> cursor_;
  std::map<analysis::ControlSetting, Plan> plans_;
  store::BuildupCondition condition_;
  bool begun_ = false;
  bool ended_ = false;
  std::int64_t exported_ = 0;
  std::int64_t left_out_ = 0;
};

}  // namespace rotary::api
