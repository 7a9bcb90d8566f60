#pragma once
// Aircraft, their mass cases and configurations. Functions run inside whatever
// transaction the caller holds (the writer's, or a reader's snapshot).
#include <optional>
#include <string>
#include <vector>

#include "server/store/records.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

Id insert_aircraft(Connection& c, const std::string& name, const analysis::ReferenceGeometry& ref);
std::vector<AircraftRecord> list_aircraft(Connection& c);
std::optional<AircraftRecord> find_aircraft(Connection& c, Id id);

Id insert_mass_case(Connection& c, Id aircraft_id, const analysis::MassCase& mc);
std::optional<MassCaseRecord> find_mass_case(Connection& c, Id id);
std::vector<MassCaseRecord> list_mass_cases(Connection& c, Id aircraft_id);
bool update_mass_case(Connection& c, Id id, const analysis::MassCase& mc);  // false if absent
bool delete_mass_case(Connection& c, Id id);                                // false if absent

Id insert_configuration(Connection& c, Id aircraft_id, const std::string& name,
                        const std::vector<std::string>& components,
                        const std::optional<std::string>& model_json = std::nullopt);
std::optional<ConfigurationRecord> find_configuration(Connection& c, Id id);
std::optional<ConfigurationRecord> find_configuration_by_name(Connection& c, Id aircraft_id, const std::string& name);
std::vector<ConfigurationRecord> list_configurations(Connection& c, Id aircraft_id);

}  // namespace rotary::store
