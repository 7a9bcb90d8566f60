#pragma once
// Rows of the store as the rest of the daemon sees them.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/aircraft/aircraft.hpp"

namespace rotary::store {

using Id = std::int64_t;

struct AircraftRecord {
  Id id = 0;
  std::string name;
  analysis::ReferenceGeometry reference;
  std::string created_at;
};

struct MassCaseRecord {
  Id id = 0;
  Id aircraft_id = 0;
  analysis::MassCase mass_case;
  std::string updated_at;
};

struct ConfigurationRecord {
  Id id = 0;
  Id aircraft_id = 0;
  std::string name;
  std::vector<std::string> components;  // e.g. B, W, H, V
  std::string created_at;
  std::optional<std::string> model_json;  // model-scale geometry; none: defaults from the aircraft
};

struct DatasetRecord {
  Id id = 0;
  Id configuration_id = 0;
  Id aircraft_id = 0;
  std::string configuration_name;
  analysis::ControlSetting controls;
  std::string source;  // "import" or "run"
  std::string label;
  std::string created_at;
  std::int64_t point_count = 0;
};

struct StoredPoint {
  Id id = 0;
  std::int64_t seq = 0;
  analysis::TestPoint point;
  std::string source;
  std::string measured_at;
  std::uint32_t flags = 0;  // reduction flags; 0 for imported points
};

enum class Role { admin, operator_, engineer };

struct TokenRecord {
  Id id = 0;
  std::string name;
  Role role = Role::engineer;
  std::string sha256_hex;
  std::string created_at;
  std::optional<std::string> revoked_at;
};

struct AuditEntry {
  std::optional<Id> token_id;  // empty for the daemon itself
  std::optional<Role> role;
  std::string action;  // e.g. "aircraft.create"
  std::string target;  // e.g. "aircraft/3"
  std::string detail_json = "{}";
};

std::string_view role_name(Role r);
std::optional<Role> role_from_name(std::string_view name);

}  // namespace rotary::store
